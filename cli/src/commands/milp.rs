//! `psclab milp …`: a week's optimal-control MILP as MPS (for checking with any other solver), and
//! the generic MILP solver on any MPS file.

use anyhow::{Context, Result, bail};
use clap::Subcommand;
use psc_core::milp::{self, Settings, mps, week_dp};
use psc_core::milp::{WeekCoefficients, WeekModel, WeekOptions};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, EndOfWeek, Week};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Subcommand, Debug, Clone)]
pub enum MilpCommand {
    /// Write one week's MILP (docs/model.md §9.1) as free MPS.
    Export {
        /// Cluster by specific demand: 25, 50 or 80 kWh/(m²·a) (sets the heat pump size).
        #[arg(long)]
        cluster: Cluster,
        /// 0 = training building, 1–20 = evaluation buildings.
        #[arg(long, default_value_t = 0)]
        building: usize,
        /// Heating week in the paper's numbering (1–12, 39–52); not needed with --csv.
        #[arg(long, required_unless_present = "csv")]
        week: Option<u32>,
        /// Read the week from a CSV (columns price_ct_kwh, t_out_c, q_heat_w, p_el_w by name)
        /// instead of the scenario.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Output file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// End of the week: free (the paper), valued (the heat left is worth the week's heat price,
        /// a linear term on T_end) or as-started (T_end ≥ T_start).
        #[arg(long, default_value_t = EndOfWeek::Free)]
        end_of_week: EndOfWeek,
        /// Soft comfort: penalty in € per K·h below T_min instead of a hard bound.
        #[arg(long)]
        soft_comfort: Option<f64>,
        /// Override the start budget of the week.
        #[arg(long)]
        max_starts: Option<u32>,
        /// Also solve the week exactly (dynamic program) and report on standard error.
        #[arg(long)]
        solve: bool,
    },
    /// Solve an MPS file (fixed or free) with the branch-and-bound.
    Solve {
        file: PathBuf,
        /// Print a JSON object (status, objective, bound, gap, nodes, seconds).
        #[arg(long)]
        json: bool,
        /// Stop after this many seconds with the best solution and bound so far.
        #[arg(long)]
        time_limit: Option<f64>,
        #[arg(long)]
        node_limit: Option<u64>,
        /// Relative gap at which the search stops.
        #[arg(long, default_value_t = 1e-6)]
        rel_gap: f64,
    },
}

pub fn run(cmd: MilpCommand) -> Result<()> {
    match cmd {
        MilpCommand::Export {
            cluster,
            building,
            week,
            csv,
            out,
            end_of_week,
            soft_comfort,
            max_starts,
            solve,
        } => {
            let mut params = BuildingParams::for_cluster(cluster);
            params.end_of_week = end_of_week;
            if let Some(k) = max_starts {
                params.max_starts = k;
            }
            params.validate()?;
            let data = match (&csv, week) {
                (Some(path), _) => read_week_csv(path)?,
                (None, Some(w)) => ScenarioSet::new(&ScenarioConfig::default())?
                    .week(cluster, building, w)
                    .with_context(|| format!("week {w} of building {building}"))?,
                (None, None) => bail!("give --week or --csv"),
            };
            let options = WeekOptions {
                soft_comfort_eur_per_kh: soft_comfort,
                ..WeekOptions::default()
            };
            let mut wm = WeekModel::new(&data, &params, &options);
            wm.model.name = match week {
                Some(w) if csv.is_none() => format!("psc_c{cluster}_b{building}_w{w:02}"),
                _ => "psc_week".into(),
            };
            let text = mps::write(&wm.model);
            match &out {
                Some(path) => std::fs::write(path, &text)
                    .with_context(|| format!("writing {}", path.display()))?,
                None => print!("{text}"),
            }
            if solve {
                let started = Instant::now();
                let res = week_dp::solve(&WeekCoefficients::new(&data, &params), &options);
                eprintln!(
                    "{}: objective {:.9} €, bound {:.9} €, gap {:.2e}, heat pump {:.9} €, {} starts, {:.3} s",
                    res.status.name(),
                    res.objective,
                    res.bound,
                    res.gap,
                    res.hp_cost_eur,
                    res.starts,
                    started.elapsed().as_secs_f64()
                );
            }
            Ok(())
        }
        MilpCommand::Solve {
            file,
            json,
            time_limit,
            node_limit,
            rel_gap,
        } => {
            let text = std::fs::read_to_string(&file)
                .with_context(|| format!("reading {}", file.display()))?;
            let model = mps::read(&text).with_context(|| format!("{}", file.display()))?;
            let settings = Settings {
                rel_gap,
                node_limit: node_limit.unwrap_or(u64::MAX),
                ..Settings::default()
            };
            let started = Instant::now();
            let limit = time_limit.map(Duration::from_secs_f64);
            let res = milp::solve_with(&model, &settings, None, &mut |_| match limit {
                Some(l) if started.elapsed() >= l => ControlFlow::Break(()),
                _ => ControlFlow::Continue(()),
            })?;
            let seconds = started.elapsed().as_secs_f64();
            if json {
                let value = serde_json::json!({
                    "file": file.display().to_string(),
                    "status": res.status.name(),
                    "objective": res.objective,
                    "bound": finite_or_null(res.bound),
                    "gap": finite_or_null(res.gap),
                    "nodes": res.nodes,
                    "seconds": seconds,
                    "variables": model.vars.len(),
                    "rows": model.rows.len(),
                    "integers": model.num_integers(),
                });
                println!("{}", serde_json::to_string_pretty(&value)?);
            } else {
                println!("file       {}", file.display());
                println!(
                    "model      {} variables ({} integer), {} rows",
                    model.vars.len(),
                    model.num_integers(),
                    model.rows.len()
                );
                println!("status     {}", res.status.name());
                match res.objective {
                    Some(o) => println!("objective  {o:.10}"),
                    None => println!("objective  -"),
                }
                println!("bound      {:.10}", res.bound);
                println!("gap        {:.3e}", res.gap);
                println!("nodes      {}", res.nodes);
                println!("seconds    {seconds:.3}");
            }
            Ok(())
        }
    }
}

fn finite_or_null(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// A week from a CSV with the named columns (the project's format with `time`, or the fixtures'
/// with `slot`: the first column is not read).
pub fn read_week_csv(path: &Path) -> Result<Week> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let name = path.display().to_string();
    Ok(psc_core::import::parse_week_csv(&text, &name, &Default::default())?.week)
}
