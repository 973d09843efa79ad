//! How closely a run follows the paper's Table 2 week by week, not only on average: the paper's
//! table as data ([`PAPER_TABLE2`]) and, per method, the Pearson correlation and the mean absolute
//! percentage error of our weekly mean cost against the paper's, the correlation of the weekly
//! saving over conventional control, and both averages ([`fidelity`]). The averages can agree while
//! the single weeks do not; these figures show which.

use super::config::{ExperimentConfig, TABLE2_WEEKS};
use super::summary::{Summary, saving};
use crate::building::Cluster;
use crate::method::Method;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The cluster of the paper's Table 2 (50 kWh/(m²·a)).
pub const TABLE2_CLUSTER: Cluster = Cluster::C50;

/// The columns of the paper's Table 2, in its order.
pub const TABLE2_METHODS: [Method; 4] = [
    Method::Optimal,
    Method::Conventional,
    Method::Psc,
    Method::PSC_ANN,
];

/// One row of the paper's Table 2: a test week and the mean weekly cost (€) of each method of
/// [`TABLE2_METHODS`], in that order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperWeek {
    /// The test week in the paper's numbering.
    pub week: u32,
    /// Mean weekly cost per method of [`TABLE2_METHODS`], €.
    pub cost_eur: [f64; 4],
}

const fn row(week: u32, cost_eur: [f64; 4]) -> PaperWeek {
    PaperWeek { week, cost_eur }
}

/// The paper's Table 2 (`table_averages_costs`): average electricity cost in € per week of the
/// 50 kWh buildings, averaged over 20 buildings and three runs, as printed in Dengiz & Kleinebrahm,
/// Energy and AI 18 (2024) 100441 ([`crate::paper`]). `cargo xtask data --experiments` reads the
/// same table from the paper's text and stops if the two differ.
pub const PAPER_TABLE2: [PaperWeek; 20] = [
    row(1, [269.52, 323.33, 316.00, 317.91]),
    row(2, [155.79, 205.12, 189.73, 178.63]),
    row(3, [273.40, 316.44, 306.49, 295.91]),
    row(4, [178.59, 200.89, 198.92, 185.42]),
    row(5, [325.30, 376.47, 356.56, 356.41]),
    row(6, [228.01, 270.14, 256.62, 246.17]),
    row(7, [281.37, 324.84, 306.51, 300.89]),
    row(8, [233.47, 272.67, 257.95, 257.00]),
    row(9, [133.24, 154.66, 153.04, 147.75]),
    row(10, [186.08, 217.42, 205.24, 201.86]),
    row(11, [178.45, 201.28, 192.80, 185.83]),
    row(12, [188.51, 214.73, 206.55, 204.79]),
    row(39, [122.47, 129.85, 128.52, 125.07]),
    row(40, [135.51, 146.05, 146.30, 136.90]),
    row(41, [140.41, 158.68, 157.07, 145.00]),
    row(42, [254.95, 292.63, 276.92, 266.73]),
    row(43, [146.68, 155.92, 155.54, 152.18]),
    row(44, [241.43, 276.34, 263.73, 264.05]),
    row(45, [221.62, 272.17, 253.56, 257.25]),
    row(46, [153.90, 188.46, 177.96, 175.29]),
];

/// The paper's `Average` row of Table 2 (the mean of its 20 weeks, rounded to cents), €.
pub const PAPER_TABLE2_AVERAGE: [f64; 4] = [202.44, 234.90, 225.30, 220.05];

fn column(method: Method) -> Option<usize> {
    TABLE2_METHODS.iter().position(|&m| m == method)
}

/// The paper's mean weekly cost of a method in a test week (`None`: not in its Table 2).
pub fn paper_cost(week: u32, method: Method) -> Option<f64> {
    let c = column(method)?;
    PAPER_TABLE2
        .iter()
        .find(|r| r.week == week)
        .map(|r| r.cost_eur[c])
}

/// The paper's average weekly cost of a method (its `Average` row).
pub fn paper_average(method: Method) -> Option<f64> {
    column(method).map(|c| PAPER_TABLE2_AVERAGE[c])
}

/// Whether a configuration runs (part of) the paper's Table 2: the 50 kWh cluster, only weeks of
/// the table, and at least one of its methods.
pub fn is_table2_config(config: &ExperimentConfig) -> bool {
    config.clusters.contains(&TABLE2_CLUSTER)
        && !config.test_weeks.is_empty()
        && config.test_weeks.iter().all(|w| TABLE2_WEEKS.contains(w))
        && config.methods.iter().any(|m| column(*m).is_some())
}

/// Why no fidelity could be computed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FidelityError {
    /// The run has no result of a Table 2 method in any of the paper's weeks of the 50 kWh
    /// cluster; holds the 50 kWh weeks it has.
    #[error(
        "the run holds none of the paper's Table 2 weeks (50 kWh cluster, weeks 1–12 and 39–46, \
         methods optimal, conventional, psc, psc-ann); {}",
        run_weeks(.0)
    )]
    NoPaperWeeks(Vec<u32>),
}

fn run_weeks(weeks: &[u32]) -> String {
    if weeks.is_empty() {
        return "it has no 50 kWh weeks".into();
    }
    let list: Vec<String> = weeks.iter().map(u32::to_string).collect();
    format!("its 50 kWh weeks are {}", list.join(", "))
}

/// One method's agreement with the paper over the weeks both have.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodFidelity {
    /// The method (a column of [`TABLE2_METHODS`]).
    pub method: Method,
    /// The paper's weeks this method has a cost for in the run, in the table's order.
    pub weeks: Vec<u32>,
    /// The paper's weeks without a (finite) cost of this method in the run.
    pub missing_weeks: Vec<u32>,
    /// Pearson r of our weekly mean cost against the paper's (`None`: fewer than 2 weeks or no
    /// spread on one side).
    pub cost_r: Option<f64>,
    /// Mean of |ours − paper's| ÷ paper's weekly cost, a fraction (`None`: no week).
    pub cost_mape: Option<f64>,
    /// Pearson r of the weekly saving over conventional control, ours against the paper's
    /// (`None` for conventional control itself, and as for `cost_r`).
    pub saving_r: Option<f64>,
    /// Weeks behind `saving_r`: those of `weeks` where conventional control has a result too.
    pub saving_weeks: usize,
    /// Our mean of the weekly costs over `weeks`, €.
    pub our_average_eur: Option<f64>,
    /// The paper's mean over the same weeks, €.
    pub paper_average_eur: Option<f64>,
}

/// Fidelity of a run to the paper's Table 2, per method of [`TABLE2_METHODS`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fidelity {
    /// The run's name.
    pub name: String,
    /// One entry per method of [`TABLE2_METHODS`], in its order (a method the run lacks has no
    /// weeks and every week missing).
    pub methods: Vec<MethodFidelity>,
    /// 50 kWh weeks of the run that the paper's Table 2 does not have.
    pub weeks_not_in_paper: Vec<u32>,
}

/// Pearson's correlation coefficient of paired values (`None`: fewer than 2 pairs or a side
/// without spread).
pub fn pearson_r(pairs: &[(f64, f64)]) -> Option<f64> {
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.0 / n, y + p.1 / n));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for &(x, y) in pairs {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    let r = sxy / (sxx * syy).sqrt();
    // Rounding can push a perfect correlation a hair past ±1.
    r.is_finite().then(|| r.clamp(-1.0, 1.0))
}

/// Mean absolute percentage error of `(ours, reference)` pairs, a fraction (`None`: no pair or a
/// zero reference).
pub fn mape(pairs: &[(f64, f64)]) -> Option<f64> {
    if pairs.is_empty() || pairs.iter().any(|p| p.1 == 0.0) {
        return None;
    }
    let sum: f64 = pairs.iter().map(|(o, p)| ((o - p) / p).abs()).sum();
    Some(sum / pairs.len() as f64)
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Our mean weekly cost and saving over conventional control of a method in a 50 kWh week (the
/// default variant), if the run has a finite one.
fn ours(summary: &Summary, week: u32, method: Method) -> Option<(f64, Option<f64>)> {
    summary
        .table2
        .iter()
        .find(|r| {
            r.cluster == TABLE2_CLUSTER
                && r.week == week
                && r.method == method
                && r.variant.is_empty()
        })
        .filter(|r| r.mean_cost_eur.is_finite())
        .map(|r| {
            (
                r.mean_cost_eur,
                r.improvement_vs_conventional.filter(|s| s.is_finite()),
            )
        })
}

/// The fidelity of a run's Table 2 (its [`Summary`]) to the paper's: per method, the correlation
/// and error of the weekly costs, the correlation of the weekly savings over conventional control
/// and both averages over the weeks compared. Weeks either side lacks are listed, not dropped
/// silently. Ours is the saving on the same records ([`super::WeekRow`]), the paper's
/// [`saving`] of its weekly means.
pub fn fidelity(summary: &Summary) -> Result<Fidelity, FidelityError> {
    let methods: Vec<MethodFidelity> = TABLE2_METHODS
        .iter()
        .enumerate()
        .map(|(c, &method)| {
            let (mut weeks, mut missing_weeks) = (Vec::new(), Vec::new());
            let (mut costs, mut savings) = (Vec::new(), Vec::new());
            for paper in &PAPER_TABLE2 {
                let Some((cost, our_saving)) = ours(summary, paper.week, method) else {
                    missing_weeks.push(paper.week);
                    continue;
                };
                weeks.push(paper.week);
                costs.push((cost, paper.cost_eur[c]));
                if method != Method::Conventional {
                    let paper_saving = saving(paper.cost_eur[c], paper.cost_eur[1]);
                    if let (Some(o), Some(p)) = (our_saving, paper_saving) {
                        savings.push((o, p));
                    }
                }
            }
            MethodFidelity {
                method,
                weeks,
                missing_weeks,
                cost_r: pearson_r(&costs),
                cost_mape: mape(&costs),
                saving_r: pearson_r(&savings),
                saving_weeks: savings.len(),
                our_average_eur: mean(costs.iter().map(|p| p.0)),
                paper_average_eur: mean(costs.iter().map(|p| p.1)),
            }
        })
        .collect();
    let mut run_weeks: Vec<u32> = summary
        .table2
        .iter()
        .filter(|r| r.cluster == TABLE2_CLUSTER)
        .map(|r| r.week)
        .collect();
    run_weeks.sort_unstable();
    run_weeks.dedup();
    if methods.iter().all(|m| m.weeks.is_empty()) {
        return Err(FidelityError::NoPaperWeeks(run_weeks));
    }
    Ok(Fidelity {
        name: summary.name.clone(),
        methods,
        weeks_not_in_paper: run_weeks
            .into_iter()
            .filter(|w| !TABLE2_WEEKS.contains(w))
            .collect(),
    })
}

impl Fidelity {
    /// The entry of a method.
    pub fn method(&self, method: Method) -> Option<&MethodFidelity> {
        self.methods.iter().find(|m| m.method == method)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::WeekRow;

    fn week_row(week: u32, method: Method, cost: f64, vs_cc: Option<f64>) -> WeekRow {
        WeekRow {
            cluster: Cluster::C50,
            week,
            method,
            variant: String::new(),
            weeks: 60,
            mean_cost_eur: cost,
            mean_hp_cost_eur: cost / 2.0,
            mean_comfort_kh: 0.0,
            mean_stored_heat_change_kwh: 0.0,
            improvement_vs_conventional: vs_cc,
            hp_improvement_vs_conventional: None,
        }
    }

    fn summary(table2: Vec<WeekRow>) -> Summary {
        Summary {
            table2,
            ..crate::experiment::summarise("t", &[], &[], &[])
        }
    }

    /// The paper's Table 2 itself as a run, each cost mapped by `f`.
    fn copy_of_paper(f: impl Fn(f64) -> f64) -> Summary {
        let mut rows = Vec::new();
        for p in &PAPER_TABLE2 {
            let cc = f(p.cost_eur[1]);
            for (c, &m) in TABLE2_METHODS.iter().enumerate() {
                let cost = f(p.cost_eur[c]);
                rows.push(week_row(p.week, m, cost, saving(cost, cc)));
            }
        }
        summary(rows)
    }

    #[test]
    fn the_table_has_the_papers_weeks_and_its_average_row() {
        let weeks: Vec<u32> = PAPER_TABLE2.iter().map(|r| r.week).collect();
        assert_eq!(weeks, TABLE2_WEEKS);
        for (c, &m) in TABLE2_METHODS.iter().enumerate() {
            let mean = PAPER_TABLE2.iter().map(|r| r.cost_eur[c]).sum::<f64>() / 20.0;
            assert!(
                (mean - PAPER_TABLE2_AVERAGE[c]).abs() <= 0.005 + 1e-9,
                "{m}: {mean}"
            );
        }
        assert_eq!(paper_cost(46, Method::Conventional), Some(188.46));
        assert_eq!(paper_cost(5, Method::Conventional), Some(376.47));
        assert_eq!(paper_cost(2, Method::PSC_ANN), Some(178.63));
        assert_eq!(paper_cost(47, Method::Psc), None);
        assert_eq!(paper_cost(1, Method::Mpc), None);
        assert_eq!(paper_average(Method::Conventional), Some(234.90));
    }

    #[test]
    fn pearson_and_mape_on_a_small_hand_computed_example() {
        // x = 1, 2, 3; y = 2, 4, 5: means 2 and 11/3; Σdxdy = 3, Σdx² = 2, Σdy² = 14/3;
        // r = 3 / √(28/3) = 0.98198…
        let pairs = [(1.0, 2.0), (2.0, 4.0), (3.0, 5.0)];
        let r = pearson_r(&pairs).unwrap();
        assert!((r - 3.0 / (28.0f64 / 3.0).sqrt()).abs() < 1e-12, "{r}");
        assert!((r - 0.981_980_506).abs() < 1e-9);
        // |1−2|/2, |2−4|/4, |3−5|/5 → (0.5 + 0.5 + 0.4) / 3.
        let e = mape(&pairs).unwrap();
        assert!((e - 1.4 / 3.0).abs() < 1e-12, "{e}");
        // Reversed order: r = −1 exactly.
        let anti = [(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)];
        assert_eq!(pearson_r(&anti), Some(-1.0));
        // Too few pairs, or no spread: no r.
        assert_eq!(pearson_r(&[(1.0, 2.0)]), None);
        assert_eq!(pearson_r(&[(1.0, 2.0), (1.0, 3.0)]), None);
        assert_eq!(mape(&[]), None);
        assert_eq!(mape(&[(1.0, 0.0)]), None);
    }

    #[test]
    fn a_perfect_copy_of_the_paper_gives_r_one_and_no_error() {
        let f = fidelity(&copy_of_paper(|c| c)).unwrap();
        assert_eq!(f.methods.len(), 4);
        assert!(f.weeks_not_in_paper.is_empty());
        for m in &f.methods {
            assert_eq!(m.weeks, TABLE2_WEEKS, "{}", m.method);
            assert!(m.missing_weeks.is_empty());
            assert!((m.cost_r.unwrap() - 1.0).abs() < 1e-12, "{}", m.method);
            assert!(m.cost_mape.unwrap().abs() < 1e-15);
            let avg = paper_average(m.method).unwrap();
            assert!((m.our_average_eur.unwrap() - avg).abs() <= 0.005 + 1e-9);
            assert_eq!(m.our_average_eur, m.paper_average_eur);
            if m.method == Method::Conventional {
                assert_eq!((m.saving_r, m.saving_weeks), (None, 0));
            } else {
                assert!((m.saving_r.unwrap() - 1.0).abs() < 1e-12, "{}", m.method);
                assert_eq!(m.saving_weeks, 20);
            }
        }
    }

    #[test]
    fn a_scaled_copy_keeps_r_and_savings_but_not_the_error() {
        // Every cost 10 % dearer: the same ups and downs (r = 1), the same savings, MAPE 10 %.
        let f = fidelity(&copy_of_paper(|c| 1.1 * c)).unwrap();
        for m in &f.methods {
            assert!((m.cost_r.unwrap() - 1.0).abs() < 1e-12);
            assert!((m.cost_mape.unwrap() - 0.1).abs() < 1e-12);
            let ratio = m.our_average_eur.unwrap() / m.paper_average_eur.unwrap();
            assert!((ratio - 1.1).abs() < 1e-12);
        }
        let optimal = f.method(Method::Optimal).unwrap();
        assert!((optimal.saving_r.unwrap() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn missing_and_extra_weeks_are_reported() {
        // Weeks 1 and 2 with the paper's costs, PSC-ANN only in week 1, and week 47 (not in the
        // paper's table) and a 25 kWh week, which are not compared.
        let mut rows = Vec::new();
        for w in [1, 2] {
            for m in [Method::Optimal, Method::Conventional, Method::Psc] {
                rows.push(week_row(w, m, paper_cost(w, m).unwrap(), Some(0.1)));
            }
        }
        rows.push(week_row(1, Method::PSC_ANN, 300.0, Some(0.05)));
        rows.push(week_row(47, Method::Conventional, 100.0, None));
        rows.push(WeekRow {
            cluster: Cluster::C25,
            ..week_row(3, Method::Conventional, 50.0, None)
        });
        // A NaN cost counts as missing.
        rows.push(week_row(3, Method::Psc, f64::NAN, None));
        let f = fidelity(&summary(rows)).unwrap();
        assert_eq!(f.weeks_not_in_paper, vec![47]);
        let psc = f.method(Method::Psc).unwrap();
        assert_eq!(psc.weeks, vec![1, 2]);
        assert_eq!(psc.missing_weeks.len(), 18);
        assert_eq!(psc.missing_weeks[0], 3);
        assert!((psc.cost_r.unwrap() - 1.0).abs() < 1e-12);
        // Our savings are 0.1 in both weeks: no spread, no r.
        assert_eq!((psc.saving_r, psc.saving_weeks), (None, 2));
        let ann = f.method(Method::PSC_ANN).unwrap();
        assert_eq!(ann.weeks, vec![1]);
        assert_eq!(ann.cost_r, None);
        // |300 − 317.91| / 317.91.
        let e = ann.cost_mape.unwrap();
        assert!((e - 17.91 / 317.91).abs() < 1e-12, "{e}");
        assert_eq!(ann.our_average_eur, Some(300.0));
        assert_eq!(ann.paper_average_eur, Some(317.91));
    }

    #[test]
    fn a_run_without_the_papers_weeks_is_an_error() {
        let e = fidelity(&summary(vec![week_row(47, Method::Psc, 1.0, None)])).unwrap_err();
        assert_eq!(e, FidelityError::NoPaperWeeks(vec![47]));
        assert!(e.to_string().contains("its 50 kWh weeks are 47"), "{e}");
        // MPC alone in a paper week is not a Table 2 method.
        let e = fidelity(&summary(vec![week_row(2, Method::Mpc, 1.0, None)])).unwrap_err();
        assert_eq!(e, FidelityError::NoPaperWeeks(vec![2]));
        let e = fidelity(&summary(Vec::new())).unwrap_err();
        assert!(e.to_string().ends_with("it has no 50 kWh weeks"), "{e}");
    }

    #[test]
    fn table2_configs_are_recognised() {
        let table2 = crate::experiment::preset("table2").unwrap();
        assert!(is_table2_config(&table2));
        assert!(is_table2_config(
            &crate::experiment::preset("table2-small").unwrap()
        ));
        let mut other = table2.clone();
        other.test_weeks = vec![2, 47];
        assert!(!is_table2_config(&other));
        let mut other = table2.clone();
        other.clusters = vec![Cluster::C25];
        assert!(!is_table2_config(&other));
        let mut other = table2;
        other.methods = vec![Method::Mpc];
        assert!(!is_table2_config(&other));
    }
}
