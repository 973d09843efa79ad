//! Conventional control: holds 22 °C like an ordinary heating controller and ignores prices
//! (docs/model.md §7). By default the intended proportional form; [`ConventionalRule::AsCoded`]
//! is the rule as the authors' code runs it, units slip included (docs/fidelity.md).

use super::{Controller, Observation};
use crate::building::BuildingParams;
use crate::method::Method;
use crate::week::Week;
use serde::{Deserialize, Serialize};

/// The temperatures conventional control works with (docs/model.md §7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConventionalSettings {
    /// The storage temperature it holds, °C (22).
    pub target_c: f64,
    /// Switch off when the next temperature would exceed this.
    pub off_above_c: f64,
    /// Stay off until the temperature falls to this; below it heat at 100 %.
    pub on_below_c: f64,
    /// How the modulation follows from the temperature.
    pub rule: ConventionalRule,
}

/// How conventional control's modulation follows from the storage temperature.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConventionalRule {
    /// The modulation that brings the storage to the target in one slot, clipped to the heat pump's
    /// range; off above `off_above_c` until the storage has cooled to `on_below_c`.
    #[default]
    Proportional,
    /// The authors' code (ICSimulation.py:4466–4517): its proportional term is 3,600 times too
    /// large, so below the target it heats at 100 %, within [`AS_CODED_HOLD_K`] above it covers
    /// the demand and the losses, higher up it runs at the minimum. Once off (the last modulation
    /// 0) it stays off until the storage has cooled to `on_below_c`; a slot that would end below
    /// `on_below_c` heats at 100 %, one that would end above `off_above_c` switches off.
    AsCoded,
}

/// How far above the target [`ConventionalRule::AsCoded`] holds the temperature, K.
pub const AS_CODED_HOLD_K: f64 = 0.2;

impl Default for ConventionalSettings {
    fn default() -> Self {
        Self {
            target_c: 22.0,
            off_above_c: 22.8,
            on_below_c: 21.2,
            rule: ConventionalRule::Proportional,
        }
    }
}

/// Price-blind control that holds the storage at 22 °C, with a latch that keeps it off between
/// 22.8 and 21.2 °C when the demand is below the minimum heat output.
#[derive(Clone, Debug, Default)]
pub struct ConventionalControl {
    /// Its target and switching temperatures.
    pub settings: ConventionalSettings,
    /// Hysteresis state: switched off above the upper threshold and not yet cooled to the lower one.
    latched_off: bool,
}

impl ConventionalControl {
    /// Conventional control with other temperatures than the defaults.
    pub fn new(settings: ConventionalSettings) -> Self {
        Self {
            settings,
            latched_off: false,
        }
    }
}

impl Controller for ConventionalControl {
    fn method(&self) -> Method {
        Method::Conventional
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
        if self.settings.rule == ConventionalRule::AsCoded {
            return as_coded(&self.settings, obs);
        }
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

/// [`ConventionalRule::AsCoded`]'s modulation; it needs no state but whether the heat pump ran.
fn as_coded(s: &ConventionalSettings, obs: &Observation<'_>) -> f64 {
    let p = obs.params;
    let (t_prev, t) = (obs.t_prev_c, obs.slot);
    let (t_out, q) = (obs.week.t_out_c[t], obs.week.q_heat_w[t]);
    if !obs.running_prev && t_prev > s.on_below_c {
        return 0.0;
    }
    let x = if t_prev < s.target_c {
        1.0
    } else if t_prev <= s.target_c + AS_CODED_HOLD_K {
        p.modulation_to_reach(t_prev, t_prev, t_out, q)
    } else {
        p.min_modulation
    }
    .clamp(p.min_modulation, 1.0);
    let next = p.next_temperature(t_prev, x, t_out, q);
    if next < s.on_below_c {
        1.0
    } else if next > s.off_above_c {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Observation;

    fn obs<'a>(week: &'a Week, params: &'a BuildingParams, t_prev_c: f64) -> Observation<'a> {
        running(week, params, t_prev_c, true)
    }

    fn running<'a>(
        week: &'a Week,
        params: &'a BuildingParams,
        t_prev_c: f64,
        running_prev: bool,
    ) -> Observation<'a> {
        Observation {
            slot: 0,
            t_prev_c,
            running_prev,
            starts_so_far: 0,
            week,
            params,
        }
    }

    fn one_slot(q_heat_w: f64) -> Week {
        Week {
            price_ct_kwh: vec![30.0],
            t_out_c: vec![0.0],
            q_heat_w: vec![q_heat_w],
            p_el_w: vec![0.0],
        }
        .checked()
        .unwrap()
    }

    #[test]
    fn proportional_term_brings_the_storage_back_to_22() {
        let p = BuildingParams::default();
        let week = one_slot(20_000.0);
        let mut cc = ConventionalControl::default();
        let x = cc.decide(&obs(&week, &p, 21.8));
        assert!(x > 0.2 && x < 1.0);
        assert!((p.next_temperature(21.8, x, 0.0, 20_000.0) - 22.0).abs() < 1e-9);
    }

    #[test]
    fn below_the_lower_threshold_it_heats_at_full_power() {
        let p = BuildingParams::default();
        let week = one_slot(0.0);
        let mut cc = ConventionalControl::default();
        assert_eq!(cc.decide(&obs(&week, &p, 21.1)), 1.0);
    }

    #[test]
    fn modulation_is_clipped_to_the_minimum_when_little_heat_is_needed() {
        let p = BuildingParams::default();
        let week = one_slot(1_000.0);
        let mut cc = ConventionalControl::default();
        assert_eq!(cc.decide(&obs(&week, &p, 22.0)), 0.2);
    }

    #[test]
    fn hysteresis_switches_off_above_22_8_and_waits_for_21_2() {
        let p = BuildingParams::default();
        let week = one_slot(0.0);
        let mut cc = ConventionalControl::default();
        // 20 % at 0 °C with no demand adds ≈ 0.11 K: from 22.75 it would pass 22.8 → off.
        assert_eq!(cc.decide(&obs(&week, &p, 22.75)), 0.0);
        // Latched: stays off while cooling through 22 °C.
        assert_eq!(cc.decide(&obs(&week, &p, 22.0)), 0.0);
        assert_eq!(cc.decide(&obs(&week, &p, 21.3)), 0.0);
        // At 21.2 °C the latch releases, below it heating is at 100 %.
        assert_eq!(cc.decide(&obs(&week, &p, 21.19)), 1.0);
        assert_eq!(cc.decide(&obs(&week, &p, 22.0)), 0.2);
    }

    fn as_coded_control() -> ConventionalControl {
        ConventionalControl::new(ConventionalSettings {
            rule: ConventionalRule::AsCoded,
            ..ConventionalSettings::default()
        })
    }

    #[test]
    fn as_coded_it_heats_at_full_power_below_22_where_the_proportional_rule_modulates() {
        let p = BuildingParams::default();
        let week = one_slot(20_000.0);
        let x = ConventionalControl::default().decide(&obs(&week, &p, 21.8));
        assert!(x > 0.2 && x < 1.0, "{x}");
        assert_eq!(as_coded_control().decide(&obs(&week, &p, 21.8)), 1.0);
    }

    #[test]
    fn as_coded_it_covers_demand_and_losses_just_above_22_and_runs_at_the_minimum_higher_up() {
        let p = BuildingParams::default();
        let week = one_slot(20_000.0);
        let mut cc = as_coded_control();
        let x = cc.decide(&obs(&week, &p, 22.1));
        assert!(x > 0.2 && x < 1.0, "{x}");
        assert!((p.next_temperature(22.1, x, 0.0, 20_000.0) - 22.1).abs() < 1e-9);
        assert_eq!(cc.decide(&obs(&week, &p, 22.3)), 0.2);
    }

    #[test]
    fn as_coded_once_off_it_waits_for_21_2_and_a_slot_ending_above_22_8_switches_off() {
        let p = BuildingParams::default();
        let week = one_slot(0.0);
        let mut cc = as_coded_control();
        assert_eq!(cc.decide(&running(&week, &p, 21.5, false)), 0.0);
        assert_eq!(cc.decide(&running(&week, &p, 21.2, false)), 1.0);
        // Running at 20 % from 22.75 °C with no demand would end above 22.8 °C: off.
        assert_eq!(cc.decide(&running(&week, &p, 22.75, true)), 0.0);
        // Full power from 21.0 °C with no demand stays under 22.8 °C.
        assert_eq!(cc.decide(&running(&week, &p, 21.0, true)), 1.0);
    }

    #[test]
    fn begin_week_resets_the_latch() {
        let p = BuildingParams::default();
        let week = one_slot(0.0);
        let mut cc = ConventionalControl::default();
        assert_eq!(cc.decide(&obs(&week, &p, 22.75)), 0.0);
        cc.begin_week(&week, &p).unwrap();
        assert_eq!(cc.decide(&obs(&week, &p, 22.0)), 0.2);
    }
}
