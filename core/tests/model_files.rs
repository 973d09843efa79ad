//! A model file is checked number by number when it is read: a broken one is refused with the
//! field's path in the file and what it must be, and a JSON error says line, column, field and
//! what was expected in plain words. The shipped models and freshly trained ones still load.

use psc_core::learning::{
    BoostingConfig, Dataset, ForestConfig, LearnError, ModelConfig, Regressor, TrainedModel, train,
};
use serde_json::Value;
use std::ops::ControlFlow;

/// The PSC-ANN model the app ships for cluster 50: a real trained network.
fn shipped(cluster: u32) -> String {
    let path = format!(
        "{}/../app/models/psc-ann-c{cluster}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap()
}

/// The message of loading `value` (which must be refused).
fn refusal(value: &Value) -> String {
    TrainedModel::from_json(&value.to_string())
        .unwrap_err()
        .to_string()
}

#[test]
fn the_shipped_models_load_and_predict_a_finite_modulation() {
    for cluster in [25, 50, 80] {
        let model = TrainedModel::from_json(&shipped(cluster)).unwrap();
        let y = model.predict(&[2.0, 3.0, 1.0, 0.5, 0.5]);
        assert!(y.is_finite(), "cluster {cluster}: {y}");
    }
}

#[test]
fn a_scaler_with_a_zero_or_negative_standard_deviation_is_refused_by_its_field() {
    let base = json(&shipped(50));
    let mut zero = base.clone();
    zero["scaler"]["inputs"][0]["std"] = 0.into();
    assert_eq!(
        refusal(&zero),
        "model file: scaler.inputs[0].std = 0: a standard deviation must be a finite number > 0"
    );
    let mut negative = base.clone();
    negative["scaler"]["inputs"][3]["std"] = (-0.5).into();
    assert_eq!(
        refusal(&negative),
        "model file: scaler.inputs[3].std = -0.5: a standard deviation must be a finite number > 0"
    );
    // The label's scale turns every output back into a modulation: 0 cannot be inverted.
    let mut label = base.clone();
    label["scaler"]["label"]["std"] = 0.into();
    assert!(matches!(
        TrainedModel::from_json(&label.to_string()),
        Err(LearnError::ModelField { field, .. }) if field == "scaler.label.std"
    ));
    let mut mean = base.clone();
    mean["scaler"]["label"]["mean"] = Value::Null;
    let err = refusal(&mean);
    assert!(
        err.contains("at scaler.label.mean: found null (no value), expected a number"),
        "{err}"
    );
}

#[test]
fn a_weight_that_is_not_finite_is_refused_by_its_place() {
    // 1e39 is valid JSON but no 32-bit float.
    let mut big = json(&shipped(50));
    big["layers"][2]["bias"][7] = serde_json::from_str("1e39").unwrap();
    let err = refusal(&big);
    assert!(
        err.ends_with(
            ", at layers[2].bias[7]: a number too large to read (a weight or bias is at most \
             3.4e38, any other number at most 1.8e308)"
        ),
        "{err}"
    );
    // A NaN weight (JSON cannot write one; a model built in memory can hold one).
    let TrainedModel::Mlp(mut m) = TrainedModel::from_json(&shipped(50)).unwrap() else {
        panic!("the shipped model is an MLP")
    };
    assert_eq!(m.check(), Ok(()));
    m.layers[1].weight[12] = f32::NAN;
    assert_eq!(
        m.check().unwrap_err(),
        LearnError::ModelField {
            field: "layers[1].weight[12]".into(),
            value: Some("NaN".into()),
            problem: "a weight must be a finite number (as a 32-bit float: at most 3.4e38)".into(),
        }
    );
}

#[test]
fn json_errors_name_line_column_field_and_what_was_expected() {
    let text = shipped(50);
    // A count far too large where a layer's size is written: said in words, at its field.
    let edited = text.replacen("\"inputs\":50", "\"inputs\":\"50\"", 1);
    assert_ne!(edited, text);
    let err = TrainedModel::from_json(&edited).unwrap_err();
    let LearnError::ModelFormat {
        line,
        path,
        problem,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!((*line, path.as_str()), (1, "layers[1].inputs"));
    assert!(
        problem.starts_with("found the text \"50\", expected a whole number from 0 to "),
        "{problem}"
    );
    let negative = text.replacen("\"outputs\":50", "\"outputs\":-1", 1);
    let err = TrainedModel::from_json(&negative).unwrap_err().to_string();
    assert!(
        err.contains(
            ", at layers[0].outputs: -1 is out of range: expected a whole number from 0 to"
        ),
        "{err}"
    );
    assert!(err.starts_with("model file, line 1, column "), "{err}");
    // A file cut short.
    let err = TrainedModel::from_json(&text[..text.len() / 2])
        .unwrap_err()
        .to_string();
    assert!(
        err.ends_with("the file ends in the middle of the model (cut short?)"),
        "{err}"
    );
    // No kind, or an unknown one.
    assert_eq!(
        TrainedModel::from_json("{\"layers\": []}")
            .unwrap_err()
            .to_string(),
        "model file: kind: the kind of model must be \"mlp\", \"forest\" or \"boosting\""
    );
    let err = TrainedModel::from_json("{\"kind\": \"mlp\", \"config\": {}}")
        .unwrap_err()
        .to_string();
    assert!(err.ends_with("the field `scaler` is missing"), "{err}");
    // Pretty-printed files count lines.
    let pretty = serde_json::to_string_pretty(&json(&negative)).unwrap();
    let LearnError::ModelFormat { line, path, .. } = TrainedModel::from_json(&pretty).unwrap_err()
    else {
        panic!("a format error")
    };
    assert!(line > 10, "{line}");
    assert_eq!(path, "layers[0].outputs");
}

fn small_data() -> Dataset {
    let x: Vec<[f64; 5]> = (0..200)
        .map(|i| {
            let v = i as f64 / 200.0;
            [20.0 * v - 5.0, (i % 29) as f64, (i % 2) as f64, v, 1.0 - v]
        })
        .collect();
    let y = x
        .iter()
        .map(|r| if r[3] > 0.5 { 0.8 } else { 0.0 })
        .collect();
    Dataset::new(x, y).unwrap()
}

fn trained(config: ModelConfig) -> Value {
    let outcome = train(
        &config,
        &small_data(),
        1,
        &mut |_| ControlFlow::Continue(()),
    )
    .unwrap();
    json(&outcome.model.to_json().unwrap())
}

#[test]
fn tree_models_whose_nodes_point_nowhere_are_refused() {
    let forest = trained(ModelConfig::Forest(ForestConfig {
        trees: 3,
        ..ForestConfig::default()
    }));
    assert!(TrainedModel::from_json(&forest.to_string()).is_ok());
    let nodes = "/forest/forest_regressor/trees/1/nodes";
    let split = forest
        .pointer(nodes)
        .and_then(Value::as_array)
        .and_then(|n| n.iter().position(|node| !node["true_child"].is_null()))
        .expect("a tree with a split");
    // A child pointing back at its node would loop for ever; one beyond the tree would panic.
    for (child, value) in [("true_child", split), ("false_child", 100_000)] {
        let mut bad = forest.clone();
        *bad.pointer_mut(&format!("{nodes}/{split}/{child}"))
            .unwrap() = value.into();
        let err = refusal(&bad);
        assert!(
            err.starts_with(&format!(
                "model file: forest.forest_regressor.trees[1].nodes[{split}].{child} = {value}: \
                 a child must be a later node of the tree"
            )),
            "{err}"
        );
    }
    let mut bad = forest.clone();
    *bad.pointer_mut(&format!("{nodes}/{split}/split_feature"))
        .unwrap() = 7.into();
    assert!(refusal(&bad).contains("split_feature = 7: a split's feature must be 0 to 4"));
    let mut bad = forest.clone();
    *bad.pointer_mut(&format!("{nodes}/{split}/split_value"))
        .unwrap() = Value::Null;
    assert!(
        refusal(&bad).contains("split_value = null: a split's threshold must be a finite number")
    );
    let mut bad = forest.clone();
    *bad.pointer_mut("/forest/forest_regressor").unwrap() = Value::Null;
    assert!(refusal(&bad).contains("forest.forest_regressor: the forest is missing"));

    let boosted = trained(ModelConfig::Boosting(BoostingConfig {
        trees: 4,
        ..BoostingConfig::default()
    }));
    assert!(TrainedModel::from_json(&boosted.to_string()).is_ok());
    let root = "/boosted/regressors/2";
    assert!(
        !boosted.pointer(&format!("{root}/left")).unwrap().is_null(),
        "the tree splits"
    );
    let mut bad = boosted.clone();
    *bad.pointer_mut(&format!("{root}/split_feature_idx"))
        .unwrap() = 9.into();
    assert!(
        refusal(&bad).contains("boosted.regressors[2].split_feature_idx = 9: a split's feature"),
        "{}",
        refusal(&bad)
    );
    let mut bad = boosted.clone();
    *bad.pointer_mut(&format!("{root}/right")).unwrap() = Value::Null;
    assert!(refusal(&bad).contains("boosted.regressors[2]: a split needs both children"));
}
