//! The release build of the browser app with trunk, and what it weighs.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::cmd::{cmd, path_with_node_bin, root, run};

/// The directory trunk writes (Trunk.toml `dist`).
pub fn dist() -> PathBuf {
    root().join("dist")
}

/// `trunk build --release` with npm's wasm-opt first on PATH, then prints the sizes.
pub fn build_release() -> Result<()> {
    run(cmd("trunk")
        .args(["build", "--release"])
        .env("PATH", path_with_node_bin()))?;
    print_sizes(&dist())
}

/// Raw and gzip (level 9) sizes of the wasm and JS files in `dir`.
pub fn print_sizes(dir: &Path) -> Result<()> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("wasm" | "js")))
        .collect();
    files.sort();
    let (mut raw_total, mut gz_total) = (0, 0);
    for file in &files {
        let bytes = std::fs::read(file)?;
        let gz = gzip_len(&bytes)?;
        raw_total += bytes.len();
        gz_total += gz;
        println!(
            "size: {:>10} B raw {:>10} B gzip  {}",
            bytes.len(),
            gz,
            file.file_name().unwrap_or_default().to_string_lossy()
        );
    }
    println!("size: {raw_total:>10} B raw {gz_total:>10} B gzip  total wasm+js");
    Ok(())
}

fn gzip_len(bytes: &[u8]) -> Result<usize> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    enc.write_all(bytes)?;
    Ok(enc.finish()?.len())
}
