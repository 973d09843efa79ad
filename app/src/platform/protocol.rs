//! The JSON message protocol between the page and its Web Workers, and what a worker does with a
//! request. Both sides use these types (serde), so a message that one side writes the other reads;
//! the handler is plain Rust, tested natively, and the worker bin only moves strings.
//!
//! Flow: the worker posts [`Response::Ready`] once its wasm runs; the page then posts
//! [`Request::Assets`] (the worker's wasm is built without the scenario data) and one job
//! [`Request`]; the worker answers with any number of [`Response::Progress`] / [`Response::Epoch`]
//! and one final [`Response::Trained`], [`Response::TaskDone`] or [`Response::Failed`]. Cancel is
//! `Worker.terminate()`: a worker busy in a synchronous training loop cannot read messages.

use std::cell::RefCell;

use psc_core::controller::OptimalControl;
use psc_core::experiment::SolvedWeek;
use psc_core::experiment::{Experiment, ExperimentConfig, Task, TaskOutput};
use psc_core::imitation::expert_week;
use psc_core::learning::{Dataset, EpochReport, ModelConfig, train};
use psc_core::scenario::{AssetTexts, ScenarioConfig};
use psc_core::{BuildingParams, Cluster};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

use crate::error::AppError;
use crate::platform::scenarios::scenarios_for;

/// Train one model on the optimal schedules of some weeks of one building.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainJob {
    pub cluster: Cluster,
    pub building: usize,
    pub weeks: Vec<u32>,
    pub scenario: ScenarioConfig,
    /// `None`: the cluster's defaults.
    pub params: Option<BuildingParams>,
    pub model: ModelConfig,
    pub seed: u64,
}

/// What the page asks a worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Request {
    /// The scenario data, once, before any job: the worker's wasm is built without it (crate
    /// feature `embedded-assets` off, index.html) rather than download the page's 190 KB again.
    /// Answered only if it fails.
    Assets {
        files: AssetTexts,
    },
    Train(Box<TrainJob>),
    /// One task of an experiment (the worker plans the same experiment and runs task `index`).
    Task {
        config: Box<ExperimentConfig>,
        index: usize,
        task: Task,
    },
}

/// What a worker tells the page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Response {
    Ready,
    /// `fraction` of the job (training) or of the whole experiment (a task), and the step in words.
    Progress {
        fraction: f64,
        message: String,
    },
    Epoch(EpochReport),
    Trained {
        /// [`psc_core::learning::TrainedModel`] as JSON (what can be downloaded and loaded again).
        model_json: String,
        validation_mse: f64,
        best_epoch: Option<usize>,
        rows: usize,
        epochs: Vec<EpochReport>,
    },
    TaskDone {
        index: usize,
        output: Box<TaskOutput>,
    },
    Failed {
        message: String,
    },
}

impl Request {
    pub fn to_json(&self) -> String {
        // Plain data with string keys: serialisation cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

impl Response {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    pub fn from_json(text: &str) -> Result<Self, AppError> {
        serde_json::from_str(text)
            .map_err(|e| AppError::Worker(format!("bad message from the worker: {e}")))
    }
}

/// Handles one request (JSON) and reports through `send`; the last message is the result.
pub fn handle(text: &str, send: &mut dyn FnMut(Response)) {
    let outcome = match serde_json::from_str::<Request>(text) {
        Err(e) => Err(AppError::Worker(format!("bad request: {e}"))),
        Ok(Request::Assets { files }) => match files.provide() {
            Ok(()) => return,
            Err(e) => Err(AppError::Worker(format!("the page's scenario data: {e}"))),
        },
        Ok(Request::Train(job)) => train_job(&job, send),
        Ok(Request::Task {
            config,
            index,
            task,
        }) => run_task(*config, index, &task, send),
    };
    send(outcome.unwrap_or_else(|e| Response::Failed {
        message: e.to_string(),
    }));
}

fn train_job(job: &TrainJob, send: &mut dyn FnMut(Response)) -> Result<Response, AppError> {
    if job.weeks.is_empty() {
        return Err(AppError::Input("choose at least one training week".into()));
    }
    let set = scenarios_for(&job.scenario)?;
    let params = job
        .params
        .clone()
        .unwrap_or_else(|| BuildingParams::for_cluster(job.cluster));
    let n = job.weeks.len();
    let mut data = Dataset::default();
    for (k, &w) in job.weeks.iter().enumerate() {
        send(Response::Progress {
            fraction: k as f64 / (n as f64 + 1.0),
            message: format!("solving training week {w} optimally ({} of {n})", k + 1),
        });
        let week = set
            .week(job.cluster, job.building, w)
            .map_err(AppError::run)?;
        let (rows, _) =
            expert_week(&week, &params, &mut OptimalControl::default()).map_err(AppError::run)?;
        data.extend(rows);
    }
    send(Response::Progress {
        fraction: n as f64 / (n as f64 + 1.0),
        message: format!("training on {} rows", data.len()),
    });
    let outcome = train(&job.model, &data, job.seed, &mut |e| {
        send(Response::Epoch(e.clone()));
        ControlFlow::Continue(())
    })
    .map_err(AppError::run)?;
    Ok(Response::Trained {
        model_json: outcome.model.to_json().map_err(AppError::run)?,
        validation_mse: outcome.validation_mse,
        best_epoch: outcome.best_epoch,
        rows: data.len(),
        epochs: outcome.epochs,
    })
}

/// The high-resolution clock of the page or worker this runs in (`Date.now()` has whole
/// milliseconds, as long as some evaluations take).
#[cfg(target_arch = "wasm32")]
fn clock() -> Option<web_sys::Performance> {
    use wasm_bindgen::JsCast;
    js_sys::Reflect::get(&js_sys::global(), &"performance".into())
        .ok()?
        .dyn_into()
        .ok()
}

thread_local! {
    /// The last experiment's expert schedules solved in this worker.
    static EXPERT_CACHE: RefCell<Option<(ExperimentConfig, Vec<SolvedWeek>)>> = const { RefCell::new(None) };
}

fn run_task(
    config: ExperimentConfig,
    index: usize,
    task: &Task,
    send: &mut dyn FnMut(Response),
) -> Result<Response, AppError> {
    let set = scenarios_for(&config.scenario)?;
    // Expert weeks this worker solved for earlier tasks of the same experiment: solve each once.
    let known = EXPERT_CACHE.with_borrow(|c| match c {
        Some((cached_for, solved)) if *cached_for == config => solved.clone(),
        _ => Vec::new(),
    });
    let experiment = Experiment::new(config.clone(), &*set).map_err(AppError::run)?;
    // Training times in the records and the split of the task's time: the browser's clock (the
    // core reads none).
    #[cfg(target_arch = "wasm32")]
    let experiment = match clock() {
        Some(performance) => experiment.with_clock(move || performance.now() / 1000.0),
        None => experiment.with_clock(|| js_sys::Date::now() / 1000.0),
    };
    let mut experiment = experiment;
    experiment.absorb(TaskOutput {
        solved: known,
        ..TaskOutput::default()
    });
    let mut output = experiment
        .run_task(index, task, &mut |p| {
            send(Response::Progress {
                fraction: p.fraction,
                message: p.message.clone(),
            });
            ControlFlow::Continue(())
        })
        .map_err(AppError::run)?;
    // The weeks stay in this worker: the page needs only the records, and sending the schedules
    // (336 numbers a week) would double the size of the message.
    let solved = std::mem::take(&mut output.solved);
    EXPERT_CACHE.with_borrow_mut(|c| {
        if !matches!(c, Some((cached_for, _)) if *cached_for == config) {
            *c = Some((config.clone(), Vec::new()));
        }
        if let Some((_, known)) = c {
            known.extend(solved);
        }
    });
    Ok(Response::TaskDone {
        index,
        output: Box::new(output),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::learning::{MlpConfig, Regressor, TrainedModel};

    fn tiny_job() -> TrainJob {
        TrainJob {
            cluster: Cluster::C50,
            building: 0,
            weeks: vec![2, 3],
            scenario: ScenarioConfig::default(),
            params: None,
            model: ModelConfig::Mlp(MlpConfig {
                hidden_layers: 1,
                neurons: 8,
                epochs: 3,
                ..MlpConfig::default()
            }),
            seed: 7,
        }
    }

    #[test]
    fn messages_round_trip() {
        let req = Request::Train(Box::new(tiny_job()));
        let back: Request = serde_json::from_str(&req.to_json()).unwrap();
        assert_eq!(back, req);
        for r in [
            Response::Ready,
            Response::Progress {
                fraction: 0.5,
                message: "half".into(),
            },
            Response::Failed {
                message: "x".into(),
            },
        ] {
            assert_eq!(Response::from_json(&r.to_json()).unwrap(), r);
        }
        assert!(Response::from_json("{\"type\":\"nope\"}").is_err());
    }

    #[test]
    fn training_reports_every_epoch_then_a_loadable_model() {
        let mut got = Vec::new();
        handle(&Request::Train(Box::new(tiny_job())).to_json(), &mut |r| {
            got.push(r)
        });
        let epochs = got
            .iter()
            .filter(|r| matches!(r, Response::Epoch(_)))
            .count();
        assert_eq!(epochs, 3);
        match got.last().unwrap() {
            Response::Trained {
                model_json, rows, ..
            } => {
                assert_eq!(*rows, 2 * 336);
                let model = TrainedModel::from_json(model_json).unwrap();
                assert!(model.predict(&[0.0, 0.0, 0.0, 0.5, 0.5]).is_finite());
            }
            other => panic!("expected a model, got {other:?}"),
        }
    }

    #[test]
    fn a_worker_solves_each_expert_week_once_per_experiment() {
        use psc_core::experiment::preset;
        use psc_core::{Method, ModelKind};
        let mut config = preset("smoke").unwrap();
        config.methods = vec![Method::PscMl(ModelKind::Forest)];
        config.runs = 1;
        config.training_weeks = 2;
        let set = scenarios_for(&config.scenario).unwrap();
        let tasks = Experiment::new(config.clone(), &*set)
            .unwrap()
            .tasks()
            .to_vec();
        assert_eq!(tasks.len(), 1);
        let mut solved = Vec::new();
        // The same task twice (as after a retry): the second time every expert week is known.
        for task in [tasks[0].clone(), tasks[0].clone()] {
            let index = 0;
            let request = Request::Task {
                config: Box::new(config.clone()),
                index,
                task,
            };
            let mut got = Vec::new();
            handle(&request.to_json(), &mut |r| got.push(r));
            match got.pop() {
                Some(Response::TaskDone { output, .. }) => {
                    assert!(!output.records.is_empty());
                    assert!(output.solved.is_empty(), "the worker keeps its weeks");
                    solved.push(output.times.expert_weeks.count);
                }
                other => panic!("expected a task result, got {other:?}"),
            }
        }
        assert_eq!(solved, vec![2, 0]);
    }

    /// The page's assets are taken silently (the same texts as this build's own change nothing);
    /// an incomplete set fails and is not taken.
    #[test]
    fn the_assets_message_is_taken_once_and_checked() {
        let files = AssetTexts::of_this_build().unwrap();
        let mut got = Vec::new();
        handle(
            &Request::Assets {
                files: files.clone(),
            }
            .to_json(),
            &mut |r| got.push(r),
        );
        assert!(got.is_empty(), "{got:?}");
        let mut incomplete = files;
        incomplete.0.pop_first();
        handle(&Request::Assets { files: incomplete }.to_json(), &mut |r| {
            got.push(r)
        });
        assert!(
            matches!(&got[..], [Response::Failed { message }] if message.contains("smard_da_2015.txt")),
            "{got:?}"
        );
    }

    #[test]
    fn bad_requests_fail_with_a_message() {
        let mut got = Vec::new();
        handle("{\"type\":\"train\"}", &mut |r| got.push(r));
        assert!(
            matches!(&got[..], [Response::Failed { message }] if message.starts_with("bad request"))
        );
        let mut job = tiny_job();
        job.weeks.clear();
        got.clear();
        handle(&Request::Train(Box::new(job)).to_json(), &mut |r| {
            got.push(r)
        });
        assert!(matches!(&got[..], [Response::Failed { .. }]));
    }
}
