//! What can go wrong in the app, by where it comes from, so a page can say what failed and what
//! to do. The messages are the core's or the browser's, complete sentences a reader can act on;
//! the variant says which part of the app met them.

use thiserror::Error;

/// An error the app shows to its reader.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum AppError {
    /// A file or text the reader imported (week CSV, price export, parameters, a pinned run in a
    /// link) that cannot be read: the message names the line, column or field.
    #[error("{0}")]
    Import(String),
    /// A model file, chosen, stored or shipped, that cannot be used.
    #[error("{0}")]
    ModelFile(String),
    /// A form field holds what it cannot take; the message names the field.
    #[error("{0}")]
    Input(String),
    /// The core refused a week or a run: a scenario it cannot build, a simulation or training
    /// that fails on the given data.
    #[error("{0}")]
    Run(String),
    /// Local storage is full, disabled, or holds what this version cannot read.
    #[error("{0}")]
    Storage(String),
    /// A Web Worker could not start, or a message to or from it could not be read.
    #[error("{0}")]
    Worker(String),
    /// A file the app fetches (a shipped model) did not arrive.
    #[error(
        "its model could not be fetched from {url} ({why}); the other methods do not need it. \
         Reload the page to try again."
    )]
    Fetch { url: String, why: String },
    /// The precomputed results the app embeds (`paper_comparison.json`, `price_years.json`) do not
    /// fit this version's schema: they were written by another version of the writer.
    #[error("the precomputed results in {file} do not fit this version of the app ({why})")]
    Precomputed { file: &'static str, why: String },
    /// The browser refused to draw a chart or to save a download.
    #[error("{0}")]
    Browser(String),
}

/// One of the precomputed results the app embeds (`file`), read in the core's schema.
pub fn parse_precomputed<T: serde::de::DeserializeOwned>(
    file: &'static str,
    text: &str,
) -> Result<T, AppError> {
    serde_json::from_str(text).map_err(|e| AppError::Precomputed {
        file,
        why: e.to_string(),
    })
}

impl AppError {
    /// The core refused a run: any of its errors, in its words.
    pub fn run(e: impl std::fmt::Display) -> Self {
        AppError::Run(e.to_string())
    }
}

impl From<psc_core::scenario::ScenarioError> for AppError {
    fn from(e: psc_core::scenario::ScenarioError) -> Self {
        AppError::Run(e.to_string())
    }
}

impl From<psc_core::simulation::SimError> for AppError {
    fn from(e: psc_core::simulation::SimError) -> Self {
        AppError::Run(e.to_string())
    }
}

impl From<psc_core::learning::LearnError> for AppError {
    fn from(e: psc_core::learning::LearnError) -> Self {
        AppError::ModelFile(e.to_string())
    }
}

impl From<psc_core::import::ImportError> for AppError {
    fn from(e: psc_core::import::ImportError) -> Self {
        AppError::Import(e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fetch_failure_names_the_url_the_reason_and_the_remedy() {
        let e = AppError::Fetch {
            url: "models/psc-ann-c50.json".into(),
            why: "HTTP 404 Not Found".into(),
        };
        assert_eq!(
            e.to_string(),
            "its model could not be fetched from models/psc-ann-c50.json (HTTP 404 Not Found); \
             the other methods do not need it. Reload the page to try again."
        );
    }
}
