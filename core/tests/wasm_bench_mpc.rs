#![cfg(target_arch = "wasm32")]
//! Not a test: the wasm half of `cargo xtask bench mpc`. It controls the bench's weeks with optimal
//! control and model-predictive control in the browser and prints one line per week and method,
//! `BENCH <method>_c<cluster>_w<week> <seconds> <cost>`, which the xtask joins with its native run.
//! The weeks come at compile time in `PSC_BENCH_MPC` (`clusters=25,50,80 weeks=2,6`), as for
//! `wasm_bench_milp.rs`.

use psc_core::controller::{Controller, Forecast, Mpc, MpcSettings, OptimalControl, Replan};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, simulate};
use wasm_bindgen_test::{console_log, wasm_bindgen_test};

fn now_ms() -> f64 {
    js_sys::Reflect::get(&js_sys::global(), &"performance".into())
        .ok()
        .and_then(|p| {
            let now = js_sys::Reflect::get(&p, &"now".into()).ok()?;
            js_sys::Function::from(now).call0(&p).ok()?.as_f64()
        })
        .unwrap_or_else(js_sys::Date::now)
}

#[wasm_bindgen_test]
#[ignore]
fn bench_mpc_weeks() {
    let spec = option_env!("PSC_BENCH_MPC").unwrap_or("clusters=25,50,80 weeks=2,6");
    let mut clusters = Cluster::ALL.to_vec();
    let mut weeks = vec![2, 6];
    for item in spec.split_whitespace() {
        let (key, value) = item.split_once('=').expect("key=value");
        match key {
            "clusters" => clusters = value.split(',').map(|c| c.parse().unwrap()).collect(),
            "weeks" => weeks = value.split(',').map(|w| w.parse().unwrap()).collect(),
            other => panic!("PSC_BENCH_MPC: unknown key `{other}`"),
        }
    }
    let set = ScenarioSet::new(&ScenarioConfig::default()).unwrap();
    for cluster in clusters {
        let params = BuildingParams::for_cluster(cluster);
        for &w in &weeks {
            let week = set.week(cluster, 0, w).unwrap();
            // Optimal control, then mpc under every re-planning policy, named as the native half.
            let mut methods: Vec<(String, Box<dyn Controller>)> =
                vec![("optimal".into(), Box::new(OptimalControl::default()))];
            for replan in Replan::ALL {
                let settings = MpcSettings {
                    replan,
                    forecast: Forecast::Persistence,
                    ..MpcSettings::default()
                };
                methods.push((format!("mpc-{replan}"), Box::new(Mpc::new(settings))));
            }
            for (name, mut controller) in methods {
                let started = now_ms();
                let t = simulate(&week, &params, controller.as_mut()).unwrap();
                console_log!(
                    "BENCH {name}_c{cluster}_w{w:02} {} {:?}",
                    (now_ms() - started) / 1e3,
                    t.total_cost_eur
                );
            }
        }
    }
}
