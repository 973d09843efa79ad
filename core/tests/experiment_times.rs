//! Where a task's time went ([`TaskTimes`]): every optimal week solved, model trained and week
//! evaluated is counted once, and timed with the caller's clock (none: no seconds).

use std::cell::Cell;
use std::ops::ControlFlow;

use psc_core::experiment::{Experiment, ExperimentConfig, TaskTimes, preset};
use psc_core::scenario::ScenarioSet;
use psc_core::{Method, ModelKind};

/// Two buildings, one test week, two training weeks, a small MLP and a small forest.
fn config() -> ExperimentConfig {
    let mut c = preset("smoke").unwrap();
    c.methods = vec![
        Method::Optimal,
        Method::Conventional,
        Method::PSC_ANN,
        Method::PscMl(ModelKind::Forest),
    ];
    c.training_weeks = 2;
    c.mlp.epochs = 2;
    c
}

/// Runs every task and sums their times.
fn times(experiment: &mut Experiment<'_>) -> TaskTimes {
    let mut sum = TaskTimes::default();
    for (index, task) in experiment.tasks().to_vec().iter().enumerate() {
        let output = experiment
            .run_task(index, task, &mut |_| ControlFlow::Continue(()))
            .unwrap();
        sum += output.times;
        experiment.absorb(output);
    }
    sum
}

#[test]
fn every_solve_training_and_evaluation_is_counted_and_timed() {
    let set = ScenarioSet::new(&config().scenario).unwrap();
    // A clock that advances one second per reading: each timed piece of work reads it twice, so
    // it took exactly one second, and anything timed twice or not stopped would show.
    let ticks = Cell::new(0.0);
    let mut timed = Experiment::new(config(), &set).unwrap().with_clock(|| {
        ticks.set(ticks.get() + 1.0);
        ticks.get()
    });
    let t = times(&mut timed);
    let buildings = config().evaluation_buildings.len();
    // The optimal weeks of both evaluation buildings and the training building's two weeks.
    assert_eq!(t.expert_weeks.count, buildings + 2);
    assert_eq!(t.expert_weeks.count, timed.cache().solved);
    assert_eq!(t.trainings.count, 2, "one MLP and one forest");
    // Optimal and conventional control, then both models, on every building.
    assert_eq!(t.evaluations.count, 4 * buildings);
    assert_eq!(timed.records().len(), t.evaluations.count, "one run");
    for kind in [t.expert_weeks, t.trainings, t.evaluations] {
        assert_eq!(kind.seconds, kind.count as f64, "{t}");
    }
    assert!(
        t.to_string()
            .starts_with("optimal weeks 4.0 s (4), trainings 2.0 s (2)")
    );

    // Without a clock the same work is counted, and takes no time.
    let mut untimed = Experiment::new(config(), &set).unwrap();
    let u = times(&mut untimed);
    assert_eq!(
        [u.expert_weeks.count, u.trainings.count, u.evaluations.count],
        [t.expert_weeks.count, t.trainings.count, t.evaluations.count]
    );
    assert_eq!(
        u.expert_weeks.seconds + u.trainings.seconds + u.evaluations.seconds,
        0.0
    );
    assert_eq!(untimed.records().len(), timed.records().len());
}

/// The progress of a task speaks of the methods as the pages do (`PSC-ANN: epoch 2 of 2`), not by
/// their codes.
#[test]
fn progress_names_the_methods_by_their_labels() {
    let set = ScenarioSet::new(&config().scenario).unwrap();
    let mut experiment = Experiment::new(config(), &set).unwrap();
    let mut messages = Vec::new();
    for (index, task) in experiment.tasks().to_vec().iter().enumerate() {
        let output = experiment
            .run_task(index, task, &mut |p| {
                messages.push(p.message.clone());
                ControlFlow::Continue(())
            })
            .unwrap();
        experiment.absorb(output);
    }
    let ann = Method::PSC_ANN.label();
    assert!(
        messages
            .iter()
            .any(|m| m.contains(&format!("run 1: {ann}: epoch 2 of 2, validation loss "))),
        "{messages:#?}"
    );
    assert!(
        messages.iter().all(|m| !m.contains(Method::PSC_ANN.name())),
        "{messages:#?}"
    );
}
