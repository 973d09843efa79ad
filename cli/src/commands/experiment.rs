//! `psclab experiment`: runs an experiment preset or config natively and writes `records.csv`,
//! `table2.csv` (mean weekly cost per week and method) and JSON summaries into a directory, or with
//! `--shard K/N` one slice's outputs as `shard.json`, which `psclab merge` joins with the same writer.

use crate::pool::{Slice, run_tasks};
use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::experiment::{
    Experiment, ExperimentConfig, PRESETS, TaskOutput, TaskTimes, WeekSource, fidelity,
    is_table2_config, preset_or_error,
};
use psc_core::scenario::{PriceYear, ScenarioSet};
use psc_core::{EndOfWeek, Profile};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct ExperimentArgs {
    /// A named preset (`--list` shows them): smoke, table2, figure1, … and their `-small` versions;
    /// table2-calibrated and figure1-calibrated run under the scenario closest to the paper's weeks.
    #[arg(long, conflicts_with = "config")]
    pub preset: Option<String>,
    /// An experiment configuration in JSON (fields not given take the paper's defaults).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output directory for records.csv, table2.csv, summary.json, loss_curves.json, config.json.
    #[arg(long, required_unless_present_any = ["list", "print_config"])]
    pub out: Option<PathBuf>,
    /// List the presets and exit.
    #[arg(long)]
    pub list: bool,
    /// Print the resolved configuration as JSON and exit (a start for your own --config).
    #[arg(long)]
    pub print_config: bool,
    /// Override the seed of the preset or config.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the end of the week: free, valued or as-started (see `psclab run --help`).
    #[arg(long)]
    pub end_of_week: Option<EndOfWeek>,
    /// Override the price year of the scenario (2015, 2018, 2021–2024).
    #[arg(long)]
    pub price_year: Option<PriceYear>,
    /// Override the profile: paper (the paper's text) or authors-code (the authors' code where it
    /// differs; see `psclab run --help` and docs/fidelity.md).
    #[arg(long)]
    pub profile: Option<Profile>,
    /// No progress lines on standard error.
    #[arg(long, short)]
    pub quiet: bool,
    /// Threads to run the tasks on (default: all cores; 1 runs them one after another). The records
    /// are the same for any count, except the wall-clock column `training_seconds`.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Run only the K-th of N deterministic slices of the tasks (e.g. `--shard 2/3`, one per
    /// machine or array job) and write `shard.json`; `psclab merge` joins the shards into the files
    /// an unsharded run writes.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Slice>,
}

fn resolve(args: &ExperimentArgs) -> Result<ExperimentConfig> {
    let mut config = match (&args.preset, &args.config) {
        (Some(name), None) => preset_or_error(name)?,
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            ExperimentConfig::from_json(&text).with_context(|| format!("in {}", path.display()))?
        }
        (None, None) => bail!("give --preset NAME or --config FILE (see --list)"),
        (Some(_), Some(_)) => bail!("give either --preset or --config, not both"),
    };
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(end) = args.end_of_week {
        config.end_of_week = end;
    }
    if let Some(year) = args.price_year {
        config.scenario.price_year = year;
    }
    if let Some(profile) = args.profile {
        config.profile = profile;
    }
    config.validate()?;
    Ok(config)
}

pub fn run(args: ExperimentArgs) -> Result<()> {
    if args.list {
        for (name, what) in PRESETS {
            println!("{name:22} {what}");
        }
        return Ok(());
    }
    let config = resolve(&args)?;
    if args.print_config {
        println!("{}", config.to_json());
        return Ok(());
    }
    let Some(out) = args.out.clone() else {
        bail!("--out DIR is required");
    };
    let slice = args.shard.unwrap_or(Slice::ALL);
    if slice == Slice::ALL {
        let scenarios = ScenarioSet::new(&config.scenario).context("building the scenario data")?;
        return run_config(&config, &scenarios, &out, args.threads, args.quiet);
    }
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let started = Instant::now();
    let scenarios = ScenarioSet::new(&config.scenario).context("building the scenario data")?;
    let threads = args.threads.map_or_else(default_threads, usize::from);
    let outputs = run_tasks(&config, &scenarios, threads, slice, args.quiet)?;
    {
        let shard = Shard {
            config: config.clone(),
            shard: format!("{}/{}", slice.index + 1, slice.count),
            outputs: outputs.into_iter().collect(),
        };
        write_json(&out.join(SHARD_FILE), &shard)?;
        println!(
            "{}: shard {} ({} tasks) in {:.1} s → {}; join the shards with `psclab merge DIR… --out DIR`",
            config.name,
            shard.shard,
            shard.outputs.len(),
            started.elapsed().as_secs_f64(),
            out.join(SHARD_FILE).display()
        );
    }
    Ok(())
}

/// Runs a whole experiment on `threads` threads and writes its outputs into `out`.
pub fn run_config(
    config: &ExperimentConfig,
    source: &(impl WeekSource + Clone + Send + Sync),
    out: &std::path::Path,
    threads: Option<u16>,
    quiet: bool,
) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let started = Instant::now();
    let threads = threads.map_or_else(default_threads, usize::from);
    let outputs = run_tasks(config, source, threads, Slice::ALL, quiet)?;
    write_results(config, source, outputs, out, started)
}

/// The scenario weeks with building parameters per cluster from the command line (`--params`).
#[derive(Clone)]
pub struct WithParams {
    pub set: ScenarioSet,
    pub params: BTreeMap<psc_core::Cluster, psc_core::BuildingParams>,
}

impl WeekSource for WithParams {
    fn week(
        &self,
        cluster: psc_core::Cluster,
        building: usize,
        week: u32,
    ) -> std::result::Result<psc_core::Week, psc_core::scenario::ScenarioError> {
        WeekSource::week(&self.set, cluster, building, week)
    }

    fn params(&self, cluster: psc_core::Cluster, building: usize) -> psc_core::BuildingParams {
        self.params
            .get(&cluster)
            .cloned()
            .unwrap_or_else(|| self.set.params(cluster, building))
    }
}

/// What a shard writes: its tasks' outputs by task index, and the experiment they belong to.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub config: ExperimentConfig,
    pub shard: String,
    pub outputs: Vec<(usize, TaskOutput)>,
}

pub const SHARD_FILE: &str = "shard.json";

/// All cores by default (the tasks are independent; the records do not depend on the count).
pub(crate) fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A whole experiment's outputs, absorbed in task order and written ([`write_files`]).
pub struct Written<'a> {
    pub experiment: Experiment<'a>,
    pub summary: psc_core::experiment::Summary,
    /// Expert weeks solved over all tasks.
    pub solved: usize,
    /// Time summed over the tasks.
    pub times: TaskTimes,
}

/// Absorbs the task outputs in task order and writes records.csv, table2.csv, summary.json,
/// config.json and loss_curves.json into `out`.
pub fn write_files<'a>(
    config: &ExperimentConfig,
    scenarios: &'a dyn WeekSource,
    outputs: BTreeMap<usize, TaskOutput>,
    out: &std::path::Path,
) -> Result<Written<'a>> {
    let mut experiment = Experiment::new(config.clone(), scenarios)?;
    let solved: usize = outputs.values().map(|o| o.solved.len()).sum();
    let mut times = TaskTimes::default();
    for o in outputs.values() {
        times += o.times;
    }
    for output in outputs.into_values() {
        experiment.absorb(output);
    }
    write_csv(&out.join("records.csv"), experiment.records())?;
    let summary = experiment.summary();
    write_csv(&out.join("table2.csv"), &summary.table2)?;
    write_json(&out.join("summary.json"), &summary)?;
    write_json(&out.join("config.json"), &config)?;
    write_json(&out.join("loss_curves.json"), &summary.loss_curves)?;
    Ok(Written {
        experiment,
        summary,
        solved,
        times,
    })
}

/// Absorbs the task outputs in task order and writes the files and the summary table.
pub fn write_results(
    config: &ExperimentConfig,
    scenarios: &dyn WeekSource,
    outputs: BTreeMap<usize, TaskOutput>,
    out: &std::path::Path,
    started: Instant,
) -> Result<()> {
    let Written {
        experiment,
        summary,
        solved,
        times,
    } = write_files(config, scenarios, outputs, out)?;
    let tasks = experiment.tasks().len();

    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{}: {} tasks, {} records, {} expert weeks solved, {:.1} s → {}",
        config.name,
        tasks,
        experiment.records().len(),
        solved,
        started.elapsed().as_secs_f64(),
        out.display()
    )?;
    writeln!(stdout, "time summed over threads: {times}")?;
    writeln!(
        stdout,
        "prices {}, end of week {}; savings are 1 − cost / reference cost (positive: cheaper), \
         on the total cost and on the heat pump's cost (HP)",
        config.scenario.price_year, config.end_of_week
    )?;
    writeln!(
        stdout,
        "{:>7} {:<15} {:<28} {:>6} {:>10} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "cluster",
        "method",
        "variant",
        "weeks",
        "cost €",
        "K·h",
        "starts",
        "T_end °C",
        "Δheat kWh",
        "vs CC",
        "HP vs CC",
        "vs PSC",
        "HP vs PSC"
    )?;
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:+.2} %", 100.0 * v));
    for m in &summary.methods {
        writeln!(
            stdout,
            "{:>7} {:<15} {:<28} {:>6} {:>10.2} {:>9.3} {:>8.1} {:>8.2} {:>+9.1} {:>9} {:>9} {:>9} {:>9}",
            m.cluster.to_string(),
            m.method.name(),
            m.variant,
            m.weeks,
            m.mean_cost_eur,
            m.mean_comfort_kh,
            m.mean_starts,
            m.mean_t_end_c,
            m.mean_stored_heat_change_kwh,
            pct(m.improvement_vs_conventional),
            pct(m.hp_improvement_vs_conventional),
            pct(m.improvement_vs_psc),
            pct(m.hp_improvement_vs_psc)
        )?;
    }
    for note in experiment.notes() {
        writeln!(stdout, "note: {note}")?;
    }
    if is_table2_config(config) {
        match fidelity(&summary) {
            Ok(f) => super::fidelity::write_table(&mut stdout, &f)?,
            Err(e) => writeln!(stdout, "fidelity: {e}")?,
        }
    }
    Ok(())
}

/// One row per item, with a header from the field names (the core's CSV, as the app downloads it).
fn write_csv<T: serde::Serialize>(path: &std::path::Path, rows: &[T]) -> Result<()> {
    let text = psc_core::experiment::to_csv(rows)?;
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

fn write_json(path: &std::path::Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
