//! What a simulated week came to: its costs, comfort, starts and the state of the storage at its
//! end. One type for the experiment's records and summaries, the CLI's `psclab run --json` and the
//! app's results table, so that each of these numbers is named once.

use crate::simulation::Trajectory;
use serde::{Deserialize, Serialize};

/// The outcome of one week, or the mean over weeks. `N` counts the starts: `u32` in a week, `f64`
/// in a mean. Its fields are columns of `records.csv` and keys of the JSON outputs (flattened into
/// the enclosing record), so their names are part of the file formats.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outcome<N = u32> {
    /// Weekly cost of the heat pump and the household electricity incl. the end-of-week charge, €
    /// (the paper's Eq. 1).
    pub cost_eur: f64,
    /// The heat pump's part of the weekly cost incl. the end-of-week charge (no household), €.
    pub hp_cost_eur: f64,
    /// Degree-hours outside the comfort band over the week, K·h.
    pub comfort_kh: f64,
    /// Starts of the heat pump in the week (docs/model.md §3.4).
    pub starts: N,
    /// Storage temperature at the end of the week, °C.
    pub t_end_c: f64,
    /// Heat in the storage at the end minus at the start of the week, kWh (negative: drained).
    pub stored_heat_change_kwh: f64,
    /// The end-of-week charge included in the costs (0 unless the end of the week is `valued`;
    /// negative: a credit), €.
    pub end_of_week_eur: f64,
}

impl Outcome {
    /// The outcome of a simulated week: the one place a trajectory's totals become an outcome.
    pub fn of(trajectory: &Trajectory) -> Self {
        Self {
            cost_eur: trajectory.total_cost_eur,
            hp_cost_eur: trajectory.hp_cost_eur,
            comfort_kh: trajectory.comfort_kh,
            starts: trajectory.starts,
            t_end_c: trajectory.t_end_c,
            stored_heat_change_kwh: trajectory.stored_heat_change_kwh,
            end_of_week_eur: trajectory.end_of_week_eur,
        }
    }

    /// The mean of every field over some weeks (each the sum in order, divided by the count); NaN
    /// in every field when there are none.
    pub fn mean<'a>(outcomes: impl IntoIterator<Item = &'a Outcome>) -> Outcome<f64> {
        let (mut sum, mut n) = (Outcome::<f64>::default(), 0usize);
        for o in outcomes {
            sum.cost_eur += o.cost_eur;
            sum.hp_cost_eur += o.hp_cost_eur;
            sum.comfort_kh += o.comfort_kh;
            sum.starts += f64::from(o.starts);
            sum.t_end_c += o.t_end_c;
            sum.stored_heat_change_kwh += o.stored_heat_change_kwh;
            sum.end_of_week_eur += o.end_of_week_eur;
            n += 1;
        }
        if n == 0 {
            return Outcome::<f64>::nan();
        }
        let k = n as f64;
        Outcome {
            cost_eur: sum.cost_eur / k,
            hp_cost_eur: sum.hp_cost_eur / k,
            comfort_kh: sum.comfort_kh / k,
            starts: sum.starts / k,
            t_end_c: sum.t_end_c / k,
            stored_heat_change_kwh: sum.stored_heat_change_kwh / k,
            end_of_week_eur: sum.end_of_week_eur / k,
        }
    }
}

impl Outcome<f64> {
    /// The mean of no weeks.
    fn nan() -> Self {
        Self {
            cost_eur: f64::NAN,
            hp_cost_eur: f64::NAN,
            comfort_kh: f64::NAN,
            starts: f64::NAN,
            t_end_c: f64::NAN,
            stored_heat_change_kwh: f64::NAN,
            end_of_week_eur: f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn week(cost_eur: f64, starts: u32) -> Outcome {
        Outcome {
            cost_eur,
            hp_cost_eur: cost_eur / 2.0,
            comfort_kh: 0.5,
            starts,
            t_end_c: 21.0,
            stored_heat_change_kwh: -3.0,
            end_of_week_eur: 0.0,
        }
    }

    #[test]
    fn the_mean_is_taken_field_by_field_and_nan_of_no_weeks() {
        let m = Outcome::mean(&[week(10.0, 3), week(20.0, 6)]);
        assert_eq!(m.cost_eur, 15.0);
        assert_eq!(m.hp_cost_eur, 7.5);
        assert_eq!(m.starts, 4.5);
        assert_eq!(m.stored_heat_change_kwh, -3.0);
        let none = Outcome::mean(&[]);
        assert!(none.cost_eur.is_nan() && none.starts.is_nan() && none.end_of_week_eur.is_nan());
    }

    #[test]
    fn the_json_keys_are_the_field_names() {
        let json = serde_json::to_string(&week(10.0, 3)).unwrap();
        assert_eq!(
            json,
            r#"{"cost_eur":10.0,"hp_cost_eur":5.0,"comfort_kh":0.5,"starts":3,"t_end_c":21.0,"stored_heat_change_kwh":-3.0,"end_of_week_eur":0.0}"#
        );
        assert_eq!(
            serde_json::from_str::<Outcome>(&json).unwrap(),
            week(10.0, 3)
        );
    }
}
