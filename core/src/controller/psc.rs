//! PSC, Price-Storage-Control (Frahm et al. 2023): modulation = storage factor × price factor, with
//! guards near the comfort limits (method.md §4). The two factors are also PSC-ML's features, so they
//! are defined here once.

use super::{Controller, Observation};
use crate::building::BuildingParams;
use crate::week::Week;

/// Share of the prices in the next 24 h (from `slot` on, cut at the end of the data) that are at least
/// the current price. Near 1: now is cheap.
pub fn price_factor(week: &Week, slot: usize) -> f64 {
    let window = week.price_window(slot);
    let now = week.price_ct_kwh[slot];
    window.iter().filter(|&&p| p >= now).count() as f64 / window.len() as f64
}

/// `1 − (T_{t−1} − T_min)/(T_max − T_min)`, not clipped. Near 1: storage empty.
pub fn storage_factor(params: &BuildingParams, t_prev_c: f64) -> f64 {
    1.0 - (t_prev_c - params.t_min_c) / (params.t_max_c - params.t_min_c)
}

/// PSC's modulation from its two factors, with the modulation rules and the guards.
pub fn psc_modulation(storage_factor: f64, price_factor: f64) -> f64 {
    let m = (storage_factor * price_factor).clamp(0.0, 1.0);
    let mut x = if m < 0.1 {
        0.0
    } else if m < 0.2 {
        0.2
    } else {
        m
    };
    if storage_factor >= 1.0 {
        x = 1.0;
    } else if storage_factor >= 0.98 {
        x = x.max(0.4);
    } else if storage_factor >= 0.96 {
        x = x.max(0.2);
    } else if storage_factor < 0.04 {
        x = 0.0;
    }
    x
}

#[derive(Clone, Copy, Debug, Default)]
pub struct Psc;

impl Controller for Psc {
    fn name(&self) -> &str {
        "psc"
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        psc_modulation(
            storage_factor(obs.params, obs.t_prev_c),
            price_factor(obs.week, obs.slot),
        )
    }
}
