//! `psclab run`: controllers on one week (a scenario week or a week CSV), printed as a table or as
//! JSON with the per-slot trajectory. The model-free methods come from the core's
//! `model_free_controller`; a trained model given with `--model` runs as its PSC-ML method.

use crate::args::{DataArgs, MethodRun, building_params, scenarios};
use crate::output;
use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::controller::{EndValue, Forecast, Horizon, Replan, StartShare};
use psc_core::controller::{MpcSettings, PscMl, model_free_controller};
use psc_core::simulation::SimError;
use psc_core::{BuildingParams, Cluster, Method, Profile, Week, simulate_explained};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct RunArgs {
    /// Comma-separated methods: conventional, psc, ….
    #[arg(
        long = "method",
        alias = "methods",
        default_value = "conventional,psc",
        value_delimiter = ','
    )]
    pub methods: Vec<Method>,
    #[command(flatten)]
    pub source: WeekSource,
    /// Print a JSON object keyed by method, with the per-slot trajectory.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub mpc: MpcArgs,
    /// Also run PSC-ML with this trained model (JSON from `psclab train` or the app's Train
    /// page); it is reported as psc-ann, psc-rf or psc-gbdt by the model's kind.
    #[arg(long)]
    pub model: Option<PathBuf>,
    #[command(flatten)]
    pub data: DataArgs,
}

/// Model-predictive control (`--method mpc`, docs/model.md §9.5).
#[derive(Args, Clone, Debug)]
pub struct MpcArgs {
    /// mpc: forecast of outside temperature and demand (docs/model.md §9.5): persistence (the same
    /// slot yesterday), regression (demand regressed on temperature and time of day), day-ahead
    /// (a weather forecast with realistic errors, and the regression) or perfect (the actual
    /// values, an upper bound).
    #[arg(long, default_value_t = Forecast::default(), value_parser = names_parser::<Forecast, 4>(Forecast::ALL.map(Forecast::name)))]
    mpc_forecast: Forecast,
    /// mpc: RMSE of the day-ahead temperature forecast 24 h ahead, K.
    #[arg(long, default_value_t = MpcSettings::default().t_out_rmse_k)]
    mpc_t_out_rmse: f64,
    /// mpc: the seed of the day-ahead forecast's errors.
    #[arg(long, default_value_t = MpcSettings::default().forecast_seed)]
    mpc_forecast_seed: u64,
    /// mpc: the value of the heat left at a horizon's end: mean-price (the horizon's mean price ÷
    /// mean COP) or outlook (its marginal value in a plan over the rest of the week).
    #[arg(long, default_value_t = EndValue::default(), value_parser = names_parser::<EndValue, 2>(EndValue::ALL.map(EndValue::name)))]
    mpc_end_value: EndValue,
    /// mpc: how the weekly start budget is shared out to the horizons: pro-rata (of the time left)
    /// or outlook (as a plan over the rest of the week places them).
    #[arg(long, default_value_t = StartShare::default(), value_parser = names_parser::<StartShare, 2>(StartShare::ALL.map(StartShare::name)))]
    mpc_start_share: StartShare,
    /// mpc: plan to the last published day-ahead price (day-ahead; tomorrow's from 13:00) or to
    /// the end of the week with all prices known (week).
    #[arg(long, default_value = "day-ahead", value_parser = kebab::<Horizon>)]
    mpc_horizon: Horizon,
    /// mpc: when to solve the horizon again (docs/model.md §9.5). The default acts on the plan's
    /// value functions until new prices and forecasts arrive: the decisions of every-slot at a few
    /// solves a week.
    #[arg(long, default_value_t = Replan::default(), value_parser = names_parser::<Replan, 4>(Replan::ALL.map(Replan::name)))]
    mpc_replan: Replan,
}

impl MpcArgs {
    fn settings(&self) -> Result<MpcSettings> {
        let settings = MpcSettings {
            forecast: self.mpc_forecast,
            horizon: self.mpc_horizon,
            replan: self.mpc_replan,
            t_out_rmse_k: self.mpc_t_out_rmse,
            forecast_seed: self.mpc_forecast_seed,
            end_value: self.mpc_end_value,
            start_share: self.mpc_start_share,
            ..MpcSettings::default()
        };
        settings.validate()?;
        Ok(settings)
    }
}

/// The values of one of the core's kebab-case enums by name, listed in the help from its `ALL`.
fn names_parser<T, const N: usize>(
    names: [&'static str; N],
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: serde::de::DeserializeOwned + Clone + Send + Sync + 'static,
{
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(names).try_map(|name| kebab::<T>(&name))
}

/// A value of one of the core's kebab-case serde enums, from the command line.
fn kebab<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    serde_json::from_value(serde_json::Value::String(text.trim().to_string()))
        .map_err(|e| e.to_string())
}

#[derive(Args)]
pub struct WeekSource {
    /// Cluster 25, 50 or 80: with --building and --week picks a scenario week; with --csv it picks the
    /// cluster's building and heat-pump defaults (50 otherwise).
    #[arg(long)]
    cluster: Option<Cluster>,
    #[arg(long, default_value_t = 0)]
    building: usize,
    #[arg(long)]
    week: Option<u32>,
    /// A week CSV (the project's format, or the fixtures' `slot` variant). At most one week: 336
    /// slots plus up to 47 price-only look-ahead rows; a longer file is refused (split it into
    /// weeks), a shorter one runs as a shorter period with the whole weekly start budget. Values
    /// outside plausible ranges (prices in €/MWh, temperatures in Kelvin, negative demand) are
    /// refused; warnings such as demand beyond the heat pump go to standard error.
    #[arg(long, conflicts_with = "week", required_unless_present = "week")]
    csv: Option<PathBuf>,
}

pub fn run(args: RunArgs) -> Result<()> {
    let RunArgs {
        methods,
        source,
        json,
        mpc,
        model,
        data,
    } = args;
    let (week, cluster, label) = load_week(&source, &data)?;
    let params = building_params(&data, cluster)?;
    if source.csv.is_some() {
        for warning in psc_core::import::week_warnings(&week, &params) {
            eprintln!("warning: {warning}");
        }
    }
    let mut results = Vec::new();
    for method in methods.iter().filter(|m| !m.is_learned()) {
        let settings = (mpc.settings()?, data.profile);
        results.push(run_method(*method, &week, &params, &settings)?);
    }
    if let Some(path) = &model {
        let run = run_model(path, &week, &params)?;
        let wanted: Vec<_> = methods.iter().filter(|m| m.is_learned()).collect();
        if !wanted.is_empty() && !wanted.contains(&&run.trajectory.method) {
            bail!(
                "{} holds a {} model, which runs as {}, not {}",
                path.display(),
                run.trajectory.method.model_kind().map_or("", |k| k.label()),
                run.trajectory.method,
                wanted
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        results.push(run);
    } else if let Some(m) = methods.iter().find(|m| m.is_learned()) {
        bail!("{m} needs a trained model: give it with --model FILE (see `psclab train`)");
    }
    if json {
        println!("{}", output::run_json(&results)?);
    } else {
        println!("{label}");
        print!("{}", output::run_table(&results));
    }
    Ok(())
}

fn run_method(
    method: Method,
    week: &Week,
    params: &BuildingParams,
    (mpc, profile): &(MpcSettings, Profile),
) -> Result<MethodRun> {
    let Some(mut controller) = model_free_controller(method, mpc, *profile) else {
        bail!("{method} needs a trained model: give it with --model FILE (see `psclab train`)");
    };
    let started = Instant::now();
    let trajectory =
        simulate_explained(week, params, controller.as_mut()).map_err(|e| match e {
            // Name the method themselves (`optimal: the week cannot be controlled: …`).
            SimError::Control { .. } | SimError::StorageTemperature { .. } => anyhow::Error::new(e),
            other => anyhow::Error::new(other).context(format!("method {method}")),
        })?;
    Ok(MethodRun {
        trajectory,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// PSC-ML with a model loaded from a file (every number of it is checked when it is read).
fn run_model(path: &std::path::Path, week: &Week, params: &BuildingParams) -> Result<MethodRun> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let model = psc_core::learning::TrainedModel::from_json(&text)
        .with_context(|| format!("{} is not a usable model", path.display()))?;
    let mut controller = PscMl::new(&model);
    let started = Instant::now();
    let trajectory = simulate_explained(week, params, &mut controller)?;
    Ok(MethodRun {
        trajectory,
        seconds: started.elapsed().as_secs_f64(),
    })
}

fn load_week(source: &WeekSource, data: &DataArgs) -> Result<(Week, Option<Cluster>, String)> {
    if let Some(path) = &source.csv {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        let name = path.display().to_string();
        let text = psc_core::import::decode_text(&bytes, &name)?;
        let imported = psc_core::import::parse_week_csv(text, &name, &Default::default())?;
        return Ok((imported.week, source.cluster, format!("week from {name}")));
    }
    let (Some(cluster), Some(w)) = (source.cluster, source.week) else {
        bail!("give --cluster, --building and --week, or --csv FILE");
    };
    let week = scenarios(data)?.week(cluster, source.building, w)?;
    let label = format!(
        "cluster {cluster} kWh/(m²·a), building {}, week {w}",
        source.building
    );
    Ok((week, Some(cluster), label))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_infeasible_week_is_said_once() {
        use psc_core::controller::ControlError;
        let err = anyhow::Error::new(SimError::Control {
            method: Method::Optimal,
            error: ControlError::Infeasible("the heating demand exceeds the heat pump".into()),
        });
        assert_eq!(
            format!("{err:#}"),
            "optimal: the week cannot be controlled: the heating demand exceeds the heat pump"
        );
    }
}
