//! Imitation learning's training data: the features of every slot along an expert's trajectory,
//! labelled with the expert's modulation. The expert runs in the common simulator, wrapped in a
//! recorder, so training rows come out of the very closed loop that control runs in (the reference
//! code used a 24-h mean outside temperature in training but the current one in control). The
//! experiment runner, the CLI's `train`, the app's Train page and the benchmarks all use
//! [`expert_week`].
//!
//! Beyond the paper, DAgger ([`dagger_week`]): the learned controller runs on a training week, the
//! states it visits are recorded ([`FeatureRecorder`]) and each is labelled with the expert's optimal
//! decision *from that state*, read off the week's value functions ([`expert_value_functions`]), so
//! the model also learns how to recover from its own mistakes.

use crate::building::BuildingParams;
use crate::controller::optimal::OptimalSettings;
use crate::controller::psc_ml::features;
use crate::controller::psc_ml::overrule_explained;
use crate::controller::{ControlError, Controller, Diagnostics, Observation};
use crate::learning::{Dataset, Features, LearnError};
use crate::method::Method;
use crate::milp::week::WeekCoefficients;
use crate::milp::week_dp::{ValueFunctions, value_functions};
use crate::simulation::{SimError, Trajectory, simulate};
use crate::week::Week;
use thiserror::Error;

/// Why the training rows of a week could not be recorded.
#[derive(Debug, Error, PartialEq)]
pub enum ImitationError {
    /// The expert (or the learned controller, for DAgger) failed on the week, or the week or the
    /// parameters are invalid.
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// The recorded rows do not form a valid data set (e.g. a non-finite feature).
    #[error(transparent)]
    Data(#[from] LearnError),
}

/// The state a controller was in before deciding a slot: what the expert's value functions need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisitedState {
    /// The slot about to be decided, 0-based.
    pub slot: usize,
    /// Storage temperature at the end of the previous slot, °C.
    pub t_prev_c: f64,
    /// Starts of the heat pump so far this week, before this slot.
    pub starts_so_far: u32,
    /// The heat pump ran in the previous slot.
    pub running_prev: bool,
}

/// Wraps a controller and records the features and the state of every slot it is asked about, so
/// training rows (and DAgger's visited states) come out of the very closed loop control runs in.
pub struct FeatureRecorder<'c> {
    /// The controller whose decisions are recorded (and passed through unchanged).
    pub inner: &'c mut dyn Controller,
    /// The features of every slot, in slot order.
    pub rows: Vec<Features>,
    /// The state before every slot, in slot order.
    pub states: Vec<VisitedState>,
}

impl<'c> FeatureRecorder<'c> {
    /// A recorder around `inner`, with nothing recorded yet.
    pub fn new(inner: &'c mut dyn Controller) -> Self {
        Self {
            inner,
            rows: Vec::new(),
            states: Vec::new(),
        }
    }
}

impl Controller for FeatureRecorder<'_> {
    fn method(&self) -> Method {
        self.inner.method()
    }

    fn begin_week(&mut self, week: &Week, params: &BuildingParams) -> Result<(), ControlError> {
        self.rows.clear();
        self.states.clear();
        self.inner.begin_week(week, params)
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        self.rows.push(features(obs));
        self.states.push(VisitedState {
            slot: obs.slot,
            t_prev_c: obs.t_prev_c,
            starts_so_far: obs.starts_so_far,
            running_prev: obs.running_prev,
        });
        self.inner.decide(obs)
    }

    fn diagnostics(&self) -> Diagnostics {
        self.inner.diagnostics()
    }
}

/// Runs `controller` over the week and returns its trajectory with the features of every slot.
/// With an expert (optimal control) this gives one week of training rows: the features along the
/// expert's trajectory and the expert's admissible modulation (`trajectory.modulation`) as labels.
pub fn features_along(
    week: &Week,
    params: &BuildingParams,
    controller: &mut dyn Controller,
) -> Result<(Trajectory, Vec<Features>), SimError> {
    let mut recorder = FeatureRecorder::new(controller);
    let trajectory = simulate(week, params, &mut recorder)?;
    Ok((trajectory, recorder.rows))
}

/// One week of training data: the features along the expert's trajectory and the expert's
/// admissible modulation (what the records report) as labels, with the expert's trajectory.
pub fn expert_week(
    week: &Week,
    params: &BuildingParams,
    expert: &mut dyn Controller,
) -> Result<(Dataset, Trajectory), ImitationError> {
    let (trajectory, rows) = features_along(week, params, expert)?;
    let data = Dataset::new(rows, trajectory.modulation.clone())?;
    Ok((data, trajectory))
}

/// The expert's value functions of a week, posed as [`crate::controller::OptimalControl`] poses it
/// with `settings`: hard comfort first and, under comfort `soft-if-infeasible`, the soft variant if
/// the week is infeasible (always soft under `soft`). `None` when the expert has no schedule for
/// the week. Built with the full recursion over the starts left, so it
/// is slower than the expert's own solve (which usually takes a shortcut).
pub fn expert_value_functions(
    week: &Week,
    params: &BuildingParams,
    settings: &OptimalSettings,
) -> Option<ValueFunctions> {
    let coef = WeekCoefficients::new(week, params);
    settings
        .posings()
        .iter()
        .find_map(|&soft| value_functions(&coef, &settings.week_options(soft)))
}

/// The expert's label of a visited state: its optimal modulation from that state. From a state
/// that the expert's posing of the week cannot recover from (no feasible decision, e.g. the
/// storage already below T_min with hard comfort, or the start budget spent before a cold spell),
/// the label is what PSC-ML's comfort rule does: off if that keeps T_min, else the least
/// modulation that keeps T_min (at least the minimum modulation, at most 100 %). Returns the label
/// and whether it is such a fallback.
pub fn expert_label(
    vf: &ValueFunctions,
    week: &Week,
    params: &BuildingParams,
    state: &VisitedState,
) -> (f64, bool) {
    let starts_left = params.max_starts.saturating_sub(state.starts_so_far);
    match vf.decide(state.slot, state.t_prev_c, starts_left, state.running_prev) {
        Some(x) => (x, false),
        None => {
            let obs = Observation {
                slot: state.slot,
                t_prev_c: state.t_prev_c,
                running_prev: state.running_prev,
                starts_so_far: state.starts_so_far,
                week,
                params,
            };
            (overrule_explained(0.0, &obs).0, true)
        }
    }
}

/// One DAgger week: runs `controller` (the learned one) over the week, and labels every state it
/// visits with the expert's decision ([`expert_label`]). One row per slot of the week. Returns the
/// rows, the controller's trajectory and how many labels were fallbacks.
pub fn dagger_week(
    week: &Week,
    params: &BuildingParams,
    controller: &mut dyn Controller,
    expert: &ValueFunctions,
) -> Result<(Dataset, Trajectory, usize), ImitationError> {
    let mut recorder = FeatureRecorder::new(controller);
    let trajectory = simulate(week, params, &mut recorder)?;
    let mut fallbacks = 0;
    let labels = recorder
        .states
        .iter()
        .map(|s| {
            let (x, fallback) = expert_label(expert, week, params, s);
            fallbacks += usize::from(fallback);
            x
        })
        .collect();
    let data = Dataset::new(recorder.rows, labels)?;
    Ok((data, trajectory, fallbacks))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Psc, Schedule, price_factor, storage_factor};

    fn week() -> Week {
        let n = 96;
        let t_out: Vec<f64> = (0..n).map(|t| -2.0 + (t % 17) as f64 * 0.5).collect();
        let q: Vec<f64> = t_out.iter().map(|t| 700.0 * (20.0 - t)).collect();
        let price: Vec<f64> = (0..n + 47).map(|t| 25.0 + ((t * 7) % 13) as f64).collect();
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
    #[allow(clippy::needless_range_loop)] // slot t indexes several series at once
    fn recorded_features_match_the_trajectory_state() {
        let week = week();
        let p = BuildingParams::default();
        let (traj, rows) = features_along(&week, &p, &mut Psc).unwrap();
        assert_eq!(rows.len(), week.slots());
        let mut starts = 0.0;
        for t in 0..week.slots() {
            let t_prev = if t == 0 {
                p.t_start_c
            } else {
                traj.temperature_c[t - 1]
            };
            let running = t > 0 && traj.modulation[t - 1] > 0.0;
            assert_eq!(rows[t][0], week.t_out_c[t]);
            assert_eq!(rows[t][1], starts);
            assert_eq!(rows[t][2], if running { 1.0 } else { 0.0 });
            assert_eq!(rows[t][3], price_factor(&week, t, p.price_window));
            assert_eq!(rows[t][4], storage_factor(&p, t_prev));
            if !running && traj.modulation[t] > 0.0 {
                starts += 1.0;
            }
        }
    }

    #[test]
    fn replaying_a_schedule_reproduces_the_features() {
        // Training rows come from replaying a schedule; they must equal what the controller saw live.
        let week = week();
        let p = BuildingParams::default();
        let (traj, live) = features_along(&week, &p, &mut Psc).unwrap();
        let mut replay = Schedule::new(Method::Psc, traj.modulation.clone());
        let (_, replayed) = features_along(&week, &p, &mut replay).unwrap();
        assert_eq!(live, replayed);
    }
}
