//! Installs what the build and the tests need, idempotently: every step first checks whether the
//! right version is already there (a fresh CI machine has none of it; a developer machine has all).

use anyhow::{Context, Result, bail};
use std::path::Path;

use crate::cmd::{cmd, probe, root, run};

/// Must equal the `wasm-bindgen` crate in Cargo.lock (pinned with `=` in app/Cargo.toml) and
/// `[tools] wasm_bindgen` in Trunk.toml.
pub const WASM_BINDGEN_VERSION: &str = "0.2.130";
/// The last trunk that builds with rustc 1.95 (0.22 needs 1.96.1).
pub const TRUNK_VERSION: &str = "0.21.14";
pub const CHROMIUM: &str = "/usr/bin/chromium";
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// Everything, cheapest checks first.
pub fn ensure_all() -> Result<()> {
    check_lockfile_wasm_bindgen()?;
    ensure_wasm_target()?;
    ensure_rust_components()?;
    ensure_chromium()?;
    ensure_node_tools()?;
    ensure_wasm_bindgen()?;
    ensure_trunk()?;
    // trunk runs cargo with --offline (Trunk.toml), so the registry must be filled beforehand.
    run(cmd("cargo").arg("fetch"))
}

/// The CLI and the crate must match exactly, or trunk tries to download another CLI.
fn check_lockfile_wasm_bindgen() -> Result<()> {
    let lock = std::fs::read_to_string(root().join("Cargo.lock")).context("reading Cargo.lock")?;
    let locked = lock
        .split("[[package]]")
        .find(|p| p.contains("\nname = \"wasm-bindgen\"\n"))
        .and_then(|p| p.lines().find_map(|l| l.strip_prefix("version = \"")))
        .map(|v| v.trim_end_matches('"').to_string());
    match locked {
        Some(v) if v == WASM_BINDGEN_VERSION => Ok(()),
        Some(v) => bail!(
            "Cargo.lock has wasm-bindgen {v}, the tools expect {WASM_BINDGEN_VERSION}: \
             keep `wasm-bindgen = \"={WASM_BINDGEN_VERSION}\"` in app/Cargo.toml"
        ),
        None => Ok(()), // no lockfile entry yet: cargo will resolve the pinned version
    }
}

fn ensure_wasm_target() -> Result<()> {
    let installed = probe("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    if installed
        .lines()
        .any(|l| l.trim() == "wasm32-unknown-unknown")
    {
        println!("ok: rust target wasm32-unknown-unknown");
        return Ok(());
    }
    run(cmd("rustup").args(["target", "add", "wasm32-unknown-unknown"]))
}

/// rustfmt and clippy for the fmt and clippy steps (a minimal rustup profile lacks them).
fn ensure_rust_components() -> Result<()> {
    if probe("cargo", &["fmt", "--version"]).is_some()
        && probe("cargo", &["clippy", "--version"]).is_some()
    {
        println!("ok: rustfmt and clippy");
        return Ok(());
    }
    run(cmd("rustup").args(["component", "add", "rustfmt", "clippy"]))
}

/// Debian's chromium and its matching chromedriver (for wasm-bindgen-test-runner and playwright).
fn ensure_chromium() -> Result<()> {
    if Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists() {
        println!("ok: {CHROMIUM} and {CHROMEDRIVER}");
        return Ok(());
    }
    let is_root = probe("id", &["-u"]).as_deref() == Some("0");
    let apt = |args: &[&str]| {
        let mut c = if is_root {
            cmd("apt-get")
        } else {
            let mut c = cmd("sudo");
            c.args(["-n", "apt-get"]);
            c
        };
        c.args(args).env("DEBIAN_FRONTEND", "noninteractive");
        run(&mut c)
    };
    apt(&["update"])?;
    // Never Debian's binaryen: its wasm-opt 108 silently breaks wasm-bindgen output.
    apt(&[
        "install",
        "-y",
        // With recommends: the fonts the canvas text needs come with them.
        "chromium",
        "chromium-driver",
    ])
    .context("installing chromium (needs root or passwordless sudo)")
}

/// The npm tools of package.json (binaryen 132's wasm-opt, playwright-core, axe-core), each at the
/// exact version it pins; `npm ci` installs them from package-lock.json when one is missing or stale.
fn ensure_node_tools() -> Result<()> {
    let manifest = std::fs::read_to_string(root().join("package.json"))?;
    let manifest: serde_json::Value = serde_json::from_str(&manifest)?;
    let wanted = manifest["devDependencies"]
        .as_object()
        .context("package.json has no devDependencies")?;
    let installed = |name: &str| -> Option<String> {
        let path = root().join("node_modules").join(name).join("package.json");
        let text = std::fs::read_to_string(path).ok()?;
        let package: serde_json::Value = serde_json::from_str(&text).ok()?;
        package["version"].as_str().map(str::to_string)
    };
    let stale: Vec<&String> = wanted
        .iter()
        .filter(|(name, version)| installed(name).as_deref() != version.as_str())
        .map(|(name, _)| name)
        .collect();
    let wasm_opt = root().join("node_modules/.bin/wasm-opt");
    let version = probe(&wasm_opt.to_string_lossy(), &["--version"]).unwrap_or_default();
    if stale.is_empty() && version.contains("version_132") {
        let names: Vec<&str> = wanted.keys().map(String::as_str).collect();
        println!(
            "ok: node_modules ({}; wasm-opt {version})",
            names.join(", ")
        );
        return Ok(());
    }
    run(cmd("npm").args(["ci", "--no-fund", "--no-audit"]))
}

fn ensure_wasm_bindgen() -> Result<()> {
    let want = format!("wasm-bindgen {WASM_BINDGEN_VERSION}");
    let have = probe("wasm-bindgen", &["--version"]).unwrap_or_default();
    let runner = probe("wasm-bindgen-test-runner", &["--version"]).unwrap_or_default();
    if have == want && runner.contains(WASM_BINDGEN_VERSION) {
        println!("ok: {have}");
        return Ok(());
    }
    // Not --locked: its lockfile names a webpki-roots release missing from the index.
    run(cmd("cargo").args([
        "install",
        "wasm-bindgen-cli",
        "--version",
        WASM_BINDGEN_VERSION,
    ]))
}

fn ensure_trunk() -> Result<()> {
    let want = format!("trunk {TRUNK_VERSION}");
    let have = probe("trunk", &["--version"]).unwrap_or_default();
    if have == want {
        println!("ok: {have}");
        return Ok(());
    }
    // A build tool needs no fat LTO: this roughly halves the install on two cores.
    run(cmd("cargo")
        .args(["install", "--locked", "trunk", "--version", TRUNK_VERSION])
        .env("CARGO_PROFILE_RELEASE_LTO", "off")
        .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "16"))
}
