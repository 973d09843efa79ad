//! The table of weekly results: cost, comfort and starts of every method.

use std::sync::Arc;

use leptos::prelude::*;

use crate::chart::{css_color, method_color};
use crate::data::{WeekRun, method_label};

/// One row of the table, computed from a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub method: String,
    pub color: String,
    pub cost_eur: f64,
    pub hp_cost_eur: f64,
    /// Cost relative to conventional control (negative: cheaper), when conventional ran.
    pub vs_conventional_pct: Option<f64>,
    pub comfort_kh: f64,
    pub starts: u32,
}

impl Row {
    /// Rows are static once drawn, so the key must change whenever the numbers do.
    fn key(&self) -> (String, u64, u64, u32) {
        (
            self.method.clone(),
            self.cost_eur.to_bits(),
            self.comfort_kh.to_bits(),
            self.starts,
        )
    }
}

/// The rows of a run, in the order of `Method::ALL`.
pub fn rows(run: &WeekRun) -> Vec<Row> {
    let reference = run
        .trajectories
        .iter()
        .find(|t| t.method == "conventional")
        .map(|t| t.total_cost_eur);
    run.trajectories
        .iter()
        .enumerate()
        .map(|(i, t)| Row {
            method: t.method.clone(),
            color: css_color(method_color(i)),
            cost_eur: t.total_cost_eur,
            hp_cost_eur: t.hp_cost_eur,
            vs_conventional_pct: reference
                .filter(|r| *r > 0.0)
                .map(|r| 100.0 * (t.total_cost_eur / r - 1.0)),
            comfort_kh: t.comfort_kh,
            starts: t.starts,
        })
        .collect()
}

/// The results table; empty until a week has run.
#[component]
pub fn ResultsTable(run: Signal<Option<Arc<WeekRun>>>) -> impl IntoView {
    let table_rows = move || run.get().map(|r| rows(&r)).unwrap_or_default();
    let failures = move || run.get().map(|r| r.failures.clone()).unwrap_or_default();
    let caption = move || {
        run.get()
            .map(|r| format!("Weekly results, {}", r.title))
            .unwrap_or_else(|| "Weekly results".to_string())
    };
    view! {
        <table id="results" class="results">
            <caption>{caption}</caption>
            <thead>
                <tr>
                    <th scope="col">"Method"</th>
                    <th scope="col">"Weekly cost (€)"</th>
                    <th scope="col">"of which heat pump (€)"</th>
                    <th scope="col">"vs. conventional"</th>
                    <th scope="col">"Comfort violation (K·h)"</th>
                    <th scope="col">"Starts"</th>
                </tr>
            </thead>
            <tbody>
                <For each=table_rows key=|row| row.key() let:row>
                    <tr data-method=row.method.clone()>
                        <th scope="row">
                            <span class="swatch" style:background-color=row.color.clone()
                                data-color=row.color.clone() aria-hidden="true"></span>
                            {method_label(&row.method)}
                        </th>
                        <td class="cost">{format!("{:.2}", row.cost_eur)}</td>
                        <td>{format!("{:.2}", row.hp_cost_eur)}</td>
                        <td>{row.vs_conventional_pct.map(|p| format!("{p:+.1} %")).unwrap_or_default()}</td>
                        <td class="comfort">{format!("{:.2}", row.comfort_kh)}</td>
                        <td class="starts">{row.starts}</td>
                    </tr>
                </For>
            </tbody>
        </table>
        <ul class="failures">
            {move || failures().into_iter().map(|(m, e)| view! {
                <li role="alert">{format!("{} could not run: {e}", method_label(&m))}</li>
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
        assert_eq!(r[0].method, "conventional");
        assert_eq!(r[0].vs_conventional_pct, Some(0.0));
        let psc = r.iter().find(|r| r.method == "psc").unwrap();
        let expected = 100.0 * (psc.cost_eur / r[0].cost_eur - 1.0);
        assert!((psc.vs_conventional_pct.unwrap() - expected).abs() < 1e-12);
        assert!(r.iter().all(|r| r.hp_cost_eur <= r.cost_eur));
    }
}
