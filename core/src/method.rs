//! The methods the project compares, as one type. A method's name is its identity in the CLI
//! (`--method`), in experiment configs, in `records.csv` and in the app's URLs; [`Method::label`] is
//! what people read. Adding a method means adding a variant here and its controller in
//! [`crate::controller`]; the compiler then points at every place that must know about it.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The three regression models PSC-ML can embed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// A multi-layer perceptron (the paper's PSC-ANN).
    Mlp,
    /// A random forest (PSC-RF, the paper's Figure 2).
    Forest,
    /// Gradient-boosted trees (PSC-GBDT, the paper's Figure 2).
    Boosting,
}

impl ModelKind {
    /// Every model kind, in the order of tables and selectors.
    pub const ALL: [ModelKind; 3] = [ModelKind::Mlp, ModelKind::Forest, ModelKind::Boosting];

    /// The `kind` of model files and model configs.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Mlp => "mlp",
            ModelKind::Forest => "forest",
            ModelKind::Boosting => "boosting",
        }
    }

    /// The name people read, e.g. "random forest".
    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Mlp => "neural network",
            ModelKind::Forest => "random forest",
            ModelKind::Boosting => "gradient boosting",
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for ModelKind {
    type Err = UnknownName;

    fn from_str(text: &str) -> Result<Self, UnknownName> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == text.trim())
            .ok_or_else(|| UnknownName::new("model kind", text, Self::ALL.map(ModelKind::name)))
    }
}

/// A control method. The order of the variants is the order of tables and charts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// Optimal control: the week's MILP with perfect foresight (the expert).
    Optimal,
    /// Conventional control: price-blind, holds the storage at 22 °C (docs/model.md §7).
    Conventional,
    /// The price-storage-control heuristic.
    Psc,
    /// Model-predictive control with day-ahead prices and forecasts (beyond the paper).
    Mpc,
    /// PSC with a trained model proposing the modulation (PSC-ANN, PSC-RF, PSC-GBDT).
    PscMl(ModelKind),
    /// PSC-ML whose model is trained with DAgger (beyond the paper): behaviour cloning first, then
    /// rounds that add the states the controller itself visits, labelled with the expert's optimal
    /// decision from each of them. The same controller, features and safety rules as [`Method::PscMl`].
    Dagger(ModelKind),
}

impl Method {
    /// Every method, in the order of tables and charts.
    pub const ALL: [Method; 10] = [
        Method::Optimal,
        Method::Conventional,
        Method::Psc,
        Method::Mpc,
        Method::PscMl(ModelKind::Mlp),
        Method::PscMl(ModelKind::Forest),
        Method::PscMl(ModelKind::Boosting),
        Method::Dagger(ModelKind::Mlp),
        Method::Dagger(ModelKind::Forest),
        Method::Dagger(ModelKind::Boosting),
    ];

    /// The paper's methods that run without a trained model.
    pub const REFERENCE: [Method; 3] = [Method::Conventional, Method::Psc, Method::Optimal];

    /// Every method that runs without a trained model: the paper's three and model-predictive
    /// control (what the week explorer shows before any training).
    pub const MODEL_FREE: [Method; 4] = [
        Method::Conventional,
        Method::Psc,
        Method::Optimal,
        Method::Mpc,
    ];

    /// The paper's methods and the two tree models of its Figure 2.
    pub const PAPER: [Method; 6] = [
        Method::Optimal,
        Method::Conventional,
        Method::Psc,
        Method::PscMl(ModelKind::Mlp),
        Method::PscMl(ModelKind::Forest),
        Method::PscMl(ModelKind::Boosting),
    ];

    /// The paper's PSC-ANN.
    pub const PSC_ANN: Method = Method::PscMl(ModelKind::Mlp);

    /// PSC-ANN trained with DAgger.
    pub const PSC_ANN_DAGGER: Method = Method::Dagger(ModelKind::Mlp);

    /// The machine name: `optimal`, `conventional`, `psc`, `psc-ann`, `psc-rf`, `psc-gbdt`,
    /// `psc-ann-dagger`, …
    pub fn name(self) -> &'static str {
        match self {
            Method::Optimal => "optimal",
            Method::Conventional => "conventional",
            Method::Psc => "psc",
            Method::Mpc => "mpc",
            Method::PscMl(ModelKind::Mlp) => "psc-ann",
            Method::PscMl(ModelKind::Forest) => "psc-rf",
            Method::PscMl(ModelKind::Boosting) => "psc-gbdt",
            Method::Dagger(ModelKind::Mlp) => "psc-ann-dagger",
            Method::Dagger(ModelKind::Forest) => "psc-rf-dagger",
            Method::Dagger(ModelKind::Boosting) => "psc-gbdt-dagger",
        }
    }

    /// The name people read, as the paper writes it.
    pub fn label(self) -> &'static str {
        match self {
            Method::Optimal => "Optimal control",
            Method::Conventional => "Conventional control",
            Method::Psc => "PSC",
            Method::Mpc => "MPC (day-ahead)",
            Method::PscMl(ModelKind::Mlp) => "PSC-ANN",
            Method::PscMl(ModelKind::Forest) => "PSC-RF",
            Method::PscMl(ModelKind::Boosting) => "PSC-GBDT",
            Method::Dagger(ModelKind::Mlp) => "PSC-ANN (DAgger)",
            Method::Dagger(ModelKind::Forest) => "PSC-RF (DAgger)",
            Method::Dagger(ModelKind::Boosting) => "PSC-GBDT (DAgger)",
        }
    }

    /// The model a PSC-ML method embeds; `None` for the methods that need none.
    pub fn model_kind(self) -> Option<ModelKind> {
        match self {
            Method::PscMl(kind) | Method::Dagger(kind) => Some(kind),
            _ => None,
        }
    }

    /// Trained with DAgger (on the states it visits itself, not only the expert's).
    pub fn is_dagger(self) -> bool {
        matches!(self, Method::Dagger(_))
    }

    /// PSC-ML methods (also those trained with DAgger) need a trained model; the others run as
    /// they are.
    pub fn is_learned(self) -> bool {
        self.model_kind().is_some()
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Method {
    type Err = UnknownName;

    fn from_str(text: &str) -> Result<Self, UnknownName> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == text.trim())
            .ok_or_else(|| UnknownName::new("method", text, Self::ALL.map(Method::name)))
    }
}

impl Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = std::borrow::Cow::<'de, str>::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// A name that is not one of the known ones, with the list of those that are.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown {what} `{given}`: expected one of {}", expected.join(", "))]
pub struct UnknownName {
    /// What kind of name was expected, e.g. `method` or `model kind`.
    pub what: &'static str,
    /// The name as given, trimmed and cut to 40 characters.
    pub given: String,
    /// Every known name of that kind.
    pub expected: Vec<&'static str>,
}

impl UnknownName {
    pub(crate) fn new<const N: usize>(
        what: &'static str,
        given: &str,
        expected: [&'static str; N],
    ) -> Self {
        let mut given = given.trim().to_string();
        if given.chars().count() > 40 {
            given = given.chars().take(40).collect::<String>() + "…";
        }
        Self {
            what,
            given,
            expected: expected.to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_text_and_json() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{m}\""));
            assert_eq!(serde_json::from_str::<Method>(&json).unwrap(), m);
        }
        for k in ModelKind::ALL {
            assert_eq!(k.name().parse::<ModelKind>(), Ok(k));
            assert_eq!(serde_json::to_string(&k).unwrap(), format!("\"{k}\""));
        }
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let e = "psc-svm".parse::<Method>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown method `psc-svm`: expected one of optimal, conventional, psc, mpc, psc-ann, psc-rf, psc-gbdt, psc-ann-dagger, psc-rf-dagger, psc-gbdt-dagger"
        );
        // Names are case-sensitive.
        assert!(serde_json::from_str::<Method>("\"MPC\"").is_err());
    }

    #[test]
    fn every_learned_method_names_its_model() {
        for m in Method::ALL {
            assert_eq!(m.is_learned(), m.model_kind().is_some());
            assert_eq!(
                m.is_learned(),
                !(Method::REFERENCE.contains(&m) || m == Method::Mpc)
            );
        }
        assert_eq!(Method::PSC_ANN.model_kind(), Some(ModelKind::Mlp));
        assert_eq!(Method::PSC_ANN_DAGGER.model_kind(), Some(ModelKind::Mlp));
        assert!(Method::PSC_ANN_DAGGER.is_dagger() && !Method::PSC_ANN.is_dagger());
        assert!(Method::PSC_ANN < Method::PSC_ANN_DAGGER);
    }
}
