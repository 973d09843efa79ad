//! The Experiments page: the core's presets or a custom form, with the price year and the end of
//! the week, run as tasks on a pool of Web Workers (sized by `navigator.hardwareConcurrency`), with a
//! progress bar, the step in words, a time-left estimate and cancel; results as the paper's table
//! and a bar chart (savings on the total and on the heat pump's cost), downloadable as CSV and JSON,
//! and kept in local storage until cleared.

use std::cell::RefCell;
use std::rc::Rc;

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;

use psc_core::experiment::{
    Experiment, ExperimentConfig, MethodSummary, PRESETS, Record, Summary, Task, TaskOutput,
    WeekRow, preset, to_csv,
};
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, EndOfWeek, Method};
use serde::{Deserialize, Serialize};
use web_sys::Worker;

use crate::chart::{BarAxes, Figure, Panel, Series, grouped_bars, method_color, shade};
use crate::controls::{end_of_week_hint, end_of_week_options, price_year_options};
use crate::data::scenarios_for;
use crate::price_years::PriceYearsSection;
use crate::protocol::{Request, Response};
use crate::route::{
    compact_list, end_of_week_in, hash_value, location_hash, price_year_in, replace_hash,
    scenario_query,
};
use crate::train_page::parse_weeks;
use crate::workers;

/// Local-storage key of the last finished experiment ([`Outcome`]).
pub const STORE_KEY: &str = "psc-ml-lab.experiment";

/// A finished experiment: what is shown, downloaded and stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub config: ExperimentConfig,
    pub summary: Summary,
    pub records: Vec<Record>,
    pub seconds: f64,
    pub workers: usize,
}

/// A CSV download of the results, with the columns the CLI writes (the core's [`to_csv`]):
/// `records.csv` (one row per [`Record`]) and `table2.csv` (one per [`WeekRow`]).
fn download_csv<T: Serialize>(file: &str, rows: &[T]) -> Result<(), String> {
    let text = to_csv(rows).map_err(|e| e.to_string())?;
    workers::download_text(file, "text/csv", &text)
}

/// Merges the tasks' outputs in task order into the core's summary.
pub fn finish(
    config: &ExperimentConfig,
    mut outputs: Vec<(usize, TaskOutput)>,
) -> Result<(Summary, Vec<Record>), String> {
    let set = scenarios_for(&config.scenario)?;
    let mut experiment = Experiment::new(config.clone(), &*set).map_err(|e| e.to_string())?;
    outputs.sort_by_key(|(i, _)| *i);
    for (_, o) in outputs {
        experiment.absorb(o);
    }
    Ok((experiment.summary(), experiment.records().to_vec()))
}

/// "1 min 05 s" or "12 s".
pub fn format_seconds(s: f64) -> String {
    if s < 10.0 {
        return format!("{:.1} s", s.max(0.0));
    }
    let s = s.round() as u64;
    if s >= 60 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{s} s")
    }
}

/// The running experiment, shared by the workers' callbacks.
struct Pool {
    config: ExperimentConfig,
    tasks: Vec<Task>,
    next: usize,
    outputs: Vec<(usize, TaskOutput)>,
    /// Per worker: its task and the share of it done.
    current: Vec<Option<(usize, f64)>>,
    workers: Vec<Worker>,
    started_ms: f64,
}

impl Pool {
    fn overall(&self) -> f64 {
        let within: f64 = self.current.iter().flatten().map(|(_, f)| f).sum();
        (self.outputs.len() as f64 + within) / self.tasks.len().max(1) as f64
    }

    fn stop(&mut self) {
        for w in &self.workers {
            w.terminate();
        }
        self.workers.clear();
    }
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

fn draw_bars(canvas: web_sys::HtmlCanvasElement, bars: &[Bar]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("bar chart: {e:?}");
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

/// The name of a method (variant) in the tables and the chart: `psc`, `psc-ann (h3)`.
pub fn method_name(method: Method, variant: &str) -> String {
    if variant.is_empty() {
        method.name().to_string()
    } else {
        format!("{method} ({variant})")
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
        title: "Validation loss per epoch of the networks (Figure 4)".into(),
        unit: "MSE",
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

/// The page.
#[component]
pub fn ExperimentsPage() -> impl IntoView {
    let hash = location_hash();
    let preset_name = RwSignal::new(
        hash_value(&hash, "preset")
            .filter(|p| preset(p).is_some())
            .unwrap_or_else(|| "smoke".to_string()),
    );
    let base = move || preset(&preset_name.get()).unwrap_or_default();
    // The custom form: starts from the preset, overrides what is filled in.
    let weeks = RwSignal::new(String::new());
    let buildings = RwSignal::new(String::new());
    let training_weeks = RwSignal::new(String::new());
    let runs = RwSignal::new(String::new());
    let epochs = RwSignal::new(String::new());
    let clusters = RwSignal::new(Vec::<Cluster>::new());
    // The scenario: the preset's price year (the `figure1-2015` … presets have their own) and end
    // of the week, unless the form or the link says otherwise.
    let price_year = RwSignal::new(PriceYear::default());
    let end_of_week = RwSignal::new(EndOfWeek::default());
    let fill = move || {
        let c = base();
        price_year.set(c.scenario.price_year);
        end_of_week.set(c.end_of_week);
        weeks.set(
            c.test_weeks
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        );
        buildings.set(
            c.evaluation_buildings
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        );
        training_weeks.set(c.training_weeks.to_string());
        runs.set(c.runs.to_string());
        epochs.set(c.mlp.epochs.to_string());
        clusters.set(c.clusters.clone());
    };
    fill();
    // A link overrides the preset's values.
    for (key, signal) in [
        ("weeks", weeks),
        ("buildings", buildings),
        ("training_weeks", training_weeks),
        ("runs", runs),
        ("epochs", epochs),
    ] {
        if let Some(v) = hash_value(&hash, key) {
            signal.set(v);
        }
    }
    if let Some(y) = price_year_in(&hash) {
        price_year.set(y);
    }
    if let Some(e) = end_of_week_in(&hash) {
        end_of_week.set(e);
    }
    if let Some(v) = hash_value(&hash, "clusters") {
        clusters.set(
            v.split(',')
                .filter_map(|c| c.parse().ok())
                .filter_map(|c| Cluster::from_kwh_per_m2a(c).ok())
                .collect(),
        );
    }

    let running = RwSignal::new(false);
    let fraction = RwSignal::new(0.0f64);
    let status = RwSignal::new(String::new());
    let outcome = RwSignal::new(
        workers::load(STORE_KEY).and_then(|t| serde_json::from_str::<Outcome>(&t).ok()),
    );
    let pool: Rc<RefCell<Option<Pool>>> = Rc::new(RefCell::new(None));
    let pool = StoredValue::new_local(pool);

    let config = move || -> Result<ExperimentConfig, String> {
        let mut c = base();
        c.test_weeks = parse_weeks(&weeks.get_untracked())?;
        c.evaluation_buildings = buildings
            .get_untracked()
            .split([',', ' '])
            .filter(|s| !s.trim().is_empty())
            .map(|s| {
                s.trim()
                    .parse()
                    .map_err(|_| format!("`{s}` is not a building"))
            })
            .collect::<Result<_, _>>()?;
        c.training_weeks = training_weeks
            .get_untracked()
            .trim()
            .parse()
            .map_err(|_| "training weeks: a whole number".to_string())?;
        c.runs = runs
            .get_untracked()
            .trim()
            .parse()
            .map_err(|_| "runs: a whole number".to_string())?;
        c.mlp.epochs = epochs
            .get_untracked()
            .trim()
            .parse()
            .map_err(|_| "epochs: a whole number".to_string())?;
        c.clusters = clusters.get_untracked();
        c.scenario.price_year = price_year.get_untracked();
        c.end_of_week = end_of_week.get_untracked();
        c.validate().map_err(|e| e.to_string())?;
        Ok(c)
    };

    let cancel = move || {
        if let Some(p) = pool.get_value().borrow_mut().as_mut() {
            p.stop();
        }
        *pool.get_value().borrow_mut() = None;
        running.set(false);
    };
    on_cleanup(cancel);

    // Gives worker `i` the next task, or lets it go when none is left.
    let dispatch = move |i: usize| {
        let cell = pool.get_value();
        let mut guard = cell.borrow_mut();
        let Some(p) = guard.as_mut() else { return };
        if p.next < p.tasks.len() {
            let index = p.next;
            p.next += 1;
            p.current[i] = Some((index, 0.0));
            let request = Request::Task {
                config: Box::new(p.config.clone()),
                index,
                task: p.tasks[index].clone(),
            };
            if let Some(w) = p.workers.get(i) {
                let _ = workers::post(w, &request);
            }
        } else {
            p.current[i] = None;
        }
    };

    let on_response = move |i: usize, r: Response| match r {
        Response::Ready => dispatch(i),
        Response::Progress {
            fraction: f,
            message,
        } => {
            let cell = pool.get_value();
            let mut guard = cell.borrow_mut();
            let Some(p) = guard.as_mut() else { return };
            let n = p.tasks.len() as f64;
            if let Some((index, within)) = p.current[i].as_mut() {
                *within = (f * n - *index as f64).clamp(0.0, 1.0);
            }
            let overall = p.overall();
            let elapsed = (workers::now_ms() - p.started_ms) / 1000.0;
            let left = if overall > 0.01 {
                format!(
                    ", about {} left",
                    format_seconds(elapsed * (1.0 - overall) / overall)
                )
            } else {
                String::new()
            };
            fraction.set(overall);
            status.set(format!(
                "{:.0} % — {message} ({} of {} tasks done{left})",
                100.0 * overall,
                p.outputs.len(),
                p.tasks.len()
            ));
        }
        Response::TaskDone { index, output } => {
            let finished = {
                let cell = pool.get_value();
                let mut guard = cell.borrow_mut();
                let Some(p) = guard.as_mut() else { return };
                p.outputs.push((index, *output));
                p.current[i] = None;
                fraction.set(p.overall());
                if p.outputs.len() == p.tasks.len() {
                    p.stop();
                    let seconds = (workers::now_ms() - p.started_ms) / 1000.0;
                    Some((
                        p.config.clone(),
                        std::mem::take(&mut p.outputs),
                        seconds,
                        p.current.len(),
                    ))
                } else {
                    None
                }
            };
            match finished {
                None => dispatch(i),
                Some((config, outputs, seconds, n)) => {
                    *pool.get_value().borrow_mut() = None;
                    running.set(false);
                    match finish(&config, outputs) {
                        Ok((summary, records)) => {
                            let o = Outcome {
                                config,
                                summary,
                                records,
                                seconds,
                                workers: n,
                            };
                            if let Ok(text) = serde_json::to_string(&o) {
                                workers::store(STORE_KEY, &text);
                            }
                            status.set(format!(
                                "Done: {} records in {} with {n} worker(s).",
                                o.records.len(),
                                format_seconds(seconds)
                            ));
                            outcome.set(Some(o));
                        }
                        Err(e) => status.set(format!("The results could not be summarised: {e}")),
                    }
                }
            }
        }
        Response::Failed { message } => {
            cancel();
            status.set(format!("The experiment failed: {message}"));
        }
        Response::Epoch(_) | Response::Trained { .. } => {}
    };

    let start = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        cancel();
        replace_hash(&format!(
            "#page=experiments&preset={}&clusters={}&weeks={}&buildings={}&training_weeks={}&runs={}&epochs={}&{}",
            preset_name.get_untracked(),
            clusters
                .get_untracked()
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(","),
            compact_list(&weeks.get_untracked()),
            compact_list(&buildings.get_untracked()),
            training_weeks.get_untracked().trim(),
            runs.get_untracked().trim(),
            epochs.get_untracked().trim(),
            scenario_query(price_year.get_untracked(), end_of_week.get_untracked())
        ));
        let c = match config() {
            Ok(c) => c,
            Err(e) => {
                status.set(format!("Not started: {e}"));
                return;
            }
        };
        let set = match scenarios_for(&c.scenario) {
            Ok(s) => s,
            Err(e) => {
                status.set(e);
                return;
            }
        };
        let tasks = match Experiment::new(c.clone(), &*set) {
            Ok(e) => e.tasks().to_vec(),
            Err(e) => {
                status.set(format!("Not started: {e}"));
                return;
            }
        };
        let n = workers::pool_size().min(tasks.len()).max(1);
        *pool.get_value().borrow_mut() = Some(Pool {
            config: c,
            tasks,
            next: 0,
            outputs: Vec::new(),
            current: vec![None; n],
            workers: Vec::new(),
            started_ms: workers::now_ms(),
        });
        let mut spawned = Vec::new();
        for i in 0..n {
            match workers::spawn(move |r| on_response(i, r)) {
                Ok(w) => spawned.push(w),
                Err(e) => {
                    status.set(e);
                    cancel();
                    return;
                }
            }
        }
        if let Some(p) = pool.get_value().borrow_mut().as_mut() {
            p.workers = spawned;
        }
        fraction.set(0.0);
        running.set(true);
        status.set(format!("Starting {n} worker(s) …"));
    };

    let canvas = NodeRef::<html::Canvas>::new();
    Effect::new(move |_| {
        if let (Some(c), Some(o)) = (canvas.get(), outcome.get()) {
            let _ = draw_bars(c, &bars(&o.summary));
        }
    });
    let preset_options = PRESETS
        .iter()
        .map(|(name, what)| {
            let name = name.to_string();
            let n2 = name.clone();
            view! { <option value=name.clone() prop:selected=move || preset_name.get() == n2>{format!("{name}: {what}")}</option> }
        })
        .collect_view();
    let cluster_boxes = Cluster::ALL
        .into_iter()
        .map(|c| {
            let id = format!("exp-cluster-{c}");
            let for_id = id.clone();
            view! {
                <label for=for_id class="check">
                    <input id=id type="checkbox" prop:checked=move || clusters.get().contains(&c)
                        on:change=move |ev| {
                            let on = event_target_checked(&ev);
                            clusters.update(|v| { v.retain(|x| *x != c); if on { v.push(c) } });
                        }/>
                    {format!(" {c} kWh/(m²·a)")}
                </label>
            }
        })
        .collect_view();
    let text_field = |id: &'static str, label: &'static str, value: RwSignal<String>| {
        view! {
            <label for=id>{label}
                <input id=id type="text" prop:value=move || value.get() on:change=move |ev| value.set(event_target_value(&ev))/>
            </label>
        }
    };
    let table = move || {
        outcome.get().map(|o| {
            let valued = o.config.end_of_week == EndOfWeek::Valued;
            let rows = o.summary.methods.iter().map(|m| {
                let tds = method_cells(m, valued)
                    .into_iter()
                    .map(|(class, text)| view! { <td class=class>{text}</td> })
                    .collect_view();
                view! {
                    <tr data-method=m.method.name()>
                        <td>{m.cluster.to_string()}</td>
                        <th scope="row">{method_name(m.method, &m.variant)}</th>
                        {tds}
                    </tr>
                }
            }).collect_view();
            let method_head = method_headers(valued)
                .into_iter()
                .map(|h| view! { <th scope="col">{h}</th> })
                .collect_view();
            let scenario = scenario_words(&o.config);
            let for_csv = o.records.clone();
            let for_table2 = o.summary.table2.clone();
            let for_json = o.clone();
            let (columns, t2rows) = table2(&o.summary);
            let head = columns.iter().map(|c| view! { <th scope="col">{c.clone()}</th> }).collect_view();
            let body = t2rows
                .into_iter()
                .map(|(name, cells)| {
                    let tds = cells
                        .into_iter()
                        .map(|v| {
                            let (cost, savings) = v.as_ref().map(table2_cell).unwrap_or_default();
                            view! {
                                <td>
                                    <span class="cost">{cost}</span>
                                    {savings.map(|s| view! { <br/><span class="hint savings">{s}</span> })}
                                </td>
                            }
                        })
                        .collect_view();
                    view! { <tr><th scope="row">{name}</th>{tds}</tr> }
                })
                .collect_view();
            view! {
                // Wide tables scroll sideways in a region that takes the focus (keyboard scrolling).
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="exp-table2-caption">
                <table class="results" id="exp-table2" aria-describedby="exp-table2-note">
                    <caption id="exp-table2-caption">{format!("Mean weekly cost per test week and method (€), as in the paper's Table 2 ({scenario})")}</caption>
                    <thead><tr><th scope="col">"Week"</th>{head}</tr></thead>
                    <tbody>{body}</tbody>
                </table>
                </div>
                <p class="hint" id="exp-table2-note">
                    "Under each cost: the improvement over conventional control on the total cost, then on "
                    "the heat pump's cost alone (HP); 1 − cost ÷ cost of conventional control, positive: cheaper."
                </p>
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="exp-results-caption">
                <table class="results" id="exp-results" aria-describedby="exp-results-note">
                    <caption id="exp-results-caption">{format!("{}: mean weekly results, {scenario} ({} records, {} with {} worker(s))", o.config.name, o.records.len(), format_seconds(o.seconds), o.workers)}</caption>
                    <thead><tr>
                        <th scope="col">"Cluster"</th><th scope="col">"Method"</th>{method_head}
                    </tr></thead>
                    <tbody>{rows}</tbody>
                </table>
                </div>
                <p class="hint" id="exp-results-note">
                    "“saving vs. conventional” and “saving vs. PSC” are 1 − mean cost ÷ the reference's (positive: cheaper); "
                    "“HP saving” is the same on the heat pump's cost alone. T_end is the storage temperature at "
                    "the end of the week, Δ stored heat the heat at the end minus at the start (negative: drained)."
                </p>
                <p>
                    <button id="exp-csv" class="btn" type="button" on:click=move |_| {
                        if let Err(e) = download_csv("records.csv", &for_csv) { status.set(e) }
                    }>"Download records.csv"</button>
                    <button id="exp-table2-csv" class="btn" type="button" on:click=move |_| {
                        if let Err(e) = download_csv("table2.csv", &for_table2) { status.set(e) }
                    }>"Download table2.csv"</button>
                    <button id="exp-json" class="btn" type="button" on:click=move |_| {
                        let text = serde_json::to_string_pretty(&for_json).unwrap_or_default();
                        if let Err(e) = workers::download_text("experiment.json", "application/json", &text) { status.set(e) }
                    }>"Download experiment.json"</button>
                </p>
            }
        })
    };
    view! {
        <h2 id="page-title" tabindex="-1">"Experiments"</h2>
        <p>"The paper's protocol: tasks (reference methods per week, PSC-ML per week and run) run on a pool of Web Workers, one per core."</p>
        <form class="card" id="exp-form" on:submit=start>
            <div class="controls">
                <label for="exp-preset">"Preset"</label>
                <select id="exp-preset" on:change=move |ev| { preset_name.set(event_target_value(&ev)); fill(); }>{preset_options}</select>
                <span class="field"><label for="exp-prices">"Price year"</label>
                <select id="exp-prices" on:change=move |ev| {
                    if let Ok(y) = event_target_value(&ev).parse::<PriceYear>() { price_year.set(y) }
                }>{price_year_options(price_year.into())}</select></span>
                <span class="field"><label for="exp-end-of-week">"End of week"</label>
                <select id="exp-end-of-week" aria-describedby="exp-end-of-week-hint" on:change=move |ev| {
                    if let Ok(e) = event_target_value(&ev).parse::<EndOfWeek>() { end_of_week.set(e) }
                }>{end_of_week_options(end_of_week.into())}</select></span>
                {end_of_week_hint("exp-end-of-week-hint", end_of_week.into())}
            </div>
            <fieldset class="params">
                <legend>"Custom settings (start from the preset)"</legend>
                <div>{cluster_boxes}</div>
                {text_field("exp-weeks", "Test weeks", weeks)}
                {text_field("exp-buildings", "Evaluation buildings", buildings)}
                {text_field("exp-training-weeks", "Training weeks per run", training_weeks)}
                {text_field("exp-runs", "Runs", runs)}
                {text_field("exp-epochs", "MLP epochs", epochs)}
            </fieldset>
            <button id="exp-start" class="btn" type="submit" prop:disabled=move || running.get()>"Run experiment"</button>
            <button id="exp-cancel" class="btn secondary" type="button" prop:disabled=move || !running.get()
                on:click=move |_| { cancel(); status.set("Cancelled.".into()); }>"Cancel"</button>
            <button id="exp-clear" class="btn secondary" type="button"
                on:click=move |_| { workers::forget(STORE_KEY); outcome.set(None); status.set("Cleared the stored results.".into()); }>"Clear stored results"</button>
        </form>
        <progress id="exp-progress" max="1" prop:value=move || fraction.get() aria-label="Experiment progress"></progress>
        <p id="exp-status" role="status" aria-live="polite">{move || status.get()}</p>
        {table}
        <Show when=move || outcome.get().is_some_and(|o| !o.summary.loss_curves.is_empty())>
        <div class="figure">
            <Figure
                panels=Signal::derive(move || outcome.get().and_then(|o| loss_figure(&o.summary)).map(|p| vec![p]))
                slots=vec![("exp-loss", "Validation loss per epoch of each trained network".to_string())]
            />
        </div>
        </Show>
        <Show when=move || outcome.get().is_some()>
            <figure class="panel">
                <canvas id="exp-chart" node_ref=canvas width="960" height="320" role="img"
                    aria-label="Bar chart of the cost improvement of each method over conventional control, on the total cost and on the heat pump's cost alone"
                    aria-describedby="exp-chart-desc"></canvas>
                <figcaption id="exp-chart-desc" class="sr-only">
                    {move || outcome.get().map(|o| describe_bars(&bars(&o.summary)))}
                </figcaption>
                <button type="button" class="png" id="exp-chart-png"
                    aria-label="Download the bar chart of the cost improvement as PNG"
                    on:click=move |_| { let _ = workers::download_canvas("exp-chart", "improvement.png"); }>"PNG"</button>
            </figure>
        </Show>
        <PriceYearsSection/>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::ModelKind;

    #[test]
    fn seconds_read_well() {
        assert_eq!(format_seconds(12.4), "12 s");
        assert_eq!(format_seconds(0.44), "0.4 s");
        assert_eq!(format_seconds(65.0), "1 min 05 s");
    }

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
            ..serde_json::from_str(
                "{\"name\":\"t\",\"methods\":[],\"table2\":[],\"loss_curves\":[],\"notes\":[]}",
            )
            .unwrap()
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
        assert_eq!(cols, [Method::Conventional.name(), Method::Psc.name()]);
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
                format!("{} (self)", Method::PSC_ANN.name()),
                format!("{rf} (self)")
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
        assert_eq!(b[0].name, "25 psc");
        // Each bar in its method's colour, whatever else is in the summary.
        assert_eq!(b[0].color, method_color(Method::Psc));
        assert_eq!(b[1].color, method_color(Method::PSC_ANN));
        assert!((b[1].total_pct - 3.1).abs() < 1e-9);
        assert!((b[1].hp_pct.unwrap() - 8.2).abs() < 1e-9);
        assert_eq!(b[0].hp_pct, None);
        assert_eq!(
            describe_bars(&b),
            "Cost improvement over conventional control (positive: cheaper), on the total cost and \
             on the heat pump's cost alone (HP): 25 psc +3.1 %; 25 psc-ann +3.1 % (HP +8.2 %)."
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
            cost_eur: 30.0,
            hp_cost_eur: 12.0,
            comfort_kh: 0.0,
            starts: 7,
            t_end_c: 20.75,
            stored_heat_change_kwh: -14.5,
            end_of_week_eur: 1.25,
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
