//! The Train page: a training building and weeks, the price year, a model and its hyperparameters;
//! training runs in a Web Worker with the loss per epoch live (the paper's Figure 4); then the model
//! controls a chosen week (PSC-ML) beside the other methods, with a chosen end of the week. The form
//! is kept in the URL (`#page=train&cluster=50&…&prices=2021&end=free`).

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::controller::PscMl;
use psc_core::learning::{
    BoostingConfig, EpochReport, ForestConfig, MlpConfig, ModelConfig, Regressor, TrainedModel,
};
use psc_core::scenario::PriceYear;
use psc_core::{BuildingParams, Cluster, EndOfWeek, Method, ModelKind, simulate};
use serde::{Deserialize, Serialize};
use web_sys::Worker;

use crate::AppState;
use crate::chart::{Figure, Panel, Series, WeekChart, method_color, shade};
use crate::controls::{end_of_week_hint, end_of_week_options, price_year_options};
use crate::data::{
    WeekRun, evaluation_buildings, heating_weeks, load_week, read_chosen_file, run_methods,
    run_title,
};
use crate::protocol::{Request, Response, TrainJob};
use crate::results::ResultsTable;
use crate::route::{
    compact_list, end_of_week_in, hash_value, location_hash, price_year_in, replace_hash,
    scenario_query,
};
use crate::settings::{Settings, building_label};
use crate::workers;

/// Local-storage key of the last trained (or loaded) model.
pub const STORE_KEY: &str = "psc-ml-lab.train";

/// The last trained model and its curve (what survives a reload).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trained {
    pub title: String,
    pub model_json: String,
    pub validation_mse: f64,
    pub best_epoch: Option<usize>,
    pub rows: usize,
    pub epochs: Vec<EpochReport>,
}

/// Parses a list of weeks such as `1, 2, 40`; every one must be a heating week.
pub fn parse_weeks(text: &str) -> Result<Vec<u32>, String> {
    let mut weeks = Vec::new();
    for part in text.split([',', ' ', ';']).filter(|p| !p.trim().is_empty()) {
        let w: u32 = part
            .trim()
            .parse()
            .map_err(|_| format!("`{}` is not a week number", part.trim()))?;
        if !heating_weeks().contains(&w) {
            return Err(format!("week {w} is not a heating week (1–12, 39–52)"));
        }
        if !weeks.contains(&w) {
            weeks.push(w);
        }
    }
    if weeks.is_empty() {
        return Err("give at least one training week".into());
    }
    Ok(weeks)
}

/// The loss curves as a chart panel (epochs on the x axis). Only the networks train by epochs, so
/// both curves are PSC-ANN's colour: validation in the colour itself, training in a darker shade.
pub fn loss_panel(epochs: &[EpochReport]) -> Panel {
    let color = method_color(Method::PSC_ANN);
    let series = |name: &str, color, f: fn(&EpochReport) -> f64| Series {
        name: name.into(),
        color,
        values: epochs.iter().map(f).collect(),
        steps: false,
    };
    Panel {
        id: "loss-chart",
        title: "Loss per epoch (MSE, standardised modulation)".into(),
        unit: "MSE",
        series: vec![
            series("training", shade(color, 1, 2), |e| e.train_loss),
            series("validation", color, |e| e.validation_loss),
        ],
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: 1.0,
        x_label: "epoch",
    }
}

/// Runs every method and the trained model (PSC-ML) on one week, with the settings' price year and
/// end of the week.
pub fn apply_model(
    trained: &Trained,
    settings: &Settings,
    custom: Option<&BuildingParams>,
) -> Result<WeekRun, String> {
    let model = TrainedModel::from_json(&trained.model_json).map_err(|e| e.to_string())?;
    let week = load_week(settings)?;
    let params = settings.building_params(custom);
    let mut run = run_methods(run_title(settings, None), week, params);
    let mut controller = PscMl::new(&model);
    match simulate(&run.week, &run.params, &mut controller) {
        Ok(t) => run.trajectories.push(t),
        Err(e) => run
            .failures
            .push((Method::PscMl(model.kind()), e.to_string())),
    }
    Ok(run)
}

fn num<T: std::str::FromStr + std::fmt::Display + Copy + Send + Sync + 'static>(
    id: &'static str,
    label: &'static str,
    value: RwSignal<T>,
) -> impl IntoView {
    view! {
        <label for=id>{label}
            <input id=id type="number" step="any" prop:value=move || value.get().to_string()
                on:change=move |ev| {
                    if let Ok(v) = event_target_value(&ev).trim().parse() {
                        value.set(v);
                    }
                }/>
        </label>
    }
}

/// The page.
#[component]
pub fn TrainPage() -> impl IntoView {
    let state = expect_context::<AppState>();
    let start = state.settings.get_untracked();
    // The form's settings come from the URL when it has them (a link reproduces a training).
    let hash = location_hash();
    let from_url = |key: &str| hash_value(&hash, key);
    fn or<T: std::str::FromStr>(v: Option<String>, default: T) -> T {
        v.and_then(|v| v.parse().ok()).unwrap_or(default)
    }
    let cluster = RwSignal::new(
        from_url("cluster")
            .and_then(|v| v.parse().ok())
            .and_then(|v| Cluster::from_kwh_per_m2a(v).ok())
            .unwrap_or(start.cluster),
    );
    let building = RwSignal::new(or(from_url("building"), 0usize).min(evaluation_buildings()));
    let weeks = RwSignal::new(from_url("weeks").unwrap_or_else(|| "1, 3, 5, 7, 9".to_string()));
    let kind = RwSignal::new(or(from_url("model"), ModelKind::Mlp));
    let d = MlpConfig::default();
    let (layers, neurons, batch, lr, epochs) = (
        RwSignal::new(or(from_url("layers"), d.hidden_layers)),
        RwSignal::new(or(from_url("neurons"), d.neurons)),
        RwSignal::new(or(from_url("batch"), d.batch_size)),
        RwSignal::new(or(from_url("lr"), d.learning_rate)),
        RwSignal::new(or(from_url("epochs"), d.epochs)),
    );
    let trees = RwSignal::new(or(from_url("trees"), 50usize));
    let depth = RwSignal::new(or(from_url("depth"), 6u16));
    let seed = RwSignal::new(or(from_url("seed"), 1u64));
    // The scenario's price year (training and applying) and the end of the applied week.
    let price_year = RwSignal::new(price_year_in(&hash).unwrap_or(start.price_year));
    let end_of_week = RwSignal::new(end_of_week_in(&hash).unwrap_or(start.end_of_week));

    let running = RwSignal::new(false);
    let status = RwSignal::new(String::new());
    let fraction = RwSignal::new(0.0f64);
    let live = RwSignal::new(Vec::<EpochReport>::new());
    let stored: Option<Trained> =
        workers::load(STORE_KEY).and_then(|t| serde_json::from_str(&t).ok());
    let trained = RwSignal::new(stored);
    let worker = StoredValue::new_local(None::<Worker>);
    let apply_week = RwSignal::new(start.week);
    let apply_building = RwSignal::new(1usize);
    let applied = RwSignal::new(None::<Arc<WeekRun>>);
    let apply_error = RwSignal::new(None::<String>);

    let stop_worker = move || {
        if let Some(w) = worker.get_value() {
            w.terminate();
        }
        worker.set_value(None);
        running.set(false);
    };
    on_cleanup(stop_worker);

    let model_config = move || match kind.get_untracked() {
        ModelKind::Forest => ModelConfig::Forest(ForestConfig {
            trees: trees.get_untracked(),
            max_depth: depth.get_untracked(),
            ..ForestConfig::default()
        }),
        ModelKind::Boosting => ModelConfig::Boosting(BoostingConfig {
            trees: trees.get_untracked(),
            max_depth: depth.get_untracked(),
            ..BoostingConfig::default()
        }),
        ModelKind::Mlp => ModelConfig::Mlp(MlpConfig {
            hidden_layers: layers.get_untracked(),
            neurons: neurons.get_untracked(),
            batch_size: batch.get_untracked(),
            learning_rate: lr.get_untracked(),
            epochs: epochs.get_untracked(),
            ..MlpConfig::default()
        }),
    };
    // The URL of the form, so that a link reproduces the training and the applied week's scenario.
    let write_hash = move || {
        replace_hash(&format!(
            "#page=train&cluster={}&building={}&weeks={}&model={}&layers={}&neurons={}&batch={}&lr={}&epochs={}&trees={}&depth={}&seed={}&{}",
            cluster.get_untracked(),
            building.get_untracked(),
            compact_list(&weeks.get_untracked()),
            kind.get_untracked(),
            layers.get_untracked(),
            neurons.get_untracked(),
            batch.get_untracked(),
            lr.get_untracked(),
            epochs.get_untracked(),
            trees.get_untracked(),
            depth.get_untracked(),
            seed.get_untracked(),
            scenario_query(price_year.get_untracked(), end_of_week.get_untracked())
        ));
    };
    let start_training = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        let week_list = match parse_weeks(&weeks.get_untracked()) {
            Ok(w) => w,
            Err(e) => {
                status.set(e);
                return;
            }
        };
        stop_worker();
        write_hash();
        let scenario = Settings {
            price_year: price_year.get_untracked(),
            ..state.settings.get_untracked()
        }
        .scenario_config();
        let job = TrainJob {
            cluster: cluster.get_untracked(),
            building: building.get_untracked(),
            weeks: week_list.clone(),
            scenario,
            params: state.params.get_untracked(),
            model: model_config(),
            seed: seed.get_untracked(),
        };
        let title = format!(
            "{} on {}, cluster {}, weeks {:?}, {} prices",
            kind.get_untracked().label(),
            building_label(job.building),
            job.cluster,
            week_list,
            job.scenario.price_year
        );
        live.set(Vec::new());
        fraction.set(0.0);
        running.set(true);
        status.set("Starting the worker …".into());
        let request = Request::Train(Box::new(job));
        let total_epochs = match &request {
            Request::Train(j) => match &j.model {
                ModelConfig::Mlp(m) => m.epochs,
                _ => 0,
            },
            _ => 0,
        };
        let spawned = workers::spawn(move |r| match r {
            Response::Ready => {
                if let Some(w) = worker.get_value()
                    && let Err(e) = workers::post(&w, &request)
                {
                    status.set(e);
                }
            }
            Response::Progress {
                fraction: f,
                message,
            } => {
                fraction.set(f * 0.5);
                status.set(format!("{}: {message}", title));
            }
            Response::Epoch(e) => {
                if total_epochs > 0 {
                    fraction.set(0.5 + 0.5 * e.epoch as f64 / total_epochs as f64);
                }
                status.set(format!(
                    "epoch {} of {}: training loss {:.4}, validation loss {:.4}",
                    e.epoch, e.epochs, e.train_loss, e.validation_loss
                ));
                live.update(|l| l.push(e));
            }
            Response::Trained {
                model_json,
                validation_mse,
                best_epoch,
                rows,
                epochs,
            } => {
                let t = Trained {
                    title: title.clone(),
                    model_json,
                    validation_mse,
                    best_epoch,
                    rows,
                    epochs,
                };
                // Full storage: the model is still here until the page closes.
                let _ = serde_json::to_string(&t).map(|text| workers::store(STORE_KEY, &text));
                status.set(format!(
                    "Trained {} on {rows} rows: validation MSE {validation_mse:.4}{}.",
                    t.title,
                    best_epoch
                        .map(|b| format!(", best epoch {b}"))
                        .unwrap_or_default()
                ));
                fraction.set(1.0);
                trained.set(Some(t));
                stop_worker();
            }
            Response::Failed { message } => {
                status.set(format!("Training failed: {message}"));
                stop_worker();
            }
            Response::TaskDone { .. } => {}
        });
        match spawned {
            Ok(w) => worker.set_value(Some(w)),
            Err(e) => {
                status.set(e);
                running.set(false);
            }
        }
    };
    let cancel = move |_| {
        stop_worker();
        status.set("Training cancelled.".into());
    };
    // A model saved earlier (its JSON): checked by loading it, then usable like a trained one.
    let load_model = move |ev: leptos::ev::Event| {
        read_chosen_file(ev, move |name, text| {
            let text = text.unwrap_or_default();
            match TrainedModel::from_json(&text) {
                Ok(model) => {
                    status.set(format!(
                        "Loaded the {} model from {name}.",
                        model.kind().label()
                    ));
                    live.set(Vec::new());
                    applied.set(None);
                    trained.set(Some(Trained {
                        title: name,
                        model_json: text,
                        validation_mse: f64::NAN,
                        best_epoch: None,
                        rows: 0,
                        epochs: Vec::new(),
                    }));
                }
                Err(e) => status.set(format!("{name} is no model of this app: {e}")),
            }
        });
    };
    let clear = move |_| {
        workers::forget(STORE_KEY);
        trained.set(None);
        applied.set(None);
        live.set(Vec::new());
        status.set("Cleared the stored model.".into());
    };
    let apply = move |_| {
        let Some(t) = trained.get_untracked() else {
            return;
        };
        write_hash();
        let s = Settings {
            cluster: cluster.get_untracked(),
            building: apply_building.get_untracked(),
            week: apply_week.get_untracked(),
            price_year: price_year.get_untracked(),
            end_of_week: end_of_week.get_untracked(),
            ..state.settings.get_untracked()
        };
        match apply_model(&t, &s, state.params.get_untracked().as_ref()) {
            Ok(r) => {
                apply_error.set(None);
                applied.set(Some(Arc::new(r)));
            }
            Err(e) => apply_error.set(Some(e)),
        }
    };

    let curve = Signal::derive(move || {
        let l = live.get();
        let epochs = if l.is_empty() {
            trained.get().map(|t| t.epochs).unwrap_or_default()
        } else {
            l
        };
        (!epochs.is_empty()).then(|| vec![loss_panel(&epochs)])
    });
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
        .map(|c| view! { <option value=c.to_string() prop:selected=move || cluster.get() == c>{format!("{c} kWh/(m²·a)")}</option> })
        .collect_view();
    let building_options = move |sel: RwSignal<usize>| {
        (0..=evaluation_buildings())
            .map(|b| view! { <option value=b.to_string() prop:selected=move || sel.get() == b>{building_label(b)}</option> })
            .collect_view()
    };
    let week_options = move || {
        heating_weeks()
        .iter()
        .map(|&w| view! { <option value=w.to_string() prop:selected=move || apply_week.get() == w>{format!("week {w}")}</option> })
        .collect_view()
    };
    let download_model = move |_| {
        if let Some(t) = trained.get_untracked()
            && let Err(e) = workers::download_text("model.json", "application/json", &t.model_json)
        {
            status.set(e);
        }
    };

    view! {
        <h2 id="page-title" tabindex="-1">"Train"</h2>
        <p>
            "Learn PSC-ML's model from the optimal schedules of some weeks of one building. The weeks "
            "are solved and the model trained in a Web Worker, so the page stays responsive."
        </p>
        <form class="card" id="train-form" on:submit=start_training>
            <div class="params">
                <label for="train-cluster">"Cluster"
                    <select id="train-cluster" on:change=move |ev| {
                        if let Some(c) = event_target_value(&ev).parse().ok().and_then(|v| Cluster::from_kwh_per_m2a(v).ok()) { cluster.set(c) }
                    }>{cluster_options}</select>
                </label>
                <label for="train-building">"Training building"
                    <select id="train-building" on:change=move |ev| {
                        if let Ok(b) = event_target_value(&ev).parse() { building.set(b) }
                    }>{building_options(building)}</select>
                </label>
                <label for="train-prices">"Price year"
                    <select id="train-prices" on:change=move |ev| {
                        if let Ok(y) = event_target_value(&ev).parse::<PriceYear>() { price_year.set(y) }
                    }>{price_year_options(price_year.into())}</select>
                </label>
                <label for="train-weeks">"Training weeks (heating weeks, comma-separated)"
                    <input id="train-weeks" type="text" prop:value=move || weeks.get()
                        on:change=move |ev| weeks.set(event_target_value(&ev))/>
                </label>
                <label for="train-model">"Model"
                    <select id="train-model" on:change=move |ev| {
                        if let Ok(k) = event_target_value(&ev).parse::<ModelKind>() { kind.set(k) }
                    }>{model_options}</select>
                </label>
                <Show when=move || kind.get() == ModelKind::Mlp>
                    {num("train-layers", "Hidden layers", layers)}
                    {num("train-neurons", "Neurons per layer", neurons)}
                    {num("train-batch", "Batch size", batch)}
                    {num("train-lr", "Learning rate", lr)}
                    {num("train-epochs", "Epochs", epochs)}
                </Show>
                <Show when=move || kind.get() != ModelKind::Mlp>
                    {num("train-trees", "Trees", trees)}
                    {num("train-depth", "Max. depth", depth)}
                </Show>
                {num("train-seed", "Seed", seed)}
            </div>
            <button id="train-start" class="btn" type="submit" prop:disabled=move || running.get()>"Train"</button>
            <button id="train-cancel" class="btn secondary" type="button" on:click=cancel prop:disabled=move || !running.get()>"Cancel"</button>
            <button id="train-clear" class="btn secondary" type="button" on:click=clear>"Clear stored model"</button>
            <label for="train-load" class="load">"or load a model (JSON): "
                <input id="train-load" type="file" accept=".json,application/json" on:change=load_model/>
            </label>
        </form>
        <progress id="train-progress" max="1" prop:value=move || fraction.get() aria-label="Training progress"></progress>
        <p id="train-status" role="status" aria-live="polite">{move || status.get()}</p>
        <div class="figure">
            <Figure panels=curve slots=vec![("loss-chart", "Training and validation loss per epoch".to_string())]/>
        </div>
        <Show when=move || trained.get().is_some()>
            <section class="card" aria-labelledby="apply-title">
                <h3 id="apply-title">"Apply the model to a week"</h3>
                <p id="trained-summary">{move || trained.get().map(|t| if t.rows == 0 {
                    format!("Model: loaded from {}.", t.title)
                } else {
                    format!("Model: {} ({} rows, validation MSE {:.4}).", t.title, t.rows, t.validation_mse)
                })}
                    " "<button id="model-download" class="btn secondary" type="button" on:click=download_model>"Download the model (JSON)"</button>
                </p>
                <div class="controls">
                    <label for="apply-building">"Building"</label>
                    <select id="apply-building" on:change=move |ev| {
                        if let Ok(b) = event_target_value(&ev).parse() { apply_building.set(b) }
                    }>{building_options(apply_building)}</select>
                    <label for="apply-week">"Week"</label>
                    <select id="apply-week" on:change=move |ev| {
                        if let Ok(w) = event_target_value(&ev).parse() { apply_week.set(w) }
                    }>{week_options()}</select>
                    <span class="field"><label for="apply-end-of-week">"End of week"</label>
                    <select id="apply-end-of-week" aria-describedby="apply-end-of-week-hint" on:change=move |ev| {
                        if let Ok(e) = event_target_value(&ev).parse::<EndOfWeek>() { end_of_week.set(e) }
                    }>{end_of_week_options(end_of_week.into())}</select></span>
                    <button id="apply-run" type="button" on:click=apply>"Run PSC-ML on this week"</button>
                    {end_of_week_hint("apply-end-of-week-hint", end_of_week.into())}
                </div>
                <p class="error" role="alert">{move || apply_error.get()}</p>
                <Show when=move || applied.get().is_some()>
                    <ResultsTable run=applied.into()/>
                    <div class="figure"><WeekChart run=applied.into()/></div>
                </Show>
            </section>
        </Show>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn week_lists() {
        assert_eq!(parse_weeks("1, 2 40;2").unwrap(), vec![1, 2, 40]);
        assert!(
            parse_weeks("20")
                .unwrap_err()
                .contains("not a heating week")
        );
        assert!(parse_weeks("x").is_err());
        assert!(parse_weeks(" ").is_err());
    }

    #[test]
    fn loss_panel_has_both_curves() {
        let e = |k| EpochReport {
            epoch: k,
            epochs: 2,
            train_loss: 1.0 / k as f64,
            validation_loss: 2.0,
        };
        let p = loss_panel(&[e(1), e(2)]);
        assert_eq!(p.series.len(), 2);
        assert_eq!(p.series[0].values, vec![1.0, 0.5]);
        // A network's curves: PSC-ANN's colour, training in a darker shade.
        assert_eq!(p.series[1].color, method_color(Method::PSC_ANN));
        assert_ne!(p.series[0].color, p.series[1].color);
    }
}
