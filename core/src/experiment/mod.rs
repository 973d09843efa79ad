//! The paper's experiment protocol (docs/model.md §11), shared by the CLI and the app: a serde
//! [`ExperimentConfig`], named [`presets`], a runner made of small [`Task`]s with progress reports and
//! cancellation (so the app can run tasks in workers), one [`Record`] per evaluated
//! (cluster, building, week, run, method) and the [`Summary`] behind Table 2 and Figures 1–4.
//! The core reads no clock: a caller that wants training times passes one in.

pub mod config;
pub mod presets;
pub mod runner;
pub mod summary;

use thiserror::Error;

pub use config::{ExperimentConfig, MlpVariant, TABLE2_WEEKS};
pub use presets::{PRESETS, preset, preset_names};
pub use runner::{
    Experiment, ExpertCache, ExpertSchedule, LossCurve, NoSchedule, Progress, Record, Task,
    TaskOutput, WeekSource,
};
pub use summary::{MethodSummary, Summary, WeekRow, saving, summarise};

#[derive(Debug, Error, PartialEq)]
pub enum ExperimentError {
    #[error("experiment configuration: {0}")]
    Config(String),
    #[error("experiment configuration: `{field}`: {message}")]
    Invalid {
        field: &'static str,
        message: String,
    },
    #[error("unknown preset {0:?}; known presets: {known}", known = preset_names().collect::<Vec<_>>().join(", "))]
    UnknownPreset(String),
    #[error("method {0} is not available in this build")]
    Unavailable(String),
    #[error("scenario data: {0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimError),
    #[error(transparent)]
    TrainingData(#[from] crate::imitation::ImitationError),
    #[error("{0}: no training data (every training week failed)")]
    NoTrainingData(String),
    #[error("{0}")]
    Learning(#[from] crate::learning::LearnError),
    #[error("writing the results: {0}")]
    Output(String),
    #[error("the experiment was cancelled")]
    Cancelled,
}

/// Rows as CSV with a header from the field names: how `records.csv` and `table2.csv` are written
/// by the CLI and downloaded from the app, so both have the same columns.
pub fn to_csv<T: serde::Serialize>(rows: &[T]) -> Result<String, ExperimentError> {
    let failed = |e: &dyn std::fmt::Display| ExperimentError::Output(e.to_string());
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer.serialize(row).map_err(|e| failed(&e))?;
    }
    let bytes = writer.into_inner().map_err(|e| failed(&e))?;
    String::from_utf8(bytes).map_err(|e| failed(&e))
}

/// A preset by name, as a typed error when the name is unknown.
pub fn preset_or_error(name: &str) -> Result<ExperimentConfig, ExperimentError> {
    preset(name).ok_or_else(|| ExperimentError::UnknownPreset(name.to_string()))
}
