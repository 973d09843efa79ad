//! The one closed loop every controller runs in.

use crate::building::{BuildingParams, ParamError, is_start};
use crate::controller::{ControlError, Controller, Observation};
use crate::week::{Week, WeekError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use thiserror::Error;

#[derive(Debug, Error, PartialEq)]
pub enum SimError {
    #[error(transparent)]
    Week(#[from] WeekError),
    #[error(transparent)]
    Params(#[from] ParamError),
    #[error("{method}: {source}")]
    Control {
        method: String,
        source: ControlError,
    },
}

/// Everything that happened in one simulated week, per slot and in total.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    pub method: String,
    /// Admissible modulation per slot (0 or in [min_modulation, 1]).
    pub modulation: Vec<f64>,
    /// Storage temperature at the end of each slot, °C.
    pub temperature_c: Vec<f64>,
    /// Heat delivered by the heat pump, W.
    pub heat_w: Vec<f64>,
    /// Electricity of the heat pump, W.
    pub hp_power_w: Vec<f64>,
    /// Cost of heat pump plus household electricity per slot, €.
    pub cost_eur: Vec<f64>,
    /// Total cost of the week, €.
    pub total_cost_eur: f64,
    /// The heat pump's part of the cost, €.
    pub hp_cost_eur: f64,
    pub starts: u32,
    /// Degree-hours outside the comfort band.
    pub comfort_kh: f64,
    /// What the controller reported about the week (see [`Controller::diagnostics`]).
    pub diagnostics: BTreeMap<String, f64>,
}

impl Trajectory {
    /// Whether the heat pump ran in each slot.
    pub fn running(&self) -> impl Iterator<Item = bool> + '_ {
        self.modulation.iter().map(|&x| x > 0.0)
    }
}

/// Runs `controller` over `week`: observe, decide, map to an admissible modulation, update the storage.
pub fn simulate(
    week: &Week,
    params: &BuildingParams,
    controller: &mut dyn Controller,
) -> Result<Trajectory, SimError> {
    week.validate()?;
    params.validate()?;
    let method = controller.name().to_string();
    controller
        .begin_week(week, params)
        .map_err(|source| SimError::Control {
            method: method.clone(),
            source,
        })?;
    let n = week.slots();
    let mut traj = Trajectory {
        method,
        modulation: Vec::with_capacity(n),
        temperature_c: Vec::with_capacity(n),
        heat_w: Vec::with_capacity(n),
        hp_power_w: Vec::with_capacity(n),
        cost_eur: Vec::with_capacity(n),
        total_cost_eur: 0.0,
        hp_cost_eur: 0.0,
        starts: 0,
        comfort_kh: 0.0,
        diagnostics: BTreeMap::new(),
    };
    let mut t_prev = params.t_start_c;
    let mut running_prev = false;
    for slot in 0..n {
        let obs = Observation {
            slot,
            t_prev_c: t_prev,
            running_prev,
            starts_so_far: traj.starts,
            week,
            params,
        };
        let x = params.admissible_modulation(controller.decide(&obs));
        let (t_out, q) = (week.t_out_c[slot], week.q_heat_w[slot]);
        let t = params.next_temperature(t_prev, x, t_out, q);
        if is_start(running_prev, x) {
            traj.starts += 1;
        }
        let cost = params.slot_cost_eur(x, week.p_el_w[slot], week.price_ct_kwh[slot]);
        traj.modulation.push(x);
        traj.temperature_c.push(t);
        traj.heat_w.push(params.heat_w(x, t_out));
        traj.hp_power_w.push(params.hp_power_w(x));
        traj.cost_eur.push(cost);
        traj.total_cost_eur += cost;
        traj.hp_cost_eur += params.slot_cost_eur(x, 0.0, week.price_ct_kwh[slot]);
        traj.comfort_kh += params.comfort_violation_kh(t);
        t_prev = t;
        running_prev = x > 0.0;
    }
    traj.diagnostics = controller.diagnostics();
    Ok(traj)
}
