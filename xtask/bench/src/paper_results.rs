//! `cargo xtask data --experiments DIR`: the Experiments page's precomputed results, in the core's
//! schema ([`psc_core::experiment::PaperComparison`], [`psc_core::experiment::PriceYearStudy`]).
//! `app/paper_comparison.json` joins our full-scale runs of the `table2` and `figure1` presets
//! (`psclab experiment --preset table2 --out DIR/table2`, the same for `figure1`; their
//! `summary.json`, without what the page does not show) with the paper's numbers, read from the
//! paper's text in `../shared/paper/paper.tex.txt`: Table 2 (mean weekly cost per test week, 50 kWh
//! cluster) and the sentence that gives Figure 1's PSC-ANN-over-PSC range (the figure's bars are an
//! image). `app/price_years.json` holds the costs and savings of the `figure1-YYYY` runs
//! (`DIR/figure1-2015`, …, and `DIR/figure1` for 2021).

use anyhow::{Context, Result, anyhow, bail, ensure};
use psc_core::experiment::{
    ClusterSaving, PAPER_TABLE2, PAPER_TABLE2_AVERAGE, PaperComparison, PaperFigure1, PaperNumbers,
    PaperTable2, PaperTable2Row, PrecomputedRun, PriceYearResults, PriceYearStudy, Summary,
    TABLE2_METHODS, preset,
};
use psc_core::scenario::PriceYear;
use serde::Serialize;
use std::fs;
use std::path::{Path, PathBuf};
use xtask::cmd::root;

/// The presets the page shows precomputed, in its order.
pub const PRESETS: [&str; 2] = ["table2", "figure1"];

/// The comparison's file in the app's folder.
pub const COMPARISON_FILE: &str = "paper_comparison.json";

/// The price-year study's file in the app's folder.
pub const PRICE_YEARS_FILE: &str = "price_years.json";

/// The app's folder, which holds the committed files.
pub fn default_app_dir() -> PathBuf {
    root().join("app")
}

/// The paper's text in the shared folder.
pub fn paper_text_file(shared: &Path) -> PathBuf {
    shared.join("paper").join("paper.tex.txt")
}

/// One row of the paper's Table 2: a test week (`None`: the average) and the four mean costs.
#[derive(Debug, PartialEq)]
pub struct PaperRow {
    pub week: Option<u32>,
    pub cost_eur: [f64; 4],
}

/// The rows of the paper's Table 2 (`table_averages_costs`): `1 & 269.52 & … \\` up to `Average`.
pub fn paper_table2(tex: &str) -> Result<Vec<PaperRow>> {
    let label = tex
        .find("\\label{table_averages_costs}")
        .ok_or_else(|| anyhow!("the paper's text has no table_averages_costs"))?;
    let start = tex[..label]
        .rfind("\\begin{tabular}")
        .ok_or_else(|| anyhow!("no tabular before table_averages_costs"))?;
    let mut rows = Vec::new();
    for line in tex[start..label].lines() {
        let cells: Vec<&str> = line
            .trim()
            .trim_end_matches("\\\\")
            .split('&')
            .map(str::trim)
            .collect();
        if cells.len() != 5 {
            continue;
        }
        let week = match cells[0] {
            "Average" => None,
            w => match w.parse::<u32>() {
                Ok(w) => Some(w),
                Err(_) => continue, // the header
            },
        };
        let mut cost_eur = [0.0; 4];
        for (c, text) in cost_eur.iter_mut().zip(&cells[1..]) {
            *c = text
                .parse()
                .with_context(|| format!("Table 2: {line:?}: {text:?} is not a number"))?;
        }
        rows.push(PaperRow { week, cost_eur });
    }
    ensure!(
        rows.len() == 21 && rows.last().is_some_and(|r| r.week.is_none()),
        "Table 2: expected 20 weeks and the average, found {} rows",
        rows.len()
    );
    Ok(rows)
}

/// Checks the Table 2 read from the paper's text against the core's copy
/// ([`psc_core::experiment::PAPER_TABLE2`], which the fidelity figures use), so the two cannot
/// disagree: the same weeks in the same order, the same costs and the same average row.
pub fn check_against_core(rows: &[PaperRow]) -> Result<()> {
    let core = PAPER_TABLE2
        .iter()
        .map(|r| (Some(r.week), r.cost_eur))
        .chain(std::iter::once((None, PAPER_TABLE2_AVERAGE)));
    ensure!(
        rows.len() == PAPER_TABLE2.len() + 1,
        "Table 2: the paper's text has {} rows, the core's table {}",
        rows.len(),
        PAPER_TABLE2.len() + 1
    );
    for (row, (week, cost_eur)) in rows.iter().zip(core) {
        let name = |w: Option<u32>| w.map_or("the average".to_string(), |w| format!("week {w}"));
        ensure!(
            row.week == week && row.cost_eur == cost_eur,
            "Table 2: the paper's text has {} {:?}, the core's table (core/src/experiment/fidelity.rs) \
             {} {:?}",
            name(row.week),
            row.cost_eur,
            name(week),
            cost_eur
        );
    }
    Ok(())
}

/// Figure 1 in the paper's words: PSC-ANN's additional cost reduction over PSC per cluster, from
/// "ranges between $1\%$ for the 80 kWh buildings and $4.7\%$ for the 25 kWh buildings".
pub fn paper_figure1(tex: &str) -> Result<(String, Vec<(String, f64)>)> {
    let anchor = "The additional cost reduction using an ANN";
    let at = tex
        .find(anchor)
        .ok_or_else(|| anyhow!("the paper's text has no {anchor:?}"))?;
    let sentence_end = tex[at..].find(".\n").map_or(tex.len(), |e| at + e + 1);
    let sentence = &tex[at..sentence_end];
    let mut values = Vec::new();
    let mut rest = sentence;
    while let Some(open) = rest.find('$') {
        let after = &rest[open + 1..];
        let close = after
            .find("\\%$")
            .ok_or_else(|| anyhow!("unclosed percentage in {sentence:?}"))?;
        let value: f64 = after[..close].parse()?;
        let tail = &after[close + 3..];
        let cluster = tail
            .trim_start()
            .strip_prefix("for the ")
            .and_then(|t| t.split_once(" kWh"))
            .map(|(c, _)| c.to_string())
            .ok_or_else(|| anyhow!("no cluster after {value} % in {sentence:?}"))?;
        values.push((cluster, value / 100.0));
        rest = tail;
    }
    if values.is_empty() {
        bail!("no percentages in {sentence:?}");
    }
    Ok((
        sentence.trim().replace('$', "").replace("\\%", " %"),
        values,
    ))
}

/// How `app/paper_comparison.json` was made.
pub const COMPARISON_SOURCE: &str = "cargo xtask data --experiments DIR (xtask/bench/src/paper_results.rs): \
    our runs of the table2 and figure1 presets (2021 prices, end of week free) and the paper's numbers";

/// How `app/price_years.json` was made.
pub const PRICE_YEARS_SOURCE: &str = "psclab experiment --preset figure1-YYYY (figure1 for 2021), full \
    scale, end of week free; regenerate with the commands in README.md (Price years)";

/// The paper's numbers from its text: Table 2 (checked against the core's copy) and the sentence on
/// Figure 1.
pub fn paper_numbers(tex: &str) -> Result<PaperNumbers> {
    let table2 = paper_table2(tex)?;
    check_against_core(&table2)?;
    let (sentence, figure1) = paper_figure1(tex)?;
    let psc_ann_vs_psc = figure1
        .into_iter()
        .map(|(cluster, saving)| {
            let cluster = cluster
                .parse()
                .with_context(|| format!("Figure 1: the text's cluster {cluster:?}"))?;
            Ok(ClusterSaving { cluster, saving })
        })
        .collect::<Result<_>>()?;
    Ok(PaperNumbers {
        reference: psc_core::paper::citation(),
        table2: PaperTable2 {
            provenance:
                "the paper's Table 2: average electricity costs in € per week for the 50 kWh \
                         buildings, averaged over 20 buildings and three runs"
                    .to_string(),
            methods: TABLE2_METHODS.to_vec(),
            rows: table2
                .iter()
                .map(|r| PaperTable2Row {
                    week: r.week,
                    cost_eur: r.cost_eur.to_vec(),
                })
                .collect(),
        },
        figure1: PaperFigure1 {
            provenance: format!(
                "the paper's text on Figure 1 (its bars are an image without numbers): “{sentence}”"
            ),
            psc_ann_vs_psc,
        },
    })
}

/// The comparison document: the paper's numbers and our summaries of [`PRESETS`], in that order.
pub fn comparison(paper: PaperNumbers, summaries: [Summary; PRESETS.len()]) -> PaperComparison {
    PaperComparison {
        source: COMPARISON_SOURCE.to_string(),
        paper,
        ours: PRESETS
            .iter()
            .zip(summaries)
            .map(|(preset, summary)| PrecomputedRun::new(preset, summary))
            .collect(),
    }
}

/// The preset of the price-year study for a year (`figure1` is 2021's).
pub fn price_year_preset(year: PriceYear) -> String {
    if year == PriceYear::default() {
        "figure1".to_string()
    } else {
        format!("figure1-{year}")
    }
}

/// The price-year study from the summaries of its runs, in the given order.
pub fn price_years(summaries: &[(PriceYear, Summary)]) -> PriceYearStudy {
    PriceYearStudy {
        source: PRICE_YEARS_SOURCE.to_string(),
        years: summaries
            .iter()
            .map(|(year, summary)| PriceYearResults::new(*year, summary))
            .collect(),
    }
}

/// The summary of a preset's `psclab experiment` output in `dir/<preset>/summary.json`.
fn read_summary(dir: &Path, preset: &str) -> Result<Summary> {
    let path = dir.join(preset).join("summary.json");
    let text = fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} (run `psclab experiment --preset {preset} --out {}` first)",
            path.display(),
            dir.join(preset).display()
        )
    })?;
    let summary: Summary =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    ensure!(
        summary.name == preset,
        "{} is the summary of {:?}, not {preset:?}",
        path.display(),
        summary.name
    );
    Ok(summary)
}

/// The summaries of the price-year study's runs in `runs`, one per [`PriceYear::ALL`].
fn read_price_year_summaries(runs: &Path) -> Result<Vec<(PriceYear, Summary)>> {
    PriceYear::ALL
        .into_iter()
        .map(|year| {
            let name = price_year_preset(year);
            let config = preset(&name).ok_or_else(|| anyhow!("no preset {name:?}"))?;
            ensure!(
                config.scenario.price_year == year,
                "the preset {name:?} runs on {} prices, not {year}",
                config.scenario.price_year
            );
            Ok((year, read_summary(runs, &name)?))
        })
        .collect()
}

/// Pretty JSON with a final newline; `indent` as the committed file has it.
fn write_json(value: &impl Serialize, indent: &[u8], out: &Path) -> Result<()> {
    let mut text = Vec::new();
    let formatter = serde_json::ser::PrettyFormatter::with_indent(indent);
    value.serialize(&mut serde_json::Serializer::with_formatter(
        &mut text, formatter,
    ))?;
    text.push(b'\n');
    fs::write(out, text).with_context(|| format!("writing {}", out.display()))
}

/// Writes the comparison of the runs in `runs` (`table2/`, `figure1/`) with the paper's text in
/// `shared`, and the price-year study of the runs `figure1-YYYY/` (and `figure1/` for 2021), into
/// `app_dir`.
pub fn write_precomputed(shared: &Path, runs: &Path, app_dir: &Path) -> Result<Vec<PathBuf>> {
    let paper = paper_text_file(shared);
    let tex = fs::read_to_string(&paper)
        .with_context(|| format!("reading the paper's text {}", paper.display()))?;
    let [table2, figure1] = PRESETS.map(|p| read_summary(runs, p));
    let doc = comparison(paper_numbers(&tex)?, [table2?, figure1?]);
    let study = price_years(&read_price_year_summaries(runs)?);
    let comparison_file = app_dir.join(COMPARISON_FILE);
    let study_file = app_dir.join(PRICE_YEARS_FILE);
    write_json(&doc, b"  ", &comparison_file)?;
    write_json(&study, b" ", &study_file)?;
    Ok(vec![comparison_file, study_file])
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::experiment::{Experiment, TABLE2_PRESET, TABLE2_WEEKS};
    use psc_core::scenario::ScenarioSet;
    use psc_core::{Cluster, Method};
    use serde_json::Value;
    use std::collections::BTreeSet;
    use std::ops::ControlFlow;

    const TEX: &str = "\\begin{tabular}{lcccc}\n    \\toprule\n    Week & A & B & PSC & PSC-ANN \\\\\n\
        \\midrule\n    1 & 269.52 & 323.33 & 316.00 & 317.91 \\\\\n";

    fn table(weeks: usize) -> String {
        let mut t = TEX.to_string();
        for w in 2..=weeks {
            t.push_str(&format!("    {w} & 1.5 & 2 & 3 & 4.25 \\\\\n"));
        }
        t + "    \\midrule\n    Average & 202.44 & 234.90 & 225.30 & 220.05 \\\\\n  \\end{tabular}\n  \\label{table_averages_costs}\n"
    }

    #[test]
    fn the_paper_table_is_read_row_by_row() {
        let rows = paper_table2(&table(20)).unwrap();
        assert_eq!(rows.len(), 21);
        assert_eq!(
            rows[0],
            PaperRow {
                week: Some(1),
                cost_eur: [269.52, 323.33, 316.0, 317.91]
            }
        );
        assert_eq!(rows[19].cost_eur, [1.5, 2.0, 3.0, 4.25]);
        assert_eq!(
            rows[20],
            PaperRow {
                week: None,
                cost_eur: [202.44, 234.9, 225.3, 220.05]
            }
        );
        let short = paper_table2(&table(19)).unwrap_err();
        assert!(short.to_string().contains("found 20 rows"), "{short}");
        assert!(paper_table2("no table").is_err());
        let bad = table(20).replace("4.25", "4,25");
        assert!(
            paper_table2(&bad)
                .unwrap_err()
                .to_string()
                .contains("\"4,25\"")
        );
    }

    #[test]
    fn the_figure1_sentence_gives_a_saving_per_cluster() {
        let tex = "PSC-ANN outperforms PSC. The additional cost reduction using an ANN to calculate \
                   the control actions ranges between $1\\%$ for the 80 kWh buildings and $4.7\\%$ for \
                   the 25 kWh buildings.\n\nNext.";
        let (sentence, values) = paper_figure1(tex).unwrap();
        assert_eq!(
            values,
            vec![("80".to_string(), 0.01), ("25".to_string(), 0.047)]
        );
        assert!(sentence.starts_with("The additional") && sentence.ends_with("buildings."));
        assert!(
            sentence.contains("between 1 % for the 80 kWh"),
            "{sentence}"
        );
        assert!(paper_figure1("nothing").is_err());
    }

    /// The core's table written as the paper's text has it.
    fn core_table() -> String {
        let line = |week: String, c: [f64; 4]| {
            format!(
                "    {week} & {:.2} & {:.2} & {:.2} & {:.2} \\\\\n",
                c[0], c[1], c[2], c[3]
            )
        };
        let mut t = "\\begin{tabular}{lcccc}\n".to_string();
        for r in &PAPER_TABLE2 {
            t += &line(r.week.to_string(), r.cost_eur);
        }
        t += &line("Average".into(), PAPER_TABLE2_AVERAGE);
        t + "  \\end{tabular}\n  \\label{table_averages_costs}\n"
    }

    #[test]
    fn the_papers_text_must_equal_the_cores_table() {
        let tex = core_table();
        let rows = paper_table2(&tex).unwrap();
        check_against_core(&rows).unwrap();
        // One cent off in week 46 (conventional control), or the average row: refused by name.
        let e = check_against_core(&paper_table2(&tex.replace("188.46", "188.47")).unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("week 46") && e.contains("188.47"), "{e}");
        let e = check_against_core(&paper_table2(&tex.replace("220.05", "220.06")).unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("the average"), "{e}");
        // The made-up table of the other tests is not the paper's.
        assert!(check_against_core(&paper_table2(&table(20)).unwrap()).is_err());
    }

    /// The shared paper's real text, where it is present (it is not part of the repository).
    #[test]
    fn the_shared_paper_gives_table2_and_figure1() {
        let path = paper_text_file(&crate::data::default_shared_dir());
        let Ok(tex) = fs::read_to_string(&path) else {
            eprintln!("skipped: no {}", path.display());
            return;
        };
        let rows = paper_table2(&tex).unwrap();
        check_against_core(&rows).unwrap();
        assert_eq!(rows[1].week, Some(2));
        assert_eq!(rows[20].cost_eur, [202.44, 234.90, 225.30, 220.05]);
        let (_, f1) = paper_figure1(&tex).unwrap();
        assert_eq!(f1.len(), 2);
        // The committed comparison holds the paper's numbers as its text has them.
        assert_eq!(committed_comparison().paper, paper_numbers(&tex).unwrap());
    }

    /// The sentence of the paper's text on Figure 1.
    const FIGURE1_SENTENCE: &str = "The additional cost reduction using an ANN to calculate the \
        control actions ranges between $1\\%$ for the 80 kWh buildings and $4.7\\%$ for the 25 kWh \
        buildings.\n";

    fn committed_text(file: &str) -> String {
        let path = default_app_dir().join(file);
        fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    fn committed_comparison() -> PaperComparison {
        serde_json::from_str(&committed_text(COMPARISON_FILE)).expect("the comparison's schema")
    }

    fn committed_study() -> PriceYearStudy {
        serde_json::from_str(&committed_text(PRICE_YEARS_FILE)).expect("the price years' schema")
    }

    /// The committed file as a JSON value, and the schema's value of it written again: equal but
    /// for the summaries' `reference`, which the committed summaries predate (read as empty).
    fn written_again<T: Serialize + serde::de::DeserializeOwned>(file: &str) -> (Value, Value) {
        let committed: Value = serde_json::from_str(&committed_text(file)).unwrap();
        let parsed: T = serde_json::from_value(committed.clone()).unwrap();
        let mut again = serde_json::to_value(&parsed).unwrap();
        let summaries = again.get_mut("ours").and_then(Value::as_array_mut);
        let summaries = summaries.into_iter().flatten();
        for (i, run) in summaries.enumerate() {
            let summary = run["summary"].as_object_mut().unwrap();
            if committed["ours"][i]["summary"].get("reference").is_none() {
                assert_eq!(summary.remove("reference"), Some(Value::from("")));
            }
        }
        (committed, again)
    }

    #[test]
    fn the_committed_comparison_is_in_the_schema_with_both_presets_and_the_paper() {
        let (committed, again) = written_again::<PaperComparison>(COMPARISON_FILE);
        assert_eq!(again, committed, "every key is in the schema");
        let c = committed_comparison();
        assert_eq!(c.source, COMPARISON_SOURCE);
        assert_eq!(c.paper.reference, psc_core::paper::citation());
        assert_eq!(c.paper.table2.methods, TABLE2_METHODS);
        let core_rows = PAPER_TABLE2
            .iter()
            .map(|r| (Some(r.week), r.cost_eur.to_vec()))
            .chain([(None, PAPER_TABLE2_AVERAGE.to_vec())]);
        let rows: Vec<_> = c
            .paper
            .table2
            .rows
            .iter()
            .map(|r| (r.week, r.cost_eur.clone()))
            .collect();
        assert_eq!(rows, core_rows.collect::<Vec<_>>());
        let f1: Vec<_> = c
            .paper
            .figure1
            .psc_ann_vs_psc
            .iter()
            .map(|s| (s.cluster, s.saving))
            .collect();
        assert_eq!(f1, [(Cluster::C80, 0.01), (Cluster::C25, 0.047)]);
        let presets: Vec<&str> = c.ours.iter().map(|r| r.preset.as_str()).collect();
        assert_eq!(presets, PRESETS);
        for run in &c.ours {
            // What the writer makes of the run is the run: nothing left to drop, the same command.
            assert_eq!(PrecomputedRun::new(&run.preset, run.summary.clone()), *run);
            assert_eq!(run.summary.name, run.preset);
        }
        let table2 = &c.ours(TABLE2_PRESET).unwrap().summary;
        let weeks: BTreeSet<u32> = table2.table2.iter().map(|r| r.week).collect();
        assert!(weeks.iter().eq(TABLE2_WEEKS.iter()), "{weeks:?}");
        assert_eq!(table2.table2.len(), 20 * TABLE2_METHODS.len());
        let methods = |s: &Summary| {
            s.methods
                .iter()
                .map(|m| (m.cluster, m.method))
                .collect::<Vec<_>>()
        };
        assert_eq!(methods(table2), TABLE2_METHODS.map(|m| (Cluster::C50, m)));
        let figure1 = &c.ours("figure1").unwrap().summary;
        let all: Vec<_> = Cluster::ALL
            .into_iter()
            .flat_map(|c| TABLE2_METHODS.map(|m| (c, m)))
            .collect();
        assert_eq!(methods(figure1), all);
    }

    #[test]
    fn the_committed_price_years_are_in_the_schema_with_six_years_and_figure1s_2021() {
        let (committed, again) = written_again::<PriceYearStudy>(PRICE_YEARS_FILE);
        assert_eq!(again, committed, "every key is in the schema");
        let s = committed_study();
        assert_eq!(s.source, PRICE_YEARS_SOURCE);
        let years: Vec<PriceYear> = s.years.iter().map(|y| y.price_year).collect();
        assert_eq!(years, PriceYear::ALL);
        for y in &s.years {
            let rows: Vec<_> = y.methods.iter().map(|r| (r.cluster, r.method)).collect();
            let all: Vec<_> = Cluster::ALL
                .into_iter()
                .flat_map(|c| TABLE2_METHODS.map(|m| (c, m)))
                .collect();
            assert_eq!(rows, all, "{}", y.price_year);
            assert!(y.methods.iter().all(|r| r.improvement_vs_psc.is_some()));
        }
        // 2021 is the comparison's figure1 run, as the writer takes it from the same summary.
        let c = committed_comparison();
        let figure1 = &c.ours("figure1").unwrap().summary;
        assert_eq!(s.years[2], PriceYearResults::new(PriceYear::Y2021, figure1));
        assert_eq!(price_year_preset(PriceYear::Y2021), "figure1");
        assert_eq!(price_year_preset(PriceYear::Y2015), "figure1-2015");
        for year in PriceYear::ALL {
            let config = preset(&price_year_preset(year)).unwrap();
            assert_eq!(config.scenario.price_year, year);
        }
    }

    /// A small preset run through the core's runner, as `psclab experiment` runs it.
    fn small_run(name: &str) -> Summary {
        let config = preset(name).unwrap();
        let scenarios = ScenarioSet::new(&config.scenario).unwrap();
        let mut experiment = Experiment::new(config, &scenarios).unwrap();
        experiment.run(&mut |_| ControlFlow::Continue(())).unwrap();
        experiment.summary()
    }

    #[test]
    fn both_files_rebuilt_from_a_small_run_hold_its_numbers() {
        let run = small_run("table2-small");
        assert!(!run.loss_curves.is_empty() && !run.table2.is_empty());
        let paper = paper_numbers(&(core_table() + FIGURE1_SENTENCE)).unwrap();
        let doc = comparison(paper, [run.clone(), run.clone()]);
        // Through the file's text, as the app reads it.
        let text = serde_json::to_string_pretty(&doc).unwrap();
        let c: PaperComparison = serde_json::from_str(&text).unwrap();
        assert_eq!(c, doc);
        assert_eq!(c.source, COMPARISON_SOURCE);
        assert_eq!(c.paper_cost(Some(46), Method::Conventional), Some(188.46));
        assert_eq!(c.paper_cost(None, Method::PSC_ANN), Some(220.05));
        assert_eq!(c.paper.figure1.psc_ann_vs_psc[1].cluster, Cluster::C25);
        assert!(
            c.paper
                .figure1
                .provenance
                .contains("between 1 % for the 80 kWh")
        );
        let table2 = &c.ours(TABLE2_PRESET).unwrap();
        assert_eq!(
            table2.command,
            "psclab experiment --preset table2 --threads 1 --out table2"
        );
        assert_eq!(table2.summary.methods, run.methods);
        assert_eq!(table2.summary.table2, run.table2);
        assert!(table2.summary.loss_curves.is_empty());
        let figure1 = &c.ours("figure1").unwrap().summary;
        assert_eq!(figure1.methods, run.methods);
        assert!(figure1.table2.is_empty() && figure1.loss_curves.is_empty());

        let study = price_years(&[
            (PriceYear::Y2015, run.clone()),
            (PriceYear::Y2021, run.clone()),
        ]);
        let text = serde_json::to_string(&study).unwrap();
        let s: PriceYearStudy = serde_json::from_str(&text).unwrap();
        assert_eq!(s, study);
        assert!(text.starts_with(r#"{"source":"#) && text.contains(r#""price_year":2015,"#));
        assert_eq!(s.years.len(), 2);
        let year = &s.years[1];
        assert_eq!(year.price_year, PriceYear::Y2021);
        assert_eq!(year.methods.len(), run.methods.len());
        for m in &run.methods {
            let r = year.row(m.cluster, m.method).unwrap();
            assert_eq!(
                (r.mean_cost_eur, r.mean_hp_cost_eur),
                (m.mean_cost_eur, m.mean_hp_cost_eur)
            );
            assert_eq!(
                [
                    r.improvement_vs_conventional,
                    r.hp_improvement_vs_conventional
                ],
                [
                    m.improvement_vs_conventional,
                    m.hp_improvement_vs_conventional
                ]
            );
            assert_eq!(
                [r.improvement_vs_psc, r.hp_improvement_vs_psc],
                [m.improvement_vs_psc, m.hp_improvement_vs_psc]
            );
        }
        let ann = year.row(Cluster::C50, Method::PSC_ANN).unwrap();
        assert!(ann.improvement_vs_psc.is_some());
    }

    #[test]
    fn the_files_are_written_with_their_indent_and_a_final_newline() {
        let dir = std::env::temp_dir().join(format!("psclab-precomputed-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let out = dir.join(PRICE_YEARS_FILE);
        write_json(&price_years(&[]), b" ", &out).unwrap();
        let text = fs::read_to_string(&out).unwrap();
        fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            text,
            format!("{{\n \"source\": {PRICE_YEARS_SOURCE:?},\n \"years\": []\n}}\n")
        );
    }
}
