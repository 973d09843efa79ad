//! The Experiments page: the core's presets or a custom form, with the price year and the end of
//! the week, run as tasks on a pool of Web Workers (sized by `navigator.hardwareConcurrency`), with a
//! progress bar, the step in words, a time-left estimate and cancel; results as the paper's table
//! and a bar chart (savings on the total and on the heat pump's cost), downloadable as CSV and JSON,
//! and kept in local storage until cleared. Before anything is run, the paper's Table 2 and
//! Figure 1 beside our precomputed full-scale runs ([`crate::pages::experiments::paper_comparison`]), each preset one
//! click from running live. The state and its logic are plain Rust in
//! [`crate::pages::experiments::state`] (form, outcome), [`crate::pages::experiments::pool`] (the workers' tasks and messages) and [`crate::pages::experiments::results`] (what the
//! tables and the chart show); this component only binds them to the DOM and the workers.

pub mod paper_comparison;
pub mod pool;
pub mod price_years;
pub mod results;
pub mod state;

use std::cell::RefCell;
use std::rc::Rc;

use leptos::html;
use leptos::prelude::*;

use psc_core::experiment::PRESETS;
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, EndOfWeek};
use web_sys::Worker;

use crate::error::AppError;
use crate::pages::experiments::paper_comparison::PaperComparisonSection;
use crate::pages::experiments::pool::{Reaction, WorkerPool};
use crate::pages::experiments::price_years::PriceYearsSection;
use crate::pages::experiments::results::{
    bars, describe_bars, download_csv, draw_bars, loss_figure, method_cells, method_headers,
    method_name, scenario_words, table2, table2_cell,
};
use crate::pages::experiments::state::{
    ExperimentForm, Outcome, STORE_KEY, TextField, format_seconds,
};
use crate::platform::files;
use crate::platform::protocol::Response;
use crate::platform::route::{Page, location_hash, replace_hash};
use crate::platform::storage;
use crate::platform::workers;
use crate::session::form::{count, ignored_note};
use crate::widgets::chart::Figure;
use crate::widgets::controls::{end_of_week_hint, end_of_week_options, price_year_options};
use crate::widgets::guide::Guide;
use psc_core::learning::LOSS_UNIT;

/// A running experiment: its schedule and the workers that run it.
struct Running {
    pool: WorkerPool,
    workers: Vec<Worker>,
}

impl Running {
    fn stop(&mut self) {
        for w in &self.workers {
            w.terminate();
        }
        self.workers.clear();
    }
}

type RunningCell = StoredValue<Rc<RefCell<Option<Running>>>, LocalStorage>;

/// The page: the form, the run's progress, its results and the precomputed comparisons.
#[component]
pub fn ExperimentsPage() -> impl IntoView {
    // The form from the link (a preset, overridden by what the link fills in).
    let state = expect_context::<crate::session::AppState>();
    let (initial, ignored) = ExperimentForm::from_query(&location_hash());
    let form = RwSignal::new(initial);
    let running = RwSignal::new(false);
    let fraction = RwSignal::new(0.0f64);
    let status = RwSignal::new(ignored_note(&ignored).unwrap_or_default());
    follow_guide(form, status);
    let outcome = RwSignal::new(storage::load_json::<Outcome>(STORE_KEY));
    let pool: RunningCell = StoredValue::new_local(Rc::new(RefCell::new(None)));

    let cancel = move || {
        if let Some(mut r) = pool.get_value().borrow_mut().take() {
            r.stop();
        }
        running.set(false);
    };
    on_cleanup(cancel);

    // Carries out what the pool makes of worker `i`'s message.
    let on_response = move |i: usize, response: Response| {
        let reaction = {
            let cell = pool.get_value();
            let mut guard = cell.borrow_mut();
            let Some(r) = guard.as_mut() else { return };
            let reaction = r.pool.respond(i, response, workers::now_ms());
            fraction.set(r.pool.overall());
            match reaction {
                Reaction::Post(request) => {
                    if let Some(w) = r.workers.get(i)
                        && let Err(e) = workers::post(w, &request)
                    {
                        status.set(e.to_string());
                    }
                    return;
                }
                Reaction::Done(_) => r.stop(),
                _ => {}
            }
            reaction
        };
        match reaction {
            Reaction::Post(_) | Reaction::Wait => {}
            Reaction::Status(line) => status.set(line),
            Reaction::Done(result) => {
                *pool.get_value().borrow_mut() = None;
                running.set(false);
                match result {
                    Ok(o) => {
                        storage::store_json(STORE_KEY, &o);
                        status.set(o.status());
                        outcome.set(Some(*o));
                    }
                    Err(e) => status.set(e.to_string()),
                }
            }
            Reaction::Failed(message) => {
                cancel();
                status.set(message);
            }
        }
    };

    // Starts the experiment the form describes.
    let launch = move || {
        cancel();
        let f = form.get_untracked();
        replace_hash(&format!("#page=experiments&{}", f.to_query()));
        // The Data page's building parameters apply here as on every page.
        let params = state.params.get_untracked();
        let schedule =
            match WorkerPool::for_form(&f, params, workers::pool_size(), workers::now_ms()) {
                Ok(p) => p,
                Err(e) => return status.set(e.to_string()),
            };
        let n = schedule.size();
        *pool.get_value().borrow_mut() = Some(Running {
            pool: schedule,
            workers: Vec::new(),
        });
        let mut spawned = Vec::new();
        for i in 0..n {
            match workers::spawn(move |r| on_response(i, r)) {
                Ok(w) => spawned.push(w),
                Err(e) => {
                    status.set(e.to_string());
                    cancel();
                    return;
                }
            }
        }
        if let Some(r) = pool.get_value().borrow_mut().as_mut() {
            r.workers = spawned;
        }
        fraction.set(0.0);
        running.set(true);
        status.set(format!("Starting {} …", count(n, "worker", "workers")));
    };
    // "Run it live" beside the precomputed comparison: that preset in the form, started.
    let run_preset = Callback::new(move |name: String| {
        form.set(ExperimentForm::for_preset(&name));
        launch();
    });
    let controls = FormActions {
        start: Callback::new(move |()| launch()),
        cancel: Callback::new(move |()| {
            cancel();
            status.set("Cancelled.".into());
        }),
        clear: Callback::new(move |()| {
            storage::forget(STORE_KEY);
            outcome.set(None);
            status.set("Cleared the stored results.".into());
        }),
    };
    view! {
        <h2 id="page-title" tabindex="-1">"Experiments"</h2>
        <p>"The paper's protocol: tasks (reference methods per week, PSC-ML per week and run) run on a pool of Web Workers, one per core."</p>
        <p class="note" id="exp-params-note">{move || crate::widgets::params_form::params_in_use_note(state.params.get().is_some())}</p>
        <ExperimentFormCard form running=running.into() actions=controls/>
        <progress id="exp-progress" max="1" prop:value=move || fraction.get() aria-label="Experiment progress"></progress>
        <p id="exp-status" role="status" aria-live="polite">{move || status.get()}</p>
        <ResultTables outcome=outcome.into() status/>
        <LossFigure outcome=outcome.into()/>
        <ImprovementChart outcome=outcome.into()/>
        <PaperComparisonSection on_run=run_preset running=running.into()/>
        <PriceYearsSection/>
    }
}

/// A guide step followed while this page is open ("Reproduce Table 2" with another preset in the
/// form): its link's preset replaces the form, as opening the page by it would.
fn follow_guide(form: RwSignal<ExperimentForm>, status: RwSignal<String>) {
    if let Some(guide) = use_context::<Guide>() {
        Effect::new(move |seen: Option<u32>| {
            let (count, href) = guide.followed();
            if seen.is_some_and(|s| s != count) && Page::from_hash(href) == Page::Experiments {
                let (linked, ignored) = ExperimentForm::from_query(href);
                form.set(linked);
                status.set(ignored_note(&ignored).unwrap_or_default());
            }
            count
        });
    }
}

/// What the form's buttons do.
#[derive(Clone, Copy)]
struct FormActions {
    start: Callback<()>,
    cancel: Callback<()>,
    clear: Callback<()>,
}

/// The preset, the scenario and the custom fields, with run, cancel and clear.
#[component]
fn ExperimentFormCard(
    form: RwSignal<ExperimentForm>,
    running: Signal<bool>,
    actions: FormActions,
) -> impl IntoView {
    let price_year = Signal::derive(move || form.with(|f| f.price_year));
    let end_of_week = Signal::derive(move || form.with(|f| f.end_of_week));
    let preset_options = PRESETS
        .iter()
        .map(|(name, what)| {
            let name = name.to_string();
            let n2 = name.clone();
            view! { <option value=name.clone() prop:selected=move || form.with(|f| f.preset == n2)>{format!("{name}: {what}")}</option> }
        })
        .collect_view();
    let cluster_boxes = Cluster::ALL
        .into_iter()
        .map(|c| {
            let id = format!("exp-cluster-{c}");
            let for_id = id.clone();
            view! {
                <label for=for_id class="check">
                    <input id=id type="checkbox" prop:checked=move || form.with(|f| f.clusters.contains(&c))
                        on:change=move |ev| {
                            let on = event_target_checked(&ev);
                            form.update(|f| f.set_cluster(c, on));
                        }/>
                    {format!(" {c} kWh/(m²·a)")}
                </label>
            }
        })
        .collect_view();
    let text_field = move |id: &'static str, label: &'static str, field: TextField| {
        view! {
            <label for=id>{label}
                <input id=id type="text" prop:value=move || form.with(|f| f.text(field).to_string())
                    on:change=move |ev| form.update(|f| *f.text_mut(field) = event_target_value(&ev))/>
            </label>
        }
    };
    let start = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        actions.start.run(());
    };
    view! {
        <form class="card" id="exp-form" on:submit=start>
            <div class="controls">
                <label for="exp-preset">"Preset"</label>
                <select id="exp-preset" on:change=move |ev| form.set(ExperimentForm::for_preset(&event_target_value(&ev)))>{preset_options}</select>
                <span class="field"><label for="exp-prices">"Price year"</label>
                <select id="exp-prices" on:change=move |ev| {
                    if let Ok(y) = event_target_value(&ev).parse::<PriceYear>() { form.update(|f| f.price_year = y) }
                }>{price_year_options(price_year)}</select></span>
                <span class="field"><label for="exp-end-of-week">"End of week"</label>
                <select id="exp-end-of-week" aria-describedby="exp-end-of-week-hint" on:change=move |ev| {
                    if let Ok(e) = event_target_value(&ev).parse::<EndOfWeek>() { form.update(|f| f.end_of_week = e) }
                }>{end_of_week_options(end_of_week)}</select></span>
                {end_of_week_hint("exp-end-of-week-hint", end_of_week)}
            </div>
            <fieldset class="params">
                <legend>"Custom settings (start from the preset)"</legend>
                <div>{cluster_boxes}</div>
                {text_field("exp-weeks", "Test weeks", TextField::Weeks)}
                {text_field("exp-buildings", "Evaluation buildings", TextField::Buildings)}
                {text_field("exp-training-weeks", "Training weeks per run", TextField::TrainingWeeks)}
                {text_field("exp-runs", "Runs", TextField::Runs)}
                {text_field("exp-epochs", "MLP epochs", TextField::Epochs)}
            </fieldset>
            <button id="exp-start" class="btn" type="submit" prop:disabled=move || running.get()>"Run experiment"</button>
            <button id="exp-cancel" class="btn secondary" type="button" prop:disabled=move || !running.get()
                on:click=move |_| actions.cancel.run(())>"Cancel"</button>
            <button id="exp-clear" class="btn secondary" type="button"
                on:click=move |_| actions.clear.run(())>"Clear stored results"</button>
        </form>
    }
}

/// The finished experiment's tables (Table 2 as in the paper, the run's fidelity to the paper,
/// the mean results per method) and their downloads.
#[component]
fn ResultTables(outcome: Signal<Option<Outcome>>, status: RwSignal<String>) -> impl IntoView {
    move || {
        outcome.get().map(|o| {
            let scenario = scenario_words(&o.config);
            view! {
                <Table2 outcome=o.clone() scenario=scenario.clone()/>
                {crate::pages::experiments::paper_comparison::run_fidelity_view(&o.config, &o.summary)}
                <MethodTable outcome=o.clone() scenario/>
                <Downloads outcome=o status/>
            }
        })
    }
}

/// Mean weekly cost per test week and method, as the paper's Table 2.
#[component]
fn Table2(outcome: Outcome, scenario: String) -> impl IntoView {
    let (columns, rows) = table2(&outcome.summary);
    let head = columns
        .iter()
        .map(|c| view! { <th scope="col">{c.clone()}</th> })
        .collect_view();
    let body = rows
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
    }
}

/// The mean weekly results per cluster and method.
#[component]
fn MethodTable(outcome: Outcome, scenario: String) -> impl IntoView {
    let valued = outcome.config.end_of_week == EndOfWeek::Valued;
    let rows = outcome
        .summary
        .methods
        .iter()
        .map(|m| {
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
        })
        .collect_view();
    let method_head = method_headers(valued)
        .into_iter()
        .map(|h| view! { <th scope="col">{h}</th> })
        .collect_view();
    let caption = format!(
        "{}: mean weekly results, {scenario} ({}, {} with {})",
        outcome.config.name,
        count(outcome.records.len(), "record", "records"),
        format_seconds(outcome.seconds),
        count(outcome.workers, "worker", "workers")
    );
    view! {
        <div class="table-scroll" role="region" tabindex="0" aria-labelledby="exp-results-caption">
        <table class="results" id="exp-results" aria-describedby="exp-results-note">
            <caption id="exp-results-caption">{caption}</caption>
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
    }
}

/// records.csv, table2.csv and experiment.json of the finished experiment.
#[component]
fn Downloads(outcome: Outcome, status: RwSignal<String>) -> impl IntoView {
    let records = outcome.records.clone();
    let table2_rows = outcome.summary.table2.clone();
    let report = move |result: Result<(), AppError>| {
        if let Err(e) = result {
            status.set(e.to_string());
        }
    };
    view! {
        <p>
            <button id="exp-csv" class="btn" type="button"
                on:click=move |_| report(download_csv("records.csv", &records))>"Download records.csv"</button>
            <button id="exp-table2-csv" class="btn" type="button"
                on:click=move |_| report(download_csv("table2.csv", &table2_rows))>"Download table2.csv"</button>
            <button id="exp-json" class="btn" type="button" on:click=move |_| {
                let text = serde_json::to_string_pretty(&outcome).unwrap_or_default();
                report(files::download_text("experiment.json", "application/json", &text))
            }>"Download experiment.json"</button>
        </p>
    }
}

/// The validation loss per epoch of each trained network, when the experiment trained any.
#[component]
fn LossFigure(outcome: Signal<Option<Outcome>>) -> impl IntoView {
    view! {
        <Show when=move || outcome.get().is_some_and(|o| !o.summary.loss_curves.is_empty())>
        <div class="figure">
            <Figure
                panels=Signal::derive(move || outcome.get().and_then(|o| loss_figure(&o.summary)).map(|p| vec![p]))
                slots=vec![("exp-loss", format!("Validation loss per epoch of each trained network ({LOSS_UNIT})"))]
            />
        </div>
        </Show>
    }
}

/// The bar chart of each method's improvement over conventional control, with its PNG download.
#[component]
fn ImprovementChart(outcome: Signal<Option<Outcome>>) -> impl IntoView {
    let canvas = NodeRef::<html::Canvas>::new();
    Effect::new(move |_| {
        if let (Some(c), Some(o)) = (canvas.get(), outcome.get()) {
            let _ = draw_bars(c, &bars(&o.summary));
        }
    });
    view! {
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
                    on:click=move |_| { let _ = files::download_canvas("exp-chart", "improvement.png"); }>"PNG"</button>
            </figure>
        </Show>
    }
}
