//! The worker protocol in WebAssembly: messages survive a JSON round trip and a training request
//! handled in wasm (as the worker does) reports its steps and returns a model that loads again.
//! `cargo xtask test` runs this in a dedicated worker of headless Chromium
//! (`WASM_BINDGEN_USE_DEDICATED_WORKER=1`), where the real worker runs too.
#![cfg(target_arch = "wasm32")]

use psc_app::protocol::{Request, Response, TrainJob, handle};
use psc_core::Cluster;
use psc_core::learning::{ForestConfig, ModelConfig, Regressor, TrainedModel};
use psc_core::scenario::ScenarioConfig;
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
