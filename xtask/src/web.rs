//! The release build of the browser app with trunk, and what it weighs.

use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::cmd::{cmd, path_with_node_bin, root, run};

/// The directory trunk writes (Trunk.toml `dist`).
pub fn dist() -> PathBuf {
    root().join("dist")
}

/// `trunk build --release` with npm's wasm-opt first on PATH, then the service worker's precache
/// list ([`write_precache`]), then prints the sizes.
pub fn build_release() -> Result<()> {
    run(cmd("trunk")
        .args(["build", "--release"])
        .env("PATH", path_with_node_bin()))?;
    let precache = write_precache(&dist())?;
    println!(
        "precache: {} files, version {}",
        precache.files.len(),
        precache.version
    );
    print_sizes(&dist())
}

/// The service worker in dist/ (public/sw.js, copied by trunk).
const SERVICE_WORKER: &str = "sw.js";
/// The line of public/sw.js that [`write_precache`] replaces.
const PRECACHE_MARKER: &str = "const PRECACHE = { version: 'dev', files: [] };";

/// What the service worker stores on install: every file of the build and a version that changes
/// whenever any of them does.
#[derive(Debug, PartialEq, Eq)]
pub struct Precache {
    /// Paths relative to dist/ with `/`, sorted; the service worker itself is not among them.
    pub files: Vec<String>,
    /// FNV-1a (64 bit, hex) over every file's path and bytes: the name of the cache.
    pub version: String,
}

impl Precache {
    /// The build in `dir`.
    pub fn of(dir: &Path) -> Result<Self> {
        let mut files = Vec::new();
        list_files(dir, dir, &mut files)?;
        files.retain(|f| f != SERVICE_WORKER);
        files.sort();
        let mut hash = Fnv1a::new();
        for file in &files {
            hash.write(file.as_bytes());
            hash.write(&[0]);
            let bytes = std::fs::read(dir.join(file))
                .with_context(|| format!("reading {}/{file}", dir.display()))?;
            hash.write(&(bytes.len() as u64).to_le_bytes());
            hash.write(&bytes);
        }
        Ok(Self {
            files,
            version: format!("{:016x}", hash.0),
        })
    }

    /// The JavaScript line that stands for [`PRECACHE_MARKER`] in the built service worker.
    fn to_js(&self) -> String {
        let value = serde_json::json!({ "version": self.version, "files": self.files });
        format!("const PRECACHE = {value};")
    }
}

/// Writes the build's file list into dist/sw.js (where public/sw.js has [`PRECACHE_MARKER`]), so
/// the service worker precaches the whole build, trunk's hashed names and the Web Worker's files
/// included, and a changed sw.js makes the browser install the new build.
pub fn write_precache(dir: &Path) -> Result<Precache> {
    let sw = dir.join(SERVICE_WORKER);
    let source =
        std::fs::read_to_string(&sw).with_context(|| format!("reading {}", sw.display()))?;
    if source.matches(PRECACHE_MARKER).count() != 1 {
        bail!(
            "{} must hold the line `{PRECACHE_MARKER}` once (public/sw.js)",
            sw.display()
        );
    }
    let precache = Precache::of(dir)?;
    std::fs::write(&sw, source.replace(PRECACHE_MARKER, &precache.to_js()))
        .with_context(|| format!("writing {}", sw.display()))?;
    Ok(precache)
}

/// Every file under `dir`, as paths relative to `root` with `/`.
fn list_files(root: &Path, dir: &Path, out: &mut Vec<String>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            list_files(root, &path, out)?;
        } else {
            let relative = path.strip_prefix(root).unwrap_or(&path);
            let parts: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            out.push(parts.join("/"));
        }
    }
    Ok(())
}

/// 64-bit FNV-1a: stable across Rust versions and machines (std's hasher is not), enough to tell
/// builds apart.
struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// The shipped models in dist/ (index.html copies `app/models/` there): not part of the page's
/// wasm, the week explorer fetches the one it needs.
pub const MODELS_DIR: &str = "models";

/// Raw and gzip (level 9) sizes of the wasm and JS files in `dir` (what every visit loads), then
/// of the model files in `dir/models/`, fetched on demand.
pub fn print_sizes(dir: &Path) -> Result<()> {
    let is_code = |p: &Path| matches!(p.extension().and_then(|e| e.to_str()), Some("wasm" | "js"));
    print_size_list(&files_in(dir, is_code)?, "total wasm+js")?;
    let models = dir.join(MODELS_DIR);
    if models.is_dir() {
        let files = files_in(&models, |p| p.extension().is_some_and(|e| e == "json"))?;
        print_size_list(&files, "total models/, fetched on demand")?;
    }
    Ok(())
}

/// The files directly in `dir` that `keep` accepts, sorted.
fn files_in(dir: &Path, keep: impl Fn(&Path) -> bool) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && keep(p))
        .collect();
    files.sort();
    Ok(files)
}

/// One `size:` line per file and one for their sum, named `total`.
fn print_size_list(files: &[PathBuf], total: &str) -> Result<()> {
    let (mut raw_total, mut gz_total) = (0, 0);
    for file in files {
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
    println!("size: {raw_total:>10} B raw {gz_total:>10} B gzip  {total}");
    Ok(())
}

fn gzip_len(bytes: &[u8]) -> Result<usize> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    enc.write_all(bytes)?;
    Ok(enc.finish()?.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory under the target dir (no temp-dir crate in xtask).
    fn scratch(name: &str) -> PathBuf {
        let dir = root().join("target").join("xtask-tests").join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("snippets")).unwrap();
        dir
    }

    #[test]
    fn fnv1a_matches_the_reference_values() {
        let hash = |text: &str| {
            let mut h = Fnv1a::new();
            h.write(text.as_bytes());
            h.0
        };
        assert_eq!(hash(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(hash("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(hash("foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn the_service_worker_gets_every_file_and_a_version_that_follows_them() {
        let dir = scratch("precache");
        let public_sw =
            std::fs::read_to_string(root().join("public").join(SERVICE_WORKER)).unwrap();
        std::fs::write(dir.join(SERVICE_WORKER), &public_sw).unwrap();
        std::fs::write(dir.join("index.html"), "<html></html>").unwrap();
        std::fs::write(dir.join("psc-app-1a2b_bg.wasm"), [0u8, 97, 115, 109]).unwrap();
        std::fs::write(dir.join("psc-worker_loader.js"), "importScripts()").unwrap();
        std::fs::write(dir.join("snippets").join("a.js"), "x").unwrap();
        let first = write_precache(&dir).unwrap();
        assert_eq!(
            first.files,
            [
                "index.html",
                "psc-app-1a2b_bg.wasm",
                "psc-worker_loader.js",
                "snippets/a.js"
            ]
        );
        let written = std::fs::read_to_string(dir.join(SERVICE_WORKER)).unwrap();
        assert!(!written.contains(PRECACHE_MARKER));
        assert!(written.contains(&format!(
            "const PRECACHE = {{\"files\":[\"index.html\",\"psc-app-1a2b_bg.wasm\",\"psc-worker_loader.js\",\"snippets/a.js\"],\"version\":\"{}\"}};",
            first.version
        )));
        // Written once: a second run finds no marker and says so.
        let err = write_precache(&dir).unwrap_err().to_string();
        assert!(err.contains("must hold the line"), "{err}");
        // One changed byte in an unhashed file is a new version.
        std::fs::write(dir.join("psc-worker_loader.js"), "importScripts(1)").unwrap();
        let second = Precache::of(&dir).unwrap();
        assert_eq!(second.files, first.files);
        assert_ne!(second.version, first.version);
    }
}
