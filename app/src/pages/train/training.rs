//! A training in a Web Worker as plain Rust: what the page does with each of the worker's messages
//! ([`Training::respond`]): post the job once the worker is ready, move the progress bar and the
//! status line, add an epoch to the live curve, keep the trained model, or say why it failed. The
//! page owns the worker and only carries out the [`Step`].

use psc_core::learning::{EpochReport, ModelConfig};

use crate::pages::train::state::{Trained, epoch_fraction, epoch_status, job_title};
use crate::platform::protocol::{Request, Response, TrainJob};

/// What the page does after a message of the training's worker.
#[derive(Debug, PartialEq)]
pub enum Step {
    /// Post this request (the job) to the worker.
    Post(Request),
    /// Show the status line, move the progress bar to `fraction` (if given) and add `epoch` (if
    /// given) to the live curve.
    Progress {
        fraction: Option<f64>,
        status: String,
        epoch: Option<EpochReport>,
    },
    /// The model is trained: keep it and stop the worker.
    Done(Trained),
    /// The training failed: say so and stop the worker.
    Failed(String),
    /// Nothing (a message of an experiment's task).
    Wait,
}

/// One training job on its way through a worker.
#[derive(Debug)]
pub struct Training {
    title: String,
    model: ModelConfig,
    job: TrainJob,
}

impl Training {
    pub fn new(job: TrainJob) -> Self {
        Self {
            title: job_title(&job),
            model: job.model.clone(),
            job,
        }
    }

    /// What to do with the worker's message.
    pub fn respond(&self, response: Response) -> Step {
        match response {
            Response::Ready => Step::Post(Request::Train(Box::new(self.job.clone()))),
            // Solving the weeks is the first half of a training.
            Response::Progress { fraction, message } => Step::Progress {
                fraction: Some(fraction * 0.5),
                status: format!("{}: {message}", self.title),
                epoch: None,
            },
            Response::Epoch(e) => Step::Progress {
                fraction: epoch_fraction(&self.model, e.epoch),
                status: epoch_status(&e),
                epoch: Some(e),
            },
            Response::Trained {
                model_json,
                validation_mse,
                best_epoch,
                rows,
                epochs,
            } => Step::Done(Trained {
                title: self.title.clone(),
                model_json,
                validation_mse,
                best_epoch,
                rows,
                epochs,
            }),
            Response::Failed { message } => Step::Failed(format!("Training failed: {message}")),
            Response::TaskDone { .. } => Step::Wait,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pages::train::form::TrainForm;
    use crate::platform::protocol::handle;
    use crate::session::settings::Settings;

    #[test]
    fn a_training_posts_its_job_follows_the_worker_and_keeps_the_model() {
        let (form, _) =
            TrainForm::from_query("#weeks=2&epochs=2&layers=1&neurons=4", &Settings::default());
        let job = form.to_job(&Settings::default(), None).unwrap();
        let training = Training::new(job);
        let Step::Post(request) = training.respond(Response::Ready) else {
            panic!("the job, once the worker is ready")
        };
        // The worker's messages, as a Web Worker sends them.
        let mut steps = Vec::new();
        handle(&request.to_json(), &mut |r| steps.push(training.respond(r)));
        let (first, last) = (&steps[0], steps.last().unwrap());
        let Step::Progress {
            fraction: Some(f),
            status,
            epoch: None,
        } = first
        else {
            panic!("solving the weeks first, not {first:?}")
        };
        assert!(*f <= 0.5, "solving is the first half");
        assert!(status.starts_with("neural network on "), "{status}");
        let epochs: Vec<&EpochReport> = steps
            .iter()
            .filter_map(|s| match s {
                Step::Progress { epoch, .. } => epoch.as_ref(),
                _ => None,
            })
            .collect();
        assert_eq!(epochs.len(), 2, "one step per epoch");
        let Step::Done(trained) = last else {
            panic!("the trained model last, not {last:?}")
        };
        assert_eq!(trained.epochs.len(), 2);
        assert!(trained.title.contains("weeks [2]"), "{}", trained.title);
        assert!(trained.model_json.starts_with('{'));
        assert_eq!(
            training.respond(Response::Failed {
                message: "no memory".into()
            }),
            Step::Failed("Training failed: no memory".into())
        );
    }
}
