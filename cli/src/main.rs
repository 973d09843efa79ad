//! `psclab`: the PSC-ML Lab core on the command line, for batch work and benchmarks.
//!
//! This file only defines the command line and dispatches: each command's arguments and logic live
//! in `commands/`, what several commands share in `args.rs`, printing in `output.rs` and the
//! experiment's threads in `pool.rs`. None of them imports from here.

mod args;
mod commands;
mod output;
mod pool;

use anyhow::Result;
use clap::{Parser, Subcommand};
use commands::{experiment, fidelity, merge, milp, run, scenario, study, sweep, train};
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
    Sweep(sweep::SweepArgs),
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
    /// The `table2` preset (optimal, conventional, PSC; PSC-ANN with --psc-ann) once per named
    /// scenario variant, and one table of each variant's fidelity to the paper's Table 2.
    FidelityStudy(study::FidelityStudyArgs),
}

fn main() -> ExitCode {
    match dispatch(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

/// One function per command, each in its module under `commands/`.
fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Scenario(args) => scenario::run(args),
        Command::Run(args) => run::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Milp(cmd) => milp::run(cmd),
        Command::Experiment(args) => experiment::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Train(args) => train::run(args),
        Command::Fidelity(args) => fidelity::run(args),
        Command::FidelityStudy(args) => study::run(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::Method;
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
