//! An imported day-ahead price export on the Data page, as plain Rust: its chart, what the page
//! says of it, and which of its days price the week explorer's week.

use psc_core::import::PriceSeries;

use crate::pages::data::state::{single, stats};
use crate::session::runs::{ImportedPrices, ScenarioDays};
use crate::session::settings::{Settings, heating_weeks, week_ranges};
use crate::widgets::chart::{Panel, SLOT_DAYS};

/// The chart of an imported price export (ct/kWh per half-hour).
pub fn imported_price_panel(file: &str, series: &PriceSeries) -> Panel {
    single(
        "import-price-chart",
        format!("Imported day-ahead prices ({file})"),
        "ct/kWh",
        series.to_slots_ct_kwh(),
        SLOT_DAYS,
        "day from the start",
    )
}

/// What the page says of an imported price export: how many values from when to when, and which
/// days of it price the week explorer's week (or why none do).
pub fn describe_prices(prices: &ImportedPrices, settings: &Settings) -> String {
    let series = &prices.series;
    let (mean, lo, hi) = stats(&series.eur_per_mwh);
    let held: Vec<u32> = series
        .weeks()
        .iter()
        .map(|w| w.week)
        .filter(|w| heating_weeks().contains(w))
        .collect();
    let weeks = match held.len() {
        0 => "no whole heating week".to_string(),
        1 => format!("heating week {}", held[0]),
        _ => format!("heating weeks {}", week_ranges(&held)),
    };
    format!(
        "Loaded {}: {} values every {} min, {}, which hold {weeks}; mean {mean:.2} €/MWh, min \
         {lo:.2}, max {hi:.2}. {}",
        prices.file,
        series.len(),
        series.step_minutes,
        series.dates().unwrap_or_else(|| series.start.clone()),
        week_note(prices, settings)
    )
}

/// Which days of the file price the settings' week and date its charts, and where weather and
/// demand then come from; or why no days do.
pub fn week_note(prices: &ImportedPrices, settings: &Settings) -> String {
    match prices.week(settings.week) {
        Ok(w) => format!(
            "Week {} of the week explorer is priced with {}{}. Its charts are dated by these \
             days, with {}.",
            w.week,
            w.dates(),
            if w.look_ahead > 0 {
                format!(
                    " (and {} half-hours after it for PSC's window)",
                    w.look_ahead
                )
            } else {
                String::new()
            },
            ScenarioDays::of(settings).note()
        ),
        Err(e) => format!("{e}."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::AppError;
    use crate::pages::data::state::{ImportKind, Imported, import_text};

    #[test]
    fn a_price_that_rounds_to_zero_is_described_without_a_sign() {
        use crate::widgets::chart::{describe, fixed};
        assert_eq!(
            (fixed(-0.3, 0), fixed(-0.004, 2), fixed(-0.6, 0)),
            ("0".into(), "0.00".into(), "-1".into())
        );
        // -4 €/MWh is -0.4 ct/kWh: `from 0 to 56 ct/kWh`, not `from -0 to 56`.
        let series = PriceSeries {
            start: "2025-01-01T00:00+01:00".into(),
            step_minutes: 60,
            eur_per_mwh: vec![-4.0, 100.0, 560.0],
        };
        let text = describe(&imported_price_panel("p.csv", &series));
        assert!(text.contains("from 0 to 56 ct/kWh"), "{text}");
        assert!(!text.contains("-0"), "{text}");
    }

    fn entsoe(days: u32, first_day: u32) -> String {
        // ENTSO-E hourly rows from `first_day` January 2021 (CET), `days` days long.
        let mut text =
            String::from("\"MTU (CET/CEST)\",\"Day-ahead Price [EUR/MWh]\",\"Currency\"\n");
        for h in 0..days * 24 {
            let at = |h: u32| format!("{:02}.01.2021 {:02}:00", first_day + h / 24, h % 24);
            text.push_str(&format!(
                "\"{} - {}\",\"{}.5\",\"\"\n",
                at(h),
                at(h + 1),
                40 + h % 24
            ));
        }
        text
    }

    fn imported(text: String) -> ImportedPrices {
        match import_text(ImportKind::Prices, "da.csv", Some(text)) {
            Imported::Prices { file, series } => ImportedPrices {
                file,
                series: (*series).clone(),
            },
            other => panic!("expected prices, got {other:?}"),
        }
    }

    #[test]
    fn an_imported_price_export_prices_its_own_calendar_week_or_says_why_not() {
        // Week 2 of 2021 is Friday 8 – Thursday 14 January.
        let settings = Settings::default();
        let eight_days = imported(entsoe(8, 8));
        assert_eq!(eight_days.week_prices(&settings).unwrap().len(), 336 + 47);
        let text = describe_prices(&eight_days, &settings);
        assert!(
            text.contains("Fri 8 Jan – Fri 15 Jan 2021, which hold heating week 2;"),
            "{text}"
        );
        assert!(
            text.ends_with(
                "Week 2 of the week explorer is priced with Fri 8 Jan – Thu 14 Jan 2021 (and 47 \
                 half-hours after it for PSC's window). Its charts are dated by these days, with \
                 weather and demand of week 2 of the scenario (2021 calendar)."
            ),
            "{text}"
        );
        // The first days of the file are not week 2: it starts on 4 January.
        let early = imported(entsoe(7, 4));
        let err = early.week_prices(&settings).unwrap_err();
        assert_eq!(
            err,
            AppError::Import(
                "da.csv: week 2 is not in the imported prices (336 half-hours, Mon 4 Jan – Sun 10 \
                 Jan 2021); they hold no whole heating week"
                    .into()
            )
        );
        assert!(describe_prices(&early, &settings).ends_with(&format!("{err}.")));
        // Week 1 of 2021 is in a file from 1 January.
        let week1 = imported(entsoe(14, 1));
        assert!(week1.week_prices(&settings).is_ok());
        let s1 = Settings {
            week: 1,
            ..settings
        };
        assert_ne!(week1.week_prices(&s1), week1.week_prices(&settings));
    }
}
