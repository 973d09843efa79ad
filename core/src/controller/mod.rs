//! Controllers decide the heat pump's modulation slot by slot. Every method — conventional control,
//! PSC, optimal control and PSC-ML — implements [`Controller`] and runs in the same closed loop
//! ([`crate::simulation::simulate`]).

pub mod conventional;
pub mod mpc;
pub mod optimal;
pub mod psc;
pub mod psc_ml;
pub mod schedule;

use crate::building::BuildingParams;
use crate::method::Method;
use crate::week::Week;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use conventional::ConventionalControl;
pub use mpc::{Mpc, MpcSettings, PlannerReport};
pub use optimal::{OptimalControl, OptimalReport};
pub use psc::{Psc, price_factor, storage_factor};
pub use psc_ml::{OverruleCounts, PscMl};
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

/// What a controller reports about the week it ran, copied into
/// [`crate::simulation::Trajectory::diagnostics`]: the solver's report for optimal control, the
/// overrule counts for PSC-ML, nothing for the others.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<OptimalReport>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overrules: Option<OverruleCounts>,
    /// What model-predictive control's planner did (horizons solved, soft or failed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerReport>,
}

pub trait Controller {
    /// The method this controller implements: its name in tables, CSV and JSON.
    fn method(&self) -> Method;

    /// Called once before slot 0. Planning controllers (optimal control) do their work here;
    /// stateful ones reset.
    fn begin_week(&mut self, _week: &Week, _params: &BuildingParams) -> Result<(), ControlError> {
        Ok(())
    }

    /// The requested modulation for this slot; the simulator maps it to an admissible one.
    fn decide(&mut self, obs: &Observation<'_>) -> f64;

    /// What the controller has to say about the last week (solver report, overrule counts).
    fn diagnostics(&self) -> Diagnostics {
        Diagnostics::default()
    }
}

/// A fresh controller for a method that needs no model; `None` for PSC-ML, which is built around
/// a trained model ([`PscMl::new`]).
pub fn reference_controller(method: Method) -> Option<Box<dyn Controller>> {
    match method {
        Method::Conventional => Some(Box::new(ConventionalControl::default())),
        Method::Psc => Some(Box::new(Psc)),
        Method::Optimal => Some(Box::new(OptimalControl::default())),
        Method::Mpc => Some(Box::new(Mpc::default())),
        Method::PscMl(_) | Method::Dagger(_) => None,
    }
}
