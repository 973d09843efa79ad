//! The wasm half of the benchmarks: an ignored wasm-bindgen test of psc-core, built in release
//! and run in headless Chromium, reports its measurements as `BENCH <name> <value> …` lines
//! (`console_log!`), which are read back here.

use anyhow::{Context, Result, bail};
use std::collections::HashMap;
use std::process::Stdio;

use xtask::cmd::{cmd, root};

/// Runs the ignored test `test` of `core/tests/<file>.rs` in headless Chromium and returns its
/// `BENCH` lines as name → values (a repeated name keeps its last line). `envs` are set for the
/// build as well (a browser has no environment, so a test reads its settings with `option_env!`).
pub fn run_ignored(file: &str, test: &str, envs: &[(&str, String)]) -> Result<BenchLines> {
    println!(
        "wasm: building {file} (release) and running {test} in headless Chromium (minutes the first time)"
    );
    let mut c = cmd(&std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.env("WASM_BINDGEN_USE_BROWSER", "1")
        .args(["test", "--release", "-p", "psc-core"])
        .args(["--target", "wasm32-unknown-unknown", "--test", file])
        .args(["--", "--include-ignored", "--nocapture", test])
        // Compile progress goes to the terminal; the test's output is what is parsed.
        .stderr(Stdio::inherit());
    // The runner's default limit for the whole page is 20 s; a benchmark may take longer.
    if std::env::var_os("WASM_BINDGEN_TEST_TIMEOUT").is_none() {
        c.env("WASM_BINDGEN_TEST_TIMEOUT", "900");
    }
    for (k, v) in envs {
        c.env(k, v);
    }
    let out = c
        .output()
        .with_context(|| format!("running cargo test for wasm32 in {}", root().display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        bail!("the wasm benchmark failed ({}):\n{text}", out.status);
    }
    let lines = BenchLines::parse(&text);
    if lines.0.is_empty() {
        bail!("no `BENCH` line in the output of {test}:\n{text}");
    }
    Ok(lines)
}

/// The `BENCH name value …` lines of one run.
#[derive(Debug, Default)]
pub struct BenchLines(HashMap<String, Vec<f64>>);

impl BenchLines {
    /// Finds `BENCH ` anywhere in a line (the runner may prefix console output); values that do
    /// not parse as numbers end that line's list.
    pub fn parse(text: &str) -> Self {
        let mut map = HashMap::new();
        for line in text.lines() {
            let Some((_, rest)) = line.split_once("BENCH ") else {
                continue;
            };
            let mut parts = rest.split_whitespace();
            let Some(name) = parts.next() else { continue };
            let values = parts.map_while(|v| v.parse().ok()).collect();
            map.insert(name.to_string(), values);
        }
        BenchLines(map)
    }

    /// The values of `name`, if the test printed it.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.0.get(name).map(Vec::as_slice)
    }

    /// The first value of `name`, or an error that names what is missing.
    pub fn first(&self, name: &str) -> Result<f64> {
        self.get(name)
            .and_then(|v| v.first().copied())
            .with_context(|| format!("no `BENCH {name} <value>` line from the wasm test"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_prefixed_lines_and_keeps_the_last_of_a_name() {
        let text = "running 1 test\nlog: BENCH train_mlp 2.5\nBENCH c25_b0_w01 0.004 167.08797 x\n\
                    BENCH train_mlp 2.75\nBENCH\nnot a bench line\n";
        let b = BenchLines::parse(text);
        assert_eq!(b.first("train_mlp").unwrap(), 2.75);
        assert_eq!(b.get("c25_b0_w01").unwrap(), &[0.004, 167.08797]);
        assert!(b.get("BENCH").is_none());
        assert!(b.first("control_week").is_err());
    }
}
