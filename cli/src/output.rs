//! Tables, CSV and JSON the CLI prints.

use crate::MethodRun;
use anyhow::{Context, Result};
use psc_core::Cluster;
use psc_core::controller::Method;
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
    diagnostics: &'a BTreeMap<String, f64>,
    trajectory: TrajectoryJson<'a>,
}

#[derive(Serialize)]
struct TrajectoryJson<'a> {
    modulation: &'a [f64],
    temperature_c: &'a [f64],
    heat_w: &'a [f64],
    hp_power_w: &'a [f64],
    cost_eur: &'a [f64],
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
                },
            };
            (t.method.as_str(), json)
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
        for (key, value) in &t.diagnostics {
            let _ = writeln!(out, "{:<14}   {key} = {value}", "");
        }
    }
    out
}

#[derive(Serialize)]
struct SweepRow {
    cluster: u32,
    building: usize,
    week: u32,
    method: &'static str,
    cost_eur: f64,
    hp_cost_eur: f64,
    comfort_kh: f64,
    starts: u32,
    t_end_c: f64,
    stored_heat_change_kwh: f64,
    seconds: f64,
}

#[derive(Default)]
pub struct SweepRows {
    rows: Vec<SweepRow>,
}

impl SweepRows {
    pub fn push(
        &mut self,
        cluster: Cluster,
        building: usize,
        week: u32,
        method: Method,
        run: &MethodRun,
    ) {
        let t = &run.trajectory;
        self.rows.push(SweepRow {
            cluster: cluster.kwh_per_m2a(),
            building,
            week,
            method: method.name(),
            cost_eur: t.total_cost_eur,
            hp_cost_eur: t.hp_cost_eur,
            comfort_kh: t.comfort_kh,
            starts: t.starts,
            t_end_c: t.t_end_c,
            stored_heat_change_kwh: t.stored_heat_change_kwh,
            seconds: run.seconds,
        });
    }

    pub fn to_csv(&self) -> Result<String> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        for row in &self.rows {
            writer.serialize(row)?;
        }
        Ok(String::from_utf8(writer.into_inner()?)?)
    }

    /// Mean weekly cost, comfort and starts per cluster and method, with the improvement over
    /// conventional control (1 − cost/cost_CC) where it ran.
    pub fn summary_table(&self) -> String {
        #[derive(Default)]
        struct Sum {
            n: usize,
            cost: f64,
            comfort: f64,
            starts: f64,
            max_starts: u32,
        }
        let mut sums: BTreeMap<(u32, &str), Sum> = BTreeMap::new();
        for row in &self.rows {
            let sum = sums.entry((row.cluster, row.method)).or_default();
            sum.n += 1;
            sum.cost += row.cost_eur;
            sum.comfort += row.comfort_kh;
            sum.starts += f64::from(row.starts);
            sum.max_starts = sum.max_starts.max(row.starts);
        }
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:>7} {:<14} {:>6} {:>12} {:>11} {:>12} {:>11} {:>10}",
            "cluster",
            "method",
            "weeks",
            "mean cost €",
            "vs CC",
            "comfort K·h",
            "mean starts",
            "max starts"
        );
        for (&(cluster, method), sum) in &sums {
            let n = sum.n as f64;
            let mean_cost = sum.cost / n;
            let vs_cc = sums
                .get(&(cluster, Method::Conventional.name()))
                .map(|cc| {
                    format!(
                        "{:+.2} %",
                        100.0 * (1.0 - mean_cost / (cc.cost / cc.n as f64))
                    )
                })
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "{:>7} {:<14} {:>6} {:>12.2} {:>11} {:>12.3} {:>11.1} {:>10}",
                cluster,
                method,
                sum.n,
                mean_cost,
                vs_cc,
                sum.comfort / n,
                sum.starts / n,
                sum.max_starts
            );
        }
        out
    }
}
