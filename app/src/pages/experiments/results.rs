//! What the Experiments page shows of a finished experiment, as plain Rust: the paper's Table 2
//! layout and its cells, the method table's headers and cells, the bars of the improvement chart
//! (drawn with plotters, and in words), Figure 4's loss curves, and the CSV downloads.

use plotters::prelude::*;
use psc_core::Cluster;
use psc_core::Method;
use psc_core::experiment::{ExperimentConfig, MethodSummary, Summary, WeekRow, to_csv};
use serde::Serialize;

use crate::error::AppError;
use crate::platform::files;
use crate::widgets::chart::{BarAxes, Panel, Series, grouped_bars, method_color, shade};
use psc_core::learning::LOSS_UNIT;

/// A CSV download of the results, with the columns the CLI writes (the core's [`to_csv`]):
/// `records.csv` (one row per [`Record`]) and `table2.csv` (one per [`WeekRow`]).
pub fn download_csv<T: Serialize>(file: &str, rows: &[T]) -> Result<(), AppError> {
    let text = to_csv(rows).map_err(|e| AppError::Browser(e.to_string()))?;
    files::download_text(file, "text/csv", &text)
}

/// One group of the bar chart: a method (variant) of a cluster and its improvement over
/// conventional control on the total cost and on the heat pump's cost alone (%, positive: cheaper).
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    pub name: String,
    pub total_pct: f64,
    pub hp_pct: Option<f64>,
    pub color: RGBColor,
}

const LEGEND_INK: RGBColor = RGBColor(60, 60, 60);

/// Draws the bar chart of [`bars`] on `canvas`.
pub fn draw_bars(canvas: web_sys::HtmlCanvasElement, bars: &[Bar]) -> Result<(), AppError> {
    let err = |e: &dyn std::fmt::Debug| AppError::Browser(format!("bar chart: {e:?}"));
    let labels: Vec<String> = bars.iter().map(|b| b.name.clone()).collect();
    let axes = BarAxes {
        caption: "Cost improvement over conventional control (%, positive: cheaper)",
        x_desc: None,
        labels: &labels,
        values: bars
            .iter()
            .flat_map(|b| std::iter::once(b.total_pct).chain(b.hp_pct))
            .collect(),
        min_pad: 0.5,
        legend_room: 0.25,
        x_label_area: 60,
    };
    grouped_bars(canvas, &axes, |chart| {
        // Per group: the total cost's bar (solid), then the heat pump's alone (light, outlined).
        chart
            .draw_series(bars.iter().enumerate().map(|(i, b)| {
                Rectangle::new(
                    [(i as f64 + 0.1, 0.0), (i as f64 + 0.5, b.total_pct)],
                    b.color.filled(),
                )
            }))
            .map_err(|e| err(&e))?
            .label("total cost (solid)")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], LEGEND_INK.filled()));
        let hp_bar = |i: usize, v: f64| [(i as f64 + 0.5, 0.0), (i as f64 + 0.9, v)];
        chart
            .draw_series(bars.iter().enumerate().filter_map(|(i, b)| {
                b.hp_pct
                    .map(|v| Rectangle::new(hp_bar(i, v), b.color.mix(0.35).filled()))
            }))
            .map_err(|e| err(&e))?
            .label("heat pump's cost alone (light)")
            .legend(|(x, y)| {
                Rectangle::new([(x, y - 5), (x + 14, y + 5)], LEGEND_INK.mix(0.35).filled())
            });
        chart
            .draw_series(bars.iter().enumerate().filter_map(|(i, b)| {
                b.hp_pct
                    .map(|v| Rectangle::new(hp_bar(i, v), b.color.stroke_width(2)))
            }))
            .map_err(|e| err(&e))?;
        Ok(())
    })
}

/// The name of a method (variant) in the tables and the chart, as people read it (the codes stay
/// in the files): `PSC`, `PSC-ANN (h3)`.
pub fn method_name(method: Method, variant: &str) -> String {
    if variant.is_empty() {
        method.label().to_string()
    } else {
        format!("{} ({variant})", method.label())
    }
}

/// Bars of the summary: improvement over conventional per cluster and method (variant), on the
/// total cost and on the heat pump's cost alone.
pub fn bars(summary: &Summary) -> Vec<Bar> {
    summary
        .methods
        .iter()
        .filter(|m| m.method != Method::Conventional)
        .filter_map(|m| {
            m.improvement_vs_conventional.map(|f| Bar {
                name: format!("{} {}", m.cluster, method_name(m.method, &m.variant)),
                total_pct: 100.0 * f,
                hp_pct: m.hp_improvement_vs_conventional.map(|h| 100.0 * h),
                color: method_color(m.method),
            })
        })
        .collect()
}

/// The bar chart in words, for screen readers: every bar's name and values.
pub fn describe_bars(bars: &[Bar]) -> String {
    if bars.is_empty() {
        return "No method to compare with conventional control.".into();
    }
    let items: Vec<String> = bars
        .iter()
        .map(|b| match b.hp_pct {
            Some(hp) => format!("{} {:+.1} % (HP {hp:+.1} %)", b.name, b.total_pct),
            None => format!("{} {:+.1} %", b.name, b.total_pct),
        })
        .collect();
    format!(
        "Cost improvement over conventional control (positive: cheaper), on the total cost and on \
         the heat pump's cost alone (HP): {}.",
        items.join("; ")
    )
}

/// The most loss curves Figure 4 draws.
const LOSS_CURVES: usize = 6;

/// Figure 4: the validation loss per epoch of every trained network (at most [`LOSS_CURVES`]), in
/// shades of PSC-ANN's colour (every curve is one of its networks).
pub fn loss_figure(summary: &Summary) -> Option<Panel> {
    let n = summary.loss_curves.len().min(LOSS_CURVES);
    let series: Vec<Series> = summary
        .loss_curves
        .iter()
        .take(n)
        .enumerate()
        .map(|(i, c)| Series {
            name: format!("{} wk {} run {}", c.cluster, c.week, c.run + 1),
            color: shade(method_color(Method::PSC_ANN), i, n),
            values: c.epochs.iter().map(|e| e.validation_loss).collect(),
            steps: false,
        })
        .collect();
    (!series.is_empty()).then(|| Panel {
        id: "exp-loss",
        title: format!("Validation loss per epoch of the networks (Figure 4, {LOSS_UNIT})"),
        unit: LOSS_UNIT,
        series,
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: 1.0,
        x_label: "epoch",
    })
}

/// A row of [`table2`]: its name and one cell per column.
pub type Table2Row = (String, Vec<Option<WeekRow>>);

/// The paper's Table 2 layout: one row per (cluster, week), one column per method (variant), the
/// mean weekly results in each cell (see [`table2_cell`]).
pub fn table2(summary: &Summary) -> (Vec<String>, Vec<Table2Row>) {
    // A column per method and variant, named as in the method table's name column.
    let column = |r: &WeekRow| (r.method, r.variant.clone());
    let mut columns: Vec<(Method, String)> = Vec::new();
    let mut keys: Vec<(Cluster, u32)> = Vec::new();
    for r in &summary.table2 {
        if !columns.contains(&column(r)) {
            columns.push(column(r));
        }
        if !keys.contains(&(r.cluster, r.week)) {
            keys.push((r.cluster, r.week));
        }
    }
    let rows = keys
        .iter()
        .map(|&(c, w)| {
            let cells = columns
                .iter()
                .map(|col| {
                    summary
                        .table2
                        .iter()
                        .find(|r| r.cluster == c && r.week == w && column(r) == *col)
                        .cloned()
                })
                .collect();
            (format!("{c} kWh/(m²·a), week {w}"), cells)
        })
        .collect();
    let names = columns
        .iter()
        .map(|(method, variant)| method_name(*method, variant))
        .collect();
    (names, rows)
}

/// A Table 2 cell in words: the mean weekly cost (€), and for a method other than conventional
/// control its improvement over conventional control on the total cost and on the heat pump's
/// cost alone (positive: cheaper), e.g. `("9.00", Some("+10.0 % · HP +14.2 %"))`.
pub fn table2_cell(r: &WeekRow) -> (String, Option<String>) {
    let cost = format!("{:.2}", r.mean_cost_eur);
    if r.method == Method::Conventional {
        return (cost, None);
    }
    let pct = |f: Option<f64>| {
        f.map(|f| format!("{:+.1} %", 100.0 * f))
            .unwrap_or_else(|| "–".into())
    };
    let savings = (r.improvement_vs_conventional.is_some()
        || r.hp_improvement_vs_conventional.is_some())
    .then(|| {
        format!(
            "{} · HP {}",
            pct(r.improvement_vs_conventional),
            pct(r.hp_improvement_vs_conventional)
        )
    });
    (cost, savings)
}

/// The method table's column headers after "Cluster" and "Method" (the end-of-week charge only
/// when the experiment values the stored heat). Improvements are `1 − cost ÷ reference cost`.
pub fn method_headers(valued: bool) -> Vec<&'static str> {
    let mut h = vec![
        "Weeks",
        "Mean cost (€)",
        "of which heat pump (€)",
        "Comfort (K·h)",
        "Starts",
        "saving vs. conventional",
        "HP saving vs. conventional",
        "saving vs. PSC",
        "HP saving vs. PSC",
        "Mean T_end (°C)",
        "Mean Δ stored heat (kWh)",
    ];
    if valued {
        h.push("Mean end-of-week charge (€)");
    }
    h.push("Training (s)");
    h
}

/// The cells of a method's row under [`method_headers`], each with its class.
pub fn method_cells(m: &MethodSummary, valued: bool) -> Vec<(&'static str, String)> {
    let pct = |f: Option<f64>| {
        f.map(|f| format!("{:+.2} %", 100.0 * f))
            .unwrap_or_default()
    };
    let mut c = vec![
        ("weeks", m.weeks.to_string()),
        ("cost", format!("{:.2}", m.mean_cost_eur)),
        ("hp-cost", format!("{:.2}", m.mean_hp_cost_eur)),
        ("comfort", format!("{:.2}", m.mean_comfort_kh)),
        ("starts", format!("{:.1}", m.mean_starts)),
        ("vs-conventional", pct(m.improvement_vs_conventional)),
        ("hp-saving", pct(m.hp_improvement_vs_conventional)),
        ("vs-psc", pct(m.improvement_vs_psc)),
        ("hp-saving-psc", pct(m.hp_improvement_vs_psc)),
        ("t-end", format!("{:.2}", m.mean_t_end_c)),
        (
            "heat-change",
            format!("{:+.1}", m.mean_stored_heat_change_kwh),
        ),
    ];
    if valued {
        c.push(("end-charge", format!("{:+.2}", m.mean_end_of_week_eur)));
    }
    c.push((
        "training",
        m.mean_training_seconds
            .map(|s| format!("{s:.2}"))
            .unwrap_or_default(),
    ));
    c
}

/// The scenario of an experiment in words, for captions: `2021 prices, end of week free`.
pub fn scenario_words(c: &ExperimentConfig) -> String {
    format!(
        "{} prices, end of week {}",
        c.scenario.price_year,
        c.end_of_week.name()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::EndOfWeek;
    use psc_core::ModelKind;
    use psc_core::Outcome;
    use psc_core::experiment::{Record, preset};
    use psc_core::scenario::PriceYear;

    fn week_row(week: u32, method: Method, cost: f64) -> WeekRow {
        WeekRow {
            cluster: Cluster::C50,
            week,
            method,
            variant: String::new(),
            weeks: 1,
            mean_cost_eur: cost,
            mean_hp_cost_eur: cost / 2.0,
            mean_comfort_kh: 0.0,
            mean_stored_heat_change_kwh: 0.0,
            improvement_vs_conventional: Some(1.0 - cost / 10.0),
            hp_improvement_vs_conventional: Some(1.0 - cost / 2.0 / 5.0),
        }
    }

    fn summary_with(table2: Vec<WeekRow>, methods: Vec<MethodSummary>) -> Summary {
        Summary {
            table2,
            methods,
            ..psc_core::experiment::summarise("t", &[], &[], &[])
        }
    }

    /// A method's summary with distinct numbers in every column.
    fn method_summary(method: Method) -> MethodSummary {
        MethodSummary {
            cluster: Cluster::C25,
            method,
            variant: String::new(),
            weeks: 4,
            mean_cost_eur: 31.5,
            mean_hp_cost_eur: 12.25,
            mean_comfort_kh: 0.5,
            mean_starts: 9.5,
            mean_t_end_c: 21.125,
            mean_stored_heat_change_kwh: -12.5,
            mean_end_of_week_eur: 0.75,
            improvement_vs_conventional: Some(0.031),
            hp_improvement_vs_conventional: Some(0.082),
            improvement_vs_psc: Some(0.012),
            hp_improvement_vs_psc: Some(0.027),
            mean_overrules: None,
            mean_validation_mse: None,
            mean_training_seconds: Some(1.5),
        }
    }

    #[test]
    fn table2_has_a_cell_per_week_and_method() {
        let summary = summary_with(
            vec![
                week_row(2, Method::Conventional, 10.0),
                week_row(2, Method::Psc, 9.0),
                week_row(3, Method::Psc, 8.0),
            ],
            vec![],
        );
        let (cols, rows) = table2(&summary);
        assert_eq!(cols, [Method::Conventional.label(), Method::Psc.label()]);
        // A variant of two methods (`self`) is two columns.
        let own = |method| WeekRow {
            variant: "self".into(),
            ..week_row(2, method, 9.0)
        };
        let (cols, _) = table2(&summary_with(
            vec![own(Method::PSC_ANN), own(Method::PscMl(ModelKind::Forest))],
            vec![],
        ));
        let rf = Method::PscMl(ModelKind::Forest);
        assert_eq!(
            cols,
            [
                format!("{} (self)", Method::PSC_ANN.label()),
                format!("{} (self)", rf.label())
            ]
        );
        let costs = |cells: &[Option<WeekRow>]| -> Vec<Option<f64>> {
            cells
                .iter()
                .map(|c| c.as_ref().map(|r| r.mean_cost_eur))
                .collect()
        };
        assert_eq!(costs(&rows[0].1), vec![Some(10.0), Some(9.0)]);
        assert_eq!(costs(&rows[1].1), vec![None, Some(8.0)]);
        // Each cell: the cost, and beside conventional control's the savings on both costs.
        let conventional = rows[0].1[0].as_ref().unwrap();
        assert_eq!(table2_cell(conventional), ("10.00".to_string(), None));
        let psc = rows[0].1[1].as_ref().unwrap();
        assert_eq!(
            table2_cell(psc),
            ("9.00".to_string(), Some("+10.0 % · HP +10.0 %".to_string()))
        );
        let mut hp_only = psc.clone();
        hp_only.improvement_vs_conventional = None;
        assert_eq!(table2_cell(&hp_only).1.as_deref(), Some("– · HP +10.0 %"));
        hp_only.hp_improvement_vs_conventional = None;
        assert_eq!(table2_cell(&hp_only).1, None);
    }

    #[test]
    fn the_method_table_shows_the_heat_pump_saving_and_the_end_of_the_week() {
        let m = method_summary(Method::PSC_ANN);
        for valued in [false, true] {
            let h = method_headers(valued);
            let c = method_cells(&m, valued);
            assert_eq!(h.len(), c.len());
            let cell = |header: &str| {
                let k = h
                    .iter()
                    .position(|x| *x == header)
                    .unwrap_or_else(|| panic!("{header}"));
                c[k].1.clone()
            };
            assert_eq!(cell("saving vs. conventional"), "+3.10 %");
            assert_eq!(cell("HP saving vs. conventional"), "+8.20 %");
            assert_eq!(cell("saving vs. PSC"), "+1.20 %");
            assert_eq!(cell("HP saving vs. PSC"), "+2.70 %");
            assert_eq!(cell("Mean T_end (°C)"), "21.12");
            assert_eq!(cell("Mean Δ stored heat (kWh)"), "-12.5");
            assert_eq!(cell("of which heat pump (€)"), "12.25");
            assert_eq!(cell("Training (s)"), "1.50");
            assert_eq!(h.contains(&"Mean end-of-week charge (€)"), valued);
            if valued {
                assert_eq!(cell("Mean end-of-week charge (€)"), "+0.75");
            }
        }
    }

    #[test]
    fn bars_show_both_savings() {
        let mut psc = method_summary(Method::Psc);
        psc.hp_improvement_vs_conventional = None;
        let summary = summary_with(
            vec![],
            vec![
                method_summary(Method::Conventional),
                psc,
                method_summary(Method::PSC_ANN),
            ],
        );
        let b = bars(&summary);
        assert_eq!(b.len(), 2, "no bar for the reference itself");
        assert_eq!(b[0].name, "25 PSC");
        // Each bar in its method's colour, whatever else is in the summary.
        assert_eq!(b[0].color, method_color(Method::Psc));
        assert_eq!(b[1].color, method_color(Method::PSC_ANN));
        assert!((b[1].total_pct - 3.1).abs() < 1e-9);
        assert!((b[1].hp_pct.unwrap() - 8.2).abs() < 1e-9);
        assert_eq!(b[0].hp_pct, None);
        assert_eq!(
            describe_bars(&b),
            "Cost improvement over conventional control (positive: cheaper), on the total cost and \
             on the heat pump's cost alone (HP): 25 PSC +3.1 %; 25 PSC-ANN +3.1 % (HP +8.2 %)."
        );
        assert!(describe_bars(&[]).starts_with("No method"));
    }

    #[test]
    fn the_scenario_is_named_in_words() {
        let mut c = preset("smoke").unwrap();
        c.scenario.price_year = PriceYear::Y2015;
        c.end_of_week = EndOfWeek::AsStarted;
        assert_eq!(scenario_words(&c), "2015 prices, end of week as-started");
    }

    #[test]
    fn the_csv_downloads_have_the_columns_of_the_cli() {
        let r = Record {
            cluster: Cluster::C50,
            building: 3,
            week: 2,
            run: 0,
            method: Method::Optimal,
            variant: String::new(),
            outcome: Outcome {
                cost_eur: 30.0,
                hp_cost_eur: 12.0,
                comfort_kh: 0.0,
                starts: 7,
                t_end_c: 20.75,
                stored_heat_change_kwh: -14.5,
                end_of_week_eur: 1.25,
            },
            training_building: None,
            training_rows: None,
            training_seconds: None,
            validation_mse: None,
            best_epoch: None,
            overrule_total: None,
            overrule_clipped: None,
            overrule_off_small: None,
            overrule_lifted_to_min: None,
            overrule_comfort_heat: None,
            overrule_comfort_cool: None,
            overrule_start_budget: None,
            overrule_start_budget_overridden: None,
        };
        // The core's writer, as `psclab experiment` writes records.csv: every field of a record.
        let csv = to_csv(&[r.clone(), r]).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3, "a header and a row per record");
        let header: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(header.len(), row.len());
        assert_eq!(
            header[..5],
            ["cluster", "building", "week", "run", "method"]
        );
        assert_eq!(header.last(), Some(&"overrule_start_budget_overridden"));
        let value = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
        assert_eq!(value("t_end_c"), "20.75");
        assert_eq!(value("stored_heat_change_kwh"), "-14.5");
        assert_eq!(value("end_of_week_eur"), "1.25");
        assert_eq!(value("method"), Method::Optimal.name());
        assert_eq!(value("validation_mse"), "");
        // Table 2 the same way.
        let t2 = to_csv(&[week_row(2, Method::Psc, 9.0)]).unwrap();
        let header = t2.lines().next().unwrap();
        assert!(
            header.starts_with("cluster,week,method,variant,"),
            "{header}"
        );
        assert!(
            header.ends_with(",hp_improvement_vs_conventional"),
            "{header}"
        );
    }
}
