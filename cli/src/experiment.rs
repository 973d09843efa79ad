//! `psclab experiment`: runs an experiment preset or config natively and writes `records.csv`,
//! `table2.csv` (mean weekly cost per week and method) and JSON summaries into a directory.

use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::EndOfWeek;
use psc_core::experiment::{
    Experiment, ExperimentConfig, Flow, PRESETS, Progress, preset_or_error,
};
use psc_core::scenario::{PriceYear, ScenarioSet};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct ExperimentArgs {
    /// A named preset (`--list` shows them): smoke, table2, figure1, … and their `-small` versions.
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
    /// No progress lines on standard error.
    #[arg(long, short)]
    pub quiet: bool,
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
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let started = Instant::now();
    let scenarios = ScenarioSet::new(&config.scenario).context("building the scenario data")?;
    let clock_start = Instant::now();
    let mut experiment = Experiment::new(config.clone(), &scenarios)?
        .with_clock(move || clock_start.elapsed().as_secs_f64());
    let tasks = experiment.tasks().len();
    let quiet = args.quiet;
    let mut last_line = Instant::now();
    let mut progress = |p: &Progress| {
        // One line per task start and at most two per second within a task.
        if !quiet && (last_line.elapsed().as_secs_f64() > 0.5 || p.message.ends_with("done")) {
            last_line = Instant::now();
            eprintln!(
                "[{:5.1} % | task {}/{} | {:6.1} s] {}",
                100.0 * p.fraction,
                p.task + 1,
                p.tasks,
                started.elapsed().as_secs_f64(),
                p.message
            );
        }
        Flow::Continue
    };
    experiment.run(&mut progress)?;

    write_csv(&out.join("records.csv"), experiment.records())?;
    let summary = experiment.summary();
    write_csv(&out.join("table2.csv"), &summary.table2)?;
    write_json(&out.join("summary.json"), &summary)?;
    write_json(&out.join("config.json"), &config)?;
    write_json(&out.join("loss_curves.json"), &summary.loss_curves)?;

    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "{}: {} tasks, {} records, {} expert weeks solved, {:.1} s → {}",
        config.name,
        tasks,
        experiment.records().len(),
        experiment.cache().solved,
        started.elapsed().as_secs_f64(),
        out.display()
    )?;
    writeln!(
        stdout,
        "prices {}, end of week {}; savings are 1 − cost / reference cost (positive: cheaper), \
         on the total cost and on the heat pump's cost (HP)",
        config.scenario.price_year, config.end_of_week
    )?;
    writeln!(
        stdout,
        "{:>7} {:<12} {:<28} {:>6} {:>10} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9}",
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
            "{:>7} {:<12} {:<28} {:>6} {:>10.2} {:>9.3} {:>8.1} {:>8.2} {:>+9.1} {:>9} {:>9} {:>9} {:>9}",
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
    Ok(())
}

/// One row per item, with a header from the field names.
fn write_csv<T: serde::Serialize>(path: &std::path::Path, rows: &[T]) -> Result<()> {
    let mut writer =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    for row in rows {
        writer.serialize(row)?;
    }
    writer.flush()?;
    Ok(())
}

fn write_json(path: &std::path::Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
