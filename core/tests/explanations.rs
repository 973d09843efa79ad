//! The explanation of every slot holds what the controller really used: recomputing the decision
//! from the explained fields (and the state the trajectory records) gives the decided modulation.

use psc_core::controller::psc::psc_modulation;
use psc_core::controller::psc_ml::overrule;
use psc_core::controller::{Mpc, MpcSettings, Observation, OverruleCounts, Psc, PscMl, Rule};
use psc_core::learning::{Features, Regressor};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{
    BuildingParams, Cluster, ModelKind, Trajectory, Week, simulate, simulate_explained,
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
