//! Re-planning only on new information decides as re-planning every slot (docs/model.md §9.5).
//! Between two updates what mpc knows is fixed (the prices, the forecasts issued at the update,
//! the horizon's start budget and end value), so the last plan's value functions are the optimal
//! policy from every state and solving again from the measured state finds the same decision.
//!
//! Compared slot by slot on the default weeks (26 heating weeks × 3 clusters, the training
//! building) with perfect forecasts, so that what a plan expects is what happens. The computation
//! is deterministic, so the comparison cannot vary between runs; where two decisions are of equal
//! value (a tie, e.g. two half-hours of one hourly price) the two policies may pick different
//! ones, and then the weeks' costs must agree within 1e-9 relative instead. (With persistence
//! forecasts such a tie of the plan's values can be worth a little more or less in reality, as
//! the forecast was wrong, so those weeks are not compared here.)
//!
//! The normal suite checks every 13th week (6 of 78); the full 78 run with
//! `cargo test -p psc-core --release --test mpc_replan -- --ignored`.
//! Also: an experiment config with an impossible mpc setting is refused, naming it.

use psc_core::controller::{Forecast, Mpc, MpcSettings, Replan};
use psc_core::experiment::{ExperimentConfig, ExperimentError};
use psc_core::scenario::{HEATING_WEEKS, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, simulate};

/// The default weeks, every `step`-th of them, as (cluster, week).
fn default_weeks(step: usize) -> Vec<(Cluster, u32)> {
    Cluster::ALL
        .into_iter()
        .flat_map(|c| HEATING_WEEKS.iter().map(move |&w| (c, w)))
        .step_by(step)
        .collect()
}

fn compare(weeks: &[(Cluster, u32)]) {
    let set = ScenarioSet::new(&ScenarioConfig::default()).expect("embedded scenario");
    let (mut identical, mut ties) = (0, 0);
    for &(cluster, w) in weeks {
        let params = BuildingParams::for_cluster(cluster);
        let week = set.week(cluster, 0, w).expect("heating week");
        let forecast = Forecast::Perfect;
        let run = |replan| {
            let mut mpc = Mpc::new(MpcSettings {
                forecast,
                replan,
                ..MpcSettings::default()
            });
            let t = simulate(&week, &params, &mut mpc).expect("mpc controls the week");
            (t, mpc.report())
        };
        let (every, every_report) = run(Replan::EverySlot);
        let (kept, kept_report) = run(Replan::OnNewInformation);
        let label = format!("cluster {cluster}, week {w}, {forecast:?}");
        assert_eq!(every_report.solves as usize, week.slots(), "{label}");
        // One solve per update (7 a week), and a few where the state left the plan.
        assert!(
            kept_report.solves < every_report.solves / 10,
            "{label}: {kept_report:?}"
        );
        let rel = (kept.total_cost_eur - every.total_cost_eur).abs()
            / every.total_cost_eur.abs().max(1e-9);
        let first_difference = kept
            .modulation
            .iter()
            .zip(&every.modulation)
            .position(|(a, b)| (a - b).abs() > 1e-9);
        match first_difference {
            None => {
                identical += 1;
                assert_eq!(kept.starts, every.starts, "{label}");
                assert!(rel <= 1e-9, "{label}: same decisions, cost off by {rel:e}");
            }
            Some(slot) => {
                ties += 1;
                assert!(
                    rel <= 1e-9,
                    "{label}: slot {slot} decided {} instead of {}, cost {} vs {}",
                    kept.modulation[slot],
                    every.modulation[slot],
                    kept.total_cost_eur,
                    every.total_cost_eur
                );
            }
        }
    }
    eprintln!("{identical} weeks decided identically, {ties} with a tie of equal cost");
    assert_eq!(identical + ties, weeks.len());
}

#[test]
fn on_new_information_decides_as_every_slot_on_a_sample_of_the_default_weeks() {
    compare(&default_weeks(13));
}

#[test]
#[ignore = "the 78 default weeks: run with --release -- --ignored"]
fn on_new_information_decides_as_every_slot_on_the_78_default_weeks() {
    let weeks = default_weeks(1);
    assert_eq!(weeks.len(), 78);
    compare(&weeks);
}

#[test]
fn an_impossible_mpc_setting_in_an_experiment_config_names_it() {
    for (json, setting) in [
        (
            r#"{"mpc": {"prices_known_from_slot": 48}}"#,
            "prices_known_from_slot",
        ),
        (
            r#"{"mpc": {"soft_comfort_eur_per_kh": -1.0}}"#,
            "soft_comfort_eur_per_kh",
        ),
    ] {
        let err = ExperimentConfig::from_json(json).unwrap_err();
        assert!(
            matches!(err, ExperimentError::Invalid { field: "mpc", .. }),
            "{err}"
        );
        assert!(err.to_string().contains(setting), "{err}");
    }
    assert!(ExperimentConfig::from_json(r#"{"mpc": {"replan": "every-slot"}}"#).is_ok());
}
