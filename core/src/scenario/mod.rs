//! Scenario data from real sources, embedded in the build so the app works offline.
//!
//! - Prices: SMARD day-ahead 2021 (the paper's year, default), 2015, 2018, 2022, 2023 or 2024
//!   ([`PriceYear`]), German bidding zone, as a residential tariff ([`TariffKind`]); hourly prices
//!   hold for both half-hours.
//! - Weather: DWD TRY 2015 region 3 (Hamburg), average or extreme-winter year, at 30 min.
//! - Space heating: a 5R1C model ([`FiveR1C`]) of a TABULA multi-family variant at the scenario's
//!   floor area, with solar gains through the windows and internal gains from an occupancy
//!   schedule, calibrated per cluster to 25, 50 or 80 kWh/(m²·a).
//! - Household electricity: BDEW H25 for the flats.
//! - Buildings: per cluster building 0 (training) and 1–20 (evaluation), which differ by a temporal
//!   shift of the demand series and a constant factor ([`BuildingVariant`]).
//!
//! Time: slot 0 starts on 1 January 00:00 CET of the price year; see [`calendar`] for DST, the
//! leap year 2024 (the scenario year is its first 365 days, 1 January – 30 December) and
//! `scenario/weather.rs` for the TRY hour convention. Week w (paper numbering) is slots (w−1)·336 .. w·336,
//! so week 1 starts on 1 January whatever its weekday (a Friday in 2021, a Monday in 2018 and
//! 2024, a Thursday in 2015).

pub(crate) mod assets;
pub mod calendar;
pub(crate) mod demand;
pub(crate) mod household;
pub(crate) mod prices;
pub(crate) mod weather;

pub use assets::{AssetError, AssetFile, AssetTexts, TabulaVariant, tabula_variants};
pub use calendar::CalendarDate;
pub use demand::FiveR1C;
pub use prices::{
    ImportedPricesError, MIN_PERIOD_MEAN_CT_KWH, ScalingPeriod, TariffError, TariffKind,
    imported_week_prices,
};

use crate::building::Cluster;
pub use crate::week::LOOK_AHEAD_SLOTS;
use crate::week::{SLOTS_PER_WEEK, Week, WeekError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The heating period of the paper: weeks 1–12 and 39–52.
pub const HEATING_WEEKS: [u32; 26] = [
    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52,
];
/// Evaluation buildings per cluster; building 0 is the training building.
pub const EVALUATION_BUILDINGS: usize = 20;
/// Slots of 30 min in the (non-leap) scenario year.
pub const SLOTS_PER_YEAR: usize = 2 * assets::HOURS_PER_YEAR;
/// The default TABULA variant: DE.N.MFH.09 (built 1995–2001) has 12 flats on 835 m², the closest
/// to the paper's 12 flats on 900 m², and its TABULA demand (81 kWh/(m²·a)) lies in the range of
/// the clusters, so the calibration factors stay near 1 (TRY average year: 0.52, 0.76 and 1.04
/// for 25, 50 and 80 kWh/(m²·a)).
pub const DEFAULT_TABULA_VARIANT: &str = "DE.N.MFH.09.Gen.ReEx.001.001";

/// Year of the day-ahead prices; also the calendar (weekdays, holidays) of the scenario. Serialised
/// as the year number (`2021`); 2021, the year of the paper's experiments, is the default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u32", into = "u32")]
pub enum PriceYear {
    /// 2015 (DE/AT/LU zone); SMARD has no German prices for 1–4 January, filled from a week later.
    Y2015,
    /// 2018: DE/AT/LU until 30 September, DE/LU afterwards.
    Y2018,
    /// 2021, the year of the paper's experiments (DE/LU).
    #[default]
    Y2021,
    /// 2022, the year of the energy-price crisis (DE/LU).
    Y2022,
    /// 2023 (DE/LU).
    Y2023,
    /// A leap year: the scenario uses its first 8,760 hours (1 January – 30 December), see
    /// [`calendar`].
    Y2024,
}

impl PriceYear {
    /// Every price year, in chronological order.
    pub const ALL: [PriceYear; 6] = [
        PriceYear::Y2015,
        PriceYear::Y2018,
        PriceYear::Y2021,
        PriceYear::Y2022,
        PriceYear::Y2023,
        PriceYear::Y2024,
    ];

    /// The years [`TryFrom<u32>`] and [`std::str::FromStr`] accept, for error messages.
    pub const EXPECTED: &'static str = "one of 2015, 2018, 2021, 2022, 2023, 2024";

    /// The calendar year, e.g. 2021.
    pub fn year(self) -> i32 {
        match self {
            PriceYear::Y2015 => 2015,
            PriceYear::Y2018 => 2018,
            PriceYear::Y2021 => 2021,
            PriceYear::Y2022 => 2022,
            PriceYear::Y2023 => 2023,
            PriceYear::Y2024 => 2024,
        }
    }

    fn asset_file(self) -> AssetFile {
        match self {
            PriceYear::Y2015 => AssetFile::Smard2015,
            PriceYear::Y2018 => AssetFile::Smard2018,
            PriceYear::Y2021 => AssetFile::Smard2021,
            PriceYear::Y2022 => AssetFile::Smard2022,
            PriceYear::Y2023 => AssetFile::Smard2023,
            PriceYear::Y2024 => AssetFile::Smard2024,
        }
    }

    /// The hourly day-ahead prices of the scenario year in EUR/MWh, `None` where the source has no
    /// value (2015: 1–4 January): 8,760 values (one per hour) from 1 January 00:00 CET.
    ///
    /// Leap-year rule: of 2024 (8,784 hours in its asset) the first 8,760 are used, 1 January
    /// 00:00 CET to 30 December 24:00 CET; 31 December is left out. Slot and date stay in step, so
    /// the weekdays and holidays of [`calendar::scenario_day_types`] are those of the dates the
    /// prices belong to (29 February included).
    pub fn day_ahead_eur_mwh(self) -> Result<Vec<Option<f64>>, AssetError> {
        let hours = if calendar::is_leap(self.year()) {
            assets::HOURS_PER_LEAP_YEAR
        } else {
            assets::HOURS_PER_YEAR
        };
        let mut prices = assets::parse_prices(assets::asset(self.asset_file())?, hours)?;
        prices.truncate(assets::HOURS_PER_YEAR);
        Ok(prices)
    }
}

impl TryFrom<u32> for PriceYear {
    type Error = ScenarioError;
    fn try_from(value: u32) -> Result<Self, Self::Error> {
        PriceYear::ALL
            .into_iter()
            .find(|y| y.year() as u32 == value)
            .ok_or(ScenarioError::BadConfig {
                name: "price_year",
                value: f64::from(value),
                expected: PriceYear::EXPECTED,
            })
    }
}

impl From<PriceYear> for u32 {
    fn from(value: PriceYear) -> Self {
        value.year() as u32
    }
}

impl std::fmt::Display for PriceYear {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.year())
    }
}

/// A text that is not one of the price years.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown price year {0:?}: expected {expected}", expected = PriceYear::EXPECTED)]
pub struct ParsePriceYearError(pub String);

impl std::str::FromStr for PriceYear {
    type Err = ParsePriceYearError;
    /// The year number, `"2021"` (surrounding spaces allowed).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        s.trim()
            .parse::<u32>()
            .ok()
            .and_then(|v| PriceYear::try_from(v).ok())
            .ok_or_else(|| ParsePriceYearError(s.to_owned()))
    }
}

/// Which DWD test reference year.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeatherYear {
    /// TRY "Jahr": the average year.
    Average,
    /// TRY "Wint": a year with an extreme winter.
    ExtremeWinter,
}

/// Every choice that makes a scenario. Serde-serialisable with defaults for missing fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ScenarioConfig {
    /// Year of the day-ahead prices and of the calendar (2021).
    pub price_year: PriceYear,
    /// How day-ahead prices become the residential price (scaled to a mean by default).
    pub tariff: TariffKind,
    /// Target annual mean of [`TariffKind::ScaledDayAhead`] in ct/kWh (of every week or month with
    /// [`TariffKind::WeekScaledDayAhead`] and [`TariffKind::MonthScaledDayAhead`]).
    pub mean_price_ct_kwh: f64,
    /// Fixed net surcharges of [`TariffKind::DayAheadPlusSurcharges`] in ct/kWh (grid fees,
    /// levies, electricity tax, margin). The default 22.44 ct/kWh with 19 % VAT was chosen on the
    /// 2018 prices, where it gives a mean of 32.0 ct/kWh, comparable with the scaled tariff
    /// (2015: 30.5 ct/kWh). On the default 2021 prices (day-ahead mean 96.85 €/MWh) it gives
    /// 38.2 ct/kWh, on 2022's 54.7, 2023's 38.0 and 2024's 36.0 ct/kWh: with this tariff the
    /// price level follows the market, only the scaled tariff has the same mean in every year.
    pub surcharges_ct_kwh: f64,
    /// Value-added tax as a fraction.
    pub vat: f64,
    /// The DWD test reference year (average by default).
    pub weather: WeatherYear,
    /// Seed of the evaluation buildings' shifts and factors.
    pub seed: u64,
    /// Heated floor area of the building in m² (900); the TABULA variant is scaled to it.
    pub floor_area_m2: f64,
    /// Flats in the building (12), for the household electricity and the residents.
    pub flats: u32,
    /// Annual household electricity per flat in kWh (2,500), spread over the year by BDEW H25.
    pub household_kwh_per_flat: f64,
    /// Residents per flat (2), for the internal gains.
    pub persons_per_flat: f64,
    /// Sensible heat of a resident at home, W.
    pub gain_per_person_w: f64,
    /// Share of the household electricity that becomes internal heat.
    pub appliance_gain_fraction: f64,
    /// Heating set point of the 5R1C air node, °C (constant, no night setback).
    pub heating_set_point_c: f64,
    /// TABULA code of the building variant (one of [`tabula_variants`]).
    pub tabula_variant: String,
    /// Evaluation buildings shift the demand series by up to this many slots either way.
    pub max_shift_slots: u32,
    /// Evaluation buildings' annual demand lies within ± this of the cluster value, kWh/(m²·a).
    pub building_spread_kwh_m2a: f64,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        Self {
            price_year: PriceYear::default(),
            tariff: TariffKind::ScaledDayAhead,
            mean_price_ct_kwh: 32.0,
            surcharges_ct_kwh: 22.44,
            vat: 0.19,
            weather: WeatherYear::Average,
            seed: 2021,
            floor_area_m2: 900.0,
            flats: 12,
            household_kwh_per_flat: 2500.0,
            persons_per_flat: 2.0,
            gain_per_person_w: 70.0,
            appliance_gain_fraction: 0.7,
            heating_set_point_c: 20.0,
            tabula_variant: DEFAULT_TABULA_VARIANT.to_owned(),
            max_shift_slots: 48,
            building_spread_kwh_m2a: 5.0,
        }
    }
}

impl ScenarioConfig {
    fn validate(&self) -> Result<(), ScenarioError> {
        let checks: [(&'static str, f64, bool, &'static str); 10] = [
            (
                "mean_price_ct_kwh",
                self.mean_price_ct_kwh,
                self.mean_price_ct_kwh > 0.0,
                "> 0 ct/kWh",
            ),
            (
                "surcharges_ct_kwh",
                self.surcharges_ct_kwh,
                true,
                "a finite number",
            ),
            ("vat", self.vat, (0.0..1.0).contains(&self.vat), "in [0, 1)"),
            (
                "floor_area_m2",
                self.floor_area_m2,
                self.floor_area_m2 > 0.0,
                "> 0 m²",
            ),
            (
                "household_kwh_per_flat",
                self.household_kwh_per_flat,
                self.household_kwh_per_flat >= 0.0,
                ">= 0 kWh/a",
            ),
            (
                "persons_per_flat",
                self.persons_per_flat,
                self.persons_per_flat >= 0.0,
                ">= 0",
            ),
            (
                "gain_per_person_w",
                self.gain_per_person_w,
                self.gain_per_person_w >= 0.0,
                ">= 0 W",
            ),
            (
                "appliance_gain_fraction",
                self.appliance_gain_fraction,
                (0.0..=1.0).contains(&self.appliance_gain_fraction),
                "in [0, 1]",
            ),
            (
                "heating_set_point_c",
                self.heating_set_point_c,
                (10.0..=30.0).contains(&self.heating_set_point_c),
                "in [10, 30] °C",
            ),
            (
                "building_spread_kwh_m2a",
                self.building_spread_kwh_m2a,
                (0.0..25.0).contains(&self.building_spread_kwh_m2a),
                "in [0, 25) kWh/(m²·a)",
            ),
        ];
        for (name, value, ok, expected) in checks {
            if !value.is_finite() || !ok {
                return Err(ScenarioError::BadConfig {
                    name,
                    value,
                    expected,
                });
            }
        }
        if self.max_shift_slots as usize > SLOTS_PER_WEEK {
            return Err(ScenarioError::BadConfig {
                name: "max_shift_slots",
                value: f64::from(self.max_shift_slots),
                expected: "at most 336 (one week)",
            });
        }
        Ok(())
    }
}

/// Why a scenario, a week or a building could not be made.
#[derive(Debug, Error, PartialEq)]
pub enum ScenarioError {
    /// The week is not a heating week ([`ScenarioSet::week`]) or not in 1–52
    /// ([`ScenarioSet::week_of_year`]).
    #[error("unknown week {0}: the heating weeks are 1–12 and 39–52")]
    UnknownWeek(u32),
    #[error(
        "building {0} is out of range: 0 is the training building, 1–20 the evaluation buildings"
    )]
    /// The building number is above 20 (0 is the training building, 1–20 the evaluation buildings).
    BuildingOutOfRange(usize),
    /// A [`ScenarioConfig`] field (or a price year) is not finite or out of range.
    #[error("scenario parameter `{name}` = {value} is out of range: expected {expected}")]
    BadConfig {
        /// The field's name, e.g. `vat`.
        name: &'static str,
        /// The rejected value, in the field's unit.
        value: f64,
        /// The admissible range in words.
        expected: &'static str,
    },
    #[error(
        "unknown TABULA variant {0:?} (expected a DE multi-family code such as {DEFAULT_TABULA_VARIANT})"
    )]
    /// The TABULA code is not one of the embedded multi-family variants ([`tabula_variants`]).
    UnknownTabulaVariant(String),
    /// An embedded data file could not be parsed.
    #[error(transparent)]
    Asset(#[from] AssetError),
    /// The prices cannot be made a tariff (no values, or a non-positive mean to scale).
    #[error("price data: {0}")]
    Prices(&'static str),
    /// A week or month of the price year is too cheap for a period-scaled tariff.
    #[error("price data: {0}")]
    Tariff(TariffError),
    /// No factor on the heat-transfer coefficients gives the cluster's annual demand (e.g. a set
    /// point so low that the building hardly needs heat).
    #[error("calibration to {target} kWh/(m²·a) failed: no heat-transfer factor reaches it")]
    Calibration {
        /// The cluster's annual demand, kWh/(m²·a).
        target: u32,
    },
    /// A week cut from the year series is not a valid [`Week`].
    #[error(transparent)]
    Week(#[from] WeekError),
}

/// How an evaluation building differs from the cluster's base demand series: shifted in time by
/// `shift_slots` (positive = later, cyclic over the year) and multiplied by `factor`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BuildingVariant {
    /// Shift of the demand series in slots of 30 min, −48 … +48 by default (positive = later).
    pub shift_slots: i32,
    /// Demand factor (v + δ) / v, v the cluster value and δ within ±5 kWh/(m²·a) by default.
    pub factor: f64,
}

/// Whole-year series at 30 min (17,520 slots from 1 January 00:00 CET) for the data view.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct YearSeries {
    /// The price year (slot 0 is its 1 January 00:00 CET).
    pub year: i32,
    /// Residential electricity price per slot, ct/kWh.
    pub price_ct_kwh: Vec<f64>,
    /// Outside temperature per slot, °C.
    pub t_out_c: Vec<f64>,
    /// Space-heating demand of the building per slot, W.
    pub q_heat_w: Vec<f64>,
    /// Household electricity per slot, W.
    pub p_el_w: Vec<f64>,
}

/// Per cluster: the calibrated base demand and the buildings made from it.
#[derive(Clone, Debug)]
struct ClusterData {
    h_factor: f64,
    q_base_w: Vec<f64>,
    buildings: Vec<BuildingVariant>,
}

/// Every building and week of the three clusters for one [`ScenarioConfig`]. Holds the year series;
/// weeks are cut from them on request.
#[derive(Clone, Debug)]
pub struct ScenarioSet {
    config: ScenarioConfig,
    model: FiveR1C,
    price_ct_kwh: Vec<f64>,
    t_out_c: Vec<f64>,
    p_el_w: Vec<f64>,
    clusters: [ClusterData; 3],
}

fn cluster_index(cluster: Cluster) -> usize {
    match cluster {
        Cluster::C25 => 0,
        Cluster::C50 => 1,
        Cluster::C80 => 2,
    }
}

impl ScenarioSet {
    /// Parses the embedded assets, builds the year series and calibrates the three clusters.
    pub fn new(config: &ScenarioConfig) -> Result<Self, ScenarioError> {
        config.validate()?;
        let year = config.price_year.year();

        let raw = config.price_year.day_ahead_eur_mwh()?;
        let day_ahead = prices::fill_missing(&raw).ok_or(ScenarioError::Prices("no values"))?;
        let hourly_price = prices::tariff_ct_kwh(
            &day_ahead,
            config.tariff,
            Some(year),
            config.mean_price_ct_kwh,
            config.surcharges_ct_kwh,
            config.vat,
        )
        .map_err(|e| match e {
            TariffError::NotScalable { .. } => {
                ScenarioError::Prices("the day-ahead mean is not positive, it cannot be scaled")
            }
            period => ScenarioError::Tariff(period),
        })?;
        let price_ct_kwh = weather::repeat_half_hourly(&hourly_price);

        let w = assets::parse_weather(assets::asset(match config.weather {
            WeatherYear::Average => AssetFile::TryAverage,
            WeatherYear::ExtremeWinter => AssetFile::TryExtremeWinter,
        })?)?;
        let t_out_c = weather::interpolate_half_hourly(&w.t_air_c);

        let table = assets::parse_h25(assets::asset(AssetFile::H25)?)?;
        let flats = f64::from(config.flats);
        let p_el_w =
            household::household_power_w(&table, year, flats * config.household_kwh_per_flat);

        let variants = tabula_variants()?;
        let variant = variants
            .iter()
            .find(|v| v.code == config.tabula_variant)
            .ok_or_else(|| ScenarioError::UnknownTabulaVariant(config.tabula_variant.clone()))?;
        let model = FiveR1C::from_tabula(variant, config.floor_area_m2, config.heating_set_point_c);

        let irradiance = weather::window_irradiance(&w.direct_w_m2, &w.diffuse_w_m2);
        let solar_hourly: Vec<f64> = (0..assets::HOURS_PER_YEAR)
            .map(|k| model.solar_gain_w(std::array::from_fn(|o| irradiance[o][k])))
            .collect();
        let solar_w = weather::repeat_half_hourly(&solar_hourly);
        let internal_w = household::internal_gains_w(
            year,
            flats * config.persons_per_flat,
            config.gain_per_person_w,
            config.appliance_gain_fraction,
            &p_el_w,
        );

        let mut clusters = Vec::with_capacity(3);
        for cluster in Cluster::ALL {
            let target = cluster.kwh_per_m2a();
            let (h_factor, q_base_w) =
                demand::calibrate(&model, f64::from(target), &t_out_c, &solar_w, &internal_w)
                    .ok_or(ScenarioError::Calibration { target })?;
            let buildings = Self::draw_buildings(config, cluster);
            clusters.push(ClusterData {
                h_factor,
                q_base_w,
                buildings,
            });
        }
        let clusters: [ClusterData; 3] = clusters
            .try_into()
            .map_err(|_| ScenarioError::Prices("internal: cluster count"))?;

        Ok(Self {
            config: config.clone(),
            model,
            price_ct_kwh,
            t_out_c,
            p_el_w,
            clusters,
        })
    }

    /// Building 0 is the base series; buildings 1–20 get a uniform shift in
    /// [−max_shift_slots, +max_shift_slots] and an annual demand uniform in cluster value ±
    /// spread, from ChaCha8 seeded with the config's seed on the cluster's own stream.
    fn draw_buildings(config: &ScenarioConfig, cluster: Cluster) -> Vec<BuildingVariant> {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        rng.set_stream(u64::from(cluster.kwh_per_m2a()));
        let target = f64::from(cluster.kwh_per_m2a());
        let max_shift = config.max_shift_slots as i32;
        let spread = config.building_spread_kwh_m2a;
        let mut out = vec![BuildingVariant {
            shift_slots: 0,
            factor: 1.0,
        }];
        for _ in 0..EVALUATION_BUILDINGS {
            let shift_slots = rng.random_range(-max_shift..=max_shift);
            let delta = if spread > 0.0 {
                rng.random_range(-spread..spread)
            } else {
                0.0
            };
            out.push(BuildingVariant {
                shift_slots,
                factor: (target + delta) / target,
            });
        }
        out
    }

    /// The configuration the set was built from.
    pub fn config(&self) -> &ScenarioConfig {
        &self.config
    }

    /// The 5R1C parameters before calibration (at the scenario's floor area).
    pub fn thermal_model(&self) -> &FiveR1C {
        &self.model
    }

    /// The factor on the heat-transfer coefficients (H_tr_w, H_tr_op, H_ve) of the TABULA variant
    /// that makes the cluster's annual demand.
    pub fn calibration_factor(&self, cluster: Cluster) -> f64 {
        self.clusters[cluster_index(cluster)].h_factor
    }

    /// How a building (0 = training, 1–20 = evaluation) differs from the cluster's base series.
    pub fn building_variant(
        &self,
        cluster: Cluster,
        building: usize,
    ) -> Result<BuildingVariant, ScenarioError> {
        self.clusters[cluster_index(cluster)]
            .buildings
            .get(building)
            .copied()
            .ok_or(ScenarioError::BuildingOutOfRange(building))
    }

    /// Demand of a building at slot `slot` of the year.
    fn q_at(&self, data: &ClusterData, variant: BuildingVariant, slot: usize) -> f64 {
        let n = data.q_base_w.len() as i64;
        let src = (slot as i64 - i64::from(variant.shift_slots)).rem_euclid(n) as usize;
        data.q_base_w[src] * variant.factor
    }

    /// A heating week (paper numbering) of a building of a cluster: 336 slots, prices followed by up to
    /// 47 look-ahead prices (the next 24 h after the week, cut at the end of the year).
    pub fn week(
        &self,
        cluster: Cluster,
        building: usize,
        week: u32,
    ) -> Result<Week, ScenarioError> {
        if !HEATING_WEEKS.contains(&week) {
            return Err(ScenarioError::UnknownWeek(week));
        }
        self.week_of_year(cluster, building, week)
    }

    /// Like [`Self::week`] but for any week 1–52 of the year (outside the heating period too).
    pub fn week_of_year(
        &self,
        cluster: Cluster,
        building: usize,
        week: u32,
    ) -> Result<Week, ScenarioError> {
        if !(1..=52).contains(&week) {
            return Err(ScenarioError::UnknownWeek(week));
        }
        let variant = self.building_variant(cluster, building)?;
        let data = &self.clusters[cluster_index(cluster)];
        let start = (week as usize - 1) * SLOTS_PER_WEEK;
        let end = start + SLOTS_PER_WEEK;
        let price_end = (end + LOOK_AHEAD_SLOTS).min(self.price_ct_kwh.len());
        let week = Week {
            price_ct_kwh: self.price_ct_kwh[start..price_end].to_vec(),
            t_out_c: self.t_out_c[start..end].to_vec(),
            q_heat_w: (start..end).map(|s| self.q_at(data, variant, s)).collect(),
            p_el_w: self.p_el_w[start..end].to_vec(),
        }
        .checked()?;
        Ok(week)
    }

    /// Whole-year series at 30 min for the Data page (prices, t_out, q_heat, p_el) of a building.
    pub fn year(&self, cluster: Cluster, building: usize) -> Result<YearSeries, ScenarioError> {
        let variant = self.building_variant(cluster, building)?;
        let data = &self.clusters[cluster_index(cluster)];
        Ok(YearSeries {
            year: self.config.price_year.year(),
            price_ct_kwh: self.price_ct_kwh.clone(),
            t_out_c: self.t_out_c.clone(),
            q_heat_w: (0..SLOTS_PER_YEAR)
                .map(|s| self.q_at(data, variant, s))
                .collect(),
            p_el_w: self.p_el_w.clone(),
        })
    }

    /// Annual space-heating demand of a building in kWh/(m²·a).
    pub fn annual_heat_kwh_per_m2(
        &self,
        cluster: Cluster,
        building: usize,
    ) -> Result<f64, ScenarioError> {
        let variant = self.building_variant(cluster, building)?;
        let data = &self.clusters[cluster_index(cluster)];
        // A cyclic shift keeps the sum, so the factor alone sets the building's annual demand.
        Ok(variant.factor
            * demand::annual_kwh_per_m2(
                &data.q_base_w,
                self.config.floor_area_m2,
                self.model.slot_seconds,
            ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_round_trips_through_json() {
        let c = ScenarioConfig::default();
        let json = serde_json::to_string(&c).unwrap();
        assert!(json.contains("\"price_year\":2021"), "{json}");
        let back: ScenarioConfig = serde_json::from_str(&json).unwrap();
        assert_eq!(back, c);
        let partial: ScenarioConfig =
            serde_json::from_str(r#"{"price_year": 2015, "weather": "extreme_winter"}"#).unwrap();
        assert_eq!(partial.price_year, PriceYear::Y2015);
        assert_eq!(partial.floor_area_m2, 900.0);
        assert!(serde_json::from_str::<ScenarioConfig>(r#"{"price_year": 2016}"#).is_err());
    }

    #[test]
    fn the_default_price_year_is_2021() {
        assert_eq!(ScenarioConfig::default().price_year, PriceYear::Y2021);
        assert_eq!(PriceYear::default(), PriceYear::Y2021);
        let partial: ScenarioConfig = serde_json::from_str(r#"{"seed": 3}"#).unwrap();
        assert_eq!(partial.price_year, PriceYear::Y2021);
    }

    #[test]
    fn every_price_year_round_trips() {
        let years: Vec<i32> = PriceYear::ALL.iter().map(|y| y.year()).collect();
        assert_eq!(years, [2015, 2018, 2021, 2022, 2023, 2024], "chronological");
        for y in PriceYear::ALL {
            let json = serde_json::to_string(&y).unwrap();
            assert_eq!(json, y.year().to_string());
            assert_eq!(serde_json::from_str::<PriceYear>(&json).unwrap(), y);
            assert_eq!(y.to_string(), json, "Display is the year");
            assert_eq!(y.to_string().parse::<PriceYear>().unwrap(), y);
            assert_eq!(PriceYear::try_from(u32::from(y)).unwrap(), y);
            let c = ScenarioConfig {
                price_year: y,
                ..Default::default()
            };
            let back: ScenarioConfig =
                serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
            assert_eq!(back, c);
        }
        assert_eq!(" 2024 ".parse::<PriceYear>(), Ok(PriceYear::Y2024));
        for bad in ["2016", "2025", "", "twenty", "2021.0"] {
            let err = bad.parse::<PriceYear>().unwrap_err();
            assert!(
                err.to_string()
                    .contains("2015, 2018, 2021, 2022, 2023, 2024"),
                "{err}"
            );
        }
        let err = PriceYear::try_from(2020).unwrap_err();
        assert!(
            err.to_string()
                .contains("expected one of 2015, 2018, 2021, 2022, 2023, 2024"),
            "{err}"
        );
    }

    /// Every year gives 8,760 hourly prices with a positive mean (the scaled tariff needs one).
    #[test]
    fn every_price_year_has_8760_hours_and_a_positive_mean() {
        let mut means = Vec::new();
        for y in PriceYear::ALL {
            let p = y.day_ahead_eur_mwh().unwrap();
            assert_eq!(p.len(), assets::HOURS_PER_YEAR, "{y}");
            let filled = prices::fill_missing(&p).unwrap();
            let mean = filled.iter().sum::<f64>() / filled.len() as f64;
            assert!(mean > 0.0, "{y}: mean {mean}");
            means.push(mean);
        }
        // 2021–2023 are whole years (the raw data's checks: 96.85, 235.45, 95.18 €/MWh).
        for (mean, expected) in means[2..5].iter().zip([96.85, 235.45, 95.18]) {
            assert!((mean - expected).abs() < 0.005, "{mean}");
        }
        // 2024 without 31 December: the first 8,760 of the file's 8,784 hours.
        let all_2024 = assets::parse_prices(
            assets::asset(AssetFile::Smard2024).unwrap(),
            assets::HOURS_PER_LEAP_YEAR,
        )
        .unwrap();
        let first: Vec<Option<f64>> = all_2024[..assets::HOURS_PER_YEAR].to_vec();
        assert_eq!(PriceYear::Y2024.day_ahead_eur_mwh().unwrap(), first);
        eprintln!(
            "day-ahead means (EUR/MWh) of {:?}: {means:.2?}",
            PriceYear::ALL
        );
    }

    /// Every week and month of every embedded year is dear enough to scale on its own.
    #[test]
    fn every_week_and_month_of_every_price_year_can_be_scaled() {
        for y in PriceYear::ALL {
            let da = prices::fill_missing(&y.day_ahead_eur_mwh().unwrap()).unwrap();
            for kind in [
                TariffKind::WeekScaledDayAhead,
                TariffKind::MonthScaledDayAhead,
            ] {
                let p = prices::tariff_ct_kwh(&da, kind, Some(y.year()), 32.0, 0.0, 0.0);
                let p = p.unwrap_or_else(|e| panic!("{y} {kind:?}: {e}"));
                let mean = p.iter().sum::<f64>() / p.len() as f64;
                assert!((mean - 32.0).abs() < 1.0, "{y} {kind:?}: {mean}");
            }
        }
    }

    #[test]
    fn bad_config_values_are_rejected() {
        for c in [
            ScenarioConfig {
                floor_area_m2: 0.0,
                ..Default::default()
            },
            ScenarioConfig {
                vat: f64::NAN,
                ..Default::default()
            },
            ScenarioConfig {
                max_shift_slots: 1000,
                ..Default::default()
            },
        ] {
            assert!(matches!(
                ScenarioSet::new(&c),
                Err(ScenarioError::BadConfig { .. })
            ));
        }
        let c = ScenarioConfig {
            tabula_variant: "DE.N.SFH.99".into(),
            ..Default::default()
        };
        assert!(matches!(
            ScenarioSet::new(&c),
            Err(ScenarioError::UnknownTabulaVariant(_))
        ));
    }
}
