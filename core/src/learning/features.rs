//! PSC-ML's five features (method.md §4). One function, [`features`], serves both the training rows
//! along an expert's trajectory and the closed-loop control, so the two can never drift apart (the
//! reference code used a 24-h mean outside temperature in training but the current one in control).

use crate::building::BuildingParams;
use crate::controller::{ControlError, Controller, Observation, price_factor, storage_factor};
use crate::simulation::{SimError, Trajectory, simulate};
use crate::week::Week;
use std::collections::BTreeMap;

/// Number of features per slot.
pub const N_FEATURES: usize = 5;

/// One slot's features, in the order of [`FEATURE_NAMES`].
pub type Features = [f64; N_FEATURES];

/// Column names, for exports and tables.
pub const FEATURE_NAMES: [&str; N_FEATURES] = [
    "t_out_c",
    "starts_so_far",
    "running_prev",
    "price_factor",
    "storage_factor",
];

/// The features a controller sees before deciding `obs.slot`: outside temperature, starts so far this
/// week, running in the previous slot (0/1), price factor PF_t and storage factor SF_t (from T_{t−1}).
pub fn features(obs: &Observation<'_>) -> Features {
    [
        obs.week.t_out_c[obs.slot],
        f64::from(obs.starts_so_far),
        if obs.running_prev { 1.0 } else { 0.0 },
        price_factor(obs.week, obs.slot),
        storage_factor(obs.params, obs.t_prev_c),
    ]
}

/// Wraps a controller and records the features of every slot it is asked about, so training rows
/// come out of the very same closed loop that control runs in.
pub struct FeatureRecorder<'c> {
    pub inner: &'c mut dyn Controller,
    pub rows: Vec<Features>,
}

impl<'c> FeatureRecorder<'c> {
    pub fn new(inner: &'c mut dyn Controller) -> Self {
        Self {
            inner,
            rows: Vec::new(),
        }
    }
}

impl Controller for FeatureRecorder<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn begin_week(&mut self, week: &Week, params: &BuildingParams) -> Result<(), ControlError> {
        self.rows.clear();
        self.inner.begin_week(week, params)
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        self.rows.push(features(obs));
        self.inner.decide(obs)
    }

    fn diagnostics(&self) -> BTreeMap<String, f64> {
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

/// The training data of imitation learning: for each week, the features along the expert's
/// trajectory and the expert's modulation as the label (the expert runs in the common simulator, so
/// its schedule is the one the records report). The CLI's `train` and the app's Train page use it.
pub fn expert_dataset(
    weeks: &[Week],
    params: &BuildingParams,
    expert: &mut dyn Controller,
) -> Result<(Vec<Features>, Vec<f64>), SimError> {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for week in weeks {
        let (trajectory, rows) = features_along(week, params, expert)?;
        x.extend(rows);
        y.extend(trajectory.modulation);
    }
    Ok((x, y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Psc, Schedule};

    fn week() -> Week {
        let n = 96;
        let t_out: Vec<f64> = (0..n).map(|t| -2.0 + (t % 17) as f64 * 0.5).collect();
        let q: Vec<f64> = t_out.iter().map(|t| 700.0 * (20.0 - t)).collect();
        let price: Vec<f64> = (0..n + 47).map(|t| 25.0 + ((t * 7) % 13) as f64).collect();
        Week::new(price, t_out, q, vec![1_500.0; n]).unwrap()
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
            assert_eq!(rows[t][3], price_factor(&week, t));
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
        let mut replay = Schedule::new("replay", traj.modulation.clone());
        let (_, replayed) = features_along(&week, &p, &mut replay).unwrap();
        assert_eq!(live, replayed);
    }
}
