//! Tables, CSV and JSON the CLI prints.

use crate::args::MethodRun;
use anyhow::{Context, Result};
use psc_core::controller::{Diagnostics, Explanation};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

pub fn write_text(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(path) => {
            std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

#[derive(Serialize)]
struct RunJson<'a> {
    cost_eur: f64,
    hp_cost_eur: f64,
    comfort_kh: f64,
    starts: u32,
    t_end_c: f64,
    stored_heat_change_kwh: f64,
    end_of_week_eur: f64,
    seconds: f64,
    diagnostics: &'a Diagnostics,
    trajectory: TrajectoryJson<'a>,
}

#[derive(Serialize)]
struct TrajectoryJson<'a> {
    modulation: &'a [f64],
    temperature_c: &'a [f64],
    heat_w: &'a [f64],
    hp_power_w: &'a [f64],
    cost_eur: &'a [f64],
    /// Per slot: the price and storage factors, the proposal before the safety rules and the
    /// rule that decided, where the method has them (docs/model.md §6).
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    explanations: &'a [Explanation],
}

/// An object keyed by method name.
pub fn run_json(runs: &[MethodRun]) -> Result<String> {
    let map: BTreeMap<&str, RunJson> = runs
        .iter()
        .map(|run| {
            let t = &run.trajectory;
            let json = RunJson {
                cost_eur: t.total_cost_eur,
                hp_cost_eur: t.hp_cost_eur,
                comfort_kh: t.comfort_kh,
                starts: t.starts,
                t_end_c: t.t_end_c,
                stored_heat_change_kwh: t.stored_heat_change_kwh,
                end_of_week_eur: t.end_of_week_eur,
                seconds: run.seconds,
                diagnostics: &t.diagnostics,
                trajectory: TrajectoryJson {
                    modulation: &t.modulation,
                    temperature_c: &t.temperature_c,
                    heat_w: &t.heat_w,
                    hp_power_w: &t.hp_power_w,
                    cost_eur: &t.cost_eur,
                    explanations: &t.explanations,
                },
            };
            (t.method.name(), json)
        })
        .collect();
    Ok(serde_json::to_string_pretty(&map)?)
}

pub fn run_table(runs: &[MethodRun]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<14} {:>10} {:>10} {:>11} {:>7} {:>8} {:>10} {:>10} {:>9}",
        "method",
        "cost €",
        "HP cost €",
        "comfort K·h",
        "starts",
        "T_end °C",
        "Δheat kWh",
        "end €",
        "time s"
    );
    for run in runs {
        let t = &run.trajectory;
        let _ = writeln!(
            out,
            "{:<14} {:>10.2} {:>10.2} {:>11.3} {:>7} {:>8.2} {:>+10.1} {:>10.2} {:>9.3}",
            t.method,
            t.total_cost_eur,
            t.hp_cost_eur,
            t.comfort_kh,
            t.starts,
            t.t_end_c,
            t.stored_heat_change_kwh,
            t.end_of_week_eur,
            run.seconds
        );
        if let Some(r) = &t.diagnostics.solver {
            let status = r.status.map_or("none", |s| s.name());
            let _ = writeln!(
                out,
                "{:<14}   solver: {status}, objective {:.4} €, bound {:.4} €, gap {:.2e}, {} nodes, \
                 {} value-function pieces{}{}",
                "",
                r.objective_eur,
                r.bound_eur,
                r.gap,
                r.nodes,
                r.max_pieces,
                if r.hard_infeasible {
                    ", no schedule within the comfort band"
                } else {
                    ""
                },
                if r.soft {
                    format!(", soft comfort (penalty {:.2} €)", r.penalty_eur)
                } else {
                    String::new()
                },
            );
        }
        if let Some(c) = &t.diagnostics.overrules {
            let _ = writeln!(
                out,
                "{:<14}   overrules: {} in all (clipped {}, off as small {}, lifted to the minimum {}, \
                 comfort heat {}, comfort cool {}, start budget {}, budget overridden by comfort {})",
                "",
                c.total(),
                c.clipped,
                c.off_small,
                c.lifted_to_min,
                c.comfort_heat,
                c.comfort_cool,
                c.start_budget,
                c.start_budget_overridden
            );
        }
    }
    out
}
