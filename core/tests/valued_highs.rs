//! Optimal control under the `valued` end of the week is the exact optimum of the problem it is
//! compared on: on exported weeks its cost (replayed by the simulator, end-of-week charge included)
//! equals HiGHS's optimum of the same MILP (`tests/data/milp/valued_highs.txt`, with provenance).

use psc_core::controller::OptimalControl;
use psc_core::scenario::{PriceYear, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, EndOfWeek, simulate};

const HIGHS: &str = include_str!("data/milp/valued_highs.txt");

#[test]
fn optimal_control_under_valued_equals_highs() {
    let config = ScenarioConfig {
        price_year: PriceYear::Y2021,
        ..ScenarioConfig::default()
    };
    let set = ScenarioSet::new(&config).unwrap();
    let mut checked = 0;
    for line in HIGHS.lines().filter(|l| !l.starts_with('#')) {
        let cols: Vec<&str> = line.split_whitespace().collect();
        let cluster = Cluster::from_kwh_per_m2a(cols[0].parse().unwrap()).unwrap();
        let week_number: u32 = cols[1].parse().unwrap();
        let highs: f64 = cols[2].parse().unwrap();
        assert_eq!(cols[3], "Optimal");
        let week = set.week(cluster, 0, week_number).unwrap();
        let params = BuildingParams {
            end_of_week: EndOfWeek::Valued,
            ..BuildingParams::for_cluster(cluster)
        };
        let traj = simulate(&week, &params, &mut OptimalControl::default()).unwrap();
        // HiGHS stops within its relative gap of 1e-6; the file keeps 6 decimals.
        assert!(
            (traj.total_cost_eur - highs).abs() <= 1e-6 * highs.abs() + 1e-6,
            "c{cluster} week {week_number}: ours {} vs HiGHS {highs}",
            traj.total_cost_eur
        );
        assert!(traj.end_of_week_eur != 0.0 || traj.t_end_c == params.t_start_c);
        checked += 1;
    }
    assert_eq!(checked, 15);
}
