//! The explanation of every slot holds what the controller really used: recomputing the decision
//! from the explained fields (and the state the trajectory records) gives the decided modulation.

use psc_core::controller::{
    Forecast, Mpc, MpcSettings, Observation, OptimalControl, OverruleCounts, Psc, PscMl, Rule,
    overrule, psc_modulation,
};
use psc_core::learning::{Features, Regressor};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{
    BuildingParams, Cluster, EndOfWeek, ModelKind, Trajectory, Week, simulate, simulate_explained,
};

/// A model that needs no training and proposes values the rules have to correct: the product of
/// the storage and price factors, stretched past both ends of [0, 1].
struct Stretched;

impl Regressor for Stretched {
    fn kind(&self) -> ModelKind {
        ModelKind::Mlp
    }
    fn predict(&self, x: &Features) -> f64 {
        1.4 * x[3] * x[4] - 0.1
    }
}

fn week() -> (Week, BuildingParams) {
    let set = ScenarioSet::new(&ScenarioConfig::default()).expect("embedded scenario");
    let params = BuildingParams {
        max_starts: 10,
        ..BuildingParams::for_cluster(Cluster::C50)
    };
    (set.week(Cluster::C50, 2, 6).expect("week 6"), params)
}

/// The observation of slot `t`, rebuilt from the trajectory.
fn observation<'a>(
    t: usize,
    traj: &Trajectory,
    week: &'a Week,
    params: &'a BuildingParams,
) -> Observation<'a> {
    let running: Vec<bool> = traj.running().collect();
    Observation {
        slot: t,
        t_prev_c: if t == 0 {
            params.t_start_c
        } else {
            traj.temperature_c[t - 1]
        },
        running_prev: t > 0 && running[t - 1],
        starts_so_far: (0..t)
            .filter(|&u| running[u] && (u == 0 || !running[u - 1]))
            .count() as u32,
        week,
        params,
    }
}

#[test]
fn psc_decides_from_its_two_factors() {
    let (week, params) = week();
    let traj = simulate_explained(&week, &params, &mut Psc).unwrap();
    assert_eq!(traj.explanations.len(), week.slots());
    for (t, e) in traj.explanations.iter().enumerate() {
        let (sf, pf) = (e.storage_factor.unwrap(), e.price_factor.unwrap());
        let x = params.admissible_modulation(psc_modulation(sf, pf, params.min_modulation));
        assert_eq!(x, traj.modulation[t], "slot {t}");
    }
    // Explaining changes nothing, and plain runs carry no explanations.
    let plain = simulate(&week, &params, &mut Psc).unwrap();
    assert!(plain.explanations.is_empty());
    assert_eq!(plain.modulation, traj.modulation);
}

#[test]
fn psc_ml_decides_from_its_proposal_and_names_the_rule() {
    let (week, params) = week();
    let model = Stretched;
    let traj = simulate_explained(&week, &params, &mut PscMl::new(&model)).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for (t, e) in traj.explanations.iter().enumerate() {
        let obs = observation(t, &traj, &week, &params);
        let mut counts = OverruleCounts::default();
        let x = overrule(e.proposal.unwrap(), &obs, &mut counts);
        assert_eq!(
            params.admissible_modulation(x),
            traj.modulation[t],
            "slot {t}"
        );
        let rule = e.rule.unwrap();
        assert_eq!(rule, Rule::from_counts(&OverruleCounts::default(), &counts));
        if rule == Rule::Proposal {
            assert_eq!(x, e.proposal.unwrap());
        }
        seen.insert(format!("{rule:?}"));
    }
    // The stretched proposals meet several rules, so the test sees more than one.
    assert!(seen.len() >= 3, "{seen:?}");
}

#[test]
fn mpc_explains_its_plan() {
    let (week, params) = week();
    let mut mpc = Mpc::new(MpcSettings::default());
    let traj = simulate_explained(&week, &params, &mut mpc).unwrap();
    for (t, e) in traj.explanations.iter().enumerate() {
        let planned = e.proposal.unwrap();
        match e.rule.unwrap() {
            Rule::Proposal => assert_eq!(planned, traj.modulation[t], "slot {t}"),
            _ => {
                let obs = observation(t, &traj, &week, &params);
                let x = overrule(planned, &obs, &mut OverruleCounts::default());
                assert_eq!(
                    params.admissible_modulation(x),
                    traj.modulation[t],
                    "slot {t}"
                );
            }
        }
    }
}

/// Optimal control and model-predictive control heat above the minimum modulation only where the
/// heat costs (price ÷ COP) no more than the value functions say it is worth, except where the
/// slot ends at a threshold (heating just enough to save a later start or minimum-modulation run);
/// the value at the end of the week is what the end of the week pays for heat. mpc with perfect
/// forecasts: a forecast issued hours before prices the plan's heat at the forecast's COP and
/// aims at the forecast's temperatures, not the real ones compared here.
#[test]
fn value_functions_explain_when_heating_pays() {
    let (week, base) = week();
    for end_of_week in EndOfWeek::ALL {
        for max_starts in [10, 200] {
            let params = BuildingParams {
                end_of_week,
                max_starts,
                ..base.clone()
            };
            let optimal =
                simulate_explained(&week, &params, &mut OptimalControl::default()).unwrap();
            let perfect = MpcSettings {
                forecast: Forecast::Perfect,
                ..MpcSettings::default()
            };
            let mpc = simulate_explained(&week, &params, &mut Mpc::new(perfect)).unwrap();
            for traj in [&optimal, &mpc] {
                let mut marginal = 0;
                for (t, e) in traj.explanations.iter().enumerate() {
                    let cost = e.heat_cost_eur_per_kwh.unwrap();
                    let price = week.price_ct_kwh[t] / 100.0;
                    assert!((cost - price / params.cop(week.t_out_c[t])).abs() < 1e-12);
                    let (Some(value), Some(threshold)) =
                        (e.heat_value_eur_per_kwh, e.heat_threshold)
                    else {
                        assert_eq!(traj.method, psc_core::Method::Mpc, "slot {t}");
                        continue;
                    };
                    if traj.modulation[t] > params.min_modulation + 1e-9 && !threshold {
                        marginal += 1;
                        assert!(
                            cost <= value + 1e-9,
                            "{} {end_of_week:?} slot {t}: heat at {cost:.5} €/kWh worth {value:.5}",
                            traj.method
                        );
                    }
                }
                assert!(marginal >= 20, "{}: {marginal} marginal slots", traj.method);
            }
            // After the last slot only the end of the week values the heat.
            let last = optimal.explanations.last().unwrap();
            let end_value = match end_of_week {
                EndOfWeek::Valued => {
                    params.heat_price_eur_per_kwh(&week.price_ct_kwh, &week.t_out_c)
                }
                EndOfWeek::Free | EndOfWeek::AsStarted => 0.0,
            };
            assert!(
                (last.heat_value_eur_per_kwh.unwrap() - end_value).abs() < 1e-9,
                "{end_of_week:?}: {last:?}"
            );
            // Slots decided without value functions carry no heat prices.
            let psc = simulate_explained(&week, &params, &mut Psc).unwrap();
            assert!(
                psc.explanations
                    .iter()
                    .all(|e| e.heat_value_eur_per_kwh.is_none())
            );
        }
    }
}
