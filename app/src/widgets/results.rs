//! The table of weekly results: cost, comfort, starts and the end of the week of every method.

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::experiment::saving;
use psc_core::{EndOfWeek, Method, Outcome};

use crate::session::runs::WeekRun;
use crate::widgets::chart::{css_color, fixed, method_color};

/// One row of the table, computed from a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub method: Method,
    pub color: String,
    /// The week's costs, comfort, starts and end of the week.
    pub outcome: Outcome,
    /// Saving on the weekly cost, `1 − cost / cost of conventional control` in % (positive:
    /// cheaper, the core's [`saving`]), when conventional control ran.
    pub saving_vs_conventional_pct: Option<f64>,
    /// The same on the heat pump's cost alone.
    pub hp_saving_vs_conventional_pct: Option<f64>,
}

impl Row {
    /// Rows are static once drawn, so the key must change whenever the numbers do.
    fn key(&self, valued: bool) -> (Method, [u64; 5], u32, bool) {
        let o = &self.outcome;
        (
            self.method,
            [
                o.cost_eur.to_bits(),
                o.hp_cost_eur.to_bits(),
                o.comfort_kh.to_bits(),
                o.t_end_c.to_bits(),
                o.end_of_week_eur.to_bits(),
            ],
            o.starts,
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
        .find(|t| t.method == Method::Conventional)
        .map(Outcome::of);
    let pct = |cost: f64, reference: Option<f64>| {
        reference.and_then(|r| saving(cost, r)).map(|s| 100.0 * s)
    };
    run.trajectories
        .iter()
        .map(|t| {
            let outcome = Outcome::of(t);
            Row {
                method: t.method,
                color: css_color(method_color(t.method)),
                saving_vs_conventional_pct: pct(outcome.cost_eur, reference.map(|r| r.cost_eur)),
                hp_saving_vs_conventional_pct: pct(
                    outcome.hp_cost_eur,
                    reference.map(|r| r.hp_cost_eur),
                ),
                outcome,
            }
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
    let o = &row.outcome;
    let mut c = vec![
        format!("{:.2}", o.cost_eur),
        format!("{:.2}", o.hp_cost_eur),
        pct(row.saving_vs_conventional_pct),
        pct(row.hp_saving_vs_conventional_pct),
        format!("{:.2}", o.comfort_kh),
        o.starts.to_string(),
        format!("{:.2}", o.t_end_c),
        format!("{:+.1}", o.stored_heat_change_kwh),
    ];
    if valued {
        c.push(format!("{:+.2}", o.end_of_week_eur));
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

/// One quantity of one method in the pinned run and in the current one (`None`: the method did
/// not run there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compared {
    pub pinned: Option<f64>,
    pub current: Option<f64>,
}

impl Compared {
    /// The change vs. the pinned run: current − pinned (positive: more in the current run; for a
    /// cost, dearer).
    pub fn change(self) -> Option<f64> {
        Some(self.current? - self.pinned?)
    }

    /// [`Self::change`] in % of the pinned value, when that is not zero.
    pub fn change_pct(self) -> Option<f64> {
        let pinned = self.pinned.filter(|p| *p != 0.0)?;
        Some(100.0 * self.change()? / pinned.abs())
    }
}

/// One method's row of the comparison with the pinned run: the quantities that matter most, each
/// pinned and current.
#[derive(Clone, Debug, PartialEq)]
pub struct ComparisonRow {
    pub method: Method,
    pub color: String,
    pub cost_eur: Compared,
    pub saving_vs_conventional_pct: Compared,
    pub comfort_kh: Compared,
    pub starts: Compared,
    pub t_end_c: Compared,
}

/// The comparison of every method of either run (the current run's order, then any method only
/// the pinned run has).
pub fn comparison_rows(pinned: &WeekRun, current: &WeekRun) -> Vec<ComparisonRow> {
    let (pinned, current) = (rows(pinned), rows(current));
    let mut methods: Vec<Method> = current.iter().map(|r| r.method).collect();
    methods.extend(
        pinned
            .iter()
            .map(|r| r.method)
            .filter(|m| !current.iter().any(|r| r.method == *m)),
    );
    methods
        .into_iter()
        .map(|method| {
            let p = pinned.iter().find(|r| r.method == method);
            let c = current.iter().find(|r| r.method == method);
            let both = |f: fn(&Row) -> Option<f64>| Compared {
                pinned: p.and_then(f),
                current: c.and_then(f),
            };
            ComparisonRow {
                method,
                color: css_color(method_color(method)),
                cost_eur: both(|r| Some(r.outcome.cost_eur)),
                saving_vs_conventional_pct: both(|r| r.saving_vs_conventional_pct),
                comfort_kh: both(|r| Some(r.outcome.comfort_kh)),
                starts: both(|r| Some(f64::from(r.outcome.starts))),
                t_end_c: both(|r| Some(r.outcome.t_end_c)),
            }
        })
        .collect()
}

/// The column groups of the comparison (name, columns) and, under them, each column's header.
pub fn comparison_headers() -> (Vec<(&'static str, usize)>, Vec<&'static str>) {
    let groups = vec![
        ("Weekly cost (€)", 4),
        ("saving vs. conventional (%)", 3),
        ("Comfort violation (K·h)", 3),
        ("Starts", 3),
        ("T_end (°C)", 3),
    ];
    let mut columns = vec![
        "pinned",
        "current",
        "change vs. pinned (€)",
        "change vs. pinned (%)",
    ];
    for _ in 1..groups.len() {
        columns.extend(["pinned", "current", "change vs. pinned"]);
    }
    (groups, columns)
}

/// A change with its sign, `+0.12` or `-0.12`, and `0.00` (no sign) when it rounds to zero.
pub fn signed(v: f64, decimals: usize) -> String {
    let text = fixed(v, decimals);
    if v > 0.0 && text.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
        format!("+{text}")
    } else {
        text
    }
}

/// A number of a comparison cell, or `—` when the method did not run there.
fn number(v: Option<f64>, format: fn(f64) -> String) -> String {
    v.map(format).unwrap_or_else(|| "—".into())
}

/// The pinned, current and change cells of one quantity (classes `NAME pinned`, `NAME current`,
/// `NAME change`).
fn compared_cells(
    name: &str,
    q: Compared,
    value: fn(f64) -> String,
    change: fn(f64) -> String,
) -> [(String, String); 3] {
    [
        (format!("{name} pinned"), number(q.pinned, value)),
        (format!("{name} current"), number(q.current, value)),
        (format!("{name} change"), number(q.change(), change)),
    ]
}

/// The cells of a comparison row after the method's name, with their classes (for styling and
/// tests), in the order of [`comparison_headers`].
pub fn comparison_cells(row: &ComparisonRow) -> Vec<(String, String)> {
    let two = |v: f64| format!("{v:.2}");
    let signed_two = |v: f64| signed(v, 2);
    let mut cells = compared_cells("cost", row.cost_eur, two, signed_two).to_vec();
    cells.push((
        "cost change-pct".to_string(),
        number(row.cost_eur.change_pct(), |v| format!("{} %", signed(v, 1))),
    ));
    cells.extend(compared_cells(
        "vs-conventional",
        row.saving_vs_conventional_pct,
        |v| format!("{v:+.1}"),
        |v| format!("{} pp", signed(v, 1)),
    ));
    cells.extend(compared_cells("comfort", row.comfort_kh, two, signed_two));
    cells.extend(compared_cells(
        "starts",
        row.starts,
        |v| format!("{v:.0}"),
        |v| signed(v, 0),
    ));
    cells.extend(compared_cells("t-end", row.t_end_c, two, signed_two));
    cells
}

/// The comparison of the current run with the pinned one, shown while a run is pinned: per
/// method the pinned and the current value of what matters most, and the change (current −
/// pinned). It scrolls sideways in its own region on narrow screens.
#[component]
pub fn ComparisonTable(
    run: Signal<Option<Arc<WeekRun>>>,
    pinned: Signal<Option<Arc<WeekRun>>>,
) -> impl IntoView {
    let both = move || Some((pinned.get()?, run.get()?));
    let (groups, columns) = comparison_headers();
    let group_heads = groups
        .into_iter()
        .map(|(name, span)| view! { <th scope="colgroup" colspan=span>{name}</th> })
        .collect_view();
    let column_heads = columns
        .into_iter()
        .map(|h| view! { <th scope="col">{h}</th> })
        .collect_view();
    let body = move || {
        both()
            .map(|(p, c)| comparison_rows(&p, &c))
            .unwrap_or_default()
            .into_iter()
            .map(|row| {
                view! {
                    <tr data-method=row.method.name()>
                        <th scope="row">
                            <span class="swatch" style:background-color=row.color.clone()
                                aria-hidden="true"></span>
                            {row.method.label()}
                        </th>
                        {comparison_cells(&row)
                            .into_iter()
                            .map(|(class, text)| view! { <td class=class>{text}</td> })
                            .collect_view()}
                    </tr>
                }
            })
            .collect_view()
    };
    let caption = move || {
        both()
            .map(|(p, _)| format!("Change vs. pinned run ({})", p.title))
            .unwrap_or_default()
    };
    view! {
        <Show when=move || both().is_some()>
            <div class="table-scroll" role="region" tabindex="0" aria-labelledby="compare-caption">
            <table id="compare" class="results compare">
                <caption id="compare-caption">{caption}</caption>
                <thead>
                    <tr><th scope="col" rowspan="2">"Method"</th>{group_heads.clone()}</tr>
                    <tr>{column_heads.clone()}</tr>
                </thead>
                <tbody>{body}</tbody>
            </table>
            </div>
            <p class="hint" id="compare-note">
                "“change vs. pinned” is the current run minus the pinned one: a negative change of "
                "the weekly cost means the current run is cheaper (the % is of the pinned cost); "
                "the saving vs. conventional changes in percentage points (pp)."
            </p>
        </Show>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;

    #[test]
    fn rows_compare_with_conventional() {
        let run = run_week(&Settings::default(), None).unwrap();
        let r = rows(&run);
        assert_eq!(r.len(), run.trajectories.len());
        assert_eq!(r[0].method, Method::Conventional);
        assert_eq!(r[0].saving_vs_conventional_pct, Some(0.0));
        assert_eq!(r[0].hp_saving_vs_conventional_pct, Some(0.0));
        let psc = r.iter().find(|r| r.method == Method::Psc).unwrap();
        let expected = 100.0 * (1.0 - psc.outcome.cost_eur / r[0].outcome.cost_eur);
        assert!((psc.saving_vs_conventional_pct.unwrap() - expected).abs() < 1e-12);
        let hp = 100.0 * (1.0 - psc.outcome.hp_cost_eur / r[0].outcome.hp_cost_eur);
        assert!((psc.hp_saving_vs_conventional_pct.unwrap() - hp).abs() < 1e-12);
        // Positive = cheaper, on the total and on the heat pump's cost alike.
        for row in &r {
            assert_eq!(
                row.saving_vs_conventional_pct.unwrap() > 0.0,
                row.outcome.cost_eur < r[0].outcome.cost_eur
            );
            assert_eq!(
                row.hp_saving_vs_conventional_pct.unwrap() > 0.0,
                row.outcome.hp_cost_eur < r[0].outcome.hp_cost_eur
            );
            assert_eq!(row.color, css_color(method_color(row.method)));
        }
        assert!(
            r.iter()
                .all(|r| r.outcome.hp_cost_eur <= r.outcome.cost_eur)
        );
        for (row, t) in r.iter().zip(&run.trajectories) {
            assert_eq!(row.outcome, Outcome::of(t));
            assert_eq!(row.outcome.t_end_c, t.t_end_c);
            assert_eq!(row.outcome.cost_eur, t.total_cost_eur);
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
            assert_eq!(c[8], format!("{:+.2}", row.outcome.end_of_week_eur));
        }
    }

    #[test]
    fn the_comparison_is_current_minus_pinned() {
        use psc_core::Cluster;
        let pinned_settings = Settings {
            cluster: Cluster::C25,
            ..Settings::default()
        };
        let pinned = run_week(&pinned_settings, None).unwrap();
        let current = run_week(&Settings::default(), None).unwrap();
        let rows = comparison_rows(&pinned, &current);
        assert_eq!(
            rows.iter().map(|r| r.method).collect::<Vec<_>>(),
            current
                .trajectories
                .iter()
                .map(|t| t.method)
                .collect::<Vec<_>>()
        );
        let (groups, columns) = comparison_headers();
        assert_eq!(groups.iter().map(|g| g.1).sum::<usize>(), columns.len());
        for (row, (p, c)) in rows
            .iter()
            .zip(pinned.trajectories.iter().zip(&current.trajectories))
        {
            assert_eq!(row.cost_eur.pinned, Some(p.total_cost_eur));
            assert_eq!(row.cost_eur.current, Some(c.total_cost_eur));
            let change = c.total_cost_eur - p.total_cost_eur;
            assert_eq!(row.cost_eur.change(), Some(change));
            assert!(
                (row.cost_eur.change_pct().unwrap() - 100.0 * change / p.total_cost_eur).abs()
                    < 1e-12
            );
            assert_eq!(
                row.starts.change(),
                Some(f64::from(c.starts) - f64::from(p.starts))
            );
            let cells = comparison_cells(row);
            assert_eq!(cells.len(), columns.len());
            assert_eq!(
                cells[0],
                ("cost pinned".into(), format!("{:.2}", p.total_cost_eur))
            );
            assert_eq!(
                cells[1],
                ("cost current".into(), format!("{:.2}", c.total_cost_eur))
            );
            assert_eq!(cells[2], ("cost change".into(), signed(change, 2)));
            // The 50 kWh cluster's building needs more heat than the 25 kWh one's.
            assert!(
                change > 0.0 && cells[2].1.starts_with('+'),
                "{}",
                cells[2].1
            );
        }
        // The run compared with itself changes nothing.
        for row in comparison_rows(&current, &current) {
            assert_eq!(row.cost_eur.change(), Some(0.0));
            assert_eq!(comparison_cells(&row)[2].1, "0.00");
            assert_eq!(comparison_cells(&row)[3].1, "0.0 %");
        }
    }

    #[test]
    fn a_method_of_one_run_only_shows_dashes_and_signs_are_explicit() {
        let current = run_week(&Settings::default(), None).unwrap();
        let mut pinned = current.clone();
        pinned.trajectories.retain(|t| t.method != Method::Mpc);
        let rows = comparison_rows(&pinned, &current);
        let mpc = rows.iter().find(|r| r.method == Method::Mpc).unwrap();
        assert_eq!(mpc.cost_eur.pinned, None);
        assert_eq!(mpc.cost_eur.change(), None);
        assert_eq!(comparison_cells(mpc)[0].1, "—");
        assert_eq!(comparison_cells(mpc)[2].1, "—");
        let only_pinned = comparison_rows(&current, &pinned);
        assert_eq!(
            only_pinned.last().unwrap().method,
            Method::Mpc,
            "pinned-only methods come last"
        );
        assert_eq!(signed(0.004, 2), "0.00");
        assert_eq!(signed(-0.004, 2), "0.00");
        assert_eq!(signed(1.5, 1), "+1.5");
        assert_eq!(signed(-1.25, 1), "-1.2");
        assert_eq!(
            Compared {
                pinned: Some(0.0),
                current: Some(1.0)
            }
            .change_pct(),
            None
        );
    }
}
