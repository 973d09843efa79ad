//! The paper's Table 2 and Figure 1 beside ours, on the Experiments page before anything is run:
//! our full-scale runs of the `table2` and `figure1` presets (2021 prices, end of week free) and the
//! paper's numbers, joined by `cargo xtask data --experiments DIR` into `paper_comparison.json`
//! (the paper's Table 2 as its text has it, and the one sentence that gives Figure 1's PSC-ANN edge;
//! the figure's bars are an image). Where the paper gives no number for a cell, it says so; the 50
//! kWh cluster's Figure 1 savings follow from the paper's Table 2 averages. Above the side-by-side
//! Table 2, and under the user's own Table 2 run, the core's week-by-week fidelity figures
//! ([`psc_core::experiment::fidelity`], docs/fidelity.md), computed from the run's summary.

use std::sync::OnceLock;

use leptos::prelude::*;
use psc_core::experiment::{Fidelity, FidelityError, MethodFidelity, MethodSummary, Summary};
use psc_core::{Cluster, Method};
use serde::Deserialize;

const JSON: &str = include_str!("../../../paper_comparison.json");

/// The methods of the paper's Table 2, in its column order (also the file's `methods`).
pub use psc_core::experiment::TABLE2_METHODS;

/// The methods whose saving over conventional control Figure 1 shows.
pub const FIGURE1_METHODS: [Method; 3] = [Method::Optimal, Method::Psc, Method::PSC_ANN];

/// The committed comparison.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Comparison {
    pub source: String,
    pub paper: Paper,
    pub ours: Vec<OurRun>,
}

/// The paper's numbers with where they come from.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Paper {
    pub reference: String,
    pub table2: PaperTable2,
    pub figure1: PaperFigure1,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperTable2 {
    pub provenance: String,
    /// The columns of `rows[].cost_eur`.
    pub methods: Vec<Method>,
    pub rows: Vec<PaperRow>,
}

/// A test week of the paper's Table 2 (`None`: its average row) and its mean weekly costs (€).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperRow {
    pub week: Option<u32>,
    pub cost_eur: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperFigure1 {
    pub provenance: String,
    /// PSC-ANN's additional cost reduction over PSC, per cluster the text names.
    pub psc_ann_vs_psc: Vec<ClusterSaving>,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct ClusterSaving {
    pub cluster: Cluster,
    /// A fraction (0.047 = 4.7 %).
    pub saving: f64,
}

/// One of our precomputed runs: the preset, how it was made and its summary.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct OurRun {
    pub preset: String,
    pub command: String,
    pub summary: Summary,
}

/// Parses a comparison.
pub fn parse(text: &str) -> Result<Comparison, String> {
    serde_json::from_str(text).map_err(|e| e.to_string())
}

/// The embedded comparison, parsed once.
pub fn comparison() -> Result<&'static Comparison, &'static str> {
    static PARSED: OnceLock<Result<Comparison, String>> = OnceLock::new();
    PARSED
        .get_or_init(|| parse(JSON))
        .as_ref()
        .map_err(|e| e.as_str())
}

impl Comparison {
    /// Our run of a preset.
    pub fn ours(&self, preset: &str) -> Option<&OurRun> {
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

    /// The paper's saving of a method over `reference` on the average of Table 2 (50 kWh).
    fn paper_table2_saving(&self, method: Method, reference: Method) -> Option<f64> {
        Some(1.0 - self.paper_cost(None, method)? / self.paper_cost(None, reference)?)
    }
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

fn method_summary(summary: &Summary, cluster: Cluster, method: Method) -> Option<&MethodSummary> {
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
pub fn table2_lines(c: &Comparison) -> Vec<Table2Line> {
    let Some(ours) = c.ours("table2") else {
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
pub fn figure1_lines(c: &Comparison) -> Vec<Figure1Line> {
    let Some(ours) = c.ours("figure1") else {
        return Vec::new();
    };
    Cluster::ALL
        .into_iter()
        .map(|cluster| {
            let from_table2 = |method, reference| {
                (cluster == Cluster::C50)
                    .then(|| c.paper_table2_saving(method, reference))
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
pub fn shipped_fidelity(c: &Comparison) -> Option<Result<Fidelity, FidelityError>> {
    c.ours("table2")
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

/// The fidelity figures of a run as a table with the id `id`.
#[component]
pub fn FidelityTable(
    /// The figures.
    fidelity: Fidelity,
    /// The table's id (its caption and note derive theirs from it).
    id: &'static str,
    /// What run the figures are of, for the caption.
    of: String,
) -> impl IntoView {
    let (caption_id, note_id) = (format!("{id}-caption"), format!("{id}-note"));
    let (labelled_by, described_by) = (caption_id.clone(), note_id.clone());
    let head = [
        "Method",
        "Weeks",
        "r (cost)",
        "MAPE (cost)",
        "r (saving vs. conventional)",
        "Average, ours (€)",
        "Average, paper (€)",
    ]
    .into_iter()
    .map(|h| view! { <th scope="col">{h}</th> })
    .collect_view();
    let body = fidelity
        .methods
        .iter()
        .map(|m| {
            let [name, rest @ ..] = fidelity_cells(m);
            let tds = rest
                .into_iter()
                .map(|t| view! { <td>{t}</td> })
                .collect_view();
            view! { <tr data-method=m.method.name()><th scope="row">{name}</th>{tds}</tr> }
        })
        .collect_view();
    let gaps = fidelity_gaps(&fidelity);
    view! {
        <div class="table-scroll" role="region" tabindex="0" aria-labelledby=labelled_by>
        <table class="results" id=id aria-describedby=described_by>
            <caption id=caption_id>{format!("Week by week against the paper's Table 2: {of}")}</caption>
            <thead><tr>{head}</tr></thead>
            <tbody>{body}</tbody>
        </table>
        </div>
        <p class="hint" id=note_id>
            "r: Pearson correlation of the weekly mean costs (1: the same ups and downs), MAPE: mean of "
            "|ours − paper's| ÷ paper's, saving: 1 − cost ÷ conventional control's cost in the week; "
            "averages over the weeks compared. "
            {(!gaps.is_empty()).then(|| format!("Left out: {gaps}."))}
        </p>
    }
}

/// The fidelity of the user's own run, when it is a Table 2 run with weeks of the paper's table
/// (`None` otherwise: nothing to compare).
pub fn run_fidelity_view(
    config: &psc_core::experiment::ExperimentConfig,
    summary: &Summary,
) -> Option<AnyView> {
    if !psc_core::experiment::is_table2_config(config) {
        return None;
    }
    let f = psc_core::experiment::fidelity(summary).ok()?;
    let of = format!("this {} run", config.name);
    Some(view! { <FidelityTable fidelity=f id="exp-fidelity" of=of/> }.into_any())
}

fn euros(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into())
}

fn yes_no(v: Option<bool>) -> &'static str {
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

/// The section: both comparisons with their sources and a button to run each preset live.
#[component]
pub fn PaperComparisonSection(
    /// Runs a preset live (the page's form and workers).
    on_run: Callback<String>,
    /// Whether an experiment is running (the buttons are disabled).
    running: Signal<bool>,
) -> impl IntoView {
    let c = match comparison() {
        Ok(c) => c,
        Err(e) => {
            return view! { <p class="error" id="paper-comparison-error">{format!("The precomputed results could not be read: {e}")}</p> }.into_any();
        }
    };
    let t2 = table2_lines(c);
    let (ours_wins, paper_wins, weeks) = ann_beats_psc_weeks(&t2);
    let fidelity = shipped_fidelity(c).map(|f| match f {
        Ok(f) => {
            let of = "our precomputed table2 run, computed from its summary".to_string();
            view! {
                <FidelityTable fidelity=f id="paper-fidelity" of=of/>
                <p id="paper-fidelity-cause">{FIDELITY_CAUSE}</p>
            }
            .into_any()
        }
        Err(e) => {
            view! { <p class="error" id="paper-fidelity-error">{e.to_string()}</p> }.into_any()
        }
    });
    let head = TABLE2_METHODS
        .iter()
        .map(|m| view! { <th scope="colgroup" colspan="2">{m.label()}</th> })
        .collect_view();
    let sub_head = TABLE2_METHODS
        .iter()
        .map(|_| view! { <th scope="col">"ours"</th><th scope="col">"paper"</th> })
        .collect_view();
    let body = t2
        .iter()
        .map(|l| {
            let name = l
                .week
                .map_or("average".to_string(), |w| w.to_string());
            let class = if l.week.is_none() { "average" } else { "" };
            let cells = l
                .costs
                .iter()
                .map(|&(ours, paper)| {
                    view! { <td class="ours">{euros(ours)}</td><td class="paper">{euros(paper)}</td> }
                })
                .collect_view();
            view! {
                <tr class=class>
                    <th scope="row">{name}</th>
                    {cells}
                    <td class="ours">{yes_no(l.ann_beats_psc.0)}</td>
                    <td class="paper">{yes_no(l.ann_beats_psc.1)}</td>
                </tr>
            }
        })
        .collect_view();
    let f1 = figure1_lines(c);
    let f1_head = FIGURE1_METHODS
        .iter()
        .map(|m| view! { <th scope="colgroup" colspan="2">{format!("{} vs. conventional", m.label())}</th> })
        .collect_view();
    let f1_sub = (0..=FIGURE1_METHODS.len())
        .map(|_| view! { <th scope="col">"ours"</th><th scope="col">"paper"</th> })
        .collect_view();
    let f1_body = f1
        .iter()
        .map(|l| {
            let cells = l
                .vs_conventional
                .iter()
                .chain(std::iter::once(&l.ann_vs_psc))
                .map(|&(ours, paper)| {
                    view! { <td class="ours">{percent(ours)}</td><td class="paper">{paper_percent(paper)}</td> }
                })
                .collect_view();
            view! { <tr><th scope="row">{format!("{} kWh/(m²·a)", l.cluster)}</th>{cells}</tr> }
        })
        .collect_view();
    let command = |p: &str| c.ours(p).map(|r| r.command.clone()).unwrap_or_default();
    let run_button = move |id: &'static str, preset: &'static str, label: &'static str| {
        view! {
            <button id=id class="btn secondary" type="button" prop:disabled=move || running.get()
                on:click=move |_| on_run.run(preset.to_string())>{label}</button>
        }
    };
    view! {
        <section id="paper-comparison" aria-labelledby="paper-comparison-title">
            <h3 id="paper-comparison-title">"The paper's Table 2 and Figure 1 beside ours"</h3>
            <p>
                "Precomputed at full scale with this app's core ("<code>{command("table2")}</code>", "
                <code>{command("figure1")}</code>"; 2021 prices, end of week free), beside the numbers of "
                {c.paper.reference.clone()}". Our weather is the DWD test reference year and our household "
                "profile BDEW's, not 2021's, so single weeks differ from the paper's; the comparison is in "
                "the ordering and the size of the savings."
            </p>
            {fidelity}
            <div class="table-scroll" role="region" tabindex="0" aria-labelledby="paper-table2-caption">
            <table class="results" id="paper-table2" aria-describedby="paper-table2-note">
                <caption id="paper-table2-caption">"Table 2: mean weekly cost (€) per test week, 50 kWh/(m²·a) cluster, 20 buildings × 3 runs — ours and the paper's"</caption>
                <thead>
                    <tr><th scope="col" rowspan="2">"Week"</th>{head}<th scope="colgroup" colspan="2">"PSC-ANN cheaper than PSC"</th></tr>
                    <tr>{sub_head}<th scope="col">"ours"</th><th scope="col">"paper"</th></tr>
                </thead>
                <tbody>{body}</tbody>
            </table>
            </div>
            <p class="hint" id="paper-table2-note">
                {format!("PSC-ANN is cheaper than PSC in {ours_wins} of {weeks} weeks in ours, {paper_wins} of {weeks} in the paper. Paper: {}.", c.paper.table2.provenance)}
            </p>
            <p>{run_button("paper-run-table2", "table2", "Run Table 2 live")}
                " (in this browser's Web Workers; natively it takes 75 s on one core)"</p>
            <div class="table-scroll" role="region" tabindex="0" aria-labelledby="paper-figure1-caption">
            <table class="results" id="paper-figure1" aria-describedby="paper-figure1-note">
                <caption id="paper-figure1-caption">"Figure 1: saving on the total cost (positive: cheaper), 20 buildings × 20 weeks × 3 runs per cluster — ours and the paper's"</caption>
                <thead>
                    <tr><th scope="col" rowspan="2">"Cluster"</th>{f1_head}<th scope="colgroup" colspan="2">"PSC-ANN vs. PSC"</th></tr>
                    <tr>{f1_sub}</tr>
                </thead>
                <tbody>{f1_body}</tbody>
            </table>
            </div>
            <p class="hint" id="paper-figure1-note">
                "* "{c.paper.figure1.provenance.clone()}" † from the paper's Table 2 averages (50 kWh). "
                "Ours: 1 − mean cost ÷ the reference's mean cost."
            </p>
            <p>{run_button("paper-run-figure1", "figure1", "Run Figure 1 live")}
                " (three clusters: natively 4 min on one core)"</p>
        </section>
    }
    .into_any()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_comparison_has_both_presets_and_the_paper() {
        let c = comparison().expect("paper_comparison.json parses");
        assert_eq!(c.paper.table2.methods, TABLE2_METHODS);
        assert_eq!(c.paper.table2.rows.len(), 21);
        assert_eq!(c.paper_cost(Some(2), Method::PSC_ANN), Some(178.63));
        assert_eq!(c.paper_cost(None, Method::Conventional), Some(234.90));
        for preset in ["table2", "figure1"] {
            let run = c.ours(preset).unwrap_or_else(|| panic!("{preset}"));
            assert_eq!(run.summary.name, preset);
            assert!(run.summary.loss_curves.is_empty(), "kept small");
        }
        let lines = table2_lines(c);
        assert_eq!(lines.len(), 21);
        assert!(
            lines
                .iter()
                .all(|l| l.costs.iter().all(|(o, p)| o.is_some() && p.is_some()))
        );
        let (_, paper_wins, weeks) = ann_beats_psc_weeks(&lines);
        // The paper: "in three out of 20 weeks, PSC leads to lower costs compared to PSC-ANN".
        assert_eq!((paper_wins, weeks), (17, 20));
        let f1 = figure1_lines(c);
        assert_eq!(f1.len(), 3);
        assert!(
            f1.iter()
                .all(|l| l.vs_conventional.iter().all(|s| s.0.is_some()))
        );
    }

    #[test]
    fn the_embedded_paper_table_is_the_cores() {
        let c = comparison().unwrap();
        let rows = &c.paper.table2.rows;
        for (row, core) in rows.iter().zip(psc_core::experiment::PAPER_TABLE2) {
            assert_eq!(row.week, Some(core.week));
            assert_eq!(row.cost_eur, core.cost_eur);
        }
        assert_eq!(
            rows[20].cost_eur,
            psc_core::experiment::PAPER_TABLE2_AVERAGE
        );
    }

    #[test]
    fn the_shipped_run_gets_its_fidelity_from_the_core() {
        let c = comparison().unwrap();
        let f = shipped_fidelity(c)
            .expect("a table2 run")
            .expect("its fidelity");
        assert_eq!(
            f.methods.iter().map(|m| m.method).collect::<Vec<_>>(),
            TABLE2_METHODS
        );
        let summary = &c.ours("table2").unwrap().summary;
        for m in &f.methods {
            assert_eq!(m.weeks.len(), 20, "{}", m.method);
            let r = m.cost_r.unwrap();
            assert!((-1.0..=1.0).contains(&r), "{}: {r}", m.method);
            assert!(m.cost_mape.unwrap() > 0.0);
            // Every week has the same 60 records, so the mean of the weeks is the run's mean.
            let whole = method_summary(summary, Cluster::C50, m.method).unwrap();
            assert!((m.our_average_eur.unwrap() - whole.mean_cost_eur).abs() < 1e-9);
            let paper = c.paper_cost(None, m.method).unwrap();
            assert!((m.paper_average_eur.unwrap() - paper).abs() <= 0.005 + 1e-9);
        }
        assert!(fidelity_gaps(&f).is_empty());
        assert!(FIDELITY_CAUSE.contains("annual factor") && FIDELITY_CAUSE.contains("household"));
    }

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
    fn small() -> Comparison {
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
        parse(&text).expect("the test comparison parses")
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
