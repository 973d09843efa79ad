//! The real-data scenarios: shape, calibration, prices, determinism, errors, the demand model's
//! response, and agreement with the independent fixtures in `tests/data/milp/fixtures`.
#![cfg(not(target_arch = "wasm32"))]

use psc_core::building::{BuildingParams, Cluster};
use psc_core::scenario::{
    EVALUATION_BUILDINGS, HEATING_WEEKS, PriceYear, SLOTS_PER_YEAR, ScenarioConfig, ScenarioError,
    ScenarioSet, TariffKind, WeatherYear,
};
use psc_core::week::SLOTS_PER_WEEK;
use std::path::PathBuf;
use std::sync::OnceLock;

fn default_set() -> &'static ScenarioSet {
    static SET: OnceLock<ScenarioSet> = OnceLock::new();
    SET.get_or_init(|| ScenarioSet::new(&ScenarioConfig::default()).expect("default scenario"))
}

/// The default scenario on the 2018 prices, from which `tests/data/milp/fixtures` was made.
fn set_2018() -> &'static ScenarioSet {
    static SET: OnceLock<ScenarioSet> = OnceLock::new();
    SET.get_or_init(|| {
        ScenarioSet::new(&ScenarioConfig {
            price_year: PriceYear::Y2018,
            ..Default::default()
        })
        .expect("2018 scenario")
    })
}

#[test]
fn every_heating_week_of_every_building_is_complete_and_finite() {
    let set = default_set();
    for cluster in Cluster::ALL {
        for building in 0..=EVALUATION_BUILDINGS {
            for &w in &HEATING_WEEKS {
                let week = set.week(cluster, building, w).unwrap();
                assert_eq!(week.slots(), SLOTS_PER_WEEK);
                assert_eq!(week.t_out_c.len(), SLOTS_PER_WEEK);
                assert_eq!(week.q_heat_w.len(), SLOTS_PER_WEEK);
                assert_eq!(week.p_el_w.len(), SLOTS_PER_WEEK);
                // 47 look-ahead prices everywhere: week 52 ends on 30 December.
                assert_eq!(week.price_ct_kwh.len(), SLOTS_PER_WEEK + 47);
                for series in [
                    &week.price_ct_kwh,
                    &week.t_out_c,
                    &week.q_heat_w,
                    &week.p_el_w,
                ] {
                    assert!(series.iter().all(|v| v.is_finite()));
                }
                assert!(week.q_heat_w.iter().all(|&q| q >= 0.0));
                assert!(week.p_el_w.iter().all(|&p| p > 0.0));
            }
        }
    }
}

#[test]
fn annual_demand_matches_the_clusters() {
    let set = default_set();
    for cluster in Cluster::ALL {
        let target = f64::from(cluster.kwh_per_m2a());
        let base = set.annual_heat_kwh_per_m2(cluster, 0).unwrap();
        assert!((base - target).abs() < 1e-4, "{cluster}: {base}");
        // Recomputed from the year series, not from the factor.
        let year = set.year(cluster, 0).unwrap();
        let from_series = year.q_heat_w.iter().sum::<f64>() * 0.5 / 1000.0 / 900.0;
        assert!(
            (from_series - target).abs() < 1e-4,
            "{cluster}: {from_series}"
        );
        let mut values = Vec::new();
        for b in 1..=EVALUATION_BUILDINGS {
            let a = set.annual_heat_kwh_per_m2(cluster, b).unwrap();
            let year = set.year(cluster, b).unwrap();
            let s = year.q_heat_w.iter().sum::<f64>() * 0.5 / 1000.0 / 900.0;
            assert!((a - s).abs() < 1e-6);
            assert!(
                (a - target).abs() <= 5.0 + 1e-6,
                "{cluster} building {b}: {a}"
            );
            values.push(a);
        }
        // The buildings really differ.
        let spread = values.iter().cloned().fold(f64::MIN, f64::max)
            - values.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread > 2.0, "{cluster}: spread {spread}");
        eprintln!(
            "cluster {cluster}: calibration factor {:.4}, buildings {:.1}..{:.1}",
            set.calibration_factor(cluster),
            target - 5.0,
            target + 5.0
        );
    }
    // More demand needs leakier envelopes.
    assert!(set.calibration_factor(Cluster::C25) < set.calibration_factor(Cluster::C50));
    assert!(set.calibration_factor(Cluster::C50) < set.calibration_factor(Cluster::C80));
}

#[test]
fn scaled_price_mean_is_the_parameter() {
    let set = default_set();
    let y = set.year(Cluster::C50, 0).unwrap();
    assert_eq!(y.price_ct_kwh.len(), SLOTS_PER_YEAR);
    let mean = y.price_ct_kwh.iter().sum::<f64>() / SLOTS_PER_YEAR as f64;
    assert!((mean - 32.0).abs() < 1e-9, "{mean}");
    // Hourly prices hold for both half-hours.
    assert!(y.price_ct_kwh.chunks(2).all(|c| c[0] == c[1]));

    // Every price year, 2024 (leap year, first 8,760 hours) included, scales to its parameter.
    for (year, mean_target) in PriceYear::ALL
        .into_iter()
        .zip([28.0, 40.0, 30.0, 35.0, 25.0, 33.0])
    {
        let c = ScenarioConfig {
            price_year: year,
            mean_price_ct_kwh: mean_target,
            ..Default::default()
        };
        let y = ScenarioSet::new(&c).unwrap().year(Cluster::C25, 0).unwrap();
        assert_eq!(y.year, year.year());
        assert_eq!(y.price_ct_kwh.len(), SLOTS_PER_YEAR, "{year}");
        assert!(y.price_ct_kwh.iter().all(|p| p.is_finite()), "{year}");
        let mean = y.price_ct_kwh.iter().sum::<f64>() / SLOTS_PER_YEAR as f64;
        assert!((mean - mean_target).abs() < 1e-9, "{year:?}: {mean}");
    }
}

#[test]
fn the_default_is_2021_and_2024_keeps_its_dates() {
    assert_eq!(default_set().config().price_year, PriceYear::Y2021);
    assert_eq!(default_set().year(Cluster::C50, 0).unwrap().year, 2021);
    // 2024: week 10 is Monday 4 – Sunday 10 March (after 29 February). The household electricity
    // of its Monday equals that of Monday 11 March (same month, same day type), its Saturday
    // differs from its Friday.
    let set = ScenarioSet::new(&ScenarioConfig {
        price_year: PriceYear::Y2024,
        ..Default::default()
    })
    .unwrap();
    let w10 = set.week(Cluster::C50, 0, 10).unwrap();
    let w11 = set.week(Cluster::C50, 0, 11).unwrap();
    let day = |w: &psc_core::Week, d: usize| w.p_el_w[d * 48..(d + 1) * 48].to_vec();
    assert_eq!(day(&w10, 0), day(&w11, 0), "Mondays of March");
    assert_ne!(day(&w10, 4), day(&w10, 5), "Friday and Saturday");
    assert_eq!(day(&w10, 6), day(&w11, 6), "Sundays of March");
    // Week 52 (23–29 December) still has a day of look-ahead: 30 December.
    assert_eq!(
        set.week(Cluster::C50, 0, 52).unwrap().price_ct_kwh.len(),
        SLOTS_PER_WEEK + 47
    );
}

#[test]
fn surcharge_tariff_has_a_comparable_mean_and_a_smaller_spread() {
    // The default surcharges were chosen on the 2018 prices (32.0 ct/kWh like the scaled tariff).
    let c = ScenarioConfig {
        tariff: TariffKind::DayAheadPlusSurcharges,
        price_year: PriceYear::Y2018,
        ..Default::default()
    };
    let set = ScenarioSet::new(&c).unwrap();
    let p = set.year(Cluster::C50, 0).unwrap().price_ct_kwh;
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    assert!((mean - 32.0).abs() < 0.1, "{mean}");
    let scaled = set_2018().year(Cluster::C50, 0).unwrap().price_ct_kwh;
    let sd = |v: &[f64], m: f64| {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    assert!(sd(&p, mean) < 0.5 * sd(&scaled, 32.0));
    // 2015 has its missing first four days filled: no NaN, and the mean is near 30 ct/kWh.
    let c15 = ScenarioConfig {
        price_year: PriceYear::Y2015,
        ..c.clone()
    };
    let p15 = ScenarioSet::new(&c15)
        .unwrap()
        .year(Cluster::C50, 0)
        .unwrap()
        .price_ct_kwh;
    assert!(p15.iter().all(|v| v.is_finite()));
    let m15 = p15.iter().sum::<f64>() / p15.len() as f64;
    assert!((m15 - 30.5).abs() < 0.5, "{m15}");
    // On the default 2021 prices (mean 96.85 €/MWh) the same surcharges give 38.2 ct/kWh.
    let c21 = ScenarioConfig {
        price_year: PriceYear::Y2021,
        ..c
    };
    let p21 = ScenarioSet::new(&c21)
        .unwrap()
        .year(Cluster::C50, 0)
        .unwrap()
        .price_ct_kwh;
    let m21 = p21.iter().sum::<f64>() / p21.len() as f64;
    assert!((m21 - 38.23).abs() < 0.01, "{m21}");
}

fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/milp/fixtures")
}

/// Columns `slot, price_ct_kwh, t_out_c, q_heat_w, p_el_w` of a fixture week.
fn read_fixture(name: &str) -> Option<Vec<[f64; 4]>> {
    let text = std::fs::read_to_string(fixture_dir().join(name)).ok()?;
    let mut rows = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("number"))
            .collect();
        rows.push([f[1], f[2], f[3], f[4]]);
    }
    Some(rows)
}

#[test]
fn weeks_agree_with_the_milp_fixtures() {
    if !fixture_dir().is_dir() {
        eprintln!("skipped: no fixtures at {}", fixture_dir().display());
        return;
    }
    // The fixtures were made from the 2018 prices and calendar.
    let set = set_2018();
    let mut checked = 0;
    for cluster in ["25", "50", "80"] {
        for w in [2u32, 6, 10, 42, 48] {
            let rows = read_fixture(&format!("c{cluster}_w{w:02}.csv")).expect("fixture readable");
            assert_eq!(rows.len(), SLOTS_PER_WEEK);
            let c = Cluster::from_kwh_per_m2a(cluster.parse().unwrap()).unwrap();
            let week = set.week(c, 0, w).unwrap();
            for (s, row) in rows.iter().enumerate() {
                // The fixtures round to 4, 3 and 1 decimals.
                assert!(
                    (week.price_ct_kwh[s] - row[0]).abs() < 6e-5,
                    "w{w} slot {s} price"
                );
                assert!(
                    (week.t_out_c[s] - row[1]).abs() < 6e-4,
                    "w{w} slot {s} t_out"
                );
                assert!((week.p_el_w[s] - row[3]).abs() < 0.06, "w{w} slot {s} p_el");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 15);
}

#[test]
fn buildings_are_deterministic_from_the_seed() {
    let a = default_set();
    let b = ScenarioSet::new(&ScenarioConfig::default()).unwrap();
    let other = ScenarioSet::new(&ScenarioConfig {
        seed: 7,
        ..Default::default()
    })
    .unwrap();
    for cluster in Cluster::ALL {
        assert_eq!(
            a.week(cluster, 3, 2).unwrap(),
            b.week(cluster, 3, 2).unwrap()
        );
        // Building 0 is the unshifted base: independent of the seed.
        assert_eq!(
            a.week(cluster, 0, 2).unwrap(),
            other.week(cluster, 0, 2).unwrap()
        );
        let differs = (1..=EVALUATION_BUILDINGS)
            .filter(|&i| {
                a.building_variant(cluster, i).unwrap()
                    != other.building_variant(cluster, i).unwrap()
            })
            .count();
        assert!(differs >= 18, "{cluster}: only {differs} buildings differ");
        assert_ne!(
            a.week(cluster, 5, 3).unwrap().q_heat_w,
            other.week(cluster, 5, 3).unwrap().q_heat_w
        );
        // Shifts within the documented range.
        for i in 0..=EVALUATION_BUILDINGS {
            let v = a.building_variant(cluster, i).unwrap();
            assert!(v.shift_slots.abs() <= 48);
        }
    }
    // The clusters draw from separate streams.
    assert_ne!(
        a.building_variant(Cluster::C25, 1).unwrap(),
        a.building_variant(Cluster::C50, 1).unwrap()
    );
}

#[test]
fn bad_week_and_building_numbers_are_errors() {
    let set = default_set();
    for w in [0, 13, 38, 53, 100] {
        assert_eq!(
            set.week(Cluster::C50, 0, w),
            Err(ScenarioError::UnknownWeek(w))
        );
    }
    assert!(set.week_of_year(Cluster::C50, 0, 20).is_ok());
    assert_eq!(
        set.week_of_year(Cluster::C50, 0, 53),
        Err(ScenarioError::UnknownWeek(53))
    );
    assert_eq!(
        set.week(Cluster::C50, 21, 1),
        Err(ScenarioError::BuildingOutOfRange(21))
    );
    assert!(set.year(Cluster::C80, 99).is_err());
    assert!(set.annual_heat_kwh_per_m2(Cluster::C25, 21).is_err());
}

#[test]
fn demand_responds_to_the_weather() {
    let set = default_set();
    let y = set.year(Cluster::C50, 0).unwrap();
    // Daily means: colder days need more heat (strong negative correlation).
    let days: Vec<(f64, f64)> = (0..365)
        .map(|d| {
            let r = d * 48..(d + 1) * 48;
            (
                y.t_out_c[r.clone()].iter().sum::<f64>() / 48.0,
                y.q_heat_w[r].iter().sum::<f64>() / 48.0,
            )
        })
        .collect();
    let n = days.len() as f64;
    let (mt, mq) = (
        days.iter().map(|d| d.0).sum::<f64>() / n,
        days.iter().map(|d| d.1).sum::<f64>() / n,
    );
    let cov: f64 = days.iter().map(|d| (d.0 - mt) * (d.1 - mq)).sum();
    let vt: f64 = days.iter().map(|d| (d.0 - mt).powi(2)).sum();
    let vq: f64 = days.iter().map(|d| (d.1 - mq).powi(2)).sum();
    let corr = cov / (vt * vq).sqrt();
    assert!(corr < -0.9, "correlation {corr}");
    // Summer (June–August): zero or small.
    let summer = &y.q_heat_w[151 * 48..243 * 48];
    let summer_kwh = summer.iter().sum::<f64>() * 0.5 / 1000.0;
    let total_kwh = y.q_heat_w.iter().sum::<f64>() * 0.5 / 1000.0;
    assert!(
        summer_kwh < 0.02 * total_kwh,
        "summer {summer_kwh} of {total_kwh}"
    );
    // Heating weeks hold most of the year's demand.
    let heating_kwh: f64 = HEATING_WEEKS
        .iter()
        .map(|&w| {
            let s = (w as usize - 1) * SLOTS_PER_WEEK;
            y.q_heat_w[s..s + SLOTS_PER_WEEK].iter().sum::<f64>() * 0.5 / 1000.0
        })
        .sum();
    assert!(
        heating_kwh > 0.85 * total_kwh,
        "{heating_kwh} of {total_kwh}"
    );
    // The extreme-winter year is calibrated to the same annual value, so it differs in its cold
    // spells: colder minimum and a higher peak demand.
    let cold = ScenarioSet::new(&ScenarioConfig {
        weather: WeatherYear::ExtremeWinter,
        ..Default::default()
    })
    .unwrap();
    let yc = cold.year(Cluster::C50, 0).unwrap();
    let min = |v: &[f64]| v.iter().cloned().fold(f64::MAX, f64::min);
    let max = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
    assert!(min(&yc.t_out_c) < min(&y.t_out_c));
    assert!(max(&yc.q_heat_w) > max(&y.q_heat_w));
}

#[test]
fn heat_pumps_can_cover_the_peak_demand() {
    let set = default_set();
    for cluster in Cluster::ALL {
        let params = BuildingParams::for_cluster(cluster);
        let mut worst: f64 = 0.0;
        for b in 0..=EVALUATION_BUILDINGS {
            for &w in &HEATING_WEEKS {
                let week = set.week(cluster, b, w).unwrap();
                for (q, t) in week.q_heat_w.iter().zip(&week.t_out_c) {
                    worst = worst.max(q / params.heat_w(1.0, *t));
                }
            }
        }
        eprintln!("cluster {cluster}: peak demand / (P·COP) = {worst:.3}");
        assert!(worst < 1.0, "cluster {cluster}: peak ratio {worst}");
    }
}
