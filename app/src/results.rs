//! The table of weekly results: cost, comfort, starts and the end of the week of every method.

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::experiment::saving;
use psc_core::{EndOfWeek, Method};

use crate::chart::{css_color, method_color};
use crate::data::WeekRun;

/// One row of the table, computed from a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub method: Method,
    pub color: String,
    pub cost_eur: f64,
    pub hp_cost_eur: f64,
    /// Saving on the weekly cost, `1 − cost / cost of conventional control` in % (positive:
    /// cheaper, the core's [`saving`]), when conventional control ran.
    pub saving_vs_conventional_pct: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_saving_vs_conventional_pct: Option<f64>,
    pub comfort_kh: f64,
    pub starts: u32,
    /// Storage temperature at the end of the week, °C.
    pub t_end_c: f64,
    /// Heat in the storage at the end minus at the start of the week, kWh (negative: drained).
    pub stored_heat_change_kwh: f64,
    /// The end-of-week charge included in the costs (0 unless the run values the stored heat), €.
    pub end_of_week_eur: f64,
}

impl Row {
    /// Rows are static once drawn, so the key must change whenever the numbers do.
    fn key(&self, valued: bool) -> (Method, [u64; 5], u32, bool) {
        (
            self.method,
            [
                self.cost_eur.to_bits(),
                self.hp_cost_eur.to_bits(),
                self.comfort_kh.to_bits(),
                self.t_end_c.to_bits(),
                self.end_of_week_eur.to_bits(),
            ],
            self.starts,
            valued,
        )
    }
}

/// Whether the run charges the heat taken from the storage (the table then shows the charge).
pub fn valued(run: &WeekRun) -> bool {
    run.params.end_of_week == EndOfWeek::Valued
}

/// The rows of a run, in the order of its trajectories.
pub fn rows(run: &WeekRun) -> Vec<Row> {
    let reference = run
        .trajectories
        .iter()
        .find(|t| t.method == Method::Conventional);
    let pct = |cost: f64, reference: Option<f64>| {
        reference.and_then(|r| saving(cost, r)).map(|s| 100.0 * s)
    };
    run.trajectories
        .iter()
        .map(|t| Row {
            method: t.method,
            color: css_color(method_color(t.method)),
            cost_eur: t.total_cost_eur,
            hp_cost_eur: t.hp_cost_eur,
            saving_vs_conventional_pct: pct(t.total_cost_eur, reference.map(|r| r.total_cost_eur)),
            hp_saving_vs_conventional_pct: pct(t.hp_cost_eur, reference.map(|r| r.hp_cost_eur)),
            comfort_kh: t.comfort_kh,
            starts: t.starts,
            t_end_c: t.t_end_c,
            stored_heat_change_kwh: t.stored_heat_change_kwh,
            end_of_week_eur: t.end_of_week_eur,
        })
        .collect()
}

/// The column headers of a run's table, in order (the charge only when the run values the heat).
pub fn headers(valued: bool) -> Vec<&'static str> {
    let mut h = vec![
        "Method",
        "Weekly cost (€)",
        "of which heat pump (€)",
        "saving vs. conventional",
        "HP saving vs. conventional",
        "Comfort violation (K·h)",
        "Starts",
        "T_end (°C)",
        "Δ stored heat (kWh)",
    ];
    if valued {
        h.push("End-of-week charge (€)");
    }
    h
}

/// A percentage with its sign, or nothing.
fn pct(p: Option<f64>) -> String {
    p.map(|p| format!("{p:+.1} %")).unwrap_or_default()
}

/// The cells of a row after the method's name, as the table shows them.
pub fn cells(row: &Row, valued: bool) -> Vec<String> {
    let mut c = vec![
        format!("{:.2}", row.cost_eur),
        format!("{:.2}", row.hp_cost_eur),
        pct(row.saving_vs_conventional_pct),
        pct(row.hp_saving_vs_conventional_pct),
        format!("{:.2}", row.comfort_kh),
        row.starts.to_string(),
        format!("{:.2}", row.t_end_c),
        format!("{:+.1}", row.stored_heat_change_kwh),
    ];
    if valued {
        c.push(format!("{:+.2}", row.end_of_week_eur));
    }
    c
}

/// The cell classes (for styling and tests), in the order of [`cells`].
const CELL_CLASSES: [&str; 9] = [
    "cost",
    "hp-cost",
    "vs-conventional",
    "hp-saving",
    "comfort",
    "starts",
    "t-end",
    "heat-change",
    "end-charge",
];

/// The results table; empty until a week has run. It scrolls sideways in its own region on narrow
/// screens.
#[component]
pub fn ResultsTable(run: Signal<Option<Arc<WeekRun>>>) -> impl IntoView {
    let is_valued = move || run.get().is_some_and(|r| valued(&r));
    let table_rows = move || {
        let v = is_valued();
        run.get()
            .map(|r| rows(&r))
            .unwrap_or_default()
            .into_iter()
            .map(|row| (v, row))
            .collect::<Vec<_>>()
    };
    let failures = move || run.get().map(|r| r.failures.clone()).unwrap_or_default();
    let caption = move || {
        run.get()
            .map(|r| format!("Weekly results, {}", r.title))
            .unwrap_or_else(|| "Weekly results".to_string())
    };
    let head = move || {
        headers(is_valued())
            .into_iter()
            .map(|h| view! { <th scope="col">{h}</th> })
            .collect_view()
    };
    view! {
        <div class="table-scroll" role="region" tabindex="0" aria-labelledby="results-caption">
        <table id="results" class="results">
            <caption id="results-caption">{caption}</caption>
            <thead>
                <tr>{head}</tr>
            </thead>
            <tbody>
                <For each=table_rows key=|(v, row)| row.key(*v) let:item>
                    <tr data-method=item.1.method.name()>
                        <th scope="row">
                            <span class="swatch" style:background-color=item.1.color.clone()
                                data-color=item.1.color.clone() aria-hidden="true"></span>
                            {item.1.method.label()}
                        </th>
                        {cells(&item.1, item.0)
                            .into_iter()
                            .zip(CELL_CLASSES)
                            .map(|(text, class)| view! { <td class=class>{text}</td> })
                            .collect_view()}
                    </tr>
                </For>
            </tbody>
        </table>
        </div>
        <p class="hint" id="results-note">
            "“saving vs. conventional” is 1 − weekly cost ÷ weekly cost of conventional control "
            "(positive: cheaper); “HP saving” is the same on the heat pump's cost alone. T_end is the "
            "storage temperature at the end of the week, Δ stored heat the heat in the storage at the "
            "end minus at the start (negative: drained)."
        </p>
        <ul class="failures">
            {move || failures().into_iter().map(|(m, e)| view! {
                <li role="alert">{format!("{} could not run: {e}", m.label())}</li>
            }).collect_view()}
        </ul>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::run_week;
    use crate::settings::Settings;

    #[test]
    fn rows_compare_with_conventional() {
        let run = run_week(&Settings::default(), None).unwrap();
        let r = rows(&run);
        assert_eq!(r.len(), run.trajectories.len());
        assert_eq!(r[0].method, Method::Conventional);
        assert_eq!(r[0].saving_vs_conventional_pct, Some(0.0));
        assert_eq!(r[0].hp_saving_vs_conventional_pct, Some(0.0));
        let psc = r.iter().find(|r| r.method == Method::Psc).unwrap();
        let expected = 100.0 * (1.0 - psc.cost_eur / r[0].cost_eur);
        assert!((psc.saving_vs_conventional_pct.unwrap() - expected).abs() < 1e-12);
        let hp = 100.0 * (1.0 - psc.hp_cost_eur / r[0].hp_cost_eur);
        assert!((psc.hp_saving_vs_conventional_pct.unwrap() - hp).abs() < 1e-12);
        // Positive = cheaper, on the total and on the heat pump's cost alike.
        for row in &r {
            assert_eq!(
                row.saving_vs_conventional_pct.unwrap() > 0.0,
                row.cost_eur < r[0].cost_eur
            );
            assert_eq!(
                row.hp_saving_vs_conventional_pct.unwrap() > 0.0,
                row.hp_cost_eur < r[0].hp_cost_eur
            );
            assert_eq!(row.color, css_color(method_color(row.method)));
        }
        assert!(r.iter().all(|r| r.hp_cost_eur <= r.cost_eur));
        for (row, t) in r.iter().zip(&run.trajectories) {
            assert_eq!(row.t_end_c, t.t_end_c);
            assert_eq!(row.stored_heat_change_kwh, t.stored_heat_change_kwh);
        }
    }

    #[test]
    fn the_charge_column_shows_when_the_heat_is_valued() {
        let free = run_week(&Settings::default(), None).unwrap();
        assert!(!valued(&free));
        assert_eq!(headers(false).len(), 9);
        assert!(headers(false).contains(&"T_end (°C)"));
        assert!(headers(false).contains(&"Δ stored heat (kWh)"));
        assert!(headers(false).contains(&"saving vs. conventional"));
        assert!(headers(false).contains(&"HP saving vs. conventional"));
        let row = &rows(&free)[0];
        assert_eq!(cells(row, false).len(), headers(false).len() - 1);
        let s = Settings {
            end_of_week: EndOfWeek::Valued,
            ..Settings::default()
        };
        let run = run_week(&s, None).unwrap();
        assert!(valued(&run));
        assert_eq!(headers(true).last(), Some(&"End-of-week charge (€)"));
        for row in rows(&run) {
            let c = cells(&row, true);
            assert_eq!(c.len(), headers(true).len() - 1);
            assert_eq!(c.len(), CELL_CLASSES.len());
            assert_eq!(c[8], format!("{:+.2}", row.end_of_week_eur));
        }
    }
}
