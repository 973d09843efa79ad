//! Which reading of the method a run follows: the paper's text (the default) or the code the
//! authors published with it, where the two differ (docs/fidelity.md lists every difference with
//! the authors' file and line). A profile only chooses values of parameters the building and the
//! controllers already have, so a run under either profile goes through the same code.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::building::BuildingParams;
use crate::controller::{ConventionalRule, ConventionalSettings};
use crate::week::PriceWindow;

/// A named set of choices where the paper's text and the authors' code differ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Profile {
    /// The paper's text (Dengiz & Kleinebrahm, Energy and AI 18 (2024) 100441).
    #[default]
    Paper,
    /// The authors' published code as it runs at 30-minute slots.
    AuthorsCode,
}

/// An unknown profile name, with the known ones.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown profile {0:?}; known profiles: paper, authors-code")]
pub struct UnknownProfile(pub String);

/// The authors' code's standing losses of the storage: 45 W × 5 (SetUpScenarios.py:59).
pub const AUTHORS_STORAGE_LOSS_W: f64 = 225.0;
/// The authors' code's band at 30-minute slots, °C: the optimiser's bounds and the storage
/// factor's scale (SetUpScenarios.py:86–87).
pub const AUTHORS_BAND_C: (f64, f64) = (20.9, 23.6);

impl Profile {
    /// Both profiles, the default first.
    pub const ALL: [Profile; 2] = [Profile::Paper, Profile::AuthorsCode];

    /// The name in configurations, links and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Paper => "paper",
            Profile::AuthorsCode => "authors-code",
        }
    }

    /// Whether this is the paper's profile, the default (configurations leave it out).
    pub fn is_paper(&self) -> bool {
        *self == Profile::Paper
    }

    /// A building's parameters under this profile: the authors' code runs with 225 W standing
    /// losses, the band 20.9–23.6 °C and PSC's price window fixed per calendar day.
    pub fn building(self, params: BuildingParams) -> BuildingParams {
        match self {
            Profile::Paper => params,
            Profile::AuthorsCode => BuildingParams {
                storage_loss_w: AUTHORS_STORAGE_LOSS_W,
                t_min_c: AUTHORS_BAND_C.0,
                t_max_c: AUTHORS_BAND_C.1,
                price_window: PriceWindow::CalendarDay,
                ..params
            },
        }
    }

    /// Conventional control's settings under this profile.
    pub fn conventional(self) -> ConventionalSettings {
        ConventionalSettings {
            rule: match self {
                Profile::Paper => ConventionalRule::Proportional,
                Profile::AuthorsCode => ConventionalRule::AsCoded,
            },
            ..ConventionalSettings::default()
        }
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Profile {
    type Err = UnknownProfile;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == text.trim())
            .ok_or_else(|| UnknownProfile(text.trim().to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::building::Cluster;

    #[test]
    fn the_paper_profile_changes_nothing() {
        let p = BuildingParams::for_cluster(Cluster::C25);
        assert_eq!(Profile::Paper.building(p.clone()), p);
        assert_eq!(
            Profile::Paper.conventional(),
            ConventionalSettings::default()
        );
        assert_eq!(Profile::default(), Profile::Paper);
    }

    #[test]
    fn the_authors_code_profile_sets_the_losses_the_band_the_window_and_the_rule() {
        let p = Profile::AuthorsCode.building(BuildingParams::for_cluster(Cluster::C80));
        assert_eq!(p.storage_loss_w, 225.0);
        assert_eq!((p.t_min_c, p.t_max_c), (20.9, 23.6));
        assert_eq!(p.price_window, PriceWindow::CalendarDay);
        assert_eq!(
            p.p_hp_max_w,
            Cluster::C80.heat_pump_w(),
            "the cluster's heat pump stays"
        );
        assert!(p.validate().is_ok());
        assert_eq!(
            Profile::AuthorsCode.conventional().rule,
            ConventionalRule::AsCoded
        );
    }

    #[test]
    fn names_round_trip_and_an_unknown_one_lists_the_known() {
        for p in Profile::ALL {
            assert_eq!(p.name().parse::<Profile>(), Ok(p));
            let json = serde_json::to_string(&p).unwrap();
            assert_eq!(json, format!("\"{}\"", p.name()));
        }
        let e = "authors".parse::<Profile>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown profile \"authors\"; known profiles: paper, authors-code"
        );
        assert!(
            Profile::ALL
                .iter()
                .all(|p| e.to_string().contains(p.name()))
        );
    }

    #[test]
    fn an_experiment_names_its_profile_and_leaves_the_paper_out_of_its_json() {
        use crate::experiment::ExperimentConfig;
        let c = ExperimentConfig::from_json(r#"{"profile": "authors-code"}"#).unwrap();
        assert_eq!(c.profile, Profile::AuthorsCode);
        assert!(c.to_json().contains(r#""profile": "authors-code""#));
        assert!(!ExperimentConfig::default().to_json().contains("profile"));
        let e = ExperimentConfig::from_json(r#"{"profile": "code"}"#).unwrap_err();
        let e = e.to_string();
        assert!(e.contains("paper") && e.contains("authors-code"), "{e}");
    }
}
