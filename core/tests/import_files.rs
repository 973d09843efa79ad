#![cfg(not(target_arch = "wasm32"))]
//! Real files (copies in `tests/data`, provenance in its README): every MILP fixture and the SMARD
//! 2015/2018 exports must load.

use std::fs;
use std::path::PathBuf;

use psc_core::import::{
    ErrorKind, PriceOptions, WeekCsvOptions, parse_prices, parse_smard, parse_week_csv, week_to_csv,
};

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn read(path: &PathBuf) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

#[test]
fn every_milp_fixture_loads() {
    let dir = data("milp/fixtures");
    let mut names: Vec<String> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    names.sort();
    assert!(names.len() >= 18, "fixtures missing: {names:?}");
    for name in names {
        let text = read(&dir.join(&name));
        let expected = if name.contains("_w") { 336 } else { 48 };
        let opts = WeekCsvOptions {
            expected_slots: Some(expected),
        };
        let w = parse_week_csv(&text, &name, &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (w.slots, w.lookahead, w.start.as_deref()),
            (expected, 0, None)
        );
        // Compare with a plain split of the last line.
        let last: Vec<f64> = text
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        let k = expected - 1;
        assert_eq!(last[0], k as f64);
        assert_eq!(
            [
                w.week.price_ct_kwh[k],
                w.week.t_out_c[k],
                w.week.q_heat_w[k],
                w.week.p_el_w[k]
            ],
            [last[1], last[2], last[3], last[4]],
            "{name}"
        );
        // The wrong length is refused.
        let other = WeekCsvOptions {
            expected_slots: Some(expected + 1),
        };
        let e = parse_week_csv(&text, &name, &other).unwrap_err();
        assert!(matches!(e.kind, ErrorKind::WrongLength { .. }), "{e}");
        // Round trip through the project's format with a time column.
        let csv = week_to_csv(&w.week, Some("2018-01-08T00:00"));
        let back = parse_week_csv(&csv, "rt.csv", &opts).unwrap();
        assert_eq!(back.week, w.week);
    }
}

#[test]
fn smard_2018_loads_with_the_zone_split_and_both_clock_changes() {
    let path = data("smard/Day-ahead_prices_2018.csv");
    let s = parse_prices(
        &read(&path),
        "Day-ahead_prices_2018.csv",
        &PriceOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.start, "2018-01-01T00:00+01:00");
    assert_eq!(s.step_minutes, 60);
    // 365 days: the spring day has 23 hours, the autumn day 25.
    assert_eq!(s.len(), 8760);
    // Jan 1 00:00 from Germany/Austria/Luxembourg, Oct 1 00:00 from Germany/Luxembourg.
    assert_eq!(s.eur_per_mwh[0], -5.27);
    let oct1 = (31 + 28 + 31 + 30 + 31 + 30 + 31 + 31 + 30) * 24 - 1; // minus the spring hour
    assert_eq!(s.eur_per_mwh[oct1], 59.53);
    // The repeated autumn hour: 2:00 AM twice (41.62, then 41.59).
    let oct28_2am = oct1 + 27 * 24 + 2;
    assert_eq!(&s.eur_per_mwh[oct28_2am..oct28_2am + 2], &[41.62, 41.59]);
    let mean = s.eur_per_mwh.iter().sum::<f64>() / s.len() as f64;
    assert!((30.0..60.0).contains(&mean), "mean {mean}");
    assert_eq!(s.to_slots_ct_kwh().len(), 17_520);
}

#[test]
fn smard_2015_needs_trimming_of_its_empty_first_days() {
    let path = data("smard/Day-ahead_prices_2015_jan.csv");
    let text = read(&path);
    let e = parse_smard(&text, "Day-ahead_prices_2015.csv", &PriceOptions::default()).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::MissingValue { .. }), "{e}");
    assert_eq!(e.line, 2);
    assert!(e.to_string().contains("trim_missing_edges"), "{e}");
    let opts = PriceOptions {
        trim_missing_edges: true,
        ..Default::default()
    };
    let s =
        parse_smard(&text, "Day-ahead_prices_2015.csv", &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.start, "2015-01-05T00:00+01:00");
    // The copy keeps the first 599 hours of the year (the whole file: 8,760).
    assert_eq!(s.len(), 599 - 96);
}

/// Every scenario week of every price year, tariff and weather writes a week CSV that loads again
/// unchanged: the plausible ranges (prices, temperatures, demand) and the length limit accept all
/// real data, 2022's scarcity prices and negative prices included, no week asks for more heat
/// than its heat pump can deliver, and none is taken for demand in kW (the largest slot demand of
/// every week that heats at all, at least 4.5 % of the heat pump's output, and the household load,
/// at least 3 kW on average, stay well above the thresholds of `week_warnings`).
#[test]
fn every_scenario_week_passes_the_import_checks() {
    use psc_core::scenario::{
        EVALUATION_BUILDINGS, HEATING_WEEKS, PriceYear, ScenarioConfig, ScenarioSet, TariffKind,
        WeatherYear,
    };
    use psc_core::{BuildingParams, Cluster, import::week_warnings};
    let mut weeks = 0;
    let mut extremes = (f64::INFINITY, f64::NEG_INFINITY);
    // Prices do not depend on the weather: each weather year with one of the tariffs.
    let configs = PriceYear::ALL.into_iter().flat_map(|price_year| {
        [
            (TariffKind::ScaledDayAhead, WeatherYear::Average),
            (
                TariffKind::DayAheadPlusSurcharges,
                WeatherYear::ExtremeWinter,
            ),
        ]
        .map(|(tariff, weather)| ScenarioConfig {
            price_year,
            tariff,
            weather,
            ..ScenarioConfig::default()
        })
    });
    for config in configs {
        let set = ScenarioSet::new(&config).unwrap_or_else(|e| panic!("{e}"));
        for cluster in Cluster::ALL {
            let params = BuildingParams::for_cluster(cluster);
            for building in [0, 1, EVALUATION_BUILDINGS] {
                for &w in &HEATING_WEEKS {
                    let week = set.week(cluster, building, w).unwrap();
                    let csv = week_to_csv(&week, Some("2021-01-04T00:00"));
                    let name = format!(
                        "{:?} {:?} {:?} {cluster:?} building {building} week {w}",
                        config.price_year, config.tariff, config.weather
                    );
                    let back = parse_week_csv(&csv, &name, &WeekCsvOptions::week())
                        .unwrap_or_else(|e| panic!("{e}"));
                    assert_eq!(back.week, week, "{name}");
                    let warnings = week_warnings(&week, &params);
                    assert!(
                        warnings
                            .iter()
                            .all(|w| !w.contains("cannot be held") && !w.contains("kW instead")),
                        "{name}: {warnings:?}"
                    );
                    for &p in &week.price_ct_kwh {
                        extremes = (extremes.0.min(p), extremes.1.max(p));
                    }
                    weeks += 1;
                }
            }
        }
    }
    assert_eq!(weeks, 6 * 2 * 3 * 3 * 26);
    // The data really reach into negative and scarcity prices.
    assert!(extremes.0 < 0.0 && extremes.1 > 60.0, "{extremes:?}");
}
