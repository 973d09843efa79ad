//! `psclab fidelity DIR`: how closely a `psclab experiment` run follows the paper's Table 2 week by
//! week ([`psc_core::experiment::fidelity`]), from the run's `summary.json`; `psclab experiment`
//! prints the same table after a Table 2 run.

use anyhow::{Context, Result};
use clap::Args;
use psc_core::experiment::{Fidelity, Summary, fidelity};
use std::io::Write;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct FidelityArgs {
    /// The output directory of `psclab experiment` (its summary.json is read).
    pub dir: PathBuf,
    /// Print the figures as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: FidelityArgs) -> Result<()> {
    let path = args.dir.join("summary.json");
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} (the output directory of `psclab experiment`)",
            path.display()
        )
    })?;
    let summary: Summary =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let f = fidelity(&summary).with_context(|| format!("{}", path.display()))?;
    let mut stdout = std::io::stdout().lock();
    if args.json {
        writeln!(stdout, "{}", serde_json::to_string_pretty(&f)?)?;
    } else {
        write_table(&mut stdout, &f)?;
    }
    Ok(())
}

/// The fidelity as a text table: per method the weeks compared, r and MAPE of the weekly costs,
/// r of the weekly savings over conventional control and both averages; then the weeks left out.
pub fn write_table(out: &mut impl Write, f: &Fidelity) -> std::io::Result<()> {
    writeln!(
        out,
        "fidelity to the paper's Table 2 (50 kWh cluster, weekly mean cost): r = Pearson \
         correlation, MAPE = mean |ours − paper's| ÷ paper's, saving = 1 − cost / conventional cost"
    )?;
    writeln!(
        out,
        "{:<13} {:>6} {:>7} {:>8} {:>9} {:>9} {:>10}",
        "method", "weeks", "r cost", "MAPE", "r saving", "ours €", "paper €"
    )?;
    let r = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:+.2}"));
    let eur = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
    // A method the run did not include at all gets one line below instead of a row of dashes.
    let absent: Vec<&str> = f
        .methods
        .iter()
        .filter(|m| m.weeks.is_empty())
        .map(|m| m.method.name())
        .collect();
    for m in f.methods.iter().filter(|m| !m.weeks.is_empty()) {
        writeln!(
            out,
            "{:<13} {:>6} {:>7} {:>8} {:>9} {:>9} {:>10}",
            m.method.name(),
            m.weeks.len(),
            r(m.cost_r),
            m.cost_mape
                .map_or("-".to_string(), |v| format!("{:.1} %", 100.0 * v)),
            r(m.saving_r),
            eur(m.our_average_eur),
            eur(m.paper_average_eur),
        )?;
    }
    let list = |weeks: &[u32]| {
        weeks
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Methods that miss the same weeks share a line (usually all of them, in a small run).
    let mut gaps: Vec<(Vec<&str>, &[u32])> = Vec::new();
    if !absent.is_empty() {
        writeln!(out, "not in the run: {}", absent.join(", "))?;
    }
    for m in f
        .methods
        .iter()
        .filter(|m| !m.weeks.is_empty() && !m.missing_weeks.is_empty())
    {
        match gaps.iter_mut().find(|g| g.1 == m.missing_weeks.as_slice()) {
            Some(g) => g.0.push(m.method.name()),
            None => gaps.push((vec![m.method.name()], &m.missing_weeks)),
        }
    }
    for (methods, weeks) in gaps {
        writeln!(
            out,
            "{}: not in the run: week(s) {} of the paper's Table 2",
            methods.join(", "),
            list(weeks)
        )?;
    }
    if !f.weeks_not_in_paper.is_empty() {
        writeln!(
            out,
            "not in the paper's Table 2 (not compared): week(s) {}",
            list(&f.weeks_not_in_paper)
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::experiment::WeekRow;
    use psc_core::{Cluster, Method};

    /// A run of conventional control and PSC alone on weeks 1 and 2 of the paper's Table 2.
    fn two_methods() -> Summary {
        let row = |method, week, cost| WeekRow {
            cluster: Cluster::C50,
            week,
            method,
            variant: String::new(),
            weeks: 1,
            mean_cost_eur: cost,
            mean_hp_cost_eur: cost / 2.0,
            mean_comfort_kh: 0.0,
            mean_stored_heat_change_kwh: 0.0,
            improvement_vs_conventional: None,
            hp_improvement_vs_conventional: None,
        };
        let mut summary = psc_core::experiment::summarise("t", &[], &[], &[]);
        summary.table2 = vec![
            row(Method::Conventional, 1, 320.0),
            row(Method::Conventional, 2, 200.0),
            row(Method::Psc, 1, 310.0),
            row(Method::Psc, 2, 190.0),
        ];
        summary
    }

    #[test]
    fn methods_the_run_lacks_get_one_line_not_a_row_of_dashes() {
        let f = fidelity(&two_methods()).unwrap();
        let mut out = Vec::new();
        write_table(&mut out, &f).unwrap();
        let text = String::from_utf8(out).unwrap();
        let rows: Vec<&str> = text.lines().skip(2).collect();
        assert!(rows[0].starts_with("conventional "), "{text}");
        assert!(rows[1].starts_with("psc "), "{text}");
        assert!(
            text.contains("not in the run: optimal, psc-ann\n"),
            "{text}"
        );
        assert!(
            text.contains("conventional, psc: not in the run: week(s) 3,"),
            "{text}"
        );
        assert!(!text.contains("psc-ann       "), "{text}");
    }
}
