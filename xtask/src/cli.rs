//! The command line of `cargo xtask`, with clap. The benchmark and data commands are declared here
//! too, so that their `--help` and argument errors come at once, without building psc-core; `cargo
//! xtask` then hands the same arguments to xtask-bench, which parses them with [`BenchCli`].
//! Values whose meaning belongs to psc-core (clusters, end of the week, experts, presets) are
//! checked there, by psc-core's own parsers.

use clap::builder::RangedU64ValueParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "cargo xtask",
    bin_name = "cargo xtask",
    about = "Build, test, serve, data conversion and benchmarks of PSC-ML Lab",
    arg_required_else_help = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Install what is missing, trunk release build, serve dist/ on 127.0.0.1:8080
    Serve(ServeArgs),
    /// Install, fmt, clippy, native tests, wasm tests, release build, browser test
    Test(TestArgs),
    /// Only install the missing tools (wasm target, chromium, npm tools, wasm-bindgen, trunk)
    Install,
    /// Only the trunk release build (prints the wasm sizes)
    Build,
    /// Regenerate core/assets from DIR/data (runs xtask-bench, which links psc-core)
    Data(DataArgs),
    /// Benchmarks (run xtask-bench: a release build that links psc-core)
    #[command(subcommand)]
    Bench(Bench),
}

impl Command {
    /// The command's name, for error messages.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Serve(_) => "serve",
            Command::Test(_) => "test",
            Command::Install => "install",
            Command::Build => "build",
            Command::Data(_) => "data",
            Command::Bench(_) => "bench",
        }
    }
}

#[derive(Args, Debug)]
pub struct ServeArgs {
    /// The port on 127.0.0.1
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Serve dist/ as it is (no installs, no trunk build)
    #[arg(long)]
    pub no_build: bool,
}

#[derive(Args, Debug)]
pub struct TestArgs {
    /// fmt, clippy and native tests only (no installs, no browser)
    #[arg(long, conflicts_with = "steps")]
    pub quick: bool,
    /// Only these steps, comma-separated (run in the canonical order whatever the order given)
    #[arg(long, value_delimiter = ',', value_name = "STEP,...")]
    pub steps: Vec<Step>,
}

/// The steps of `cargo xtask test`, in running order.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Step {
    Install,
    Fmt,
    Clippy,
    Native,
    Wasm,
    Build,
    E2e,
}

impl Step {
    pub fn name(self) -> &'static str {
        match self {
            Step::Install => "install",
            Step::Fmt => "fmt",
            Step::Clippy => "clippy",
            Step::Native => "native",
            Step::Wasm => "wasm",
            Step::Build => "build",
            Step::E2e => "e2e",
        }
    }
}

impl TestArgs {
    /// The selected steps in running order: all by default, `--quick` the native ones.
    pub fn selected(&self) -> Vec<Step> {
        if self.quick {
            return vec![Step::Fmt, Step::Clippy, Step::Native];
        }
        if self.steps.is_empty() {
            return Step::value_variants().to_vec();
        }
        let mut steps = self.steps.clone();
        steps.sort();
        steps.dedup();
        steps
    }
}

#[derive(Args, Debug)]
pub struct DataArgs {
    /// The folder that holds data/ (default: ../shared beside the workspace)
    #[arg(long, value_name = "DIR")]
    pub shared: Option<PathBuf>,
    /// Instead of the assets, train the PSC-ANN models the app ships (app/models/, seeded)
    #[arg(long, conflicts_with = "experiments")]
    pub models: bool,
    /// Instead of the assets, join the table2 and figure1 runs in DIR (DIR/table2, DIR/figure1 from
    /// `psclab experiment`) with the paper's numbers into app/paper_comparison.json, and the
    /// figure1-YYYY runs (DIR/figure1-2015, …) into app/price_years.json
    #[arg(long, value_name = "DIR")]
    pub experiments: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum Bench {
    /// Our week solver vs HiGHS (highspy in a venv), native and in headless Chromium
    Milp(MilpArgs),
    /// MLP training natively, in headless Chromium and with PyTorch; control time
    Learn(LearnArgs),
    /// First paint, interactive, wasm sizes; Figure 1 at full scale in the worker pool
    App(AppArgs),
    /// psclab experiment on 1..N threads: speed-up and efficiency
    Threads(ThreadsArgs),
    /// Model-predictive control's time per week against optimal control's, native and in Chromium
    Mpc(MpcArgs),
}

#[derive(Args, Debug)]
pub struct MpcArgs {
    /// Clusters in kWh/(m²·a), comma-separated (default: all)
    #[arg(long, value_delimiter = ',', value_name = "25,50,80")]
    pub clusters: Vec<u32>,
    /// Heating weeks, comma-separated (default: 2,6)
    #[arg(long, value_delimiter = ',', value_name = "2,6")]
    pub weeks: Vec<u32>,
    /// Skip the headless-Chromium run
    #[arg(long)]
    pub no_wasm: bool,
}

#[derive(Args, Debug)]
pub struct MilpArgs {
    /// The weeks of core/tests/data/milp/fixtures instead of the scenario's (no wasm column)
    #[arg(long)]
    pub fixtures: bool,
    /// Fixture weeks from another directory with an index.json (implies --fixtures)
    #[arg(long, value_name = "DIR")]
    pub fixtures_dir: Option<PathBuf>,
    /// Clusters in kWh/(m²·a), comma-separated (default: all)
    #[arg(long, value_delimiter = ',', value_name = "25,50,80")]
    pub clusters: Vec<u32>,
    /// Weeks of the year, comma-separated (default: the 26 heating weeks)
    #[arg(long, value_delimiter = ',', value_name = "1,2,...")]
    pub weeks: Vec<u32>,
    /// The building of each cluster
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub building: usize,
    /// The end-of-week condition: free, valued or as-started
    #[arg(long, value_name = "MODE", default_value = "free")]
    pub end_of_week: String,
    /// The relative MIP gap of both solvers
    #[arg(long, value_name = "G", default_value_t = 1e-6)]
    pub rel_gap: f64,
    /// HiGHS's time limit per week in seconds
    #[arg(long, value_name = "S", default_value_t = 600.0)]
    pub time_limit: f64,
    /// Native and wasm times are the fastest of N solves
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub repeat: usize,
    /// Skip HiGHS (no venv, no Python)
    #[arg(long)]
    pub no_highs: bool,
    /// Skip the headless-Chromium run (it builds psc-core for wasm32 in release)
    #[arg(long)]
    pub no_wasm: bool,
    /// Also write the table to FILE
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct LearnArgs {
    /// The expert whose trajectories are the training data: optimal or psc
    #[arg(long, default_value = "optimal")]
    pub expert: String,
    /// Times are the median of N runs
    #[arg(long, value_name = "N", default_value_t = 3,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    pub repeat: usize,
    /// Skip the headless-Chromium run
    #[arg(long)]
    pub no_wasm: bool,
    /// Skip the PyTorch comparison (no venv, no Python)
    #[arg(long)]
    pub no_pytorch: bool,
}

#[derive(Args, Debug)]
pub struct AppArgs {
    /// Also run Figure 1 at full scale in the worker pool (= --preset figure1)
    #[arg(long, conflicts_with = "preset")]
    pub figure1: bool,
    /// Also run this experiment preset in the worker pool
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Measure dist/ as it is (no trunk build)
    #[arg(long)]
    pub no_build: bool,
}

#[derive(Args, Debug)]
pub struct ThreadsArgs {
    /// The experiment preset
    #[arg(long, value_name = "NAME", default_value = "table2-small")]
    pub preset: String,
    /// The largest thread count (default: the machine's cores)
    #[arg(long, value_name = "N")]
    pub max: Option<usize>,
}

/// The command line of xtask-bench: the same words as `cargo xtask bench …` and `cargo xtask data …`.
#[derive(Parser, Debug)]
#[command(
    name = "xtask-bench",
    about = "PSC-ML Lab's benchmarks and data converter (run through `cargo xtask`)"
)]
pub enum BenchCli {
    #[command(subcommand)]
    Bench(Bench),
    Data(DataArgs),
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("cargo xtask").chain(args.iter().copied()))
    }

    #[test]
    fn the_command_lines_are_consistent() {
        Cli::command().debug_assert();
        BenchCli::command().debug_assert();
    }

    #[test]
    fn steps_keep_the_canonical_order_and_unknown_ones_are_refused() {
        let Command::Test(t) = parse(&["test", "--steps", "native,fmt,fmt"])
            .unwrap()
            .command
        else {
            panic!("not test");
        };
        assert_eq!(t.selected(), [Step::Fmt, Step::Native]);
        let Command::Test(t) = parse(&["test"]).unwrap().command else {
            panic!("not test");
        };
        assert_eq!(t.selected().len(), 7);
        let err = parse(&["test", "--steps", "fmt,nope"]).unwrap_err();
        assert!(err.to_string().contains("nope"), "{err}");
        assert!(parse(&["test", "--quick", "--steps", "fmt"]).is_err());
    }

    #[test]
    fn bench_flags_parse_as_before() {
        let cli = parse(&[
            "bench",
            "milp",
            "--clusters",
            "25,80",
            "--weeks",
            "2,6",
            "--end-of-week",
            "valued",
            "--no-wasm",
        ])
        .unwrap();
        let Command::Bench(Bench::Milp(m)) = cli.command else {
            panic!("not bench milp");
        };
        assert_eq!((m.clusters, m.weeks), (vec![25, 80], vec![2, 6]));
        assert_eq!(m.end_of_week, "valued");
        assert!(m.no_wasm && !m.no_highs && m.repeat == 5 && m.rel_gap == 1e-6);
        assert!(parse(&["bench", "learn", "--repeat", "0"]).is_err());
        assert!(parse(&["bench", "app", "--figure1", "--preset", "x"]).is_err());
        // xtask-bench takes the same words.
        let b = BenchCli::try_parse_from(["xtask-bench", "data", "--shared", "/d"]).unwrap();
        assert!(matches!(
            b,
            BenchCli::Data(DataArgs {
                shared: Some(_),
                models: false,
                experiments: None
            })
        ));
        let b = BenchCli::try_parse_from(["xtask-bench", "data", "--models"]).unwrap();
        assert!(matches!(b, BenchCli::Data(DataArgs { models: true, .. })));
    }
}
