//! What several commands share: the scenario and building arguments ([`DataArgs`]) and how they
//! become a [`ScenarioSet`] and [`BuildingParams`], JSON files read with their path in every error,
//! and one method's timed run. Commands and the output module take these from here, so nothing
//! depends on `main.rs`, which only defines the command line and dispatches.

use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::scenario::{PriceYear, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, EndOfWeek, Profile};
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct DataArgs {
    /// Scenario configuration as JSON (prices, tariff, weather, seed, …); defaults otherwise.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Year of the day-ahead prices and of the calendar: 2015, 2018, 2021 (the paper's year, the
    /// default), 2022, 2023 or 2024 (leap year: its first 8,760 hours, 1 January – 30 December).
    /// Overrides `price_year` of --scenario.
    #[arg(long, value_name = "YEAR")]
    pub price_year: Option<PriceYear>,
    /// Building and heat-pump parameters as JSON (fields not given keep the cluster's defaults).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// End of the week: free (the paper: heat left in the storage is free), valued (every method
    /// pays for heat taken out of the storage at the week's mean price / mean COP, and optimal
    /// control minimises that cost) or as-started (optimal control must end at T_end ≥ T_start).
    /// Overrides `end_of_week` of --params.
    #[arg(long)]
    pub end_of_week: Option<EndOfWeek>,
    /// Where the paper's text and the authors' code differ, follow the text (paper) or the code
    /// (authors-code: 225 W losses, band 20.9–23.6 °C, PSC's price window per calendar day,
    /// conventional control as coded; docs/fidelity.md). Sets the defaults --params overrides.
    #[arg(long, default_value = "paper")]
    pub profile: Profile,
}

/// One method's trajectory on a week, with the wall time it took (the core reads no clock).
pub struct MethodRun {
    pub trajectory: psc_core::Trajectory,
    pub seconds: f64,
}

pub fn scenarios(data: &DataArgs) -> Result<ScenarioSet> {
    let mut config: ScenarioConfig = match &data.scenario {
        Some(path) => read_json(path)?,
        None => ScenarioConfig::default(),
    };
    if let Some(year) = data.price_year {
        config.price_year = year;
    }
    Ok(ScenarioSet::new(&config)?)
}

pub fn building_params(data: &DataArgs, cluster: Option<Cluster>) -> Result<BuildingParams> {
    let defaults = data
        .profile
        .building(BuildingParams::for_cluster(cluster.unwrap_or(Cluster::C50)));
    let mut params: BuildingParams = match &data.params {
        Some(path) => {
            // Fields not in the file keep the cluster's defaults.
            let mut value = serde_json::to_value(&defaults)?;
            let given: serde_json::Value = read_json(path)?;
            let (Some(base), Some(over)) = (value.as_object_mut(), given.as_object()) else {
                bail!("{}: expected a JSON object of parameters", path.display());
            };
            for (key, v) in over {
                if !base.contains_key(key) {
                    bail!("{}: unknown parameter `{key}`", path.display());
                }
                base.insert(key.clone(), v.clone());
            }
            serde_json::from_value(value).with_context(|| format!("{}", path.display()))?
        }
        None => defaults,
    };
    if let Some(end) = data.end_of_week {
        params.end_of_week = end;
    }
    match &data.params {
        Some(path) => params
            .validate()
            .with_context(|| format!("{}", path.display()))?,
        None => params.validate()?,
    }
    Ok(params)
}

pub fn read_json<T: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: invalid JSON", path.display()))
}
