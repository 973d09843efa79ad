//! The experiment's tasks on several threads. The core stays free of threads (it is the browser's
//! core too): like the app's worker pool, each thread holds its own [`Experiment`] over its own copy
//! of the scenario data and runs whole tasks; the main thread absorbs their outputs in task order,
//! so the records are the same, byte for byte but for the wall-clock column, for any thread count.

use anyhow::{Result, anyhow};
use psc_core::experiment::{Experiment, ExperimentConfig, TaskOutput, WeekSource};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Which tasks to run: all of them, or the `index`-th (0-based) of `count` deterministic slices
/// (round robin over the task list, which alternates reference and learning tasks week by week, so
/// every slice gets its share of optimal weeks and trainings).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slice {
    pub index: usize,
    pub count: usize,
}

impl Slice {
    pub const ALL: Slice = Slice { index: 0, count: 1 };

    pub fn contains(self, task: usize) -> bool {
        task % self.count == self.index
    }
}

impl std::str::FromStr for Slice {
    type Err = String;
    /// `K/N` with 1 ≤ K ≤ N, as in `--shard 2/3`.
    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("expected K/N with 1 ≤ K ≤ N (e.g. 2/3), found `{text}`");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Slice {
            index: k - 1,
            count: n,
        })
    }
}

/// Runs the tasks of `slice` on `threads` threads and returns their outputs by task index.
/// `quiet` silences the progress line on standard error.
pub fn run_tasks(
    config: &ExperimentConfig,
    scenarios: &(impl WeekSource + Clone + Send + Sync),
    threads: usize,
    slice: Slice,
    quiet: bool,
) -> Result<BTreeMap<usize, TaskOutput>> {
    let planned = Experiment::new(config.clone(), scenarios)?;
    let tasks: Vec<usize> = (0..planned.tasks().len())
        .filter(|&i| slice.contains(i))
        .collect();
    let labels: Vec<String> = planned.tasks().iter().map(|t| t.to_string()).collect();
    drop(planned);
    let threads = threads.clamp(1, tasks.len().max(1));
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (send, receive) = mpsc::channel::<(usize, Result<TaskOutput>)>();
    let started = Instant::now();
    let mut progress = ProgressLine::new(tasks.len(), threads, quiet);
    let mut outputs = BTreeMap::new();
    std::thread::scope(|scope| -> Result<()> {
        for _ in 0..threads {
            let (send, next, stop, tasks) = (send.clone(), &next, &stop, &tasks);
            let (config, set) = (config.clone(), scenarios.clone());
            scope.spawn(move || {
                let clock = Instant::now();
                let mut experiment = match Experiment::new(config, &set) {
                    Ok(e) => e.with_clock(move || clock.elapsed().as_secs_f64()),
                    Err(e) => {
                        let _ = send.send((usize::MAX, Err(e.into())));
                        return;
                    }
                };
                let mut cancel = |_: &psc_core::experiment::Progress| {
                    if stop.load(Ordering::Relaxed) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                };
                loop {
                    let Some(&index) = tasks.get(next.fetch_add(1, Ordering::Relaxed)) else {
                        return;
                    };
                    let task = experiment.tasks()[index].clone();
                    let output = experiment
                        .run_task(index, &task, &mut cancel)
                        .map_err(anyhow::Error::from);
                    let failed = output.is_err();
                    if send.send((index, output)).is_err() || failed {
                        return;
                    }
                }
            });
        }
        drop(send);
        for (index, output) in receive {
            match output {
                Ok(out) => {
                    outputs.insert(index, out);
                    progress.done(outputs.len(), started.elapsed(), &labels[index]);
                }
                Err(e) => {
                    stop.store(true, Ordering::Relaxed);
                    let task = labels.get(index).map_or("setup", String::as_str);
                    return Err(e.context(format!("task `{task}`")));
                }
            }
        }
        Ok(())
    })?;
    progress.finish();
    if outputs.len() != tasks.len() {
        return Err(anyhow!(
            "{} of {} tasks finished",
            outputs.len(),
            tasks.len()
        ));
    }
    Ok(outputs)
}

/// One progress line on standard error: rewritten in place on a terminal, else a line every few
/// seconds (logs stay short whatever the thread count).
struct ProgressLine {
    tasks: usize,
    threads: usize,
    quiet: bool,
    terminal: bool,
    last: Option<Instant>,
}

impl ProgressLine {
    fn new(tasks: usize, threads: usize, quiet: bool) -> Self {
        Self {
            tasks,
            threads,
            quiet,
            terminal: std::io::stderr().is_terminal(),
            last: None,
        }
    }

    fn done(&mut self, finished: usize, elapsed: Duration, label: &str) {
        if self.quiet {
            return;
        }
        let every = if self.terminal { 0.2 } else { 5.0 };
        let due = self.last.is_none_or(|t| t.elapsed().as_secs_f64() >= every);
        if !due && finished < self.tasks {
            return;
        }
        self.last = Some(Instant::now());
        let share = finished as f64 / self.tasks.max(1) as f64;
        let secs = elapsed.as_secs_f64();
        let left = if finished > 0 {
            secs / share - secs
        } else {
            f64::NAN
        };
        const WIDTH: usize = 24;
        let filled = (share * WIDTH as f64).round() as usize;
        let line = format!(
            "[{}{}] {:5.1} % | {finished}/{} tasks | {} threads | {:.0} s, ~{:.0} s left | {label}",
            "#".repeat(filled),
            "-".repeat(WIDTH - filled.min(WIDTH)),
            100.0 * share,
            self.tasks,
            self.threads,
            secs,
            left
        );
        let mut err = std::io::stderr().lock();
        let _ = if self.terminal {
            write!(err, "\r\x1b[2K{line}")
        } else {
            writeln!(err, "{line}")
        };
    }

    fn finish(&self) {
        if self.terminal && !self.quiet {
            eprintln!();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_split_round_robin() {
        let s: Slice = "2/3".parse().unwrap();
        assert_eq!(s, Slice { index: 1, count: 3 });
        assert!(s.contains(1) && s.contains(4) && !s.contains(2));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(bad.parse::<Slice>().is_err(), "{bad}");
        }
        assert!((0..10).all(|i| Slice::ALL.contains(i)));
    }
}
