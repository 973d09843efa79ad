//! Summaries of the records: Table 2 (mean weekly cost per week and method), Figures 1–3 (mean cost
//! and improvement over conventional control per cluster, method and variant) and Figure 4 (loss
//! curves). Improvements compare each method with conventional control on the same
//! (cluster, building, week, run), so weeks a method could not run do not bias the ratio.

use super::runner::{LossCurve, Record};
use crate::building::Cluster;
use crate::method::Method;
use crate::outcome::Outcome;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One bar of Figures 1–3: a method (and variant) on a cluster.
/// The `mean_*` outcome fields are the bar's [`Outcome::mean`], under the keys of `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// The cluster of the bar.
    pub cluster: Cluster,
    /// The method of the bar.
    pub method: Method,
    /// Hyperparameter variant or `self`; empty for the default.
    pub variant: String,
    /// Evaluated weeks (buildings × weeks × runs).
    pub weeks: usize,
    /// Mean weekly cost (heat pump and household electricity, incl. the end-of-week charge), €
    /// (the paper's Eq. 1).
    pub mean_cost_eur: f64,
    /// Mean weekly cost of the heat pump alone, incl. the end-of-week charge, €.
    pub mean_hp_cost_eur: f64,
    /// Mean degree-hours outside the comfort band per week, K·h.
    pub mean_comfort_kh: f64,
    /// Mean starts of the heat pump per week.
    pub mean_starts: f64,
    /// Mean storage temperature at the end of the week, °C.
    pub mean_t_end_c: f64,
    /// Heat left at the end of the week minus at the start, kWh (negative: the storage was drained).
    pub mean_stored_heat_change_kwh: f64,
    /// The end-of-week charge included in the costs (0 unless `valued`), €.
    pub mean_end_of_week_eur: f64,
    /// `1 − cost / cost of conventional control` on the same weeks (positive: cheaper).
    pub improvement_vs_conventional: Option<f64>,
    /// The same on the heat pump's cost alone (without the household electricity, which no
    /// controller can shift).
    pub hp_improvement_vs_conventional: Option<f64>,
    /// `1 − cost / cost of PSC` on the same weeks (the paper's PSC-ANN vs PSC).
    pub improvement_vs_psc: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_improvement_vs_psc: Option<f64>,
    /// Mean proposals the rules changed per week ([`Record::overrule_total`]; PSC-ML only).
    pub mean_overrules: Option<f64>,
    /// Mean validation MSE of the trained models, modulation units (PSC-ML only).
    pub mean_validation_mse: Option<f64>,
    /// Mean training time per model in s, when the experiment had a clock (PSC-ML only).
    pub mean_training_seconds: Option<f64>,
}

/// One cell of Table 2: mean weekly cost of a method in a week, over buildings and runs.
/// The `mean_*` outcome fields are the cell's [`Outcome::mean`], under the columns of `table2.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeekRow {
    /// The cluster of the cell.
    pub cluster: Cluster,
    /// The test week, 1–52.
    pub week: u32,
    /// The method of the cell.
    pub method: Method,
    /// Hyperparameter variant or `self`; empty for the default.
    pub variant: String,
    /// Evaluated weeks in the cell (buildings × runs).
    pub weeks: usize,
    /// Mean weekly cost (heat pump and household, incl. the end-of-week charge), € (Eq. 1).
    pub mean_cost_eur: f64,
    /// Mean weekly cost of the heat pump alone, €.
    pub mean_hp_cost_eur: f64,
    /// Mean degree-hours outside the comfort band, K·h.
    pub mean_comfort_kh: f64,
    /// Mean heat left at the end of the week minus at the start, kWh (negative: drained).
    pub mean_stored_heat_change_kwh: f64,
    /// `1 − cost / cost of conventional control` in this week (positive: cheaper).
    pub improvement_vs_conventional: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_improvement_vs_conventional: Option<f64>,
}

/// What an experiment's records add up to: the numbers behind Table 2 and Figures 1–4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The experiment's name.
    pub name: String,
    /// The paper the experiment reproduces ([`crate::paper::citation`]), so that a result file
    /// names its source.
    #[serde(default)]
    pub reference: String,
    /// Figures 1–3.
    pub methods: Vec<MethodSummary>,
    /// Table 2.
    pub table2: Vec<WeekRow>,
    /// Figure 4.
    pub loss_curves: Vec<LossCurve>,
    /// Weeks that could not be used (an infeasible expert week, say), in words.
    pub notes: Vec<String>,
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The mean outcome of a group of records.
fn mean_outcome(group: &[&Record]) -> Outcome<f64> {
    Outcome::mean(group.iter().map(|r| &r.outcome))
}

type Key = (Cluster, usize, u32, usize);

fn key(r: &Record) -> Key {
    (r.cluster, r.building, r.week, r.run)
}

/// The total weekly cost and the heat pump's part of it, the two costs every improvement is given on.
type Costs = (f64, f64);

/// `1 − mean(own) / mean(reference)` over the records that have a reference on the same
/// (cluster, building, week, run); `cost` picks the total or the heat pump's cost.
fn improvement(
    group: &[&Record],
    reference: &BTreeMap<Key, Costs>,
    cost: fn(Costs) -> f64,
) -> Option<f64> {
    let pairs: Vec<(f64, f64)> = group
        .iter()
        .filter_map(|r| {
            reference
                .get(&key(r))
                .map(|c| (cost((r.outcome.cost_eur, r.outcome.hp_cost_eur)), cost(*c)))
        })
        .collect();
    saving(
        mean(pairs.iter().map(|p| p.0))?,
        mean(pairs.iter().map(|p| p.1))?,
    )
}

/// The saving of a cost over a reference cost, `1 − cost / reference`: positive when cheaper. The
/// one sign convention of every "saving vs." in the records, the summaries, the CLI and the app.
pub fn saving(cost: f64, reference: f64) -> Option<f64> {
    (reference != 0.0).then(|| 1.0 - cost / reference)
}

const TOTAL: fn(Costs) -> f64 = |c| c.0;
const HEAT_PUMP: fn(Costs) -> f64 = |c| c.1;

/// Groups the records into Figure 1–3 bars and Table 2 cells and computes their means and
/// improvements; `name`, the loss curves and the notes are passed through.
pub fn summarise(
    name: &str,
    records: &[Record],
    loss_curves: &[LossCurve],
    notes: &[String],
) -> Summary {
    let reference = |m: Method| -> BTreeMap<Key, Costs> {
        records
            .iter()
            .filter(|r| r.method == m && r.variant.is_empty())
            .map(|r| (key(r), (r.outcome.cost_eur, r.outcome.hp_cost_eur)))
            .collect()
    };
    let conventional = reference(Method::Conventional);
    let psc = reference(Method::Psc);

    let mut groups: BTreeMap<(Cluster, Method, String), Vec<&Record>> = BTreeMap::new();
    let mut cells: BTreeMap<(Cluster, u32, Method, String), Vec<&Record>> = BTreeMap::new();
    for r in records {
        groups
            .entry((r.cluster, r.method, r.variant.clone()))
            .or_default()
            .push(r);
        cells
            .entry((r.cluster, r.week, r.method, r.variant.clone()))
            .or_default()
            .push(r);
    }
    let methods = groups
        .into_iter()
        .map(|((cluster, method, variant), g)| {
            let m = mean_outcome(&g);
            MethodSummary {
                cluster,
                method,
                variant,
                weeks: g.len(),
                mean_cost_eur: m.cost_eur,
                mean_hp_cost_eur: m.hp_cost_eur,
                mean_comfort_kh: m.comfort_kh,
                mean_starts: m.starts,
                mean_t_end_c: m.t_end_c,
                mean_stored_heat_change_kwh: m.stored_heat_change_kwh,
                mean_end_of_week_eur: m.end_of_week_eur,
                improvement_vs_conventional: improvement(&g, &conventional, TOTAL),
                hp_improvement_vs_conventional: improvement(&g, &conventional, HEAT_PUMP),
                improvement_vs_psc: improvement(&g, &psc, TOTAL),
                hp_improvement_vs_psc: improvement(&g, &psc, HEAT_PUMP),
                mean_overrules: mean(g.iter().filter_map(|r| r.overrule_total.map(f64::from))),
                mean_validation_mse: mean(g.iter().filter_map(|r| r.validation_mse)),
                mean_training_seconds: mean(g.iter().filter_map(|r| r.training_seconds)),
            }
        })
        .collect();
    let table2 = cells
        .into_iter()
        .map(|((cluster, week, method, variant), g)| {
            let m = mean_outcome(&g);
            WeekRow {
                cluster,
                week,
                method,
                variant,
                weeks: g.len(),
                mean_cost_eur: m.cost_eur,
                mean_hp_cost_eur: m.hp_cost_eur,
                mean_comfort_kh: m.comfort_kh,
                mean_stored_heat_change_kwh: m.stored_heat_change_kwh,
                improvement_vs_conventional: improvement(&g, &conventional, TOTAL),
                hp_improvement_vs_conventional: improvement(&g, &conventional, HEAT_PUMP),
            }
        })
        .collect();
    Summary {
        name: name.to_string(),
        reference: crate::paper::citation(),
        methods,
        table2,
        loss_curves: loss_curves.to_vec(),
        notes: notes.to_vec(),
    }
}
