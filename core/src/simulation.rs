//! The one closed loop every controller runs in.

use crate::building::{BuildingParams, ParamError, is_start};
use crate::controller::{ControlError, Controller, Diagnostics, Explanation, Observation};
use crate::method::Method;
use crate::week::{Week, WeekError};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a week could not be simulated.
#[derive(Debug, Error, PartialEq)]
pub enum SimError {
    /// The week's series are invalid.
    #[error(transparent)]
    Week(#[from] WeekError),
    /// The building parameters are invalid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The controller could not control the week (e.g. optimal control on an infeasible week with
    /// hard comfort). The message already says the controller's error, so it is not also a
    /// `source` (error chains would print it twice).
    #[error("{method}: {error}")]
    Control {
        /// The method whose controller failed.
        method: Method,
        /// The controller's error.
        error: ControlError,
    },
    /// The storage temperature left [`STORAGE_TEMPERATURE_RANGE_C`]: the week's heat demand or the
    /// building parameters are out of proportion (e.g. a demand of megawatts for a small storage),
    /// and every number after that slot would be meaningless, so the week is refused instead.
    #[error(
        "{method}: the storage temperature would reach {t_c:.1} °C after slot {} of {slots}, outside \
         the physically possible {} to {} °C: the week's heat demand or the building parameters \
         (capacity, losses, heat pump power) are out of proportion",
        .slot + 1,
        STORAGE_TEMPERATURE_RANGE_C.0,
        STORAGE_TEMPERATURE_RANGE_C.1
    )]
    StorageTemperature {
        /// The method whose week it was.
        method: Method,
        /// The slot (0-based) after which the temperature left the range.
        slot: usize,
        /// Slots of the week.
        slots: usize,
        /// The temperature the update gave, °C.
        t_c: f64,
    },
}

/// The temperatures a storage can physically have, °C: not below absolute zero, and not above the
/// boiling point of the water in the floor's pipes (the COP line, for a 30 °C supply, means
/// nothing there either). The simulator refuses a week whose storage leaves it.
pub const STORAGE_TEMPERATURE_RANGE_C: (f64, f64) = (-273.15, 100.0);

/// Everything that happened in one simulated week, per slot and in total.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The method that controlled the week.
    pub method: Method,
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
    /// Total cost of the week, €: the slots' costs plus [`Self::end_of_week_eur`].
    pub total_cost_eur: f64,
    /// The heat pump's part of the cost, €: its electricity plus [`Self::end_of_week_eur`] (the
    /// stored heat is the heat pump's).
    pub hp_cost_eur: f64,
    /// Storage temperature at the end of the week, °C.
    pub t_end_c: f64,
    /// Heat in the storage at the end of the week minus at the start, kWh (negative: drained).
    pub stored_heat_change_kwh: f64,
    /// What the end of the week was charged (credited when negative) under
    /// [`crate::EndOfWeek::Valued`], €; 0 otherwise.
    pub end_of_week_eur: f64,
    /// Starts of the heat pump in the week (docs/model.md §3.4).
    pub starts: u32,
    /// Degree-hours outside the comfort band.
    pub comfort_kh: f64,
    /// What the controller reported about the week (see [`Controller::diagnostics`]).
    pub diagnostics: Diagnostics,
    /// Why each slot was decided as it was; empty unless run by [`simulate_explained`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub explanations: Vec<Explanation>,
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
    run(week, params, controller, false)
}

/// [`simulate`], and the controller's explanation of every slot in
/// [`Trajectory::explanations`] (for the week explorer and `psclab run --json`).
pub fn simulate_explained(
    week: &Week,
    params: &BuildingParams,
    controller: &mut dyn Controller,
) -> Result<Trajectory, SimError> {
    run(week, params, controller, true)
}

fn run(
    week: &Week,
    params: &BuildingParams,
    controller: &mut dyn Controller,
    explain: bool,
) -> Result<Trajectory, SimError> {
    week.validate()?;
    params.validate()?;
    let method = controller.method();
    controller
        .begin_week(week, params)
        .map_err(|error| SimError::Control { method, error })?;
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
        t_end_c: params.t_start_c,
        stored_heat_change_kwh: 0.0,
        end_of_week_eur: 0.0,
        starts: 0,
        comfort_kh: 0.0,
        diagnostics: Diagnostics::default(),
        explanations: Vec::new(),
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
        let decided = controller.decide(&obs);
        if explain {
            traj.explanations.push(controller.explain(&obs, decided));
        }
        let x = params.admissible_modulation(decided);
        let (t_out, q) = (week.t_out_c[slot], week.q_heat_w[slot]);
        let t = params.next_temperature(t_prev, x, t_out, q);
        let (coldest, hottest) = STORAGE_TEMPERATURE_RANGE_C;
        if !(coldest..=hottest).contains(&t) {
            return Err(SimError::StorageTemperature {
                method,
                slot,
                slots: n,
                t_c: t,
            });
        }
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
    traj.t_end_c = t_prev;
    traj.stored_heat_change_kwh = params.stored_heat_kwh(params.t_start_c, t_prev);
    traj.end_of_week_eur = params.end_charge_eur_per_k(&week.price_ct_kwh, &week.t_out_c)
        * (params.t_start_c - t_prev);
    traj.total_cost_eur += traj.end_of_week_eur;
    traj.hp_cost_eur += traj.end_of_week_eur;
    traj.diagnostics = controller.diagnostics();
    Ok(traj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{ConventionalControl, Psc, Schedule};
    use crate::week::SLOTS_PER_WEEK;
    use proptest::prelude::*;

    /// A cold, varied synthetic week: prices with a daily cycle, demand following the temperature.
    fn synthetic_week() -> Week {
        let n = SLOTS_PER_WEEK;
        let t_out: Vec<f64> = (0..n)
            .map(|t| 2.0 + 4.0 * (t as f64 * std::f64::consts::TAU / 48.0).sin())
            .collect();
        let q: Vec<f64> = t_out.iter().map(|t| 600.0 * (20.0 - t)).collect();
        let price: Vec<f64> = (0..n + 47)
            .map(|t| 30.0 + 8.0 * (t as f64 * std::f64::consts::TAU / 48.0 + 1.0).cos())
            .collect();
        Week {
            price_ct_kwh: price,
            t_out_c: t_out,
            q_heat_w: q,
            p_el_w: vec![2_000.0; n],
        }
        .checked()
        .unwrap()
    }

    #[test]
    fn energy_balance_closes_over_a_week() {
        let week = synthetic_week();
        let p = BuildingParams::default();
        for controller in [
            &mut ConventionalControl::default() as &mut dyn Controller,
            &mut Psc,
        ] {
            let traj = simulate(&week, &p, controller).unwrap();
            let dt = p.slot_seconds;
            let heat_in: f64 = traj.heat_w.iter().sum::<f64>() * dt;
            let demand: f64 = week.q_heat_w.iter().sum::<f64>() * dt;
            let losses = p.storage_loss_w * dt * week.slots() as f64;
            let stored =
                p.storage_capacity_j_per_k * (traj.temperature_c[week.slots() - 1] - p.t_start_c);
            assert!(
                (heat_in - demand - losses - stored).abs() < 1e-6 * demand,
                "{}: heat in − demand − losses − C·ΔT = {} J",
                traj.method,
                heat_in - demand - losses - stored
            );
        }
    }

    #[test]
    fn starts_count_off_to_on_changes_with_the_pump_off_before_slot_0() {
        let week = synthetic_week();
        let p = BuildingParams::default();
        let mut pattern = vec![0.0; week.slots()];
        pattern[0] = 0.5; // start 1
        pattern[1] = 0.5;
        pattern[5] = 0.3; // start 2
        pattern[7] = 1.0; // start 3
        let traj = simulate(&week, &p, &mut Schedule::new(Method::Psc, pattern)).unwrap();
        assert_eq!(traj.starts, 3);
    }

    #[test]
    fn cost_and_comfort_are_summed_per_slot() {
        let week = synthetic_week();
        let p = BuildingParams::default();
        let traj = simulate(&week, &p, &mut Schedule::new(Method::Psc, vec![])).unwrap();
        // Off all week: the storage cools below the band, the cost is the household's alone.
        let household: f64 = (0..week.slots())
            .map(|t| p.slot_cost_eur(0.0, week.p_el_w[t], week.price_ct_kwh[t]))
            .sum();
        assert!((traj.total_cost_eur - household).abs() < 1e-9);
        assert_eq!(traj.hp_cost_eur, 0.0);
        let expected_kh: f64 = traj
            .temperature_c
            .iter()
            .map(|&t| p.comfort_violation_kh(t))
            .sum();
        assert!(traj.comfort_kh > 10.0);
        assert!((traj.comfort_kh - expected_kh).abs() < 1e-9);
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let mut week = synthetic_week();
        week.t_out_c[3] = f64::NAN;
        let p = BuildingParams::default();
        assert!(matches!(
            simulate(&week, &p, &mut Psc),
            Err(SimError::Week(WeekError::NotFinite {
                series: "t_out_c",
                slot: 3
            }))
        ));
        let week = synthetic_week();
        let p = BuildingParams {
            storage_capacity_j_per_k: 0.0,
            ..BuildingParams::default()
        };
        assert!(matches!(
            simulate(&week, &p, &mut Psc),
            Err(SimError::Params(_))
        ));
    }

    #[test]
    fn a_storage_leaving_the_physically_possible_range_is_a_typed_error() {
        let week = synthetic_week();
        // 1 GW of losses would take the storage to −3,999,770 °C: refused by the parameters' range.
        let absurd = BuildingParams {
            storage_loss_w: 1e9,
            ..BuildingParams::default()
        };
        assert!(matches!(
            simulate(&week, &absurd, &mut Psc),
            Err(SimError::Params(ParamError::OutOfRange {
                name: "storage_loss_w",
                ..
            }))
        ));
        // Plausible parameters, a demand of 10 MW (an absurd imported week): the storage would
        // fall below absolute zero within a few slots, and the simulator ends the week there with
        // an error.
        let mut cold = week.clone();
        cold.q_heat_w = vec![1e7; cold.slots()];
        let p = BuildingParams::default();
        let err = simulate(&cold, &p, &mut Psc).unwrap_err();
        let SimError::StorageTemperature { slot, t_c, .. } = err else {
            panic!("{err}")
        };
        assert!(t_c < -273.15, "{t_c}");
        // 10 MW for half an hour takes 119 K from 42 kWh/K: the third slot crosses.
        assert_eq!(slot, 2);
        let text = err.to_string();
        assert!(
            text.contains("physically possible -273.15 to 100 °C"),
            "{text}"
        );
        assert!(
            text.starts_with("psc: the storage temperature would reach -"),
            "{text}"
        );
    }

    #[test]
    fn cc_and_psc_keep_a_feasible_week_comfortable() {
        let week = synthetic_week();
        let p = BuildingParams::default();
        let cc = simulate(&week, &p, &mut ConventionalControl::default()).unwrap();
        let psc = simulate(&week, &p, &mut Psc).unwrap();
        assert!(cc.comfort_kh < 1e-9, "CC comfort {}", cc.comfort_kh);
        assert!(psc.comfort_kh < 0.5, "PSC comfort {}", psc.comfort_kh);
        assert!(cc.temperature_c.iter().all(|&t| (21.0..=22.9).contains(&t)));
    }

    fn arbitrary_week() -> impl Strategy<Value = Week> {
        (1usize..120).prop_flat_map(|n| {
            (
                proptest::collection::vec(-20.0f64..80.0, n..n + 48),
                proptest::collection::vec(-15.0f64..15.0, n),
                proptest::collection::vec(0.0f64..60_000.0, n),
                proptest::collection::vec(0.0f64..5_000.0, n),
            )
                .prop_map(|(price, t, q, e)| {
                    Week {
                        price_ct_kwh: price,
                        t_out_c: t,
                        q_heat_w: q,
                        p_el_w: e,
                    }
                    .checked()
                    .unwrap()
                })
        })
    }

    proptest! {
        #[test]
        fn every_controller_produces_admissible_consistent_trajectories(week in arbitrary_week(), t_start in 20.5f64..23.5) {
            let p = BuildingParams { t_start_c: t_start, ..BuildingParams::default() };
            for controller in [&mut ConventionalControl::default() as &mut dyn Controller, &mut Psc] {
                let traj = simulate(&week, &p, controller).unwrap();
                let n = week.slots();
                prop_assert_eq!(traj.modulation.len(), n);
                prop_assert_eq!(traj.temperature_c.len(), n);
                let mut t_prev = p.t_start_c;
                let mut running = false;
                let mut starts = 0;
                for t in 0..n {
                    let x = traj.modulation[t];
                    prop_assert!(x == 0.0 || (p.min_modulation..=1.0).contains(&x));
                    let expected = p.next_temperature(t_prev, x, week.t_out_c[t], week.q_heat_w[t]);
                    prop_assert!((traj.temperature_c[t] - expected).abs() < 1e-12);
                    if !running && x > 0.0 { starts += 1; }
                    running = x > 0.0;
                    t_prev = traj.temperature_c[t];
                }
                prop_assert_eq!(traj.starts, starts);
                let total: f64 = traj.cost_eur.iter().sum();
                prop_assert!((traj.total_cost_eur - total).abs() < 1e-9 * (1.0 + total.abs()));
                prop_assert!(traj.comfort_kh >= 0.0);
            }
        }
    }
}
