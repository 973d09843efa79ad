//! The core in WebAssembly: a week with conventional control and PSC, the physics and the embedded
//! scenarios, run by wasm-bindgen-test. The mode is chosen by the environment, not pinned here:
//! `WASM_BINDGEN_USE_BROWSER=1 cargo test -p psc-core --target wasm32-unknown-unknown` runs them in
//! headless Chromium (as `cargo xtask test` does), without it they run in Node.
#![cfg(target_arch = "wasm32")]

use psc_core::Method;
use psc_core::controller::{ConventionalControl, Psc};
use psc_core::scenario::{HEATING_WEEKS, ScenarioConfig, ScenarioSet};
use psc_core::week::{SLOTS_PER_DAY, SLOTS_PER_WEEK};
use psc_core::{BuildingParams, Cluster, Controller, Trajectory, Week, simulate};
use wasm_bindgen_test::wasm_bindgen_test;

/// A winter week with a strong daily price cycle, so a price-aware method has something to gain.
fn cycling_week() -> Week {
    use std::f64::consts::TAU;
    let day = |t: usize| t as f64 / SLOTS_PER_DAY as f64;
    let price = (0..SLOTS_PER_WEEK + SLOTS_PER_DAY - 1)
        .map(|t| 30.0 + 12.0 * (TAU * day(t)).sin())
        .collect();
    let t_out: Vec<f64> = (0..SLOTS_PER_WEEK)
        .map(|t| 1.0 + 3.0 * (TAU * (day(t) - 0.4)).sin())
        .collect();
    let q_heat = t_out.iter().map(|t| 550.0 * (18.0 - t)).collect();
    let p_el = vec![1500.0; SLOTS_PER_WEEK];
    Week {
        price_ct_kwh: price,
        t_out_c: t_out,
        q_heat_w: q_heat,
        p_el_w: p_el,
    }
    .checked()
    .expect("valid week")
}

fn run(week: &Week, params: &BuildingParams, controller: &mut dyn Controller) -> Trajectory {
    simulate(week, params, controller).expect("simulation runs")
}

/// Heat in − demand − losses = C·ΔT, slot by slot and over the week.
fn assert_energy_balance(week: &Week, params: &BuildingParams, t: &Trajectory) {
    let dt = params.slot_seconds;
    let c = params.storage_capacity_j_per_k;
    let mut t_prev = params.t_start_c;
    let mut net_j = 0.0;
    for slot in 0..week.slots() {
        let slot_j = (t.heat_w[slot] - week.q_heat_w[slot] - params.storage_loss_w) * dt;
        let stored_j = c * (t.temperature_c[slot] - t_prev);
        assert!(
            (slot_j - stored_j).abs() <= 1e-6 * slot_j.abs().max(c),
            "{} slot {slot}: {slot_j} J in, {stored_j} J stored",
            t.method
        );
        net_j += slot_j;
        t_prev = t.temperature_c[slot];
    }
    let week_stored = c * (t.temperature_c[week.slots() - 1] - params.t_start_c);
    assert!(
        (net_j - week_stored).abs() <= 1e-6 * c,
        "{}: week balance {net_j} J vs {week_stored} J",
        t.method
    );
}

/// Admissible modulation, starts counted off→on, cost the sum of the slots.
fn assert_bookkeeping(week: &Week, params: &BuildingParams, t: &Trajectory) {
    assert_eq!(t.modulation.len(), week.slots());
    for &x in &t.modulation {
        assert!(
            x == 0.0 || (params.min_modulation..=1.0).contains(&x),
            "{}: modulation {x}",
            t.method
        );
    }
    let mut starts = 0;
    let mut prev = false;
    for on in t.running() {
        starts += u32::from(on && !prev);
        prev = on;
    }
    assert_eq!(t.starts, starts, "{}", t.method);
    let sum: f64 = t.cost_eur.iter().sum();
    assert!((sum - t.total_cost_eur).abs() < 1e-9, "{}", t.method);
    assert!(t.hp_cost_eur > 0.0 && t.hp_cost_eur < t.total_cost_eur);
}

#[wasm_bindgen_test]
fn conventional_control_holds_22_degrees() {
    let week = cycling_week();
    let params = BuildingParams::for_cluster(Cluster::C50);
    let t = run(&week, &params, &mut ConventionalControl::default());
    assert_energy_balance(&week, &params, &t);
    assert_bookkeeping(&week, &params, &t);
    assert_eq!(t.comfort_kh, 0.0, "a 12 kW heat pump can hold this week");
    let mean = t.temperature_c.iter().sum::<f64>() / t.temperature_c.len() as f64;
    assert!((mean - 22.0).abs() < 0.5, "mean storage temperature {mean}");
}

#[wasm_bindgen_test]
fn psc_shifts_to_cheap_hours_within_the_band() {
    let week = cycling_week();
    let params = BuildingParams::for_cluster(Cluster::C50);
    let cc = run(&week, &params, &mut ConventionalControl::default());
    let psc = run(&week, &params, &mut Psc);
    assert_energy_balance(&week, &params, &psc);
    assert_bookkeeping(&week, &params, &psc);
    assert!(
        psc.comfort_kh < 0.5,
        "PSC's guards keep the band: {}",
        psc.comfort_kh
    );
    // The price each method paid on average for its heat-pump electricity.
    let paid = |t: &Trajectory| {
        let energy: f64 = t.hp_power_w.iter().sum();
        let weighted: f64 = t
            .hp_power_w
            .iter()
            .zip(&week.price_ct_kwh)
            .map(|(p, c)| p * c)
            .sum();
        weighted / energy
    };
    assert!(
        paid(&psc) < paid(&cc) - 1.0,
        "PSC pays {} ct/kWh on average, conventional {}",
        paid(&psc),
        paid(&cc)
    );
}

#[wasm_bindgen_test]
fn every_method_runs_on_real_weeks_in_wasm() {
    let set =
        ScenarioSet::new(&ScenarioConfig::default()).expect("embedded scenarios load in wasm");
    for (cluster, building, week_no) in [
        (Cluster::C25, 0, 1),
        (Cluster::C50, 7, 45),
        (Cluster::C80, 20, 52),
    ] {
        let week = set.week(cluster, building, week_no).expect("heating week");
        assert_eq!(week.slots(), SLOTS_PER_WEEK);
        assert!(week.price_ct_kwh.len() > week.slots(), "look-ahead prices");
        let params = BuildingParams::for_cluster(cluster);
        for method in [Method::Conventional, Method::Psc] {
            let mut controller = psc_core::controller::reference_controller(method).unwrap();
            let t = run(&week, &params, controller.as_mut());
            assert_eq!(t.method, method);
            assert_energy_balance(&week, &params, &t);
            assert_bookkeeping(&week, &params, &t);
            // Simulating is deterministic: the same week gives the same trajectory.
            let mut again = psc_core::controller::reference_controller(method).unwrap();
            assert_eq!(t, run(&week, &params, again.as_mut()));
        }
    }
    assert_eq!(HEATING_WEEKS.len(), 26);
}
