//! `cargo xtask bench app`: the release build's weight (raw and gzip), its first paint and time to
//! interactive on loopback, and optionally the Figure 1 preset at full scale in headless Chromium.

use anyhow::{Result, bail};

use crate::cmd::{cmd, path_with_node_bin, run};
use crate::serve::StaticServer;
use crate::{tools, web};

pub fn run_cli(args: &[String]) -> Result<()> {
    let (mut build, mut figure1) = (true, false);
    for arg in args {
        match arg.as_str() {
            "--no-build" => build = false,
            "--figure1" => figure1 = true,
            other => bail!("unexpected argument `{other}` (bench app [--figure1] [--no-build])"),
        }
    }
    tools::ensure_all()?;
    if build {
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
    if figure1 {
        node.arg("--figure1");
    }
    run(&mut node)
}
