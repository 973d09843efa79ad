//! DAgger (`psc-ann-dagger`): the expert's value functions label any state with the expert's
//! decision, the data set grows by the visited states of every round, and the method runs in an
//! experiment, seeded and reproducibly.

use psc_core::building::{BuildingParams, Cluster};
use psc_core::controller::PscMl;
use psc_core::controller::{Controller, Psc};
use psc_core::controller::{OptimalControl, OptimalSettings};
use psc_core::experiment::{Experiment, ExperimentConfig, ExperimentError, WeekSource, preset};
use psc_core::imitation::{
    FeatureRecorder, VisitedState, dagger_week, expert_label, expert_value_functions,
};
use psc_core::learning::{Dataset, MlpConfig, ModelConfig, train};
use psc_core::milp::week_dp::{self, ValueFunctions, value_functions};
use psc_core::milp::{WeekCoefficients, WeekOptions};
use psc_core::simulation::simulate;
use psc_core::week::SLOTS_PER_WEEK;
use psc_core::{Method, ModelKind};
use std::ops::ControlFlow;

mod support;
use support::Synthetic;

static SOURCE: Synthetic = Synthetic { scale: 1.0 };

/// Reads a whole schedule off the value functions, from the start state on.
fn greedy(vf: &ValueFunctions, coef: &WeekCoefficients, max_starts: u32) -> Vec<f64> {
    let (mut temp, mut starts, mut running) = (coef.t_start_c, 0u32, false);
    let mut out = Vec::new();
    for t in 0..coef.slots() {
        let x = vf
            .decide(t, temp, max_starts - starts, running)
            .expect("a feasible decision on the optimal trajectory");
        if x > 0.0 && !running {
            starts += 1;
        }
        running = x > 0.0;
        temp += coef.gain_k[t] * x - coef.drop_k[t];
        out.push(x);
    }
    out
}

#[test]
fn labels_reproduce_the_optimal_schedule_along_its_own_trajectory() {
    for (max_starts, soft) in [(28, false), (4, false), (2, false), (3, true)] {
        let params = BuildingParams {
            max_starts,
            ..BuildingParams::for_cluster(Cluster::C50)
        };
        let week = SOURCE.week(Cluster::C50, 0, 3).unwrap();
        let coef = WeekCoefficients::new(&week, &params);
        let options = WeekOptions {
            soft_comfort_eur_per_kh: soft.then_some(100.0),
            ..WeekOptions::default()
        };
        let exhaustive = week_dp::solve_exhaustive(&coef, &options);
        let vf = value_functions(&coef, &options).expect("a feasible week");
        assert_eq!(vf.slots(), week.slots());
        // The forward pass and the labels are one decision rule: bit for bit the same schedule.
        assert_eq!(
            greedy(&vf, &coef, max_starts),
            exhaustive.schedule,
            "{max_starts} starts"
        );
        assert!((vf.objective() - exhaustive.objective).abs() < 1e-6);
        // And the same optimum as the expert's own (shortcut) solve.
        let fast = week_dp::solve(&coef, &options);
        assert!(
            (fast.objective - exhaustive.objective).abs() < 1e-6 * fast.objective.abs(),
            "{max_starts} starts: {} vs {}",
            fast.objective,
            exhaustive.objective
        );
    }
}

#[test]
fn expert_labels_along_optimal_control_give_its_cost() {
    // The labels of the states optimal control visits (the expert as the runner runs it, replayed
    // in the simulator) are optimal decisions: replaying the labels costs what optimal control
    // costs, and no fallback is needed.
    let params = BuildingParams::for_cluster(Cluster::C50);
    let week = SOURCE.week(Cluster::C50, 1, 40).unwrap();
    let mut expert = OptimalControl::default();
    let mut recorder = FeatureRecorder::new(&mut expert);
    let traj = simulate(&week, &params, &mut recorder).unwrap();
    let states = recorder.states.clone();
    assert_eq!(states.len(), week.slots());
    let vf = expert_value_functions(&week, &params, &OptimalSettings::default()).unwrap();
    let report = traj.diagnostics.solver.unwrap();
    assert!((vf.objective() - report.objective_eur).abs() < 1e-6);
    let mut labels = Vec::new();
    for s in &states {
        let (x, fallback) = expert_label(&vf, &week, &params, s);
        assert!(!fallback, "slot {}", s.slot);
        labels.push(x);
    }
    let mut replay = psc_core::controller::Schedule::new(Method::Optimal, labels.clone());
    let replayed = simulate(&week, &params, &mut replay).unwrap();
    assert!((replayed.total_cost_eur - traj.total_cost_eur).abs() < 1e-6);
    // The first label is the expert's first decision (same state, same optimum; ties aside the
    // whole schedule agrees).
    let agree = labels
        .iter()
        .zip(&traj.modulation)
        .filter(|(a, b)| (*a - *b).abs() < 1e-9)
        .count();
    assert!(
        agree * 10 >= 9 * labels.len(),
        "{agree} of {}",
        labels.len()
    );
}

#[test]
fn states_off_the_expert_trajectory_get_labels_or_a_documented_fallback() {
    let params = BuildingParams::for_cluster(Cluster::C50);
    let week = SOURCE.week(Cluster::C50, 0, 5).unwrap();
    let vf = expert_value_functions(&week, &params, &OptimalSettings::default()).unwrap();
    // PSC visits other states; each gets a label off or in [min, 1].
    let mut psc = Psc;
    let mut recorder = FeatureRecorder::new(&mut psc);
    simulate(&week, &params, &mut recorder).unwrap();
    for s in &recorder.states {
        let (x, _) = expert_label(&vf, &week, &params, s);
        assert!(x == 0.0 || (params.min_modulation..=1.0).contains(&x));
    }
    // Below T_min with hard comfort no decision is feasible: the label heats (least modulation
    // that keeps T_min, here beyond reach: full power) and says it is a fallback.
    let cold = VisitedState {
        slot: 10,
        t_prev_c: params.t_min_c - 5.0,
        starts_so_far: 0,
        running_prev: false,
    };
    assert_eq!(
        vf.decide(cold.slot, cold.t_prev_c, params.max_starts, false),
        None
    );
    let (x, fallback) = expert_label(&vf, &week, &params, &cold);
    assert!(fallback && x >= params.min_modulation);
    // Out of range.
    assert_eq!(vf.decide(week.slots(), params.t_start_c, 1, false), None);
    // With no start left and the pump off, the only feasible decision is to stay off (if any).
    let warm = params.t_max_c - 0.1;
    if let Some(x) = vf.decide(20, warm, 0, false) {
        assert_eq!(x, 0.0);
    }
}

#[test]
fn a_dagger_week_labels_every_visited_slot() {
    let params = BuildingParams::for_cluster(Cluster::C50);
    let week = SOURCE.week(Cluster::C50, 0, 6).unwrap();
    let vf = expert_value_functions(&week, &params, &OptimalSettings::default()).unwrap();
    // A crude model trained on PSC's decisions stands in for the behaviour-cloning model.
    let mut psc = Psc;
    let (traj, rows) = psc_core::imitation::features_along(&week, &params, &mut psc).unwrap();
    let data = Dataset::new(rows, traj.modulation).unwrap();
    let outcome = train(&ModelConfig::Mlp(tiny_mlp()), &data, 7, &mut |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let mut controller = PscMl::with_method(Method::PSC_ANN_DAGGER, &outcome.model);
    assert_eq!(controller.method(), Method::PSC_ANN_DAGGER);
    assert_eq!(PscMl::new(&outcome.model).method(), Method::PSC_ANN);
    let (rows, traj, fallbacks) = dagger_week(&week, &params, &mut controller, &vf).unwrap();
    assert_eq!(rows.len(), week.slots());
    assert_eq!(traj.method, Method::PSC_ANN_DAGGER);
    assert!(fallbacks <= rows.len());
    assert!(
        rows.y
            .iter()
            .all(|&x| x == 0.0 || (params.min_modulation..=1.0).contains(&x))
    );
}

fn tiny_mlp() -> MlpConfig {
    MlpConfig {
        hidden_layers: 2,
        neurons: 16,
        epochs: 4,
        ..MlpConfig::default()
    }
}

fn dagger_config(rounds: usize) -> ExperimentConfig {
    ExperimentConfig {
        name: "dagger-test".into(),
        clusters: vec![Cluster::C50],
        evaluation_buildings: vec![1],
        test_weeks: vec![2],
        training_weeks: 2,
        runs: 1,
        methods: vec![
            Method::Optimal,
            Method::Conventional,
            Method::Psc,
            Method::PSC_ANN,
            Method::PSC_ANN_DAGGER,
        ],
        mlp: tiny_mlp(),
        dagger_rounds: rounds,
        ..ExperimentConfig::default()
    }
}

fn run(config: ExperimentConfig) -> Experiment<'static> {
    let mut exp = Experiment::new(config, &SOURCE).unwrap();
    exp.run(&mut |_| ControlFlow::Continue(())).unwrap();
    exp
}

#[test]
fn a_dagger_experiment_runs_end_to_end_and_its_data_grows_per_round() {
    let rounds = 2;
    let exp = run(dagger_config(rounds));
    assert!(exp.notes().is_empty(), "{:?}", exp.notes());
    let find = |m: Method| {
        exp.records()
            .iter()
            .find(|r| r.method == m)
            .unwrap_or_else(|| panic!("no {m} record"))
    };
    let bc_rows = 2 * SLOTS_PER_WEEK;
    let bc = find(Method::PSC_ANN);
    let dagger = find(Method::PSC_ANN_DAGGER);
    assert_eq!(bc.training_rows, Some(bc_rows));
    // Behaviour-cloning rows + rounds × (one visited state per slot of every training week).
    assert_eq!(dagger.training_rows, Some(bc_rows + rounds * bc_rows));
    assert_eq!(dagger.variant, "");
    assert!(dagger.overrule_total.is_some() && dagger.validation_mse.is_some());
    assert!(dagger.outcome.cost_eur > 0.0);
    assert_eq!(exp.records().len(), 5);
    // Only behaviour cloning reports a loss curve.
    assert_eq!(exp.loss_curves().len(), 1);
    let summary = exp.summary();
    assert!(
        summary
            .methods
            .iter()
            .any(|m| m.method == Method::PSC_ANN_DAGGER)
    );
    // Zero rounds is behaviour cloning under the DAgger name.
    let exp0 = run(ExperimentConfig {
        methods: vec![Method::PSC_ANN_DAGGER],
        ..dagger_config(0)
    });
    assert_eq!(exp0.records()[0].training_rows, Some(bc_rows));
}

/// DAgger starts from its behaviour-cloning twin's seed: with zero rounds it is PSC-ANN, record for
/// record, so the comparison with PSC-ANN is paired.
#[test]
fn with_zero_rounds_dagger_is_its_behaviour_cloning_twin() {
    let exp = run(ExperimentConfig {
        methods: vec![Method::PSC_ANN, Method::PSC_ANN_DAGGER],
        ..dagger_config(0)
    });
    let cost = |m: Method| {
        exp.records()
            .iter()
            .find(|r| r.method == m)
            .map(|r| (r.outcome.cost_eur, r.outcome.starts, r.validation_mse))
            .unwrap()
    };
    assert_eq!(cost(Method::PSC_ANN), cost(Method::PSC_ANN_DAGGER));
}

#[test]
fn dagger_runs_are_seeded_and_reproducible() {
    let config = ExperimentConfig {
        methods: vec![Method::PSC_ANN, Method::PSC_ANN_DAGGER],
        ..dagger_config(1)
    };
    let a = run(config.clone());
    let b = run(config.clone());
    assert_eq!(a.records(), b.records());
    // Another seed trains other models.
    let c = run(ExperimentConfig { seed: 9, ..config });
    assert_ne!(
        a.records()
            .iter()
            .map(|r| r.outcome.cost_eur)
            .collect::<Vec<_>>(),
        c.records()
            .iter()
            .map(|r| r.outcome.cost_eur)
            .collect::<Vec<_>>()
    );
}

#[test]
fn dagger_needs_the_optimal_expert_and_few_rounds() {
    let bad = |config: ExperimentConfig| match Experiment::new(config, &SOURCE) {
        Err(ExperimentError::Invalid { field, .. }) => field,
        Err(e) => panic!("unexpected {e}"),
        Ok(_) => panic!("accepted"),
    };
    assert_eq!(
        bad(ExperimentConfig {
            expert: Method::Psc,
            ..dagger_config(1)
        }),
        "expert"
    );
    assert_eq!(bad(dagger_config(11)), "dagger_rounds");
    // Round-trips through JSON, rounds included.
    let config = dagger_config(3);
    assert_eq!(
        ExperimentConfig::from_json(&config.to_json()).unwrap(),
        config
    );
}

#[test]
fn the_dagger_presets_compare_behaviour_cloning_with_dagger() {
    for name in ["dagger", "dagger-small"] {
        let c = preset(name).unwrap();
        c.validate().unwrap();
        assert_eq!(c.clusters.len(), 3);
        assert!(
            c.methods.contains(&Method::PSC_ANN) && c.methods.contains(&Method::PSC_ANN_DAGGER)
        );
        assert_eq!(c.methods.len(), 5);
    }
    let full = preset("dagger").unwrap();
    assert_eq!(
        (
            full.evaluation_buildings.len(),
            full.test_weeks.len(),
            full.runs
        ),
        (20, 20, 3)
    );
    let small = preset("dagger-small").unwrap();
    assert_eq!(
        (
            small.evaluation_buildings.len(),
            small.test_weeks.len(),
            small.runs
        ),
        (2, 2, 1)
    );
    assert_eq!(
        "psc-gbdt-dagger".parse::<Method>(),
        Ok(Method::Dagger(ModelKind::Boosting))
    );
}
