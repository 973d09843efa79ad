//! `cargo xtask bench threads [--preset NAME] [--max N]`: `psclab experiment` on 1, 2, … N threads
//! (default: every core), the wall time, the speed-up over one thread measured in the same run, and
//! the efficiency (speed-up / threads), and where the threads' time went (the `time summed over
//! threads` line `psclab experiment` prints). It also checks that every run wrote the same records
//! but for the wall-clock column.

use anyhow::{Context, Result, bail};
use std::path::Path;
use std::time::Instant;

use xtask::cli::ThreadsArgs;
use xtask::cmd::{cmd, root, run};

pub fn run_bench(args: &ThreadsArgs) -> Result<()> {
    let preset = args.preset.as_str();
    let max = args
        .max
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    run(cmd("cargo").args(["build", "--release", "--quiet", "-p", "psclab-cli"]))?;
    let psclab = root().join("target/release/psclab");
    let out = root().join("target/bench-threads");
    let mut rows: Vec<(usize, f64, String)> = Vec::new();
    let mut reference: Option<Vec<String>> = None;
    for threads in 1..=max.max(1) {
        let dir = out.join(format!("{preset}-t{threads}"));
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let stdout = dir.join("stdout.txt");
        let started = Instant::now();
        run(cmd(psclab.to_str().unwrap_or("psclab"))
            .args([
                "experiment",
                "--preset",
                preset,
                "--threads",
                &threads.to_string(),
                "--quiet",
                "--out",
                dir.to_str().unwrap_or("."),
            ])
            .stdout(std::fs::File::create(&stdout)?))?;
        let seconds = started.elapsed().as_secs_f64();
        let printed = std::fs::read_to_string(&stdout)?;
        let split = printed
            .lines()
            .find_map(|l| l.strip_prefix("time summed over threads: "))
            .unwrap_or("-")
            .to_string();
        let records = records_without_clock(&dir)?;
        match &reference {
            None => reference = Some(records),
            Some(r) if *r != records => {
                bail!("{threads} threads wrote other records than 1 thread")
            }
            Some(_) => {}
        }
        rows.push((threads, seconds, split));
    }
    let one = rows.first().map_or(f64::NAN, |r| r.1);
    println!("`psclab experiment --preset {preset}`, records identical for every thread count:\n");
    println!(
        "| threads | wall time | speed-up vs 1 thread | efficiency | time summed over threads |"
    );
    println!("|---|---|---|---|---|");
    for (threads, seconds, split) in rows {
        let speedup = one / seconds;
        println!(
            "| {threads} | {seconds:.1} s | {speedup:.2} × | {:.0} % | {split} |",
            100.0 * speedup / threads as f64
        );
    }
    // Wall times mean little on a busy machine: say how busy it was.
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("\nload average at the end (1, 5, 15 min): {}", load.trim());
    }
    Ok(())
}

/// The records without the `training_seconds` column.
fn records_without_clock(dir: &Path) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("records.csv"))
        .with_context(|| format!("reading {}", dir.display()))?;
    let header: Vec<&str> = text.lines().next().unwrap_or("").split(',').collect();
    let clock = header.iter().position(|c| *c == "training_seconds");
    Ok(text
        .lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            if let Some(i) = clock.filter(|&i| i < cells.len()) {
                cells.remove(i);
            }
            cells.join(",")
        })
        .collect())
}
