//! `cargo xtask data --experiments DIR`: the Experiments page's precomputed comparison with the
//! paper (`app/paper_comparison.json`). It joins our full-scale runs of the `table2` and `figure1`
//! presets (`psclab experiment --preset table2 --out DIR/table2`, the same for `figure1`; their
//! `summary.json`, without what the page does not show) with the paper's numbers, read from the paper's text in
//! `../shared/paper/paper.tex.txt`: Table 2 (mean weekly cost per test week, 50 kWh cluster) and
//! the sentence that gives Figure 1's PSC-ANN-over-PSC range (the figure's bars are an image).

use anyhow::{Context, Result, anyhow, bail, ensure};
use psc_core::experiment::{PAPER_TABLE2, PAPER_TABLE2_AVERAGE, Summary, TABLE2_METHODS};
use serde_json::{Value, json};
use std::fs;
use std::path::{Path, PathBuf};
use xtask::cmd::root;

/// The presets the page shows precomputed, in its order.
pub const PRESETS: [&str; 2] = ["table2", "figure1"];

/// The committed file.
pub fn default_out_file() -> PathBuf {
    root().join("app").join("paper_comparison.json")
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

/// Our summary of a preset, read from its `psclab experiment` output, without what the page does
/// not show: the loss curves (180 networks × 20 epochs) and, but for `table2`, the per-week rows.
fn our_summary(dir: &Path, preset: &str) -> Result<Summary> {
    let path = dir.join(preset).join("summary.json");
    let text = fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} (run `psclab experiment --preset {preset} --out {}` first)",
            path.display(),
            dir.join(preset).display()
        )
    })?;
    let mut summary: Summary =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    ensure!(
        summary.name == preset,
        "{} is the summary of {:?}, not {preset:?}",
        path.display(),
        summary.name
    );
    summary.loss_curves.clear();
    if preset != "table2" {
        summary.table2.clear();
    }
    Ok(summary)
}

/// The comparison document: the paper's numbers with their provenance and our summaries.
pub fn comparison(tex: &str, runs: &Path) -> Result<Value> {
    let table2 = paper_table2(tex)?;
    check_against_core(&table2)?;
    let (sentence, figure1) = paper_figure1(tex)?;
    let ours = PRESETS
        .iter()
        .map(|&p| {
            Ok(json!({
                "preset": p,
                "command": format!("psclab experiment --preset {p} --threads 1 --out {p}"),
                "summary": our_summary(runs, p)?,
            }))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(json!({
        "source": "cargo xtask data --experiments DIR (xtask/bench/src/paper_results.rs): our runs of \
                   the table2 and figure1 presets (2021 prices, end of week free) and the paper's numbers",
        "paper": {
            "reference": psc_core::paper::citation(),
            "table2": {
                "provenance": "the paper's Table 2: average electricity costs in € per week for the \
                               50 kWh buildings, averaged over 20 buildings and three runs",
                "methods": TABLE2_METHODS,
                "rows": table2.iter().map(|r| json!({"week": r.week, "cost_eur": r.cost_eur})).collect::<Vec<_>>(),
            },
            "figure1": {
                "provenance": format!(
                    "the paper's text on Figure 1 (its bars are an image without numbers): “{sentence}”"
                ),
                "psc_ann_vs_psc": figure1.iter().map(|(c, v)| json!({"cluster": c, "saving": v})).collect::<Vec<_>>(),
            },
        },
        "ours": ours,
    }))
}

/// Writes the comparison of the runs in `runs` (with `table2/` and `figure1/`) and the paper's text
/// in `shared` to `out`.
pub fn write_comparison(shared: &Path, runs: &Path, out: &Path) -> Result<PathBuf> {
    let paper = paper_text_file(shared);
    let tex = fs::read_to_string(&paper)
        .with_context(|| format!("reading the paper's text {}", paper.display()))?;
    let doc = comparison(&tex, runs)?;
    let mut text = serde_json::to_string_pretty(&doc)?;
    text.push('\n');
    fs::write(out, text).with_context(|| format!("writing {}", out.display()))?;
    Ok(out.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let committed: Value =
            serde_json::from_str(&fs::read_to_string(default_out_file()).unwrap()).unwrap();
        let paper = &committed["paper"];
        let costs: Vec<Value> = rows.iter().map(|r| json!(r.cost_eur)).collect();
        let committed_costs: Vec<Value> = paper["table2"]["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["cost_eur"].clone())
            .collect();
        assert_eq!(committed_costs, costs);
        let savings: Vec<Value> = f1
            .iter()
            .map(|(c, v)| json!({"cluster": c, "saving": v}))
            .collect();
        assert_eq!(paper["figure1"]["psc_ann_vs_psc"], json!(savings));
    }
}
