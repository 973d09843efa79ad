//! Where the page gets its weeks from (the core's embedded real-data scenarios), and the runs of every
//! method on them.

use std::cell::RefCell;
use std::rc::Rc;

use psc_core::controller::Method;
use psc_core::scenario::{EVALUATION_BUILDINGS, HEATING_WEEKS, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Trajectory, Week, simulate};

use crate::settings::Settings;

/// The paper's heating weeks, in calendar order.
pub fn heating_weeks() -> &'static [u32] {
    &HEATING_WEEKS
}

/// Number of evaluation buildings per cluster (building 0 is the training building).
pub fn evaluation_buildings() -> usize {
    EVALUATION_BUILDINGS
}

thread_local! {
    /// Building a set parses the embedded assets and calibrates the clusters: do it once per
    /// scenario configuration and page (at most 2 × 2 × 2 of them).
    static SCENARIOS: RefCell<Vec<(ScenarioConfig, Rc<ScenarioSet>)>> = const { RefCell::new(Vec::new()) };
}

/// The scenario set of a configuration, built on first use.
pub fn scenarios_for(config: &ScenarioConfig) -> Result<Rc<ScenarioSet>, String> {
    if let Some(set) =
        SCENARIOS.with_borrow(|v| v.iter().find(|(c, _)| c == config).map(|(_, s)| s.clone()))
    {
        return Ok(set);
    }
    let set = Rc::new(ScenarioSet::new(config).map_err(|e| e.to_string())?);
    SCENARIOS.with_borrow_mut(|v| v.push((config.clone(), set.clone())));
    Ok(set)
}

/// The scenario set of the core's default configuration.
pub fn scenarios() -> Result<Rc<ScenarioSet>, String> {
    scenarios_for(&ScenarioConfig::default())
}

/// The week the settings name.
pub fn load_week(settings: &Settings) -> Result<Week, String> {
    scenarios_for(&settings.scenario_config())?
        .week(settings.cluster, settings.building, settings.week)
        .map_err(|e| e.to_string())
}

/// One week simulated by every method the core knows.
#[derive(Clone, Debug)]
pub struct WeekRun {
    /// What was run, for captions ("cluster 50 kWh/(m²·a), building 1, week 2 (…)").
    pub title: String,
    pub week: Week,
    pub params: BuildingParams,
    /// In the order of [`Method::ALL`], without the methods that failed.
    pub trajectories: Vec<Trajectory>,
    /// Methods that could not run this week, with the reason.
    pub failures: Vec<(String, String)>,
}

/// Loads the week and runs all of [`Method::ALL`] on it in the one closed loop of the core, with the
/// cluster's default parameters or the user's `custom` ones (edited on the Data page).
pub fn run_week(settings: &Settings, custom: Option<&BuildingParams>) -> Result<WeekRun, String> {
    let week = load_week(settings)?;
    let params = custom
        .cloned()
        .unwrap_or_else(|| BuildingParams::for_cluster(settings.cluster));
    Ok(run_methods(settings.describe(), week, params))
}

/// Runs all of [`Method::ALL`] on any week (embedded or imported).
pub fn run_methods(title: String, week: Week, params: BuildingParams) -> WeekRun {
    let mut trajectories = Vec::new();
    let mut failures = Vec::new();
    for method in Method::ALL {
        match simulate(&week, &params, &mut *method.controller()) {
            Ok(t) => trajectories.push(t),
            Err(e) => failures.push((method.name().to_string(), e.to_string())),
        }
    }
    WeekRun {
        title,
        week,
        params,
        trajectories,
        failures,
    }
}

/// A readable name for a method's machine name.
pub fn method_label(name: &str) -> String {
    match name {
        "conventional" => "Conventional control".to_string(),
        "psc" => "PSC".to_string(),
        "optimal" => "Optimal control".to_string(),
        "psc-ml" => "PSC-ML".to_string(),
        other => other.to_string(),
    }
}

/// Reads the file chosen in an `<input type=file>` and calls `done(name, text)`, with `None` when the
/// browser could not read it as text. The input is reset so that choosing the same file again fires.
pub fn read_chosen_file(
    ev: leptos::ev::Event,
    done: impl FnOnce(String, Option<String>) + 'static,
) {
    use wasm_bindgen::JsCast;
    let Some(input) = ev
        .target()
        .and_then(|t| t.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let Some(file) = input.files().and_then(|f| f.get(0)) else {
        return;
    };
    input.set_value("");
    let name = file.name();
    leptos::task::spawn_local(async move {
        let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
        done(name, text.ok().and_then(|t| t.as_string()));
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::scenario::TariffKind;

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
        assert!(Rc::ptr_eq(&s1, &s2));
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
            assert_eq!(run.trajectories.len(), Method::ALL.len());
            for t in &run.trajectories {
                assert_eq!(t.temperature_c.len(), run.week.slots());
                assert!(t.total_cost_eur.is_finite() && t.total_cost_eur > 0.0);
            }
        }
    }
}
