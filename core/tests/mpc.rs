//! Model-predictive control on the 78 default weeks (26 heating weeks × 3 clusters, the training
//! building, 2021 prices): it never beats optimal control, and with perfect forecasts it keeps
//! the comfort band and the start budget in the closed loop. With persistence or day-ahead
//! forecasts (every third week each) comfort still holds (the safety rules heat where a forecast
//! was too warm); a start beyond the budget is then only ever one that comfort demanded, and the
//! diagnostics count it.

use psc_core::controller::{Forecast, Horizon, Replan};
use psc_core::controller::{Mpc, MpcSettings, OptimalControl};
use psc_core::scenario::{HEATING_WEEKS, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, simulate};

#[test]
fn mpc_never_beats_optimal_and_keeps_comfort_and_the_budget() {
    let set = ScenarioSet::new(&ScenarioConfig::default()).expect("embedded scenario");
    let mut checked = 0;
    for cluster in Cluster::ALL {
        let params = BuildingParams::for_cluster(cluster);
        for (i, &w) in HEATING_WEEKS.iter().enumerate() {
            let week = set.week(cluster, 0, w).expect("heating week");
            let optimal = simulate(&week, &params, &mut OptimalControl::default()).unwrap();
            // Re-planning when prices arrive keeps the test fast; every third week also re-plans
            // every slot with persistence forecasts.
            let mut runs = vec![(Forecast::Perfect, Replan::NewPrices)];
            if i % 3 == 0 {
                runs.push((Forecast::Persistence, Replan::EverySlot));
            }
            if i % 3 == 1 {
                runs.push((Forecast::DayAhead, Replan::OnNewInformation));
            }
            for (forecast, replan) in runs {
                let mut mpc = Mpc::new(MpcSettings {
                    forecast,
                    replan,
                    horizon: Horizon::DayAhead,
                    ..MpcSettings::default()
                });
                let t = simulate(&week, &params, &mut mpc).unwrap();
                let label = format!("cluster {cluster}, week {w}, {forecast:?}");
                assert!(
                    t.total_cost_eur >= optimal.total_cost_eur - 1e-6,
                    "{label}: mpc {} < optimal {}",
                    t.total_cost_eur,
                    optimal.total_cost_eur
                );
                assert!(
                    t.comfort_kh <= optimal.comfort_kh + 1e-6,
                    "{label}: {} K·h",
                    t.comfort_kh
                );
                let overrules = t.diagnostics.overrules.expect("mpc reports its overrules");
                let allowed = match forecast {
                    Forecast::Perfect => params.max_starts,
                    _ => params.max_starts + overrules.start_budget_overridden,
                };
                assert!(t.starts <= allowed, "{label}: {} starts", t.starts);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 78 + 27 + 27);
}
