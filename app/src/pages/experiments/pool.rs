//! A running experiment on a pool of Web Workers as plain Rust: which task each worker runs,
//! how far the whole is, and what the page does with each worker's message ([`WorkerPool::respond`]):
//! post the next task, show a progress line, or summarise the finished experiment. The page owns
//! the workers and only carries out the [`Reaction`].

use psc_core::BuildingParams;
use psc_core::experiment::{ExperimentConfig, Task, TaskOutput};

use crate::error::AppError;
use crate::pages::experiments::state::{
    ExperimentForm, Outcome, WorkerTimes, finish, format_seconds, plan,
};
use crate::platform::protocol::{Request, Response};
use crate::session::form::count;

/// What the page does after a worker's message.
#[derive(Debug)]
pub enum Reaction {
    /// Post this request (the next task) to the worker that wrote.
    Post(Request),
    /// Nothing: the message changed no line (a worker with no task left, a message for another page).
    Wait,
    /// Show this progress line.
    Status(String),
    /// Every task is done: stop the workers and show the summarised experiment, or why it could
    /// not be summarised.
    Done(Result<Box<Outcome>, AppError>),
    /// A worker failed: stop the experiment and say so.
    Failed(String),
}

/// The seconds left when `done` (0–1) of the work took `elapsed` seconds, at the same pace; `None`
/// while too little is done to tell.
pub fn time_left(elapsed: f64, done: f64) -> Option<f64> {
    (done > 0.01).then(|| elapsed * (1.0 - done) / done)
}

/// The scheduling of a running experiment on a pool of workers (numbered `0..size`): which task
/// each one runs and how far it is, and the outputs so far. The page owns the workers themselves
/// and posts what [`WorkerPool::next_request`] gives.
#[derive(Clone, Debug)]
pub struct WorkerPool {
    config: ExperimentConfig,
    tasks: Vec<Task>,
    next: usize,
    outputs: Vec<(usize, TaskOutput)>,
    /// Per worker: its task and the share of it done.
    current: Vec<Option<(usize, f64)>>,
    /// Per worker: when its task was posted, ms.
    posted_ms: Vec<f64>,
    times: WorkerTimes,
    started_ms: f64,
}

/// The outputs of a finished experiment, to [`finish`].
#[derive(Clone, Debug)]
pub struct Finished {
    pub config: ExperimentConfig,
    pub outputs: Vec<(usize, TaskOutput)>,
    pub seconds: f64,
    pub workers: usize,
    pub times: WorkerTimes,
}

impl WorkerPool {
    /// A pool of `workers` (at least one, at most one per task) for the `tasks` of `config`,
    /// started at `now_ms`.
    pub fn new(config: ExperimentConfig, tasks: Vec<Task>, workers: usize, now_ms: f64) -> Self {
        let n = workers.min(tasks.len()).max(1);
        Self {
            config,
            tasks,
            next: 0,
            outputs: Vec::new(),
            current: vec![None; n],
            posted_ms: vec![now_ms; n],
            times: WorkerTimes::default(),
            started_ms: now_ms,
        }
    }

    /// The pool for the experiment the form describes (with the Data page's building parameters),
    /// planned at `now_ms` for `workers` workers; an error says why it did not start.
    pub fn for_form(
        form: &ExperimentForm,
        params: Option<BuildingParams>,
        workers: usize,
        now_ms: f64,
    ) -> Result<Self, AppError> {
        let config = form
            .to_config()
            .map_err(|e| AppError::Input(format!("Not started: {e}")))?;
        let config = ExperimentConfig {
            building_params: params,
            ..config
        };
        let tasks = plan(&config)?;
        Ok(Self::new(config, tasks, workers, now_ms))
    }

    /// What to do with worker `i`'s message, arriving at `now_ms`.
    pub fn respond(&mut self, i: usize, response: Response, now_ms: f64) -> Reaction {
        let next = |pool: &mut Self| match pool.next_request(i, now_ms) {
            Some(request) => Reaction::Post(request),
            None => Reaction::Wait,
        };
        match response {
            Response::Ready => next(self),
            Response::Progress { fraction, message } => {
                Reaction::Status(self.progress(i, fraction, &message, now_ms))
            }
            Response::TaskDone { index, output } => {
                self.done(i, index, *output, now_ms);
                match self.take_finished(now_ms) {
                    Some(finished) => Reaction::Done(finished.summarise().map(Box::new)),
                    None => next(self),
                }
            }
            Response::Failed { message } => {
                Reaction::Failed(format!("The experiment failed: {message}"))
            }
            Response::Epoch(_) | Response::Trained { .. } => Reaction::Wait,
        }
    }

    /// The number of workers.
    pub fn size(&self) -> usize {
        self.current.len()
    }

    /// The next task for worker `i` as its request, posted at `now_ms`, or `None` when none is
    /// left (it is then idle).
    pub fn next_request(&mut self, i: usize, now_ms: f64) -> Option<Request> {
        if self.next >= self.tasks.len() {
            self.current[i] = None;
            return None;
        }
        let index = self.next;
        self.next += 1;
        self.current[i] = Some((index, 0.0));
        self.posted_ms[i] = now_ms;
        Some(Request::Task {
            config: Box::new(self.config.clone()),
            index,
            task: self.tasks[index].clone(),
        })
    }

    /// The share of the whole experiment done: finished tasks and the parts of running ones.
    pub fn overall(&self) -> f64 {
        let within: f64 = self.current.iter().flatten().map(|(_, f)| f).sum();
        (self.outputs.len() as f64 + within) / self.tasks.len().max(1) as f64
    }

    /// Worker `i` reports `fraction` of the whole experiment (as the core counts it in its task)
    /// and what it does; the status line at `now_ms`, with the time left.
    pub fn progress(&mut self, i: usize, fraction: f64, message: &str, now_ms: f64) -> String {
        let n = self.tasks.len() as f64;
        if let Some((index, within)) = self.current[i].as_mut() {
            *within = (fraction * n - *index as f64).clamp(0.0, 1.0);
        }
        let overall = self.overall();
        let left = time_left(self.seconds(now_ms), overall)
            .map(|s| format!(", about {} left", format_seconds(s)))
            .unwrap_or_default();
        format!(
            "{:.0} % — {message} ({} of {} done{left})",
            100.0 * overall,
            self.outputs.len(),
            count(self.tasks.len(), "task", "tasks")
        )
    }

    /// Worker `i` finished task `index`, its result arriving at `now_ms` (it is then idle).
    pub fn done(&mut self, i: usize, index: usize, output: TaskOutput, now_ms: f64) {
        self.times.busy_seconds += (now_ms - self.posted_ms[i]) / 1000.0;
        self.times.work += output.times;
        self.outputs.push((index, output));
        self.current[i] = None;
    }

    /// Once every task is done, all the outputs at `now_ms` (the pool is then spent).
    pub fn take_finished(&mut self, now_ms: f64) -> Option<Finished> {
        (!self.tasks.is_empty() && self.outputs.len() == self.tasks.len()).then(|| Finished {
            config: self.config.clone(),
            outputs: std::mem::take(&mut self.outputs),
            seconds: self.seconds(now_ms),
            workers: self.size(),
            times: self.times,
        })
    }

    fn seconds(&self, now_ms: f64) -> f64 {
        (now_ms - self.started_ms) / 1000.0
    }
}

impl Finished {
    /// The core's summary of the outputs, as the page shows and stores it.
    pub fn summarise(self) -> Result<Outcome, AppError> {
        let (summary, records) = finish(&self.config, self.outputs)
            .map_err(|e| AppError::Run(format!("The results could not be summarised: {e}")))?;
        Ok(Outcome {
            config: self.config,
            summary,
            records,
            seconds: self.seconds,
            workers: self.workers,
            times: self.times,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pages::experiments::state::DEFAULT_PRESET;
    use crate::platform::protocol::handle;
    use psc_core::experiment::preset;

    #[test]
    fn time_left_waits_until_enough_is_done() {
        assert_eq!(time_left(10.0, 0.25), Some(30.0));
        assert_eq!(time_left(10.0, 0.005), None, "too early to tell");
    }

    #[test]
    fn the_pool_hands_out_every_task_once_and_counts_progress() {
        let config = preset(DEFAULT_PRESET).unwrap();
        let tasks = plan(&config).unwrap();
        let n = tasks.len();
        assert!(n >= 2, "the smoke preset has tasks to share");
        let mut pool = WorkerPool::new(config.clone(), tasks, 8, 1_000.0);
        assert_eq!(pool.size(), n.min(8));
        let mut pool2 = WorkerPool::new(config.clone(), plan(&config).unwrap(), 0, 0.0);
        assert_eq!(pool2.size(), 1, "at least one worker");
        assert!(pool2.next_request(0, 0.0).is_some());
        // Each worker gets the next task in order.
        let Some(Request::Task { index, .. }) = pool.next_request(0, 1_000.0) else {
            panic!("a task")
        };
        assert_eq!(index, 0);
        let Some(Request::Task { index, .. }) = pool.next_request(1, 1_500.0) else {
            panic!("a task")
        };
        assert_eq!(index, 1);
        // Worker 1 is halfway through task 1 (the core counts the fraction of the experiment).
        let status = pool.progress(1, 1.5 / n as f64, "solving", 3_000.0);
        assert!((pool.overall() - 0.5 / n as f64).abs() < 1e-9);
        assert!(status.contains("— solving (0 of "), "{status}");
        let left = format_seconds((4 * n - 2) as f64);
        assert!(
            status.ends_with(&format!("of {n} tasks done, about {left} left)")),
            "{status}"
        );
        assert!(pool.take_finished(3_000.0).is_none());
        // Every task done (in any order, by any worker): the outputs, for `finish`.
        // Each task took 0.5 s of training in its worker (as the core measured it).
        let mut output = TaskOutput::default();
        output.times.trainings.count = 1;
        output.times.trainings.seconds = 0.5;
        pool.done(1, 1, output.clone(), 3_500.0);
        pool.done(0, 0, output.clone(), 4_000.0);
        assert!((pool.overall() - 2.0 / n as f64).abs() < 1e-9);
        while let Some(Request::Task { index, .. }) = pool.next_request(0, 4_000.0) {
            pool.done(0, index, output.clone(), 4_000.0);
        }
        assert!(pool.next_request(1, 4_000.0).is_none(), "none left");
        assert_eq!(pool.overall(), 1.0);
        let f = pool.take_finished(5_500.0).expect("finished");
        assert_eq!((f.outputs.len(), f.seconds, f.workers), (n, 4.5, n.min(8)));
        // Busy from posting to the result: 2 s + 3 s (the other tasks took no time).
        assert_eq!(f.times.busy_seconds, 5.0);
        assert_eq!(f.times.work.trainings.count, n);
        assert!((f.times.work.trainings.seconds - 0.5 * n as f64).abs() < 1e-9);
        let mut indices: Vec<usize> = f.outputs.iter().map(|(i, _)| *i).collect();
        indices.sort();
        assert_eq!(indices, (0..n).collect::<Vec<_>>());
    }

    #[test]
    fn the_pool_answers_each_message_until_the_experiment_is_summarised() {
        let form = ExperimentForm::for_preset(DEFAULT_PRESET);
        let mut pool = WorkerPool::for_form(&form, None, 2, 0.0).unwrap();
        let n = plan(&preset(DEFAULT_PRESET).unwrap()).unwrap().len();
        // A ready worker gets the first task.
        let first = match pool.respond(0, Response::Ready, 0.0) {
            Reaction::Post(request @ Request::Task { index: 0, .. }) => request,
            other => panic!("the first task, not {other:?}"),
        };
        let progress = Response::Progress {
            fraction: 0.5 / n as f64,
            message: "solving".into(),
        };
        let Reaction::Status(line) = pool.respond(0, progress, 1_000.0) else {
            panic!("a progress line")
        };
        assert!(line.contains("— solving (0 of "), "{line}");
        // The worker answers as a Web Worker would (its last message is the result) and gets the
        // next task until none is left.
        let work = |request: &Request| {
            let mut last = None;
            handle(&request.to_json(), &mut |r| last = Some(r));
            last.expect("the worker answers")
        };
        let mut reaction = pool.respond(0, work(&first), 2_000.0);
        let mut done = 1;
        while let Reaction::Post(request) = reaction {
            done += 1;
            reaction = pool.respond(0, work(&request), 1_000.0 * (done + 1) as f64);
        }
        assert_eq!(done, n, "every task once");
        let Reaction::Done(Ok(outcome)) = reaction else {
            panic!("the summarised experiment, not {reaction:?}")
        };
        assert_eq!(outcome.config, preset(DEFAULT_PRESET).unwrap());
        assert!(!outcome.records.is_empty() && !outcome.summary.methods.is_empty());
        assert_eq!(outcome.seconds, (1_000 * (n + 1)) as f64 / 1000.0);
        // A failing worker stops the experiment with its words.
        let Reaction::Failed(message) = pool.respond(
            1,
            Response::Failed {
                message: "out of memory".into(),
            },
            0.0,
        ) else {
            panic!("a failure")
        };
        assert_eq!(message, "The experiment failed: out of memory");
    }

    #[test]
    fn a_bad_form_does_not_start() {
        let (form, _) = ExperimentForm::from_query("#preset=smoke&runs=x");
        let e = WorkerPool::for_form(&form, None, 2, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "Not started: runs: a whole number");
    }
}
