//! Controllers decide the heat pump's modulation slot by slot. Every method — conventional control,
//! PSC, optimal control and PSC-ML — implements [`Controller`] and runs in the same closed loop
//! ([`crate::simulation::simulate`]).

pub(crate) mod conventional;
pub(crate) mod forecast;
pub(crate) mod mpc;
pub(crate) mod optimal;
pub(crate) mod psc;
pub(crate) mod psc_ml;
pub(crate) mod schedule;

use crate::building::BuildingParams;
use crate::method::Method;
use crate::profile::Profile;
use crate::week::Week;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use conventional::{
    AS_CODED_HOLD_K, ConventionalControl, ConventionalRule, ConventionalSettings,
};
pub use mpc::{EndValue, Forecast, Horizon, Mpc, MpcSettings, PlannerReport, Replan, StartShare};
pub use optimal::{OptimalControl, OptimalReport, OptimalSettings};
pub use psc::{Psc, price_factor, psc_modulation, storage_factor};
pub use psc_ml::{OverruleCounts, PscMl, overrule, overrule_explained};
pub use schedule::Schedule;

/// What a controller may observe before deciding slot `slot`.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// The slot to decide, 0-based.
    pub slot: usize,
    /// Storage temperature at the end of the previous slot (the start temperature for slot 0).
    pub t_prev_c: f64,
    /// Whether the heat pump ran in the previous slot.
    pub running_prev: bool,
    /// Starts of the heat pump so far this week, before this slot.
    pub starts_so_far: u32,
    /// The week's data. Forecast-free controllers only read the current slot and the price window.
    pub week: &'a Week,
    /// The building's storage and heat pump, as the simulator applies them.
    pub params: &'a BuildingParams,
}

/// Why a controller could not control a week (raised in [`Controller::begin_week`]).
#[derive(Debug, Error, PartialEq)]
pub enum ControlError {
    /// No schedule keeps the comfort band and the start budget (optimal control with hard comfort,
    /// or when even soft comfort finds none).
    #[error("the week cannot be controlled: {0}")]
    Infeasible(String),
    /// The solver failed or its schedule failed the checks against the building's formulas
    /// (docs/model.md §9.3).
    #[error("{0}")]
    Other(String),
}

/// What a controller reports about the week it ran, copied into
/// [`crate::simulation::Trajectory::diagnostics`]: the solver's report for optimal control, the
/// overrule counts for PSC-ML, nothing for the others.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Optimal control's solver report: objective, bound, gap, soft comfort.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<OptimalReport>,
    /// How often PSC-ML's (or model-predictive control's) rules changed a proposal.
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
    /// What one more kWh of heat in the storage at the end of the slot is worth, € per kWh of
    /// heat: from the value function of the week's (optimal control) or the horizon's
    /// (model-predictive control) dynamic program at the state the slot ends in. Heating pays
    /// while it costs no more than this ([`Self::heat_cost_eur_per_kwh`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heat_value_eur_per_kwh: Option<f64>,
    /// What a kWh of heat costs in the slot, price ÷ COP, € per kWh of heat (optimal control and
    /// model-predictive control, beside [`Self::heat_value_eur_per_kwh`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heat_cost_eur_per_kwh: Option<f64>,
    /// The slot ends at a threshold of the value function: a little less heat would cost a step
    /// more later (a start, a run at the minimum modulation, the comfort floor or the end of the
    /// week), so the heat up to here was worth more than its price and
    /// [`Self::heat_value_eur_per_kwh`] is the value of heat above it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heat_threshold: Option<bool>,
}

impl Explanation {
    /// The two heat prices of a slot decided from value functions (optimal control and
    /// model-predictive control): the heat value at the state the slot ends in and what heating
    /// costs now. `values` are those of a period that starts at slot `first` of the week, with
    /// `starts_left` starts of its budget left before the slot.
    pub(crate) fn heat_prices(
        obs: &Observation<'_>,
        decided: f64,
        values: Option<&crate::milp::week_dp::ValueFunctions>,
        first: usize,
        starts_left: u32,
    ) -> Explanation {
        let p = obs.params;
        let (t_out, q) = (obs.week.t_out_c[obs.slot], obs.week.q_heat_w[obs.slot]);
        let x = p.admissible_modulation(decided);
        let t_end = p.next_temperature(obs.t_prev_c, x, t_out, q);
        let started = crate::building::is_start(obs.running_prev, x);
        let kwh_per_k = p.stored_heat_kwh(0.0, 1.0);
        let value = values.and_then(|v| {
            v.heat_value(
                obs.slot.checked_sub(first)?,
                t_end,
                starts_left.saturating_sub(u32::from(started)),
                x > 0.0,
            )
        });
        Explanation {
            heat_value_eur_per_kwh: value.map(|v| v.eur_per_k / kwh_per_k),
            heat_threshold: value.map(|v| v.threshold),
            heat_cost_eur_per_kwh: Some(obs.week.price_ct_kwh[obs.slot] / 100.0 / p.cop(t_out)),
            ..Explanation::default()
        }
    }
}

impl Rule {
    /// Every rule, in the order of the legends (the proposal first, then by how much it changed).
    pub const ALL: [Rule; 8] = [
        Rule::Proposal,
        Rule::Clipped,
        Rule::OffSmall,
        Rule::LiftedToMin,
        Rule::ComfortHeat,
        Rule::ComfortCool,
        Rule::StartBudget,
        Rule::StartBudgetOverridden,
    ];

    /// The rule in words, for legends and readouts.
    pub fn label(self) -> &'static str {
        match self {
            Rule::Proposal => "proposal stood",
            Rule::Clipped => "clipped to 0–100 %",
            Rule::OffSmall => "switched off as small",
            Rule::LiftedToMin => "lifted to the minimum",
            Rule::ComfortHeat => "comfort: heated",
            Rule::ComfortCool => "comfort: cooled",
            Rule::StartBudget => "start budget: kept off",
            Rule::StartBudgetOverridden => "start beyond the budget for comfort",
        }
    }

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

/// A control method in the closed loop: told the week before it starts, then asked for one
/// modulation per slot.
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
    model_free_controller(method, &MpcSettings::default(), Profile::Paper)
}

/// [`reference_controller`] with model-predictive control's settings (an experiment's or the
/// command line's) and a profile's rules: the one place that maps a method to its controller.
pub fn model_free_controller(
    method: Method,
    mpc: &MpcSettings,
    profile: Profile,
) -> Option<Box<dyn Controller>> {
    match method {
        Method::Conventional => Some(Box::new(ConventionalControl::new(profile.conventional()))),
        Method::Psc => Some(Box::new(Psc)),
        Method::Optimal => Some(Box::new(OptimalControl::default())),
        Method::Mpc => Some(Box::new(Mpc::new(mpc.clone()))),
        Method::PscMl(_) | Method::Dagger(_) => None,
    }
}
