//! Imitation learning end to end: features agree between training and control, models save and load,
//! a small experiment runs through, bad configurations are rejected.

use psc_core::building::{BuildingParams, Cluster};
use psc_core::controller::PscMl;
use psc_core::controller::{Psc, Schedule};
use psc_core::experiment::{
    Experiment, ExperimentConfig, ExperimentError, WeekSource, preset, preset_names,
    preset_or_error,
};
use psc_core::imitation::{FeatureRecorder, features_along};
use psc_core::learning::{
    BoostingConfig, Dataset, ForestConfig, MlpConfig, ModelConfig, Regressor, TrainedModel, train,
};
use psc_core::simulation::simulate;
use psc_core::week::SLOTS_PER_WEEK;
use psc_core::{Method, ModelKind};
use std::ops::ControlFlow;

mod support;

/// The shared synthetic weeks at their plain demand.
const SYNTHETIC: support::Synthetic = support::Synthetic { scale: 1.0 };

fn psc_training_data(weeks: &[u32]) -> Dataset {
    let p = BuildingParams::for_cluster(Cluster::C50);
    let mut data = Dataset::default();
    for &w in weeks {
        let week = SYNTHETIC.week(Cluster::C50, 0, w).unwrap();
        let (traj, rows) = features_along(&week, &p, &mut Psc).unwrap();
        data.extend(Dataset::new(rows, traj.modulation).unwrap());
    }
    data
}

fn tiny_mlp() -> MlpConfig {
    MlpConfig {
        hidden_layers: 2,
        neurons: 16,
        epochs: 4,
        ..MlpConfig::default()
    }
}

#[test]
fn training_and_control_features_agree_on_the_same_trajectory() {
    let data = psc_training_data(&[3, 4]);
    let outcome = train(&ModelConfig::Mlp(tiny_mlp()), &data, 1, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let p = BuildingParams::for_cluster(Cluster::C50);
    let week = SYNTHETIC.week(Cluster::C50, 1, 9).unwrap();
    // What the controller saw live, slot by slot, in the closed loop …
    let mut controller = PscMl::new(&outcome.model);
    let mut live = FeatureRecorder::new(&mut controller);
    let traj = simulate(&week, &p, &mut live).unwrap();
    let live_rows = live.rows.clone();
    // … equals the training rows built by replaying its trajectory as a schedule.
    let mut replay = Schedule::new(Method::PSC_ANN, traj.modulation.clone());
    let (replayed, training_rows) = features_along(&week, &p, &mut replay).unwrap();
    assert_eq!(live_rows, training_rows);
    assert_eq!(replayed.temperature_c, traj.temperature_c);
}

#[test]
fn every_model_survives_a_save_load_round_trip() {
    let data = psc_training_data(&[5]);
    let configs = [
        ModelConfig::Mlp(tiny_mlp()),
        ModelConfig::Forest(ForestConfig {
            trees: 5,
            ..ForestConfig::default()
        }),
        ModelConfig::Boosting(BoostingConfig {
            trees: 10,
            ..BoostingConfig::default()
        }),
    ];
    for config in &configs {
        let outcome = train(config, &data, 3, &mut |_| ControlFlow::Continue(())).unwrap();
        let json = outcome.model.to_json().unwrap();
        let loaded = TrainedModel::from_json(&json).unwrap();
        assert_eq!(loaded.kind(), outcome.model.kind());
        let a = outcome.model.predict_many(&data.x);
        let b = loaded.predict_many(&data.x);
        assert_eq!(a, b, "{} predicts differently after loading", loaded.kind());
        assert_eq!(loaded.to_json().unwrap(), json);
    }
    assert!(TrainedModel::from_json("{\"kind\":\"mlp\"}").is_err());
}

/// A valid JSON model whose weights do not fit its layers is refused when it is read (it used to
/// load and then panic when applied).
#[test]
fn a_model_whose_weights_do_not_fit_its_layers_is_refused() {
    let data = psc_training_data(&[5]);
    let outcome = train(&ModelConfig::Mlp(tiny_mlp()), &data, 3, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let mut json: serde_json::Value =
        serde_json::from_str(&outcome.model.to_json().unwrap()).unwrap();
    json["layers"][1]["weight"]
        .as_array_mut()
        .unwrap()
        .truncate(7);
    let err = TrainedModel::from_json(&json.to_string()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "model file: layers[1].weight = 7 numbers: a layer of 16 inputs × 16 outputs has 256 weights"
    );
    let mut json: serde_json::Value =
        serde_json::from_str(&outcome.model.to_json().unwrap()).unwrap();
    json["layers"][0]["inputs"] = 4.into();
    let err = TrainedModel::from_json(&json.to_string()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "model file: layers[0].inputs = 4: the first layer takes the 5 features, so expected 5"
    );
}

fn small_config() -> ExperimentConfig {
    ExperimentConfig {
        name: "test".into(),
        clusters: vec![Cluster::C50],
        evaluation_buildings: vec![1, 2],
        test_weeks: vec![2, 40],
        training_weeks: 2,
        runs: 2,
        methods: vec![
            Method::Conventional,
            Method::Psc,
            Method::PSC_ANN,
            Method::PscMl(ModelKind::Forest),
            Method::PscMl(ModelKind::Boosting),
        ],
        // PSC as a stand-in expert keeps the test independent of the MILP solver.
        expert: Method::Psc,
        mlp: tiny_mlp(),
        forest: ForestConfig {
            trees: 5,
            ..ForestConfig::default()
        },
        boosting: BoostingConfig {
            trees: 10,
            ..BoostingConfig::default()
        },
        ..ExperimentConfig::default()
    }
}

#[test]
fn a_small_experiment_runs_end_to_end_reproducibly() {
    let source = SYNTHETIC;
    let run = || {
        let mut exp = Experiment::new(small_config(), &source).unwrap();
        let mut reports = 0;
        exp.run(&mut |_| {
            reports += 1;
            ControlFlow::Continue(())
        })
        .unwrap();
        assert!(exp.is_done());
        assert!(reports > exp.tasks().len());
        exp
    };
    let exp = run();
    // 2 weeks × (1 baseline task + 2 runs).
    assert_eq!(exp.tasks().len(), 6);
    // (2 reference + 3 learned methods) × 2 buildings × 2 weeks × 2 runs.
    assert_eq!(exp.records().len(), 5 * 2 * 2 * 2);
    for r in exp.records() {
        assert!(r.outcome.cost_eur > 0.0 && r.outcome.comfort_kh >= 0.0);
        if r.method.is_learned() {
            assert!(r.validation_mse.is_some() && r.overrule_total.is_some());
            assert_eq!(r.training_rows, Some(2 * SLOTS_PER_WEEK));
        }
    }
    assert_eq!(exp.cache().solved, exp.cache().len());
    assert_eq!(exp.loss_curves().len(), 2 * 2);
    let summary = exp.summary();
    let conventional = summary
        .methods
        .iter()
        .find(|m| m.method == Method::Conventional)
        .unwrap();
    assert_eq!(conventional.improvement_vs_conventional, Some(0.0));
    assert_eq!(summary.table2.len(), 2 * 5);
    // Same seed → the same records bit for bit (training times are absent without a clock).
    let again = run();
    assert_eq!(exp.records(), again.records());
}

#[test]
fn each_expert_week_is_solved_once_per_experiment() {
    // Two runs that both train on all 25 other heating weeks: the second run hits the cache only.
    let config = ExperimentConfig {
        test_weeks: vec![5],
        evaluation_buildings: vec![1],
        training_weeks: 25,
        runs: 2,
        methods: vec![Method::PscMl(ModelKind::Boosting)],
        ..small_config()
    };
    let mut exp = Experiment::new(config, &SYNTHETIC).unwrap();
    exp.run(&mut |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(exp.cache().solved, 25);
    assert_eq!(exp.cache().hits, 25);
    assert_eq!(exp.records().len(), 2);
}

#[test]
fn the_experiment_can_be_cancelled_between_and_within_tasks() {
    let source = SYNTHETIC;
    let mut exp = Experiment::new(small_config(), &source).unwrap();
    let mut calls = 0;
    let result = exp.run(&mut |_| {
        calls += 1;
        if calls > 3 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    assert_eq!(result, Err(ExperimentError::Cancelled));
    assert!(!exp.is_done());
}

#[test]
fn bad_configs_are_rejected_with_the_field_named() {
    let source = SYNTHETIC;
    let cases: Vec<(&str, ExperimentConfig)> = vec![
        (
            "test_weeks",
            ExperimentConfig {
                test_weeks: vec![20],
                ..small_config()
            },
        ),
        (
            "evaluation_buildings",
            ExperimentConfig {
                evaluation_buildings: vec![0],
                ..small_config()
            },
        ),
        (
            "training_weeks",
            ExperimentConfig {
                training_weeks: 26,
                ..small_config()
            },
        ),
        (
            "runs",
            ExperimentConfig {
                runs: 0,
                ..small_config()
            },
        ),
        (
            "expert",
            ExperimentConfig {
                expert: Method::PSC_ANN,
                ..small_config()
            },
        ),
        (
            "methods",
            ExperimentConfig {
                methods: vec![],
                ..small_config()
            },
        ),
        (
            "model",
            ExperimentConfig {
                mlp: MlpConfig {
                    learning_rate: 0.0,
                    ..MlpConfig::default()
                },
                ..small_config()
            },
        ),
    ];
    for (field, config) in cases {
        match Experiment::new(config, &source) {
            Err(ExperimentError::Invalid { field: f, message }) => {
                assert_eq!(f, field, "{message}")
            }
            Err(other) => panic!("{field}: unexpected error {other}"),
            Ok(_) => panic!("{field}: accepted"),
        }
    }
    let err = ExperimentConfig::from_json(r#"{"test_weekz": [1]}"#).unwrap_err();
    assert!(err.to_string().contains("test_weekz"), "{err}");
    let err = ExperimentConfig::from_json(r#"{"runs": "three"}"#).unwrap_err();
    assert!(matches!(err, ExperimentError::Config(_)));
    assert!(matches!(
        preset_or_error("tabel2"),
        Err(ExperimentError::UnknownPreset(_))
    ));
}

#[test]
fn every_preset_is_valid_and_round_trips_through_json() {
    for name in preset_names() {
        let config = preset(name).unwrap();
        config.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            ExperimentConfig::from_json(&config.to_json()).unwrap(),
            config
        );
    }
    // The price-year study: Figure 1 on each other year; 2021 is `figure1` itself.
    let y2015 = preset("figure1-2015").unwrap();
    assert_eq!(
        y2015.scenario.price_year,
        psc_core::scenario::PriceYear::Y2015
    );
    assert_eq!(y2015.clusters, preset("figure1").unwrap().clusters);
    assert!(preset("figure1-2021").is_none() && preset("figure1-1999").is_none());
}
