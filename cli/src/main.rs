//! `psclab`: the PSC-ML Lab core on the command line, for batch work and benchmarks.

mod args;
mod commands;
mod output;
mod pool;

use anyhow::Result;
use args::{DataArgs, building_params, scenarios};
use clap::{Parser, Subcommand};
use commands::{experiment, fidelity, merge, milp, run, scenario, train};
use psc_core::{Cluster, Method};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "psclab",
    version,
    about = "PSC-ML Lab: heat-pump demand response, natively"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write one week of a scenario as the project's week CSV.
    Scenario(scenario::ScenarioArgs),
    /// Run controllers on one week and print the results.
    Run(run::RunArgs),
    /// Every evaluation building × heating week of some clusters: the `sweep` experiment preset with
    /// these clusters and methods, written like `psclab experiment` (records.csv, table2.csv, …).
    Sweep {
        /// Cluster(s): 25, 50, 80, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "50")]
        cluster: Vec<Cluster>,
        /// Methods, comma-separated; PSC-ML methods are trained as in `psclab experiment`.
        #[arg(long, default_value = "conventional,psc", value_delimiter = ',')]
        methods: Vec<Method>,
        /// Output directory for records.csv, table2.csv, summary.json, loss_curves.json, config.json.
        #[arg(long)]
        out: PathBuf,
        /// Threads (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// No progress lines on standard error.
        #[arg(long, short)]
        quiet: bool,
        #[command(flatten)]
        data: DataArgs,
    },
    /// Export week MILPs as MPS and solve MPS files.
    #[command(subcommand)]
    Milp(milp::MilpCommand),
    /// The paper's experiment protocol: train PSC-ML models and evaluate them on unseen weeks.
    Experiment(experiment::ExperimentArgs),
    /// Train a PSC-ML model on optimal schedules and write it as JSON (what the app's Train page does).
    Train(train::TrainArgs),
    /// Join the output directories of `experiment --shard K/N` into one experiment's outputs.
    Merge(merge::MergeArgs),
    /// How closely an experiment's run follows the paper's Table 2 week by week: r and MAPE of
    /// the weekly costs, r of the weekly savings, both averages (reads DIR/summary.json).
    Fidelity(fidelity::FidelityArgs),
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Scenario(args) => scenario::run(args),
        Command::Run(args) => run::run(args),
        Command::Sweep {
            cluster,
            methods,
            out,
            threads,
            quiet,
            data,
        } => sweep(cluster, methods, &out, threads, quiet, &data),
        Command::Milp(cmd) => milp::run(cmd),
        Command::Experiment(args) => experiment::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Train(args) => train::run(args),
        Command::Fidelity(args) => fidelity::run(args),
    }
}

/// The `sweep` preset with the clusters, methods, scenario and parameters of the command line. With
/// --params the clusters' building parameters come from the file (as in `run`).
fn sweep(
    clusters: Vec<Cluster>,
    methods: Vec<Method>,
    out: &std::path::Path,
    threads: Option<u16>,
    quiet: bool,
    data: &DataArgs,
) -> Result<()> {
    let mut config = psc_core::experiment::preset_or_error("sweep")?;
    config.clusters = clusters;
    config.methods = methods;
    let set = scenarios(data)?;
    config.scenario = set.config().clone();
    let params = config
        .clusters
        .iter()
        .map(|&c| Ok((c, building_params(data, Some(c))?)))
        .collect::<Result<std::collections::BTreeMap<_, _>>>()?;
    if let Some(p) = params.values().next() {
        config.end_of_week = p.end_of_week;
    }
    config.validate()?;
    let source = experiment::WithParams { set, params };
    experiment::run_config(&config, &source, out, threads, quiet)
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::scenario::PriceYear;

    #[test]
    fn the_price_year_is_an_option() {
        let args = |year: &str| {
            let a = ["psclab", "scenario", "--cluster", "50", "--week", "2"];
            let mut a: Vec<String> = a.iter().map(|s| s.to_string()).collect();
            if !year.is_empty() {
                a.extend(["--price-year".to_string(), year.to_string()]);
            }
            Cli::try_parse_from(a)
        };
        let Command::Scenario(scenario) = args("2024").unwrap().command else {
            panic!("expected the scenario command");
        };
        assert_eq!(scenario.data.price_year, Some(PriceYear::Y2024));
        let Command::Scenario(scenario) = args("").unwrap().command else {
            panic!("expected the scenario command");
        };
        assert_eq!(
            scenario.data.price_year, None,
            "the scenario's (default 2021)"
        );
        let err = args("2019")
            .err()
            .expect("2019 is no price year")
            .to_string();
        assert!(err.contains("2015, 2018, 2021, 2022, 2023, 2024"), "{err}");
    }

    #[test]
    fn methods_parse_with_a_helpful_error() {
        let Err(err) = Cli::try_parse_from(["psclab", "run", "--method", "cc", "--week", "2"])
        else {
            panic!("cc is not a method");
        };
        let err = err.to_string();
        assert!(
            err.contains("expected one of optimal, conventional"),
            "{err}"
        );
        let args = [
            "psclab",
            "run",
            "--method",
            "conventional,psc",
            "--cluster",
            "50",
            "--week",
            "2",
        ];
        let Command::Run(run) = Cli::try_parse_from(args).unwrap().command else {
            panic!("expected the run command");
        };
        assert_eq!(run.methods, vec![Method::Conventional, Method::Psc]);
    }

    #[test]
    fn the_command_line_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
