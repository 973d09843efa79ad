//! The worker protocol in WebAssembly: messages survive a JSON round trip, a training request
//! handled in wasm (as the worker does) reports its steps and returns a model that loads again, a
//! small experiment sent task by task (as the Experiments page splits and sends it) reports its
//! progress in order and returns its records, and malformed requests get an error response.
//! `cargo xtask test` runs this in a dedicated worker of headless Chromium
//! (`WASM_BINDGEN_USE_DEDICATED_WORKER=1`), where the real worker runs too.
#![cfg(target_arch = "wasm32")]

use psc_app::pages::experiments::state::finish;
use psc_app::platform::protocol::{Request, Response, TrainJob, handle};
use psc_app::platform::scenarios::scenarios_for;
use psc_core::experiment::{Experiment, ExperimentConfig, Task, TaskOutput, preset};
use psc_core::learning::{ForestConfig, ModelConfig, Regressor, TrainedModel};
use psc_core::scenario::ScenarioConfig;
use psc_core::{Cluster, Method, ModelKind};
use wasm_bindgen_test::wasm_bindgen_test;

fn job() -> TrainJob {
    TrainJob {
        cluster: Cluster::C25,
        building: 0,
        weeks: vec![2],
        scenario: ScenarioConfig::default(),
        params: None,
        model: ModelConfig::Forest(ForestConfig {
            trees: 5,
            max_depth: 4,
            ..ForestConfig::default()
        }),
        seed: 3,
    }
}

#[wasm_bindgen_test]
fn requests_and_responses_round_trip() {
    let req = Request::Train(Box::new(job()));
    let text = req.to_json();
    assert!(text.contains("\"type\":\"train\""), "{text}");
    assert_eq!(serde_json::from_str::<Request>(&text).unwrap(), req);
    let r = Response::Progress {
        fraction: 0.25,
        message: "solving".into(),
    };
    assert_eq!(Response::from_json(&r.to_json()).unwrap(), r);
    assert!(Response::from_json("not json").is_err());
}

#[wasm_bindgen_test]
fn a_training_request_yields_a_loadable_model() {
    let mut got = Vec::new();
    handle(&Request::Train(Box::new(job())).to_json(), &mut |r| {
        got.push(r)
    });
    assert!(
        got.iter()
            .any(|r| matches!(r, Response::Progress { message, .. } if message.contains("week 2")))
    );
    match got.last() {
        Some(Response::Trained {
            model_json, rows, ..
        }) => {
            assert_eq!(*rows, 336);
            let model = TrainedModel::from_json(model_json).unwrap();
            let y = model.predict(&[0.0, 1.0, 0.0, 0.5, 0.5]);
            assert!((0.0..=1.0).contains(&y) || y.is_finite(), "{y}");
        }
        other => panic!("expected a model, got {other:?}"),
    }
}

/// Everything `handle` sends for one request, in order.
fn responses(text: &str) -> Vec<Response> {
    let mut got = Vec::new();
    handle(text, &mut |r| got.push(r));
    got
}

#[wasm_bindgen_test]
fn an_experiment_runs_task_by_task_with_progress_in_order() {
    // The smoke preset on one building: the reference methods and one learned method.
    let mut config = preset("smoke").unwrap();
    config.evaluation_buildings = vec![1];
    let rf = Method::PscMl(ModelKind::Forest);
    config.methods = vec![Method::Optimal, Method::Conventional, Method::Psc, rf];
    config.training_weeks = 2;
    // The page's split: the core's tasks of the experiment, one request each.
    let set = scenarios_for(&config.scenario).unwrap();
    let tasks = Experiment::new(config.clone(), &*set)
        .unwrap()
        .tasks()
        .to_vec();
    assert_eq!(tasks.len(), 2, "{tasks:?}");
    let n = tasks.len() as f64;
    let mut outputs: Vec<(usize, TaskOutput)> = Vec::new();
    let mut last = 0.0;
    for (index, task) in tasks.iter().enumerate() {
        let request = Request::Task {
            config: Box::new(config.clone()),
            index,
            task: task.clone(),
        };
        // Through JSON both ways, as between the page and a worker.
        let got: Vec<Response> = responses(&request.to_json())
            .iter()
            .map(|r| Response::from_json(&r.to_json()).unwrap())
            .collect();
        let (done, progress) = got.split_last().expect("at least the result");
        assert!(progress.len() >= 2, "{progress:?}");
        for (k, r) in progress.iter().enumerate() {
            let Response::Progress { fraction, message } = r else {
                panic!("only progress before the result, got {r:?}");
            };
            if k == 0 {
                assert_eq!(*message, task.to_string());
            }
            // Fractions of the whole experiment: rising, within this task's share.
            assert!(*fraction >= last, "{fraction} after {last}: {message}");
            assert!(
                *fraction >= index as f64 / n - 1e-9 && *fraction <= (index + 1) as f64 / n + 1e-9,
                "{fraction} outside task {index}: {message}"
            );
            last = *fraction;
        }
        match done {
            Response::TaskDone { index: i, output } => {
                assert_eq!(*i, index);
                assert!(!output.records.is_empty(), "{task}");
                outputs.push((*i, (**output).clone()));
            }
            other => panic!("expected the task's result, got {other:?}"),
        }
    }
    // Merged as the page merges them (in any arrival order).
    outputs.reverse();
    let (summary, records) = finish(&config, outputs).unwrap();
    let mut methods: Vec<Method> = records.iter().map(|r| r.method).collect();
    methods.sort();
    let mut wanted = config.methods.clone();
    wanted.sort();
    assert_eq!(
        methods, wanted,
        "one record per method on the one building and week"
    );
    assert!(records.iter().all(|r| r.building == 1
        && r.week == 2
        && r.outcome.cost_eur.is_finite()
        && r.outcome.cost_eur > 0.0));
    let rf = records.iter().find(|r| r.method == rf).unwrap();
    assert_eq!(rf.training_rows, Some(2 * 336), "two training weeks");
    assert!(!summary.methods.is_empty());
}

#[wasm_bindgen_test]
fn malformed_requests_get_an_error_response() {
    // A well-formed task request, then edited into malformed ones.
    let task_request = |config: ExperimentConfig| {
        Request::Task {
            config: Box::new(config),
            index: 0,
            task: Task::Baselines {
                cluster: Cluster::C25,
                week: 2,
            },
        }
        .to_json()
    };
    let mut typo: serde_json::Value =
        serde_json::from_str(&task_request(ExperimentConfig::default())).unwrap();
    typo["config"]["typo"] = 1.into();
    let good_task = task_request(ExperimentConfig::default());
    let truncated: String = good_task.chars().take(good_task.len() / 2).collect();
    let mut weeks_text: serde_json::Value =
        serde_json::from_str(&Request::Train(Box::new(job())).to_json()).unwrap();
    weeks_text["weeks"] = "2".into();
    let cases = [
        ("empty", String::new()),
        ("not json", "not json".to_string()),
        ("no type", "{}".to_string()),
        ("unknown type", r#"{"type":"cancel"}"#.to_string()),
        ("train without a job", r#"{"type":"train"}"#.to_string()),
        ("weeks not numbers", weeks_text.to_string()),
        ("unknown config field", typo.to_string()),
        ("truncated", truncated),
    ];
    for (what, text) in &cases {
        match &responses(text)[..] {
            [Response::Failed { message }] => {
                assert!(message.starts_with("bad request: "), "{what}: {message}")
            }
            other => panic!("{what}: expected one failure, got {other:?}"),
        }
    }
    // Well-formed but unusable: the handler's own checks answer with a failure as the last message
    // (after the progress of what it did before finding out).
    let mut no_weeks = job();
    no_weeks.weeks.clear();
    let mut summer = job();
    summer.weeks = vec![25];
    for (what, text) in [
        (
            "no training week",
            Request::Train(Box::new(no_weeks)).to_json(),
        ),
        (
            "not a heating week",
            Request::Train(Box::new(summer)).to_json(),
        ),
        (
            "no cluster",
            task_request(ExperimentConfig {
                clusters: vec![],
                ..ExperimentConfig::default()
            }),
        ),
    ] {
        match &responses(&text)[..] {
            [before @ .., Response::Failed { message }] => {
                assert!(!message.is_empty(), "{what}");
                assert!(
                    before
                        .iter()
                        .all(|r| matches!(r, Response::Progress { .. })),
                    "{what}: {before:?}"
                );
            }
            other => panic!("{what}: expected a failure last, got {other:?}"),
        }
    }
}
