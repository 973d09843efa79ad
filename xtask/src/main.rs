//! `cargo xtask <command>`: the project's build, test and serve tasks in Rust, so that a fresh Debian
//! machine with rustup, cargo, Python and Node needs nothing else. Add a command with a `mod` line and
//! one arm in [`main`]'s match.

mod bench_app;
mod bench_learn;
mod bench_milp;
mod bench_threads;
mod cmd;
mod data;
mod serve;
mod test;
mod tools;
mod wasm_bench;
mod web;

use anyhow::{Result, bail};
use std::process::ExitCode;

const HELP: &str = "usage: cargo xtask <command>
  serve [--port N] [--no-build]   install what is missing, trunk release build, serve dist/ on 127.0.0.1:8080
  test [--quick | --steps S,...]  install, fmt, clippy, native tests, wasm tests, release build, browser test
  install                         only install the missing tools (wasm target, chromium, npm tools, wasm-bindgen, trunk)
  build                           only the trunk release build (prints the wasm sizes)
  data [--shared DIR]             regenerate core/assets from DIR/data (default ../shared)
  bench milp [...]                our week solver vs HiGHS (highspy in a venv), native and in headless Chromium; `bench milp --help`
  bench learn [...]               MLP training natively, in headless Chromium and with PyTorch; control time
  bench app [--figure1] [--no-build]  first paint, interactive, wasm sizes; Figure 1 at full scale in the worker pool
  bench threads [--preset NAME] [--max N]  psclab experiment on 1..N threads: speed-up and efficiency";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (command, rest) = match args.split_first() {
        Some((c, rest)) => (c.as_str(), rest),
        None => ("help", &[][..]),
    };
    let result = match command {
        "serve" => serve_cli(rest),
        "bench" if rest.first().is_some_and(|w| w == "learn") => bench_learn::run_cli(&rest[1..]),
        "bench" if rest.first().is_some_and(|w| w == "app") => bench_app::run_cli(&rest[1..]),
        "bench" if rest.first().is_some_and(|w| w == "threads") => {
            bench_threads::run_cli(&rest[1..])
        }
        "bench" => bench_milp::run_cli(rest),
        "test" => test::run_cli(rest),
        "install" => tools::ensure_all(),
        "build" => tools::ensure_all().and_then(|()| web::build_release()),
        "data" => data_cli(rest),
        "help" | "--help" | "-h" => {
            println!("{HELP}");
            Ok(())
        }
        other => Err(anyhow::anyhow!("unknown command `{other}`\n{HELP}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {command}: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn data_cli(args: &[String]) -> Result<()> {
    let mut shared = data::default_shared_dir();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--shared" => match it.next() {
                Some(dir) => shared = std::path::PathBuf::from(dir),
                None => bail!("--shared needs a directory"),
            },
            other => bail!("unexpected argument `{other}`\n{HELP}"),
        }
    }
    for path in data::convert(&shared, &data::default_out_dir())? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn serve_cli(args: &[String]) -> Result<()> {
    let mut port = 8080u16;
    let mut build = true;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--port" => {
                port = match it.next().map(|p| p.parse()) {
                    Some(Ok(p)) => p,
                    _ => bail!("--port needs a number"),
                }
            }
            "--no-build" => build = false,
            other => bail!("unexpected argument `{other}`\n{HELP}"),
        }
    }
    if build {
        tools::ensure_all()?;
        web::build_release()?;
    }
    let server = serve::StaticServer::bind(&format!("127.0.0.1:{port}"), &web::dist(), "/")?;
    println!(
        "serving {} at {} (Ctrl-C stops)",
        web::dist().display(),
        server.url()
    );
    server.serve_forever();
    Ok(())
}
