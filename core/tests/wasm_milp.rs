#![cfg(target_arch = "wasm32")]
//! The exact week solver in the browser: a fixture week solved to the HiGHS reference optimum.

use psc_core::building::BuildingParams;
use psc_core::controller::optimal::OptimalControl;
use psc_core::milp::Status;
use psc_core::milp::week::{WeekCoefficients, WeekOptions};
use psc_core::milp::week_dp;
use psc_core::simulate;
use psc_core::week::Week;
use wasm_bindgen_test::wasm_bindgen_test;

/// c50_w10 of `shared/fixtures/milp` (HiGHS: 46.67712005222856 € for the heat pump).
const CSV: &str = include_str!("../../../shared/fixtures/milp/c50_w10.csv");
const REFERENCE_HP_EUR: f64 = 46.677_120_052_228_56;

fn week() -> Week {
    let mut cols: [Vec<f64>; 4] = Default::default();
    for line in CSV.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<f64> = line.split(',').map(|v| v.trim().parse().unwrap()).collect();
        for k in 0..4 {
            cols[k].push(f[k + 1]);
        }
    }
    let [p, t, q, e] = cols;
    Week::new(p, t, q, e).unwrap()
}

#[wasm_bindgen_test]
fn solves_a_fixture_week_exactly() {
    let week = week();
    let params = BuildingParams::default();
    let res = week_dp::solve(
        &WeekCoefficients::new(&week, &params),
        &WeekOptions::default(),
    );
    assert_eq!(res.status, Status::Optimal);
    assert!(res.gap < 1e-9);
    // The CSV holds rounded inputs; see tests/milp_fixtures.rs for the tolerance.
    assert!((res.hp_cost_eur - REFERENCE_HP_EUR).abs() < 1e-6 * REFERENCE_HP_EUR + 2e-4);
    assert!(res.starts <= params.max_starts);

    let mut control = OptimalControl::default();
    let traj = simulate(&week, &params, &mut control).unwrap();
    assert!((traj.hp_cost_eur - res.hp_cost_eur).abs() < 1e-9);
    assert!(traj.comfort_kh < 1e-6);
}
