//! What the week explorer shows: cluster, building, week and the scenario's tariff, price year and
//! weather. Kept in the URL hash (`#page=week&cluster=50&building=3&week=2&tariff=scaled&prices=2018&weather=average`)
//! so that a link reproduces a run on any static host.

use psc_core::Cluster;
use psc_core::scenario::{PriceYear, ScenarioConfig, TariffKind, WeatherYear};

use crate::data;

/// The user's choice of scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    pub cluster: Cluster,
    /// 0 is the training building, 1..=EVALUATION_BUILDINGS the evaluation buildings.
    pub building: usize,
    /// One of the paper's heating weeks (1–12, 39–52).
    pub week: u32,
    pub tariff: TariffKind,
    pub price_year: PriceYear,
    pub weather: WeatherYear,
}

impl Default for Settings {
    /// A cold January week of the paper's reference cluster, first evaluation building, with the
    /// core's default scenario (2018 prices scaled to a residential mean, average weather year).
    fn default() -> Self {
        let c = ScenarioConfig::default();
        Self {
            cluster: Cluster::C50,
            building: 1,
            week: 2,
            tariff: c.tariff,
            price_year: c.price_year,
            weather: c.weather,
        }
    }
}

/// URL value of a tariff.
pub fn tariff_key(t: TariffKind) -> &'static str {
    match t {
        TariffKind::ScaledDayAhead => "scaled",
        TariffKind::DayAheadPlusSurcharges => "surcharges",
    }
}

/// Readable name of a tariff.
pub fn tariff_label(t: TariffKind) -> &'static str {
    match t {
        TariffKind::ScaledDayAhead => "day-ahead scaled to 32 ct/kWh mean",
        TariffKind::DayAheadPlusSurcharges => "day-ahead plus surcharges and VAT",
    }
}

/// Every tariff, in the order of the form.
pub const TARIFFS: [TariffKind; 2] = [
    TariffKind::ScaledDayAhead,
    TariffKind::DayAheadPlusSurcharges,
];

/// Every price year, in the order of the form.
pub const PRICE_YEARS: [PriceYear; 2] = [PriceYear::Y2018, PriceYear::Y2015];

/// Every weather year, in the order of the form.
pub const WEATHERS: [WeatherYear; 2] = [WeatherYear::Average, WeatherYear::ExtremeWinter];

/// URL value of a weather year.
pub fn weather_key(w: WeatherYear) -> &'static str {
    match w {
        WeatherYear::Average => "average",
        WeatherYear::ExtremeWinter => "extreme-winter",
    }
}

/// Readable name of a weather year.
pub fn weather_label(w: WeatherYear) -> &'static str {
    match w {
        WeatherYear::Average => "average year",
        WeatherYear::ExtremeWinter => "extreme winter",
    }
}

impl Settings {
    /// Reads `key=value` pairs from a URL hash or query (leading `#` or `?` allowed). Unknown keys are
    /// ignored and invalid values fall back to the default, so an edited link never breaks the page.
    pub fn from_query(text: &str) -> Self {
        let mut settings = Self::default();
        let text = text.trim_start_matches(['#', '?']);
        for pair in text.split('&') {
            let Some((key, value)) = pair.split_once('=') else {
                continue;
            };
            match key {
                "cluster" => {
                    if let Some(c) = value
                        .parse()
                        .ok()
                        .and_then(|v| Cluster::from_kwh_per_m2a(v).ok())
                    {
                        settings.cluster = c;
                    }
                }
                "building" => {
                    if let Some(b) = value
                        .parse()
                        .ok()
                        .filter(|b| *b <= data::evaluation_buildings())
                    {
                        settings.building = b;
                    }
                }
                "week" => {
                    if let Some(w) = value
                        .parse()
                        .ok()
                        .filter(|w| data::heating_weeks().contains(w))
                    {
                        settings.week = w;
                    }
                }
                "tariff" => {
                    if let Some(t) = TARIFFS.into_iter().find(|t| tariff_key(*t) == value) {
                        settings.tariff = t;
                    }
                }
                "prices" => {
                    if let Some(y) = value
                        .parse()
                        .ok()
                        .and_then(|v: u32| PriceYear::try_from(v).ok())
                    {
                        settings.price_year = y;
                    }
                }
                "weather" => {
                    if let Some(w) = WEATHERS.into_iter().find(|w| weather_key(*w) == value) {
                        settings.weather = w;
                    }
                }
                _ => {}
            }
        }
        settings
    }

    /// The scenario configuration these settings select (the core's defaults otherwise).
    pub fn scenario_config(self) -> ScenarioConfig {
        ScenarioConfig {
            tariff: self.tariff,
            price_year: self.price_year,
            weather: self.weather,
            ..ScenarioConfig::default()
        }
    }

    /// The inverse of [`Self::from_query`], without the leading `#`.
    pub fn to_query(self) -> String {
        format!(
            "cluster={}&building={}&week={}&tariff={}&prices={}&weather={}",
            self.cluster,
            self.building,
            self.week,
            tariff_key(self.tariff),
            self.price_year.year(),
            weather_key(self.weather)
        )
    }

    /// A one-line description for headings and the status line.
    pub fn describe(self) -> String {
        format!(
            "cluster {} kWh/(m²·a), {}, week {} ({} prices {}, {})",
            self.cluster,
            building_label(self.building),
            self.week,
            self.price_year.year(),
            tariff_label(self.tariff),
            weather_label(self.weather)
        )
    }
}

/// "training building" or "building 3".
pub fn building_label(building: usize) -> String {
    if building == 0 {
        "training building".to_string()
    } else {
        format!("building {building}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_round_trip() {
        let s = Settings {
            cluster: Cluster::C80,
            building: 0,
            week: 40,
            tariff: TariffKind::DayAheadPlusSurcharges,
            price_year: PriceYear::Y2015,
            weather: WeatherYear::ExtremeWinter,
        };
        assert_eq!(Settings::from_query(&format!("#{}", s.to_query())), s);
        assert_eq!(Settings::from_query(&s.to_query()), s);
    }

    #[test]
    fn bad_values_fall_back_per_field() {
        let d = Settings::default();
        let s = Settings::from_query("?cluster=33&building=3&week=20&x=1&junk");
        assert_eq!(s.cluster, d.cluster, "33 is no cluster");
        assert_eq!(s.building, 3);
        assert_eq!(s.week, d.week, "week 20 is not a heating week");
        assert_eq!(Settings::from_query("building=999").building, d.building);
        assert_eq!(Settings::from_query(""), d);
        let s = Settings::from_query("page=week&tariff=nope&prices=2016&weather=extreme-winter");
        assert_eq!((s.tariff, s.price_year), (d.tariff, d.price_year));
        assert_eq!(s.weather, WeatherYear::ExtremeWinter);
    }
}
