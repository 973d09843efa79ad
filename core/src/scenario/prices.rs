//! Electricity prices of a scenario: SMARD day-ahead prices turned into a residential tariff.

use serde::{Deserialize, Serialize};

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

/// Hourly tariff in ct/kWh from hourly day-ahead prices in EUR/MWh (1 EUR/MWh = 0.1 ct/kWh).
/// `None` if scaling is asked for but the day-ahead mean is not positive.
pub(crate) fn tariff_ct_kwh(
    day_ahead_eur_mwh: &[f64],
    kind: TariffKind,
    mean_price_ct_kwh: f64,
    surcharges_ct_kwh: f64,
    vat: f64,
) -> Option<Vec<f64>> {
    let ct: Vec<f64> = day_ahead_eur_mwh.iter().map(|p| p / 10.0).collect();
    match kind {
        TariffKind::ScaledDayAhead => {
            let mean = ct.iter().sum::<f64>() / ct.len() as f64;
            if mean.is_nan() || mean <= 0.0 {
                return None;
            }
            let factor = mean_price_ct_kwh / mean;
            Some(ct.iter().map(|p| p * factor).collect())
        }
        TariffKind::DayAheadPlusSurcharges => Some(
            ct.iter()
                .map(|p| (p + surcharges_ct_kwh) * (1.0 + vat))
                .collect(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let s = tariff_ct_kwh(&da, TariffKind::ScaledDayAhead, 32.0, 0.0, 0.0).unwrap();
        assert_eq!(s, vec![16.0, 48.0, -32.0, 96.0]);
        let d = tariff_ct_kwh(&da, TariffKind::DayAheadPlusSurcharges, 0.0, 20.0, 0.2).unwrap();
        assert!((d[0] - 25.2).abs() < 1e-12);
        assert!(tariff_ct_kwh(&[-1.0], TariffKind::ScaledDayAhead, 32.0, 0.0, 0.0).is_none());
    }
}
