//! The Train page's form as plain Rust: [`TrainForm`] (building, weeks, model, hyperparameters,
//! price year and end of the applied week), kept in the URL `#page=train&cluster=50&…&prices=2021&end=free`,
//! its number fields with what each refuses, and the training job it makes.

use psc_core::learning::{BoostingConfig, ForestConfig, MlpConfig, ModelConfig};
use psc_core::scenario::PriceYear;
use psc_core::{BuildingParams, Cluster, EndOfWeek, ModelKind};

use crate::error::AppError;
use crate::platform::protocol::TrainJob;
use crate::platform::route::{compact_list, scenario_query};
use crate::session::form::{
    FieldProblem, Link, NotUsed, one_of, parse_at_least, parse_positive, parse_weeks,
};
use crate::session::settings::{SettingKey, Settings, evaluation_buildings, expected};

/// The training form: building, weeks, model and hyperparameters, the scenario's price year
/// (training and applying) and the end of the applied week.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainForm {
    pub cluster: Cluster,
    pub building: usize,
    /// The text of the weeks field (checked by [`TrainForm::to_job`]).
    pub weeks: String,
    pub kind: ModelKind,
    pub layers: usize,
    pub neurons: usize,
    pub batch: usize,
    pub lr: f64,
    pub epochs: usize,
    pub trees: usize,
    pub depth: u16,
    pub seed: u64,
    pub price_year: PriceYear,
    pub end_of_week: EndOfWeek,
}

impl TrainForm {
    /// The form a link gives (`start`: the week explorer's settings, for what the link lacks), and
    /// what of the link the form did not use ([`Link::finish`]).
    pub fn from_query(hash: &str, start: &Settings) -> (Self, Vec<NotUsed>) {
        let mut link = Link::new(hash);
        let d = MlpConfig::default();
        let whole = "a whole number";
        let kinds = ModelKind::ALL.map(ModelKind::name);
        let form = Self {
            cluster: link.value(
                SettingKey::Cluster.key(),
                &expected(SettingKey::Cluster),
                start.cluster,
            ),
            building: link.value_if(
                SettingKey::Building.key(),
                &expected(SettingKey::Building),
                |b| *b <= evaluation_buildings(),
                0usize,
            ),
            weeks: link
                .text("weeks")
                .unwrap_or_else(|| "1, 3, 5, 7, 9".to_string()),
            kind: link.value(
                "model",
                &format!("a model ({})", one_of(&kinds)),
                ModelKind::Mlp,
            ),
            layers: link.value("layers", whole, d.hidden_layers),
            neurons: link.value("neurons", whole, d.neurons),
            batch: link.value("batch", whole, d.batch_size),
            lr: link.value("lr", "a number", d.learning_rate),
            epochs: link.value("epochs", whole, d.epochs),
            trees: link.value("trees", whole, 50),
            depth: link.value("depth", whole, 6),
            seed: link.value("seed", whole, 1),
            price_year: link.value(
                SettingKey::Prices.key(),
                &expected(SettingKey::Prices),
                start.price_year,
            ),
            end_of_week: link.value(
                SettingKey::End.key(),
                &expected(SettingKey::End),
                start.end_of_week,
            ),
        };
        (form, link.finish("the Train page"))
    }

    /// The inverse of [`Self::from_query`], without `#page=train&`.
    pub fn to_query(&self) -> String {
        format!(
            "cluster={}&building={}&weeks={}&model={}&layers={}&neurons={}&batch={}&lr={}&epochs={}&trees={}&depth={}&seed={}&{}",
            self.cluster,
            self.building,
            compact_list(&self.weeks),
            self.kind,
            self.layers,
            self.neurons,
            self.batch,
            self.lr,
            self.epochs,
            self.trees,
            self.depth,
            self.seed,
            scenario_query(self.price_year, self.end_of_week)
        )
    }

    /// The model and its hyperparameters (the others of the kind: the core's defaults).
    pub fn model_config(&self) -> ModelConfig {
        match self.kind {
            ModelKind::Forest => ModelConfig::Forest(ForestConfig {
                trees: self.trees,
                max_depth: self.depth,
                ..ForestConfig::default()
            }),
            ModelKind::Boosting => ModelConfig::Boosting(BoostingConfig {
                trees: self.trees,
                max_depth: self.depth,
                ..BoostingConfig::default()
            }),
            ModelKind::Mlp => ModelConfig::Mlp(MlpConfig {
                hidden_layers: self.layers,
                neurons: self.neurons,
                batch_size: self.batch,
                learning_rate: self.lr,
                epochs: self.epochs,
                ..MlpConfig::default()
            }),
        }
    }

    /// The number fields the form shows for its model (the network's or the trees'), then the
    /// seed.
    pub fn number_fields(&self) -> Vec<&'static NumberField> {
        let model = if self.kind == ModelKind::Mlp {
            &MLP_FIELDS[..]
        } else {
            &TREE_FIELDS[..]
        };
        model.iter().chain([&SEED_FIELD]).collect()
    }

    /// The training job of the form, in the scenario of `settings` with the form's price year and
    /// the `params` of the Data page; an error names the first bad field (a link's value out of
    /// range, say).
    pub fn to_job(
        &self,
        settings: &Settings,
        params: Option<BuildingParams>,
    ) -> Result<TrainJob, FieldProblem> {
        for f in self.number_fields() {
            f.apply(&mut self.clone(), &(f.get)(self))
                .map_err(|e| FieldProblem {
                    field: f.id,
                    message: e.to_string(),
                })?;
        }
        let weeks = parse_weeks(&self.weeks).map_err(|e| FieldProblem {
            field: "train-weeks",
            message: format!("Training weeks: {e}."),
        })?;
        let scenario = Settings {
            price_year: self.price_year,
            ..*settings
        }
        .scenario_config();
        Ok(TrainJob {
            cluster: self.cluster,
            building: self.building,
            weeks,
            scenario,
            params,
            model: self.model_config(),
            seed: self.seed,
        })
    }

    /// The job of the form, unless a field refused its text (`refused`, reported first).
    pub fn job_unless(
        &self,
        refused: Option<FieldProblem>,
        settings: &Settings,
        params: Option<BuildingParams>,
    ) -> Result<TrainJob, FieldProblem> {
        match refused {
            Some(problem) => Err(problem),
            None => self.to_job(settings, params),
        }
    }

    /// The settings of the week a trained model is applied to: the form's cluster, price year and
    /// end of the week, the chosen building and week, the rest from `settings`.
    pub fn applied_settings(&self, settings: &Settings, building: usize, week: u32) -> Settings {
        Settings {
            cluster: self.cluster,
            building,
            week,
            price_year: self.price_year,
            end_of_week: self.end_of_week,
            ..*settings
        }
    }
}

/// A number field of the Train form: its input's id and label, the form's value as text, and
/// how text sets it (refusing, in the label's words, what the training cannot use).
pub struct NumberField {
    pub id: &'static str,
    pub label: &'static str,
    pub get: fn(&TrainForm) -> String,
    pub set: fn(&mut TrainForm, &str) -> Result<(), AppError>,
}

impl NumberField {
    /// Sets the field from its text, or says why not in the field's own words
    /// (`Epochs: a whole number of at least 1, not `-1`.`); the form is unchanged on error.
    pub fn apply(&self, form: &mut TrainForm, text: &str) -> Result<(), AppError> {
        (self.set)(form, text)
            .map_err(|reason| AppError::Input(format!("{}: {reason}", self.label)))
    }
}

/// The network's fields.
pub const MLP_FIELDS: [NumberField; 5] = [
    NumberField {
        id: "train-layers",
        label: "Hidden layers",
        get: |f| f.layers.to_string(),
        set: |f, t| {
            f.layers = parse_at_least(t, 1)?;
            Ok(())
        },
    },
    NumberField {
        id: "train-neurons",
        label: "Neurons per layer",
        get: |f| f.neurons.to_string(),
        set: |f, t| {
            f.neurons = parse_at_least(t, 1)?;
            Ok(())
        },
    },
    NumberField {
        id: "train-batch",
        label: "Batch size",
        get: |f| f.batch.to_string(),
        set: |f, t| {
            f.batch = parse_at_least(t, 1)?;
            Ok(())
        },
    },
    NumberField {
        id: "train-lr",
        label: "Learning rate",
        get: |f| f.lr.to_string(),
        set: |f, t| {
            f.lr = parse_positive(t)?;
            Ok(())
        },
    },
    NumberField {
        id: "train-epochs",
        label: "Epochs",
        get: |f| f.epochs.to_string(),
        set: |f, t| {
            f.epochs = parse_at_least(t, 1)?;
            Ok(())
        },
    },
];

/// The trees' fields (forest and boosting).
pub const TREE_FIELDS: [NumberField; 2] = [
    NumberField {
        id: "train-trees",
        label: "Trees",
        get: |f| f.trees.to_string(),
        set: |f, t| {
            f.trees = parse_at_least(t, 1)?;
            Ok(())
        },
    },
    NumberField {
        id: "train-depth",
        label: "Max. depth",
        get: |f| f.depth.to_string(),
        set: |f, t| {
            f.depth = parse_at_least(t, 1)?;
            Ok(())
        },
    },
];

/// The seed of every model.
pub const SEED_FIELD: NumberField = NumberField {
    id: "train-seed",
    label: "Seed",
    get: |f| f.seed.to_string(),
    set: |f, t| {
        f.seed = parse_at_least(t, 0)?;
        Ok(())
    },
};

#[cfg(test)]
mod tests {
    use super::*;

    fn start() -> Settings {
        Settings::default()
    }

    #[test]
    fn a_bare_link_gives_the_defaults() {
        let (form, link) = TrainForm::from_query("#page=train", &start());
        assert_eq!(link, []);
        let d = MlpConfig::default();
        assert_eq!(
            (form.cluster, form.building, form.weeks.as_str()),
            (start().cluster, 0, "1, 3, 5, 7, 9")
        );
        assert_eq!(
            (form.kind, form.layers, form.epochs),
            (ModelKind::Mlp, d.hidden_layers, d.epochs)
        );
        assert_eq!((form.trees, form.depth, form.seed), (50, 6, 1));
        assert_eq!(
            (form.price_year, form.end_of_week),
            (start().price_year, start().end_of_week)
        );
    }

    #[test]
    fn query_form_query_round_trip() {
        let query = "cluster=25&building=2&weeks=1,2,40&model=forest&layers=3&neurons=16&batch=64&lr=0.005&epochs=4&trees=20&depth=4&seed=9&prices=2015&end=valued";
        let (form, link) = TrainForm::from_query(&format!("#page=train&{query}"), &start());
        assert_eq!(link, []);
        assert_eq!(form.to_query(), query);
        assert_eq!(
            (form.cluster, form.building, form.kind, form.lr),
            (Cluster::C25, 2, ModelKind::Forest, 0.005)
        );
        assert_eq!(
            (form.price_year, form.end_of_week),
            (PriceYear::Y2015, EndOfWeek::Valued)
        );
        // And the other way: a form survives its URL (the weeks in the URL's compact form).
        let form = TrainForm {
            weeks: "1,3".into(),
            ..form
        };
        assert_eq!(TrainForm::from_query(&form.to_query(), &start()).0, form);
        // Spaces of an edited link (`%20`) are read.
        let (spaced, _) = TrainForm::from_query("#weeks=1,%202", &start());
        assert_eq!(spaced.weeks, "1, 2");
        assert!(spaced.to_query().contains("&weeks=1,2&"));
    }

    #[test]
    fn bad_link_values_are_reported_and_fall_back() {
        let (form, link) = TrainForm::from_query(
            "#page=train&cluster=33&building=99&model=svm&epochs=many&prices=1999&end=paid&seed=3\
             &week=2",
            &start(),
        );
        let pairs: Vec<String> = link.iter().map(NotUsed::pair).collect();
        assert_eq!(
            pairs,
            [
                "cluster=33",
                "building=99",
                "model=svm",
                "epochs=many",
                "prices=1999",
                "end=paid",
                "week=2",
            ]
        );
        let said: Vec<String> = link.iter().map(|n| n.to_string()).collect();
        assert_eq!(
            said[..4],
            [
                "The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50.",
                "The link's building=99 is not a building (0–20): showing building 0.",
                "The link's model=svm is not a model (mlp, forest or boosting): showing model mlp.",
                "The link's epochs=many is not a whole number: showing epochs 20.",
            ]
        );
        assert_eq!(
            said[6],
            "The link's week=2 is not a setting of the Train page: it was left out."
        );
        assert_eq!(form.cluster, start().cluster);
        assert_eq!(form.building, 0, "building 99 is none");
        assert_eq!(form.kind, ModelKind::Mlp);
        assert_eq!(form.epochs, MlpConfig::default().epochs);
        assert_eq!(form.price_year, start().price_year);
        assert_eq!(form.seed, 3);
    }

    #[test]
    fn the_form_makes_the_job() {
        let (mut form, _) =
            TrainForm::from_query("#weeks=2,%201&epochs=7&seed=5&prices=2018", &start());
        let job = form.to_job(&start(), None).unwrap();
        assert_eq!(job.weeks, vec![2, 1]);
        assert_eq!(job.seed, 5);
        assert_eq!(job.scenario.price_year, PriceYear::Y2018);
        assert_eq!(job.scenario.tariff, start().tariff);
        let ModelConfig::Mlp(m) = &job.model else {
            panic!("an MLP")
        };
        assert_eq!(m.epochs, 7);
        form.kind = ModelKind::Boosting;
        form.trees = 12;
        let ModelConfig::Boosting(b) = form.model_config() else {
            panic!("boosting")
        };
        assert_eq!((b.trees, b.max_depth), (12, 6));
        form.weeks = "20".into();
        let e = form.to_job(&start(), None).unwrap_err();
        assert_eq!(e.field, "train-weeks");
        assert!(e.message.contains("not a heating week"), "{e}");
        let applied = form.applied_settings(&start(), 3, 40);
        assert_eq!(
            (applied.building, applied.week, applied.price_year),
            (3, 40, PriceYear::Y2018)
        );
    }

    #[test]
    fn bad_numbers_are_refused_at_their_field() {
        let (mut form, _) = TrainForm::from_query("#page=train", &start());
        let epochs = &MLP_FIELDS[4];
        // `-1` typed for the epochs: refused, and the form keeps its value.
        let before = form.clone();
        let e = epochs.apply(&mut form, "-1").unwrap_err();
        assert_eq!(
            e.to_string(),
            "Epochs: a whole number of at least 1, not `-1`."
        );
        assert_eq!(form, before);
        epochs.apply(&mut form, "12").unwrap();
        assert_eq!(form.epochs, 12);
        // A link's 0 epochs (it parses, but trains nothing): the job names the field.
        let (zero, _) = TrainForm::from_query("#epochs=0", &start());
        let e = zero.to_job(&start(), None).unwrap_err();
        assert_eq!(e.field, "train-epochs");
        assert_eq!(e.message, "Epochs: a whole number of at least 1, not `0`.");
        // The trees' fields are checked only for a tree model.
        let (mut trees, _) = TrainForm::from_query("#model=forest&epochs=0&trees=0", &start());
        assert_eq!(
            trees.to_job(&start(), None).unwrap_err().field,
            "train-trees"
        );
        trees.trees = 5;
        assert!(trees.to_job(&start(), None).is_ok());
        let ids: Vec<&str> = trees.number_fields().iter().map(|f| f.id).collect();
        assert_eq!(ids, ["train-trees", "train-depth", "train-seed"]);
        // Every field shows what it sets.
        for f in MLP_FIELDS.iter().chain(&TREE_FIELDS).chain([&SEED_FIELD]) {
            let mut copy = form.clone();
            f.apply(&mut copy, &(f.get)(&form)).unwrap();
            assert_eq!(copy, form, "{}", f.id);
        }
    }
}
