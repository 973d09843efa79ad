//! The Experiments page's state as plain Rust: the form ([`ExperimentForm`]: a preset with what the
//! custom fields override, kept in the URL `#page=experiments&preset=smoke&…&prices=2021&end=free`),
//! and the finished experiment ([`Outcome`], kept in local storage). The tasks' scheduling on the
//! workers is in [`crate::pages::experiments::pool`].

use psc_core::experiment::{
    Experiment, ExperimentConfig, Record, Summary, Task, TaskOutput, TaskTimes, preset,
    preset_names,
};
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, EndOfWeek};
use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::platform::route::{compact_list, scenario_query};
use crate::platform::scenarios::scenarios_for;
use crate::session::form::{
    Link, NotUsed, count, join_list, one_of, parse_buildings, parse_weeks, parse_whole,
};
use crate::session::settings::{SettingKey, expected};

/// Local-storage key of the last finished experiment ([`Outcome`]).
pub const STORE_KEY: &str = "psc-ml-lab.experiment";

/// The preset of a link without (a valid) one.
pub const DEFAULT_PRESET: &str = "smoke";

/// The experiment form: a preset, and the custom fields that start from it (texts, checked by
/// [`ExperimentForm::to_config`]); the scenario's price year (the `figure1-2015` … presets have
/// their own) and end of the week.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentForm {
    pub preset: String,
    pub clusters: Vec<Cluster>,
    pub weeks: String,
    pub buildings: String,
    pub training_weeks: String,
    pub runs: String,
    pub epochs: String,
    pub price_year: PriceYear,
    pub end_of_week: EndOfWeek,
}

/// The text fields of [`ExperimentForm`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextField {
    Weeks,
    Buildings,
    TrainingWeeks,
    Runs,
    Epochs,
}

impl TextField {
    pub const ALL: [TextField; 5] = [
        TextField::Weeks,
        TextField::Buildings,
        TextField::TrainingWeeks,
        TextField::Runs,
        TextField::Epochs,
    ];

    /// Its key in the URL.
    pub fn key(self) -> &'static str {
        match self {
            TextField::Weeks => "weeks",
            TextField::Buildings => "buildings",
            TextField::TrainingWeeks => "training_weeks",
            TextField::Runs => "runs",
            TextField::Epochs => "epochs",
        }
    }
}

impl ExperimentForm {
    /// The form filled with the preset `name` (the core's default configuration for an unknown
    /// one).
    pub fn for_preset(name: &str) -> Self {
        let c = preset(name).unwrap_or_default();
        Self {
            preset: name.to_string(),
            clusters: c.clusters.clone(),
            weeks: join_list(&c.test_weeks),
            buildings: join_list(&c.evaluation_buildings),
            training_weeks: c.training_weeks.to_string(),
            runs: c.runs.to_string(),
            epochs: c.mlp.epochs.to_string(),
            price_year: c.scenario.price_year,
            end_of_week: c.end_of_week,
        }
    }

    /// The form a link gives: its preset (or [`DEFAULT_PRESET`]), overridden by the link's values;
    /// and what of the link the form did not use ([`Link::finish`]).
    pub fn from_query(hash: &str) -> (Self, Vec<NotUsed>) {
        let mut link = Link::new(hash);
        let name = link.value_if(
            "preset",
            &format!("a preset ({})", one_of(&preset_names().collect::<Vec<_>>())),
            |p: &String| preset(p).is_some(),
            DEFAULT_PRESET.to_string(),
        );
        let mut form = Self::for_preset(&name);
        // The text fields are checked when the experiment starts (with the field in the error).
        for field in TextField::ALL {
            if let Some(v) = link.text(field.key()) {
                *form.text_mut(field) = v;
            }
        }
        form.price_year = link.value(
            SettingKey::Prices.key(),
            &expected(SettingKey::Prices),
            form.price_year,
        );
        form.end_of_week = link.value(
            SettingKey::End.key(),
            &expected(SettingKey::End),
            form.end_of_week,
        );
        if let Some(c) = link.list("clusters", &expected(SettingKey::Cluster)) {
            form.clusters = c;
        }
        (form, link.finish("the Experiments page"))
    }

    /// The inverse of [`Self::from_query`], without `#page=experiments&`.
    pub fn to_query(&self) -> String {
        format!(
            "preset={}&clusters={}&weeks={}&buildings={}&training_weeks={}&runs={}&epochs={}&{}",
            self.preset,
            self.clusters
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(","),
            compact_list(&self.weeks),
            compact_list(&self.buildings),
            self.training_weeks.trim(),
            self.runs.trim(),
            self.epochs.trim(),
            scenario_query(self.price_year, self.end_of_week)
        )
    }

    /// The experiment: the preset with the form's values, validated by the core; an error names
    /// the first bad field.
    pub fn to_config(&self) -> Result<ExperimentConfig, AppError> {
        let mut c = preset(&self.preset).unwrap_or_default();
        c.test_weeks = parse_weeks(&self.weeks)?;
        c.evaluation_buildings = parse_buildings(&self.buildings)?;
        c.training_weeks = parse_whole(&self.training_weeks, "training weeks")?;
        c.runs = parse_whole(&self.runs, "runs")?;
        c.mlp.epochs = parse_whole(&self.epochs, "epochs")?;
        c.clusters = self.clusters.clone();
        c.scenario.price_year = self.price_year;
        c.end_of_week = self.end_of_week;
        input(c.validate())?;
        Ok(c)
    }

    /// The text of a field.
    pub fn text(&self, field: TextField) -> &str {
        match field {
            TextField::Weeks => &self.weeks,
            TextField::Buildings => &self.buildings,
            TextField::TrainingWeeks => &self.training_weeks,
            TextField::Runs => &self.runs,
            TextField::Epochs => &self.epochs,
        }
    }

    /// The text of a field, to edit.
    pub fn text_mut(&mut self, field: TextField) -> &mut String {
        match field {
            TextField::Weeks => &mut self.weeks,
            TextField::Buildings => &mut self.buildings,
            TextField::TrainingWeeks => &mut self.training_weeks,
            TextField::Runs => &mut self.runs,
            TextField::Epochs => &mut self.epochs,
        }
    }

    /// Adds or removes a cluster (its checkbox).
    pub fn set_cluster(&mut self, cluster: Cluster, on: bool) {
        self.clusters.retain(|x| *x != cluster);
        if on {
            self.clusters.push(cluster);
        }
    }
}

/// A configuration the core refuses: the reader's input.
fn input<T>(r: Result<T, impl std::fmt::Display>) -> Result<T, AppError> {
    r.map_err(|e| AppError::Input(e.to_string()))
}

/// The tasks of an experiment, as the workers will plan them.
pub fn plan(config: &ExperimentConfig) -> Result<Vec<Task>, AppError> {
    let set = scenarios_for(&config.scenario)?;
    Experiment::new(config.clone(), &*set)
        .map(|e| e.tasks().to_vec())
        .map_err(|e| AppError::Run(format!("Not started: {e}")))
}

/// Merges the tasks' outputs in task order into the core's summary.
pub fn finish(
    config: &ExperimentConfig,
    mut outputs: Vec<(usize, TaskOutput)>,
) -> Result<(Summary, Vec<Record>), AppError> {
    let set = scenarios_for(&config.scenario)?;
    let mut experiment = Experiment::new(config.clone(), &*set).map_err(AppError::run)?;
    outputs.sort_by_key(|(i, _)| *i);
    for (_, o) in outputs {
        experiment.absorb(o);
    }
    Ok((experiment.summary(), experiment.records().to_vec()))
}

/// A finished experiment: what is shown, downloaded and stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub config: ExperimentConfig,
    pub summary: Summary,
    pub records: Vec<Record>,
    pub seconds: f64,
    pub workers: usize,
    /// Where the workers' time went (absent in outcomes stored before it was measured).
    #[serde(default)]
    pub times: WorkerTimes,
}

/// Where the time of an experiment on the pool went, summed over the workers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WorkerTimes {
    /// From posting each task to its result arriving, s: the workers' busy time, messages included.
    pub busy_seconds: f64,
    /// The core's split of the tasks' time, measured in the workers.
    pub work: TaskTimes,
}

impl Outcome {
    /// The status line once it is done, with where the workers' time went.
    pub fn status(&self) -> String {
        let split = if self.times.busy_seconds > 0.0 {
            format!(
                " Worker time {}: {}.",
                format_seconds(self.times.busy_seconds),
                self.times.work
            )
        } else {
            String::new()
        };
        format!(
            "Done: {} in {} with {}.{split}",
            count(self.records.len(), "record", "records"),
            format_seconds(self.seconds),
            count(self.workers, "worker", "workers")
        )
    }
}

/// "1 min 05 s" or "12 s".
pub fn format_seconds(s: f64) -> String {
    if s < 10.0 {
        return format!("{:.1} s", s.max(0.0));
    }
    let s = s.round() as u64;
    if s >= 60 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{s} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_read_well() {
        assert_eq!(format_seconds(12.4), "12 s");
        assert_eq!(format_seconds(0.44), "0.4 s");
        assert_eq!(format_seconds(65.0), "1 min 05 s");
    }

    #[test]
    fn a_bare_link_is_the_smoke_preset() {
        let (form, ignored) = ExperimentForm::from_query("#page=experiments");
        assert_eq!(ignored, []);
        assert_eq!(form, ExperimentForm::for_preset(DEFAULT_PRESET));
        let smoke = preset(DEFAULT_PRESET).unwrap();
        assert_eq!(
            form.to_config().unwrap(),
            smoke,
            "the form of a preset is the preset"
        );
        assert_eq!(form.clusters, smoke.clusters);
        assert_eq!(form.weeks, join_list(&smoke.test_weeks));
    }

    #[test]
    fn query_form_query_round_trip() {
        let query = "preset=smoke&clusters=80,25&weeks=1,40&buildings=2,3&training_weeks=2&runs=1&epochs=3&prices=2018&end=as-started";
        let (form, ignored) = ExperimentForm::from_query(&format!("#page=experiments&{query}"));
        assert_eq!(ignored, []);
        assert_eq!(form.to_query(), query);
        assert_eq!(form.clusters, [Cluster::C80, Cluster::C25]);
        assert_eq!(
            (form.price_year, form.end_of_week),
            (PriceYear::Y2018, EndOfWeek::AsStarted)
        );
        // Every preset's form survives its URL (as its config).
        for (name, _) in psc_core::experiment::PRESETS {
            let form = ExperimentForm::for_preset(name);
            let (back, ignored) = ExperimentForm::from_query(&form.to_query());
            assert_eq!(ignored, [], "{name}");
            assert_eq!(back.to_query(), form.to_query(), "{name}");
            assert_eq!(back.to_config(), form.to_config(), "{name}");
        }
    }

    #[test]
    fn the_form_makes_the_config() {
        let (mut form, _) = ExperimentForm::from_query(
            "#preset=smoke&weeks=2,%2040&buildings=1%203&runs=2&epochs=5&clusters=50&prices=2015&end=valued",
        );
        let c = form.to_config().unwrap();
        assert_eq!(c.test_weeks, vec![2, 40]);
        assert_eq!(c.evaluation_buildings, vec![1, 3]);
        assert_eq!((c.runs, c.mlp.epochs), (2, 5));
        assert_eq!(c.clusters, vec![Cluster::C50]);
        assert_eq!(c.scenario.price_year, PriceYear::Y2015);
        assert_eq!(c.end_of_week, EndOfWeek::Valued);
        form.set_cluster(Cluster::C80, true);
        form.set_cluster(Cluster::C50, false);
        assert_eq!(form.clusters, vec![Cluster::C80]);
        // A bad field is named when the experiment would start.
        for (field, value, error) in [
            ("runs", "x", "runs: a whole number"),
            ("epochs", "", "epochs: a whole number"),
            ("training_weeks", "1.5", "training weeks: a whole number"),
            ("buildings", "1,b", "`b` is not a building"),
            ("weeks", "20", "week 20 is not a heating week (1–12, 39–52)"),
        ] {
            let (form, ignored) = ExperimentForm::from_query(&format!("#{field}={value}"));
            assert_eq!(ignored, [], "texts are checked later");
            assert_eq!(
                form.to_config().unwrap_err(),
                AppError::Input(error.into()),
                "{field}={value}"
            );
        }
    }

    #[test]
    fn bad_link_values_are_reported_and_fall_back() {
        let (form, ignored) =
            ExperimentForm::from_query("#preset=nope&clusters=25,33&prices=1999&end=paid");
        let pairs: Vec<String> = ignored.iter().map(NotUsed::pair).collect();
        assert_eq!(
            pairs,
            ["preset=nope", "prices=1999", "end=paid", "clusters=33"]
        );
        assert!(
            ignored[0]
                .to_string()
                .starts_with("The link's preset=nope is not a preset (smoke, "),
            "{}",
            ignored[0]
        );
        assert!(
            ignored[0]
                .to_string()
                .ends_with(&format!(": showing preset {DEFAULT_PRESET}.")),
            "{}",
            ignored[0]
        );
        assert_eq!(
            ignored[3].to_string(),
            "The link's clusters=33 is not a cluster (25, 50 or 80): left out of clusters."
        );
        // A key the page does not read is named too.
        let (_, ignored) = ExperimentForm::from_query("#page=experiments&epoch=3");
        assert_eq!(
            ignored.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
            ["The link's epoch=3 is not a setting of the Experiments page: it was left out."]
        );
        let smoke = ExperimentForm::for_preset(DEFAULT_PRESET);
        assert_eq!(form.preset, DEFAULT_PRESET);
        assert_eq!(form.clusters, vec![Cluster::C25]);
        assert_eq!(
            (form.price_year, form.end_of_week),
            (smoke.price_year, smoke.end_of_week)
        );
    }

    #[test]
    fn an_unknown_preset_is_the_default_config() {
        let form = ExperimentForm::for_preset("nope");
        assert_eq!(form.preset, "nope");
        assert_eq!(form.runs, ExperimentConfig::default().runs.to_string());
    }

    #[test]
    fn the_guides_third_step_selects_table2_and_uses_all_of_its_link() {
        let (form, ignored) = ExperimentForm::from_query(crate::widgets::guide::STEPS[2].href);
        assert_eq!(form, ExperimentForm::for_preset("table2"));
        assert!(ignored.is_empty(), "{ignored:?}");
    }
}
