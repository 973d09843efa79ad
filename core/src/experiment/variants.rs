//! Named scenario variants for the fidelity study (docs/fidelity.md): each changes one or two
//! global settings of a [`ScenarioConfig`] (the tariff, the household's electricity, the weather),
//! so that a Table 2 run under it can be compared week by week with the paper's
//! ([`super::fidelity`]). `paper` is the default scenario.

use super::config::ExperimentConfig;
use crate::method::UnknownName;
use crate::scenario::{ScenarioConfig, TariffKind, WeatherYear};
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// A named change to the scenario of a fidelity-study run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScenarioVariant {
    /// The default scenario, unchanged (day-ahead scaled to a 32 ct/kWh annual mean).
    Paper,
    /// Day-ahead plus fixed surcharges and VAT ([`TariffKind::DayAheadPlusSurcharges`]).
    Surcharges,
    /// Each scenario week scaled to 32 ct/kWh on its own ([`TariffKind::WeekScaledDayAhead`]).
    WeekScaled,
    /// Each calendar month scaled to 32 ct/kWh on its own ([`TariffKind::MonthScaledDayAhead`]).
    MonthScaled,
    /// 1,000 kWh of household electricity per flat and year instead of 2,500.
    #[serde(rename = "household-1000")]
    Household1000,
    /// 1,500 kWh per flat and year.
    #[serde(rename = "household-1500")]
    Household1500,
    /// 2,000 kWh per flat and year.
    #[serde(rename = "household-2000")]
    Household2000,
    /// Day-ahead plus surcharges and 1,000 kWh per flat and year.
    #[serde(rename = "surcharges-household-1000")]
    SurchargesHousehold1000,
    /// Each week scaled to 32 ct/kWh on its own and 1,500 kWh per flat and year: the closest of
    /// the study's combinations on conventional control's weekly costs ([`CALIBRATED`]).
    #[serde(rename = "week-scaled-household-1500")]
    WeekScaledHousehold1500,
    /// The DWD test reference year with an extreme winter ([`WeatherYear::ExtremeWinter`]).
    ExtremeWinter,
}

/// The variant of the `table2-calibrated` and `figure1-calibrated` presets: of the study's
/// variants and their combinations the one whose conventional control follows the paper's weekly
/// costs most closely (highest r, lowest MAPE; docs/fidelity.md). Two global settings change: the
/// tariff and the household's electricity.
pub const CALIBRATED: ScenarioVariant = ScenarioVariant::WeekScaledHousehold1500;

impl ScenarioVariant {
    /// Every variant, `paper` first, in the order of the study's table.
    pub const ALL: [ScenarioVariant; 10] = [
        ScenarioVariant::Paper,
        ScenarioVariant::Surcharges,
        ScenarioVariant::WeekScaled,
        ScenarioVariant::MonthScaled,
        ScenarioVariant::Household1000,
        ScenarioVariant::Household1500,
        ScenarioVariant::Household2000,
        ScenarioVariant::SurchargesHousehold1000,
        ScenarioVariant::WeekScaledHousehold1500,
        ScenarioVariant::ExtremeWinter,
    ];

    /// The variant's name on the command line, in directories and in tables.
    pub fn name(self) -> &'static str {
        match self {
            ScenarioVariant::Paper => "paper",
            ScenarioVariant::Surcharges => "surcharges",
            ScenarioVariant::WeekScaled => "week-scaled",
            ScenarioVariant::MonthScaled => "month-scaled",
            ScenarioVariant::Household1000 => "household-1000",
            ScenarioVariant::Household1500 => "household-1500",
            ScenarioVariant::Household2000 => "household-2000",
            ScenarioVariant::SurchargesHousehold1000 => "surcharges-household-1000",
            ScenarioVariant::WeekScaledHousehold1500 => "week-scaled-household-1500",
            ScenarioVariant::ExtremeWinter => "extreme-winter",
        }
    }

    /// What the variant changes, in a few words.
    pub fn describe(self) -> &'static str {
        match self {
            ScenarioVariant::Paper => {
                "the default scenario (day-ahead scaled to a 32 ct/kWh annual mean)"
            }
            ScenarioVariant::Surcharges => "tariff: day-ahead plus surcharges and VAT",
            ScenarioVariant::WeekScaled => "tariff: each week's day-ahead scaled to 32 ct/kWh",
            ScenarioVariant::MonthScaled => "tariff: each month's day-ahead scaled to 32 ct/kWh",
            ScenarioVariant::Household1000 => "household electricity 1,000 kWh per flat and year",
            ScenarioVariant::Household1500 => "household electricity 1,500 kWh per flat and year",
            ScenarioVariant::Household2000 => "household electricity 2,000 kWh per flat and year",
            ScenarioVariant::SurchargesHousehold1000 => {
                "tariff day-ahead plus surcharges and VAT, household electricity 1,000 kWh per flat"
            }
            ScenarioVariant::WeekScaledHousehold1500 => {
                "tariff each week's day-ahead scaled to 32 ct/kWh, household electricity 1,500 kWh \
                 per flat"
            }
            ScenarioVariant::ExtremeWinter => "weather: the test reference year's extreme winter",
        }
    }

    /// Changes `scenario` as the variant says; every other setting stays.
    pub fn apply(self, scenario: &mut ScenarioConfig) {
        match self {
            ScenarioVariant::Paper => {}
            ScenarioVariant::Surcharges => scenario.tariff = TariffKind::DayAheadPlusSurcharges,
            ScenarioVariant::WeekScaled => scenario.tariff = TariffKind::WeekScaledDayAhead,
            ScenarioVariant::MonthScaled => scenario.tariff = TariffKind::MonthScaledDayAhead,
            ScenarioVariant::Household1000 => scenario.household_kwh_per_flat = 1000.0,
            ScenarioVariant::Household1500 => scenario.household_kwh_per_flat = 1500.0,
            ScenarioVariant::Household2000 => scenario.household_kwh_per_flat = 2000.0,
            ScenarioVariant::SurchargesHousehold1000 => {
                scenario.tariff = TariffKind::DayAheadPlusSurcharges;
                scenario.household_kwh_per_flat = 1000.0;
            }
            ScenarioVariant::WeekScaledHousehold1500 => {
                scenario.tariff = TariffKind::WeekScaledDayAhead;
                scenario.household_kwh_per_flat = 1500.0;
            }
            ScenarioVariant::ExtremeWinter => scenario.weather = WeatherYear::ExtremeWinter,
        }
    }

    /// `config` with the variant applied to its scenario and the variant's name appended to its
    /// name (`table2 (surcharges)`).
    pub fn configure(self, config: &ExperimentConfig) -> ExperimentConfig {
        let mut c = config.clone();
        self.apply(&mut c.scenario);
        c.name = format!("{} ({})", config.name, self.name());
        c
    }
}

impl std::fmt::Display for ScenarioVariant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScenarioVariant {
    type Err = UnknownName;

    fn from_str(text: &str) -> Result<Self, UnknownName> {
        Self::ALL
            .into_iter()
            .find(|v| v.name() == text.trim())
            .ok_or_else(|| {
                UnknownName::new(
                    "scenario variant",
                    text,
                    Self::ALL.map(ScenarioVariant::name),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::ScenarioSet;

    #[test]
    fn names_round_trip_and_an_unknown_name_lists_the_known_ones() {
        for v in ScenarioVariant::ALL {
            assert_eq!(v.name().parse::<ScenarioVariant>(), Ok(v));
            assert_eq!(v.to_string(), v.name());
            let json = serde_json::to_string(&v).unwrap();
            assert_eq!(json, format!("\"{}\"", v.name()));
            assert!(!v.describe().is_empty());
        }
        let err = "household-900".parse::<ScenarioVariant>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown scenario variant `household-900`: expected one of paper, surcharges, \
             week-scaled, month-scaled, household-1000, household-1500, household-2000, \
             surcharges-household-1000, week-scaled-household-1500, extreme-winter"
        );
    }

    #[test]
    fn each_variant_changes_only_its_settings_and_builds_a_scenario() {
        let base = ScenarioConfig::default();
        let mut changed = Vec::new();
        for v in ScenarioVariant::ALL {
            let mut c = base.clone();
            v.apply(&mut c);
            let fields = [
                c.tariff != base.tariff,
                c.household_kwh_per_flat != base.household_kwh_per_flat,
                c.weather != base.weather,
            ];
            // Nothing else moves: undoing the three fields gives the default back.
            let mut undone = c.clone();
            undone.tariff = base.tariff;
            undone.household_kwh_per_flat = base.household_kwh_per_flat;
            undone.weather = base.weather;
            assert_eq!(undone, base, "{v}");
            assert_eq!(v == ScenarioVariant::Paper, !fields.contains(&true), "{v}");
            assert!(!changed.contains(&c), "{v} repeats another variant");
            ScenarioSet::new(&c).unwrap_or_else(|e| panic!("{v}: {e}"));
            changed.push(c);
        }
        let both = ScenarioVariant::SurchargesHousehold1000.configure(&ExperimentConfig {
            name: "table2".into(),
            ..ExperimentConfig::default()
        });
        assert_eq!(both.name, "table2 (surcharges-household-1000)");
        assert_eq!(
            (both.scenario.tariff, both.scenario.household_kwh_per_flat),
            (TariffKind::DayAheadPlusSurcharges, 1000.0)
        );
    }

    #[test]
    fn the_calibrated_presets_are_table2_and_figure1_under_the_calibrated_variant() {
        for (calibrated, plain) in [
            ("table2-calibrated", "table2"),
            ("figure1-calibrated", "figure1"),
        ] {
            let c = crate::experiment::preset(calibrated).unwrap();
            let mut expected = crate::experiment::preset(plain).unwrap();
            CALIBRATED.apply(&mut expected.scenario);
            expected.name = calibrated.to_string();
            assert_eq!(c, expected);
            assert_eq!(c.scenario.tariff, TariffKind::WeekScaledDayAhead);
            assert_eq!(c.scenario.household_kwh_per_flat, 1500.0);
            assert!(crate::experiment::preset_names().any(|n| n == calibrated));
        }
        // The default scenario stays the paper's.
        assert_eq!(
            crate::experiment::preset("table2").unwrap().scenario,
            ScenarioConfig::default()
        );
    }
}
