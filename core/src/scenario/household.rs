//! Household electricity (BDEW H25) and the internal heat gains of the occupants and appliances.

use super::assets::H25Table;
use super::calendar::{DayType, month_day, scenario_day_types};

/// Column of a day type in the H25 table (file order SA, FT, WT).
fn h25_column(t: DayType) -> usize {
    match t {
        DayType::Saturday => 0,
        DayType::SundayOrHoliday => 1,
        DayType::Workday => 2,
    }
}

/// Household electricity per 30-min slot in W for `annual_kwh` a year, from the H25 table of
/// each day's month and day type (Sundays and national holidays of `year` count as FT). H25's
/// values are kWh per quarter hour for 1 GWh/a and already carry the seasonal dynamisation, so they
/// are used as they are (the year's sum is within a fraction of a percent of `annual_kwh`).
/// Covers the 365 days of the scenario year ([`scenario_day_types`]: in a leap year 1 January –
/// 30 December with their real dates), 17,520 slots.
pub fn household_power_w(table: &H25Table, year: i32, annual_kwh: f64) -> Vec<f64> {
    let scale = annual_kwh / 1.0e6;
    let mut out = Vec::new();
    for (day, &t) in scenario_day_types(year).iter().enumerate() {
        let (month, _) = month_day(year, day as u32);
        let profile = &table.values[month as usize - 1][h25_column(t)];
        for slot in 0..48 {
            // Two quarter hours of kWh → mean power in W.
            let kwh = profile[2 * slot] + profile[2 * slot + 1];
            out.push(kwh * scale * 2.0 * 1000.0);
        }
    }
    out
}

/// Share of the residents at home per hour of the day (CET), on working days and on weekends and
/// holidays: everyone at night, about a third during working hours, most in the evening. A plain
/// schedule in the spirit of the occupancy the paper took from CREST.
pub const PRESENCE_WORKDAY: [f64; 24] = [
    1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.9, 0.6, 0.4, 0.3, 0.3, 0.3, 0.35, 0.3, 0.3, 0.35, 0.45, 0.6,
    0.8, 0.9, 0.9, 0.9, 1.0, 1.0,
];
pub const PRESENCE_WEEKEND: [f64; 24] = [
    1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.9, 0.8, 0.6, 0.6, 0.7, 0.6, 0.55, 0.55, 0.6, 0.7,
    0.85, 0.9, 0.9, 0.95, 1.0, 1.0,
];

/// Internal gains per slot in W: sensible heat of the residents present (`persons` ×
/// `gain_per_person_w` × presence share) plus `appliance_fraction` of the household electricity
/// (lighting and appliances end up as heat inside; the rest leaves with waste water and air).
pub fn internal_gains_w(
    year: i32,
    persons: f64,
    gain_per_person_w: f64,
    appliance_fraction: f64,
    household_w: &[f64],
) -> Vec<f64> {
    let types = scenario_day_types(year);
    household_w
        .iter()
        .enumerate()
        .map(|(slot, &p_el)| {
            let day = slot / 48;
            let hour = (slot % 48) / 2;
            let presence = match types.get(day) {
                Some(DayType::Workday) => PRESENCE_WORKDAY[hour],
                _ => PRESENCE_WEEKEND[hour],
            };
            persons * gain_per_person_w * presence + appliance_fraction * p_el
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::assets::{AssetFile, asset, parse_h25};

    #[test]
    fn h25_year_and_fixture_value() {
        let t = parse_h25(asset(AssetFile::H25).unwrap()).unwrap();
        let p = household_power_w(&t, 2018, 30_000.0);
        assert_eq!(p.len(), 17_520);
        let annual_kwh = p.iter().sum::<f64>() * 0.5 / 1000.0;
        assert!((annual_kwh / 30_000.0 - 1.0).abs() < 0.01, "{annual_kwh}");
        // Monday 8 January 2018 00:00–00:30, as in core/tests/data/milp/fixtures/c50_w02.csv.
        assert!((p[7 * 48] - 2342.5).abs() < 0.05, "{}", p[7 * 48]);
    }

    #[test]
    fn gains_follow_presence() {
        let g = internal_gains_w(2018, 24.0, 70.0, 0.0, &vec![0.0; 48 * 7]);
        // Monday 1 January is a holiday (weekend schedule); Tuesday 10:00 is a working day.
        assert_eq!(g[10 * 2], 24.0 * 70.0 * PRESENCE_WEEKEND[10]);
        assert_eq!(g[48 + 10 * 2], 24.0 * 70.0 * PRESENCE_WORKDAY[10]);
        assert_eq!(g[48 + 3 * 2], 24.0 * 70.0);
    }

    #[test]
    fn leap_year_2024_follows_the_real_dates() {
        let t = parse_h25(asset(AssetFile::H25).unwrap()).unwrap();
        let p = household_power_w(&t, 2024, 1.0e6);
        assert_eq!(p.len(), 17_520, "365 days: 1 January – 30 December");
        // Per slot: two quarter hours of kWh (for 1 GWh/a) → W.
        let slot_w = |month: usize, column: usize, slot: usize| {
            (t.values[month][column][2 * slot] + t.values[month][column][2 * slot + 1]) * 2000.0
        };
        // Thursday 29 February (day 59) is a February workday; Saturday 2 March (day 61) a March
        // Saturday, Sunday 3 March a Sunday, Monday 4 March (week 10) a March workday.
        for (day, month, column) in [(59, 1, 2), (61, 2, 0), (62, 2, 1), (63, 2, 2)] {
            for slot in [0, 17, 40] {
                assert_eq!(p[day * 48 + slot], slot_w(month, column, slot), "day {day}");
            }
        }
        // Good Friday 29 March 2024 (day 88) is a holiday.
        assert_eq!(p[88 * 48 + 20], slot_w(2, 1, 20));
        let g = internal_gains_w(2024, 24.0, 70.0, 0.0, &p);
        assert_eq!(g.len(), 17_520);
        assert_eq!(g[88 * 48 + 20], 24.0 * 70.0 * PRESENCE_WEEKEND[10]);
        assert_eq!(g[63 * 48 + 20], 24.0 * 70.0 * PRESENCE_WORKDAY[10]);
    }
}
