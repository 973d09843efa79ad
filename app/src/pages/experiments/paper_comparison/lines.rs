//! The two comparisons with the paper as plain rows: Table 2 week by week and Figure 1 per cluster,
//! ours beside the paper's, and the fidelity figures' cells, all computed from the embedded
//! [`PaperComparison`] so that the section only lays them out.

use psc_core::experiment::{
    Fidelity, FidelityError, MethodFidelity, MethodSummary, PaperComparison, Summary,
    TABLE2_METHODS, TABLE2_PRESET,
};
use psc_core::{Cluster, Method};

/// The methods whose saving over conventional control Figure 1 shows.
pub const FIGURE1_METHODS: [Method; 3] = [Method::Optimal, Method::Psc, Method::PSC_ANN];

/// The paper's saving of a method over `reference` on the average of Table 2 (50 kWh).
fn paper_table2_saving(c: &PaperComparison, method: Method, reference: Method) -> Option<f64> {
    Some(1.0 - c.paper_cost(None, method)? / c.paper_cost(None, reference)?)
}

/// Our mean weekly cost of a method in a test week of the 50 kWh cluster (`None`: over all weeks).
fn our_cost(summary: &Summary, week: Option<u32>, method: Method) -> Option<f64> {
    match week {
        Some(w) => summary
            .table2
            .iter()
            .find(|r| {
                r.cluster == Cluster::C50
                    && r.week == w
                    && r.method == method
                    && r.variant.is_empty()
            })
            .map(|r| r.mean_cost_eur),
        None => method_summary(summary, Cluster::C50, method).map(|m| m.mean_cost_eur),
    }
}

pub(super) fn method_summary(
    summary: &Summary,
    cluster: Cluster,
    method: Method,
) -> Option<&MethodSummary> {
    summary
        .methods
        .iter()
        .find(|m| m.cluster == cluster && m.method == method && m.variant.is_empty())
}

/// A row of the Table 2 comparison: a week (or the average), per method of [`TABLE2_METHODS`]
/// (ours, the paper's) mean cost, and whether PSC-ANN was cheaper than PSC (ours, the paper's).
#[derive(Clone, Debug, PartialEq)]
pub struct Table2Line {
    pub week: Option<u32>,
    pub costs: Vec<(Option<f64>, Option<f64>)>,
    pub ann_beats_psc: (Option<bool>, Option<bool>),
}

fn cheaper(a: Option<f64>, b: Option<f64>) -> Option<bool> {
    Some(a? < b?)
}

/// Table 2, ours (the `table2` run) beside the paper's, week by week and on average.
pub fn table2_lines(c: &PaperComparison) -> Vec<Table2Line> {
    let Some(ours) = c.ours(TABLE2_PRESET) else {
        return Vec::new();
    };
    c.paper
        .table2
        .rows
        .iter()
        .map(|r| {
            let costs: Vec<(Option<f64>, Option<f64>)> = TABLE2_METHODS
                .iter()
                .map(|&m| (our_cost(&ours.summary, r.week, m), c.paper_cost(r.week, m)))
                .collect();
            let (ann, psc) = (costs[3], costs[2]);
            Table2Line {
                week: r.week,
                costs,
                ann_beats_psc: (cheaper(ann.0, psc.0), cheaper(ann.1, psc.1)),
            }
        })
        .collect()
}

/// In how many weeks PSC-ANN was cheaper than PSC, ours and the paper's, of how many weeks.
pub fn ann_beats_psc_weeks(lines: &[Table2Line]) -> (usize, usize, usize) {
    let weeks = lines.iter().filter(|l| l.week.is_some());
    let count = |pick: fn(&Table2Line) -> Option<bool>| {
        weeks.clone().filter(|l| pick(l) == Some(true)).count()
    };
    (
        count(|l| l.ann_beats_psc.0),
        count(|l| l.ann_beats_psc.1),
        weeks.clone().count(),
    )
}

/// Where a paper number of Figure 1 comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaperSource {
    /// The text on Figure 1.
    Text,
    /// The averages of the paper's Table 2 (the 50 kWh cluster).
    Table2,
}

/// A saving of ours and the paper's (fractions), with the paper's source.
pub type SavingPair = (Option<f64>, Option<(f64, PaperSource)>);

/// A row of the Figure 1 comparison: a cluster, the savings over conventional control of
/// [`FIGURE1_METHODS`] and PSC-ANN's saving over PSC, ours beside the paper's.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure1Line {
    pub cluster: Cluster,
    pub vs_conventional: Vec<SavingPair>,
    pub ann_vs_psc: SavingPair,
}

/// Figure 1, ours (the `figure1` run) beside the paper's, per cluster.
pub fn figure1_lines(c: &PaperComparison) -> Vec<Figure1Line> {
    let Some(ours) = c.ours("figure1") else {
        return Vec::new();
    };
    Cluster::ALL
        .into_iter()
        .map(|cluster| {
            let from_table2 = |method, reference| {
                (cluster == Cluster::C50)
                    .then(|| paper_table2_saving(c, method, reference))
                    .flatten()
                    .map(|s| (s, PaperSource::Table2))
            };
            let vs_conventional = FIGURE1_METHODS
                .iter()
                .map(|&m| {
                    (
                        method_summary(&ours.summary, cluster, m)
                            .and_then(|s| s.improvement_vs_conventional),
                        from_table2(m, Method::Conventional),
                    )
                })
                .collect();
            let text = c
                .paper
                .figure1
                .psc_ann_vs_psc
                .iter()
                .find(|s| s.cluster == cluster)
                .map(|s| (s.saving, PaperSource::Text));
            let ann_vs_psc = (
                method_summary(&ours.summary, cluster, Method::PSC_ANN)
                    .and_then(|s| s.improvement_vs_psc),
                text.or_else(|| from_table2(Method::PSC_ANN, Method::Psc)),
            );
            Figure1Line {
                cluster,
                vs_conventional,
                ann_vs_psc,
            }
        })
        .collect()
}

/// What makes our single weeks differ from the paper's while the averages agree.
pub const FIDELITY_CAUSE: &str = "Most of the remaining difference comes from the prices: we scale \
    the 2021 day-ahead series by one annual factor, which makes October–November 2021 about three \
    times as dear as January, so our autumn weeks cost 2–3 × the paper's while the paper's autumn \
    weeks are its cheapest; and the household's electricity (169 € a week on average, the same load \
    under every method) carries that price path into every method.";

/// The fidelity of our shipped full-scale Table 2 run, computed by the core from its summary.
pub fn shipped_fidelity(c: &PaperComparison) -> Option<Result<Fidelity, FidelityError>> {
    c.ours(TABLE2_PRESET)
        .map(|r| psc_core::experiment::fidelity(&r.summary))
}

/// A signed correlation with two decimals, `–` where there is none.
fn correlation(v: Option<f64>) -> String {
    v.map(|v| format!("{v:+.2}")).unwrap_or_else(|| "–".into())
}

/// One row of the fidelity table: method, weeks compared, r and MAPE of the weekly costs, r of
/// the weekly savings over conventional control, our average and the paper's (€).
pub fn fidelity_cells(m: &MethodFidelity) -> [String; 7] {
    [
        m.method.label().to_string(),
        m.weeks.len().to_string(),
        correlation(m.cost_r),
        m.cost_mape
            .map(|v| format!("{:.1} %", 100.0 * v))
            .unwrap_or_else(|| "–".into()),
        correlation(m.saving_r),
        euros(m.our_average_eur),
        euros(m.paper_average_eur),
    ]
}

/// The weeks a fidelity leaves out, in words (empty when none is).
pub fn fidelity_gaps(f: &Fidelity) -> String {
    let list = |w: &[u32]| w.iter().map(u32::to_string).collect::<Vec<_>>().join(", ");
    let mut parts: Vec<String> = f
        .methods
        .iter()
        .filter(|m| !m.missing_weeks.is_empty())
        .map(|m| {
            format!(
                "{}: not run in week(s) {}",
                m.method.label(),
                list(&m.missing_weeks)
            )
        })
        .collect();
    if !f.weeks_not_in_paper.is_empty() {
        parts.push(format!(
            "week(s) {} are not in the paper's Table 2",
            list(&f.weeks_not_in_paper)
        ));
    }
    parts.join("; ")
}

pub fn euros(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into())
}

pub fn yes_no(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "yes",
        Some(false) => "no",
        None => "–",
    }
}

/// A saving in per cent (positive: cheaper), `–` where there is none.
pub fn percent(v: Option<f64>) -> String {
    v.map(|v| format!("{:+.1} %", 100.0 * v))
        .unwrap_or_else(|| "–".into())
}

/// The paper's side of a saving: the value and a mark of its source (`*` the text, `†` Table 2).
pub fn paper_percent(v: Option<(f64, PaperSource)>) -> String {
    match v {
        None => "not given".into(),
        Some((v, PaperSource::Text)) => format!("{} *", percent(Some(v))),
        Some((v, PaperSource::Table2)) => format!("{} †", percent(Some(v))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fidelity_cells_are_written_with_their_units() {
        let m = MethodFidelity {
            method: Method::Psc,
            weeks: vec![1, 2, 3],
            missing_weeks: vec![4],
            cost_r: Some(-0.2449),
            cost_mape: Some(0.5612),
            saving_r: None,
            saving_weeks: 0,
            our_average_eur: Some(228.054),
            paper_average_eur: Some(225.3),
        };
        assert_eq!(
            fidelity_cells(&m),
            ["PSC", "3", "-0.24", "56.1 %", "–", "228.05", "225.30"].map(String::from)
        );
        let f = Fidelity {
            name: "t".into(),
            methods: vec![m],
            weeks_not_in_paper: vec![47, 48],
        };
        assert_eq!(
            fidelity_gaps(&f),
            "PSC: not run in week(s) 4; week(s) 47, 48 are not in the paper's Table 2"
        );
    }

    /// A small comparison with distinct numbers, to check each cell's origin.
    fn small() -> PaperComparison {
        let summary = |name: &str, rows: &str, methods: &str| {
            format!(
                r#"{{"name":"{name}","methods":[{methods}],"table2":[{rows}],"loss_curves":[],"notes":[]}}"#
            )
        };
        let week_row = |w: u32, m: &str, cost: f64| {
            format!(
                r#"{{"cluster":"50","week":{w},"method":"{m}","variant":"","weeks":60,"mean_cost_eur":{cost},"mean_hp_cost_eur":1,"mean_comfort_kh":0,"mean_stored_heat_change_kwh":0,"improvement_vs_conventional":null,"hp_improvement_vs_conventional":null}}"#
            )
        };
        let method = |c: &str, m: &str, cost: f64, vs_cc: f64, vs_psc: f64| {
            format!(
                r#"{{"cluster":"{c}","method":"{m}","variant":"","weeks":60,"mean_cost_eur":{cost},"mean_hp_cost_eur":1,"mean_comfort_kh":0,"mean_starts":1,"mean_t_end_c":22,"mean_stored_heat_change_kwh":0,"mean_end_of_week_eur":0,"improvement_vs_conventional":{vs_cc},"hp_improvement_vs_conventional":null,"improvement_vs_psc":{vs_psc},"hp_improvement_vs_psc":null,"mean_overrules":null,"mean_validation_mse":null,"mean_training_seconds":null}}"#
            )
        };
        let t2_rows = [
            week_row(1, "optimal", 8.0),
            week_row(1, "conventional", 10.0),
            week_row(1, "psc", 9.0),
            week_row(1, "psc-ann", 9.5),
        ]
        .join(",");
        let t2_methods = [
            method("50", "optimal", 8.0, 0.2, 0.1),
            method("50", "conventional", 10.0, 0.0, -0.1),
            method("50", "psc", 9.0, 0.1, 0.0),
            method("50", "psc-ann", 9.5, 0.05, -0.05),
        ]
        .join(",");
        let f1_methods = ["25", "50", "80"]
            .iter()
            .flat_map(|c| {
                [
                    method(c, "optimal", 8.0, 0.125, 0.1),
                    method(c, "psc", 9.0, 0.03, 0.0),
                    method(c, "psc-ann", 9.5, 0.04, 0.011),
                ]
            })
            .collect::<Vec<_>>()
            .join(",");
        let text = format!(
            r#"{{"source":"test","paper":{{"reference":"the paper",
              "table2":{{"provenance":"Table 2","methods":["optimal","conventional","psc","psc-ann"],
                "rows":[{{"week":1,"cost_eur":[100,200,180,170]}},{{"week":null,"cost_eur":[100,200,160,150]}}]}},
              "figure1":{{"provenance":"text","psc_ann_vs_psc":[{{"cluster":"80","saving":0.01}},{{"cluster":"25","saving":0.047}}]}}}},
              "ours":[{{"preset":"table2","command":"psclab t2","summary":{}}},
                      {{"preset":"figure1","command":"psclab f1","summary":{}}}]}}"#,
            summary("table2", &t2_rows, &t2_methods),
            summary("figure1", "", &f1_methods),
        );
        super::super::parse(&text).expect("the test comparison parses")
    }

    #[test]
    fn table2_puts_ours_beside_the_papers_week_by_week() {
        let c = small();
        let lines = table2_lines(&c);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].week, Some(1));
        assert_eq!(
            lines[0].costs,
            vec![
                (Some(8.0), Some(100.0)),
                (Some(10.0), Some(200.0)),
                (Some(9.0), Some(180.0)),
                (Some(9.5), Some(170.0)),
            ]
        );
        // Ours: PSC-ANN 9.5 > PSC 9.0; the paper's: 170 < 180.
        assert_eq!(lines[0].ann_beats_psc, (Some(false), Some(true)));
        // The average: ours from the method summary, the paper's from its average row.
        assert_eq!(lines[1].week, None);
        assert_eq!(lines[1].costs[2], (Some(9.0), Some(160.0)));
        assert_eq!(ann_beats_psc_weeks(&lines), (0, 1, 1));
    }

    #[test]
    fn figure1_takes_the_papers_text_and_its_table2_averages() {
        let c = small();
        let f1 = figure1_lines(&c);
        assert_eq!(
            f1.iter().map(|l| l.cluster).collect::<Vec<_>>(),
            Cluster::ALL
        );
        let by = |cluster| f1.iter().find(|l| l.cluster == cluster).unwrap();
        // 25 and 80 kWh: the text gives PSC-ANN over PSC, nothing else.
        assert_eq!(
            by(Cluster::C25).ann_vs_psc,
            (Some(0.011), Some((0.047, PaperSource::Text)))
        );
        assert_eq!(
            by(Cluster::C80).ann_vs_psc.1,
            Some((0.01, PaperSource::Text))
        );
        assert!(
            by(Cluster::C25)
                .vs_conventional
                .iter()
                .all(|s| s.1.is_none())
        );
        // 50 kWh: from Table 2's averages, 1 − 150/160 and 1 − 100/200 …
        let c50 = by(Cluster::C50);
        let (v, src) = c50.ann_vs_psc.1.unwrap();
        assert!((v - (1.0 - 150.0 / 160.0)).abs() < 1e-12);
        assert_eq!(src, PaperSource::Table2);
        assert_eq!(
            c50.vs_conventional[0],
            (Some(0.125), Some((0.5, PaperSource::Table2)))
        );
        assert_eq!(c50.vs_conventional[1].0, Some(0.03));
        // … and written with their source.
        assert_eq!(paper_percent(c50.vs_conventional[0].1), "+50.0 % †");
        assert_eq!(paper_percent(by(Cluster::C25).ann_vs_psc.1), "+4.7 % *");
        assert_eq!(paper_percent(None), "not given");
        assert_eq!(percent(Some(-0.0123)), "-1.2 %");
    }
}
