//! Named experiments: the paper's Table 2 and Figures 1–4 at full scale, and small versions of each
//! that finish in seconds (`smoke` shows the whole pipeline in under a minute natively).

use super::config::{ExperimentConfig, MlpVariant};
use super::variants::CALIBRATED;
use crate::building::Cluster;
use crate::learning::{BoostingConfig, ForestConfig, MlpConfig};
use crate::method::Method;
use crate::scenario::{EVALUATION_BUILDINGS, HEATING_WEEKS, PriceYear};

/// `(name, what it reproduces)` for every preset.
pub const PRESETS: [(&str, &str); 25] = [
    (
        "smoke",
        "every method on 2 buildings × 1 week of the 25 kWh cluster, tiny models",
    ),
    (
        "table2",
        "Table 2: 50 kWh cluster, 20 buildings × 20 weeks × 3 runs",
    ),
    (
        "figure1-mpc",
        "Figure 1's weeks and buildings with model-predictive control (day-ahead) beside the reference methods",
    ),
    (
        "figure1-mpc-small",
        "figure1-mpc in small: 3 clusters × 2 buildings × 2 weeks",
    ),
    (
        "sweep",
        "conventional control and PSC on every evaluation building × heating week of all clusters",
    ),
    (
        "table2-calibrated",
        "Table 2 under the calibrated scenario: each week's prices scaled to 32 ct/kWh, 1,500 kWh household electricity per flat (docs/fidelity.md)",
    ),
    (
        "table2-small",
        "Table 2 in small: 3 buildings × 3 weeks, 1 run",
    ),
    (
        "figure1",
        "Figure 1: 3 clusters × 20 buildings × 20 weeks × 3 runs",
    ),
    (
        "figure1-calibrated",
        "Figure 1 under the calibrated scenario of table2-calibrated",
    ),
    (
        "figure1-small",
        "Figure 1 in small: 3 clusters × 2 buildings × 2 weeks",
    ),
    (
        "figure1-2015",
        "Figure 1 on the day-ahead prices of 2015 (the price-year study)",
    ),
    (
        "figure1-2018",
        "Figure 1 on the day-ahead prices of 2018 (the price-year study)",
    ),
    (
        "figure1-2022",
        "Figure 1 on the day-ahead prices of 2022 (the price-year study)",
    ),
    (
        "figure1-2023",
        "Figure 1 on the day-ahead prices of 2023 (the price-year study)",
    ),
    (
        "figure1-2024",
        "Figure 1 on the day-ahead prices of 2024 (the price-year study)",
    ),
    (
        "figure2",
        "Figure 2: MLP vs random forest vs gradient boosting, 6 buildings per cluster, 20 weeks",
    ),
    (
        "figure2-small",
        "Figure 2 in small: 3 clusters × 2 buildings × 2 weeks",
    ),
    (
        "figure3",
        "Figure 3: MLP hyperparameter study on one 25 kWh building, 20 weeks",
    ),
    ("figure3-small", "Figure 3 in small: 3 variants × 2 weeks"),
    (
        "figure4",
        "Figure 4: training and validation loss per epoch for three weeks of a 25 kWh building",
    ),
    (
        "figure4-small",
        "Figure 4 in small: 10 epochs, 5 training weeks",
    ),
    (
        "generalisation",
        "training on building 0 vs on each building itself, 3 clusters × 20 buildings × 20 weeks",
    ),
    (
        "generalisation-small",
        "generalisation in small: 3 clusters × 2 buildings × 2 weeks",
    ),
    (
        "dagger",
        "PSC-ANN trained with DAgger beside behaviour cloning: 3 clusters × 20 buildings × 20 weeks × 3 runs",
    ),
    (
        "dagger-small",
        "dagger in small: 3 clusters × 2 buildings × 2 weeks, small models",
    ),
];

fn all_buildings() -> Vec<usize> {
    (1..=EVALUATION_BUILDINGS).collect()
}

fn quick_models(config: &mut ExperimentConfig, epochs: usize) {
    config.mlp.epochs = epochs;
    config.forest = ForestConfig {
        trees: 30,
        ..ForestConfig::default()
    };
    config.boosting = BoostingConfig {
        trees: 50,
        ..BoostingConfig::default()
    };
}

/// One-at-a-time variations around the paper's best setting (5 × 50, batch 30, lr 0.0018).
fn figure3_grid() -> Vec<MlpVariant> {
    let base = MlpConfig::default();
    let mut grid = vec![MlpVariant {
        label: "best (5×50, batch 30, lr 0.0018)".into(),
        mlp: base.clone(),
    }];
    for batch in [10, 100] {
        grid.push(MlpVariant {
            label: format!("batch {batch}"),
            mlp: MlpConfig {
                batch_size: batch,
                ..base.clone()
            },
        });
    }
    for lr in [0.0005, 0.005] {
        grid.push(MlpVariant {
            label: format!("lr {lr}"),
            mlp: MlpConfig {
                learning_rate: lr,
                ..base.clone()
            },
        });
    }
    for neurons in [20, 100] {
        grid.push(MlpVariant {
            label: format!("{neurons} neurons"),
            mlp: MlpConfig {
                neurons,
                ..base.clone()
            },
        });
    }
    for layers in [2, 8] {
        grid.push(MlpVariant {
            label: format!("{layers} layers"),
            mlp: MlpConfig {
                hidden_layers: layers,
                ..base.clone()
            },
        });
    }
    grid
}

/// Figure 1's methods and PSC-ANN trained with DAgger.
impl ExperimentConfig {
    /// The same experiment under another name (a preset made from another).
    fn renamed(self, name: &str) -> Self {
        Self {
            name: name.to_string(),
            ..self
        }
    }
}

fn dagger_methods() -> Vec<Method> {
    vec![
        Method::Optimal,
        Method::Conventional,
        Method::Psc,
        Method::PSC_ANN,
        Method::PSC_ANN_DAGGER,
    ]
}

/// The preset of that name, or `None`.
pub fn preset(name: &str) -> Option<ExperimentConfig> {
    let base = ExperimentConfig {
        name: name.to_string(),
        ..ExperimentConfig::default()
    };
    let config = match name {
        "smoke" => {
            let mut c = ExperimentConfig {
                clusters: vec![Cluster::C25],
                evaluation_buildings: vec![1, 2],
                test_weeks: vec![2],
                training_weeks: 3,
                runs: 1,
                methods: Method::PAPER.to_vec(),
                ..base
            };
            quick_models(&mut c, 5);
            c
        }
        "table2" => base,
        "table2-calibrated" | "figure1-calibrated" => {
            let mut c = preset(name.trim_end_matches("-calibrated"))?.renamed(name);
            CALIBRATED.apply(&mut c.scenario);
            c
        }
        "figure1-mpc" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            methods: vec![
                Method::Optimal,
                Method::Conventional,
                Method::Psc,
                Method::Mpc,
            ],
            ..base
        },
        "figure1-mpc-small" => ExperimentConfig {
            methods: vec![
                Method::Optimal,
                Method::Conventional,
                Method::Psc,
                Method::Mpc,
            ],
            ..preset("figure1-small")?
        }
        .renamed(name),
        "sweep" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            test_weeks: HEATING_WEEKS.to_vec(),
            runs: 1,
            methods: vec![Method::Conventional, Method::Psc],
            ..base
        },
        "table2-small" => {
            let mut c = ExperimentConfig {
                evaluation_buildings: vec![1, 2, 3],
                test_weeks: vec![2, 6, 42],
                training_weeks: 5,
                runs: 1,
                ..base
            };
            quick_models(&mut c, 10);
            c
        }
        "figure1" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            ..base
        },
        "figure1-small" => {
            let mut c = ExperimentConfig {
                clusters: Cluster::ALL.to_vec(),
                evaluation_buildings: vec![1, 2],
                test_weeks: vec![3, 44],
                training_weeks: 5,
                runs: 1,
                ..base
            };
            quick_models(&mut c, 10);
            c
        }
        "figure2" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            evaluation_buildings: (1..=6).collect(),
            runs: 1,
            methods: Method::PAPER.to_vec(),
            ..base
        },
        "figure2-small" => {
            let mut c = ExperimentConfig {
                clusters: Cluster::ALL.to_vec(),
                evaluation_buildings: vec![1, 2],
                test_weeks: vec![3, 44],
                training_weeks: 5,
                runs: 1,
                methods: Method::PAPER.to_vec(),
                ..base
            };
            quick_models(&mut c, 10);
            c
        }
        "figure3" => ExperimentConfig {
            clusters: vec![Cluster::C25],
            evaluation_buildings: vec![1],
            runs: 1,
            methods: vec![Method::Conventional, Method::PSC_ANN],
            mlp_variants: figure3_grid(),
            ..base
        },
        "figure3-small" => ExperimentConfig {
            clusters: vec![Cluster::C25],
            evaluation_buildings: vec![1],
            test_weeks: vec![3, 44],
            training_weeks: 5,
            runs: 1,
            methods: vec![Method::Conventional, Method::PSC_ANN],
            mlp_variants: figure3_grid()
                .into_iter()
                .take(3)
                .map(|mut v| {
                    v.mlp.epochs = 10;
                    v
                })
                .collect(),
            ..base
        },
        "figure4" => ExperimentConfig {
            clusters: vec![Cluster::C25],
            evaluation_buildings: vec![1],
            test_weeks: vec![2, 8, 44],
            runs: 1,
            methods: vec![Method::Conventional, Method::PSC_ANN],
            ..base
        },
        "figure4-small" => ExperimentConfig {
            clusters: vec![Cluster::C25],
            evaluation_buildings: vec![1],
            test_weeks: vec![2, 8, 44],
            training_weeks: 5,
            runs: 1,
            methods: vec![Method::Conventional, Method::PSC_ANN],
            mlp: MlpConfig {
                epochs: 10,
                ..MlpConfig::default()
            },
            ..base
        },
        "generalisation" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            evaluation_buildings: all_buildings(),
            runs: 1,
            self_training: true,
            methods: vec![Method::Conventional, Method::Psc, Method::PSC_ANN],
            ..base
        },
        "generalisation-small" => {
            let mut c = ExperimentConfig {
                clusters: Cluster::ALL.to_vec(),
                evaluation_buildings: vec![1, 2],
                test_weeks: vec![3, 44],
                training_weeks: 5,
                runs: 1,
                self_training: true,
                methods: vec![Method::Conventional, Method::Psc, Method::PSC_ANN],
                ..base
            };
            quick_models(&mut c, 10);
            c
        }
        "dagger" => ExperimentConfig {
            clusters: Cluster::ALL.to_vec(),
            methods: dagger_methods(),
            ..base
        },
        "dagger-small" => ExperimentConfig {
            methods: dagger_methods(),
            ..preset("figure1-small")?
        }
        .renamed(name),
        other => {
            // The price-year study: Figure 1 on another year's prices (`figure1` is 2021).
            let year: PriceYear = other.strip_prefix("figure1-")?.parse().ok()?;
            if year == PriceYear::default() || !preset_names().any(|n| n == other) {
                return None;
            }
            let mut c = preset("figure1")?;
            c.name = other.to_string();
            c.scenario.price_year = year;
            c
        }
    };
    Some(config)
}

/// Every preset name, in the order of [`PRESETS`].
pub fn preset_names() -> impl Iterator<Item = &'static str> {
    PRESETS.iter().map(|(n, _)| *n)
}
