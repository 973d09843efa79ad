//! PSC-ML: a trained regression model proposes the modulation from the five features, and the
//! super-ordinate rules of method.md §4 overrule it where it would break a limit. Comfort outranks
//! the start budget; every overrule is counted and reported through [`Controller::diagnostics`].

use super::{ControlError, Controller, Observation};
use crate::building::BuildingParams;
use crate::learning::{Regressor, features};
use crate::week::Week;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How often each rule changed the model's proposal in one week.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OverruleCounts {
    /// The raw output lay outside [0, 1].
    pub clipped: u32,
    /// Below half the minimum modulation (10 %): switched off.
    pub off_small: u32,
    /// Between 10 % and the minimum modulation (20 %): lifted to the minimum.
    pub lifted_to_min: u32,
    /// The next temperature would fall below T_min: heat with the least modulation that keeps T_min.
    pub comfort_heat: u32,
    /// The next temperature would rise above T_max: reduced or switched off.
    pub comfort_cool: u32,
    /// A new start with the start budget spent: kept off.
    pub start_budget: u32,
    /// The start budget blocked a start but comfort demanded it (comfort outranks the budget).
    pub start_budget_overridden: u32,
}

impl OverruleCounts {
    pub fn total(&self) -> u32 {
        self.clipped
            + self.off_small
            + self.lifted_to_min
            + self.comfort_heat
            + self.comfort_cool
            + self.start_budget
    }

    /// `(name, count)` pairs, the names used in diagnostics, records and CSV columns.
    pub fn named(&self) -> [(&'static str, u32); 7] {
        [
            ("overrule_clipped", self.clipped),
            ("overrule_off_small", self.off_small),
            ("overrule_lifted_to_min", self.lifted_to_min),
            ("overrule_comfort_heat", self.comfort_heat),
            ("overrule_comfort_cool", self.comfort_cool),
            ("overrule_start_budget", self.start_budget),
            (
                "overrule_start_budget_overridden",
                self.start_budget_overridden,
            ),
        ]
    }
}

/// The rules applied to a proposal `raw` in the situation `obs`; returns the modulation and counts
/// the rules that changed it. A pure function so that each rule can be tested on its own.
pub fn overrule(raw: f64, obs: &Observation<'_>, counts: &mut OverruleCounts) -> f64 {
    let p: &BuildingParams = obs.params;
    let (t_out, q) = (obs.week.t_out_c[obs.slot], obs.week.q_heat_w[obs.slot]);
    // 1. Clip to [0, 1] (a NaN proposal is treated as "off").
    let mut x = if raw.is_nan() { 0.0 } else { raw };
    if !(0.0..=1.0).contains(&x) {
        counts.clipped += 1;
        x = x.clamp(0.0, 1.0);
    }
    // 2. Modulation rules: < 10 % off, 10–20 % → 20 %.
    if x > 0.0 && x < 0.5 * p.min_modulation {
        counts.off_small += 1;
        x = 0.0;
    } else if x >= 0.5 * p.min_modulation && x < p.min_modulation {
        counts.lifted_to_min += 1;
        x = p.min_modulation;
    }
    // 3. Start budget: no new start once the budget is spent …
    let mut budget_blocked = false;
    if x > 0.0 && !obs.running_prev && obs.starts_so_far >= p.max_starts {
        budget_blocked = true;
        x = 0.0;
    }
    // 4. … unless comfort demands it. Too cold: the least modulation that keeps T_min (up to 100 %).
    let next = p.next_temperature(obs.t_prev_c, x, t_out, q);
    if next < p.t_min_c {
        let needed = p.modulation_to_reach(obs.t_prev_c, p.t_min_c, t_out, q);
        x = needed.clamp(p.min_modulation, 1.0);
        if budget_blocked {
            counts.start_budget_overridden += 1;
        } else {
            counts.comfort_heat += 1;
        }
        return x;
    }
    if budget_blocked {
        counts.start_budget += 1;
        return 0.0;
    }
    // Too warm: reduce to the modulation that lands on T_max, or switch off below the minimum.
    if next > p.t_max_c && x > 0.0 {
        counts.comfort_cool += 1;
        let allowed = p.modulation_to_reach(obs.t_prev_c, p.t_max_c, t_out, q);
        x = if allowed >= p.min_modulation {
            allowed.min(x)
        } else {
            0.0
        };
    }
    x
}

/// The PSC-ML controller around any trained [`Regressor`].
pub struct PscMl<'m> {
    name: String,
    model: &'m dyn Regressor,
    counts: OverruleCounts,
}

impl<'m> PscMl<'m> {
    /// `name` is the method name in records (`psc-ann`, `psc-rf`, `psc-gbdt`).
    pub fn new(name: impl Into<String>, model: &'m dyn Regressor) -> Self {
        Self {
            name: name.into(),
            model,
            counts: OverruleCounts::default(),
        }
    }

    pub fn counts(&self) -> OverruleCounts {
        self.counts
    }
}

impl Controller for PscMl<'_> {
    fn name(&self) -> &str {
        &self.name
    }

    fn begin_week(&mut self, _week: &Week, _params: &BuildingParams) -> Result<(), ControlError> {
        self.counts = OverruleCounts::default();
        Ok(())
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        let raw = self.model.predict(&features(obs));
        overrule(raw, obs, &mut self.counts)
    }

    fn diagnostics(&self) -> BTreeMap<String, f64> {
        let mut d: BTreeMap<String, f64> = self
            .counts
            .named()
            .iter()
            .map(|(k, v)| (k.to_string(), f64::from(*v)))
            .collect();
        d.insert("overrule_total".into(), f64::from(self.counts.total()));
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learning::Features;
    use crate::simulation::simulate;

    fn week(q: f64) -> Week {
        Week::new(vec![30.0; 10], vec![0.0; 10], vec![q; 10], vec![0.0; 10]).unwrap()
    }

    fn obs<'a>(
        week: &'a Week,
        p: &'a BuildingParams,
        t_prev: f64,
        running: bool,
        starts: u32,
    ) -> Observation<'a> {
        Observation {
            slot: 0,
            t_prev_c: t_prev,
            running_prev: running,
            starts_so_far: starts,
            week,
            params: p,
        }
    }

    #[test]
    fn clipping_and_modulation_rules() {
        let p = BuildingParams::default();
        let w = week(20_000.0);
        let o = obs(&w, &p, 22.0, true, 0);
        let mut c = OverruleCounts::default();
        assert_eq!(overrule(1.4, &o, &mut c), 1.0);
        assert_eq!(overrule(0.05, &o, &mut c), 0.0);
        assert_eq!(overrule(0.15, &o, &mut c), 0.2);
        assert_eq!(overrule(0.55, &o, &mut c), 0.55);
        assert_eq!(overrule(-0.3, &o, &mut c), 0.0);
        assert_eq!(
            (c.clipped, c.off_small, c.lifted_to_min, c.total()),
            (2, 1, 1, 4)
        );
    }

    #[test]
    fn too_cold_heats_with_the_least_modulation_that_keeps_t_min() {
        let p = BuildingParams::default();
        let w = week(40_000.0);
        let o = obs(&w, &p, 20.6, false, 0);
        let mut c = OverruleCounts::default();
        let x = overrule(0.0, &o, &mut c);
        let t = p.next_temperature(20.6, x, 0.0, 40_000.0);
        assert!((t - p.t_min_c).abs() < 1e-9, "lands on T_min, got {t}");
        assert!(x > p.min_modulation && x < 1.0);
        assert_eq!(c.comfort_heat, 1);
        // Demand beyond the heat pump: full power, no more.
        let w = week(200_000.0);
        let o = obs(&w, &p, 20.6, false, 0);
        assert_eq!(overrule(0.3, &o, &mut c), 1.0);
    }

    #[test]
    fn too_warm_reduces_or_switches_off() {
        let p = BuildingParams::default();
        // Warm storage, some demand: full power would overshoot T_max; reduce to land on it.
        let w = week(20_000.0);
        let o = obs(&w, &p, 23.4, true, 0);
        let mut c = OverruleCounts::default();
        let x = overrule(1.0, &o, &mut c);
        assert!((p.next_temperature(23.4, x, 0.0, 20_000.0) - p.t_max_c).abs() < 1e-9);
        assert_eq!(c.comfort_cool, 1);
        // No demand at T_max: any heat overshoots and the minimum is too much → off.
        let w = week(0.0);
        let o = obs(&w, &p, 23.5, true, 0);
        assert_eq!(overrule(0.5, &o, &mut c), 0.0);
        assert_eq!(c.comfort_cool, 2);
    }

    #[test]
    fn start_budget_blocks_new_starts_unless_comfort_demands() {
        let p = BuildingParams::default();
        let w = week(20_000.0);
        let mut c = OverruleCounts::default();
        // Budget spent, pump off, comfortable: no new start.
        let o = obs(&w, &p, 22.0, false, p.max_starts);
        assert_eq!(overrule(0.6, &o, &mut c), 0.0);
        assert_eq!(c.start_budget, 1);
        // Already running: not a start, the budget does not apply.
        let o = obs(&w, &p, 22.0, true, p.max_starts);
        assert_eq!(overrule(0.6, &o, &mut c), 0.6);
        // Budget spent but the storage would fall below T_min: comfort wins.
        let w = week(60_000.0);
        let o = obs(&w, &p, 20.55, false, p.max_starts);
        let x = overrule(0.6, &o, &mut c);
        assert!(x >= p.min_modulation);
        assert_eq!(c.start_budget_overridden, 1);
        assert_eq!(c.start_budget, 1);
    }

    /// Proposes the same value everywhere: a stand-in model.
    struct Constant(f64);
    impl Regressor for Constant {
        fn kind(&self) -> &'static str {
            "constant"
        }
        fn predict(&self, _x: &Features) -> f64 {
            self.0
        }
    }

    #[test]
    fn closed_loop_keeps_the_band_and_reports_counts() {
        let p = BuildingParams::default();
        let n = 200;
        let q: Vec<f64> = (0..n)
            .map(|t| 10_000.0 + 8_000.0 * ((t % 48) as f64 / 48.0))
            .collect();
        let w = Week::new(vec![30.0; n], vec![0.0; n], q, vec![0.0; n]).unwrap();
        for value in [0.0, 1.0, 0.35] {
            let model = Constant(value);
            let mut c = PscMl::new("psc-test", &model);
            let traj = simulate(&w, &p, &mut c).unwrap();
            assert!(
                traj.comfort_kh < 1e-9,
                "value {value}: {} K·h",
                traj.comfort_kh
            );
            assert_eq!(
                traj.diagnostics["overrule_total"],
                f64::from(c.counts().total())
            );
        }
        let always_off = Constant(0.0);
        let mut c = PscMl::new("psc-test", &always_off);
        simulate(&w, &p, &mut c).unwrap();
        assert!(c.counts().comfort_heat > 0);
    }
}
