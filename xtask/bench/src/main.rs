//! xtask-bench: the benchmarks and the data converter of `cargo xtask`, which link psc-core. A
//! crate of their own, so that `cargo xtask install | test | build | serve` never compile the core.
//! `cargo xtask bench …` runs this as a release build and `cargo xtask data …` as a dev build, with
//! the same arguments (one parser: [`xtask::cli::BenchCli`]).

mod bench_app;
mod bench_learn;
mod bench_milp;
mod bench_mpc;
mod bench_threads;
mod data;
mod models;
mod paper_results;
mod util;
mod wasm_bench;

use anyhow::{Result, bail};
use clap::Parser;
use std::process::ExitCode;
use xtask::cli::{Bench, BenchCli, DataArgs};

fn main() -> ExitCode {
    let cli = BenchCli::parse();
    let name = match &cli {
        BenchCli::Bench(_) => "bench",
        BenchCli::Data(_) => "data",
    };
    let result = match cli {
        BenchCli::Bench(Bench::Milp(args)) => timed(|| bench_milp::run_bench(&args)),
        BenchCli::Bench(Bench::Learn(args)) => timed(|| bench_learn::run_bench(&args)),
        BenchCli::Bench(Bench::App(args)) => bench_app::run_bench(&args),
        BenchCli::Bench(Bench::Threads(args)) => bench_threads::run_bench(&args),
        BenchCli::Bench(Bench::Mpc(args)) => timed(|| bench_mpc::run_bench(&args)),
        BenchCli::Data(args) => data_cli(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {name}: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The benchmarks that time this binary's own code refuse a debug build, whose times mean nothing.
fn timed(bench: impl FnOnce() -> Result<()>) -> Result<()> {
    if cfg!(debug_assertions) {
        bail!("a debug build times nothing useful: run `cargo xtask bench …` (a release build)");
    }
    bench()
}

fn data_cli(args: &DataArgs) -> Result<()> {
    if args.models {
        for path in models::write_models(&models::default_models_dir())? {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    let shared = args.shared.clone().unwrap_or_else(data::default_shared_dir);
    if let Some(runs) = &args.experiments {
        let app_dir = paper_results::default_app_dir();
        for path in paper_results::write_precomputed(&shared, runs, &app_dir)? {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    for path in data::convert(&shared, &data::default_out_dir())? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
