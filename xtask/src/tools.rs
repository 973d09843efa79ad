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
    ensure_rust_toolchain()?;
    check_lockfile_wasm_bindgen()?;
    ensure_chromium()?;
    ensure_node_tools()?;
    ensure_wasm_bindgen()?;
    ensure_trunk()?;
    // trunk runs cargo with --offline (Trunk.toml), so the registry must be filled beforehand.
    run(cmd("cargo").arg("fetch"))
}

/// The CLI and the crate must match exactly, or trunk tries to download another CLI. The resolved
/// version comes from `cargo metadata` (which reads Cargo.lock, resolving it first if it is missing).
fn check_lockfile_wasm_bindgen() -> Result<()> {
    let out = cmd("cargo")
        .args(["metadata", "--format-version", "1"])
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed with {}", out.status);
    }
    let metadata: serde_json::Value =
        serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
    let versions: Vec<&str> = metadata["packages"]
        .as_array()
        .context("cargo metadata has no packages")?
        .iter()
        .filter(|p| p["name"] == "wasm-bindgen")
        .filter_map(|p| p["version"].as_str())
        .collect();
    match versions[..] {
        [v] if v == WASM_BINDGEN_VERSION => {
            println!("ok: Cargo.lock has wasm-bindgen {v}");
            Ok(())
        }
        _ => bail!(
            "Cargo.lock has wasm-bindgen {versions:?}, the tools expect {WASM_BINDGEN_VERSION}: \
             keep `wasm-bindgen = \"={WASM_BINDGEN_VERSION}\"` in app/Cargo.toml"
        ),
    }
}

/// What rust-toolchain.toml lists besides the toolchain (a test keeps the two in step).
const RUST_TARGETS: [&str; 1] = ["wasm32-unknown-unknown"];
/// Each component with the cargo subcommand that shows it is there.
const RUST_COMPONENTS: [(&str, &str); 2] = [("rustfmt", "fmt"), ("clippy", "clippy")];

/// A fallback for rust-toolchain.toml, which lists the wasm target, rustfmt and clippy. rustup
/// installs a listed but missing one only with its auto-install on, and then, for the `stable`
/// channel, by updating the whole toolchain to the newest release first (rustup 1.29, tried);
/// with `RUSTUP_AUTO_INSTALL=0` (this project's machines and .ci/run) it installs nothing. So this
/// checks them and adds only what is missing, to the installed version: `rustup target add` /
/// `component add` with auto-install off fetch just that component, without a channel update.
fn ensure_rust_toolchain() -> Result<()> {
    let missing_targets: Vec<&str> = RUST_TARGETS
        .into_iter()
        .filter(|t| {
            let libdir = probe("rustc", &["--print", "target-libdir", "--target", t]);
            !libdir.is_some_and(|d| Path::new(&d).is_dir())
        })
        .collect();
    let missing_components: Vec<&str> = RUST_COMPONENTS
        .into_iter()
        .filter(|(_, subcommand)| probe("cargo", &[subcommand, "--version"]).is_none())
        .map(|(component, _)| component)
        .collect();
    if !missing_targets.is_empty() {
        run(cmd("rustup")
            .args(["target", "add"])
            .args(&missing_targets)
            .env("RUSTUP_AUTO_INSTALL", "0"))?;
    }
    if !missing_components.is_empty() {
        run(cmd("rustup")
            .args(["component", "add"])
            .args(&missing_components)
            .env("RUSTUP_AUTO_INSTALL", "0"))?;
    }
    let rustc = probe("rustc", &["--version"]).unwrap_or_default();
    let components: Vec<&str> = RUST_COMPONENTS.iter().map(|c| c.0).collect();
    println!(
        "ok: {rustc}, target {}, {}",
        RUST_TARGETS.join(", "),
        components.join(", ")
    );
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fallback_lists_what_rust_toolchain_toml_lists() {
        let file = std::fs::read_to_string(root().join("rust-toolchain.toml")).unwrap();
        let components = RUST_COMPONENTS.iter().map(|c| c.0);
        for name in RUST_TARGETS.into_iter().chain(components) {
            assert!(file.contains(&format!("\"{name}\"")), "{name} missing");
        }
    }
}
