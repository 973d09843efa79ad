//! Electricity prices of a scenario: SMARD day-ahead prices turned into a residential tariff.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use std::ops::Range;

use super::{LOOK_AHEAD_SLOTS, ScenarioConfig, ScenarioError, calendar};
use crate::import::PriceSeries;
use crate::week::SLOTS_PER_WEEK;

/// How the day-ahead price becomes the price the household pays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TariffKind {
    /// The paper's approach: day-ahead prices scaled multiplicatively to a residential mean
    /// (`mean_price_ct_kwh`). Keeps the relative spread, so negative prices stay negative.
    ScaledDayAhead,
    /// A dynamic tariff: day-ahead price plus fixed surcharges (grid fees, levies, taxes, margin:
    /// `surcharges_ct_kwh`, net), then VAT (`vat`). Much smaller relative spread than scaling.
    DayAheadPlusSurcharges,
    /// Like [`Self::ScaledDayAhead`], but each scenario week (week w: hours (w−1)·168 .. w·168,
    /// the 365th day joins week 52) is scaled on its own to `mean_price_ct_kwh`: the shape within
    /// the week stays, the market's level from week to week is taken out.
    WeekScaledDayAhead,
    /// Like [`Self::WeekScaledDayAhead`] per calendar month of the price year: the seasonal level
    /// of the market is taken out, the weeks within a month keep their relative level.
    MonthScaledDayAhead,
}

impl TariffKind {
    /// Every tariff, the paper's first.
    pub const ALL: [TariffKind; 4] = [
        TariffKind::ScaledDayAhead,
        TariffKind::DayAheadPlusSurcharges,
        TariffKind::WeekScaledDayAhead,
        TariffKind::MonthScaledDayAhead,
    ];

    /// The stretch of the year that a scaled tariff scales on its own, `None`: the whole series
    /// (or no scaling).
    fn scaling_period(self) -> Option<ScalingPeriod> {
        match self {
            TariffKind::ScaledDayAhead | TariffKind::DayAheadPlusSurcharges => None,
            TariffKind::WeekScaledDayAhead => Some(ScalingPeriod::Week),
            TariffKind::MonthScaledDayAhead => Some(ScalingPeriod::Month),
        }
    }
}

/// The stretch of the year a period-scaled tariff brings to the target mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalingPeriod {
    /// A scenario week (paper numbering 1–52).
    Week,
    /// A calendar month (1–12).
    Month,
}

impl std::fmt::Display for ScalingPeriod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ScalingPeriod::Week => "week",
            ScalingPeriod::Month => "month",
        })
    }
}

/// A week's or month's day-ahead mean below this (10 €/MWh) is not scaled: the factor to a
/// residential mean of ~30 ct/kWh would exceed 30 and blow every negative hour up with it.
pub const MIN_PERIOD_MEAN_CT_KWH: f64 = 1.0;

/// Why day-ahead prices cannot be made a scaled tariff.
#[derive(Clone, Copy, Debug, Error, PartialEq)]
pub enum TariffError {
    /// The series' mean (the one period of [`TariffKind::ScaledDayAhead`]) is not positive.
    #[error("the day-ahead mean is {mean_eur_mwh:.2} €/MWh, not positive: it cannot be scaled")]
    NotScalable {
        /// The series' mean, €/MWh.
        mean_eur_mwh: f64,
    },
    /// A week or month has a mean too low to scale ([`MIN_PERIOD_MEAN_CT_KWH`]).
    #[error(
        "the day-ahead mean of {period} {number} is {mean_eur_mwh:.2} €/MWh, below \
         {min:.0} €/MWh: it cannot be scaled to the residential mean",
        min = MIN_PERIOD_MEAN_CT_KWH * 10.0
    )]
    PeriodNotScalable {
        /// Week or month.
        period: ScalingPeriod,
        /// The week (1–52) or month (1–12).
        number: u32,
        /// Its day-ahead mean, €/MWh.
        mean_eur_mwh: f64,
    },
}

/// Fills the hours the source lacks with the same hour one week later (or earlier, when later is
/// missing too), which keeps the weekday and daily pattern. In 2015, SMARD has no German price for
/// 1–4 January (Thursday–Sunday): they get the prices of 8–11 January.
/// Returns `None` if a gap cannot be filled (a series without any value).
pub(crate) fn fill_missing(values: &[Option<f64>]) -> Option<Vec<f64>> {
    const WEEK_H: usize = 168;
    let n = values.len();
    (0..n)
        .map(|h| {
            values[h].or_else(|| {
                let later = (h..n).step_by(WEEK_H).find_map(|i| values[i]);
                later.or_else(|| (0..=h).rev().step_by(WEEK_H).find_map(|i| values[i]))
            })
        })
        .collect()
}

/// Hour ranges of the periods of a scenario year of `hours` hours that starts on 1 January of
/// `year`, numbered from 1: the 52 weeks (the hours after week 52 belong to it) or the 12 months.
fn period_ranges(period: ScalingPeriod, year: i32, hours: usize) -> Vec<(u32, Range<usize>)> {
    let mut starts: Vec<usize> = match period {
        ScalingPeriod::Week => (0..52).map(|w| w * 7 * 24).collect(),
        ScalingPeriod::Month => (1..=12)
            .map(|m| calendar::day_of_year(year, m, 1) as usize * 24)
            .collect(),
    };
    starts.retain(|&s| s < hours);
    let ends = starts.iter().skip(1).copied().chain([hours]);
    starts
        .iter()
        .zip(ends)
        .enumerate()
        .map(|(i, (&s, e))| (i as u32 + 1, s..e))
        .collect()
}

/// Multiplies each period's values by the factor that makes its mean `target`. A period whose mean
/// is not above `min_mean` (or not a number) is returned as `(number, mean)` instead: scaling it
/// would divide by (almost) zero. Values outside every range are left as they are.
fn scale_each_period_to_mean(
    values: &[f64],
    periods: &[(u32, Range<usize>)],
    target: f64,
    min_mean: f64,
) -> Result<Vec<f64>, (u32, f64)> {
    let mut out = values.to_vec();
    for (number, range) in periods {
        let part = &values[range.clone()];
        let mean = part.iter().sum::<f64>() / part.len() as f64;
        if mean.is_nan() || mean <= min_mean {
            return Err((*number, mean));
        }
        let factor = target / mean;
        for (o, v) in out[range.clone()].iter_mut().zip(part) {
            *o = v * factor;
        }
    }
    Ok(out)
}

/// Hourly tariff in ct/kWh from hourly day-ahead prices in EUR/MWh (1 EUR/MWh = 0.1 ct/kWh).
/// `calendar_year`: the year whose 1 January 00:00 CET the series starts on, for the weeks and
/// months of the period-scaled tariffs; `None` (an imported series) scales those over the whole
/// series, like [`TariffKind::ScaledDayAhead`].
pub(crate) fn tariff_ct_kwh(
    day_ahead_eur_mwh: &[f64],
    kind: TariffKind,
    calendar_year: Option<i32>,
    mean_price_ct_kwh: f64,
    surcharges_ct_kwh: f64,
    vat: f64,
) -> Result<Vec<f64>, TariffError> {
    let ct: Vec<f64> = day_ahead_eur_mwh.iter().map(|p| p / 10.0).collect();
    if kind == TariffKind::DayAheadPlusSurcharges {
        return Ok(ct
            .iter()
            .map(|p| (p + surcharges_ct_kwh) * (1.0 + vat))
            .collect());
    }
    match kind.scaling_period().zip(calendar_year) {
        Some((period, year)) => {
            let periods = period_ranges(period, year, ct.len());
            scale_each_period_to_mean(&ct, &periods, mean_price_ct_kwh, MIN_PERIOD_MEAN_CT_KWH)
                .map_err(|(number, mean)| TariffError::PeriodNotScalable {
                    period,
                    number,
                    mean_eur_mwh: mean * 10.0,
                })
        }
        None => scale_each_period_to_mean(&ct, &[(1, 0..ct.len())], mean_price_ct_kwh, 0.0)
            .map_err(|(_, mean)| TariffError::NotScalable {
                mean_eur_mwh: mean * 10.0,
            }),
    }
}

/// Why an imported price series cannot price a week.
#[derive(Debug, Error, PartialEq)]
pub enum ImportedPricesError {
    /// The import has fewer than 336 half-hours (one week) from the week's first slot on.
    #[error(
        "the imported prices cover {slots} half-hours ({days:.1} days); a week needs at least \
         {SLOTS_PER_WEEK} (7 days)"
    )]
    TooShort {
        /// Half-hours available from the first slot on.
        slots: usize,
        /// The same in days.
        days: f64,
    },
    /// The scaled tariff needs a positive mean of the imported day-ahead prices to scale.
    #[error(
        "the imported day-ahead mean is {mean_eur_mwh:.2} €/MWh, not positive: it cannot be scaled \
         to a residential mean (the tariff with surcharges works)"
    )]
    NotScalable {
        /// Mean of the imported day-ahead prices, €/MWh.
        mean_eur_mwh: f64,
    },
    /// A series the importers never make (edited or stale stored data): a step other than 30 or
    /// 60 min, or a value that is not a number.
    #[error("the imported prices are unusable: {0}")]
    Malformed(String),
    /// The scenario configuration (its tariff fields among others) is out of range.
    #[error(transparent)]
    Config(#[from] ScenarioError),
}

/// The household price of one week from an imported day-ahead series (SMARD / ENTSO-E, see
/// [`crate::import::parse_prices`]), by the same tariff as the embedded prices, with `config`'s
/// `tariff`, `mean_price_ct_kwh`, `surcharges_ct_kwh` and `vat`.
///
/// The week starts at slot `first_slot` of the series (0, or a calendar week's
/// [`crate::import::PriceWeek::first_slot`]): 336 slots of 30 min, followed by as many look-ahead
/// slots as the series has, at most [`LOOK_AHEAD_SLOTS`] (PSC's 24-h window); the rest of a longer
/// series is not used. [`TariffKind::ScaledDayAhead`] scales so that the mean over the
/// *whole imported series* is `mean_price_ct_kwh` (the embedded prices are scaled over their year):
/// a longer import gives a week's prices relative to its own level, not to a calendar year's.
/// The week- and month-scaled tariffs do the same: an import is its own period.
/// Errors: a malformed series, fewer than 336 slots, a non-positive mean to scale, or a config out
/// of range.
pub fn imported_week_prices(
    series: &PriceSeries,
    first_slot: usize,
    config: &ScenarioConfig,
) -> Result<Vec<f64>, ImportedPricesError> {
    config.validate()?;
    if !matches!(series.step_minutes, 30 | 60) {
        return Err(ImportedPricesError::Malformed(format!(
            "a step of {} min (30 or 60 expected)",
            series.step_minutes
        )));
    }
    if let Some(i) = series.eur_per_mwh.iter().position(|v| !v.is_finite()) {
        return Err(ImportedPricesError::Malformed(format!(
            "value {} is {}",
            i + 1,
            series.eur_per_mwh[i]
        )));
    }
    let slots = series.to_slots_eur_per_mwh();
    let available = slots.len().saturating_sub(first_slot);
    if available < SLOTS_PER_WEEK {
        return Err(ImportedPricesError::TooShort {
            slots: available,
            days: available as f64 / 48.0,
        });
    }
    // Every value repeats the same number of times, so the slot mean is the series' mean.
    let mut prices = tariff_ct_kwh(
        &slots,
        config.tariff,
        None,
        config.mean_price_ct_kwh,
        config.surcharges_ct_kwh,
        config.vat,
    )
    .map_err(|_| ImportedPricesError::NotScalable {
        mean_eur_mwh: slots.iter().sum::<f64>() / slots.len() as f64,
    })?;
    prices.drain(..first_slot);
    prices.truncate(SLOTS_PER_WEEK + LOOK_AHEAD_SLOTS);
    Ok(prices)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hourly(values: Vec<f64>) -> PriceSeries {
        PriceSeries {
            start: "2021-01-01T00:00+01:00".into(),
            step_minutes: 60,
            eur_per_mwh: values,
        }
    }

    #[test]
    fn imported_prices_get_the_configured_tariff() {
        // 8 days hourly, mean 50 €/MWh: 336 slots of the week and 47 of look-ahead are used.
        let values: Vec<f64> = (0..192)
            .map(|h| if h % 2 == 0 { 20.0 } else { 80.0 })
            .collect();
        let series = hourly(values);
        let scaled = ScenarioConfig {
            tariff: TariffKind::ScaledDayAhead,
            mean_price_ct_kwh: 30.0,
            ..ScenarioConfig::default()
        };
        let p = imported_week_prices(&series, 0, &scaled).unwrap();
        assert_eq!(p.len(), SLOTS_PER_WEEK + LOOK_AHEAD_SLOTS);
        // 20 €/MWh = 2 ct/kWh, scaled by 30 / 5: 12 ct/kWh for both half-hours, then 48.
        assert_eq!(&p[..4], &[12.0, 12.0, 48.0, 48.0]);
        let surcharges = ScenarioConfig {
            tariff: TariffKind::DayAheadPlusSurcharges,
            surcharges_ct_kwh: 10.0,
            vat: 0.5,
            ..ScenarioConfig::default()
        };
        let p = imported_week_prices(&series, 0, &surcharges).unwrap();
        assert!(
            (p[0] - 18.0).abs() < 1e-12 && (p[2] - 27.0).abs() < 1e-12,
            "{:?}",
            &p[..4]
        );
        // The scale comes from the whole series: a dear second week lowers the first one's prices.
        let two_weeks = hourly(
            (0..336)
                .map(|h| if h < 168 { 20.0 } else { 60.0 })
                .collect(),
        );
        let p = imported_week_prices(&two_weeks, 0, &ScenarioConfig::default()).unwrap();
        assert_eq!(p[0], 16.0, "2 ct/kWh × 32 / 4");
        assert_eq!(p[SLOTS_PER_WEEK], 48.0, "look-ahead from the second week");
        // From a later slot: the second week, scaled by the whole series' mean, without look-ahead.
        let p = imported_week_prices(&two_weeks, SLOTS_PER_WEEK, &ScenarioConfig::default());
        assert_eq!(p.unwrap(), vec![48.0; SLOTS_PER_WEEK]);
        assert!(matches!(
            imported_week_prices(&two_weeks, SLOTS_PER_WEEK + 1, &ScenarioConfig::default()),
            Err(ImportedPricesError::TooShort { slots: 335, .. })
        ));
        // Exactly a week: no look-ahead. Half-hourly values are taken as they are.
        let week = PriceSeries {
            step_minutes: 30,
            eur_per_mwh: vec![100.0; SLOTS_PER_WEEK],
            ..series.clone()
        };
        let p = imported_week_prices(&week, 0, &surcharges).unwrap();
        assert_eq!(p.len(), SLOTS_PER_WEEK);
        assert!((p[0] - 30.0).abs() < 1e-12);
    }

    #[test]
    fn imported_prices_shorter_than_a_week_or_unscalable_are_refused() {
        let short = hourly(vec![50.0; 167]);
        let err = imported_week_prices(&short, 0, &ScenarioConfig::default()).unwrap_err();
        assert_eq!(
            err,
            ImportedPricesError::TooShort {
                slots: 334,
                days: 334.0 / 48.0
            }
        );
        assert!(err.to_string().contains("334 half-hours"), "{err}");
        let negative = hourly(vec![-5.0; 168]);
        assert!(matches!(
            imported_week_prices(&negative, 0, &ScenarioConfig::default()),
            Err(ImportedPricesError::NotScalable { mean_eur_mwh }) if mean_eur_mwh == -5.0
        ));
        let bad = ScenarioConfig {
            vat: 2.0,
            ..ScenarioConfig::default()
        };
        assert!(matches!(
            imported_week_prices(&hourly(vec![50.0; 168]), 0, &bad),
            Err(ImportedPricesError::Config(_))
        ));
        // Series the importers never make, e.g. edited stored data.
        let mut quarter = hourly(vec![50.0; 168]);
        quarter.step_minutes = 15;
        let err = imported_week_prices(&quarter, 0, &ScenarioConfig::default()).unwrap_err();
        assert!(err.to_string().contains("a step of 15 min"), "{err}");
        let mut nan = hourly(vec![50.0; 168]);
        nan.eur_per_mwh[9] = f64::NAN;
        let err = imported_week_prices(&nan, 0, &ScenarioConfig::default()).unwrap_err();
        assert_eq!(
            err,
            ImportedPricesError::Malformed("value 10 is NaN".into())
        );
    }

    #[test]
    fn gaps_take_the_same_hour_a_week_later() {
        let mut v: Vec<Option<f64>> = (0..400).map(|h| Some(h as f64)).collect();
        v[3] = None;
        v[171] = None; // a week later is missing too: two weeks later
        v[399] = None; // no later week: a week earlier
        let f = fill_missing(&v).unwrap();
        assert_eq!(f[3], 339.0);
        assert_eq!(f[171], 339.0);
        assert_eq!(f[399], 231.0);
        assert!(fill_missing(&[None, None]).is_none());
    }

    #[test]
    fn tariffs() {
        let da = [10.0, 30.0, -20.0, 60.0]; // mean 20 EUR/MWh = 2 ct/kWh
        let s = tariff_ct_kwh(&da, TariffKind::ScaledDayAhead, None, 32.0, 0.0, 0.0).unwrap();
        assert_eq!(s, vec![16.0, 48.0, -32.0, 96.0]);
        let d = tariff_ct_kwh(
            &da,
            TariffKind::DayAheadPlusSurcharges,
            None,
            0.0,
            20.0,
            0.2,
        )
        .unwrap();
        assert!((d[0] - 25.2).abs() < 1e-12);
        assert_eq!(
            tariff_ct_kwh(&[-1.0], TariffKind::ScaledDayAhead, None, 32.0, 0.0, 0.0),
            Err(TariffError::NotScalable { mean_eur_mwh: -1.0 })
        );
        // Without a calendar (an import) the period-scaled tariffs scale the whole series.
        for kind in [
            TariffKind::WeekScaledDayAhead,
            TariffKind::MonthScaledDayAhead,
        ] {
            assert_eq!(
                tariff_ct_kwh(&da, kind, None, 32.0, 0.0, 0.0),
                Ok(s.clone())
            );
        }
    }

    #[test]
    fn each_period_is_scaled_to_the_target_mean_on_its_own() {
        // Two periods: mean 2 (→ factor 5) and mean 10 (→ factor 1); the last value is in none.
        let values = [1.0, 3.0, -2.0, 22.0, 7.0];
        let periods = [(1, 0..2), (2, 2..4)];
        let scaled = scale_each_period_to_mean(&values, &periods, 10.0, 0.5).unwrap();
        assert_eq!(scaled, vec![5.0, 15.0, -2.0, 22.0, 7.0]);
        // A period's mean at or below the minimum (or NaN) is refused with its number and mean.
        let low = [1.0, 3.0, 0.2, 0.6];
        assert_eq!(
            scale_each_period_to_mean(&low, &periods, 10.0, 0.5),
            Err((2, 0.4))
        );
        let nan = [1.0, 3.0, f64::NAN, 1.0];
        let err = scale_each_period_to_mean(&nan, &periods, 10.0, 0.5).unwrap_err();
        assert!(err.0 == 2 && err.1.is_nan());
    }

    #[test]
    fn weeks_and_months_of_the_scenario_year() {
        let weeks = period_ranges(ScalingPeriod::Week, 2021, 8760);
        assert_eq!(weeks.len(), 52);
        assert_eq!(weeks[0], (1, 0..168));
        assert_eq!(
            weeks[51],
            (52, 51 * 168..8760),
            "the 365th day joins week 52"
        );
        let months = period_ranges(ScalingPeriod::Month, 2021, 8760);
        assert_eq!(months.len(), 12);
        assert_eq!(months[0], (1, 0..31 * 24));
        assert_eq!(months[1], (2, 31 * 24..59 * 24));
        assert_eq!(months[11], (12, 334 * 24..8760));
        // 2024: 29 February is in; December ends on the 30th with the scenario year.
        let leap = period_ranges(ScalingPeriod::Month, 2024, 8760);
        assert_eq!(leap[1], (2, 31 * 24..60 * 24));
        assert_eq!(leap[11], (12, 335 * 24..8760));
    }

    /// A week's or month's mean at the target, on hand-made prices with a calendar.
    #[test]
    fn period_scaled_tariffs_on_a_hand_made_year() {
        // Week w costs 10·w €/MWh flat, except for one dear and one negative hour per day.
        let da: Vec<f64> = (0..8760)
            .map(|h| {
                let w = (h / 168).min(51) as f64 + 1.0;
                match h % 24 {
                    18 => 30.0 * w,
                    3 => -5.0,
                    _ => 10.0 * w,
                }
            })
            .collect();
        for (kind, period) in [
            (TariffKind::WeekScaledDayAhead, ScalingPeriod::Week),
            (TariffKind::MonthScaledDayAhead, ScalingPeriod::Month),
        ] {
            let p = tariff_ct_kwh(&da, kind, Some(2021), 32.0, 0.0, 0.0).unwrap();
            for (number, range) in period_ranges(period, 2021, 8760) {
                let mean = p[range.clone()].iter().sum::<f64>() / range.len() as f64;
                assert!((mean - 32.0).abs() < 1e-9, "{period} {number}: {mean}");
                // One factor per period: the ratios within it stay.
                let factor = p[range.start] / (da[range.start] / 10.0);
                for h in range {
                    assert!((p[h] - factor * da[h] / 10.0).abs() < 1e-9);
                }
            }
        }
        // A week at zero is refused, naming the week and its mean.
        let mut flat_week = da.clone();
        flat_week[168 * 4..168 * 5].fill(0.0);
        let err = tariff_ct_kwh(
            &flat_week,
            TariffKind::WeekScaledDayAhead,
            Some(2021),
            32.0,
            0.0,
            0.0,
        )
        .unwrap_err();
        assert_eq!(
            err,
            TariffError::PeriodNotScalable {
                period: ScalingPeriod::Week,
                number: 5,
                mean_eur_mwh: 0.0
            }
        );
        assert!(
            err.to_string()
                .contains("week 5 is 0.00 €/MWh, below 10 €/MWh"),
            "{err}"
        );
    }
}
