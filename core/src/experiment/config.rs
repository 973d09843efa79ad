//! The experiment's serde configuration (docs/model.md §11.2) and its validation.

use super::ExperimentError;
use crate::building::{BuildingParams, Cluster, EndOfWeek};
use crate::controller::MpcSettings;
use crate::learning::{BoostingConfig, ForestConfig, MlpConfig, ModelConfig};
use crate::method::{Method, ModelKind};
use crate::profile::Profile;
use crate::scenario::{EVALUATION_BUILDINGS, HEATING_WEEKS, ScenarioConfig};
use serde::{Deserialize, Serialize};

/// A named MLP setting of a hyperparameter study (Figure 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpVariant {
    /// The variant's name in records and charts, e.g. `batch 10`.
    pub label: String,
    /// The MLP setting of the variant.
    pub mlp: MlpConfig,
}

/// Everything that defines an experiment. Serde with defaults, so a JSON file only lists what differs
/// from the paper's protocol; unknown fields are rejected so that typos do not pass silently.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExperimentConfig {
    /// The experiment's name (a preset's name, or `custom`), written into results.
    pub name: String,
    /// The clusters to run, each with its own buildings and heat pump.
    pub clusters: Vec<Cluster>,
    /// The building the models are trained on (0 = the cluster's training building).
    pub training_building: usize,
    /// The buildings the methods are evaluated on (1–20).
    pub evaluation_buildings: Vec<usize>,
    /// Also train each PSC-ML model on every evaluation building itself (variant `self`), to compare
    /// generalisation from the training building with training on the building.
    pub self_training: bool,
    /// Heating weeks to control (paper numbering 1–12, 39–52).
    pub test_weeks: Vec<u32>,
    /// Training weeks drawn per test week and run from the other heating weeks.
    pub training_weeks: usize,
    /// Independent draws of training weeks and model seeds per test week (3 in the paper).
    pub runs: usize,
    /// Master seed; every draw of training weeks and every model seed is mixed from it.
    pub seed: u64,
    /// The methods to evaluate (by default optimal, conventional, PSC and PSC-ANN).
    pub methods: Vec<Method>,
    /// The method whose schedules are imitated (optimal control in the paper).
    pub expert: Method,
    /// The MLP of PSC-ANN (and PSC-ANN with DAgger), unless `mlp_variants` is set.
    pub mlp: MlpConfig,
    /// If not empty, PSC-ANN is trained once per variant instead of with `mlp` (Figure 3).
    pub mlp_variants: Vec<MlpVariant>,
    /// The random forest of PSC-RF.
    pub forest: ForestConfig,
    /// The gradient-boosted trees of PSC-GBDT.
    pub boosting: BoostingConfig,
    /// The scenario data (prices, weather, buildings) the weeks are made from.
    pub scenario: ScenarioConfig,
    /// How the heat left at the end of each week counts, for every method (the paper: free).
    pub end_of_week: EndOfWeek,
    /// Forecasts, horizon and re-planning of model-predictive control (`mpc`).
    pub mpc: MpcSettings,
    /// DAgger rounds of the `*-dagger` methods: after behaviour cloning, each round runs the
    /// current model on the training weeks, labels the states it visits with the expert's optimal
    /// decision and retrains on everything so far (0 = behaviour cloning only).
    pub dagger_rounds: usize,
    /// Building and heat-pump parameters for every cluster instead of each cluster's defaults
    /// ([`BuildingParams::for_cluster`]), e.g. those of the app's Data page; the end of the week
    /// is [`Self::end_of_week`] either way. Left out of the JSON when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub building_params: Option<BuildingParams>,
    /// The paper's text or the authors' code where they differ ([`Profile`]): applied to each
    /// building's default parameters (not to [`Self::building_params`], which are taken as given)
    /// and to conventional control. Left out of the JSON when `paper`.
    #[serde(skip_serializing_if = "Profile::is_paper")]
    pub profile: Profile,
}

impl Default for ExperimentConfig {
    /// The paper's Table 2 protocol on the 50 kWh cluster.
    fn default() -> Self {
        Self {
            name: "custom".into(),
            clusters: vec![Cluster::C50],
            training_building: 0,
            evaluation_buildings: (1..=EVALUATION_BUILDINGS).collect(),
            self_training: false,
            test_weeks: TABLE2_WEEKS.to_vec(),
            training_weeks: 20,
            runs: 3,
            seed: 1,
            methods: vec![
                Method::Optimal,
                Method::Conventional,
                Method::Psc,
                Method::PSC_ANN,
            ],
            expert: Method::Optimal,
            mlp: MlpConfig::default(),
            mlp_variants: Vec::new(),
            forest: ForestConfig::default(),
            boosting: BoostingConfig::default(),
            scenario: ScenarioConfig::default(),
            end_of_week: EndOfWeek::Free,
            mpc: MpcSettings::default(),
            dagger_rounds: DAGGER_ROUNDS,
            building_params: None,
            profile: Profile::Paper,
        }
    }
}

/// The default number of DAgger rounds (see [`ExperimentConfig::dagger_rounds`]).
pub const DAGGER_ROUNDS: usize = 2;

/// The most DAgger rounds a configuration may ask for.
pub const MAX_DAGGER_ROUNDS: usize = 10;

/// The test weeks of the paper's Table 2: 1–12 and 39–46.
pub const TABLE2_WEEKS: [u32; 20] = [
    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 39, 40, 41, 42, 43, 44, 45, 46,
];

impl ExperimentConfig {
    /// Parses and validates a configuration; fields left out take the paper's defaults.
    pub fn from_json(text: &str) -> Result<Self, ExperimentError> {
        let config: Self =
            serde_json::from_str(text).map_err(|e| ExperimentError::Config(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// The configuration as pretty-printed JSON, every default filled in (`from_json` reads it).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The models to train, with their variant labels (empty label = the default setting).
    pub fn models(&self) -> Vec<(Method, String, ModelConfig)> {
        let mut out = Vec::new();
        for &m in &self.methods {
            match m.model_kind() {
                Some(ModelKind::Mlp) if !self.mlp_variants.is_empty() => {
                    for v in &self.mlp_variants {
                        out.push((m, v.label.clone(), ModelConfig::Mlp(v.mlp.clone())));
                    }
                }
                Some(kind) => out.push((m, String::new(), self.model_config(kind))),
                None => {}
            }
        }
        out
    }

    /// The configured hyperparameters of a model kind.
    pub fn model_config(&self, kind: ModelKind) -> ModelConfig {
        match kind {
            ModelKind::Mlp => ModelConfig::Mlp(self.mlp.clone()),
            ModelKind::Forest => ModelConfig::Forest(self.forest.clone()),
            ModelKind::Boosting => ModelConfig::Boosting(self.boosting.clone()),
        }
    }

    /// Rejects configurations the runner cannot carry out, with a message naming the field.
    pub fn validate(&self) -> Result<(), ExperimentError> {
        let bad =
            |field: &'static str, message: String| Err(ExperimentError::Invalid { field, message });
        if self.clusters.is_empty() {
            return bad("clusters", "list at least one cluster (25, 50, 80)".into());
        }
        if let Some(Err(e)) = self.building_params.as_ref().map(BuildingParams::validate) {
            return bad("building_params", e.to_string());
        }
        if let Err(e) = self.mpc.validate() {
            return bad("mpc", e.to_string());
        }
        if has_duplicates(&self.clusters) {
            return bad("clusters", "a cluster is listed twice".into());
        }
        if self.training_building > EVALUATION_BUILDINGS {
            return bad(
                "training_building",
                format!(
                    "{} is out of range: 0 is the training building, 1–{EVALUATION_BUILDINGS} the evaluation buildings",
                    self.training_building
                ),
            );
        }
        if self.evaluation_buildings.is_empty() {
            return bad("evaluation_buildings", "list at least one building".into());
        }
        if let Some(b) = self
            .evaluation_buildings
            .iter()
            .find(|&&b| b == 0 || b > EVALUATION_BUILDINGS)
        {
            return bad(
                "evaluation_buildings",
                format!("building {b} is out of range: expected 1–{EVALUATION_BUILDINGS}"),
            );
        }
        if has_duplicates(&self.evaluation_buildings) {
            return bad("evaluation_buildings", "a building is listed twice".into());
        }
        if self.test_weeks.is_empty() {
            return bad("test_weeks", "list at least one heating week".into());
        }
        if let Some(w) = self.test_weeks.iter().find(|w| !HEATING_WEEKS.contains(w)) {
            return bad(
                "test_weeks",
                format!("week {w} is not a heating week (1–12, 39–52)"),
            );
        }
        if has_duplicates(&self.test_weeks) {
            return bad("test_weeks", "a week is listed twice".into());
        }
        let available = HEATING_WEEKS.len() - 1;
        if self.training_weeks == 0 || self.training_weeks > available {
            return bad(
                "training_weeks",
                format!(
                    "{} training weeks requested; 1–{available} other heating weeks are available",
                    self.training_weeks
                ),
            );
        }
        if self.runs == 0 || self.runs > 100 {
            return bad("runs", format!("{}: expected 1–100", self.runs));
        }
        if self.methods.is_empty() {
            return bad("methods", "list at least one method".into());
        }
        if has_duplicates(&self.methods) {
            return bad("methods", "a method is listed twice".into());
        }
        if self.expert.is_learned() {
            return bad(
                "expert",
                format!("{} cannot be the expert: it is itself learned", self.expert),
            );
        }
        if let Some(m) = self.methods.iter().find(|m| m.is_dagger())
            && self.expert != Method::Optimal
        {
            return bad(
                "expert",
                format!(
                    "{m} labels the states it visits with optimal control's decisions: the expert must be optimal, not {}",
                    self.expert
                ),
            );
        }
        if self.dagger_rounds > MAX_DAGGER_ROUNDS {
            return bad(
                "dagger_rounds",
                format!("{}: expected 0–{MAX_DAGGER_ROUNDS}", self.dagger_rounds),
            );
        }
        let result = self
            .mlp
            .validate()
            .and_then(|_| self.forest.validate())
            .and_then(|_| self.boosting.validate());
        if let Err(e) = result {
            return bad("model", e.to_string());
        }
        for v in &self.mlp_variants {
            if let Err(e) = v.mlp.validate() {
                return bad("mlp_variants", format!("{}: {e}", v.label));
            }
        }
        if has_duplicates(
            &self
                .mlp_variants
                .iter()
                .map(|v| &v.label)
                .collect::<Vec<_>>(),
        ) {
            return bad("mlp_variants", "two variants share a label".into());
        }
        Ok(())
    }
}

fn has_duplicates<T: PartialEq>(items: &[T]) -> bool {
    items
        .iter()
        .enumerate()
        .any(|(i, a)| items[..i].iter().any(|b| a == b))
}
