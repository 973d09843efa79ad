//! The Experiments page's precomputed results: `app/paper_comparison.json` (our full-scale `table2`
//! and `figure1` runs beside the paper's numbers) and `app/price_years.json` (Figure 1 on each price
//! year). `cargo xtask data --experiments DIR` writes them from `psclab experiment` summaries and the
//! app embeds them; both go through these types, so the writer and the reader share one schema.

use super::summary::{MethodSummary, Summary};
use crate::building::Cluster;
use crate::method::Method;
use crate::scenario::PriceYear;
use serde::{Deserialize, Serialize};

/// The preset whose per-week rows the comparison keeps (the side-by-side Table 2).
pub const TABLE2_PRESET: &str = "table2";

/// `app/paper_comparison.json`: the paper's numbers and our runs of the same presets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperComparison {
    /// How the file was made.
    pub source: String,
    /// The paper's numbers with their provenance.
    pub paper: PaperNumbers,
    /// Our runs, one per preset.
    pub ours: Vec<PrecomputedRun>,
}

/// The paper's numbers with where they come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperNumbers {
    /// The paper ([`crate::paper::citation`]).
    pub reference: String,
    /// Its Table 2.
    pub table2: PaperTable2,
    /// What its text says about Figure 1 (the bars are an image).
    pub figure1: PaperFigure1,
}

/// The paper's Table 2 as its text has it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperTable2 {
    /// Where the numbers come from, in words.
    pub provenance: String,
    /// The columns of `rows[].cost_eur`.
    pub methods: Vec<Method>,
    /// The test weeks, then the average row.
    pub rows: Vec<PaperTable2Row>,
}

/// A test week of the paper's Table 2 (`None`: its average row) and its mean weekly costs (€).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperTable2Row {
    /// The test week; `None` for the average row (written as `null`).
    pub week: Option<u32>,
    /// Mean weekly cost per method of [`PaperTable2::methods`], €.
    pub cost_eur: Vec<f64>,
}

/// The one sentence of the paper's text that gives numbers for Figure 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperFigure1 {
    /// The sentence, quoted, and why it is all there is.
    pub provenance: String,
    /// PSC-ANN's additional cost reduction over PSC, per cluster the text names.
    pub psc_ann_vs_psc: Vec<ClusterSaving>,
}

/// A saving the paper gives for one cluster.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterSaving {
    /// The cluster the text names.
    pub cluster: Cluster,
    /// A fraction (0.047 = 4.7 %).
    pub saving: f64,
}

/// One of our precomputed runs: the preset, how it was made and its summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrecomputedRun {
    /// The preset's name.
    pub preset: String,
    /// The command that made the summary.
    pub command: String,
    /// Its summary, without what the page does not show.
    pub summary: Summary,
}

impl PrecomputedRun {
    /// The run of `preset` with its `psclab` command. The loss curves (180 networks × 20 epochs at
    /// full scale) and, but for [`TABLE2_PRESET`], the per-week rows are dropped: the page shows
    /// neither, and the app embeds the file.
    pub fn new(preset: &str, mut summary: Summary) -> Self {
        summary.loss_curves.clear();
        if preset != TABLE2_PRESET {
            summary.table2.clear();
        }
        Self {
            preset: preset.to_string(),
            command: format!("psclab experiment --preset {preset} --threads 1 --out {preset}"),
            summary,
        }
    }
}

impl PaperComparison {
    /// Our run of a preset.
    pub fn ours(&self, preset: &str) -> Option<&PrecomputedRun> {
        self.ours.iter().find(|r| r.preset == preset)
    }

    /// The paper's mean weekly cost of a method in a test week (`None`: the average).
    pub fn paper_cost(&self, week: Option<u32>, method: Method) -> Option<f64> {
        let t = &self.paper.table2;
        let column = t.methods.iter().position(|&m| m == method)?;
        t.rows
            .iter()
            .find(|r| r.week == week)
            .and_then(|r| r.cost_eur.get(column).copied())
    }
}

/// `app/price_years.json`: Figure 1 at full scale on each price year.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PriceYearStudy {
    /// How the file was made.
    pub source: String,
    /// One entry per price year, in chronological order.
    pub years: Vec<PriceYearResults>,
}

/// The results of one price year.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PriceYearResults {
    /// The year of the day-ahead prices (written as its number).
    pub price_year: PriceYear,
    /// One row per cluster and method.
    pub methods: Vec<PriceYearRow>,
}

/// One method of one cluster in one price year: the costs and savings of its [`MethodSummary`]
/// (savings as fractions, positive: cheaper), the rest of the summary is not shown.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PriceYearRow {
    /// The cluster.
    pub cluster: Cluster,
    /// The method.
    pub method: Method,
    /// Mean weekly total cost, €.
    pub mean_cost_eur: f64,
    /// Mean weekly cost of the heat pump alone, €.
    pub mean_hp_cost_eur: f64,
    /// Saving over conventional control on the total cost.
    pub improvement_vs_conventional: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_improvement_vs_conventional: Option<f64>,
    /// Saving over PSC on the total cost.
    pub improvement_vs_psc: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_improvement_vs_psc: Option<f64>,
}

impl From<&MethodSummary> for PriceYearRow {
    fn from(m: &MethodSummary) -> Self {
        Self {
            cluster: m.cluster,
            method: m.method,
            mean_cost_eur: m.mean_cost_eur,
            mean_hp_cost_eur: m.mean_hp_cost_eur,
            improvement_vs_conventional: m.improvement_vs_conventional,
            hp_improvement_vs_conventional: m.hp_improvement_vs_conventional,
            improvement_vs_psc: m.improvement_vs_psc,
            hp_improvement_vs_psc: m.hp_improvement_vs_psc,
        }
    }
}

impl PriceYearResults {
    /// The year's rows from its run's summary, in the summary's order. Only the default
    /// hyperparameters' rows: a row is found by cluster and method alone.
    pub fn new(price_year: PriceYear, summary: &Summary) -> Self {
        Self {
            price_year,
            methods: summary
                .methods
                .iter()
                .filter(|m| m.variant.is_empty())
                .map(PriceYearRow::from)
                .collect(),
        }
    }

    /// The row of `method` in `cluster`.
    pub fn row(&self, cluster: Cluster, method: Method) -> Option<&PriceYearRow> {
        self.methods
            .iter()
            .find(|r| r.cluster == cluster && r.method == method)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::WeekRow;

    fn method(cluster: Cluster, method: Method, variant: &str, cost: f64) -> MethodSummary {
        MethodSummary {
            cluster,
            method,
            variant: variant.into(),
            weeks: 2,
            mean_cost_eur: cost,
            mean_hp_cost_eur: cost - 100.0,
            mean_comfort_kh: 0.5,
            mean_starts: 3.0,
            mean_t_end_c: 22.0,
            mean_stored_heat_change_kwh: -1.0,
            mean_end_of_week_eur: 0.0,
            improvement_vs_conventional: Some(0.1),
            hp_improvement_vs_conventional: Some(0.3),
            improvement_vs_psc: Some(0.02),
            hp_improvement_vs_psc: None,
            mean_overrules: Some(4.0),
            mean_validation_mse: None,
            mean_training_seconds: None,
        }
    }

    fn summary(name: &str) -> Summary {
        Summary {
            name: name.into(),
            reference: crate::paper::citation(),
            methods: vec![
                method(Cluster::C25, Method::Psc, "", 210.0),
                method(Cluster::C25, Method::PSC_ANN, "h16", 205.0),
                method(Cluster::C50, Method::PSC_ANN, "", 250.0),
            ],
            table2: vec![WeekRow {
                cluster: Cluster::C50,
                week: 2,
                method: Method::Psc,
                variant: String::new(),
                weeks: 1,
                mean_cost_eur: 251.0,
                mean_hp_cost_eur: 51.0,
                mean_comfort_kh: 0.0,
                mean_stored_heat_change_kwh: 0.0,
                improvement_vs_conventional: None,
                hp_improvement_vs_conventional: None,
            }],
            loss_curves: Vec::new(),
            notes: vec!["a note".into()],
        }
    }

    #[test]
    fn a_run_keeps_its_weeks_only_for_table2() {
        let t2 = PrecomputedRun::new(TABLE2_PRESET, summary("table2"));
        assert_eq!(t2.summary.table2.len(), 1);
        assert_eq!(
            t2.command,
            "psclab experiment --preset table2 --threads 1 --out table2"
        );
        let f1 = PrecomputedRun::new("figure1", summary("figure1"));
        assert!(f1.summary.table2.is_empty());
        assert_eq!(f1.summary.methods, summary("figure1").methods);
        assert_eq!(f1.summary.notes, ["a note"]);
    }

    #[test]
    fn a_price_year_keeps_the_default_rows_and_their_costs() {
        let y = PriceYearResults::new(PriceYear::Y2015, &summary("figure1-2015"));
        assert_eq!(y.methods.len(), 2, "the h16 variant is left out");
        let r = y.row(Cluster::C50, Method::PSC_ANN).unwrap();
        assert_eq!((r.mean_cost_eur, r.mean_hp_cost_eur), (250.0, 150.0));
        assert_eq!(
            (r.improvement_vs_psc, r.hp_improvement_vs_psc),
            (Some(0.02), None)
        );
        assert!(y.row(Cluster::C25, Method::PSC_ANN).is_none());
        let json = serde_json::to_value(&y).unwrap();
        assert_eq!(json["price_year"], 2015);
        assert_eq!(json["methods"][0]["cluster"], "25");
        assert_eq!(
            json["methods"][0]["hp_improvement_vs_psc"],
            serde_json::Value::Null
        );
        assert_eq!(serde_json::from_value::<PriceYearResults>(json).unwrap(), y);
    }

    #[test]
    fn the_paper_cost_is_found_by_week_and_column() {
        let c = PaperComparison {
            source: "test".into(),
            paper: PaperNumbers {
                reference: "the paper".into(),
                table2: PaperTable2 {
                    provenance: "Table 2".into(),
                    methods: vec![Method::Psc, Method::PSC_ANN],
                    rows: vec![
                        PaperTable2Row {
                            week: Some(2),
                            cost_eur: vec![180.0, 170.0],
                        },
                        PaperTable2Row {
                            week: None,
                            cost_eur: vec![160.0, 150.0],
                        },
                    ],
                },
                figure1: PaperFigure1 {
                    provenance: "text".into(),
                    psc_ann_vs_psc: vec![ClusterSaving {
                        cluster: Cluster::C80,
                        saving: 0.01,
                    }],
                },
            },
            ours: vec![PrecomputedRun::new("figure1", summary("figure1"))],
        };
        assert_eq!(c.paper_cost(Some(2), Method::PSC_ANN), Some(170.0));
        assert_eq!(c.paper_cost(None, Method::Psc), Some(160.0));
        assert_eq!(c.paper_cost(Some(3), Method::Psc), None);
        assert_eq!(c.paper_cost(None, Method::Optimal), None);
        assert!(c.ours("figure1").is_some() && c.ours("table2").is_none());
        let json = serde_json::to_string(&c).unwrap();
        assert!(
            json.contains(r#"{"week":null,"cost_eur":[160.0,150.0]}"#),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<PaperComparison>(&json).unwrap(), c);
    }
}
