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

/// Which rule decided a slot's modulation (PSC-ML and model-predictive control).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// The model's proposal (or the plan) stood.
    Proposal,
    /// The proposal lay outside [0, 1] and was clipped.
    Clipped,
    /// Below half the minimum modulation: switched off.
    OffSmall,
    /// Between half the minimum and the minimum: lifted to the minimum.
    LiftedToMin,
    /// The storage would have fallen below T_min: heated.
    ComfortHeat,
    /// The storage would have risen above T_max: reduced or switched off.
    ComfortCool,
    /// A new start with the budget spent: kept off.
    StartBudget,
    /// A start beyond the budget that comfort demanded.
    StartBudgetOverridden,
}

/// Why a controller decided what it did in one slot: the inputs of its rule, as it used them
/// (docs/model.md §6). Fields a method does not have stay empty.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Explanation {
    /// PSC's price factor PF_t (PSC; a feature of PSC-ML).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub price_factor: Option<f64>,
    /// PSC's storage factor SF_t from T_{t−1} (PSC; a feature of PSC-ML).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub storage_factor: Option<f64>,
    /// The model's raw output (PSC-ML) or the planned modulation (model-predictive control),
    /// before the safety rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub proposal: Option<f64>,
    /// The rule that decided (PSC-ML, model-predictive control).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rule: Option<Rule>,
}

impl Rule {
    /// The rule that decided, from the overrule counts before and after one slot: comfort and the
    /// budget outrank the modulation rules, which outrank clipping.
    pub fn from_counts(before: &OverruleCounts, after: &OverruleCounts) -> Rule {
        let rose = |f: fn(&OverruleCounts) -> u32| f(after) > f(before);
        [
            (
                Rule::StartBudgetOverridden,
                rose(|c| c.start_budget_overridden),
            ),
            (Rule::ComfortHeat, rose(|c| c.comfort_heat)),
            (Rule::StartBudget, rose(|c| c.start_budget)),
            (Rule::ComfortCool, rose(|c| c.comfort_cool)),
            (Rule::LiftedToMin, rose(|c| c.lifted_to_min)),
            (Rule::OffSmall, rose(|c| c.off_small)),
            (Rule::Clipped, rose(|c| c.clipped)),
        ]
        .into_iter()
        .find_map(|(rule, fired)| fired.then_some(rule))
        .unwrap_or(Rule::Proposal)
    }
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

    /// Why it decided `decided` in the slot of `obs` (called right after [`Self::decide`] by
    /// [`crate::simulation::simulate_explained`] only, so control itself pays nothing for it).
    fn explain(&self, _obs: &Observation<'_>, _decided: f64) -> Explanation {
        Explanation::default()
    }
}

/// A fresh controller for a method that needs no model, with the default settings; `None` for
/// PSC-ML, which is built around a trained model ([`PscMl::new`]).
pub fn reference_controller(method: Method) -> Option<Box<dyn Controller>> {
    model_free_controller(method, &MpcSettings::default())
}

/// [`reference_controller`] with model-predictive control's settings (an experiment's or the
/// command line's): the one place that maps a method to its controller.
pub fn model_free_controller(method: Method, mpc: &MpcSettings) -> Option<Box<dyn Controller>> {
    match method {
        Method::Conventional => Some(Box::new(ConventionalControl::default())),
        Method::Psc => Some(Box::new(Psc)),
        Method::Optimal => Some(Box::new(OptimalControl::default())),
        Method::Mpc => Some(Box::new(Mpc::new(mpc.clone()))),
        Method::PscMl(_) | Method::Dagger(_) => None,
    }
}
