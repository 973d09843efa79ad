//! `cargo xtask bench app`: the release build's weight (raw and gzip), its first paint and time to
//! interactive on loopback, and optionally an experiment preset (Figure 1 at full scale with
//! `--figure1`) on the app's worker pool in headless Chromium.

use anyhow::{Result, bail};

use crate::cmd::{cmd, path_with_node_bin, run};
use crate::serve::StaticServer;
use crate::{tools, web};

pub fn run_cli(args: &[String]) -> Result<()> {
    const USAGE: &str = "bench app [--figure1 | --preset NAME] [--no-build]";
    let (mut build, mut preset) = (true, None::<String>);
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--no-build" => build = false,
            "--figure1" => preset = Some("figure1".into()),
            "--preset" => match args.next() {
                Some(name) if psc_core::experiment::preset(name).is_some() => {
                    preset = Some(name.clone())
                }
                Some(name) => bail!("unknown preset `{name}` ({USAGE})"),
                None => bail!("--preset needs a name ({USAGE})"),
            },
            other => bail!("unexpected argument `{other}` ({USAGE})"),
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
    if let Some(name) = preset {
        node.arg(format!("--preset={name}"));
    }
    run(&mut node)
}
