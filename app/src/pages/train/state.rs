//! The Train page's state as plain Rust: the trained model that survives a reload ([`Trained`]),
//! the loss curves as a chart panel, the status lines of a training, and the run of a trained
//! model on a week. The form is in [`crate::pages::train::form`].

use psc_core::controller::PscMl;
use psc_core::learning::LOSS_UNIT;
use psc_core::learning::{EpochReport, ModelConfig, Regressor, TrainedModel};
use psc_core::{BuildingParams, Method, ModelKind, simulate_explained};
use serde::{Deserialize, Serialize};

use crate::error::AppError;
pub use crate::pages::train::form::TrainForm;
use crate::platform::protocol::TrainJob;
use crate::session::runs::{WeekRun, load_week, run_methods, run_title, week_start};
use crate::session::settings::{Settings, building_label};
use crate::widgets::chart::{Panel, Series, method_color, shade};

/// Local-storage key of the last trained (or loaded) model.
pub const STORE_KEY: &str = "psc-ml-lab.train";

/// What a job trains, in words: `neural network on training building, cluster 50, weeks [1, 3],
/// 2021 prices`.
pub fn job_title(job: &TrainJob) -> String {
    format!(
        "{} on {}, cluster {}, weeks {:?}, {} prices",
        job.model.kind().label(),
        building_label(job.building),
        job.cluster,
        job.weeks,
        job.scenario.price_year
    )
}

/// The share of a training done after `epoch` (the first half is solving the weeks, the second
/// the epochs), `None` for a model that does not train by epochs.
pub fn epoch_fraction(model: &ModelConfig, epoch: usize) -> Option<f64> {
    match model {
        ModelConfig::Mlp(m) if m.epochs > 0 => Some(0.5 + 0.5 * epoch as f64 / m.epochs as f64),
        _ => None,
    }
}

/// The status line of an epoch: its losses in [`LOSS_UNIT`].
pub fn epoch_status(e: &EpochReport) -> String {
    format!(
        "epoch {} of {}: training loss {:.4}, validation loss {:.4} ({LOSS_UNIT})",
        e.epoch, e.epochs, e.train_loss, e.validation_loss
    )
}

/// The trained model's validation MSE, in modulation² (what the core's `validation_mse` is, for
/// every kind of model): `validation MSE 0.0495 (modulation²)`.
pub fn validation_mse_text(mse: f64) -> String {
    format!("validation MSE {mse:.4} (modulation²)")
}

/// The last trained model and its curve (what survives a reload).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trained {
    pub title: String,
    pub model_json: String,
    pub validation_mse: f64,
    pub best_epoch: Option<usize>,
    pub rows: usize,
    pub epochs: Vec<EpochReport>,
}

impl Trained {
    /// A model loaded from the file `name` (its JSON `text`), checked by loading it; the error
    /// says why it is none (the page shows it as an error, the success as [`Self::loaded_status`]).
    pub fn loaded(name: String, text: String) -> Result<(Self, ModelKind), AppError> {
        match TrainedModel::from_json(&text) {
            Ok(model) => Ok((
                Self {
                    title: name,
                    model_json: text,
                    validation_mse: f64::NAN,
                    best_epoch: None,
                    rows: 0,
                    epochs: Vec::new(),
                },
                model.kind(),
            )),
            Err(e) => Err(AppError::ModelFile(format!(
                "{name} is no model of this app: {e}"
            ))),
        }
    }

    /// The status line after loading the model of a kind from a file.
    pub fn loaded_status(&self, kind: ModelKind) -> String {
        format!("Loaded the {} model from {}.", kind.label(), self.title)
    }

    /// The status line after training.
    pub fn status(&self) -> String {
        format!(
            "Trained {} on {} rows: {}{}.",
            self.title,
            self.rows,
            validation_mse_text(self.validation_mse),
            self.best_epoch
                .map(|b| format!(", best epoch {b}"))
                .unwrap_or_default()
        )
    }

    /// The model in one line, above the apply form.
    pub fn summary(&self) -> String {
        if self.rows == 0 {
            format!("Model: loaded from {}.", self.title)
        } else {
            format!(
                "Model: {} ({} rows, {}).",
                self.title,
                self.rows,
                validation_mse_text(self.validation_mse)
            )
        }
    }
}

/// The loss curves as a chart panel (epochs on the x axis). Only the networks train by epochs, so
/// both curves are PSC-ANN's colour: validation in the colour itself, training in a darker shade.
pub fn loss_panel(epochs: &[EpochReport]) -> Panel {
    let color = method_color(Method::PSC_ANN);
    let series = |name: &str, color, f: fn(&EpochReport) -> f64| Series {
        name: name.into(),
        color,
        values: epochs.iter().map(f).collect(),
        steps: false,
    };
    Panel {
        id: "loss-chart",
        title: format!("Loss per epoch ({LOSS_UNIT}, not the validation MSE in modulation²)"),
        unit: LOSS_UNIT,
        series: vec![
            series("training loss", shade(color, 1, 2), |e| e.train_loss),
            series("validation loss", color, |e| e.validation_loss),
        ],
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: 1.0,
        x_label: "epoch",
    }
}

/// Runs every method and the trained model (PSC-ML) on one week, with the settings' price year and
/// end of the week.
pub fn apply_model(
    trained: &Trained,
    settings: &Settings,
    custom: Option<&BuildingParams>,
) -> Result<WeekRun, AppError> {
    let model = TrainedModel::from_json(&trained.model_json)?;
    let week = load_week(settings)?;
    let params = settings.building_params(custom);
    let mut run = run_methods(run_title(settings, None), week, params, settings.profile);
    // A scenario week: its calendar is known, so the axes show dates as in the week explorer.
    run.start = Some(week_start(settings));
    let mut controller = PscMl::new(&model);
    match simulate_explained(&run.week, &run.params, &mut controller) {
        Ok(t) => run.trajectories.push(t),
        Err(e) => run
            .failures
            .push((Method::PscMl(model.kind()), e.to_string())),
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start() -> Settings {
        Settings::default()
    }

    #[test]
    fn a_job_is_titled_and_its_epochs_share_the_progress() {
        let (mut form, _) =
            TrainForm::from_query("#weeks=2,%201&epochs=7&seed=5&prices=2018", &start());
        let job = form.to_job(&start(), None).unwrap();
        assert_eq!(epoch_fraction(&job.model, 7), Some(1.0));
        assert_eq!(epoch_fraction(&job.model, 0), Some(0.5));
        assert!(
            job_title(&job).contains("weeks [2, 1], 2018 prices"),
            "{}",
            job_title(&job)
        );
        form.kind = ModelKind::Boosting;
        assert_eq!(epoch_fraction(&form.model_config(), 3), None);
    }

    #[test]
    fn a_loaded_model_is_checked() {
        let err = Trained::loaded("junk.json".into(), "{}".into()).unwrap_err();
        assert!(
            matches!(&err, AppError::ModelFile(m) if m.starts_with("junk.json is no model of this app: ")),
            "{err}"
        );
        // Every number is checked: a scaler dividing by 0 is refused by its field, as an error.
        let shipped = include_str!("../../../models/psc-ann-c50.json");
        let zero = shipped.replacen("\"std\":", "\"std\":0,\"was\":", 1);
        assert_ne!(zero, shipped);
        let err = Trained::loaded("zero.json".into(), zero).unwrap_err();
        assert_eq!(
            err.to_string(),
            "zero.json is no model of this app: model file: scaler.inputs[0].std = 0: a standard \
             deviation must be a finite number > 0"
        );
        let (t, kind) = Trained::loaded("c50.json".into(), shipped.into()).unwrap();
        assert_eq!(
            t.loaded_status(kind),
            "Loaded the neural network model from c50.json."
        );
    }

    #[test]
    fn an_applied_model_runs_on_a_dated_week() {
        let (trained, kind) = Trained::loaded(
            "psc-ann-c50.json".into(),
            include_str!("../../../models/psc-ann-c50.json").into(),
        )
        .unwrap();
        let (form, _) = TrainForm::from_query("#prices=2018", &start());
        let settings = form.applied_settings(&start(), 1, 40);
        let run = apply_model(&trained, &settings, None).unwrap();
        assert_eq!(
            run.trajectories.last().map(|t| t.method),
            Some(Method::PscMl(kind))
        );
        // Week 40 of 2018 starts on 1 January + 273 days: Monday 1 October.
        let start = run.start.expect("a scenario week has a date");
        assert_eq!(start.to_string(), "Mon 1 Oct 2018");
    }

    #[test]
    fn loss_panel_has_both_curves() {
        let e = |k| EpochReport {
            epoch: k,
            epochs: 2,
            train_loss: 1.0 / k as f64,
            validation_loss: 2.0,
        };
        let p = loss_panel(&[e(1), e(2)]);
        assert_eq!(p.series.len(), 2);
        // The curve and the status line name two different numbers by their units.
        assert_eq!(p.unit, "standardised MSE");
        assert_eq!(p.series[1].name, "validation loss");
        assert!(p.title.contains("standardised MSE"), "{}", p.title);
        assert_eq!(
            epoch_status(&e(2)),
            "epoch 2 of 2: training loss 0.5000, validation loss 2.0000 (standardised MSE)"
        );
        let trained = Trained {
            title: "neural network".into(),
            model_json: String::new(),
            validation_mse: 0.04951,
            best_epoch: Some(2),
            rows: 1680,
            epochs: vec![e(1), e(2)],
        };
        assert_eq!(
            trained.status(),
            "Trained neural network on 1680 rows: validation MSE 0.0495 (modulation²), best epoch 2."
        );
        assert_eq!(
            trained.summary(),
            "Model: neural network (1680 rows, validation MSE 0.0495 (modulation²))."
        );
        assert_eq!(p.series[0].values, vec![1.0, 0.5]);
        // A network's curves: PSC-ANN's colour, training in a darker shade.
        assert_eq!(p.series[1].color, method_color(Method::PSC_ANN));
        assert_ne!(p.series[0].color, p.series[1].color);
    }
}
