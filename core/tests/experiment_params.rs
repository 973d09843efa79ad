//! Building parameters given in an experiment's configuration reach every run (the app's Data page
//! sets them for the Experiments page too), and a configuration without them is written as before.

use std::ops::ControlFlow;

use psc_core::experiment::{Experiment, ExperimentConfig, ExperimentError};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, Method};

/// The reference methods on one building and week of the 25 kWh cluster.
fn baselines(building_params: Option<BuildingParams>) -> ExperimentConfig {
    ExperimentConfig {
        clusters: vec![Cluster::C25],
        evaluation_buildings: vec![1],
        test_weeks: vec![2],
        runs: 1,
        methods: vec![Method::Optimal, Method::Conventional, Method::Psc],
        building_params,
        ..ExperimentConfig::default()
    }
}

fn costs(config: ExperimentConfig, set: &ScenarioSet) -> Vec<(Method, f64)> {
    let mut exp = Experiment::new(config, set).unwrap();
    exp.run(&mut |_| ControlFlow::Continue(())).unwrap();
    exp.records()
        .iter()
        .map(|r| (r.method, r.outcome.cost_eur))
        .collect()
}

#[test]
fn building_parameters_of_the_configuration_reach_every_run() {
    let set = ScenarioSet::new(&ScenarioConfig::default()).unwrap();
    let defaults = costs(baselines(None), &set);
    // The cluster's defaults given explicitly: the same records.
    let explicit = costs(
        baselines(Some(BuildingParams::for_cluster(Cluster::C25))),
        &set,
    );
    assert_eq!(explicit, defaults);
    // A minimum modulation of 0.5 changes what the heat pump can do.
    let custom = BuildingParams {
        min_modulation: 0.5,
        ..BuildingParams::for_cluster(Cluster::C25)
    };
    let changed = costs(baselines(Some(custom)), &set);
    assert_eq!(changed.len(), defaults.len());
    assert_ne!(changed, defaults);
}

#[test]
fn invalid_building_parameters_are_refused_and_none_are_not_written() {
    let bad = BuildingParams {
        t_min_c: 30.0,
        ..BuildingParams::default()
    };
    assert!(matches!(
        baselines(Some(bad)).validate(),
        Err(ExperimentError::Invalid {
            field: "building_params",
            ..
        })
    ));
    let json = baselines(None).to_json();
    assert!(!json.contains("building_params"), "{json}");
    let custom = baselines(Some(BuildingParams::default()));
    let back = ExperimentConfig::from_json(&custom.to_json()).unwrap();
    assert_eq!(back, custom);
}

#[test]
fn absurd_building_parameters_of_a_configuration_are_refused_with_their_range() {
    let err =
        ExperimentConfig::from_json(r#"{"building_params": {"storage_loss_w": 1e9}}"#).unwrap_err();
    let ExperimentError::Invalid { field, message } = &err else {
        panic!("{err}")
    };
    assert_eq!(*field, "building_params");
    assert_eq!(
        message,
        "parameter `storage_loss_w` = 1000000000 W is out of range: it must be between 0 and \
         100,000 W"
    );
}
