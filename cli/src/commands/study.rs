//! `psclab fidelity-study`: the `table2` preset once per named scenario variant
//! ([`ScenarioVariant`]), each run with the experiment command's runner and files under
//! `DIR/<variant>/`, and one table of each variant's fidelity to the paper's Table 2
//! ([`psc_core::experiment::fidelity`]) printed and written as `study.csv` and `study.md`.

use super::experiment::{default_threads, write_files};
use crate::pool::{Slice, run_tasks};
use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::Method;
use psc_core::experiment::{
    Fidelity, MethodFidelity, ScenarioVariant, TABLE2_WEEKS, fidelity, preset_or_error, saving,
};
use psc_core::scenario::{EVALUATION_BUILDINGS, ScenarioSet};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct FidelityStudyArgs {
    /// Output directory: one experiment's files per variant in DIR/<variant>/, and the study's
    /// table as study.csv and study.md.
    #[arg(long)]
    pub out: PathBuf,
    /// Scenario variants, comma-separated (default: all of them): paper, surcharges, week-scaled,
    /// month-scaled, household-1000, household-1500, household-2000, surcharges-household-1000,
    /// week-scaled-household-1500 (the calibrated presets' scenario), extreme-winter.
    #[arg(long, value_delimiter = ',')]
    pub variants: Vec<ScenarioVariant>,
    /// Threads to run each variant's tasks on (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Evaluate on the first N evaluation buildings (default: all 20, as in the paper).
    #[arg(long, value_name = "N")]
    pub buildings: Option<usize>,
    /// Runs per test week (default: the preset's 3). Without PSC-ANN every run gives the same
    /// costs, so 1 is enough.
    #[arg(long, value_name = "N")]
    pub runs: Option<usize>,
    /// Test weeks, comma-separated (default: the paper's 20 weeks of Table 2).
    #[arg(long, value_delimiter = ',')]
    pub weeks: Vec<u32>,
    /// Also run PSC-ANN (trained per test week and run: the slowest part). By default the study
    /// runs optimal control, conventional control and PSC.
    #[arg(long)]
    pub psc_ann: bool,
    /// No progress lines on standard error.
    #[arg(long, short)]
    pub quiet: bool,
}

/// One variant's row of the study.
struct Row {
    variant: ScenarioVariant,
    fidelity: Fidelity,
    seconds: f64,
}

pub fn run(args: FidelityStudyArgs) -> Result<()> {
    let variants = if args.variants.is_empty() {
        ScenarioVariant::ALL.to_vec()
    } else {
        args.variants.clone()
    };
    let mut methods = vec![Method::Conventional, Method::Optimal, Method::Psc];
    if args.psc_ann {
        methods.push(Method::PSC_ANN);
    }
    let mut base = preset_or_error("table2")?;
    base.methods = methods.clone();
    if let Some(n) = args.buildings {
        if n == 0 || n > EVALUATION_BUILDINGS {
            bail!("--buildings {n}: expected 1–{EVALUATION_BUILDINGS}");
        }
        base.evaluation_buildings = (1..=n).collect();
    }
    if let Some(runs) = args.runs {
        base.runs = runs;
    }
    if !args.weeks.is_empty() {
        if let Some(w) = args.weeks.iter().find(|w| !TABLE2_WEEKS.contains(w)) {
            bail!("--weeks: week {w} is not one of the paper's Table 2 (1–12, 39–46)");
        }
        base.test_weeks = args.weeks.clone();
    }
    base.validate()?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let threads = args.threads.map_or_else(default_threads, usize::from);
    let mut rows = Vec::new();
    for &variant in &variants {
        let started = Instant::now();
        let config = variant.configure(&base);
        let dir = args.out.join(variant.name());
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let scenarios = ScenarioSet::new(&config.scenario)
            .with_context(|| format!("variant {variant}: building the scenario data"))?;
        let outputs = run_tasks(&config, &scenarios, threads, Slice::ALL, args.quiet)
            .with_context(|| format!("variant {variant}"))?;
        let written = write_files(&config, &scenarios, outputs, &dir)?;
        let fidelity = fidelity(&written.summary).with_context(|| format!("variant {variant}"))?;
        let seconds = started.elapsed().as_secs_f64();
        if !args.quiet {
            eprintln!("{variant}: {seconds:.1} s → {}", dir.display());
        }
        rows.push(Row {
            variant,
            fidelity,
            seconds,
        });
    }
    let table = Table::new(&methods, &rows);
    let mut stdout = std::io::stdout().lock();
    writeln!(
        stdout,
        "fidelity study: {} on {} building(s) × {} week(s) × {} run(s); r = Pearson correlation with \
         the paper's weekly cost, MAPE = mean |ours − paper's| ÷ paper's, € = our mean weekly cost, \
         saving r = r of the weekly saving over conventional control, saving % = 1 − mean cost ÷ \
         conventional control's mean cost",
        methods
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(", "),
        base.evaluation_buildings.len(),
        base.test_weeks.len(),
        base.runs
    )?;
    table.write_text(&mut stdout)?;
    writeln!(stdout, "{}", table.paper_line())?;
    std::fs::write(args.out.join("study.csv"), table.csv())
        .with_context(|| format!("writing {}", args.out.join("study.csv").display()))?;
    std::fs::write(args.out.join("study.md"), table.markdown())
        .with_context(|| format!("writing {}", args.out.join("study.md").display()))?;
    writeln!(
        stdout,
        "→ {} and {}",
        args.out.join("study.csv").display(),
        args.out.join("study.md").display()
    )?;
    Ok(())
}

/// The study's table: a header of short column names, one row of cells per variant ("-" where a
/// figure is not defined), the CSV names of the columns and the paper's averages.
struct Table {
    header: Vec<String>,
    csv_header: Vec<String>,
    rows: Vec<Vec<Option<String>>>,
    paper: Vec<(Method, f64, Option<f64>)>,
}

impl Table {
    fn new(methods: &[Method], rows: &[Row]) -> Self {
        let mut header = vec!["variant".to_string()];
        let mut csv_header = vec!["variant".to_string()];
        for &m in methods {
            let n = m.name();
            header.extend([format!("{n} r"), format!("{n} MAPE %"), format!("{n} €")]);
            csv_header.extend([
                format!("{n}_cost_r"),
                format!("{n}_cost_mape_pct"),
                format!("{n}_mean_cost_eur"),
            ]);
            if m != Method::Conventional {
                header.extend([format!("{n} saving r"), format!("{n} saving %")]);
                csv_header.extend([format!("{n}_saving_r"), format!("{n}_mean_saving_pct")]);
            }
        }
        header.push("s".to_string());
        csv_header.push("seconds".to_string());
        let find = |f: &'_ Fidelity, m: Method| -> Option<MethodFidelity> {
            f.methods.iter().find(|x| x.method == m).cloned()
        };
        let r = |v: Option<f64>| v.map(|v| format!("{v:+.2}"));
        let body = rows
            .iter()
            .map(|row| {
                let cc = find(&row.fidelity, Method::Conventional).and_then(|c| c.our_average_eur);
                let mut cells = vec![Some(row.variant.name().to_string())];
                for &m in methods {
                    let f = find(&row.fidelity, m);
                    let f = f.as_ref();
                    cells.push(r(f.and_then(|f| f.cost_r)));
                    cells.push(
                        f.and_then(|f| f.cost_mape)
                            .map(|v| format!("{:.1}", 100.0 * v)),
                    );
                    let avg = f.and_then(|f| f.our_average_eur);
                    cells.push(avg.map(|v| format!("{v:.2}")));
                    if m != Method::Conventional {
                        cells.push(r(f.and_then(|f| f.saving_r)));
                        let s = avg.zip(cc).and_then(|(a, c)| saving(a, c));
                        cells.push(s.map(|v| format!("{:.1}", 100.0 * v)));
                    }
                }
                cells.push(Some(format!("{:.0}", row.seconds)));
                cells
            })
            .collect();
        // The paper's means over the weeks compared (all variants run the same weeks).
        let paper_mean = |m: Method| {
            rows.first()
                .and_then(|r| find(&r.fidelity, m))
                .and_then(|f| f.paper_average_eur)
        };
        let cc_paper = paper_mean(Method::Conventional);
        let paper = methods
            .iter()
            .filter_map(|&m| {
                let a = paper_mean(m)?;
                let s = cc_paper.and_then(|c| saving(a, c));
                Some((m, a, s.filter(|_| m != Method::Conventional)))
            })
            .collect();
        Self {
            header,
            csv_header,
            rows: body,
            paper,
        }
    }

    fn cell(c: &Option<String>) -> &str {
        c.as_deref().unwrap_or("-")
    }

    fn write_text(&self, out: &mut impl Write) -> std::io::Result<()> {
        let widths: Vec<usize> = (0..self.header.len())
            .map(|i| {
                self.rows
                    .iter()
                    .map(|r| Self::cell(&r[i]).chars().count())
                    .chain([self.header[i].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: Vec<&str>| {
            cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(i, (c, &w))| {
                    let pad = " ".repeat(w - c.chars().count());
                    if i == 0 {
                        format!("{c}{pad}")
                    } else {
                        format!("{pad}{c}")
                    }
                })
                .collect::<Vec<_>>()
                .join("  ")
        };
        writeln!(
            out,
            "{}",
            line(self.header.iter().map(String::as_str).collect())
        )?;
        for row in &self.rows {
            writeln!(out, "{}", line(row.iter().map(Self::cell).collect()))?;
        }
        Ok(())
    }

    /// The paper's mean weekly costs over the weeks compared and the savings they give.
    fn paper_line(&self) -> String {
        let parts: Vec<String> = self
            .paper
            .iter()
            .map(|(m, a, s)| match s {
                Some(s) => format!("{} {a:.2} € (saving {:.1} %)", m.name(), 100.0 * s),
                None => format!("{} {a:.2} €", m.name()),
            })
            .collect();
        format!(
            "the paper's Table 2 over the same weeks: {}",
            parts.join(", ")
        )
    }

    fn csv(&self) -> String {
        let mut text = self.csv_header.join(",") + "\n";
        for row in &self.rows {
            let cells: Vec<&str> = row.iter().map(|c| c.as_deref().unwrap_or("")).collect();
            text += &(cells.join(",") + "\n");
        }
        text
    }

    fn markdown(&self) -> String {
        let mut text = format!("| {} |\n", self.header.join(" | "));
        text += &format!(
            "|{}\n",
            self.header
                .iter()
                .enumerate()
                .map(|(i, _)| if i == 0 { "---|" } else { "---:|" })
                .collect::<String>()
        );
        for row in &self.rows {
            let cells: Vec<&str> = row.iter().map(Self::cell).collect();
            text += &format!("| {} |\n", cells.join(" | "));
        }
        text += &format!("\n{}\n", self.paper_line());
        text
    }
}
