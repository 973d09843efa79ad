//! The Train page: a training building and weeks, the price year, a model and its hyperparameters;
//! training runs in a Web Worker with the loss per epoch live (the paper's Figure 4); then the model
//! controls a chosen week (PSC-ML) beside the other methods, with a chosen end of the week. The form
//! is kept in the URL (`#page=train&cluster=50&…&prices=2021&end=free`). The state and its logic are
//! plain Rust in [`crate::pages::train::form`], [`crate::pages::train::state`] and
//! [`crate::pages::train::training`] (the worker's messages); the components only bind them to the
//! DOM and the worker.

pub mod form;
pub mod state;
pub mod training;

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::learning::{EpochReport, LOSS_UNIT};
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, EndOfWeek, Method, ModelKind};
use web_sys::Worker;

use crate::pages::train::form::{MLP_FIELDS, NumberField, SEED_FIELD, TREE_FIELDS, TrainForm};
use crate::pages::train::state::{STORE_KEY, Trained, apply_model, loss_panel};
use crate::pages::train::training::{Step, Training};
use crate::platform::files::{download_text, read_chosen_file};
use crate::platform::route::{location_hash, replace_hash};
use crate::platform::storage;
use crate::platform::workers;
use crate::session::AppState;
use crate::session::form::{FieldProblem, ignored_note};
use crate::session::runs::WeekRun;
use crate::session::settings::{building_label, evaluation_buildings, heating_weeks};
use crate::widgets::chart::{Figure, WeekChart};
use crate::widgets::controls::{end_of_week_hint, end_of_week_options, price_year_options};
use crate::widgets::results::ResultsTable;

/// A number field of the form ([`NumberField`]): text that the field refuses is kept in
/// `problems` (the field is highlighted and the form will not start) until it is corrected.
fn num(
    form: RwSignal<TrainForm>,
    problems: RwSignal<Vec<FieldProblem>>,
    f: &'static NumberField,
) -> impl IntoView {
    let id = f.id;
    let invalid = move || problems.with(|p| p.iter().any(|p| p.field == id));
    view! {
        <label for=id>{f.label}
            <input id=id type="text" inputmode="decimal" autocomplete="off"
                prop:value=move || form.with(|v| (f.get)(v))
                class:invalid=invalid
                aria-invalid=move || if invalid() { "true" } else { "false" }
                on:change=move |ev| {
                    let text = event_target_value(&ev);
                    let mut next = form.get_untracked();
                    let outcome = f.apply(&mut next, &text);
                    problems.update(|p| p.retain(|p| p.field != id));
                    match outcome {
                        Ok(()) => form.set(next),
                        Err(e) => problems.update(|p| p.push(FieldProblem { field: id, message: e.to_string() })),
                    }
                }/>
        </label>
    }
}

/// After the next frame (when the button that was just disabled has enabled the other), focuses
/// `to` if the focus is on `from` or has fallen back to the page; elsewhere it stays.
fn refocus_next_frame(from: &'static str, to: &'static str) {
    request_animation_frame(move || {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let lost = document
            .active_element()
            .is_none_or(|e| e.id() == from || e.tag_name() == "BODY");
        if lost {
            crate::platform::focus::focus_by_id(to);
        }
    });
}

/// The page: the form, the training's progress and loss curve, and the trained model applied to
/// a week.
#[component]
pub fn TrainPage() -> impl IntoView {
    let state = expect_context::<AppState>();
    let start = state.settings.get_untracked();
    // The form's settings come from the URL when it has them (a link reproduces a training).
    let (initial, ignored) = TrainForm::from_query(&location_hash(), &start);
    let form = RwSignal::new(initial);
    let running = RwSignal::new(false);
    let problems = RwSignal::new(Vec::<FieldProblem>::new());
    let status = RwSignal::new(ignored_note(&ignored).unwrap_or_default());
    let fraction = RwSignal::new(0.0f64);
    let live = RwSignal::new(Vec::<EpochReport>::new());
    let trained = RwSignal::new(storage::load_json::<Trained>(STORE_KEY));
    let worker = StoredValue::new_local(None::<Worker>);
    let applied = RwSignal::new(None::<Arc<WeekRun>>);
    // Why a model file was refused: shown as an error, apart from the status line.
    let load_error = RwSignal::new(None::<String>);

    let stop_worker = move || {
        if let Some(w) = worker.get_value() {
            w.terminate();
        }
        worker.set_value(None);
        if running.get_untracked() {
            running.set(false);
            // The Cancel button is disabled now: keep the focus on the form's Train button.
            refocus_next_frame("train-cancel", "train-start");
        }
    };
    on_cleanup(stop_worker);

    // Carries out what the training makes of the worker's message.
    let on_step = move |step: Step| match step {
        Step::Post(request) => {
            if let Some(w) = worker.get_value()
                && let Err(e) = workers::post(&w, &request)
            {
                status.set(e.to_string());
            }
        }
        Step::Progress {
            fraction: f,
            status: line,
            epoch,
        } => {
            if let Some(f) = f {
                fraction.set(f);
            }
            status.set(line);
            if let Some(e) = epoch {
                live.update(|l| l.push(e));
            }
        }
        Step::Done(t) => {
            // Full storage: the model is still here until the page closes.
            storage::store_json(STORE_KEY, &t);
            status.set(t.status());
            fraction.set(1.0);
            trained.set(Some(t));
            stop_worker();
        }
        Step::Failed(message) => {
            status.set(message);
            stop_worker();
        }
        Step::Wait => {}
    };
    let start_training = move || {
        let refused = problems.with_untracked(|p| p.first().cloned());
        let (settings, params) = (state.settings.get_untracked(), state.params.get_untracked());
        let job = match form.with_untracked(|f| f.job_unless(refused, &settings, params)) {
            Ok(j) => j,
            Err(problem) => {
                status.set(format!("Not started: {}", problem.message));
                crate::platform::focus::focus_by_id(problem.field);
                problems.update(|p| {
                    if !p.contains(&problem) {
                        p.push(problem)
                    }
                });
                return;
            }
        };
        stop_worker();
        write_hash(form);
        live.set(Vec::new());
        fraction.set(0.0);
        running.set(true);
        // The Train button is disabled now: the focus goes to Cancel, not to the page.
        refocus_next_frame("train-start", "train-cancel");
        status.set("Starting the worker …".into());
        let training = Training::new(job);
        match workers::spawn(move |r| on_step(training.respond(r))) {
            Ok(w) => worker.set_value(Some(w)),
            Err(e) => {
                status.set(e.to_string());
                running.set(false);
            }
        }
    };
    let actions = TrainActions {
        start: Callback::new(move |()| start_training()),
        cancel: Callback::new(move |()| {
            stop_worker();
            status.set("Training cancelled.".into());
        }),
        clear: Callback::new(move |()| {
            storage::forget(STORE_KEY);
            trained.set(None);
            applied.set(None);
            live.set(Vec::new());
            status.set("Cleared the stored model.".into());
        }),
        // A model saved earlier (its JSON): checked by loading it, then usable like a trained one.
        loaded: Callback::new(move |(name, text): (String, String)| {
            match Trained::loaded(name, text) {
                Ok((t, kind)) => {
                    load_error.set(None);
                    status.set(t.loaded_status(kind));
                    live.set(Vec::new());
                    applied.set(None);
                    trained.set(Some(t));
                }
                Err(e) => {
                    status.set(String::new());
                    load_error.set(Some(e.to_string()));
                }
            }
        }),
    };

    view! {
        <h2 id="page-title" tabindex="-1">"Train"</h2>
        <p>
            "Learn PSC-ML's model from the optimal schedules of some weeks of one building. The weeks "
            "are solved and the model trained in a Web Worker, so the page stays responsive."
        </p>
        <TrainFormCard form problems running=running.into() actions/>
        <progress id="train-progress" max="1" prop:value=move || fraction.get() aria-label="Training progress"></progress>
        <p id="train-status" role="status" aria-live="polite">{move || status.get()}</p>
        <p class="error" id="train-load-error" role="alert">{move || load_error.get()}</p>
        <LossCurve live=live.into() trained=trained.into()/>
        <Show when=move || trained.get().is_some()>
            <ApplySection form trained=trained.into() applied status/>
        </Show>
    }
}

/// The loss per epoch: live while a network trains, else the stored model's; no empty chart
/// before the first epoch.
#[component]
fn LossCurve(live: Signal<Vec<EpochReport>>, trained: Signal<Option<Trained>>) -> impl IntoView {
    let curve = Signal::derive(move || {
        let l = live.get();
        let epochs = if l.is_empty() {
            trained.get().map(|t| t.epochs).unwrap_or_default()
        } else {
            l
        };
        (!epochs.is_empty()).then(|| vec![loss_panel(&epochs)])
    });
    view! {
        <Show when=move || curve.get().is_some()>
            <div class="figure">
                <Figure panels=curve slots=vec![("loss-chart", format!("Training and validation loss per epoch ({LOSS_UNIT})"))]/>
            </div>
        </Show>
    }
}

/// The URL of the form, so that a link reproduces the training and the applied week's scenario.
fn write_hash(form: RwSignal<TrainForm>) {
    replace_hash(&format!(
        "#page=train&{}",
        form.with_untracked(TrainForm::to_query)
    ))
}

/// What the form's buttons and its file input do.
#[derive(Clone, Copy)]
struct TrainActions {
    start: Callback<()>,
    cancel: Callback<()>,
    clear: Callback<()>,
    /// A model file was chosen: its name and text.
    loaded: Callback<(String, String)>,
}

/// The training building and weeks, the price year, the model and its hyperparameters, with
/// train, cancel, clear and load.
#[component]
fn TrainFormCard(
    form: RwSignal<TrainForm>,
    problems: RwSignal<Vec<FieldProblem>>,
    running: Signal<bool>,
    actions: TrainActions,
) -> impl IntoView {
    let kind = Signal::derive(move || form.with(|f| f.kind));
    let price_year = Signal::derive(move || form.with(|f| f.price_year));
    // "neural network (PSC-ANN)": the model and the method it makes.
    let model_options = ModelKind::ALL
        .into_iter()
        .map(|k| {
            view! {
                <option value=k.name() prop:selected=move || kind.get() == k>
                    {format!("{} ({})", k.label(), Method::PscMl(k).label())}
                </option>
            }
        })
        .collect_view();
    let cluster_options = Cluster::ALL
        .into_iter()
        .map(|c| view! { <option value=c.to_string() prop:selected=move || form.with(|f| f.cluster == c)>{format!("{c} kWh/(m²·a)")}</option> })
        .collect_view();
    let submit = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        actions.start.run(());
    };
    let load_model = move |ev: leptos::ev::Event| {
        read_chosen_file(ev, move |name, text| {
            actions.loaded.run((name, text.unwrap_or_default()))
        });
    };
    view! {
        <form class="card" id="train-form" on:submit=submit>
            <div class="params">
                <label for="train-cluster">"Cluster"
                    <select id="train-cluster" on:change=move |ev| {
                        if let Ok(c) = event_target_value(&ev).parse::<Cluster>() { form.update(|f| f.cluster = c) }
                    }>{cluster_options}</select>
                </label>
                <label for="train-building">"Training building"
                    <select id="train-building" on:change=move |ev| {
                        if let Ok(b) = event_target_value(&ev).parse() { form.update(|f| f.building = b) }
                    }>{building_options(Signal::derive(move || form.with(|f| f.building)))}</select>
                </label>
                <label for="train-prices">"Price year"
                    <select id="train-prices" on:change=move |ev| {
                        if let Ok(y) = event_target_value(&ev).parse::<PriceYear>() { form.update(|f| f.price_year = y) }
                    }>{price_year_options(price_year)}</select>
                </label>
                <label for="train-weeks">"Training weeks (heating weeks, comma-separated)"
                    <input id="train-weeks" type="text" prop:value=move || form.with(|f| f.weeks.clone())
                        on:change=move |ev| form.update(|f| f.weeks = event_target_value(&ev))/>
                </label>
                <label for="train-model">"Model"
                    <select id="train-model" on:change=move |ev| {
                        if let Ok(k) = event_target_value(&ev).parse::<ModelKind>() { form.update(|f| f.kind = k) }
                    }>{model_options}</select>
                </label>
                <Show when=move || kind.get() == ModelKind::Mlp>
                    {MLP_FIELDS.iter().map(|f| num(form, problems, f)).collect_view()}
                </Show>
                <Show when=move || kind.get() != ModelKind::Mlp>
                    {TREE_FIELDS.iter().map(|f| num(form, problems, f)).collect_view()}
                </Show>
                {num(form, problems, &SEED_FIELD)}
            </div>
            <button id="train-start" class="btn" type="submit" prop:disabled=move || running.get()>"Train"</button>
            <button id="train-cancel" class="btn secondary" type="button"
                on:click=move |_| actions.cancel.run(()) prop:disabled=move || !running.get()>"Cancel"</button>
            <button id="train-clear" class="btn secondary" type="button" on:click=move |_| actions.clear.run(())>"Clear stored model"</button>
            <label for="train-load" class="load">"or load a model (JSON): "
                <input id="train-load" type="file" accept=".json,application/json" on:change=load_model/>
            </label>
        </form>
    }
}

/// The options of a building select: the training building and the evaluation buildings.
fn building_options(selected: Signal<usize>) -> impl IntoView {
    (0..=evaluation_buildings())
        .map(|b| view! { <option value=b.to_string() prop:selected=move || selected.get() == b>{building_label(b)}</option> })
        .collect_view()
}

/// The trained model, its download, and PSC-ML with it on a chosen building, week and end of the
/// week beside the other methods.
#[component]
fn ApplySection(
    form: RwSignal<TrainForm>,
    trained: Signal<Option<Trained>>,
    applied: RwSignal<Option<Arc<WeekRun>>>,
    status: RwSignal<String>,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    let end_of_week = Signal::derive(move || form.with(|f| f.end_of_week));
    let apply_week = RwSignal::new(state.settings.get_untracked().week);
    let apply_building = RwSignal::new(1usize);
    let apply_error = RwSignal::new(None::<String>);
    let apply = move |_| {
        let Some(t) = trained.get_untracked() else {
            return;
        };
        write_hash(form);
        let s = form.with_untracked(|f| {
            f.applied_settings(
                &state.settings.get_untracked(),
                apply_building.get_untracked(),
                apply_week.get_untracked(),
            )
        });
        match apply_model(&t, &s, state.params.get_untracked().as_ref()) {
            Ok(r) => {
                apply_error.set(None);
                applied.set(Some(Arc::new(r)));
            }
            Err(e) => apply_error.set(Some(e.to_string())),
        }
    };
    let week_options = heating_weeks()
        .iter()
        .map(|&w| view! { <option value=w.to_string() prop:selected=move || apply_week.get() == w>{format!("week {w}")}</option> })
        .collect_view();
    let download_model = move |_| {
        if let Some(t) = trained.get_untracked()
            && let Err(e) = download_text("model.json", "application/json", &t.model_json)
        {
            status.set(e.to_string());
        }
    };
    view! {
        <section class="card" aria-labelledby="apply-title">
            <h3 id="apply-title">"Apply the model to a week"</h3>
            <p id="trained-summary">{move || trained.get().map(|t| t.summary())}
                " "<button id="model-download" class="btn secondary" type="button" on:click=download_model>"Download the model (JSON)"</button>
            </p>
            <div class="controls">
                <label for="apply-building">"Building"</label>
                <select id="apply-building" on:change=move |ev| {
                    if let Ok(b) = event_target_value(&ev).parse() { apply_building.set(b) }
                }>{building_options(apply_building.into())}</select>
                <label for="apply-week">"Week"</label>
                <select id="apply-week" on:change=move |ev| {
                    if let Ok(w) = event_target_value(&ev).parse() { apply_week.set(w) }
                }>{week_options}</select>
                <span class="field"><label for="apply-end-of-week">"End of week"</label>
                <select id="apply-end-of-week" aria-describedby="apply-end-of-week-hint" on:change=move |ev| {
                    if let Ok(e) = event_target_value(&ev).parse::<EndOfWeek>() { form.update(|f| f.end_of_week = e) }
                }>{end_of_week_options(end_of_week)}</select></span>
                <button id="apply-run" type="button" on:click=apply>"Run PSC-ML on this week"</button>
                {end_of_week_hint("apply-end-of-week-hint", end_of_week)}
            </div>
            <p class="error" role="alert">{move || apply_error.get()}</p>
            <Show when=move || applied.get().is_some()>
                <ResultsTable run=applied.into()/>
                <div class="figure"><WeekChart run=applied.into()/></div>
            </Show>
        </section>
    }
}
