//! Running external commands with echo and clear errors, and the workspace paths.

use anyhow::{Context, Result, bail};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace root (the parent of xtask/).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// A command that runs in the workspace root.
pub fn cmd(program: &str) -> Command {
    let mut c = Command::new(program);
    c.current_dir(root());
    c
}

/// Runs with inherited stdio; fails with the command line if it cannot start or exits non-zero.
pub fn run(c: &mut Command) -> Result<()> {
    let line = describe(c);
    println!("$ {line}");
    let status = c
        .status()
        .with_context(|| format!("cannot start `{line}`"))?;
    if !status.success() {
        bail!("`{line}` failed with {status}");
    }
    Ok(())
}

/// Stdout of a successful run, trimmed; `None` if the program is missing or fails (for probing).
pub fn probe(program: &str, args: &[&str]) -> Option<String> {
    let out = cmd(program).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// `PATH` with the project's npm tools first, so trunk finds npm's wasm-opt 132, never Debian's 108.
pub fn path_with_node_bin() -> OsString {
    let mut dirs = vec![root().join("node_modules").join(".bin")];
    if let Some(path) = std::env::var_os("PATH") {
        dirs.extend(std::env::split_paths(&path));
    }
    std::env::join_paths(dirs).expect("PATH entries contain no separator")
}

fn describe(c: &Command) -> String {
    let mut parts: Vec<String> = c
        .get_envs()
        .filter_map(|(k, v)| {
            let k = k.to_string_lossy();
            (k != "PATH")
                .then(|| format!("{k}={}", v.map(|v| v.to_string_lossy()).unwrap_or_default()))
        })
        .collect();
    parts.push(c.get_program().to_string_lossy().into_owned());
    parts.extend(c.get_args().map(|a| a.to_string_lossy().into_owned()));
    parts.join(" ")
}

/// Benchmarks time code, so a debug xtask re-runs itself as a release build with the same command.
/// Returns whether it did (the caller is then done).
pub fn rerun_optimised(command: &[&str], args: &[String]) -> Result<bool> {
    if !cfg!(debug_assertions) {
        return Ok(false);
    }
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .current_dir(root())
        .args(["run", "--release", "--quiet", "--package", "xtask", "--"])
        .args(command)
        .args(args)
        .status()
        .context("running the release build of xtask")?;
    if !status.success() {
        bail!("{} failed ({status})", command.join(" "));
    }
    Ok(true)
}

/// The middle value (upper middle for an even count), `None` for no values.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// A Python that can `import module`, for the reference solvers and trainers of the benchmarks:
/// the one in `venv` if it has it, else `$PYTHON` / `python3` if that has it, else `venv` created
/// (if missing) and `package` installed into it from PyPI.
pub fn python_with(module: &str, package: &str, venv: &Path) -> Result<PathBuf> {
    let imports = |python: &Path| {
        Command::new(python)
            .args(["-c", &format!("import {module}")])
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    let in_venv = venv.join("bin/python");
    if imports(&in_venv) {
        return Ok(in_venv);
    }
    let system = PathBuf::from(std::env::var("PYTHON").unwrap_or_else(|_| "python3".into()));
    if imports(&system) {
        return Ok(system);
    }
    if !in_venv.exists() {
        run(Command::new(&system).args(["-m", "venv"]).arg(venv))?;
    }
    eprintln!("installing {package} into {} …", venv.display());
    run(Command::new(venv.join("bin/pip")).args(["install", "--quiet", package]))?;
    Ok(in_venv)
}
