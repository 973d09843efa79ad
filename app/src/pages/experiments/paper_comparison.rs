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
use psc_core::experiment::{Fidelity, PaperComparison, Summary};

use crate::error::{AppError, parse_precomputed};

mod lines;

pub use lines::{
    FIDELITY_CAUSE, FIGURE1_METHODS, Figure1Line, PaperSource, SavingPair, Table2Line,
    ann_beats_psc_weeks, fidelity_cells, fidelity_gaps, figure1_lines, paper_percent, percent,
    shipped_fidelity, table2_lines,
};
use lines::{euros, yes_no};

/// The embedded comparison, in the core's schema (written by `cargo xtask data --experiments DIR`).
const JSON: &str = include_str!("../../../paper_comparison.json");

/// The methods of the paper's Table 2, in its column order (also the file's `methods`).
pub use psc_core::experiment::TABLE2_METHODS;

/// Parses a comparison.
pub fn parse(text: &str) -> Result<PaperComparison, AppError> {
    parse_precomputed("paper_comparison.json", text)
}

/// The embedded comparison, parsed once.
pub fn comparison() -> Result<&'static PaperComparison, &'static AppError> {
    static PARSED: OnceLock<Result<PaperComparison, AppError>> = OnceLock::new();
    PARSED.get_or_init(|| parse(JSON)).as_ref()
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
            return view! { <p class="error" id="paper-comparison-error">{format!("Not shown: {e}.")}</p> }.into_any();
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
    use super::lines::method_summary;
    use super::*;
    use psc_core::{Cluster, Method};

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
}
