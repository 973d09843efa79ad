//! `cargo xtask bench app`: the release build's weight (raw and gzip), its first paint and time to
//! interactive on loopback, and optionally an experiment preset (Figure 1 at full scale with
//! `--figure1`) on the app's worker pool in headless Chromium.

use anyhow::Result;
use xtask::cli::AppArgs;
use xtask::cmd::{cmd, path_with_node_bin, run};
use xtask::serve::StaticServer;
use xtask::{tools, web};

pub fn run_bench(args: &AppArgs) -> Result<()> {
    let preset = if args.figure1 {
        Some("figure1")
    } else {
        args.preset.as_deref()
    };
    if let Some(name) = preset {
        psc_core::experiment::preset_or_error(name)?;
    }
    tools::ensure_all()?;
    if !args.no_build {
        web::build_release()?;
    } else {
        web::print_sizes(&web::dist())?;
    }
    let url = StaticServer::bind("127.0.0.1:0", &web::dist(), "/")?.spawn();
    let mut node = cmd("node");
    node.arg("tests/bench-app.mjs")
        .arg(&url)
        .env("CHROMIUM", tools::CHROMIUM)
        .env("PATH", path_with_node_bin());
    if let Some(name) = preset {
        node.arg(format!("--preset={name}"));
    }
    run(&mut node)
}
