//! The PSC-ANN models the app ships, one per cluster, so that the week explorer shows the paper's
//! method on the first visit. Made by `cargo xtask data --models` (seeded, reproducible byte for
//! byte): the paper's MLP trained on optimal control's schedules of 20 heating weeks of the
//! cluster's training building 0, drawn as the `figure1` preset draws them for the explorer's first
//! week, which is therefore not among them. `models/manifest.json` says what each was trained on.
//!
//! Fetched, not compiled in: the three files (0.38 MB, 0.15 MB gzip'd) were a seventh of the
//! page's wasm, delayed its first paint for everyone and a visit needs one of them. trunk copies
//! `app/models/` to `dist/models/` (index.html), the service worker precaches them with the rest
//! of the build, and the week explorer fetches a cluster's model when it first runs a week of that
//! cluster ([`run_shipped_model`]): the other methods are shown meanwhile, and the week runs again
//! when it arrives ([`track_arrivals`]). The manifest (2 kB) stays embedded: the note under the
//! table and its Train links need it at once.

use std::sync::OnceLock;

use leptos::prelude::{ArcTrigger, Track};
use psc_core::controller::PscMl;
use psc_core::learning::{Regressor, TrainedModel};
use psc_core::{BuildingParams, Cluster, Method, Trajectory, Week, simulate_explained};
use serde::Deserialize;

use crate::error::AppError;

const MANIFEST: &str = include_str!("../../models/manifest.json");

/// Where the model files are, relative to the page (so the build works under any base path).
pub const MODELS_DIR: &str = "models";

/// What one shipped model was trained on (an entry of `manifest.json`).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct ShippedModel {
    pub cluster: Cluster,
    pub method: Method,
    pub file: String,
    pub training_building: usize,
    pub training_weeks: Vec<u32>,
    /// The week the model was drawn for and not trained on (the week explorer's first week).
    pub held_out_week: u32,
    pub seed: u64,
    pub rows: usize,
    pub validation_mse: f64,
}

/// `manifest.json`: how the models were made, and one entry per cluster.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Manifest {
    pub source: String,
    pub protocol: String,
    pub models: Vec<ShippedModel>,
}

/// The embedded manifest, parsed once.
pub fn manifest() -> Result<&'static Manifest, &'static AppError> {
    static PARSED: OnceLock<Result<Manifest, AppError>> = OnceLock::new();
    PARSED
        .get_or_init(|| {
            serde_json::from_str(MANIFEST)
                .map_err(|e| AppError::ModelFile(format!("the app's models/manifest.json: {e}")))
        })
        .as_ref()
}

/// The manifest entry of a cluster's model.
pub fn shipped(cluster: Cluster) -> Option<&'static ShippedModel> {
    manifest()
        .ok()?
        .models
        .iter()
        .find(|m| m.cluster == cluster)
}

/// A cluster's model file, fetched and parsed (its shapes checked), or why it is not there.
type Loaded = Result<TrainedModel, AppError>;

/// The models that have arrived, set once per cluster and page.
static MODELS: [OnceLock<Loaded>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];

fn slot(cluster: Cluster) -> &'static OnceLock<Loaded> {
    match cluster {
        Cluster::C25 => &MODELS[0],
        Cluster::C50 => &MODELS[1],
        Cluster::C80 => &MODELS[2],
    }
}

thread_local! {
    /// Notified when a model has arrived (or failed to): the week explorer tracks it to run again.
    static ARRIVALS: ArcTrigger = ArcTrigger::new();
}

/// Makes the reactive effect that calls this run again when a shipped model arrives.
pub fn track_arrivals() {
    ARRIVALS.with(|a| a.track());
}

/// Where a cluster's model file is, relative to the page (from the manifest's `file`).
pub fn model_url(cluster: Cluster) -> Result<String, AppError> {
    let entry = shipped(cluster).ok_or_else(|| {
        let why = manifest()
            .err()
            .map_or_else(|| "no entry for it".to_string(), ToString::to_string);
        AppError::ModelFile(format!(
            "the app's manifest has no model of cluster {cluster}: {why}"
        ))
    })?;
    Ok(format!("{MODELS_DIR}/{}", entry.file))
}

/// Stores what the fetch of a cluster's model gave (the first result stays) and returns it.
fn arrive(cluster: Cluster, text: Result<String, AppError>) -> &'static Loaded {
    slot(cluster).get_or_init(|| {
        text.and_then(|text| {
            TrainedModel::from_json(&text).map_err(|e| {
                AppError::ModelFile(format!("the shipped model of cluster {cluster}: {e}"))
            })
        })
    })
}

/// Why a model file could not be fetched, as the results table shows it under "PSC-ANN could not
/// run: …".
fn fetch_failure(url: &str, why: &str) -> AppError {
    AppError::Fetch {
        url: url.to_string(),
        why: why.to_string(),
    }
}

/// A cluster's shipped model if it has arrived (`Some(Err(..))` if it could not be fetched or
/// read); `None` while it is being fetched, which the first call starts.
pub fn shipped_model(cluster: Cluster) -> Option<Result<&'static TrainedModel, AppError>> {
    if slot(cluster).get().is_none() {
        // In the browser the fetch starts (its promise is kept); natively the file is read.
        let _request = source::request(cluster);
    }
    let loaded = slot(cluster).get()?;
    Some(loaded.as_ref().map_err(Clone::clone))
}

/// A cluster's shipped model, fetched first if need be (what [`shipped_model`] gives once it has
/// arrived).
pub async fn fetched(cluster: Cluster) -> Result<&'static TrainedModel, AppError> {
    source::fetched(cluster)
        .await
        .as_ref()
        .map_err(Clone::clone)
}

/// In the browser: `fetch` beside the page, once per cluster, whoever asks first.
#[cfg(target_arch = "wasm32")]
mod source {
    use std::cell::RefCell;

    use js_sys::Promise;
    use leptos::prelude::Notify;
    use psc_core::Cluster;
    use wasm_bindgen::{JsCast, JsValue};
    use wasm_bindgen_futures::{JsFuture, future_to_promise, spawn_local};

    use super::{ARRIVALS, Loaded, arrive, fetch_failure, model_url, slot};
    use crate::error::AppError;

    thread_local! {
        /// The fetch of each cluster's file, started once; resolves to its text.
        static REQUESTS: RefCell<[Option<Promise>; 3]> = const { RefCell::new([None, None, None]) };
    }

    /// Starts the fetch of the cluster's file unless it is under way; when it arrives the model
    /// is stored and [`super::track_arrivals`]' effects run again.
    pub fn request(cluster: Cluster) -> Promise {
        let index = match cluster {
            Cluster::C25 => 0,
            Cluster::C50 => 1,
            Cluster::C80 => 2,
        };
        REQUESTS.with_borrow_mut(|requests| {
            requests[index]
                .get_or_insert_with(|| {
                    // A failure is stored as it is (typed); the promise only says that it failed.
                    let promise = future_to_promise(async move {
                        match fetch_text(cluster).await {
                            Ok(text) => Ok(JsValue::from(text)),
                            Err(e) => {
                                arrive(cluster, Err(e));
                                Err(JsValue::NULL)
                            }
                        }
                    });
                    let waiting = promise.clone();
                    spawn_local(async move {
                        settle(cluster, waiting).await;
                        ARRIVALS.with(|a| a.notify());
                    });
                    promise
                })
                .clone()
        })
    }

    pub async fn fetched(cluster: Cluster) -> &'static Loaded {
        match slot(cluster).get() {
            Some(loaded) => loaded,
            None => settle(cluster, request(cluster)).await,
        }
    }

    async fn settle(cluster: Cluster, request: Promise) -> &'static Loaded {
        // A failed fetch has stored its error already: the first result stays.
        let text = JsFuture::from(request)
            .await
            .map(|text| text.as_string().unwrap_or_default())
            .map_err(|_| AppError::Browser("the model's fetch failed".into()));
        arrive(cluster, text)
    }

    async fn fetch_text(cluster: Cluster) -> Result<String, AppError> {
        let url = model_url(cluster)?;
        let failed = |why: JsValue| fetch_failure(&url, &js_message(&why));
        let window = web_sys::window().ok_or_else(|| fetch_failure(&url, "no window"))?;
        let response: web_sys::Response = JsFuture::from(window.fetch_with_str(&url))
            .await
            .map_err(failed)?
            .dyn_into()
            .map_err(failed)?;
        if !response.ok() {
            let status = format!("HTTP {} {}", response.status(), response.status_text());
            return Err(fetch_failure(&url, status.trim_end()));
        }
        let text = JsFuture::from(response.text().map_err(failed)?)
            .await
            .map_err(failed)?;
        text.as_string()
            .ok_or_else(|| fetch_failure(&url, "the response is not text"))
    }

    /// A JavaScript exception's message (`TypeError: Failed to fetch` offline), else its text.
    fn js_message(value: &JsValue) -> String {
        match value.dyn_ref::<js_sys::Error>() {
            Some(e) => String::from(e.message()),
            None => value.as_string().unwrap_or_else(|| format!("{value:?}")),
        }
    }
}

/// Natively (the unit tests): read from `app/models/` at once.
#[cfg(not(target_arch = "wasm32"))]
mod source {
    use psc_core::Cluster;

    use super::{Loaded, arrive, fetch_failure, model_url, slot};

    pub fn request(cluster: Cluster) -> &'static Loaded {
        let text = model_url(cluster).and_then(|url| {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&url);
            std::fs::read_to_string(&path).map_err(|e| fetch_failure(&url, &e.to_string()))
        });
        arrive(cluster, text)
    }

    pub async fn fetched(cluster: Cluster) -> &'static Loaded {
        match slot(cluster).get() {
            Some(loaded) => loaded,
            None => request(cluster),
        }
    }
}

/// Runs the shipped model of `cluster` (PSC-ML) on a week, or says why it could not run; `Ok(None)`
/// while the model is being fetched (the week runs again when it arrives, [`track_arrivals`]).
pub fn run_shipped_model(
    week: &Week,
    params: &BuildingParams,
    cluster: Cluster,
) -> Result<Option<Trajectory>, (Method, String)> {
    shipped_model(cluster)
        .map(|model| run_model(week, params, model))
        .transpose()
}

fn run_model(
    week: &Week,
    params: &BuildingParams,
    model: Result<&TrainedModel, AppError>,
) -> Result<Trajectory, (Method, String)> {
    let model = model.map_err(|e| (Method::PSC_ANN, e.to_string()))?;
    let mut controller = PscMl::new(model);
    // Explained, like the other methods of the week explorer (its readout shows why).
    simulate_explained(week, params, &mut controller)
        .map_err(|e| (model_method(model), e.to_string()))
}

fn model_method(model: &TrainedModel) -> Method {
    Method::PscMl(model.kind())
}

/// The shipped model as one week used it: its cluster, the week, and whether the week was shown
/// with the scenario the model was trained on (2021 prices, average weather, no imported prices).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShippedUse {
    pub cluster: Cluster,
    pub week: u32,
    pub trained_scenario: bool,
}

impl ShippedUse {
    /// Where the PSC-ANN row comes from, in words: the cluster's shipped model, what it was trained
    /// on and whether the week is among its training weeks (of building 0, not of the evaluated
    /// building, but with the same prices and weather).
    pub fn describe(&self) -> String {
        let (cluster, week) = (self.cluster, self.week);
        let Some(m) = shipped(cluster) else {
            return format!("No shipped PSC-ANN model for cluster {cluster}.");
        };
        let weeks: Vec<String> = m.training_weeks.iter().map(u32::to_string).collect();
        let seen = if !self.trained_scenario {
            "this week's prices or weather differ from those it was trained on (2021 prices, \
             average weather)"
                .to_string()
        } else if m.training_weeks.contains(&week) {
            format!(
                "week {week} is one of them, so PSC-ANN has seen this week's prices and weather \
                 (train a model without it on the Train page)"
            )
        } else {
            format!("week {week} is not among them")
        };
        format!(
            "PSC-ANN runs the app's model of the {cluster} kWh/(m²·a) cluster, trained as in the \
             paper on optimal control's schedules of building {} in weeks {} ({} rows, seed {}); \
             {seen}.",
            m.training_building,
            weeks.join(", "),
            m.rows,
            m.seed,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;

    #[test]
    fn every_cluster_has_a_model_that_runs() {
        let m = manifest().expect("manifest.json parses");
        assert_eq!(m.models.len(), Cluster::ALL.len());
        for cluster in Cluster::ALL {
            let entry = shipped(cluster).expect("an entry per cluster");
            assert_eq!(entry.method, Method::PSC_ANN);
            assert_eq!(entry.file, format!("psc-ann-c{cluster}.json"));
            assert_eq!(entry.training_weeks.len(), 20);
            assert_eq!(
                model_url(cluster).unwrap(),
                format!("models/psc-ann-c{cluster}.json")
            );
            let model = shipped_model(cluster)
                .expect("natively the file is read at once")
                .expect("the model parses");
            assert_eq!(model_method(model), Method::PSC_ANN);
        }
    }

    #[test]
    fn the_first_week_shows_psc_ann_on_a_week_it_was_not_trained_on() {
        let s = Settings::default();
        let entry = shipped(s.cluster).unwrap();
        assert_eq!(entry.held_out_week, s.week);
        assert!(!entry.training_weeks.contains(&s.week));
        let run = run_week(&s, None).unwrap();
        let methods: Vec<Method> = run.trajectories.iter().map(|t| t.method).collect();
        let mut expected = Method::MODEL_FREE.to_vec();
        expected.push(Method::PSC_ANN);
        assert_eq!(methods, expected);
        let ann = run.trajectories.last().unwrap();
        assert_eq!(ann.comfort_kh, 0.0, "the rules keep comfort");
        assert!(
            ann.diagnostics.overrules.is_some(),
            "PSC-ML reports its rules"
        );
        let used = run.shipped.unwrap();
        assert_eq!(
            used,
            ShippedUse {
                cluster: s.cluster,
                week: s.week,
                trained_scenario: true
            }
        );
        let note = used.describe();
        assert!(note.contains("week 2 is not among them"), "{note}");
        assert!(
            note.contains("50 kWh/(m²·a)") && note.contains("building 0"),
            "{note}"
        );
        let trained_on = entry.training_weeks[0];
        let seen = ShippedUse {
            week: trained_on,
            ..used
        };
        assert!(
            seen.describe()
                .contains(&format!("week {trained_on} is one of them"))
        );
        // Another price year: the note no longer claims the model has seen the week.
        let other = Settings {
            week: trained_on,
            price_year: psc_core::scenario::PriceYear::Y2015,
            ..s
        };
        let note = run_week(&other, None).unwrap().shipped.unwrap().describe();
        assert!(
            note.contains("differ from those it was trained on"),
            "{note}"
        );
    }

    #[test]
    fn a_model_that_does_not_load_is_a_failure_not_a_panic() {
        let run = run_week(&Settings::default(), None).unwrap();
        let url = model_url(Cluster::C25).unwrap();
        let text =
            std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&url))
                .unwrap();
        let cut = TrainedModel::from_json(&text[..text.len() / 2]).map_err(AppError::from);
        let (method, why) =
            run_model(&run.week, &run.params, cut.as_ref().map_err(Clone::clone)).unwrap_err();
        assert_eq!(method, Method::PSC_ANN);
        assert!(why.contains("model file"), "{why}");
        // A fetch that failed (offline before the service worker had stored the build, or a
        // server without models/) says where from and what to do.
        let offline = fetch_failure(&url, "TypeError: Failed to fetch");
        let (method, why) = run_model(&run.week, &run.params, Err(offline)).unwrap_err();
        assert_eq!(method, Method::PSC_ANN);
        assert_eq!(
            why,
            "its model could not be fetched from models/psc-ann-c25.json (TypeError: Failed to \
             fetch); the other methods do not need it. Reload the page to try again."
        );
    }
}
