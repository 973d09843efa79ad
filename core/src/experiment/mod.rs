//! The paper's experiment protocol (docs/model.md §11), shared by the CLI and the app: a serde
//! [`ExperimentConfig`], named presets ([`preset`]), a runner made of small [`Task`]s with progress
//! reports and cancellation (so the app can run tasks in workers), one [`Record`] per evaluated
//! (cluster, building, week, run, method) and the [`Summary`] behind Table 2 and Figures 1–4.
//! The core reads no clock: a caller that wants training times and where a task's time went
//! ([`TaskTimes`]) passes one in.

mod columns;
pub(crate) mod config;
pub(crate) mod fidelity;
pub(crate) mod precomputed;
pub(crate) mod presets;
pub(crate) mod runner;
pub(crate) mod summary;
pub(crate) mod variants;

use thiserror::Error;

pub use config::{ExperimentConfig, MlpVariant, TABLE2_WEEKS};
pub use fidelity::{
    Fidelity, FidelityError, MethodFidelity, PAPER_TABLE2, PAPER_TABLE2_AVERAGE, PaperWeek,
    TABLE2_CLUSTER, TABLE2_METHODS, fidelity, is_table2_config, mape, paper_average, paper_cost,
    pearson_r,
};
pub use precomputed::{
    ClusterSaving, PaperComparison, PaperFigure1, PaperNumbers, PaperTable2, PaperTable2Row,
    PrecomputedRun, PriceYearResults, PriceYearRow, PriceYearStudy, TABLE2_PRESET,
};
pub use presets::{PRESETS, preset, preset_names};
pub use runner::{
    Experiment, ExpertCache, ExpertSchedule, LossCurve, NoSchedule, Progress, Record, SolvedWeek,
    Task, TaskOutput, TaskTimes, WeekSource, WorkTime,
};
pub use summary::{MethodSummary, Summary, WeekRow, saving, summarise};
pub use variants::{CALIBRATED, ScenarioVariant};

/// Why an experiment could not be configured, run or written.
#[derive(Debug, Error, PartialEq)]
pub enum ExperimentError {
    /// The configuration JSON could not be parsed; holds serde's message.
    #[error("experiment configuration: {0}")]
    Config(String),
    /// A configuration field has a value the protocol cannot run ([`ExperimentConfig::validate`]).
    #[error("experiment configuration: `{field}`: {message}")]
    Invalid {
        /// The field's name in [`ExperimentConfig`], e.g. `test_weeks`.
        field: &'static str,
        /// What is wrong with it, in words.
        message: String,
    },
    /// No preset has this name ([`preset_or_error`]).
    #[error("unknown preset {0:?}; known presets: {known}", known = preset_names().collect::<Vec<_>>().join(", "))]
    UnknownPreset(String),
    /// The expert has no controller that runs without a trained model (e.g. `expert = psc-ann`);
    /// holds the method's name.
    #[error("method {0} is not available in this build")]
    Unavailable(String),
    /// A week or building could not be built from the scenario data.
    #[error("scenario data: {0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// A controller or the simulator failed on a week.
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimError),
    /// The training rows of a week could not be recorded from the expert's schedule.
    #[error(transparent)]
    TrainingData(#[from] crate::imitation::ImitationError),
    /// A model was to be trained on fewer than 2 rows because every training week failed; holds
    /// the model's label.
    #[error("{0}: no training data (every training week failed)")]
    NoTrainingData(String),
    /// Training a model failed.
    #[error("{0}")]
    Learning(#[from] crate::learning::LearnError),
    /// Records or tables could not be written as CSV ([`to_csv`]).
    #[error("writing the results: {0}")]
    Output(String),
    /// The progress callback answered `Break` ([`Progress`]).
    #[error("the experiment was cancelled")]
    Cancelled,
}

/// Rows as CSV with a header from the field names (a flattened field's names in its place, e.g. a
/// record's [`crate::Outcome`]): how `records.csv` and `table2.csv` are written by the CLI and
/// downloaded from the app, so both have the same columns.
pub fn to_csv<T: serde::Serialize>(rows: &[T]) -> Result<String, ExperimentError> {
    let failed = |e: &dyn std::fmt::Display| ExperimentError::Output(e.to_string());
    let mut writer = csv::Writer::from_writer(Vec::new());
    for (i, row) in rows.iter().enumerate() {
        let cells = columns::columns(row).map_err(|e| failed(&e))?;
        if i == 0 {
            let names = cells.iter().map(|(name, _)| name.as_str());
            writer.write_record(names).map_err(|e| failed(&e))?;
        }
        let texts = cells.iter().map(|(_, text)| text.as_str());
        writer.write_record(texts).map_err(|e| failed(&e))?;
    }
    let bytes = writer.into_inner().map_err(|e| failed(&e))?;
    String::from_utf8(bytes).map_err(|e| failed(&e))
}

/// A preset by name, as a typed error when the name is unknown.
pub fn preset_or_error(name: &str) -> Result<ExperimentConfig, ExperimentError> {
    preset(name).ok_or_else(|| ExperimentError::UnknownPreset(name.to_string()))
}
