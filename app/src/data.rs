//! Where the page gets its weeks from (the core's embedded real-data scenarios), and the runs of every
//! method on them.

use std::cell::OnceCell;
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
    /// Building the set parses the embedded assets and calibrates the clusters: do it once per page.
    static SCENARIOS: OnceCell<Result<Rc<ScenarioSet>, String>> = const { OnceCell::new() };
}

/// The default scenario set, built on first use.
pub fn scenarios() -> Result<Rc<ScenarioSet>, String> {
    SCENARIOS.with(|cell| {
        cell.get_or_init(|| {
            ScenarioSet::new(&ScenarioConfig::default())
                .map(Rc::new)
                .map_err(|e| e.to_string())
        })
        .clone()
    })
}

/// The week the settings name.
pub fn load_week(settings: &Settings) -> Result<Week, String> {
    scenarios()?
        .week(settings.cluster, settings.building, settings.week)
        .map_err(|e| e.to_string())
}

/// One week simulated by every method the core knows.
#[derive(Clone, Debug)]
pub struct WeekRun {
    pub settings: Settings,
    pub week: Week,
    pub params: BuildingParams,
    /// In the order of [`Method::ALL`], without the methods that failed.
    pub trajectories: Vec<Trajectory>,
    /// Methods that could not run this week, with the reason.
    pub failures: Vec<(String, String)>,
}

/// Loads the week and runs all of [`Method::ALL`] on it in the one closed loop of the core.
pub fn run_week(settings: &Settings) -> Result<WeekRun, String> {
    let week = load_week(settings)?;
    let params = BuildingParams::for_cluster(settings.cluster);
    let mut trajectories = Vec::new();
    let mut failures = Vec::new();
    for method in Method::ALL {
        match simulate(&week, &params, &mut *method.controller()) {
            Ok(t) => trajectories.push(t),
            Err(e) => failures.push((method.name().to_string(), e.to_string())),
        }
    }
    Ok(WeekRun {
        settings: *settings,
        week,
        params,
        trajectories,
        failures,
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_runs_on_every_cluster() {
        for cluster in psc_core::Cluster::ALL {
            let s = Settings {
                cluster,
                ..Settings::default()
            };
            let run = run_week(&s).expect("week loads");
            assert_eq!(run.failures, vec![]);
            assert_eq!(run.trajectories.len(), Method::ALL.len());
            for t in &run.trajectories {
                assert_eq!(t.temperature_c.len(), run.week.slots());
                assert!(t.total_cost_eur.is_finite() && t.total_cost_eur > 0.0);
            }
        }
    }
}
