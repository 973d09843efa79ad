//! Tables, CSV and JSON the CLI prints.

use crate::args::MethodRun;
use anyhow::{Context, Result};
use psc_core::Outcome;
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
    /// The week's totals as keys of their own (`cost_eur` … `end_of_week_eur`).
    #[serde(flatten)]
    outcome: Outcome,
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
                outcome: Outcome::of(t),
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
        let o = Outcome::of(t);
        let _ = writeln!(
            out,
            "{:<14} {:>10.2} {:>10.2} {:>11.3} {:>7} {:>8.2} {:>+10.1} {:>10.2} {:>9.3}",
            t.method,
            o.cost_eur,
            o.hp_cost_eur,
            o.comfort_kh,
            o.starts,
            o.t_end_c,
            o.stored_heat_change_kwh,
            o.end_of_week_eur,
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
