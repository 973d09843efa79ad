//! What the week explorer shows: cluster, building, week, the scenario's tariff, price year and
//! weather, how the heat left in the storage at the end of the week counts, and the profile (the
//! paper's text or the authors' code). Kept in the URL hash
//! (`#page=week&cluster=50&building=3&week=2&tariff=scaled&prices=2021&weather=average&end=free&profile=paper`)
//! so that a link reproduces a run on any static host.

use psc_core::scenario::{PriceYear, ScenarioConfig, TariffKind, WeatherYear};
use psc_core::{BuildingParams, Cluster, EndOfWeek, Profile};

use crate::platform::route::{Page, hash_pairs};
use crate::session::form::{NotUsed, Unused, one_of};
pub use crate::session::labels::{
    TARIFFS, WEATHERS, building_label, end_of_week_label, end_of_week_note, evaluation_buildings,
    heating_weeks, profile_label, profile_note, tariff_key, tariff_label, weather_key,
    weather_label, week_ranges,
};

/// The URL key of the pinned run ([`crate::session::pin`]), which the week explorer's link carries
/// beside its settings.
pub const PIN_KEY: &str = "pin";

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
    /// How the heat left in the storage at the end of the week counts (URL `end=`, the core's
    /// [`EndOfWeek::name`]); it goes into [`psc_core::BuildingParams::end_of_week`] of the runs.
    pub end_of_week: EndOfWeek,
    /// The paper's text or the authors' code where they differ (URL `profile=`, the core's
    /// [`Profile::name`]): it sets the buildings' defaults and conventional control's rule.
    pub profile: Profile,
}

impl Default for Settings {
    /// A cold January week of the paper's reference cluster, first evaluation building, with the
    /// core's default scenario (2021 prices, the paper's year, scaled to a residential mean,
    /// average weather year). The price years of the form are [`PriceYear::ALL`].
    fn default() -> Self {
        let c = ScenarioConfig::default();
        Self {
            cluster: Cluster::C50,
            building: 1,
            week: 2,
            tariff: c.tariff,
            price_year: c.price_year,
            weather: c.weather,
            end_of_week: EndOfWeek::default(),
            profile: Profile::default(),
        }
    }
}

/// Why [`Settings::set`] refused a value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refused {
    /// The key names no setting of the week explorer.
    NotASetting,
    /// The value is not one the setting takes: `what` the setting is ("a cluster"), `choices`
    /// its values (`25, 50 or 80`).
    NotOne { what: &'static str, choices: String },
}

impl Refused {
    /// The refusal in a clause about `key`'s `value` (the pin's reason): `cluster 33 is not one
    /// of 25, 50 or 80`.
    pub fn clause(&self, key: &str, value: &str) -> String {
        match self {
            Refused::NotASetting => format!("{key} is not a setting of the week explorer"),
            Refused::NotOne { choices, .. } => format!("{key} {value} is not one of {choices}"),
        }
    }
}

/// A setting of the week explorer as the URL names it: the one spelling of its key, which
/// [`Settings::set`] reads, [`Settings::pairs`] writes and the link notes name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SettingKey {
    Cluster,
    Building,
    Week,
    Tariff,
    Prices,
    Weather,
    End,
    Profile,
}

impl SettingKey {
    /// Every setting, in the order of the form.
    pub const ALL: [SettingKey; 8] = [
        SettingKey::Cluster,
        SettingKey::Building,
        SettingKey::Week,
        SettingKey::Tariff,
        SettingKey::Prices,
        SettingKey::Weather,
        SettingKey::End,
        SettingKey::Profile,
    ];

    /// The key in the URL.
    pub fn key(self) -> &'static str {
        match self {
            SettingKey::Cluster => "cluster",
            SettingKey::Building => "building",
            SettingKey::Week => "week",
            SettingKey::Tariff => "tariff",
            SettingKey::Prices => "prices",
            SettingKey::Weather => "weather",
            SettingKey::End => "end",
            SettingKey::Profile => "profile",
        }
    }

    /// The setting of a URL key, `None` for a key that is no setting.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.key() == key)
    }

    /// What the setting is and the values it takes (`("a cluster", "25, 50 or 80")`). The Train
    /// and Experiments pages read the same keys in the same words ([`expected`]).
    pub fn choices(self) -> (&'static str, String) {
        let strings = |items: Vec<String>| one_of(&items);
        match self {
            SettingKey::Cluster => (
                "a cluster",
                strings(Cluster::ALL.map(|c| c.to_string()).to_vec()),
            ),
            SettingKey::Building => ("a building", format!("0–{}", evaluation_buildings())),
            SettingKey::Week => ("a heating week", week_ranges(heating_weeks())),
            SettingKey::Tariff => (
                "a tariff",
                strings(TARIFFS.map(|t| tariff_key(t).to_string()).to_vec()),
            ),
            SettingKey::Prices => (
                "a price year",
                strings(PriceYear::ALL.map(|y| y.to_string()).to_vec()),
            ),
            SettingKey::Weather => (
                "a weather year",
                strings(WEATHERS.map(|w| weather_key(w).to_string()).to_vec()),
            ),
            SettingKey::End => (
                "an end of the week",
                strings(EndOfWeek::ALL.map(|e| e.name().to_string()).to_vec()),
            ),
            SettingKey::Profile => (
                "a profile",
                strings(Profile::ALL.map(|p| p.name().to_string()).to_vec()),
            ),
        }
    }
}

/// What a setting's key takes, for the notes on a link: `a cluster (25, 50 or 80)`.
pub fn expected(key: SettingKey) -> String {
    let (what, choices) = key.choices();
    format!("{what} ({choices})")
}

/// The page of the week explorer in the notes on its link.
const WEEK_PAGE: &str = "the week explorer";

impl Settings {
    /// Reads `key=value` pairs from a URL hash or query (leading `#` or `?` allowed); what it
    /// does not use stays the default (see [`Self::from_link`] for the notes on it).
    pub fn from_query(text: &str) -> Self {
        Self::from_link(text).0
    }

    /// The settings a link gives, and what of it the week explorer did not use: unknown keys,
    /// values that are no choice of their setting (the setting keeps its default, which the note
    /// names) and a `page` that is no page. So an edited link never breaks the page, and the page
    /// says what it shows instead. `pin` is read by [`crate::session::pin::pin_in`].
    pub fn from_link(text: &str) -> (Self, Vec<NotUsed>) {
        let mut settings = Self::default();
        let mut refused = Vec::new();
        let mut notes = Vec::new();
        for (key, value) in hash_pairs(text) {
            match key.as_str() {
                PIN_KEY => {}
                "page" => {
                    if !Page::ALL.iter().any(|p| p.key() == value) {
                        let keys: Vec<&str> = Page::ALL.iter().map(|p| p.key()).collect();
                        notes.push(NotUsed {
                            key,
                            value,
                            why: Unused::Invalid {
                                expected: format!("a page ({})", one_of(&keys)),
                                instead: format!("showing {WEEK_PAGE}"),
                            },
                        });
                    }
                }
                _ => {
                    if let Err(why) = settings.set(&key, &value) {
                        refused.push((key, value, why));
                    }
                }
            }
        }
        // What is shown instead is known once every value is read (a key may come twice).
        let pairs = settings.pairs();
        for (key, value, why) in refused {
            let why = match why {
                Refused::NotASetting => Unused::UnknownKey { page: WEEK_PAGE },
                Refused::NotOne { what, choices } => Unused::Invalid {
                    expected: format!("{what} ({choices})"),
                    instead: pairs
                        .iter()
                        .find(|(k, _)| *k == key)
                        .map(|(k, v)| format!("showing {k} {v}"))
                        .unwrap_or_default(),
                },
            };
            notes.push(NotUsed { key, value, why });
        }
        (settings, notes)
    }

    /// Sets the setting named by its URL key (those of [`Self::pairs`]) from its URL value; an
    /// unknown key or an invalid value is refused, saying why (the setting keeps its value).
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), Refused> {
        let setting = SettingKey::from_key(key).ok_or(Refused::NotASetting)?;
        let ok = match setting {
            SettingKey::Cluster => value.parse::<Cluster>().map(|c| self.cluster = c).is_ok(),
            SettingKey::Building => value
                .parse()
                .ok()
                .filter(|b| *b <= evaluation_buildings())
                .map(|b| self.building = b)
                .is_some(),
            SettingKey::Week => value
                .parse()
                .ok()
                .filter(|w| heating_weeks().contains(w))
                .map(|w| self.week = w)
                .is_some(),
            SettingKey::Tariff => TARIFFS
                .into_iter()
                .find(|t| tariff_key(*t) == value)
                .map(|t| self.tariff = t)
                .is_some(),
            SettingKey::Prices => value
                .parse::<PriceYear>()
                .map(|y| self.price_year = y)
                .is_ok(),
            SettingKey::Weather => WEATHERS
                .into_iter()
                .find(|w| weather_key(*w) == value)
                .map(|w| self.weather = w)
                .is_some(),
            SettingKey::End => value
                .parse::<EndOfWeek>()
                .map(|e| self.end_of_week = e)
                .is_ok(),
            SettingKey::Profile => value.parse::<Profile>().map(|p| self.profile = p).is_ok(),
        };
        if ok {
            Ok(())
        } else {
            let (what, choices) = setting.choices();
            Err(Refused::NotOne { what, choices })
        }
    }

    /// Every setting as its URL key and value, in the order of the form ([`Self::set`] reads
    /// them back): the one spelling of the settings that the URL and a pinned run share.
    pub fn pairs(self) -> [(&'static str, String); 8] {
        SettingKey::ALL.map(|k| {
            let value = match k {
                SettingKey::Cluster => self.cluster.to_string(),
                SettingKey::Building => self.building.to_string(),
                SettingKey::Week => self.week.to_string(),
                SettingKey::Tariff => tariff_key(self.tariff).to_string(),
                SettingKey::Prices => self.price_year.year().to_string(),
                SettingKey::Weather => weather_key(self.weather).to_string(),
                SettingKey::End => self.end_of_week.name().to_string(),
                SettingKey::Profile => self.profile.name().to_string(),
            };
            (k.key(), value)
        })
    }

    /// What of these settings differs from `other`, in words, in the order of the form
    /// (`["cluster 25 kWh/(m²·a)", "week 40"]`): what a pinned run says about itself.
    pub fn differences_from(self, other: Settings) -> Vec<String> {
        let mut out = Vec::new();
        if self.cluster != other.cluster {
            out.push(format!("cluster {} kWh/(m²·a)", self.cluster));
        }
        if self.building != other.building {
            out.push(building_label(self.building));
        }
        if self.week != other.week {
            out.push(format!("week {}", self.week));
        }
        if self.tariff != other.tariff {
            out.push(format!("tariff {}", tariff_label(self.tariff)));
        }
        if self.price_year != other.price_year {
            out.push(format!("{} prices", self.price_year.year()));
        }
        if self.weather != other.weather {
            out.push(weather_label(self.weather).to_string());
        }
        if self.end_of_week != other.end_of_week {
            out.push(format!("end of week {}", self.end_of_week.name()));
        }
        if self.profile != other.profile {
            out.push(format!("profile {}", self.profile.name()));
        }
        out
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
        self.pairs()
            .map(|(key, value)| format!("{key}={value}"))
            .join("&")
    }

    /// The building parameters of a run: the user's `custom` ones as given, or the cluster's
    /// defaults under the profile, with the chosen end of the week.
    pub fn building_params(self, custom: Option<&BuildingParams>) -> BuildingParams {
        BuildingParams {
            end_of_week: self.end_of_week,
            ..custom.cloned().unwrap_or_else(|| {
                self.profile
                    .building(BuildingParams::for_cluster(self.cluster))
            })
        }
    }

    /// A one-line description for headings and the status line.
    pub fn describe(self) -> String {
        let profile = if self.profile.is_paper() {
            String::new()
        } else {
            format!(", profile {}", self.profile.name())
        };
        format!(
            "cluster {} kWh/(m²·a), {}, week {} ({} prices {}, {}, end of week {}{profile})",
            self.cluster,
            building_label(self.building),
            self.week,
            self.price_year.year(),
            tariff_label(self.tariff),
            weather_label(self.weather),
            self.end_of_week.name()
        )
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
            end_of_week: EndOfWeek::Valued,
            profile: Profile::AuthorsCode,
        };
        assert_eq!(Settings::from_query(&format!("#{}", s.to_query())), s);
        assert_eq!(Settings::from_query(&s.to_query()), s);
        // Every price year of the form survives the URL.
        for price_year in PriceYear::ALL {
            let s = Settings { price_year, ..s };
            assert!(s.to_query().contains(&format!("prices={price_year}")));
            assert_eq!(Settings::from_query(&s.to_query()), s);
        }
        // Every tariff of the form survives the URL, under its own key and label.
        for tariff in TARIFFS {
            let s = Settings { tariff, ..s };
            assert!(
                s.to_query()
                    .contains(&format!("tariff={}", tariff_key(tariff)))
            );
            assert_eq!(Settings::from_query(&s.to_query()), s);
        }
        let keys: std::collections::BTreeSet<_> = TARIFFS.map(tariff_key).into_iter().collect();
        let labels: std::collections::BTreeSet<_> = TARIFFS.map(tariff_label).into_iter().collect();
        assert_eq!(
            (keys.len(), labels.len()),
            (TariffKind::ALL.len(), TariffKind::ALL.len())
        );
        // Every end-of-week mode survives the URL, under the core's name.
        for end_of_week in EndOfWeek::ALL {
            let s = Settings { end_of_week, ..s };
            assert!(
                s.to_query()
                    .contains(&format!("&end={}&", end_of_week.name()))
            );
            assert_eq!(Settings::from_query(&s.to_query()), s);
        }
    }

    #[test]
    fn the_profile_survives_the_url_and_sets_the_defaults_but_not_custom_parameters() {
        let d = Settings::default();
        assert_eq!(d.profile, Profile::Paper);
        assert_eq!(d.building_params(None), BuildingParams::default());
        let s = Settings {
            profile: Profile::AuthorsCode,
            ..d
        };
        assert!(s.to_query().ends_with("&profile=authors-code"));
        assert_eq!(Settings::from_query(&s.to_query()), s);
        assert!(
            s.describe().ends_with(", profile authors-code)"),
            "{}",
            s.describe()
        );
        assert_eq!(s.differences_from(d), ["profile authors-code"]);
        let p = s.building_params(None);
        assert_eq!(
            (p.storage_loss_w, p.t_min_c, p.t_max_c),
            (225.0, 20.9, 23.6)
        );
        let custom = BuildingParams::for_cluster(Cluster::C50);
        assert_eq!(s.building_params(Some(&custom)), custom);
        let mut bad = d;
        let refused = bad.set("profile", "code").unwrap_err();
        assert_eq!(
            refused,
            Refused::NotOne {
                what: "a profile",
                choices: "paper or authors-code".into()
            }
        );
        assert_eq!(profile_label(Profile::AuthorsCode), "authors' code");
        assert!(profile_note(Profile::AuthorsCode).contains("225 W"));
    }

    #[test]
    fn the_end_of_week_reaches_the_building_parameters() {
        let d = Settings::default();
        assert_eq!(d.end_of_week, EndOfWeek::Free, "the paper's setting");
        assert!(
            d.to_query().ends_with("&end=free&profile=paper"),
            "{}",
            d.to_query()
        );
        assert!(
            d.describe().ends_with("end of week free)"),
            "{}",
            d.describe()
        );
        let s = Settings {
            end_of_week: EndOfWeek::AsStarted,
            cluster: Cluster::C80,
            ..d
        };
        let p = s.building_params(None);
        assert_eq!(p.end_of_week, EndOfWeek::AsStarted);
        assert_eq!(
            p.p_hp_max_w,
            BuildingParams::for_cluster(Cluster::C80).p_hp_max_w
        );
        // Custom parameters keep their values, with the chosen end of the week.
        let mut custom = BuildingParams::for_cluster(Cluster::C25);
        custom.p_hp_max_w = 12_345.0;
        let p = s.building_params(Some(&custom));
        assert_eq!(
            (p.p_hp_max_w, p.end_of_week),
            (12_345.0, EndOfWeek::AsStarted)
        );
        // A bad value falls back to the default, a good one is read.
        assert_eq!(
            Settings::from_query("end=paid").end_of_week,
            EndOfWeek::Free
        );
        assert_eq!(
            Settings::from_query("#page=week&end=valued").end_of_week,
            EndOfWeek::Valued
        );
        for e in EndOfWeek::ALL {
            assert!(end_of_week_label(e).starts_with(e.name()));
            assert!(!end_of_week_note(e).is_empty());
        }
    }

    #[test]
    fn week_ranges_are_compact() {
        assert_eq!(
            week_ranges(&[1, 2, 3, 12, 39, 40, 52]),
            "1–3, 12, 39–40, 52"
        );
        assert_eq!(week_ranges(&[]), "");
    }

    #[test]
    fn the_default_price_year_is_2021() {
        assert_eq!(Settings::default().price_year, PriceYear::Y2021);
        assert!(Settings::default().describe().contains("2021 prices"));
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

    #[test]
    fn a_link_names_every_value_it_does_not_use() {
        let (s, notes) = Settings::from_link("#page=week&cluster=33&week=99");
        assert_eq!(s, Settings::default());
        let said: Vec<String> = notes.iter().map(NotUsed::to_string).collect();
        assert_eq!(
            said,
            [
                "The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50.",
                "The link's week=99 is not a heating week (1–12, 39–52): showing week 2.",
            ]
        );
        // Every setting, an unknown key and a page that is none; the valid values are used.
        let (s, notes) = Settings::from_link(
            "#page=weeks&building=99&tariff=flat&prices=2016&weather=sunny&end=paid&colour=red\
             &week=40&pin=cluster:33",
        );
        assert_eq!(s.week, 40);
        let said: Vec<String> = notes.iter().map(NotUsed::to_string).collect();
        assert_eq!(
            said,
            [
                "The link's page=weeks is not a page (week, train, experiments, data or about): \
                 showing the week explorer.",
                "The link's building=99 is not a building (0–20): showing building 1.",
                "The link's tariff=flat is not a tariff (scaled, surcharges, week-scaled or \
                 month-scaled): showing tariff scaled.",
                "The link's prices=2016 is not a price year (2015, 2018, 2021, 2022, 2023 or \
                 2024): showing prices 2021.",
                "The link's weather=sunny is not a weather year (average or extreme-winter): \
                 showing weather average.",
                "The link's end=paid is not an end of the week (free, valued or as-started): \
                 showing end free.",
                "The link's colour=red is not a setting of the week explorer: it was left out.",
            ]
        );
        // What is shown instead is what the link's valid value of the same key gave.
        let (s, notes) = Settings::from_link("cluster=80&cluster=33");
        assert_eq!(s.cluster, Cluster::C80);
        assert!(notes[0].to_string().ends_with("showing cluster 80."));
        // The app's own links are used whole.
        for p in Page::ALL {
            assert_eq!(Settings::from_link(&format!("#page={}", p.key())).1, []);
        }
        let s = Settings {
            cluster: Cluster::C25,
            week: 41,
            ..Settings::default()
        };
        assert_eq!(
            Settings::from_link(&format!("#page=week&{}", s.to_query())),
            (s, vec![])
        );
    }
}
