//! Conventional control: holds 22 °C like an ordinary heating controller and ignores prices
//! (method.md §4; the intended proportional form, not the reference code's units slip).

use super::{Controller, Observation};
use crate::building::BuildingParams;
use crate::week::Week;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConventionalSettings {
    pub target_c: f64,
    /// Switch off when the next temperature would exceed this.
    pub off_above_c: f64,
    /// Stay off until the temperature falls to this; below it heat at 100 %.
    pub on_below_c: f64,
}

impl Default for ConventionalSettings {
    fn default() -> Self {
        Self {
            target_c: 22.0,
            off_above_c: 22.8,
            on_below_c: 21.2,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct ConventionalControl {
    pub settings: ConventionalSettings,
    /// Hysteresis state: switched off above the upper threshold and not yet cooled to the lower one.
    latched_off: bool,
}

impl ConventionalControl {
    pub fn new(settings: ConventionalSettings) -> Self {
        Self {
            settings,
            latched_off: false,
        }
    }
}

impl Controller for ConventionalControl {
    fn name(&self) -> &str {
        "conventional"
    }

    fn begin_week(
        &mut self,
        _week: &Week,
        _params: &BuildingParams,
    ) -> Result<(), super::ControlError> {
        self.latched_off = false;
        Ok(())
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        let s = &self.settings;
        let p = obs.params;
        let t = obs.slot;
        let (t_out, q) = (obs.week.t_out_c[t], obs.week.q_heat_w[t]);
        if obs.t_prev_c <= s.on_below_c {
            self.latched_off = false;
        }
        if obs.t_prev_c < s.on_below_c {
            return 1.0;
        }
        if self.latched_off {
            return 0.0;
        }
        let x = p
            .modulation_to_reach(obs.t_prev_c, s.target_c, t_out, q)
            .clamp(p.min_modulation, 1.0);
        if p.next_temperature(obs.t_prev_c, x, t_out, q) > s.off_above_c {
            self.latched_off = true;
            return 0.0;
        }
        x
    }
}
