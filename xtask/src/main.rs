//! `cargo xtask <command>`: the project's install, build, test and serve tasks in Rust, so that a
//! fresh Debian machine with rustup, cargo, Python and Node needs nothing else. The command line is
//! [`xtask::cli`]; add a command there and one arm in [`main`]'s match. The benchmarks and the data
//! converter link psc-core, so they live in xtask-bench (xtask/bench), which this runs with cargo:
//! `install`, `test`, `build` and `serve` never compile the core.

mod test;

use anyhow::Result;
use clap::Parser;
use std::process::ExitCode;
use xtask::cli::{Cli, Command, ServeArgs};
use xtask::cmd::{cmd, run_status};
use xtask::{serve, tools, web};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let name = cli.command.name();
    let result = match cli.command {
        Command::Serve(args) => serve_cli(&args),
        Command::Test(args) => test::run_cli(&args),
        Command::Install => tools::ensure_all(),
        Command::Build => tools::ensure_all().and_then(|()| web::build_release()),
        // The benchmarks time code, so theirs is a release build; the converter needs no speed.
        Command::Bench(_) => return xtask_bench(true),
        Command::Data(_) => return xtask_bench(false),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {name}: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Runs xtask-bench with this process's arguments (already checked by the same parser), with
/// cargo's build progress on the terminal (the first build of psc-core takes minutes), and exits
/// as it does (it reports its own errors).
fn xtask_bench(release: bool) -> ExitCode {
    let mut c = cmd("cargo");
    c.args(["run", "--package", "xtask-bench"]);
    if release {
        c.arg("--release");
    }
    c.arg("--").args(std::env::args_os().skip(1));
    match run_status(&mut c) {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(status) => ExitCode::from(status.code().map_or(1, |c| c.clamp(1, 255) as u8)),
        Err(e) => {
            eprintln!("xtask: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn serve_cli(args: &ServeArgs) -> Result<()> {
    if !args.no_build {
        tools::ensure_all()?;
        web::build_release()?;
    }
    let server = serve::StaticServer::bind(&format!("127.0.0.1:{}", args.port), &web::dist(), "/")?;
    println!(
        "serving {} at {} (Ctrl-C stops)",
        web::dist().display(),
        server.url()
    );
    server.serve_forever();
    Ok(())
}
