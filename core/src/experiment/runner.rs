//! The experiment as a list of small, independent [`Task`]s. [`Experiment::step`] runs the next one;
//! [`Experiment::run_task`] runs any one (a worker can take a task, return its [`TaskOutput`] and the
//! main thread [`Experiment::absorb`]s it). Expert schedules are cached per (cluster, building, week),
//! so each week is solved once per experiment.

use super::ExperimentError;
use super::config::ExperimentConfig;
use crate::building::{BuildingParams, Cluster};
use crate::controller::optimal::OptimalSettings;
use crate::controller::{self, Controller, OverruleCounts, PscMl, Schedule};
use crate::imitation::{dagger_week, expert_value_functions, expert_week};
use crate::learning::{Dataset, EpochReport, ModelConfig, Regressor, TrainOutcome, train};
use crate::method::Method;
use crate::milp::week_dp::ValueFunctions;
use crate::outcome::Outcome;
use crate::scenario::{HEATING_WEEKS, ScenarioError, ScenarioSet};
use crate::simulation::{Trajectory, simulate};
use crate::week::Week;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::ControlFlow;

/// Where the weeks and building parameters come from: the embedded scenarios, or anything else
/// (imported data, synthetic weeks in tests).
pub trait WeekSource {
    /// The data of `week` (1–52) of a building (0 = the training building) of a cluster.
    fn week(&self, cluster: Cluster, building: usize, week: u32) -> Result<Week, ScenarioError>;

    /// The storage and heat pump of a building; by default the cluster's (docs/model.md §11.1).
    fn params(&self, cluster: Cluster, _building: usize) -> BuildingParams {
        BuildingParams::for_cluster(cluster)
    }
}

impl WeekSource for ScenarioSet {
    fn week(&self, cluster: Cluster, building: usize, week: u32) -> Result<Week, ScenarioError> {
        ScenarioSet::week(self, cluster, building, week)
    }
}

/// One unit of work.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "task", rename_all = "kebab-case")]
pub enum Task {
    /// The methods without a model (optimal, conventional, PSC, MPC) on every evaluation building.
    Baselines {
        /// The cluster of the test week.
        cluster: Cluster,
        /// The test week, 1–52.
        week: u32,
    },
    /// Draw training weeks, build the data, train every model, control the week on every building.
    Learn {
        /// The cluster of the test week.
        cluster: Cluster,
        /// The test week, 1–52.
        week: u32,
        /// The 0-based run: which draw of training weeks and model seeds.
        run: usize,
    },
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Task::Baselines { cluster, week } => {
                write!(f, "cluster {cluster}, week {week}: reference methods")
            }
            Task::Learn { cluster, week, run } => {
                write!(f, "cluster {cluster}, week {week}, run {}: PSC-ML", run + 1)
            }
        }
    }
}

/// A progress report; `fraction` is the share of the whole experiment done. The callback that gets
/// it answers `Continue` to go on or `Break` to cancel the experiment
/// ([`ExperimentError::Cancelled`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Index of the task running (0-based).
    pub task: usize,
    /// Number of tasks of the experiment.
    pub tasks: usize,
    /// Share of the whole experiment done, 0–1.
    pub fraction: f64,
    /// What is being done, in words (task, model, epoch).
    pub message: String,
}

/// One evaluated (cluster, building, week, run, method[, variant]): a row of `records.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The cluster of the building.
    pub cluster: Cluster,
    /// The building controlled, one of the evaluation buildings (1–20 by default).
    pub building: usize,
    /// The test week, 1–52.
    pub week: u32,
    /// 0-based run.
    pub run: usize,
    /// The method that controlled the week.
    pub method: Method,
    /// Hyperparameter variant or `self` (trained on the building itself); empty for the default.
    pub variant: String,
    /// What the week came to; its fields are columns of their own (`cost_eur` … `end_of_week_eur`).
    #[serde(flatten)]
    pub outcome: Outcome,
    /// The building whose expert schedules trained the model (PSC-ML only).
    pub training_building: Option<usize>,
    /// Rows the model was trained on, incl. DAgger's added rows (PSC-ML only).
    pub training_rows: Option<usize>,
    /// Training time in s, when the experiment has a clock (PSC-ML only).
    pub training_seconds: Option<f64>,
    /// MSE on the 30 % validation split in modulation units (PSC-ML only).
    pub validation_mse: Option<f64>,
    /// The 1-based epoch whose weights were kept (PSC-ANN only).
    pub best_epoch: Option<usize>,
    /// Proposals changed by any rule except `start_budget_overridden` ([`OverruleCounts::total`]);
    /// the `overrule_*` fields are the counts per rule, all for PSC-ML only.
    pub overrule_total: Option<u32>,
    /// Proposals outside [0, 1], clipped.
    pub overrule_clipped: Option<u32>,
    /// Proposals below half the minimum modulation, switched off.
    pub overrule_off_small: Option<u32>,
    /// Proposals between half the minimum modulation and the minimum, lifted to it.
    pub overrule_lifted_to_min: Option<u32>,
    /// Slots heated because the storage would have fallen below T_min.
    pub overrule_comfort_heat: Option<u32>,
    /// Slots reduced or switched off because the storage would have risen above T_max.
    pub overrule_comfort_cool: Option<u32>,
    /// Starts blocked because the week's start budget was spent.
    pub overrule_start_budget: Option<u32>,
    /// Starts beyond the spent budget that comfort demanded.
    pub overrule_start_budget_overridden: Option<u32>,
}

impl Record {
    fn new(cluster: Cluster, building: usize, week: u32, run: usize, traj: &Trajectory) -> Self {
        let overrules = traj.diagnostics.overrules;
        let d = |count: fn(&OverruleCounts) -> u32| overrules.as_ref().map(count);
        Self {
            cluster,
            building,
            week,
            run,
            method: traj.method,
            variant: String::new(),
            outcome: Outcome::of(traj),
            training_building: None,
            training_rows: None,
            training_seconds: None,
            validation_mse: None,
            best_epoch: None,
            overrule_total: d(OverruleCounts::total),
            overrule_clipped: d(|c| c.clipped),
            overrule_off_small: d(|c| c.off_small),
            overrule_lifted_to_min: d(|c| c.lifted_to_min),
            overrule_comfort_heat: d(|c| c.comfort_heat),
            overrule_comfort_cool: d(|c| c.comfort_cool),
            overrule_start_budget: d(|c| c.start_budget),
            overrule_start_budget_overridden: d(|c| c.start_budget_overridden),
        }
    }
}

/// Training and validation loss per epoch of one trained MLP (Figure 4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LossCurve {
    /// The cluster of the test week.
    pub cluster: Cluster,
    /// The test week the model was trained for, 1–52.
    pub week: u32,
    /// The 0-based run.
    pub run: usize,
    /// Hyperparameter variant or `self`; empty for the default.
    pub variant: String,
    /// The building whose expert schedules trained the model.
    pub training_building: usize,
    /// The 1-based epoch whose weights were kept.
    pub best_epoch: Option<usize>,
    /// Training and validation loss of every epoch, in order.
    pub epochs: Vec<EpochReport>,
}

/// An expert week's key and its schedule (or why there is none).
pub type SolvedWeek = ((Cluster, usize, u32), ExpertSchedule);

/// The expert's schedule of a week, or why it has none (an infeasible week, say). A failed week is
/// not an error of the experiment: it is cached, reported as a note and sent between workers and
/// shards like a schedule, so the reason travels as text.
pub type ExpertSchedule = Result<Vec<f64>, NoSchedule>;

/// Why the expert produced no schedule for a week.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("{reason}")]
pub struct NoSchedule {
    /// The expert's error, in words (e.g. the week has no comfortable schedule).
    pub reason: String,
}

/// What a task produced.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskOutput {
    /// One record per evaluated building and method.
    pub records: Vec<Record>,
    /// The loss curves of the MLPs trained in the task.
    pub loss_curves: Vec<LossCurve>,
    /// Weeks that could not be used (an infeasible expert week, say), in words.
    pub notes: Vec<String>,
    /// Expert schedules solved during the task, to merge into the main cache.
    pub solved: Vec<SolvedWeek>,
    /// Where the task's time went (seconds only when the experiment has a clock).
    #[serde(default)]
    pub times: TaskTimes,
}

/// How often a kind of work ran in a task and how long it took in total, in seconds of the
/// experiment's clock (0 without one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WorkTime {
    /// How many times it ran.
    pub count: usize,
    /// Their time in total, s.
    pub seconds: f64,
}

impl WorkTime {
    /// Counts one more run that took `seconds` (if there is a clock).
    fn add(&mut self, seconds: Option<f64>) {
        self.count += 1;
        self.seconds += seconds.unwrap_or(0.0);
    }
}

/// Where a task's time went, to see what an experiment costs: the expert's optimal weeks (solved,
/// not served from the cache; DAgger's value functions included), the trainings (DAgger's rounds
/// included) and the evaluations (every method controlling a test week, the expert's replay
/// included). What is left of a task's time is setup, training data and DAgger's roll-outs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskTimes {
    /// Optimal weeks solved by the expert.
    pub expert_weeks: WorkTime,
    /// Models trained.
    pub trainings: WorkTime,
    /// Weeks controlled by a method for a record.
    pub evaluations: WorkTime,
}

impl std::fmt::Display for TaskTimes {
    /// `optimal weeks 41.2 s (1278), trainings 80.1 s (180), evaluations 20.5 s (6000)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kinds = [
            ("optimal weeks", self.expert_weeks),
            ("trainings", self.trainings),
            ("evaluations", self.evaluations),
        ];
        for (i, (name, w)) in kinds.into_iter().enumerate() {
            let sep = if i == 0 { "" } else { ", " };
            write!(f, "{sep}{name} {:.1} s ({})", w.seconds, w.count)?;
        }
        Ok(())
    }
}

impl std::ops::AddAssign for WorkTime {
    fn add_assign(&mut self, other: Self) {
        self.count += other.count;
        self.seconds += other.seconds;
    }
}

impl std::ops::AddAssign for TaskTimes {
    /// Sums the times of several tasks (of one worker or of all).
    fn add_assign(&mut self, other: Self) {
        self.expert_weeks += other.expert_weeks;
        self.trainings += other.trainings;
        self.evaluations += other.evaluations;
    }
}

/// The expert's schedules per (cluster, building, week); failures are cached too, so an infeasible
/// week is tried once.
#[derive(Clone, Debug, Default)]
pub struct ExpertCache {
    schedules: BTreeMap<(Cluster, usize, u32), ExpertSchedule>,
    /// Weeks solved (cache misses).
    pub solved: usize,
    /// Weeks served from the cache.
    pub hits: usize,
}

impl ExpertCache {
    /// Weeks in the cache, with or without a schedule.
    pub fn len(&self) -> usize {
        self.schedules.len()
    }

    /// Whether no week has been cached yet.
    pub fn is_empty(&self) -> bool {
        self.schedules.is_empty()
    }

    /// Stores the schedule (or failure) of a (cluster, building, week), e.g. one a worker solved.
    pub fn insert(&mut self, key: (Cluster, usize, u32), value: ExpertSchedule) {
        self.schedules.insert(key, value);
    }
}

/// A stable 64-bit mix of several numbers (splitmix64 steps), for per-task seeds.
fn mix(parts: &[u64]) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for &p in parts {
        let mut z = h ^ p.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h = z ^ (z >> 31);
    }
    h
}

/// The controller of a method that needs no model, with the experiment's settings.
fn reference_controller(
    method: Method,
    config: &ExperimentConfig,
) -> Result<Box<dyn Controller>, ExperimentError> {
    controller::model_free_controller(method, &config.mpc, config.profile)
        .ok_or_else(|| ExperimentError::Unavailable(method.to_string()))
}

/// A training week of DAgger: its number, data and the expert's value functions.
type DaggerWeek = (u32, Week, ValueFunctions);

/// What one DAgger training needs besides the data.
struct DaggerRun<'a> {
    method: Method,
    config: &'a ModelConfig,
    params: &'a BuildingParams,
    experts: &'a [DaggerWeek],
    seed: u64,
    label: &'a str,
}

/// A planned experiment and the results of the tasks run so far; runs task by task so that the
/// app can report progress, cancel, or hand tasks to workers.
pub struct Experiment<'s> {
    config: ExperimentConfig,
    source: &'s dyn WeekSource,
    tasks: Vec<Task>,
    next: usize,
    cache: ExpertCache,
    records: Vec<Record>,
    loss_curves: Vec<LossCurve>,
    notes: Vec<String>,
    clock: Option<Box<dyn Fn() -> f64 + 's>>,
}

impl<'s> Experiment<'s> {
    /// Validates the configuration and plans the tasks.
    pub fn new(
        config: ExperimentConfig,
        source: &'s dyn WeekSource,
    ) -> Result<Self, ExperimentError> {
        config.validate()?;
        let needs_expert = config.methods.iter().any(|m| m.is_learned());
        if needs_expert {
            reference_controller(config.expert, &config)?;
        }
        for &m in config.methods.iter().filter(|m| !m.is_learned()) {
            reference_controller(m, &config)?;
        }
        let mut tasks = Vec::new();
        for &cluster in &config.clusters {
            for &week in &config.test_weeks {
                if config.methods.iter().any(|m| !m.is_learned()) {
                    tasks.push(Task::Baselines { cluster, week });
                }
                if needs_expert {
                    for run in 0..config.runs {
                        tasks.push(Task::Learn { cluster, week, run });
                    }
                }
            }
        }
        Ok(Self {
            config,
            source,
            tasks,
            next: 0,
            cache: ExpertCache::default(),
            records: Vec::new(),
            loss_curves: Vec::new(),
            notes: Vec::new(),
            clock: None,
        })
    }

    /// A clock in seconds (e.g. `Instant` natively, `performance.now()/1000` in the browser), used
    /// only to record training times.
    pub fn with_clock(mut self, clock: impl Fn() -> f64 + 's) -> Self {
        self.clock = Some(Box::new(clock));
        self
    }

    /// The building's parameters: the configuration's, else the source's under the experiment's
    /// profile, with the experiment's end of the week.
    fn params(&self, cluster: Cluster, building: usize) -> BuildingParams {
        let params = self.config.building_params.clone().unwrap_or_else(|| {
            let source = self.source.params(cluster, building);
            self.config.profile.building(source)
        });
        BuildingParams {
            end_of_week: self.config.end_of_week,
            ..params
        }
    }

    /// The validated configuration.
    pub fn config(&self) -> &ExperimentConfig {
        &self.config
    }

    /// Every task of the experiment, in the order they run.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// Index of the task [`Self::step`] runs next.
    pub fn next_task(&self) -> usize {
        self.next
    }

    /// Whether every task has run.
    pub fn is_done(&self) -> bool {
        self.next >= self.tasks.len()
    }

    /// The records of the tasks run so far.
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// The loss curves of the MLPs trained so far.
    pub fn loss_curves(&self) -> &[LossCurve] {
        &self.loss_curves
    }

    /// Weeks that could not be used so far, in words.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The expert schedules solved so far, with hit counts.
    pub fn cache(&self) -> &ExpertCache {
        &self.cache
    }

    /// Table 2, the improvements and the loss curves of the records so far.
    pub fn summary(&self) -> super::Summary {
        super::summarise(
            &self.config.name,
            &self.records,
            &self.loss_curves,
            &self.notes,
        )
    }

    /// Runs the next task; returns `false` when there was none left.
    pub fn step(
        &mut self,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<bool, ExperimentError> {
        let Some(task) = self.tasks.get(self.next).cloned() else {
            return Ok(false);
        };
        let output = self.run_task(self.next, &task, progress)?;
        self.absorb(output);
        self.next += 1;
        Ok(true)
    }

    /// Runs every remaining task.
    pub fn run(
        &mut self,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<(), ExperimentError> {
        while self.step(progress)? {}
        Ok(())
    }

    /// Merges a task's output (from [`Self::run_task`], possibly run elsewhere).
    pub fn absorb(&mut self, output: TaskOutput) {
        self.records.extend(output.records);
        self.loss_curves.extend(output.loss_curves);
        self.notes.extend(output.notes);
        for (key, value) in output.solved {
            self.cache.insert(key, value);
        }
    }

    fn now(&self) -> Option<f64> {
        self.clock.as_ref().map(|c| c())
    }

    /// Seconds since the clock read `start`.
    fn since(&self, start: Option<f64>) -> Option<f64> {
        Some(self.now()? - start?)
    }

    fn report(
        &self,
        index: usize,
        within: f64,
        message: String,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<(), ExperimentError> {
        let tasks = self.tasks.len().max(1);
        let p = Progress {
            task: index,
            tasks,
            fraction: ((index as f64 + within.clamp(0.0, 1.0)) / tasks as f64).min(1.0),
            message,
        };
        match progress(&p) {
            ControlFlow::Continue(()) => Ok(()),
            ControlFlow::Break(()) => Err(ExperimentError::Cancelled),
        }
    }

    fn week(&self, cluster: Cluster, building: usize, week: u32) -> Result<Week, ExperimentError> {
        Ok(self.source.week(cluster, building, week)?)
    }

    /// The expert's schedule of a week, from the cache or solved now (and recorded in the task's
    /// `solved` weeks and times).
    fn expert_schedule(
        &mut self,
        cluster: Cluster,
        building: usize,
        week: u32,
        out: &mut TaskOutput,
    ) -> Result<ExpertSchedule, ExperimentError> {
        let key = (cluster, building, week);
        if let Some(found) = self.cache.schedules.get(&key) {
            self.cache.hits += 1;
            return Ok(found.clone());
        }
        let data = self.week(cluster, building, week)?;
        let params = self.params(cluster, building);
        let mut expert = reference_controller(self.config.expert, &self.config)?;
        let start = self.now();
        let result = simulate(&data, &params, expert.as_mut())
            .map(|t| t.modulation)
            .map_err(|e| NoSchedule {
                reason: e.to_string(),
            });
        out.times.expert_weeks.add(self.since(start));
        self.cache.solved += 1;
        self.cache.insert(key, result.clone());
        out.solved.push((key, result.clone()));
        Ok(result)
    }

    /// The training data of a building over some weeks: features along the expert's trajectory and
    /// its modulation as label. Weeks without an expert schedule are skipped with a note.
    fn training_data(
        &mut self,
        cluster: Cluster,
        building: usize,
        weeks: &[u32],
        out: &mut TaskOutput,
    ) -> Result<Dataset, ExperimentError> {
        let params = self.params(cluster, building);
        let mut data = Dataset::default();
        for &w in weeks {
            match self.expert_schedule(cluster, building, w, out)? {
                Ok(schedule) => {
                    let week = self.week(cluster, building, w)?;
                    let mut replay = Schedule::new(self.config.expert, schedule);
                    let (rows, _) = expert_week(&week, &params, &mut replay)?;
                    data.extend(rows);
                }
                Err(e) => out.notes.push(format!(
                    "cluster {cluster}, building {building}, week {w}: no {} schedule for training ({e})",
                    self.config.expert
                )),
            }
        }
        Ok(data)
    }

    /// The training weeks of a (cluster, test week, run): drawn from the other heating weeks.
    pub fn training_weeks(&self, cluster: Cluster, week: u32, run: usize) -> Vec<u32> {
        let mut candidates: Vec<u32> = HEATING_WEEKS
            .iter()
            .copied()
            .filter(|&w| w != week)
            .collect();
        let seed = mix(&[
            self.config.seed,
            u64::from(cluster.kwh_per_m2a()),
            u64::from(week),
            run as u64,
        ]);
        candidates.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        candidates.truncate(self.config.training_weeks);
        candidates.sort_unstable();
        candidates
    }

    /// Runs one task (index `index` of [`Self::tasks`], for progress) and returns what it produced.
    pub fn run_task(
        &mut self,
        index: usize,
        task: &Task,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<TaskOutput, ExperimentError> {
        self.report(index, 0.0, task.to_string(), progress)?;
        let mut out = TaskOutput::default();
        match *task {
            Task::Baselines { cluster, week } => {
                self.baselines(index, cluster, week, &mut out, progress)?
            }
            Task::Learn { cluster, week, run } => {
                self.learn(index, cluster, week, run, &mut out, progress)?
            }
        }
        Ok(out)
    }

    fn baselines(
        &mut self,
        index: usize,
        cluster: Cluster,
        week: u32,
        out: &mut TaskOutput,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<(), ExperimentError> {
        let methods: Vec<Method> = self
            .config
            .methods
            .iter()
            .copied()
            .filter(|m| !m.is_learned())
            .collect();
        let buildings = self.config.evaluation_buildings.clone();
        for (i, &building) in buildings.iter().enumerate() {
            let data = self.week(cluster, building, week)?;
            let params = self.params(cluster, building);
            for &method in &methods {
                // The expert's schedule is cached: replaying it is the same closed loop.
                let expert_schedule = if method == self.config.expert {
                    Some(self.expert_schedule(cluster, building, week, out)?)
                } else {
                    None
                };
                let start = self.now();
                let traj = if let Some(schedule) = expert_schedule {
                    match schedule {
                        Ok(s) => simulate(&data, &params, &mut Schedule::new(method, s)),
                        Err(e) => {
                            out.notes.push(format!(
                                "cluster {cluster}, building {building}, week {week}: {method} failed ({e})"
                            ));
                            continue;
                        }
                    }
                } else {
                    simulate(
                        &data,
                        &params,
                        reference_controller(method, &self.config)?.as_mut(),
                    )
                };
                out.times.evaluations.add(self.since(start));
                let traj = match traj {
                    Ok(t) => t,
                    Err(e) => {
                        out.notes.push(format!(
                            "cluster {cluster}, building {building}, week {week}: {method} failed ({e})"
                        ));
                        continue;
                    }
                };
                for run in 0..self.config.runs {
                    out.records
                        .push(Record::new(cluster, building, week, run, &traj));
                }
            }
            self.report(
                index,
                (i + 1) as f64 / buildings.len() as f64,
                format!("cluster {cluster}, week {week}: reference methods on building {building}"),
                progress,
            )?;
        }
        Ok(())
    }

    fn train_model(
        &self,
        index: usize,
        config: &ModelConfig,
        data: &Dataset,
        seed: u64,
        label: &str,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<(TrainOutcome, Option<f64>), ExperimentError> {
        if data.len() < 2 {
            return Err(ExperimentError::NoTrainingData(label.to_string()));
        }
        let start = self.now();
        let mut cancelled = false;
        let outcome = train(config, data, seed, &mut |e: &EpochReport| {
            let message = format!(
                "{label}: epoch {} of {}, validation loss {:.4}",
                e.epoch, e.epochs, e.validation_loss
            );
            if self.report(index, 0.5, message, progress).is_err() {
                cancelled = true;
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })?;
        if cancelled {
            return Err(ExperimentError::Cancelled);
        }
        Ok((outcome, self.since(start)))
    }

    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        method: Method,
        cluster: Cluster,
        building: usize,
        week: u32,
        run: usize,
        variant: &str,
        trained: &(TrainOutcome, Option<f64>),
        training_building: usize,
        training_rows: usize,
    ) -> Result<Record, ExperimentError> {
        let data = self.week(cluster, building, week)?;
        let params = self.params(cluster, building);
        let model: &dyn Regressor = &trained.0.model;
        let mut controller = PscMl::with_method(method, model);
        let traj = simulate(&data, &params, &mut controller)?;
        let mut r = Record::new(cluster, building, week, run, &traj);
        r.variant = variant.to_string();
        r.training_building = Some(training_building);
        r.training_rows = Some(training_rows);
        r.training_seconds = trained.1;
        r.validation_mse = Some(trained.0.validation_mse);
        r.best_epoch = trained.0.best_epoch;
        Ok(r)
    }

    /// The expert's value functions of a building's training weeks (weeks without any are skipped
    /// with a note). The expert is optimal control with its default settings, as in
    /// [`reference_controller`].
    fn dagger_experts(
        &self,
        cluster: Cluster,
        building: usize,
        weeks: &[u32],
        out: &mut TaskOutput,
    ) -> Result<Vec<DaggerWeek>, ExperimentError> {
        let params = self.params(cluster, building);
        let settings = OptimalSettings::default();
        let mut experts = Vec::with_capacity(weeks.len());
        for &w in weeks {
            let week = self.week(cluster, building, w)?;
            let start = self.now();
            let value_functions = expert_value_functions(&week, &params, &settings);
            out.times.expert_weeks.add(self.since(start));
            match value_functions {
                Some(vf) => experts.push((w, week, vf)),
                None => out.notes.push(format!(
                    "cluster {cluster}, building {building}, week {w}: no optimal value functions for DAgger"
                )),
            }
        }
        Ok(experts)
    }

    /// DAgger after behaviour cloning (`trained` on `data`): each round runs the current model on
    /// every training week, labels the states it visits with the expert's decisions, adds them to
    /// the data and retrains with the same configuration and seed. Returns the final model (its
    /// training time: behaviour cloning plus all rounds) and the final number of rows.
    fn dagger(
        &self,
        index: usize,
        run: &DaggerRun<'_>,
        mut data: Dataset,
        mut trained: (TrainOutcome, Option<f64>),
        out: &mut TaskOutput,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<((TrainOutcome, Option<f64>), usize), ExperimentError> {
        let bc_seconds = trained.1;
        let start = self.now();
        let rounds = self.config.dagger_rounds;
        let (mut visited, mut fallbacks) = (0usize, 0usize);
        for round in 0..rounds {
            let mut added = Dataset::default();
            for (w, week, vf) in run.experts {
                let model: &dyn Regressor = &trained.0.model;
                let mut controller = PscMl::with_method(run.method, model);
                match dagger_week(week, run.params, &mut controller, vf) {
                    Ok((rows, _, fb)) => {
                        visited += rows.len();
                        fallbacks += fb;
                        added.extend(rows);
                    }
                    Err(e) => out
                        .notes
                        .push(format!("{}: DAgger week {w} failed ({e})", run.label)),
                }
            }
            data.extend(added);
            let label = format!("{}, DAgger round {}/{rounds}", run.label, round + 1);
            trained = self.train_model(index, run.config, &data, run.seed, &label, progress)?;
            out.times.trainings.add(trained.1);
        }
        if fallbacks > 0 {
            out.notes.push(format!(
                "{}: {fallbacks} of {visited} visited states had no feasible optimal decision; \
                 labelled with the least modulation that keeps T_min",
                run.label
            ));
        }
        trained.1 = match (bc_seconds, start, self.now()) {
            (Some(bc), Some(a), Some(b)) => Some(bc + (b - a)),
            _ => None,
        };
        Ok((trained, data.len()))
    }

    fn learn(
        &mut self,
        index: usize,
        cluster: Cluster,
        week: u32,
        run: usize,
        out: &mut TaskOutput,
        progress: &mut dyn FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<(), ExperimentError> {
        let weeks = self.training_weeks(cluster, week, run);
        let tb = self.config.training_building;
        let mut sources = vec![(tb, None)];
        if self.config.self_training {
            sources.extend(
                self.config
                    .evaluation_buildings
                    .iter()
                    .map(|&b| (b, Some(b))),
            );
        }
        let models = self.config.models();
        let buildings = self.config.evaluation_buildings.clone();
        for (si, &(train_building, only)) in sources.iter().enumerate() {
            self.report(
                index,
                si as f64 / sources.len() as f64,
                format!(
                    "cluster {cluster}, week {week}: expert schedules of building {train_building}"
                ),
                progress,
            )?;
            let data = self.training_data(cluster, train_building, &weeks, out)?;
            // The expert's value functions of the training weeks, for the DAgger methods: computed
            // once, reused by every round and every such method.
            let mut experts: Option<Vec<DaggerWeek>> = None;
            for (mi, (method, variant, model_config)) in models.iter().enumerate() {
                // DAgger starts from its behaviour-cloning twin's seed, so that round 0 is the
                // very PSC-ML model it is compared with (a paired comparison).
                let seed_index = match method {
                    Method::Dagger(kind) => models
                        .iter()
                        .position(|(m, v, _)| *m == Method::PscMl(*kind) && v == variant)
                        .unwrap_or(mi),
                    _ => mi,
                };
                let variant = match only {
                    Some(_) if variant.is_empty() => "self".to_string(),
                    Some(_) => format!("self/{variant}"),
                    None => variant.clone(),
                };
                let label = format!(
                    "cluster {cluster}, week {week}, run {}: {}{}",
                    run + 1,
                    method.label(),
                    if variant.is_empty() {
                        String::new()
                    } else {
                        format!(" [{variant}]")
                    }
                );
                let seed = mix(&[
                    self.config.seed,
                    u64::from(cluster.kwh_per_m2a()),
                    u64::from(week),
                    run as u64,
                    seed_index as u64,
                    train_building as u64,
                ]);
                let trained =
                    self.train_model(index, model_config, &data, seed, &label, progress)?;
                out.times.trainings.add(trained.1);
                let (trained, rows) = if method.is_dagger() {
                    let experts = match &mut experts {
                        Some(e) => e,
                        None => experts.insert(self.dagger_experts(
                            cluster,
                            train_building,
                            &weeks,
                            out,
                        )?),
                    };
                    let params = self.params(cluster, train_building);
                    let run = DaggerRun {
                        method: *method,
                        config: model_config,
                        params: &params,
                        experts,
                        seed,
                        label: &label,
                    };
                    self.dagger(index, &run, data.clone(), trained, out, progress)?
                } else {
                    (trained, data.len())
                };
                // A DAgger model's loss curve would mix with its behaviour-cloning twin's.
                if !trained.0.epochs.is_empty() && !method.is_dagger() {
                    out.loss_curves.push(LossCurve {
                        cluster,
                        week,
                        run,
                        variant: variant.clone(),
                        training_building: train_building,
                        best_epoch: trained.0.best_epoch,
                        epochs: trained.0.epochs.clone(),
                    });
                }
                let targets: Vec<usize> = match only {
                    Some(b) => vec![b],
                    None => buildings.clone(),
                };
                for &building in &targets {
                    let start = self.now();
                    out.records.push(self.evaluate(
                        *method,
                        cluster,
                        building,
                        week,
                        run,
                        &variant,
                        &trained,
                        train_building,
                        rows,
                    )?);
                    out.times.evaluations.add(self.since(start));
                }
            }
        }
        self.report(
            index,
            1.0,
            format!("cluster {cluster}, week {week}, run {}: done", run + 1),
            progress,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(method: Method, overrules: Option<OverruleCounts>) -> Record {
        let mut r = Record {
            cluster: Cluster::C25,
            building: 3,
            week: 7,
            run: 1,
            method,
            variant: "self".into(),
            outcome: Outcome {
                cost_eur: 31.25,
                hp_cost_eur: 12.1,
                comfort_kh: 0.0,
                starts: 9,
                t_end_c: 20.75,
                stored_heat_change_kwh: -1.0 / 3.0,
                end_of_week_eur: 0.1,
            },
            training_building: Some(0),
            training_rows: Some(2016),
            training_seconds: None,
            validation_mse: Some(1e-5),
            best_epoch: Some(12),
            overrule_total: None,
            overrule_clipped: None,
            overrule_off_small: None,
            overrule_lifted_to_min: None,
            overrule_comfort_heat: None,
            overrule_comfort_cool: None,
            overrule_start_budget: None,
            overrule_start_budget_overridden: None,
        };
        if let Some(c) = overrules {
            r.overrule_total = Some(c.total());
            r.overrule_clipped = Some(c.clipped);
            r.overrule_start_budget_overridden = Some(c.start_budget_overridden);
        }
        r
    }

    /// Workers, the app's page and shard files pass records as JSON: the outcome's fields sit
    /// beside the others, as before there was an outcome, and read back to the same record.
    #[test]
    fn a_record_reads_back_from_its_json_with_the_outcome_fields_at_the_top() {
        let counts = OverruleCounts {
            clipped: 2,
            start_budget_overridden: 1,
            ..OverruleCounts::default()
        };
        let output = TaskOutput {
            records: vec![
                record(Method::PSC_ANN, Some(counts)),
                record(Method::Conventional, None),
            ],
            ..TaskOutput::default()
        };
        let json = serde_json::to_string(&output).unwrap();
        let back: TaskOutput = serde_json::from_str(&json).unwrap();
        assert_eq!(back, output);

        let value = serde_json::to_value(&output.records[0]).unwrap();
        let keys: Vec<&str> = value
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        for key in [
            "cost_eur",
            "hp_cost_eur",
            "comfort_kh",
            "starts",
            "t_end_c",
            "stored_heat_change_kwh",
            "end_of_week_eur",
        ] {
            assert!(keys.contains(&key), "{key} in {keys:?}");
        }
        assert!(!keys.contains(&"outcome"));
        assert_eq!(value["starts"], 9);
        assert_eq!(value["stored_heat_change_kwh"], -1.0 / 3.0);
    }

    #[test]
    fn the_columns_of_records_csv_keep_their_order() {
        let csv = super::super::to_csv(&[record(Method::Psc, None)]).unwrap();
        let header = csv.lines().next().unwrap();
        assert_eq!(
            header,
            "cluster,building,week,run,method,variant,cost_eur,hp_cost_eur,comfort_kh,starts,\
             t_end_c,stored_heat_change_kwh,end_of_week_eur,training_building,training_rows,\
             training_seconds,validation_mse,best_epoch,overrule_total,overrule_clipped,\
             overrule_off_small,overrule_lifted_to_min,overrule_comfort_heat,\
             overrule_comfort_cool,overrule_start_budget,overrule_start_budget_overridden"
        );
        assert_eq!(
            csv.lines().nth(1).unwrap(),
            "25,3,7,1,psc,self,31.25,12.1,0.0,9,20.75,-0.3333333333333333,0.1,0,2016,,0.00001,12,,,,,,,,"
        );
    }
}
