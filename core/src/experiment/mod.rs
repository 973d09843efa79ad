//! The paper's experiment protocol (method.md §6), shared by the CLI and the app: a serde
//! [`ExperimentConfig`], named [`presets`], a runner made of small [`Task`]s with progress reports and
//! cancellation (so the app can run tasks in workers), one [`Record`] per evaluated
//! (cluster, building, week, run, method) and the [`Summary`] behind Table 2 and Figures 1–4.
//! The core reads no clock: a caller that wants training times passes one in.

pub mod config;
pub mod presets;
pub mod runner;
pub mod summary;

use thiserror::Error;

pub use config::{ExperimentConfig, ExperimentMethod, MlpVariant, TABLE2_WEEKS};
pub use presets::{PRESETS, preset, preset_names};
pub use runner::{
    Experiment, ExpertCache, Flow, LossCurve, Progress, Record, Task, TaskOutput, WeekSource,
};
pub use summary::{MethodSummary, Summary, WeekRow, summarise};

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
    Data(String),
    #[error("{0}")]
    Simulation(String),
    #[error("{0}")]
    Learning(#[from] crate::learning::LearnError),
    #[error("the experiment was cancelled")]
    Cancelled,
}

/// A preset by name, as a typed error when the name is unknown.
pub fn preset_or_error(name: &str) -> Result<ExperimentConfig, ExperimentError> {
    preset(name).ok_or_else(|| ExperimentError::UnknownPreset(name.to_string()))
}
