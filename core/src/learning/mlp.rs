//! The multi-layer perceptron: trained with burn (ReLU, MSE, Adam, mini-batches), then exported into
//! plain `f32` matrices so that control — 336 predictions per week — runs without the tensor runtime.
//! Weights are initialised here from a seeded ChaCha8 stream (not burn's global RNG), so the same seed
//! gives the same model bit for bit, even when several trainings run in one process.

use super::dataset::{Dataset, Standardizer, shuffled_indices};
use super::features::{Features, N_FEATURES};
use super::{LearnError, Regressor, TrainOutcome, TrainedModel};
use burn::module::{Module, Param};
use burn::nn::{Linear, Relu};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// Hyperparameters; the defaults are the paper's best setting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MlpConfig {
    pub hidden_layers: usize,
    pub neurons: usize,
    pub batch_size: usize,
    pub learning_rate: f64,
    pub epochs: usize,
    /// Share of the rows used for training; the rest validates (and picks the best epoch).
    pub train_fraction: f64,
    /// Adam's ε (Keras' default, which the paper used).
    pub adam_epsilon: f64,
}

impl Default for MlpConfig {
    fn default() -> Self {
        Self {
            hidden_layers: 5,
            neurons: 50,
            batch_size: 30,
            learning_rate: 0.0018,
            epochs: 20,
            train_fraction: 0.7,
            adam_epsilon: 1e-7,
        }
    }
}

impl MlpConfig {
    pub fn validate(&self) -> Result<(), LearnError> {
        let bad = |what: &str| Err(LearnError::Config(format!("mlp: {what}")));
        if self.hidden_layers == 0 || self.hidden_layers > 64 {
            return bad("hidden_layers must be in 1..=64");
        }
        if self.neurons == 0 || self.neurons > 4096 {
            return bad("neurons must be in 1..=4096");
        }
        if self.batch_size == 0 {
            return bad("batch_size must be at least 1");
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad("learning_rate must be a positive number");
        }
        if self.epochs == 0 {
            return bad("epochs must be at least 1");
        }
        if !(self.train_fraction > 0.0 && self.train_fraction < 1.0) {
            return bad("train_fraction must be in (0, 1)");
        }
        if !(self.adam_epsilon > 0.0 && self.adam_epsilon.is_finite()) {
            return bad("adam_epsilon must be a positive number");
        }
        Ok(())
    }
}

/// One epoch's losses (MSE of the standardised label), reported to the progress callback.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// 1-based epoch number.
    pub epoch: usize,
    pub epochs: usize,
    /// Mean of the mini-batch losses during the epoch.
    pub train_loss: f64,
    pub validation_loss: f64,
}

/// The tensor backend of all training, the one place it is chosen: ndarray as the design card
/// says, or flex with the crate feature `flex` (burn recommends flex; the benchmark compares them).
#[cfg(not(feature = "flex"))]
#[allow(deprecated)] // burn-ndarray is deprecated in favour of flex
pub fn train_device() -> Device {
    Device::ndarray().autodiff()
}

/// Name of the backend [`train_device`] picks, for reports.
pub const BACKEND: &str = if cfg!(feature = "flex") {
    "flex"
} else {
    "ndarray"
};

/// The tensor backend of all training (crate feature `flex`).
#[cfg(feature = "flex")]
pub fn train_device() -> Device {
    Device::flex().autodiff()
}

/// A dense layer in plain Rust: `out = in · W + b`, `weight` row-major `[inputs][outputs]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DenseLayer {
    pub inputs: usize,
    pub outputs: usize,
    pub weight: Vec<f32>,
    pub bias: Vec<f32>,
}

impl DenseLayer {
    fn forward(&self, input: &[f32], out: &mut Vec<f32>, relu: bool) {
        out.clear();
        out.extend_from_slice(&self.bias);
        for (i, &v) in input.iter().enumerate() {
            let row = &self.weight[i * self.outputs..(i + 1) * self.outputs];
            for (o, w) in out.iter_mut().zip(row) {
                *o += v * w;
            }
        }
        if relu {
            for o in out.iter_mut() {
                *o = o.max(0.0);
            }
        }
    }
}

/// A trained MLP with its standardisation: takes raw features, returns a modulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpModel {
    pub config: MlpConfig,
    pub scaler: Standardizer,
    /// Hidden layers (ReLU) followed by the linear output layer.
    pub layers: Vec<DenseLayer>,
}

impl MlpModel {
    /// Every layer's weights and biases fit its sizes, the layers chain from the five features to
    /// one output, and every number is finite.
    pub fn check_shapes(&self) -> Result<(), String> {
        if self.layers.is_empty() {
            return Err("the network has no layers".into());
        }
        let mut inputs = N_FEATURES;
        for (k, l) in self.layers.iter().enumerate() {
            let n = k + 1;
            if l.inputs != inputs {
                return Err(format!(
                    "layer {n} takes {} inputs, expected {inputs}",
                    l.inputs
                ));
            }
            if l.weight.len() != l.inputs.saturating_mul(l.outputs) || l.bias.len() != l.outputs {
                return Err(format!(
                    "layer {n} ({} × {}) has {} weights and {} biases, expected {} and {}",
                    l.inputs,
                    l.outputs,
                    l.weight.len(),
                    l.bias.len(),
                    l.inputs.saturating_mul(l.outputs),
                    l.outputs
                ));
            }
            if l.weight.iter().chain(&l.bias).any(|v| !v.is_finite()) {
                return Err(format!(
                    "layer {n} has a weight that is not a finite number"
                ));
            }
            inputs = l.outputs;
        }
        if inputs != 1 {
            return Err(format!("the last layer has {inputs} outputs, expected 1"));
        }
        Ok(())
    }

    /// Network output in standardised label units.
    fn forward_standardised(&self, z: &[f32; N_FEATURES]) -> f32 {
        let mut a: Vec<f32> = z.to_vec();
        let mut b = Vec::with_capacity(self.config.neurons);
        let last = self.layers.len() - 1;
        for (k, layer) in self.layers.iter().enumerate() {
            layer.forward(&a, &mut b, k < last);
            std::mem::swap(&mut a, &mut b);
        }
        a[0]
    }

    fn standardised_inputs(&self, x: &Features) -> [f32; N_FEATURES] {
        let z = self.scaler.inputs(x);
        std::array::from_fn(|j| z[j] as f32)
    }
}

impl Regressor for MlpModel {
    fn kind(&self) -> crate::method::ModelKind {
        crate::method::ModelKind::Mlp
    }

    fn predict(&self, x: &Features) -> f64 {
        let z = self.forward_standardised(&self.standardised_inputs(x));
        self.scaler.label.invert(f64::from(z))
    }
}

/// The burn network; built from explicit weights so that initialisation is ours and seeded.
#[derive(Module, Debug)]
struct Net {
    layers: Vec<Linear>,
    act: Relu,
}

impl Net {
    fn from_layers(layers: &[DenseLayer], device: &Device) -> Self {
        let layers = layers
            .iter()
            .map(|l| Linear {
                weight: Param::from_tensor(Tensor::<2>::from_data(
                    TensorData::new(l.weight.clone(), [l.inputs, l.outputs]),
                    device,
                )),
                bias: Some(Param::from_tensor(Tensor::<1>::from_data(
                    TensorData::new(l.bias.clone(), [l.outputs]),
                    device,
                ))),
            })
            .collect();
        Self {
            layers,
            act: Relu::new(),
        }
    }

    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let last = self.layers.len() - 1;
        let mut h = x;
        for (k, layer) in self.layers.iter().enumerate() {
            h = layer.forward(h);
            if k < last {
                h = self.act.forward(h);
            }
        }
        h
    }

    fn export(&self) -> Result<Vec<DenseLayer>, LearnError> {
        self.layers
            .iter()
            .map(|l| {
                let w = l.weight.val();
                let [inputs, outputs] = w.dims();
                let weight = w
                    .into_data()
                    .try_to_vec::<f32>()
                    .map_err(|e| LearnError::Training(format!("{e:?}")))?;
                let bias = match &l.bias {
                    Some(b) => b
                        .val()
                        .into_data()
                        .try_to_vec::<f32>()
                        .map_err(|e| LearnError::Training(format!("{e:?}")))?,
                    None => vec![0.0; outputs],
                };
                Ok(DenseLayer {
                    inputs,
                    outputs,
                    weight,
                    bias,
                })
            })
            .collect()
    }
}

/// PyTorch's and burn's default: weights and biases uniform in ±1/√fan_in.
fn initial_layers(config: &MlpConfig, rng: &mut ChaCha8Rng) -> Vec<DenseLayer> {
    let mut sizes = vec![N_FEATURES];
    sizes.extend(std::iter::repeat_n(config.neurons, config.hidden_layers));
    sizes.push(1);
    sizes
        .windows(2)
        .map(|w| {
            let (inputs, outputs) = (w[0], w[1]);
            let bound = 1.0 / (inputs as f32).sqrt();
            let mut draw = |n: usize| -> Vec<f32> {
                (0..n)
                    .map(|_| rng.random_range(-bound..bound))
                    .collect::<Vec<f32>>()
            };
            DenseLayer {
                inputs,
                outputs,
                weight: draw(inputs * outputs),
                bias: draw(outputs),
            }
        })
        .collect()
}

fn standardised_mse(model: &MlpModel, data: &[([f32; N_FEATURES], f32)]) -> f64 {
    if data.is_empty() {
        return f64::NAN;
    }
    let se: f64 = data
        .iter()
        .map(|(z, y)| f64::from(model.forward_standardised(z) - y).powi(2))
        .sum();
    se / data.len() as f64
}

/// Trains from scratch: seeded split, standardisation on the training split, seeded initialisation
/// and per-epoch shuffles; keeps the weights of the epoch with the lowest validation loss.
/// `progress` is told each epoch's losses: `Continue` trains on, `Break` stops after that epoch.
pub fn train_mlp(
    config: &MlpConfig,
    data: &Dataset,
    seed: u64,
    progress: &mut dyn FnMut(&EpochReport) -> ControlFlow<()>,
) -> Result<TrainOutcome, LearnError> {
    config.validate()?;
    let (train, val) = data.split(config.train_fraction, seed)?;
    let scaler = Standardizer::fit(&train);
    let prepare = |d: &Dataset| -> Vec<([f32; N_FEATURES], f32)> {
        d.x.iter()
            .zip(&d.y)
            .map(|(x, &y)| {
                let z = scaler.inputs(x);
                (
                    std::array::from_fn(|j| z[j] as f32),
                    scaler.label.apply(y) as f32,
                )
            })
            .collect()
    };
    let (train_z, val_z) = (prepare(&train), prepare(&val));

    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6d6c_705f_696e_6974);
    let device = train_device();
    device.seed(seed);
    let mut net = Net::from_layers(&initial_layers(config, &mut rng), &device);
    let mut optim = AdamConfig::new()
        .with_epsilon(config.adam_epsilon as f32)
        .init();

    let mut current = MlpModel {
        config: config.clone(),
        scaler: scaler.clone(),
        layers: net.export()?,
    };
    let mut best: Option<(f64, usize, Vec<DenseLayer>)> = None;
    let mut epochs = Vec::with_capacity(config.epochs);
    let mut stopped_early = false;
    for epoch in 1..=config.epochs {
        let order = shuffled_indices(train_z.len(), rng.random());
        let mut loss_sum = 0.0;
        let mut batches = 0usize;
        for chunk in order.chunks(config.batch_size) {
            let mut xs = Vec::with_capacity(chunk.len() * N_FEATURES);
            let mut ys = Vec::with_capacity(chunk.len());
            for &i in chunk {
                xs.extend_from_slice(&train_z[i].0);
                ys.push(train_z[i].1);
            }
            let x = Tensor::<2>::from_data(TensorData::new(xs, [chunk.len(), N_FEATURES]), &device);
            let y = Tensor::<2>::from_data(TensorData::new(ys, [chunk.len(), 1]), &device);
            let diff = net.forward(x) - y;
            let loss = (diff.clone() * diff).mean();
            let value = f64::from(loss.clone().into_scalar::<f32>());
            if !value.is_finite() {
                return Err(LearnError::Training(format!(
                    "the loss became {value} in epoch {epoch}: lower the learning rate"
                )));
            }
            loss_sum += value;
            batches += 1;
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = optim.step(config.learning_rate, net, grads);
        }
        current.layers = net.export()?;
        let validation_loss = standardised_mse(&current, &val_z);
        let report = EpochReport {
            epoch,
            epochs: config.epochs,
            train_loss: loss_sum / batches.max(1) as f64,
            validation_loss,
        };
        if best.as_ref().is_none_or(|(l, _, _)| validation_loss < *l) {
            best = Some((validation_loss, epoch, current.layers.clone()));
        }
        let answer = progress(&report);
        epochs.push(report);
        if answer.is_break() && epoch < config.epochs {
            stopped_early = true;
            break;
        }
    }
    let (_, best_epoch, layers) =
        best.ok_or_else(|| LearnError::Training("no epoch was run".into()))?;
    current.layers = layers;
    let validation_mse = current.mse(&val);
    Ok(TrainOutcome {
        model: TrainedModel::Mlp(current),
        validation_mse,
        epochs,
        best_epoch: Some(best_epoch),
        stopped_early,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth known function of the five inputs.
    fn known(n: usize, seed: u64) -> Dataset {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x: Vec<Features> = (0..n)
            .map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0)))
            .collect();
        let y = x
            .iter()
            .map(|r| 0.5 + 0.3 * r[0] - 0.2 * r[3] * r[4] + 0.1 * r[1].abs())
            .collect();
        Dataset::new(x, y).unwrap()
    }

    fn small() -> MlpConfig {
        MlpConfig {
            hidden_layers: 2,
            neurons: 16,
            batch_size: 16,
            learning_rate: 0.01,
            epochs: 30,
            ..MlpConfig::default()
        }
    }

    #[test]
    fn learns_a_known_function() {
        let data = known(600, 1);
        let out = train_mlp(&small(), &data, 7, &mut |_| ControlFlow::Continue(())).unwrap();
        let variance = {
            let m = data.y.iter().sum::<f64>() / data.len() as f64;
            data.y.iter().map(|y| (y - m).powi(2)).sum::<f64>() / data.len() as f64
        };
        assert!(
            out.validation_mse < 0.1 * variance,
            "validation MSE {} vs label variance {variance}",
            out.validation_mse
        );
        assert_eq!(out.epochs.len(), 30);
        let first = out.epochs[0].validation_loss;
        let best = out
            .epochs
            .iter()
            .map(|e| e.validation_loss)
            .fold(f64::INFINITY, f64::min);
        assert!(best < 0.5 * first);
        // The kept weights are those of the best validation epoch.
        let best_epoch = out.best_epoch.unwrap();
        assert_eq!(out.epochs[best_epoch - 1].validation_loss, best);
    }

    #[test]
    fn same_seed_same_bits_other_seed_other_model() {
        let data = known(200, 2);
        let cfg = MlpConfig {
            epochs: 3,
            ..small()
        };
        let a = train_mlp(&cfg, &data, 11, &mut |_| ControlFlow::Continue(())).unwrap();
        let b = train_mlp(&cfg, &data, 11, &mut |_| ControlFlow::Continue(())).unwrap();
        let (TrainedModel::Mlp(ma), TrainedModel::Mlp(mb)) = (&a.model, &b.model) else {
            panic!("two MLPs")
        };
        let bits = |m: &MlpModel| -> Vec<u32> {
            m.layers
                .iter()
                .flat_map(|l| l.weight.iter().chain(&l.bias).map(|w| w.to_bits()))
                .collect()
        };
        assert_eq!(bits(ma), bits(mb));
        assert_eq!(a.epochs, b.epochs);
        let c = train_mlp(&cfg, &data, 12, &mut |_| ControlFlow::Continue(())).unwrap();
        assert_ne!(a.model.to_json().unwrap(), c.model.to_json().unwrap());
    }

    #[test]
    fn progress_is_reported_per_epoch_and_can_stop() {
        let data = known(100, 3);
        let mut seen = Vec::new();
        let out = train_mlp(&small(), &data, 1, &mut |r| {
            seen.push(r.epoch);
            if r.epoch == 4 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
        assert_eq!(seen, vec![1, 2, 3, 4]);
        assert!(out.stopped_early);
        assert_eq!(out.epochs.len(), 4);
    }

    #[test]
    fn plain_inference_matches_burn() {
        let data = known(50, 4);
        let cfg = MlpConfig {
            epochs: 2,
            ..small()
        };
        let out = train_mlp(&cfg, &data, 5, &mut |_| ControlFlow::Continue(())).unwrap();
        let TrainedModel::Mlp(m) = out.model else {
            panic!("an MLP")
        };
        let device = train_device();
        let net = Net::from_layers(&m.layers, &device);
        let zs: Vec<[f32; N_FEATURES]> = data.x.iter().map(|x| m.standardised_inputs(x)).collect();
        let flat: Vec<f32> = zs.iter().flatten().copied().collect();
        let burn_out = net
            .forward(Tensor::<2>::from_data(
                TensorData::new(flat, [zs.len(), N_FEATURES]),
                &device,
            ))
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        for (z, b) in zs.iter().zip(burn_out) {
            assert!((m.forward_standardised(z) - b).abs() < 1e-4);
        }
    }

    #[test]
    fn bad_configs_are_rejected() {
        let data = known(20, 5);
        for cfg in [
            MlpConfig {
                hidden_layers: 0,
                ..MlpConfig::default()
            },
            MlpConfig {
                batch_size: 0,
                ..MlpConfig::default()
            },
            MlpConfig {
                learning_rate: -1.0,
                ..MlpConfig::default()
            },
            MlpConfig {
                epochs: 0,
                ..MlpConfig::default()
            },
        ] {
            assert!(matches!(
                train_mlp(&cfg, &data, 0, &mut |_| ControlFlow::Continue(())),
                Err(LearnError::Config(_))
            ));
        }
    }
}
