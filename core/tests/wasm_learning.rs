//! A tiny training and a tiny experiment in the browser (or Node): the learning stack on wasm32.
#![cfg(target_arch = "wasm32")]

use psc_core::building::{BuildingParams, Cluster};
use psc_core::controller::Psc;
use psc_core::experiment::{Experiment, ExperimentConfig, ExperimentMethod, Flow, WeekSource};
use psc_core::learning::{
    BoostingConfig, Dataset, ForestConfig, MlpConfig, ModelConfig, Regressor, TrainControl,
    features_along, train,
};
use psc_core::week::{SLOTS_PER_WEEK, Week};
use wasm_bindgen_test::wasm_bindgen_test;

struct Synthetic;

impl WeekSource for Synthetic {
    fn week(&self, _cluster: Cluster, building: usize, week: u32) -> Result<Week, String> {
        let n = SLOTS_PER_WEEK;
        let phase = f64::from(week) * 0.7 + building as f64 * 0.3;
        let t_out: Vec<f64> = (0..n)
            .map(|t| 1.0 + 5.0 * (t as f64 * std::f64::consts::TAU / 48.0 + phase).sin())
            .collect();
        let q = t_out.iter().map(|t| 550.0 * (20.0 - t)).collect();
        let price = (0..n + 47)
            .map(|t| 30.0 + 9.0 * (t as f64 * std::f64::consts::TAU / 48.0 + phase).cos())
            .collect();
        Week::new(price, t_out, q, vec![1_800.0; n]).map_err(|e| e.to_string())
    }
}

fn tiny_mlp() -> MlpConfig {
    MlpConfig {
        hidden_layers: 2,
        neurons: 8,
        epochs: 3,
        ..MlpConfig::default()
    }
}

#[wasm_bindgen_test]
fn a_tiny_mlp_trains_reproducibly_and_round_trips() {
    let p = BuildingParams::for_cluster(Cluster::C50);
    let week = Synthetic.week(Cluster::C50, 0, 3).unwrap();
    let (traj, rows) = features_along(&week, &p, &mut Psc).unwrap();
    let data = Dataset::new(rows, traj.modulation).unwrap();
    let config = ModelConfig::Mlp(tiny_mlp());
    let a = train(&config, &data, 5, &mut |_| TrainControl::Continue).unwrap();
    let b = train(&config, &data, 5, &mut |_| TrainControl::Continue).unwrap();
    assert_eq!(a.model.to_json().unwrap(), b.model.to_json().unwrap());
    assert_eq!(a.epochs.len(), 3);
    assert!(a.validation_mse.is_finite());
    let loaded = psc_core::learning::TrainedModel::from_json(&a.model.to_json().unwrap()).unwrap();
    assert_eq!(loaded.predict_many(&data.x), a.model.predict_many(&data.x));
}

#[wasm_bindgen_test]
fn a_tiny_experiment_runs_in_wasm() {
    let config = ExperimentConfig {
        name: "wasm".into(),
        clusters: vec![Cluster::C25],
        evaluation_buildings: vec![1],
        test_weeks: vec![2],
        training_weeks: 1,
        runs: 1,
        methods: vec![
            ExperimentMethod::Conventional,
            ExperimentMethod::Psc,
            ExperimentMethod::PscAnn,
            ExperimentMethod::PscRf,
            ExperimentMethod::PscGbdt,
        ],
        expert: ExperimentMethod::Psc,
        mlp: tiny_mlp(),
        forest: ForestConfig {
            trees: 3,
            ..ForestConfig::default()
        },
        boosting: BoostingConfig {
            trees: 5,
            ..BoostingConfig::default()
        },
        ..ExperimentConfig::default()
    };
    let mut exp = Experiment::new(config, &Synthetic).unwrap();
    exp.run(&mut |_| Flow::Continue).unwrap();
    assert_eq!(exp.records().len(), 5);
    let summary = exp.summary();
    assert!(summary.methods.iter().all(|m| m.mean_cost_eur > 0.0));
}
