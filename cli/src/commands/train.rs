//! `psclab train`: what the app's Train page does, on the command line. Solves the training weeks
//! optimally, trains a model on the expert's schedules and writes the same model JSON the app
//! downloads (`psc_core::learning::TrainedModel`), which `psclab run --model` and the app both load.

use crate::args::{DataArgs, building_params, read_json, scenarios};
use anyhow::{Context, Result, bail};
use clap::Args;
use psc_core::controller::OptimalControl;
use psc_core::imitation::expert_week;
use psc_core::learning::{BoostingConfig, Dataset, ForestConfig, ModelConfig, train};
use psc_core::{BuildingParams, Cluster, ModelKind, Week};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct TrainArgs {
    /// Cluster 25, 50 or 80.
    #[arg(long)]
    pub cluster: Cluster,
    /// Training weeks (heating weeks 1–12, 39–52), comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub weeks: Vec<u32>,
    /// The building whose optimal schedules are imitated (0 = the training building).
    #[arg(long, default_value_t = 0)]
    pub building: usize,
    /// mlp (PSC-ANN; the paper's best setting by default), forest (PSC-RF) or boosting (PSC-GBDT).
    #[arg(long, default_value = "mlp")]
    pub model: ModelKind,
    /// The model's hyperparameters as JSON (`{"kind": "mlp", "epochs": 10, …}`, the form of
    /// experiment configs); the flags below override single values.
    #[arg(long)]
    pub model_config: Option<PathBuf>,
    /// MLP: epochs.
    #[arg(long)]
    pub epochs: Option<usize>,
    /// MLP: hidden layers.
    #[arg(long)]
    pub hidden_layers: Option<usize>,
    /// MLP: neurons per hidden layer.
    #[arg(long)]
    pub neurons: Option<usize>,
    /// MLP: batch size.
    #[arg(long)]
    pub batch_size: Option<usize>,
    /// MLP: Adam's learning rate.
    #[arg(long)]
    pub learning_rate: Option<f64>,
    /// Forest and boosting: number of trees.
    #[arg(long)]
    pub trees: Option<usize>,
    /// Seed of the 70/30 split, the shuffles and the initial weights.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where to write the model JSON.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub data: DataArgs,
}

/// The model configuration from the kind, the optional JSON and the flags.
fn model_config(args: &TrainArgs) -> Result<ModelConfig> {
    let mut config = match &args.model_config {
        Some(path) => read_json(path)?,
        None => ModelConfig::default_for(args.model),
    };
    let mlp_flags = [
        args.epochs,
        args.hidden_layers,
        args.neurons,
        args.batch_size,
    ]
    .iter()
    .any(Option::is_some)
        || args.learning_rate.is_some();
    match &mut config {
        ModelConfig::Mlp(c) => {
            if args.trees.is_some() {
                bail!("--trees is for the tree models, not the MLP");
            }
            c.epochs = args.epochs.unwrap_or(c.epochs);
            c.hidden_layers = args.hidden_layers.unwrap_or(c.hidden_layers);
            c.neurons = args.neurons.unwrap_or(c.neurons);
            c.batch_size = args.batch_size.unwrap_or(c.batch_size);
            c.learning_rate = args.learning_rate.unwrap_or(c.learning_rate);
        }
        ModelConfig::Forest(ForestConfig { trees, .. })
        | ModelConfig::Boosting(BoostingConfig { trees, .. }) => {
            if mlp_flags {
                bail!(
                    "--epochs, --hidden-layers, --neurons, --batch-size and --learning-rate are for the MLP"
                );
            }
            *trees = args.trees.unwrap_or(*trees);
        }
    }
    Ok(config)
}

pub fn run(args: TrainArgs) -> Result<()> {
    let started = Instant::now();
    let config = model_config(&args)?;
    let cluster = args.cluster;
    let set = scenarios(&args.data)?;
    let params: BuildingParams = building_params(&args.data, Some(cluster))?;
    let weeks: Vec<Week> = args
        .weeks
        .iter()
        .map(|&w| {
            set.week(cluster, args.building, w)
                .with_context(|| format!("training week {w}"))
        })
        .collect::<Result<_>>()?;
    eprintln!(
        "solving {} training weeks of cluster {cluster}, building {} optimally",
        weeks.len(),
        args.building
    );
    let mut data = Dataset::default();
    for week in &weeks {
        data.extend(expert_week(week, &params, &mut OptimalControl::default())?.0);
    }
    eprintln!("training on {} rows", data.len());
    let outcome = train(&config, &data, args.seed, &mut |e| {
        eprintln!(
            "epoch {}: training loss {:.4}, validation loss {:.4}",
            e.epoch, e.train_loss, e.validation_loss
        );
        ControlFlow::Continue(())
    })?;
    std::fs::write(&args.out, outcome.model.to_json()?)
        .with_context(|| format!("writing {}", args.out.display()))?;
    println!(
        "{} model on {} rows, validation MSE {:.5}{}, {:.1} s → {}",
        config_kind(&config),
        data.len(),
        outcome.validation_mse,
        outcome
            .best_epoch
            .map_or(String::new(), |e| format!(" (best epoch {e})")),
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}

fn config_kind(config: &ModelConfig) -> &'static str {
    match config {
        ModelConfig::Mlp(_) => "mlp",
        ModelConfig::Forest(_) => "forest",
        ModelConfig::Boosting(_) => "boosting",
    }
}
