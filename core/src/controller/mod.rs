//! Controllers decide the heat pump's modulation slot by slot. Every method — conventional control,
//! PSC, optimal control and PSC-ML — implements [`Controller`] and runs in the same closed loop
//! ([`crate::simulation::simulate`]).

pub mod conventional;
pub mod optimal;
pub mod psc;
pub mod psc_ml;
pub mod schedule;

use crate::building::BuildingParams;
use crate::week::Week;
use std::collections::BTreeMap;
use thiserror::Error;

pub use conventional::ConventionalControl;
pub use optimal::OptimalControl;
pub use psc::{Psc, price_factor, storage_factor};
pub use schedule::Schedule;

/// What a controller may observe before deciding slot `slot`.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    pub slot: usize,
    /// Storage temperature at the end of the previous slot (the start temperature for slot 0).
    pub t_prev_c: f64,
    /// Whether the heat pump ran in the previous slot.
    pub running_prev: bool,
    /// Starts of the heat pump so far this week, before this slot.
    pub starts_so_far: u32,
    /// The week's data. Forecast-free controllers only read the current slot and the price window.
    pub week: &'a Week,
    pub params: &'a BuildingParams,
}

#[derive(Debug, Error, PartialEq)]
pub enum ControlError {
    #[error("the week cannot be controlled: {0}")]
    Infeasible(String),
    #[error("{0}")]
    Other(String),
}

pub trait Controller {
    /// Short machine name used in tables, CSV and JSON (`conventional`, `psc`, …).
    fn name(&self) -> &str;

    /// Called once before slot 0. Planning controllers (optimal control) do their work here;
    /// stateful ones reset.
    fn begin_week(&mut self, _week: &Week, _params: &BuildingParams) -> Result<(), ControlError> {
        Ok(())
    }

    /// The requested modulation for this slot; the simulator maps it to an admissible one.
    fn decide(&mut self, obs: &Observation<'_>) -> f64;

    /// Named numbers about the last week (solver bound and gap, overrule counts, …), copied into
    /// [`crate::simulation::Trajectory::diagnostics`].
    fn diagnostics(&self) -> BTreeMap<String, f64> {
        BTreeMap::new()
    }
}

/// The methods the CLI and the app can run by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    Conventional,
    Psc,
    Optimal,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::Conventional, Method::Psc, Method::Optimal];

    pub fn name(self) -> &'static str {
        match self {
            Method::Conventional => "conventional",
            Method::Psc => "psc",
            Method::Optimal => "optimal",
        }
    }

    pub fn parse(text: &str) -> Option<Method> {
        Self::ALL.into_iter().find(|m| m.name() == text.trim())
    }

    /// A fresh controller for this method.
    pub fn controller(self) -> Box<dyn Controller> {
        match self {
            Method::Conventional => Box::new(ConventionalControl::default()),
            Method::Psc => Box::new(Psc),
            Method::Optimal => Box::new(OptimalControl::default()),
        }
    }
}
