//! The Experiments page: the core's presets or a custom form, run as tasks on a pool of Web Workers
//! (sized by `navigator.hardwareConcurrency`), with a progress bar, the step in words, a time-left
//! estimate and cancel; results as the paper's table and a bar chart, downloadable as CSV and JSON,
//! and kept in local storage until cleared.

use std::cell::RefCell;
use std::rc::Rc;

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use psc_core::Cluster;
use psc_core::experiment::{
    Experiment, ExperimentConfig, ExperimentMethod, PRESETS, Record, Summary, Task, TaskOutput,
    preset,
};
use serde::{Deserialize, Serialize};
use web_sys::Worker;

use crate::chart::{Figure, METHOD_COLORS, Panel, Series, method_color};
use crate::data::scenarios_for;
use crate::protocol::{Request, Response};
use crate::route::{compact_list, hash_value, location_hash, replace_hash};
use crate::train_page::parse_weeks;
use crate::workers;

const STORE_KEY: &str = "psc-ml-lab.experiment";

/// A finished experiment: what is shown, downloaded and stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub config: ExperimentConfig,
    pub summary: Summary,
    pub records: Vec<Record>,
    pub seconds: f64,
    pub workers: usize,
}

/// `records.csv`: one row per evaluated (cluster, building, week, run, method).
pub fn records_csv(records: &[Record]) -> String {
    let mut out = String::from(
        "cluster,building,week,run,method,variant,cost_eur,hp_cost_eur,comfort_kh,starts,validation_mse\n",
    );
    for r in records {
        out.push_str(&format!(
            "{},{},{},{},{},{},{:.6},{:.6},{:.6},{},{}\n",
            r.cluster,
            r.building,
            r.week,
            r.run,
            r.method.name(),
            r.variant.replace(',', ";"),
            r.cost_eur,
            r.hp_cost_eur,
            r.comfort_kh,
            r.starts,
            r.validation_mse
                .map(|v| format!("{v:.6}"))
                .unwrap_or_default()
        ));
    }
    out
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

fn draw_bars(
    canvas: web_sys::HtmlCanvasElement,
    bars: &[(String, f64, RGBColor)],
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("bar chart: {e:?}");
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or("bar chart: no 2D context")?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let lo = bars.iter().map(|b| b.1).fold(0.0f64, f64::min);
    let hi = bars.iter().map(|b| b.1).fold(0.0f64, f64::max);
    let pad = ((hi - lo) * 0.1).max(0.5);
    let n = bars.len().max(1);
    let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Cost improvement over conventional control (%)",
            ("sans-serif", 16),
        )
        .margin(8)
        .x_label_area_size(60)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..n as f64, (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 {
                labels.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("%")
        .y_label_formatter(&|v| format!("{v:.1}"))
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(bars.iter().enumerate().map(|(i, (_, v, c))| {
            Rectangle::new([(i as f64 + 0.15, 0.0), (i as f64 + 0.85, *v)], c.filled())
        }))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Bars of the summary: improvement over conventional per cluster and method (variant).
pub fn bars(summary: &Summary) -> Vec<(String, f64, RGBColor)> {
    summary
        .methods
        .iter()
        .filter(|m| m.method != ExperimentMethod::Conventional)
        .filter_map(|m| {
            m.improvement_vs_conventional.map(|f| {
                let k = ExperimentMethod::ALL
                    .iter()
                    .position(|x| *x == m.method)
                    .unwrap_or(0);
                let name = if m.variant.is_empty() {
                    m.method.name().to_string()
                } else {
                    m.variant.clone()
                };
                (
                    format!("{} {}", m.cluster, name),
                    100.0 * f,
                    method_color(k),
                )
            })
        })
        .collect()
}

/// The bar chart in words, for screen readers: every bar's name and value.
pub fn describe_bars(bars: &[(String, f64, RGBColor)]) -> String {
    if bars.is_empty() {
        return "No method to compare with conventional control.".into();
    }
    let items: Vec<String> = bars
        .iter()
        .map(|(name, v, _)| format!("{name} {v:+.1} %"))
        .collect();
    format!(
        "Cost improvement over conventional control: {}.",
        items.join("; ")
    )
}

/// Figure 4: the validation loss per epoch of every trained network (at most 6 curves).
pub fn loss_figure(summary: &Summary) -> Option<Panel> {
    let series: Vec<Series> = summary
        .loss_curves
        .iter()
        .take(METHOD_COLORS.len())
        .enumerate()
        .map(|(i, c)| Series {
            name: format!("{} wk {} run {}", c.cluster, c.week, c.run + 1),
            color: method_color(i),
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
        x_step_days: 1.0,
        x_label: "epoch",
    })
}

/// A row of [`table2`]: its name and one cell per column.
pub type Table2Row = (String, Vec<Option<f64>>);

/// The paper's Table 2 layout: one row per (cluster, week), one column per method (variant), the
/// mean weekly cost in each cell.
pub fn table2(summary: &Summary) -> (Vec<String>, Vec<Table2Row>) {
    let label = |r: &psc_core::experiment::WeekRow| {
        if r.variant.is_empty() {
            r.method.name().to_string()
        } else {
            r.variant.clone()
        }
    };
    let mut columns: Vec<String> = Vec::new();
    let mut keys: Vec<(Cluster, u32)> = Vec::new();
    for r in &summary.table2 {
        if !columns.contains(&label(r)) {
            columns.push(label(r));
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
                        .find(|r| r.cluster == c && r.week == w && &label(r) == col)
                        .map(|r| r.mean_cost_eur)
                })
                .collect();
            (format!("{c} kWh/(m²·a), week {w}"), cells)
        })
        .collect();
    (columns, rows)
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
    let fill = move || {
        let c = base();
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
            "#page=experiments&preset={}&clusters={}&weeks={}&buildings={}&training_weeks={}&runs={}&epochs={}",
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
            epochs.get_untracked().trim()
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
            let rows = o.summary.methods.iter().map(|m| view! {
                <tr data-method=m.method.name()>
                    <td>{m.cluster.to_string()}</td>
                    <th scope="row">{if m.variant.is_empty() { m.method.name().to_string() } else { format!("{} ({})", m.method.name(), m.variant) }}</th>
                    <td>{m.weeks}</td>
                    <td class="cost">{format!("{:.2}", m.mean_cost_eur)}</td>
                    <td>{format!("{:.2}", m.mean_comfort_kh)}</td>
                    <td>{format!("{:.1}", m.mean_starts)}</td>
                    <td>{m.improvement_vs_conventional.map(|f| format!("{:+.2} %", 100.0 * f)).unwrap_or_default()}</td>
                    <td>{m.improvement_vs_psc.map(|f| format!("{:+.2} %", 100.0 * f)).unwrap_or_default()}</td>
                    <td>{m.mean_training_seconds.map(|s| format!("{s:.2}")).unwrap_or_default()}</td>
                </tr>
            }).collect_view();
            let for_csv = o.records.clone();
            let for_json = o.clone();
            let (columns, t2rows) = table2(&o.summary);
            let head = columns.iter().map(|c| view! { <th scope="col">{c.clone()}</th> }).collect_view();
            let body = t2rows
                .into_iter()
                .map(|(name, cells)| {
                    let tds = cells
                        .into_iter()
                        .map(|v| view! { <td>{v.map(|v| format!("{v:.2}")).unwrap_or_default()}</td> })
                        .collect_view();
                    view! { <tr><th scope="row">{name}</th>{tds}</tr> }
                })
                .collect_view();
            view! {
                // Wide tables scroll sideways in a region that takes the focus (keyboard scrolling).
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="exp-table2-caption">
                <table class="results" id="exp-table2">
                    <caption id="exp-table2-caption">"Mean weekly cost per test week and method (€), as in the paper's Table 2"</caption>
                    <thead><tr><th scope="col">"Week"</th>{head}</tr></thead>
                    <tbody>{body}</tbody>
                </table>
                </div>
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="exp-results-caption">
                <table class="results" id="exp-results">
                    <caption id="exp-results-caption">{format!("{}: mean weekly results ({} records, {} with {} worker(s))", o.config.name, o.records.len(), format_seconds(o.seconds), o.workers)}</caption>
                    <thead><tr>
                        <th scope="col">"Cluster"</th><th scope="col">"Method"</th><th scope="col">"Weeks"</th>
                        <th scope="col">"Mean cost (€)"</th><th scope="col">"Comfort (K·h)"</th><th scope="col">"Starts"</th>
                        <th scope="col">"vs. conventional"</th><th scope="col">"vs. PSC"</th>
                        <th scope="col">"Training (s)"</th>
                    </tr></thead>
                    <tbody>{rows}</tbody>
                </table>
                </div>
                <p>
                    <button id="exp-csv" class="btn" type="button" on:click=move |_| {
                        if let Err(e) = workers::download_text("records.csv", "text/csv", &records_csv(&for_csv)) { status.set(e) }
                    }>"Download records.csv"</button>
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
                    aria-label="Bar chart of the cost improvement of each method over conventional control"
                    aria-describedby="exp-chart-desc"></canvas>
                <figcaption id="exp-chart-desc" class="sr-only">
                    {move || outcome.get().map(|o| describe_bars(&bars(&o.summary)))}
                </figcaption>
                <button type="button" class="png" id="exp-chart-png"
                    aria-label="Download the bar chart of the cost improvement as PNG"
                    on:click=move |_| { let _ = workers::download_canvas("exp-chart", "improvement.png"); }>"PNG"</button>
            </figure>
        </Show>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_read_well() {
        assert_eq!(format_seconds(12.4), "12 s");
        assert_eq!(format_seconds(0.44), "0.4 s");
        assert_eq!(format_seconds(65.0), "1 min 05 s");
    }

    #[test]
    fn table2_has_a_cell_per_week_and_method() {
        use psc_core::experiment::WeekRow;
        let row = |week, method, cost| WeekRow {
            cluster: Cluster::C50,
            week,
            method,
            variant: String::new(),
            weeks: 1,
            mean_cost_eur: cost,
            mean_comfort_kh: 0.0,
        };
        let summary = Summary {
            table2: vec![
                row(2, ExperimentMethod::Conventional, 10.0),
                row(2, ExperimentMethod::Psc, 9.0),
                row(3, ExperimentMethod::Psc, 8.0),
            ],
            ..serde_json::from_str(
                "{\"name\":\"t\",\"methods\":[],\"table2\":[],\"loss_curves\":[],\"notes\":[]}",
            )
            .unwrap()
        };
        let (cols, rows) = table2(&summary);
        assert_eq!(cols, ["conventional", "psc"]);
        assert_eq!(rows[0].1, vec![Some(10.0), Some(9.0)]);
        assert_eq!(rows[1].1, vec![None, Some(8.0)]);
    }

    #[test]
    fn bars_in_words() {
        let b = vec![
            ("25 psc".to_string(), 3.27, method_color(1)),
            ("25 psc-ann".to_string(), -1.0, method_color(3)),
        ];
        assert_eq!(
            describe_bars(&b),
            "Cost improvement over conventional control: 25 psc +3.3 %; 25 psc-ann -1.0 %."
        );
        assert!(describe_bars(&[]).starts_with("No method"));
    }

    #[test]
    fn csv_has_a_row_per_record() {
        assert_eq!(records_csv(&[]).lines().count(), 1);
    }
}
