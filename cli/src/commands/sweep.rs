//! `psclab sweep`: every evaluation building × heating week of some clusters, as the `sweep`
//! experiment preset with the command line's clusters, methods, scenario and parameters, run and
//! written by the experiment command's runner (records.csv, table2.csv, …).

use super::experiment::{WithParams, run_config};
use crate::args::{DataArgs, building_params, scenarios};
use anyhow::Result;
use clap::Args;
use psc_core::{Cluster, Method};
use std::path::PathBuf;

#[derive(Args)]
pub struct SweepArgs {
    /// Cluster(s): 25, 50, 80, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "50")]
    pub cluster: Vec<Cluster>,
    /// Methods, comma-separated; PSC-ML methods are trained as in `psclab experiment`.
    #[arg(long, default_value = "conventional,psc", value_delimiter = ',')]
    pub methods: Vec<Method>,
    /// Output directory for records.csv, table2.csv, summary.json, loss_curves.json, config.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// No progress lines on standard error.
    #[arg(long, short)]
    pub quiet: bool,
    #[command(flatten)]
    pub data: DataArgs,
}

/// The `sweep` preset with the clusters, methods, scenario and parameters of the command line. With
/// --params the clusters' building parameters come from the file (as in `run`).
pub fn run(args: SweepArgs) -> Result<()> {
    let SweepArgs {
        cluster: clusters,
        methods,
        out,
        threads,
        quiet,
        data,
    } = args;
    let mut config = psc_core::experiment::preset_or_error("sweep")?;
    config.clusters = clusters;
    config.methods = methods;
    let set = scenarios(&data)?;
    config.scenario = set.config().clone();
    let params = config
        .clusters
        .iter()
        .map(|&c| Ok((c, building_params(&data, Some(c))?)))
        .collect::<Result<std::collections::BTreeMap<_, _>>>()?;
    if let Some(p) = params.values().next() {
        config.end_of_week = p.end_of_week;
    }
    config.validate()?;
    let source = WithParams { set, params };
    run_config(&config, &source, &out, threads, quiet)
}
