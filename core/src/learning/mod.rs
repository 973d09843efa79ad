//! Imitation learning for PSC-ML: the features, the training data built from an expert's schedules,
//! and three regression models (MLP on burn, random forest, gradient-boosted trees) behind one
//! [`Regressor`] interface. Every trained model is serde-serialisable ([`TrainedModel`]), so it can be
//! saved, downloaded and loaded again.

pub(crate) mod dataset;
pub(crate) mod features;
pub(crate) mod mlp;
pub(crate) mod model_file;
pub(crate) mod trees;

use crate::method::ModelKind;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use thiserror::Error;

pub use dataset::{Dataset, Scale, Standardizer};
pub use features::{FEATURE_NAMES, Features, N_FEATURES};
pub use mlp::{BACKEND, EpochReport, LOSS_UNIT, MlpConfig, MlpModel};
pub use trees::{BoostingConfig, BoostingModel, ForestConfig, ForestModel};

/// Why a model could not be trained, saved or loaded.
#[derive(Debug, Error, PartialEq)]
pub enum LearnError {
    /// The data set has a different number of feature rows and labels.
    #[error("training data: {0}")]
    Shape(String),
    /// A feature or label is NaN or infinite.
    #[error("training data: row {row} holds a non-finite value")]
    NotFinite {
        /// The first such row (0-based).
        row: usize,
    },
    /// The data set is too small to split into a training and a validation part.
    #[error("training data: {rows} rows, at least {needed} needed")]
    TooFewRows {
        /// Rows in the data set.
        rows: usize,
        /// Rows needed (2: one for each part).
        needed: usize,
    },
    /// A hyperparameter is out of range (e.g. zero layers, a non-positive learning rate, a train
    /// fraction outside (0, 1)).
    #[error("model configuration: {0}")]
    Config(String),
    /// The training itself failed (e.g. the MLP's loss became non-finite, or the tree library
    /// reported an error).
    #[error("training failed: {0}")]
    Training(String),
    /// A model could not be written as JSON.
    #[error("model file: {0}")]
    Serde(String),
    /// A model file is no JSON of a model: where, at which field, and what was expected there in
    /// plain words (`line 3, column 18, at layers[0].inputs: found the text "5", expected a whole
    /// number …`).
    #[error("model file, line {line}, column {column}{}: {problem}", at_path(.path))]
    ModelFormat {
        /// The line of the file (1-based).
        line: usize,
        /// The column within the line (1-based, in bytes).
        column: usize,
        /// The field's path in the file (`scaler.inputs[0].std`), empty at the top level.
        path: String,
        /// What is wrong, in plain words.
        problem: String,
    },
    /// A field of a model file is valid JSON but not a usable model: a standard deviation of 0,
    /// a weight that is not finite, layers that do not chain, a tree node pointing nowhere.
    #[error("model file: {field}{}: {problem}", value_part(.value))]
    ModelField {
        /// The field's path in the file's JSON, e.g. `scaler.inputs[0].std` or
        /// `layers[1].weight[7]`.
        field: String,
        /// The value found there, as the file writes it (none when the field is missing).
        value: Option<String>,
        /// What the field must be.
        problem: String,
    },
}

fn at_path(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!(", at {path}")
    }
}

fn value_part(value: &Option<String>) -> String {
    value
        .as_ref()
        .map(|v| format!(" = {v}"))
        .unwrap_or_default()
}

/// A trained model mapping one slot's features to a modulation (before the overrule rules).
pub trait Regressor {
    /// Which kind of model this is; PSC-ML names its method after it.
    fn kind(&self) -> ModelKind;

    /// The proposed modulation for one slot's features (raw: may lie outside [0, 1]).
    fn predict(&self, x: &Features) -> f64;

    /// [`Self::predict`] for many rows (models may do this faster in one batch).
    fn predict_many(&self, xs: &[Features]) -> Vec<f64> {
        xs.iter().map(|x| self.predict(x)).collect()
    }

    /// Mean squared error in label units (modulation²) on a data set.
    fn mse(&self, data: &Dataset) -> f64 {
        if data.is_empty() {
            return f64::NAN;
        }
        let se: f64 = data
            .x
            .iter()
            .zip(&data.y)
            .map(|(x, y)| (self.predict(x) - y).powi(2))
            .sum();
        se / data.len() as f64
    }
}

/// Which model to train, with its hyperparameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ModelConfig {
    /// A multi-layer perceptron (PSC-ANN).
    Mlp(MlpConfig),
    /// A random forest (PSC-RF).
    Forest(ForestConfig),
    /// Gradient-boosted trees (PSC-GBDT).
    Boosting(BoostingConfig),
}

impl ModelConfig {
    /// The default hyperparameters of a kind (for the MLP the paper's best setting).
    pub fn default_for(kind: ModelKind) -> Self {
        match kind {
            ModelKind::Mlp => ModelConfig::Mlp(MlpConfig::default()),
            ModelKind::Forest => ModelConfig::Forest(ForestConfig::default()),
            ModelKind::Boosting => ModelConfig::Boosting(BoostingConfig::default()),
        }
    }

    /// The kind of model this configuration trains.
    pub fn kind(&self) -> ModelKind {
        match self {
            ModelConfig::Mlp(_) => ModelKind::Mlp,
            ModelConfig::Forest(_) => ModelKind::Forest,
            ModelConfig::Boosting(_) => ModelKind::Boosting,
        }
    }
}

/// Any trained model: what is saved and loaded.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TrainedModel {
    /// A trained multi-layer perceptron with its standardisation.
    Mlp(MlpModel),
    /// A trained random forest.
    Forest(ForestModel),
    /// Trained gradient-boosted trees.
    Boosting(BoostingModel),
}

impl TrainedModel {
    /// The model as JSON, tagged with its `kind` (what is saved and downloaded).
    pub fn to_json(&self) -> Result<String, LearnError> {
        serde_json::to_string(self).map_err(|e| LearnError::Serde(e.to_string()))
    }

    /// Reads a model and checks every number of it, so that a file edited or cut short is refused
    /// here, naming the field, instead of giving confident wrong numbers (or failing) when the
    /// model is applied: the network's shapes, finite weights and biases, finite means and
    /// standard deviations above 0 of the scaler (the label's is inverted for every prediction),
    /// and trees whose splits look at one of the five features and end in leaves.
    pub fn from_json(text: &str) -> Result<Self, LearnError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| model_file::format_error(text, &e))?;
        // The variant is read from the text itself, not through the tag, so that its errors
        // keep their line and column (serde reads a tagged enum into a buffer first).
        let variant = |e: serde_json::Error| model_file::format_error(text, &e);
        let model = match value.get("kind").and_then(serde_json::Value::as_str) {
            Some("mlp") => TrainedModel::Mlp(serde_json::from_str(text).map_err(variant)?),
            Some("forest") => {
                let forest = serde_json::from_str(text).map_err(variant)?;
                model_file::check_forest(&value)?;
                TrainedModel::Forest(forest)
            }
            Some("boosting") => {
                let boosted = serde_json::from_str(text).map_err(variant)?;
                model_file::check_boosting(&value)?;
                TrainedModel::Boosting(boosted)
            }
            _ => {
                return Err(LearnError::ModelField {
                    field: "kind".into(),
                    value: value
                        .get("kind")
                        .map(|k| k.to_string().chars().take(40).collect()),
                    problem: "the kind of model must be \"mlp\", \"forest\" or \"boosting\"".into(),
                });
            }
        };
        if let TrainedModel::Mlp(m) = &model {
            m.check()?;
        }
        Ok(model)
    }
}

impl Regressor for TrainedModel {
    fn kind(&self) -> ModelKind {
        match self {
            TrainedModel::Mlp(m) => m.kind(),
            TrainedModel::Forest(m) => m.kind(),
            TrainedModel::Boosting(m) => m.kind(),
        }
    }

    fn predict(&self, x: &Features) -> f64 {
        match self {
            TrainedModel::Mlp(m) => m.predict(x),
            TrainedModel::Forest(m) => m.predict(x),
            TrainedModel::Boosting(m) => m.predict(x),
        }
    }
}

/// What training produced: the model, its validation error and, for the MLP, the loss per epoch.
#[derive(Debug, Serialize, Deserialize)]
pub struct TrainOutcome {
    /// The trained model (for the MLP: the weights of the best epoch).
    pub model: TrainedModel,
    /// MSE on the validation split in label units (modulation²), comparable across models.
    pub validation_mse: f64,
    /// Per-epoch losses (MLP only; standardised label units, what the optimiser minimises).
    pub epochs: Vec<EpochReport>,
    /// The epoch whose weights were kept (MLP only).
    pub best_epoch: Option<usize>,
    /// Whether the progress callback stopped training early.
    pub stopped_early: bool,
}

/// Trains a model from scratch on `data` (split 70/30 inside, with `seed`). `progress` is called after
/// every MLP epoch: `Continue` trains on, `Break` stops training there; tree models never call it.
pub fn train(
    config: &ModelConfig,
    data: &Dataset,
    seed: u64,
    progress: &mut dyn FnMut(&EpochReport) -> ControlFlow<()>,
) -> Result<TrainOutcome, LearnError> {
    match config {
        ModelConfig::Mlp(c) => mlp::train_mlp(c, data, seed, progress),
        ModelConfig::Forest(c) => trees::train_forest(c, data, seed),
        ModelConfig::Boosting(c) => trees::train_boosting(c, data, seed),
    }
}
