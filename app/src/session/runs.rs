//! Where the page gets its weeks from (the core's embedded real-data scenarios), and the runs of every
//! method on them.

use std::cell::RefCell;
use std::sync::Arc;

use psc_core::controller::{MpcSettings, model_free_controller};
use psc_core::import::{PriceSeries, PriceWeek};
use psc_core::scenario::CalendarDate;
use psc_core::scenario::imported_week_prices;
use psc_core::scenario::{ScenarioConfig, TariffKind};
use psc_core::{BuildingParams, Method, Profile, Trajectory, Week, simulate_explained};
use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::platform::scenarios::scenarios_for;
use crate::platform::shipped_models::{ShippedUse, run_shipped_model};
use crate::session::settings::{
    Settings, building_label, heating_weeks, tariff_label, weather_label, week_ranges,
};

/// The week the settings name.
pub fn load_week(settings: &Settings) -> Result<Week, AppError> {
    Ok(scenarios_for(&settings.scenario_config())?.week(
        settings.cluster,
        settings.building,
        settings.week,
    )?)
}

/// A day-ahead price export imported on the Data page, which the week explorer then uses instead
/// of the embedded prices (kept in local storage: a year of hourly values is about 60 kB of JSON).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImportedPrices {
    pub file: String,
    pub series: PriceSeries,
}

impl ImportedPrices {
    /// The household prices of the settings' week under their tariff (the core's
    /// [`imported_week_prices`]): the days of the file's own calendar week of that number
    /// ([`Self::week`]), with the file name in the error.
    pub fn week_prices(&self, settings: &Settings) -> Result<Vec<f64>, AppError> {
        let week = self.week(settings.week)?;
        imported_week_prices(&self.series, week.first_slot, &settings.scenario_config())
            .map_err(|e| AppError::Import(format!("{}: {e}", self.file)))
    }

    /// Where week `week` (the scenarios' numbering, [`PriceWeek`]) lies in the file, or which
    /// heating weeks it holds instead.
    pub fn week(&self, week: u32) -> Result<PriceWeek, AppError> {
        self.series.week(week).ok_or_else(|| {
            let held: Vec<u32> = self
                .series
                .weeks()
                .iter()
                .map(|w| w.week)
                .filter(|w| heating_weeks().contains(w))
                .collect();
            AppError::Import(format!(
                "{}: week {week} is not in the imported prices ({} half-hours, {}); {}",
                self.file,
                self.series.to_slots_eur_per_mwh().len(),
                self.series.dates().unwrap_or_default(),
                if held.is_empty() {
                    "they hold no whole heating week".to_string()
                } else {
                    format!("they hold heating weeks {}", week_ranges(&held))
                }
            ))
        })
    }

    /// Stored JSON back, or `None` when it no longer parses or cannot price a week (a stale
    /// format, an edited entry): the caller then forgets it.
    pub fn from_stored(text: &str) -> Option<Self> {
        let p: Self = serde_json::from_str(text).ok()?;
        // The surcharge tariff fails only on the series itself (not on a negative mean), on any
        // heating week the file holds.
        let week = p
            .series
            .weeks()
            .into_iter()
            .find(|w| heating_weeks().contains(&w.week))?;
        let check = Settings {
            tariff: TariffKind::DayAheadPlusSurcharges,
            week: week.week,
            ..Settings::default()
        };
        p.week_prices(&check).is_ok().then_some(p)
    }
}

/// Stored building parameters back, or `None` when they no longer parse or validate.
pub fn params_from_stored(text: &str) -> Option<BuildingParams> {
    serde_json::from_str::<BuildingParams>(text)
        .ok()
        .filter(|p| p.validate().is_ok())
}

/// What a run shows as its title: the settings, with the imported file and its days instead of the
/// price year, and where weather and demand then come from.
pub fn run_title(settings: &Settings, prices: Option<&ImportedPrices>) -> String {
    match prices {
        None => settings.describe(),
        Some(p) => format!(
            "cluster {} kWh/(m²·a), {}, week {} (imported prices from {}{}, {}, {}, end of week {}); {}",
            settings.cluster,
            building_label(settings.building),
            settings.week,
            p.file,
            p.week(settings.week)
                .map(|w| format!(" of {}", w.dates()))
                .unwrap_or_default(),
            tariff_label(settings.tariff),
            weather_label(settings.weather),
            settings.end_of_week.name(),
            ScenarioDays::of(settings).note()
        ),
    }
}

/// The day the settings' week starts on (its slot 0 at 00:00), for the time axes: the scenarios
/// number the weeks of the price year from 1 January ([`CalendarDate::scenario_week_start`]).
pub fn week_start(settings: &Settings) -> CalendarDate {
    CalendarDate::scenario_week_start(settings.price_year.year(), settings.week)
}

/// With imported prices, the scenario week whose weather and demand a run keeps: the same week
/// number on the scenario's own calendar, so other days than the prices' and, in general, other
/// weekdays (2025's week 2 starts on a Wednesday, 2021's on a Friday). The run is dated by its
/// prices ([`WeekRun::start`]); this says where the rest comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScenarioDays {
    /// 1–52, the settings' week.
    pub week: u32,
    /// The scenario week's first day ([`week_start`]).
    pub start: CalendarDate,
}

impl ScenarioDays {
    /// The scenario days of the settings' week.
    pub fn of(settings: &Settings) -> Self {
        Self {
            week: settings.week,
            start: week_start(settings),
        }
    }

    /// `weather and demand of week 2 of the scenario (2021 calendar)`.
    pub fn note(self) -> String {
        format!(
            "weather and demand of week {} of the scenario ({} calendar)",
            self.week,
            self.start.ymd().0
        )
    }

    /// The scenario day of a slot, for the readout: `weather and demand of Sat 9 Jan 2021, week 2
    /// of the scenario`.
    pub fn slot_note(self, slot: usize) -> String {
        format!(
            "weather and demand of {}, week {} of the scenario",
            self.start.plus_days((slot / 48) as i64),
            self.week
        )
    }
}

/// One week simulated by every method the core knows.
#[derive(Clone, Debug)]
pub struct WeekRun {
    /// What was run, for captions ("cluster 50 kWh/(m²·a), building 1, week 2 (…)").
    pub title: String,
    pub week: Week,
    pub params: BuildingParams,
    /// In the order of [`Method::MODEL_FREE`], then PSC-ML (the week explorer's shipped PSC-ANN
    /// model, or the model applied on the Train page), without the methods that failed.
    pub trajectories: Vec<Trajectory>,
    /// Methods that could not run this week, with the reason.
    pub failures: Vec<(Method, String)>,
    /// The shipped PSC-ANN model this run used (the week explorer's), for the note on what it was
    /// trained on.
    pub shipped: Option<ShippedUse>,
    /// The day slot 0 starts on (00:00), for the time axes; `None` when unknown. With imported
    /// prices the prices' own day ([`PriceWeek::first_date`]): every date and weekday of a slot
    /// is the prices'.
    pub start: Option<CalendarDate>,
    /// With imported prices, where weather and demand come from (other days); `None` when the
    /// run's inputs share [`Self::start`]'s calendar.
    pub scenario_days: Option<ScenarioDays>,
}

impl WeekRun {
    /// Whether PSC-ANN's shipped model was still being fetched: the run has a shipped model but
    /// neither its trajectory nor its failure (the week runs again when the model arrives).
    pub fn fetching_model(&self) -> bool {
        let is_ann = |m: &Method| *m == Method::PSC_ANN;
        self.shipped.is_some()
            && !self.trajectories.iter().any(|t| is_ann(&t.method))
            && !self.failures.iter().any(|(m, _)| is_ann(m))
    }
}

/// The week the settings name, priced by the imported series when there is one (weather, demand
/// and household electricity stay those of the chosen week).
pub fn load_week_with(
    settings: &Settings,
    prices: Option<&ImportedPrices>,
) -> Result<Week, AppError> {
    let week = load_week(settings)?;
    match prices {
        None => Ok(week),
        Some(p) => Week {
            price_ct_kwh: p.week_prices(settings)?,
            t_out_c: week.t_out_c,
            q_heat_w: week.q_heat_w,
            p_el_w: week.p_el_w,
        }
        .checked()
        .map_err(|e| AppError::Import(format!("{}: {e}", p.file))),
    }
}

/// Loads the week and runs every method without a model ([`Method::MODEL_FREE`]) and PSC-ANN with
/// the shipped model of the cluster on it in the one closed loop of the core, with the
/// cluster's default parameters or the user's `custom` ones (edited on the Data page), and the
/// settings' end of the week ([`Settings::building_params`]).
pub fn run_week(settings: &Settings, custom: Option<&BuildingParams>) -> Result<WeekRun, AppError> {
    run_week_with(settings, custom, None)
}

/// What a week explorer run depends on: settings, parameters, prices and whether the cluster's
/// shipped model was there (`None` while fetched, `Some(false)` when it failed).
type RunKey = (
    Settings,
    Option<BuildingParams>,
    Option<Arc<ImportedPrices>>,
    Option<bool>,
);

/// Runs the week explorer keeps, newest last: pinning the current run, swapping it with the pin
/// or going back to a setting shows the week again without running it (mpc alone can take a
/// second on a winter week).
const KEPT_RUNS: usize = 4;

thread_local! {
    static RECENT_RUNS: RefCell<Vec<(RunKey, Arc<WeekRun>)>> = const { RefCell::new(Vec::new()) };
}

/// [`run_week_with`], or the same run again if it is one of the last [`KEPT_RUNS`] (an error is
/// not kept: it is cheap to find again).
pub fn run_week_kept(
    settings: &Settings,
    custom: Option<&BuildingParams>,
    prices: Option<&Arc<ImportedPrices>>,
) -> Result<Arc<WeekRun>, AppError> {
    let model = crate::platform::shipped_models::shipped_model(settings.cluster).map(|m| m.is_ok());
    // The page's prices are shared (a year of hours): the key keeps a handle, not a copy.
    let key: RunKey = (*settings, custom.cloned(), prices.cloned(), model);
    let kept = RECENT_RUNS.with_borrow(|runs| {
        runs.iter()
            .find(|(k, _)| *k == key)
            .map(|(_, run)| run.clone())
    });
    if let Some(run) = kept {
        return Ok(run);
    }
    let run = Arc::new(run_week_with(settings, custom, prices.map(|p| &**p))?);
    RECENT_RUNS.with_borrow_mut(|runs| {
        if runs.len() == KEPT_RUNS {
            runs.remove(0);
        }
        runs.push((key, run.clone()));
    });
    Ok(run)
}

/// [`run_week`], with the week priced by the imported `prices` when given. After the methods
/// without a model, PSC-ANN runs with the app's shipped model of the settings' cluster
/// ([`crate::platform::shipped_models`]), so the week explorer shows the paper's method from the first visit.
pub fn run_week_with(
    settings: &Settings,
    custom: Option<&BuildingParams>,
    prices: Option<&ImportedPrices>,
) -> Result<WeekRun, AppError> {
    let week = load_week_with(settings, prices)?;
    let params = settings.building_params(custom);
    let mut run = run_methods(run_title(settings, prices), week, params, settings.profile);
    // Dated once, by the prices' own calendar.
    run.start = Some(match prices {
        Some(p) => p.week(settings.week)?.first_date(),
        None => week_start(settings),
    });
    run.scenario_days = prices.map(|_| ScenarioDays::of(settings));
    match run_shipped_model(&run.week, &run.params, settings.cluster) {
        // None while the model is being fetched: the week runs again when it arrives.
        Ok(t) => run.trajectories.extend(t),
        Err(failure) => run.failures.push(failure),
    }
    run.shipped = Some(ShippedUse {
        cluster: settings.cluster,
        week: settings.week,
        trained_scenario: prices.is_none()
            && settings.scenario_config() == ScenarioConfig::default(),
    });
    Ok(run)
}

/// Runs every method without a model ([`Method::MODEL_FREE`]) on any week (embedded or imported),
/// with the profile's rules.
pub fn run_methods(title: String, week: Week, params: BuildingParams, profile: Profile) -> WeekRun {
    let mut trajectories = Vec::new();
    let mut failures = Vec::new();
    let mpc = MpcSettings::default();
    let controllers = Method::MODEL_FREE
        .into_iter()
        .filter_map(|m| model_free_controller(m, &mpc, profile).map(|c| (m, c)));
    for (method, mut controller) in controllers {
        // Explained: the week explorer's readout shows why each slot was decided.
        match simulate_explained(&week, &params, &mut *controller) {
            Ok(t) => trajectories.push(t),
            Err(e) => failures.push((method, e.to_string())),
        }
    }
    WeekRun {
        title,
        week,
        params,
        trajectories,
        failures,
        shipped: None,
        start: None,
        scenario_days: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::scenario::TariffKind;

    /// A run asked for again (a pin of the current settings, a swap) is the kept one; other
    /// settings or parameters run anew, and only the last few are kept.
    #[test]
    fn the_last_runs_are_kept_and_only_for_the_same_inputs() {
        let week_40 = Settings::from_query("#week=40");
        let first = run_week_kept(&week_40, None, None).unwrap();
        let again = run_week_kept(&week_40, None, None).unwrap();
        assert!(Arc::ptr_eq(&first, &again));
        assert_eq!(
            first.trajectories,
            run_week_with(&week_40, None, None).unwrap().trajectories
        );

        let custom = BuildingParams {
            max_starts: 5,
            ..week_40.building_params(None)
        };
        let other = run_week_kept(&week_40, Some(&custom), None).unwrap();
        assert!(!Arc::ptr_eq(&first, &other));
        assert_eq!(other.params.max_starts, 5);
        // Four other weeks later the first one is run again.
        for week in [41, 42, 43, 44] {
            let s = Settings { week, ..week_40 };
            run_week_kept(&s, None, None).unwrap();
        }
        assert!(!Arc::ptr_eq(
            &first,
            &run_week_kept(&week_40, None, None).unwrap()
        ));
    }

    #[test]
    fn tariff_changes_prices_and_sets_are_cached() {
        let a = Settings::default();
        let b = Settings {
            tariff: TariffKind::DayAheadPlusSurcharges,
            ..a
        };
        let (wa, wb) = (load_week(&a).unwrap(), load_week(&b).unwrap());
        assert_ne!(wa.price_ct_kwh, wb.price_ct_kwh);
        assert_eq!(
            wa.q_heat_w, wb.q_heat_w,
            "the tariff does not change demand"
        );
        let s1 = scenarios_for(&b.scenario_config()).unwrap();
        let s2 = scenarios_for(&b.scenario_config()).unwrap();
        assert!(std::rc::Rc::ptr_eq(&s1, &s2));
    }

    fn imported(hours: usize) -> ImportedPrices {
        ImportedPrices {
            file: "da.csv".into(),
            series: PriceSeries {
                // Week 2 of 2021 (the default settings' week) starts on Friday 8 January.
                start: "2021-01-08T00:00+01:00".into(),
                step_minutes: 60,
                // A day of cheap nights and dear evenings, 0–100 €/MWh.
                eur_per_mwh: (0..hours)
                    .map(|h| 50.0 - 50.0 * (std::f64::consts::TAU * h as f64 / 24.0).cos())
                    .collect(),
            },
        }
    }

    #[test]
    fn imported_prices_price_the_chosen_week() {
        let s = Settings::default();
        let prices = imported(8 * 24);
        let embedded = run_week(&s, None).unwrap();
        let run = run_week_with(&s, None, Some(&prices)).unwrap();
        assert!(
            run.title.contains("imported prices from da.csv"),
            "{}",
            run.title
        );
        assert_eq!(run.week.price_ct_kwh.len(), 336 + 47);
        assert_eq!(run.week.price_ct_kwh, prices.week_prices(&s).unwrap());
        assert_eq!(
            run.week.q_heat_w, embedded.week.q_heat_w,
            "demand of the chosen week"
        );
        assert_ne!(
            run.trajectories[0].total_cost_eur,
            embedded.trajectories[0].total_cost_eur
        );
        // The other tariff changes the imported week's prices too.
        let other = Settings {
            tariff: TariffKind::DayAheadPlusSurcharges,
            ..s
        };
        assert_ne!(prices.week_prices(&other), prices.week_prices(&s));
        assert!(
            run.title.contains("da.csv of Fri 8 Jan – Thu 14 Jan 2021"),
            "{}",
            run.title
        );
        let short = run_week_with(&s, None, Some(&imported(100))).unwrap_err();
        assert_eq!(
            short.to_string(),
            "da.csv: week 2 is not in the imported prices (200 half-hours, Fri 8 Jan – Tue 12 Jan \
             2021); they \
             hold no whole heating week"
        );
    }

    /// A SMARD export of January 2025 prices the default week 2 (of the 2021 scenario) with its
    /// own days: the run is dated Wednesday 8 January 2025 (1 January + 7 days), not 2021's Friday
    /// 8 January, and says where weather and demand come from.
    #[test]
    fn imported_prices_date_the_run_by_their_own_calendar() {
        let s = Settings::default();
        let january = ImportedPrices {
            file: "smard-2025.csv".into(),
            series: PriceSeries {
                start: "2025-01-01T00:00+01:00".into(),
                ..imported(24 * 24).series
            },
        };
        let run = run_week_with(&s, None, Some(&january)).unwrap();
        let start = run.start.unwrap();
        assert_eq!(start, CalendarDate::new(2025, 1, 8).unwrap());
        assert_eq!(start.to_string(), "Wed 8 Jan 2025");
        assert_eq!(start, january.week(2).unwrap().first_date());
        assert_eq!(start.plus_days(1).to_string(), "Thu 9 Jan 2025");
        // The scenario's week 2 starts on another weekday.
        let days = run.scenario_days.unwrap();
        assert_eq!(
            (days.week, days.start.to_string()),
            (2, "Fri 8 Jan 2021".into())
        );
        assert_ne!(days.start.weekday(), start.weekday());
        assert_eq!(
            days.slot_note(49),
            "weather and demand of Sat 9 Jan 2021, week 2 of the scenario"
        );
        assert!(
            run.title
                .contains("smard-2025.csv of Wed 8 Jan – Tue 14 Jan 2025")
                && run
                    .title
                    .ends_with("; weather and demand of week 2 of the scenario (2021 calendar)"),
            "{}",
            run.title
        );
        // The prices are 2025's week: slot 0 is the file's hour 7 · 24.
        assert_eq!(run.week.price_ct_kwh, january.week_prices(&s).unwrap());
        assert_eq!(january.week(2).unwrap().first_slot, 7 * 48);
        // Without an import the run is the scenario's, on one calendar.
        let embedded = run_week(&s, None).unwrap();
        assert_eq!(embedded.start, Some(days.start));
        assert_eq!(embedded.scenario_days, None);
    }

    #[test]
    fn stored_prices_and_params_come_back_or_are_refused() {
        let p = imported(200);
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(ImportedPrices::from_stored(&text), Some(p.clone()));
        assert_eq!(ImportedPrices::from_stored("{\"file\": 3}"), None);
        let short = serde_json::to_string(&imported(10)).unwrap();
        assert_eq!(ImportedPrices::from_stored(&short), None);
        let mut odd = p.clone();
        odd.series.step_minutes = 15;
        assert_eq!(
            ImportedPrices::from_stored(&serde_json::to_string(&odd).unwrap()),
            None
        );

        let mut params = BuildingParams::for_cluster(psc_core::Cluster::C80);
        params.p_hp_max_w = 15_000.0;
        let text = serde_json::to_string(&params).unwrap();
        assert_eq!(params_from_stored(&text), Some(params.clone()));
        params.t_min_c = 30.0; // above t_max: no longer valid
        assert_eq!(
            params_from_stored(&serde_json::to_string(&params).unwrap()),
            None
        );
        assert_eq!(params_from_stored("not json"), None);
    }

    #[test]
    fn the_end_of_week_reaches_every_run() {
        use psc_core::EndOfWeek;
        for end_of_week in EndOfWeek::ALL {
            let s = Settings {
                end_of_week,
                ..Settings::default()
            };
            let run = run_week(&s, None).unwrap();
            assert_eq!(run.params.end_of_week, end_of_week);
            assert!(
                run.title.ends_with(&format!("end of week {end_of_week})")),
                "{}",
                run.title
            );
            for t in &run.trajectories {
                let t_end = *t.temperature_c.last().unwrap();
                assert!((t.t_end_c - t_end).abs() < 1e-9, "{}", t.method);
                if end_of_week != EndOfWeek::Valued {
                    assert_eq!(t.end_of_week_eur, 0.0, "{}", t.method);
                }
            }
            if end_of_week == EndOfWeek::Valued {
                assert!(run.trajectories.iter().any(|t| t.end_of_week_eur != 0.0));
            }
            let optimal = run
                .trajectories
                .iter()
                .find(|t| t.method == Method::Optimal);
            if end_of_week == EndOfWeek::AsStarted {
                let o = optimal.expect("optimal control runs");
                assert!(o.t_end_c >= run.params.t_start_c - 1e-6, "{}", o.t_end_c);
                assert!(o.stored_heat_change_kwh >= -1e-6);
            }
        }
    }

    #[test]
    fn every_method_runs_on_every_cluster() {
        for cluster in psc_core::Cluster::ALL {
            let s = Settings {
                cluster,
                ..Settings::default()
            };
            let run = run_week(&s, None).expect("week loads");
            assert_eq!(run.failures, vec![]);
            let mut expected = Method::MODEL_FREE.to_vec();
            expected.push(Method::PSC_ANN);
            assert_eq!(
                run.trajectories
                    .iter()
                    .map(|t| t.method)
                    .collect::<Vec<_>>(),
                expected
            );
            for t in &run.trajectories {
                assert_eq!(t.temperature_c.len(), run.week.slots());
                assert!(t.total_cost_eur.is_finite() && t.total_cost_eur > 0.0);
            }
        }
    }
}
