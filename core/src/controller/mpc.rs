//! Model-predictive control with day-ahead knowledge (docs/model.md §9.5): a controller that knows
//! only what a real one knows. Day-ahead prices for day D+1 are published at 13:00 on day D, so at
//! any slot the controller knows the prices to the end of today or, from 13:00 on, of tomorrow.
//! Each publication is an information update: the controller issues its forecasts of the outside
//! temperature and the heat demand over the new horizon, fixes the horizon's share of the start
//! budget and the value of the heat left at its end, and solves the horizon exactly with the
//! week's dynamic program (from the storage temperature and on/off state it is in).
//!
//! Between two updates nothing the plan knows changes, so the plan's value functions are the
//! optimal policy for every state: by default ([`Replan::OnNewInformation`]) the controller acts
//! on them at the measured state and solves again only when new information arrives or the state
//! leaves what the plan covers; the same decisions as solving every slot, at a fraction of the
//! solves.
//!
//! The end of each horizon is valued like the `valued` end of the week: the heat left in the
//! storage is worth the horizon's mean price divided by its mean COP (or, with
//! [`EndValue::Outlook`], its marginal value in a plan over the rest of the week), or the plan
//! would empty the storage every evening. The forecasts are in [`super::forecast`]. The horizon that reaches the end of the week ends as the week does
//! (free, valued or as started). Forecasts can be wrong, so every decision passes PSC-ML's safety
//! rules ([`super::psc_ml::overrule`]): comfort first, then the start budget.

use super::forecast;
use super::psc_ml::{OverruleCounts, overrule, overrule_explained};
use super::{Controller, Diagnostics, Explanation, Observation, Rule};
use crate::building::{BuildingParams, EndOfWeek};
use crate::method::Method;
use crate::milp::Status;
use crate::milp::week::{WeekCoefficients, WeekOptions};
use crate::milp::week_dp::{self, ValueFunctions};
use crate::week::{SLOTS_PER_DAY, Week};
use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

/// Half the span of storage temperature over which the outlook's marginal value of heat is taken, K.
const OUTLOOK_SPAN_K: f64 = 0.5;

/// How far a planned temperature may lie outside the band by the solver's rounding, K.
const BAND_TOL_K: f64 = 1e-6;

/// What the controller assumes about the outside temperature and the heat demand ahead, issued at
/// each information update (slot `τ`); every forecast gives slot `τ` itself its measured values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Forecast {
    /// The actual values: an upper bound on what forecasting can give.
    Perfect,
    /// A slot `u` gets the value of the same slot of the previous day (of two days before for
    /// slots more than a day after `τ`); the value at `τ` where the week has no earlier day.
    /// Needs no model, and is what a forecast has to beat.
    Persistence,
    /// Outside temperature by persistence; demand from a least-squares regression on the outside
    /// temperature and the time of day fitted to the week's slots seen so far (persistence until
    /// a day has been seen).
    Regression,
    /// Outside temperature from a day-ahead weather forecast (the actual weather with seeded
    /// errors of `t_out_rmse_k` 24 h ahead, growing with the lead time); demand from the
    /// regression on that forecast. The default: the closest to perfect forecasts on
    /// `figure1-mpc` (docs/results.md).
    #[default]
    DayAhead,
}

impl Forecast {
    /// Every forecast, in the order of help texts and tables.
    pub const ALL: [Forecast; 4] = [
        Forecast::Persistence,
        Forecast::Regression,
        Forecast::DayAhead,
        Forecast::Perfect,
    ];

    /// The name in configs and on the command line (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            Forecast::Perfect => "perfect",
            Forecast::Persistence => "persistence",
            Forecast::Regression => "regression",
            Forecast::DayAhead => "day-ahead",
        }
    }
}

impl fmt::Display for Forecast {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

/// What the heat left in the storage at the end of a horizon (before the end of the week) is worth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndValue {
    /// The horizon's mean price ÷ its mean COP (times the storage's capacity).
    #[default]
    MeanPrice,
    /// The marginal value of stored heat at the horizon's end in the dynamic program's outlook
    /// over the rest of the week (the horizon, then the last published day's prices repeated).
    Outlook,
}

impl EndValue {
    /// Every end value, in the order of help texts and tables.
    pub const ALL: [EndValue; 2] = [EndValue::MeanPrice, EndValue::Outlook];

    /// The name in configs and on the command line (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            EndValue::MeanPrice => "mean-price",
            EndValue::Outlook => "outlook",
        }
    }
}

impl fmt::Display for EndValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

/// How the starts left in the week are shared out to a horizon (before the end of the week).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartShare {
    /// Pro rata of the time left, rounded up.
    #[default]
    ProRata,
    /// The starts that the dynamic program's outlook over the rest of the week (see
    /// [`EndValue::Outlook`]) places in the horizon, with all the starts left.
    Outlook,
}

impl StartShare {
    /// Every start share, in the order of help texts and tables.
    pub const ALL: [StartShare; 2] = [StartShare::ProRata, StartShare::Outlook];

    /// The name in configs and on the command line (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            StartShare::ProRata => "pro-rata",
            StartShare::Outlook => "outlook",
        }
    }
}

impl fmt::Display for StartShare {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

/// How far the controller plans.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Horizon {
    /// To the last slot whose day-ahead price is published.
    #[default]
    DayAhead,
    /// To the end of the week, with all its prices known (an oracle; with perfect forecasts this
    /// is optimal control).
    Week,
}

/// When the controller solves its horizon again. Every policy solves when information arrives
/// (new prices and, with them, new forecasts); they differ in what they do in between.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Replan {
    /// Acts on the last plan's value functions at the measured state, and solves again only when
    /// the state leaves what they cover (no feasible decision from its temperature, a policy
    /// that would not keep the plan's starts left, a plan with soft comfort or none): the
    /// decisions of `every-slot` at a few solves a week.
    #[default]
    OnNewInformation,
    /// Every slot, from the state the storage is really in (forecast errors are corrected at once).
    EverySlot,
    /// Every full hour (every other slot); the plan's schedule in between.
    Hourly,
    /// Only when new prices arrive (13:00) or the plan runs out; the plan's schedule in between.
    NewPrices,
}

impl Replan {
    /// Every policy, in the order of help texts and tables.
    pub const ALL: [Replan; 4] = [
        Replan::OnNewInformation,
        Replan::EverySlot,
        Replan::Hourly,
        Replan::NewPrices,
    ];

    /// The name in configs and on the command line (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            Replan::OnNewInformation => "on-new-information",
            Replan::EverySlot => "every-slot",
            Replan::Hourly => "hourly",
            Replan::NewPrices => "new-prices",
        }
    }
}

impl fmt::Display for Replan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

/// Model-predictive control's settings (docs/model.md §9.5), in experiment configs and on the
/// command line; fields left out take the defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcSettings {
    /// How the outside temperature and the demand ahead are forecast (day-ahead).
    pub forecast: Forecast,
    /// How far each plan reaches (to the last published day-ahead price).
    pub horizon: Horizon,
    /// When a new plan is made (on new information).
    pub replan: Replan,
    /// Slot of the day from which tomorrow's prices are known (26 = 13:00).
    pub prices_known_from_slot: usize,
    /// Penalty of the soft-comfort re-solve when a horizon has no plan within the band, € per K·h.
    pub soft_comfort_eur_per_kh: f64,
    /// `day-ahead` forecast: RMSE of the outside temperature forecast 24 h ahead, K (1.2; half of
    /// it for the next slot, growing linearly with the lead time).
    pub t_out_rmse_k: f64,
    /// `day-ahead` forecast: the seed of its errors, mixed with the week's own weather and the slot
    /// of issue (0).
    pub forecast_seed: u64,
    /// The value of the heat left at a horizon's end (mean price ÷ mean COP).
    pub end_value: EndValue,
    /// How the start budget is shared out to the horizons (pro rata).
    pub start_share: StartShare,
}

impl Default for MpcSettings {
    fn default() -> Self {
        Self {
            forecast: Forecast::default(),
            horizon: Horizon::default(),
            replan: Replan::default(),
            prices_known_from_slot: 26,
            soft_comfort_eur_per_kh: 100.0,
            t_out_rmse_k: 1.2,
            forecast_seed: 0,
            end_value: EndValue::default(),
            start_share: StartShare::default(),
        }
    }
}

/// An mpc setting no controller can run with, named as in configs.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MpcSettingsError {
    /// Tomorrow's prices must be published within the day.
    #[error(
        "mpc setting prices_known_from_slot = {0}: expected a slot of the day, 0–{max}",
        max = SLOTS_PER_DAY - 1
    )]
    PricesKnownFromSlot(usize),
    /// A negative or non-finite penalty would reward leaving the band or break the solver.
    #[error("mpc setting soft_comfort_eur_per_kh = {0}: expected a finite penalty ≥ 0 € per K·h")]
    SoftComfort(f64),
    /// A negative or non-finite forecast error has no meaning.
    #[error("mpc setting t_out_rmse_k = {0}: expected a finite RMSE ≥ 0 K")]
    TOutRmse(f64),
}

impl MpcSettings {
    /// Rejects settings no controller can run with (every reader of settings calls it: the CLI,
    /// experiment configs and [`Mpc`] itself at the start of a week).
    pub fn validate(&self) -> Result<(), MpcSettingsError> {
        if self.prices_known_from_slot >= SLOTS_PER_DAY {
            return Err(MpcSettingsError::PricesKnownFromSlot(
                self.prices_known_from_slot,
            ));
        }
        let k = self.soft_comfort_eur_per_kh;
        if !k.is_finite() || k < 0.0 {
            return Err(MpcSettingsError::SoftComfort(k));
        }
        let rmse = self.t_out_rmse_k;
        if !rmse.is_finite() || rmse < 0.0 {
            return Err(MpcSettingsError::TOutRmse(rmse));
        }
        Ok(())
    }
}

/// What the planner did in the last week.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannerReport {
    /// Horizons solved.
    pub solves: u32,
    /// Horizons that had no plan within the comfort band and were solved with soft comfort.
    pub soft_solves: u32,
    /// Horizons without any plan (the safety rules alone decided until the next solve).
    pub failed_solves: u32,
}

/// What the controller knew at its last information update, fixed until the next one: every
/// plan until then solves (a tail of) the same horizon, so they all share one policy.
#[derive(Clone, Debug)]
struct Information {
    /// The slot of the update.
    issued: usize,
    /// Prices and the forecasts issued at the update for slots `issued..issued + slots`.
    horizon: Week,
    /// The horizon's share of the week's start budget.
    budget: u32,
    /// The week's starts before the update.
    starts_before: u32,
    /// The value of heat left at the horizon's end, € per K.
    end_charge_eur_per_k: f64,
    /// The horizon ends the week `as-started`: the lowest end temperature.
    end_min_c: Option<f64>,
}

/// What the outlook over the rest of the week gives the horizon.
#[derive(Clone, Copy, Debug)]
struct Outlook {
    /// Starts it places in the horizon.
    starts: u32,
    /// Marginal value of stored heat at the horizon's end, € per K.
    end_charge_eur_per_k: f64,
}

impl Information {
    fn end(&self) -> usize {
        self.issued + self.horizon.slots()
    }
}

/// Model-predictive control: plans the horizon of known prices with forecasts, applies the
/// plan's decision through PSC-ML's safety rules and re-plans.
#[derive(Clone, Debug, Default)]
pub struct Mpc {
    /// Forecast, horizon and re-planning.
    pub settings: MpcSettings,
    /// What the last information update fixed (`None` before the week's first slot).
    info: Option<Information>,
    /// The last plan's schedule and the slot it starts at.
    plan: Vec<f64>,
    plan_start: usize,
    /// The value functions of the last plan (`None` without a plan), whether it needed soft
    /// comfort, its start budget and the week's starts when it was made.
    plan_values: Option<ValueFunctions>,
    plan_soft: bool,
    plan_budget: u32,
    plan_starts_before: u32,
    /// The slot and proposal of the last decision (for the explanations).
    proposed: Option<(usize, f64)>,
    counts: OverruleCounts,
    report: PlannerReport,
}

impl Mpc {
    /// A controller with these settings and no plan yet.
    pub fn new(settings: MpcSettings) -> Self {
        Self {
            settings,
            ..Self::default()
        }
    }

    /// The end (exclusive) of what is known at slot `t` of an `n`-slot period that starts at
    /// midnight.
    pub fn known_end(&self, t: usize, n: usize) -> usize {
        match self.settings.horizon {
            Horizon::Week => n,
            Horizon::DayAhead => {
                let day = t / SLOTS_PER_DAY;
                let published = t % SLOTS_PER_DAY >= self.settings.prices_known_from_slot;
                (SLOTS_PER_DAY * (day + 1 + usize::from(published))).min(n)
            }
        }
    }

    /// The forecasts of the outside temperature and the demand issued at slot `t` for the slots
    /// `t..` to the end of the week.
    fn forecasts(&self, week: &Week, t: usize) -> (Vec<f64>, Vec<f64>) {
        let n = week.slots();
        let persist = |series: &[f64]| -> Vec<f64> {
            (t..n)
                .map(|u| forecast::persistence(series, t, u))
                .collect()
        };
        // The demand regressed on a temperature forecast, by persistence without a model yet.
        let regressed = |t_out: &[f64]| -> Vec<f64> {
            let seen = t + 1;
            match forecast::DemandModel::fit(&week.t_out_c[..seen], &week.q_heat_w[..seen]) {
                Some(model) => (t..n)
                    .zip(t_out)
                    .map(|(u, &temp)| {
                        if u == t {
                            week.q_heat_w[t]
                        } else {
                            model.predict(temp, u)
                        }
                    })
                    .collect(),
                None => persist(&week.q_heat_w),
            }
        };
        match self.settings.forecast {
            Forecast::Perfect => (week.t_out_c[t..].to_vec(), week.q_heat_w[t..].to_vec()),
            Forecast::Persistence => (persist(&week.t_out_c), persist(&week.q_heat_w)),
            Forecast::Regression => {
                let t_out = persist(&week.t_out_c);
                let q = regressed(&t_out);
                (t_out, q)
            }
            Forecast::DayAhead => {
                let weather = week.t_out_c.iter().map(|v| v.to_bits());
                let seed = forecast::mix(
                    [self.settings.forecast_seed, t as u64]
                        .into_iter()
                        .chain(weather),
                );
                let errors = forecast::day_ahead_errors(seed, n - t, self.settings.t_out_rmse_k);
                let t_out: Vec<f64> = week.t_out_c[t..]
                    .iter()
                    .zip(&errors)
                    .map(|(v, e)| v + e)
                    .collect();
                let q = regressed(&t_out);
                (t_out, q)
            }
        }
    }

    /// The outlook at slot `t` over the rest of the week: the horizon `t..end` with its known
    /// prices, then the last published day's prices repeated, with the forecasts `t_out`, `q`
    /// (slots `t..`), solved from the observed state with all the starts left and the week's own
    /// end. `None` when it has no plan within the band.
    fn outlook(
        &self,
        obs: &Observation<'_>,
        end: usize,
        t_out: &[f64],
        q: &[f64],
    ) -> Option<Outlook> {
        let (week, params, t) = (obs.week, obs.params, obs.slot);
        let n = week.slots();
        let price = (t..n)
            .map(|u| {
                let source = if u < end {
                    u
                } else {
                    u - SLOTS_PER_DAY * ((u - end) / SLOTS_PER_DAY + 1)
                };
                week.price_ct_kwh[source]
            })
            .collect();
        let rest = Week {
            price_ct_kwh: price,
            t_out_c: t_out.to_vec(),
            q_heat_w: q.to_vec(),
            p_el_w: vec![0.0; n - t],
        };
        let left = params.max_starts.saturating_sub(obs.starts_so_far);
        let local = BuildingParams {
            t_start_c: obs.t_prev_c,
            max_starts: left,
            ..params.clone()
        };
        let mut coef = WeekCoefficients::new(&rest, &local);
        coef.running_at_start = obs.running_prev;
        coef.end_min_c = (params.end_of_week == EndOfWeek::AsStarted).then_some(params.t_start_c);
        coef.end_charge_eur_per_k = params.end_charge_eur_per_k(&week.price_ct_kwh, &week.t_out_c);
        let (result, values) = week_dp::solve_with_values(&coef, &WeekOptions::default());
        if result.status != Status::Optimal {
            return None;
        }
        let values = values?;
        let h = end - t;
        let (mut temp, mut running, mut starts) = (obs.t_prev_c, obs.running_prev, 0u32);
        for (i, &x) in result.schedule[..h].iter().enumerate() {
            starts += u32::from(x > 0.0 && !running);
            running = x > 0.0;
            temp += coef.gain_k[i] * x - coef.drop_k[i];
        }
        // The heat's value: the drop of the cost-to-go per K over ±OUTLOOK_SPAN_K around the
        // planned end temperature (one-sided at the band's edges); the slope at that state itself
        // would be the one from below or above a kink where the plan typically ends.
        let r = left.saturating_sub(starts);
        let cost = |x: f64| {
            values
                .cost_to_go(h - 1, x, r, running)
                .filter(|v| v.is_finite())
        };
        let d = OUTLOOK_SPAN_K;
        let value = [(temp - d, temp + d), (temp, temp + d), (temp - d, temp)]
            .into_iter()
            .find_map(|(a, b)| Some((cost(a)? - cost(b)?) / (b - a)))?;
        Some(Outlook {
            starts,
            end_charge_eur_per_k: value.max(0.0),
        })
    }

    /// The information update at slot `t`: prices to `end`, the forecasts, the horizon's share of
    /// the start budget and the value of its end.
    fn inform(&mut self, obs: &Observation<'_>, end: usize) {
        let (week, params, t) = (obs.week, obs.params, obs.slot);
        let n = week.slots();
        let (t_out, q) = self.forecasts(week, t);
        let horizon = Week {
            price_ct_kwh: week.price_ct_kwh[t..end].to_vec(),
            t_out_c: t_out[..end - t].to_vec(),
            q_heat_w: q[..end - t].to_vec(),
            // The household's electricity does not depend on the decisions.
            p_el_w: vec![0.0; end - t],
        };
        let reaches_end = end == n;
        let left = params.max_starts.saturating_sub(obs.starts_so_far);
        let (budget, end_charge_eur_per_k) = if reaches_end {
            // The week's own end: T_end ≥ the week's start, or its charge per K.
            (
                left,
                params.end_charge_eur_per_k(&week.price_ct_kwh, &week.t_out_c),
            )
        } else {
            let valued = BuildingParams {
                end_of_week: EndOfWeek::Valued,
                ..params.clone()
            };
            let uses_outlook = self.settings.end_value == EndValue::Outlook
                || self.settings.start_share == StartShare::Outlook;
            let outlook = uses_outlook
                .then(|| self.outlook(obs, end, &t_out, &q))
                .flatten();
            // Pro rata of what is left of the week, rounded up (the last horizon gets the rest).
            let pro_rata = (u64::from(left) * (end - t) as u64).div_ceil((n - t) as u64) as u32;
            let budget = match (self.settings.start_share, &outlook) {
                (StartShare::Outlook, Some(o)) => o.starts,
                _ => pro_rata,
            };
            let charge = match (self.settings.end_value, &outlook) {
                (EndValue::Outlook, Some(o)) => o.end_charge_eur_per_k,
                _ => valued.end_charge_eur_per_k(&horizon.price_ct_kwh, &horizon.t_out_c),
            };
            (budget, charge)
        };
        let as_started = reaches_end && params.end_of_week == EndOfWeek::AsStarted;
        self.info = Some(Information {
            issued: t,
            horizon,
            budget: budget.min(left),
            starts_before: obs.starts_so_far,
            end_charge_eur_per_k,
            end_min_c: as_started.then_some(params.t_start_c),
        });
    }

    /// Solves what is left of the informed horizon from the observed state, with what is left of
    /// its start budget.
    fn plan(&mut self, obs: &Observation<'_>) {
        let Some(info) = &self.info else { return };
        let (params, t) = (obs.params, obs.slot);
        let from = t - info.issued;
        let h = &info.horizon;
        let rest = Week {
            price_ct_kwh: h.price_ct_kwh[from..].to_vec(),
            t_out_c: h.t_out_c[from..].to_vec(),
            q_heat_w: h.q_heat_w[from..].to_vec(),
            p_el_w: h.p_el_w[from..].to_vec(),
        };
        let used = obs.starts_so_far.saturating_sub(info.starts_before);
        let left = params.max_starts.saturating_sub(obs.starts_so_far);
        let local = BuildingParams {
            t_start_c: obs.t_prev_c,
            max_starts: info.budget.saturating_sub(used).min(left),
            ..params.clone()
        };
        let mut coef = WeekCoefficients::new(&rest, &local);
        coef.running_at_start = obs.running_prev;
        coef.end_min_c = info.end_min_c;
        coef.end_charge_eur_per_k = info.end_charge_eur_per_k;
        self.report.solves += 1;
        let (mut result, mut values) = week_dp::solve_with_values(&coef, &WeekOptions::default());
        self.plan_soft = result.status != Status::Optimal;
        if self.plan_soft {
            self.report.soft_solves += 1;
            let soft = WeekOptions {
                soft_comfort_eur_per_kh: Some(self.settings.soft_comfort_eur_per_kh),
                ..WeekOptions::default()
            };
            (result, values) = week_dp::solve_with_values(&coef, &soft);
        }
        if result.status == Status::Optimal {
            self.plan = result.schedule;
            self.plan_values = values;
        } else {
            self.report.failed_solves += 1;
            self.plan = vec![0.0; rest.slots()];
            self.plan_values = None;
        }
        self.plan_budget = local.max_starts;
        self.plan_starts_before = obs.starts_so_far;
        self.plan_start = t;
    }

    /// The last plan's policy at the observed state: `None` where it does not cover the state (a
    /// plan with soft comfort or none, a slot past it, a temperature from which it has no
    /// feasible decision, or one whose policy is not optimal with the plan's starts left), and
    /// the controller solves again.
    fn follow(&self, obs: &Observation<'_>) -> Option<f64> {
        let values = self.plan_values.as_ref().filter(|_| !self.plan_soft)?;
        let slot = obs.slot.checked_sub(self.plan_start)?;
        let used = obs.starts_so_far.checked_sub(self.plan_starts_before)?;
        let left = self.plan_budget.checked_sub(used)?;
        let x = values.decide(slot, obs.t_prev_c, left, obs.running_prev)?;
        values
            .optimal_with_starts_left(slot, obs.t_prev_c, left, obs.running_prev)
            .then_some(x)
    }

    /// The last plan's schedule at slot `t` (off past its end).
    fn scheduled(&self, t: usize) -> f64 {
        t.checked_sub(self.plan_start)
            .and_then(|i| self.plan.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// Whether a schedule-following policy solves again at slot `t` of informed slots.
    fn needs_plan(&self, t: usize) -> bool {
        let ran_out = t < self.plan_start || t >= self.plan_start + self.plan.len();
        ran_out
            || match self.settings.replan {
                Replan::EverySlot | Replan::OnNewInformation => true,
                Replan::Hourly => t.is_multiple_of(2),
                Replan::NewPrices => false,
            }
    }

    /// What the planner did in the last week (also in [`Controller::diagnostics`]).
    pub fn report(&self) -> PlannerReport {
        self.report
    }
}

impl Controller for Mpc {
    fn method(&self) -> Method {
        Method::Mpc
    }

    fn begin_week(
        &mut self,
        _week: &Week,
        _params: &BuildingParams,
    ) -> Result<(), super::ControlError> {
        self.settings
            .validate()
            .map_err(|e| super::ControlError::Other(e.to_string()))?;
        self.info = None;
        self.plan.clear();
        self.plan_start = 0;
        self.plan_values = None;
        self.plan_soft = false;
        self.proposed = None;
        self.counts = OverruleCounts::default();
        self.report = PlannerReport::default();
        Ok(())
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        let t = obs.slot;
        let end = self.known_end(t, obs.week.slots());
        let informed = self
            .info
            .as_ref()
            .is_some_and(|i| i.issued <= t && i.end() == end);
        if !informed {
            self.inform(obs, end);
        }
        let planned = if self.settings.replan == Replan::OnNewInformation {
            let kept = if informed { self.follow(obs) } else { None };
            match kept {
                Some(x) => x,
                None => {
                    self.plan(obs);
                    self.follow(obs).unwrap_or_else(|| self.scheduled(t))
                }
            }
        } else {
            if !informed || self.needs_plan(t) {
                self.plan(obs);
            }
            self.scheduled(t)
        };
        self.proposed = Some((t, planned));
        if plan_stands(obs, planned) {
            return planned;
        }
        overrule(planned, obs, &mut self.counts)
    }

    fn diagnostics(&self) -> Diagnostics {
        Diagnostics {
            overrules: Some(self.counts),
            planner: Some(self.report),
            ..Diagnostics::default()
        }
    }

    /// The plan's proposal and the rule, and the marginal value of stored heat from the plan's
    /// own value functions (the horizon's, with its end valued) beside what heating costs.
    fn explain(&self, obs: &Observation<'_>, decided: f64) -> Explanation {
        let planned = match self.proposed {
            Some((slot, x)) if slot == obs.slot => Some(x),
            _ => self
                .plan
                .get(obs.slot.wrapping_sub(self.plan_start))
                .copied(),
        };
        let rule = planned.map(|x| {
            if plan_stands(obs, x) {
                Rule::Proposal
            } else {
                overrule_explained(x, obs).1
            }
        });
        let used = obs.starts_so_far.saturating_sub(self.plan_starts_before);
        Explanation {
            proposal: planned,
            rule,
            ..Explanation::heat_prices(
                obs,
                decided,
                self.plan_values.as_ref(),
                self.plan_start,
                self.plan_budget.saturating_sub(used),
            )
        }
    }
}
/// A plan that keeps the band (up to the solver's rounding) and the budget stands; the safety
/// rules act only where a forecast error would break one of them.
fn plan_stands(obs: &Observation<'_>, planned: f64) -> bool {
    let p = obs.params;
    let (t_out, q) = (obs.week.t_out_c[obs.slot], obs.week.q_heat_w[obs.slot]);
    let next = p.next_temperature(obs.t_prev_c, planned, t_out, q);
    let in_band = (p.t_min_c - BAND_TOL_K..=p.t_max_c + BAND_TOL_K).contains(&next);
    let new_start = planned > 0.0 && !obs.running_prev;
    in_band && !(new_start && obs.starts_so_far >= p.max_starts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::OptimalControl;
    use crate::simulation::simulate;

    /// Four days with a daily price cycle and a cold spell, starting at midnight.
    fn week() -> Week {
        let n = 4 * SLOTS_PER_DAY;
        let t_out: Vec<f64> = (0..n)
            .map(|t| 2.0 - 4.0 * (t as f64 / n as f64) + 3.0 * (t as f64 * 0.13).sin())
            .collect();
        let q = t_out.iter().map(|t| 700.0 * (20.0 - t)).collect();
        let price = (0..n + 47)
            .map(|t| 30.0 + 12.0 * (t as f64 * std::f64::consts::TAU / 48.0).cos())
            .collect();
        Week {
            price_ct_kwh: price,
            t_out_c: t_out,
            q_heat_w: q,
            p_el_w: vec![1_500.0; n],
        }
        .checked()
        .unwrap()
    }

    #[test]
    fn the_horizon_follows_the_day_ahead_auction() {
        let mpc = Mpc::default();
        let n = 7 * SLOTS_PER_DAY;
        assert_eq!(mpc.known_end(0, n), 48);
        assert_eq!(mpc.known_end(25, n), 48);
        assert_eq!(mpc.known_end(26, n), 96); // 13:00: tomorrow's prices are out
        assert_eq!(mpc.known_end(47, n), 96);
        assert_eq!(mpc.known_end(48, n), 96);
        assert_eq!(mpc.known_end(6 * 48 + 30, n), n); // the week ends first
    }

    #[test]
    fn with_perfect_forecasts_over_the_whole_week_it_is_optimal_control() {
        let week = week();
        for end_of_week in EndOfWeek::ALL {
            let params = BuildingParams {
                max_starts: 6,
                end_of_week,
                ..BuildingParams::default()
            };
            let optimal = simulate(&week, &params, &mut OptimalControl::default()).unwrap();
            for replan in [Replan::EverySlot, Replan::NewPrices] {
                let mut mpc = Mpc::new(MpcSettings {
                    forecast: Forecast::Perfect,
                    horizon: Horizon::Week,
                    replan,
                    ..MpcSettings::default()
                });
                let traj = simulate(&week, &params, &mut mpc).unwrap();
                assert!(
                    (traj.total_cost_eur - optimal.total_cost_eur).abs()
                        < 1e-6 * optimal.total_cost_eur,
                    "{end_of_week:?} {replan:?}: mpc {} vs optimal {}",
                    traj.total_cost_eur,
                    optimal.total_cost_eur
                );
                assert!(traj.starts <= params.max_starts);
                assert_eq!(mpc.report().failed_solves, 0);
            }
        }
    }

    #[test]
    fn day_ahead_control_keeps_comfort_and_the_budget_and_never_beats_optimal() {
        let week = week();
        let params = BuildingParams {
            max_starts: 8,
            ..BuildingParams::default()
        };
        let optimal = simulate(&week, &params, &mut OptimalControl::default()).unwrap();
        for forecast in Forecast::ALL {
            let mut mpc = Mpc::new(MpcSettings {
                forecast,
                replan: Replan::EverySlot,
                ..MpcSettings::default()
            });
            let traj = simulate(&week, &params, &mut mpc).unwrap();
            assert!(
                traj.comfort_kh < 1e-9,
                "{forecast:?}: {} K·h",
                traj.comfort_kh
            );
            assert!(
                traj.starts <= params.max_starts,
                "{forecast:?}: {}",
                traj.starts
            );
            assert!(traj.total_cost_eur >= optimal.total_cost_eur - 1e-9);
            assert_eq!(mpc.report().solves as usize, week.slots());
        }
    }

    /// The four days' information updates: the start of the week and 13:00 of the first three
    /// days (on the last day the horizon already reaches the end).
    const UPDATES: u32 = 4;

    #[test]
    fn acting_on_the_stored_policy_decides_as_solving_every_slot() {
        let week = week();
        for (max_starts, forecast) in [
            (8, Forecast::Perfect),
            (3, Forecast::Perfect),
            (8, Forecast::Persistence),
        ] {
            let params = BuildingParams {
                max_starts,
                ..BuildingParams::default()
            };
            let run = |replan| {
                let mut mpc = Mpc::new(MpcSettings {
                    forecast,
                    replan,
                    ..MpcSettings::default()
                });
                (simulate(&week, &params, &mut mpc).unwrap(), mpc.report())
            };
            let (every, every_report) = run(Replan::EverySlot);
            let (kept, kept_report) = run(Replan::OnNewInformation);
            let label = format!("{max_starts} starts, {forecast:?}");
            assert_eq!(every_report.solves as usize, week.slots(), "{label}");
            assert!(
                kept_report.solves >= UPDATES && kept_report.solves < every_report.solves / 4,
                "{label}: {kept_report:?}"
            );
            let rel = (kept.total_cost_eur - every.total_cost_eur).abs() / every.total_cost_eur;
            assert!(
                rel < 1e-9,
                "{label}: {} vs {}",
                kept.total_cost_eur,
                every.total_cost_eur
            );
            assert_eq!(kept.starts, every.starts, "{label}");
            for (t, (a, b)) in kept.modulation.iter().zip(&every.modulation).enumerate() {
                assert!((a - b).abs() <= 1e-9, "{label}: slot {t}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn with_perfect_forecasts_it_solves_once_per_update() {
        let week = week();
        let mut mpc = Mpc::new(MpcSettings {
            forecast: Forecast::Perfect,
            ..MpcSettings::default()
        });
        simulate(&week, &BuildingParams::default(), &mut mpc).unwrap();
        assert_eq!(mpc.report().solves, UPDATES);
    }

    #[test]
    fn a_persistence_forecast_is_fixed_until_the_next_update() {
        let mut mpc = Mpc::new(MpcSettings {
            forecast: Forecast::Persistence,
            ..MpcSettings::default()
        });
        let week = week();
        let params = BuildingParams::default();
        let obs = |slot| Observation {
            slot,
            t_prev_c: params.t_start_c,
            running_prev: false,
            starts_so_far: 0,
            week: &week,
            params: &params,
        };
        // Issued at 16:00 of day 1, after tomorrow's prices: to the end of day 2.
        mpc.inform(&obs(80), mpc.known_end(80, week.slots()));
        let info = mpc.info.clone().unwrap();
        assert_eq!((info.issued, info.end()), (80, 144));
        // Slot 81 is forecast from slot 33 of the day before, slot 129 from two days before.
        assert_eq!(info.horizon.t_out_c[0], week.t_out_c[80]);
        assert_eq!(info.horizon.t_out_c[1], week.t_out_c[33]);
        assert_eq!(info.horizon.q_heat_w[48], week.q_heat_w[80]);
        assert_eq!(info.horizon.q_heat_w[49], week.q_heat_w[33]);
        // The next slot acts on the same forecast (no update until 13:00 of day 2).
        mpc.decide(&obs(81));
        let now = mpc.info.as_ref().unwrap();
        assert_eq!(now.issued, 80);
        assert_eq!(now.horizon.t_out_c, info.horizon.t_out_c);
        assert_eq!(mpc.report().solves, 1);
    }

    #[test]
    fn the_start_budget_is_fixed_per_update_and_tracked_against_the_plan() {
        let week = week();
        let params = BuildingParams {
            max_starts: 2,
            ..BuildingParams::default()
        };
        for replan in Replan::ALL {
            let mut mpc = Mpc::new(MpcSettings {
                forecast: Forecast::Perfect,
                replan,
                ..MpcSettings::default()
            });
            let traj = simulate(&week, &params, &mut mpc).unwrap();
            assert!(traj.starts <= 2, "{replan}: {} starts", traj.starts);
            assert_eq!(mpc.counts, OverruleCounts::default(), "{replan}");
        }
    }

    #[test]
    fn replan_names_are_the_config_names() {
        for replan in Replan::ALL {
            let json = serde_json::to_value(replan).unwrap();
            assert_eq!(json, serde_json::Value::from(replan.name()));
            assert_eq!(replan.to_string(), replan.name());
        }
        assert_eq!(Replan::default(), Replan::OnNewInformation);
        for forecast in Forecast::ALL {
            let json = serde_json::to_value(forecast).unwrap();
            assert_eq!(json, serde_json::Value::from(forecast.name()));
        }
        for value in EndValue::ALL {
            let json = serde_json::to_value(value).unwrap();
            assert_eq!(json, serde_json::Value::from(value.name()));
        }
        for share in StartShare::ALL {
            let json = serde_json::to_value(share).unwrap();
            assert_eq!(json, serde_json::Value::from(share.name()));
        }
    }

    #[test]
    fn the_new_forecasts_are_reproducible_and_keep_the_measured_slot() {
        let week = week();
        let at = |settings: MpcSettings, t: usize| Mpc::new(settings).forecasts(&week, t);
        let day_ahead = MpcSettings {
            forecast: Forecast::DayAhead,
            ..MpcSettings::default()
        };
        let (t_out, q) = at(day_ahead.clone(), 80);
        assert_eq!((t_out.clone(), q.clone()), at(day_ahead.clone(), 80));
        assert_eq!(t_out.len(), week.slots() - 80);
        assert_eq!((t_out[0], q[0]), (week.t_out_c[80], week.q_heat_w[80]));
        let other_seed = MpcSettings {
            forecast_seed: 1,
            ..day_ahead.clone()
        };
        assert_ne!(at(other_seed, 80).0, t_out);
        // The errors have the stated size (4 days, so only roughly).
        let rms = (t_out.iter().zip(&week.t_out_c[80..]))
            .map(|(f, v)| (f - v).powi(2))
            .sum::<f64>()
            .sqrt()
            / (t_out.len() as f64).sqrt();
        assert!(rms > 0.2 && rms < 5.0, "{rms}");
        let exact = MpcSettings {
            t_out_rmse_k: 0.0,
            ..day_ahead
        };
        assert_eq!(at(exact, 80).0, week.t_out_c[80..].to_vec());
        // The test week's demand is linear in the outside temperature: the regression finds it
        // once a day has been seen, and persistence stands in before.
        let regression = MpcSettings {
            forecast: Forecast::Regression,
            ..MpcSettings::default()
        };
        let (t_out, q) = at(regression.clone(), 80);
        for (f, temp) in q.iter().zip(&t_out) {
            assert!((f - 700.0 * (20.0 - temp)).abs() < 1e-6, "{f} vs {temp}");
        }
        let early = at(regression, 20).1;
        for (i, &v) in early.iter().enumerate() {
            assert_eq!(
                v,
                forecast::persistence(&week.q_heat_w, 20, 20 + i),
                "slot {}",
                20 + i
            );
        }
    }

    #[test]
    fn impossible_settings_name_the_setting() {
        assert_eq!(MpcSettings::default().validate(), Ok(()));
        let bad_slot = MpcSettings {
            prices_known_from_slot: SLOTS_PER_DAY,
            ..MpcSettings::default()
        };
        let e = bad_slot.validate().unwrap_err();
        assert_eq!(e, MpcSettingsError::PricesKnownFromSlot(48));
        assert!(e.to_string().contains("prices_known_from_slot"), "{e}");
        for k in [-1.0, f64::NAN, f64::INFINITY] {
            let bad = MpcSettings {
                soft_comfort_eur_per_kh: k,
                ..MpcSettings::default()
            };
            let e = bad.validate().unwrap_err();
            assert!(e.to_string().contains("soft_comfort_eur_per_kh"), "{e}");
        }
        let zero = MpcSettings {
            soft_comfort_eur_per_kh: 0.0,
            ..MpcSettings::default()
        };
        assert_eq!(zero.validate(), Ok(()));
        for k in [-0.1, f64::NAN, f64::INFINITY] {
            let bad = MpcSettings {
                t_out_rmse_k: k,
                ..MpcSettings::default()
            };
            let e = bad.validate().unwrap_err();
            assert!(e.to_string().contains("t_out_rmse_k"), "{e}");
        }
        // The controller refuses them at the start of a week.
        let err = simulate(&week(), &BuildingParams::default(), &mut Mpc::new(bad_slot))
            .unwrap_err()
            .to_string();
        assert!(err.contains("prices_known_from_slot"), "{err}");
    }
}
