//! `psclab merge`: joins the output directories of `psclab experiment --shard K/N` into the files
//! one unsharded run writes. It reads the shard files the experiment command writes and hands the
//! outputs to the same writer, so a merged run and a whole run cannot differ in their files.

use super::experiment::{SHARD_FILE, Shard, write_results};
use crate::pool::Slice;
use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::experiment::{Experiment, ExperimentConfig};
use psc_core::scenario::ScenarioSet;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// `psclab merge`: joins the shards of one experiment into the outputs an unsharded run writes.
#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// The output directories of `psclab experiment --shard K/N`, one per shard, in any order.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Where to write records.csv, table2.csv, summary.json, loss_curves.json and config.json.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: MergeArgs) -> Result<()> {
    let started = Instant::now();
    let mut config: Option<ExperimentConfig> = None;
    let mut outputs = BTreeMap::new();
    let mut counts = Vec::new();
    for dir in &args.shards {
        let path = dir.join(SHARD_FILE);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {} (is it a shard directory?)", path.display()))?;
        let shard: Shard =
            serde_json::from_str(&text).with_context(|| format!("{}", path.display()))?;
        match &config {
            None => config = Some(shard.config.clone()),
            Some(c) if *c != shard.config => bail!(
                "{}: the shard belongs to another experiment (its config differs from the first shard's)",
                path.display()
            ),
            Some(_) => {}
        }
        let slice: Slice = shard
            .shard
            .parse()
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        counts.push(slice.count);
        for (index, output) in shard.outputs {
            if !slice.contains(index) || outputs.insert(index, output).is_some() {
                bail!("{}: task {index} is in more than one shard", path.display());
            }
        }
    }
    let Some(config) = config else {
        bail!("no shards given");
    };
    let scenarios = ScenarioSet::new(&config.scenario).context("building the scenario data")?;
    let tasks = Experiment::new(config.clone(), &scenarios)?.tasks().len();
    if let Some(missing) = (0..tasks).find(|i| !outputs.contains_key(i)) {
        let count = counts.first().copied().unwrap_or(1);
        bail!(
            "task {missing} is missing: give all {count} shards ({} given)",
            args.shards.len()
        );
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    write_results(&config, &scenarios, outputs, &args.out, started)
}
