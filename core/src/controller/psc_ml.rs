//! PSC-ML: a trained regression model proposes the modulation from the five features, and the
//! super-ordinate rules of docs/model.md §10.3 overrule it where it would break a limit. Comfort outranks
//! the start budget; every overrule is counted and reported through [`Controller::diagnostics`].

use super::{ControlError, Controller, Diagnostics, Explanation, Observation, Rule};
use super::{price_factor, storage_factor};
use crate::building::BuildingParams;
use crate::learning::{Features, Regressor};
use crate::method::Method;
use crate::week::Week;
use serde::{Deserialize, Serialize};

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
    /// A start beyond the spent budget that comfort demanded (comfort outranks the budget), whether
    /// the model proposed it (and the budget blocked it) or comfort alone did.
    pub start_budget_overridden: u32,
}

impl OverruleCounts {
    /// How often any rule changed a proposal (a proposal changed by two rules counts twice),
    /// without `start_budget_overridden`.
    pub fn total(&self) -> u32 {
        self.clipped
            + self.off_small
            + self.lifted_to_min
            + self.comfort_heat
            + self.comfort_cool
            + self.start_budget
    }
}

/// The features a controller sees before deciding `obs.slot`: outside temperature, starts so far this
/// week, running in the previous slot (0/1), price factor PF_t and storage factor SF_t (from T_{t−1}).
pub fn features(obs: &Observation<'_>) -> Features {
    [
        obs.week.t_out_c[obs.slot],
        f64::from(obs.starts_so_far),
        if obs.running_prev { 1.0 } else { 0.0 },
        price_factor(obs.week, obs.slot, obs.params.price_window),
        storage_factor(obs.params, obs.t_prev_c),
    ]
}

/// [`overrule`] on fresh counts, with the rule that decided (for explanations; the rules are pure).
pub fn overrule_explained(raw: f64, obs: &Observation<'_>) -> (f64, Rule) {
    let mut counts = OverruleCounts::default();
    let x = overrule(raw, obs, &mut counts);
    (x, Rule::from_counts(&OverruleCounts::default(), &counts))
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
    let budget_spent = !obs.running_prev && obs.starts_so_far >= p.max_starts;
    let budget_blocked = x > 0.0 && budget_spent;
    if budget_blocked {
        x = 0.0;
    }
    // 4. … unless comfort demands it. Too cold: the least modulation that keeps T_min (up to 100 %).
    let next = p.next_temperature(obs.t_prev_c, x, t_out, q);
    if next < p.t_min_c {
        let needed = p.modulation_to_reach(obs.t_prev_c, p.t_min_c, t_out, q);
        x = needed.clamp(p.min_modulation, 1.0);
        // A start beyond the budget, whether the proposal asked for it or not.
        if budget_spent {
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
    model: &'m dyn Regressor,
    method: Method,
    counts: OverruleCounts,
}

impl<'m> PscMl<'m> {
    /// The method (PSC-ANN, PSC-RF, PSC-GBDT) follows from the model's kind.
    pub fn new(model: &'m dyn Regressor) -> Self {
        Self::with_method(Method::PscMl(model.kind()), model)
    }

    /// The same controller reporting another learned method: `Method::Dagger(kind)` for a model
    /// trained with DAgger (same features, same rules; only the training differs).
    pub fn with_method(method: Method, model: &'m dyn Regressor) -> Self {
        debug_assert_eq!(method.model_kind(), Some(model.kind()));
        Self {
            model,
            method,
            counts: OverruleCounts::default(),
        }
    }

    /// How often the rules changed the model's proposal in the current (or last) week.
    pub fn counts(&self) -> OverruleCounts {
        self.counts
    }
}

impl Controller for PscMl<'_> {
    fn method(&self) -> Method {
        self.method
    }

    fn begin_week(&mut self, _week: &Week, _params: &BuildingParams) -> Result<(), ControlError> {
        self.counts = OverruleCounts::default();
        Ok(())
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        let raw = self.model.predict(&features(obs));
        overrule(raw, obs, &mut self.counts)
    }

    /// The rules re-applied to the same proposal (they are pure), so the rule that decided is
    /// the one that fired.
    fn explain(&self, obs: &Observation<'_>, _decided: f64) -> Explanation {
        let x = features(obs);
        let raw = self.model.predict(&x);
        Explanation {
            price_factor: Some(x[3]),
            storage_factor: Some(x[4]),
            proposal: Some(raw),
            rule: Some(overrule_explained(raw, obs).1),
            ..Explanation::default()
        }
    }

    fn diagnostics(&self) -> Diagnostics {
        Diagnostics {
            overrules: Some(self.counts),
            ..Diagnostics::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::method::ModelKind;
    use crate::simulation::simulate;

    fn week(q: f64) -> Week {
        Week {
            price_ct_kwh: vec![30.0; 10],
            t_out_c: vec![0.0; 10],
            q_heat_w: vec![q; 10],
            p_el_w: vec![0.0; 10],
        }
        .checked()
        .unwrap()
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
        fn kind(&self) -> ModelKind {
            ModelKind::Mlp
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
        let w = Week {
            price_ct_kwh: vec![30.0; n],
            t_out_c: vec![0.0; n],
            q_heat_w: q,
            p_el_w: vec![0.0; n],
        }
        .checked()
        .unwrap();
        for value in [0.0, 1.0, 0.35] {
            let model = Constant(value);
            let mut c = PscMl::new(&model);
            let traj = simulate(&w, &p, &mut c).unwrap();
            assert!(
                traj.comfort_kh < 1e-9,
                "value {value}: {} K·h",
                traj.comfort_kh
            );
            assert_eq!(traj.diagnostics.overrules, Some(c.counts()));
        }
        let always_off = Constant(0.0);
        let mut c = PscMl::new(&always_off);
        simulate(&w, &p, &mut c).unwrap();
        assert!(c.counts().comfort_heat > 0);
    }
}
