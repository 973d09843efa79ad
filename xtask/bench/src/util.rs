//! What the benchmarks share: the median and a Python for the reference solvers and trainers.

use anyhow::Result;
use std::path::{Path, PathBuf};
use std::process::Command;
use xtask::cmd::run;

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
