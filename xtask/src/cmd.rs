//! Running external commands with echo and clear errors, and the workspace paths.

use anyhow::{Context, Result, bail};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus};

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
    let status = run_status(c)?;
    if !status.success() {
        bail!("`{}` failed with {status}", describe(c));
    }
    Ok(())
}

/// Runs with inherited stdio and returns how it ended; fails only if it cannot start.
pub fn run_status(c: &mut Command) -> Result<ExitStatus> {
    let line = describe(c);
    println!("$ {line}");
    c.status().with_context(|| format!("cannot start `{line}`"))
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
