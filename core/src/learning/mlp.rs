//! The multi-layer perceptron: trained on burn's tensor backend (ReLU, MSE, Adam, mini-batches);
//! control — 336 predictions per week — runs on the same weights as plain `f32` matrices, without
//! the tensor runtime. At batch 30 the cost per step was burn's overhead, not arithmetic, so training runs on
//! burn's plain backend with a backward pass written out for this architecture and one fused Adam
//! pass per weight vector, without an autodiff graph per mini-batch (the same models as burn's
//! autodiff and `Adam` bit for bit on the `table2` preset, in less than half the time). Weights are
//! initialised here from a seeded ChaCha8 stream (not burn's global RNG), so the same seed gives the
//! same model bit for bit, even when several trainings run in one process.

use super::dataset::{Dataset, Standardizer, shuffled_indices};
use super::features::{Features, N_FEATURES};
use super::{LearnError, Regressor, TrainOutcome, TrainedModel};
use burn::backend::TensorData;
use burn::backend::ops::{ActivationOps, FloatTensorOps};
use burn::backend::tensor::FloatTensor;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// Hyperparameters; the defaults are the paper's best setting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MlpConfig {
    /// Hidden layers, ReLU each (5).
    pub hidden_layers: usize,
    /// Neurons per hidden layer (50).
    pub neurons: usize,
    /// Rows per mini-batch (30).
    pub batch_size: usize,
    /// Adam's learning rate (0.0018).
    pub learning_rate: f64,
    /// Passes over the training rows (20); the weights of the best epoch are kept.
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
    /// Rejects settings the MLP cannot be trained with.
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

/// What an epoch's losses measure, in the words every report uses: the MSE of the standardised
/// label (the modulation less its mean, over its standard deviation), so not a model's validation
/// MSE in modulation².
pub const LOSS_UNIT: &str = "standardised MSE";

/// One epoch's losses (in [`LOSS_UNIT`]), reported to the progress callback.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// 1-based epoch number.
    pub epoch: usize,
    /// Epochs of the whole training, for progress reports.
    pub epochs: usize,
    /// Mean of the mini-batch losses during the epoch.
    pub train_loss: f64,
    /// Loss on the validation split after the epoch.
    pub validation_loss: f64,
}

/// The tensor backend of all training, the one place it is chosen: ndarray as the design card
/// says, or flex with the crate feature `flex` (burn recommends flex; the benchmark compares them).
/// Training calls the backend's own operations rather than burn's `Tensor`, whose dispatch layer
/// links every operation for every element type and quantisation scheme into the worker's wasm
/// (1.4 MB of its 3 MB) for the dozen float operations a training step needs.
#[cfg(not(feature = "flex"))]
#[allow(deprecated)] // burn-ndarray is deprecated in favour of flex
type TrainBackend = burn::backend::NdArray;

/// The tensor backend of all training (crate feature `flex`).
#[cfg(feature = "flex")]
type TrainBackend = burn::backend::Flex;

/// Name of the backend training runs on (chosen in one place, `TrainBackend`), for reports.
pub const BACKEND: &str = if cfg!(feature = "flex") {
    "flex"
} else {
    "ndarray"
};

/// A float matrix of the training backend.
type Matrix = FloatTensor<TrainBackend>;

fn matrix(values: Vec<f32>, rows: usize, columns: usize) -> Matrix {
    TrainBackend::float_from_data(
        TensorData::new(values, [rows, columns]),
        &Default::default(),
    )
}

fn matmul(a: &Matrix, b: &Matrix) -> Matrix {
    TrainBackend::float_matmul(a.clone(), b.clone())
}

fn transposed(a: &Matrix) -> Matrix {
    TrainBackend::float_transpose(a.clone())
}

/// The backend's values as a vector; the CPU backends answer at once, so one poll reads them.
fn to_vec(t: Matrix) -> Result<Vec<f32>, LearnError> {
    let mut read = std::pin::pin!(TrainBackend::float_into_data(t));
    let mut context = std::task::Context::from_waker(std::task::Waker::noop());
    match read.as_mut().poll(&mut context) {
        std::task::Poll::Ready(Ok(data)) => data
            .try_into_vec::<f32>()
            .map_err(|e| LearnError::Training(format!("{e:?}"))),
        std::task::Poll::Ready(Err(e)) => Err(LearnError::Training(format!("{e:?}"))),
        std::task::Poll::Pending => Err(LearnError::Training(
            "the tensor backend did not return its values at once".into(),
        )),
    }
}

/// Mean of `(out − y)²` over all entries.
fn mean_square(diff: &Matrix) -> Result<f64, LearnError> {
    let square = TrainBackend::float_mul(diff.clone(), diff.clone());
    let mean = to_vec(TrainBackend::float_mean(square))?;
    mean.first()
        .map(|&m| f64::from(m))
        .ok_or_else(|| LearnError::Training("the mean of an empty batch".into()))
}

/// A dense layer in plain Rust: `out = in · W + b`, `weight` row-major `[inputs][outputs]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DenseLayer {
    /// Inputs of the layer (5 features for the first).
    pub inputs: usize,
    /// Outputs of the layer (neurons, 1 for the output layer).
    pub outputs: usize,
    /// Weights, `inputs × outputs`, row-major.
    pub weight: Vec<f32>,
    /// One bias per output.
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

/// `1 number`, `7 numbers`: how long a list of the file is.
fn numbers(n: usize) -> String {
    format!("{n} number{}", if n == 1 { "" } else { "s" })
}

/// A trained MLP with its standardisation: takes raw features, returns a modulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpModel {
    /// The hyperparameters it was trained with.
    pub config: MlpConfig,
    /// The standardisation of inputs and label, fitted on the training split.
    pub scaler: Standardizer,
    /// Hidden layers (ReLU) followed by the linear output layer.
    pub layers: Vec<DenseLayer>,
}

impl MlpModel {
    /// Every number of the model is usable, or the first that is not, named by its path in the
    /// model file: the scaler's means are finite and its standard deviations finite and above 0
    /// (the inputs are divided by them, the label's turns every output back into a modulation),
    /// every layer's weights and biases fit its sizes and are finite, and the layers chain from
    /// the five features to one output.
    pub fn check(&self) -> Result<(), LearnError> {
        let bad = |field: String, value: String, problem: &str| LearnError::ModelField {
            field,
            value: Some(value),
            problem: problem.into(),
        };
        let scales = self
            .scaler
            .inputs
            .iter()
            .enumerate()
            .map(|(j, s)| (format!("scaler.inputs[{j}]"), s))
            .chain([("scaler.label".to_string(), &self.scaler.label)]);
        for (path, scale) in scales {
            if !scale.mean.is_finite() {
                return Err(bad(
                    format!("{path}.mean"),
                    scale.mean.to_string(),
                    "a mean must be a finite number",
                ));
            }
            if !(scale.std.is_finite() && scale.std > 0.0) {
                return Err(bad(
                    format!("{path}.std"),
                    scale.std.to_string(),
                    "a standard deviation must be a finite number > 0",
                ));
            }
        }
        if self.layers.is_empty() {
            return Err(bad(
                "layers".into(),
                "[]".into(),
                "the network needs at least one layer",
            ));
        }
        let mut inputs = N_FEATURES;
        for (k, l) in self.layers.iter().enumerate() {
            let path = format!("layers[{k}]");
            if l.inputs != inputs {
                let what = if k == 0 {
                    format!("the first layer takes the {N_FEATURES} features")
                } else {
                    format!("layer {k} has {inputs} outputs")
                };
                return Err(bad(
                    format!("{path}.inputs"),
                    l.inputs.to_string(),
                    &format!("{what}, so expected {inputs}"),
                ));
            }
            if l.outputs == 0 {
                return Err(bad(
                    format!("{path}.outputs"),
                    "0".into(),
                    "a layer needs at least one output",
                ));
            }
            let weights = l.inputs.saturating_mul(l.outputs);
            if l.weight.len() != weights {
                return Err(bad(
                    format!("{path}.weight"),
                    numbers(l.weight.len()),
                    &format!(
                        "a layer of {} inputs × {} outputs has {weights} weights",
                        l.inputs, l.outputs
                    ),
                ));
            }
            if l.bias.len() != l.outputs {
                return Err(bad(
                    format!("{path}.bias"),
                    numbers(l.bias.len()),
                    &format!("a layer of {} outputs has {} biases", l.outputs, l.outputs),
                ));
            }
            for (name, values) in [("weight", &l.weight), ("bias", &l.bias)] {
                if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                    return Err(bad(
                        format!("{path}.{name}[{i}]"),
                        values[i].to_string(),
                        &format!(
                            "a {name} must be a finite number (as a 32-bit float: at most 3.4e38)"
                        ),
                    ));
                }
            }
            inputs = l.outputs;
        }
        if inputs != 1 {
            return Err(bad(
                format!("layers[{}].outputs", self.layers.len() - 1),
                inputs.to_string(),
                "the last layer gives the modulation, so expected 1",
            ));
        }
        Ok(())
    }

    /// Network output in standardised label units.
    fn forward_standardised(&self, z: &[f32; N_FEATURES]) -> f32 {
        let mut a: Vec<f32> = z.to_vec();
        // Sized by the layers, not by the configuration (a file could say anything there).
        let widest = self.layers.iter().map(|l| l.outputs).max().unwrap_or(1);
        let mut b = Vec::with_capacity(widest);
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

/// One training step's network on burn's plain (non-autodiff) backend: the forward pass keeps
/// every layer's input, and the backward pass is written out for this one architecture (dense
/// layers, ReLU, MSE). An autodiff graph per mini-batch of 30 rows cost more than its arithmetic.
struct Step {
    /// Each layer's weight `[inputs, outputs]` and bias `[1, outputs]`.
    params: Vec<(Matrix, Matrix)>,
}

/// What the backward pass hands to the optimizer: the mean loss of the batch and, per layer, the
/// gradients of weight and bias in [`DenseLayer`]'s layout.
struct Gradients {
    loss: f64,
    layers: Vec<(Vec<f32>, Vec<f32>)>,
}

impl Step {
    fn new(layers: &[DenseLayer]) -> Self {
        let params = layers
            .iter()
            .map(|l| {
                (
                    matrix(l.weight.clone(), l.inputs, l.outputs),
                    matrix(l.bias.clone(), 1, l.outputs),
                )
            })
            .collect();
        Self { params }
    }

    /// The network's output and the input of every layer (the ReLU outputs after the first).
    fn forward(&self, x: Matrix) -> (Matrix, Vec<Matrix>) {
        let last = self.params.len() - 1;
        let mut inputs = Vec::with_capacity(self.params.len());
        let mut h = x;
        for (k, (w, b)) in self.params.iter().enumerate() {
            let z = TrainBackend::float_add(matmul(&h, w), b.clone());
            inputs.push(h);
            h = if k < last { TrainBackend::relu(z) } else { z };
        }
        (h, inputs)
    }

    /// Loss `mean((out − y)²)` and its gradients by the chain rule, last layer first. Bias
    /// gradients are column sums, taken as a product with a row of ones (burn's `sum_dim` costs
    /// several times as much at these sizes), and the ReLU's gate is a product with the sign of
    /// its output (0 or 1), cheaper than a comparison and a masked fill.
    fn gradients(&self, x: Matrix, y: Matrix, rows: usize) -> Result<Gradients, LearnError> {
        let ones = matrix(vec![1.0; rows], 1, rows);
        let (out, inputs) = self.forward(x);
        let diff = TrainBackend::float_sub(out, y);
        let loss = mean_square(&diff)?;
        let mut grad = TrainBackend::float_mul_scalar(diff, (2.0 / rows as f32).into());
        let mut layers = Vec::with_capacity(self.params.len());
        for (k, ((w, _), input)) in self.params.iter().zip(inputs).enumerate().rev() {
            let grad_w = matmul(&transposed(&input), &grad);
            let grad_b = matmul(&ones, &grad);
            if k > 0 {
                grad = TrainBackend::float_mul(
                    matmul(&grad, &transposed(w)),
                    TrainBackend::float_sign(input),
                );
            }
            layers.push((to_vec(grad_w)?, to_vec(grad_b)?));
        }
        layers.reverse();
        Ok(Gradients { loss, layers })
    }

    /// Mean squared error of the network on `(x, y)`, one batched pass.
    fn loss(&self, x: Matrix, y: &Matrix) -> Result<f64, LearnError> {
        mean_square(&TrainBackend::float_sub(self.forward(x).0, y.clone()))
    }
}

/// Adam as burn's `AdamConfig` computes it (β₁ 0.9, β₂ 0.999, bias correction folded into the step),
/// one fused pass over each weight vector instead of ten tensor operations per parameter.
struct Adam {
    learning_rate: f32,
    epsilon: f32,
    steps: i32,
    /// First and second moments, one pair of vectors per weight matrix and per bias vector.
    moments: Vec<(Vec<f32>, Vec<f32>)>,
}

impl Adam {
    const BETA_1: f32 = 0.9;
    const BETA_2: f32 = 0.999;

    fn new(config: &MlpConfig, layers: &[DenseLayer]) -> Self {
        let moments = layers
            .iter()
            .flat_map(|l| [l.weight.len(), l.bias.len()])
            .map(|n| (vec![0.0; n], vec![0.0; n]))
            .collect();
        Self {
            learning_rate: config.learning_rate as f32,
            epsilon: config.adam_epsilon as f32,
            steps: 0,
            moments,
        }
    }

    fn step(&mut self, layers: &mut [DenseLayer], grads: &Gradients) {
        self.steps += 1;
        let (b1, b2) = (Self::BETA_1, Self::BETA_2);
        let correction_2 = (1.0 - b2.powi(self.steps)).sqrt();
        let factor = correction_2 / (1.0 - b1.powi(self.steps));
        let epsilon = self.epsilon * correction_2;
        let lr = self.learning_rate;
        let params = layers
            .iter_mut()
            .zip(&grads.layers)
            .flat_map(|(l, (gw, gb))| [(&mut l.weight, gw), (&mut l.bias, gb)]);
        for ((param, grad), (m, v)) in params.zip(&mut self.moments) {
            for (((p, &g), m), v) in param.iter_mut().zip(grad).zip(m).zip(v) {
                *m = *m * b1 + g * (1.0 - b1);
                *v = *v * b2 + g * g * (1.0 - b2);
                *p -= (*m * factor) / (v.sqrt() + epsilon) * lr;
            }
        }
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

/// Standardised rows (inputs, label) as the matrices `x` `[rows, N_FEATURES]` and `y` `[rows, 1]`.
fn matrices<'a>(
    rows: impl ExactSizeIterator<Item = &'a ([f32; N_FEATURES], f32)>,
) -> (Matrix, Matrix) {
    let n = rows.len();
    let mut xs = Vec::with_capacity(n * N_FEATURES);
    let mut ys = Vec::with_capacity(n);
    for (x, y) in rows {
        xs.extend_from_slice(x);
        ys.push(*y);
    }
    (matrix(xs, n, N_FEATURES), matrix(ys, n, 1))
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
    let (val_x, val_y) = matrices(val_z.iter());
    let mut current = MlpModel {
        config: config.clone(),
        scaler: scaler.clone(),
        layers: initial_layers(config, &mut rng),
    };
    let mut adam = Adam::new(config, &current.layers);
    let mut best: Option<(f64, usize, Vec<DenseLayer>)> = None;
    let mut epochs = Vec::with_capacity(config.epochs);
    let mut stopped_early = false;
    for epoch in 1..=config.epochs {
        let order = shuffled_indices(train_z.len(), rng.random());
        let mut loss_sum = 0.0;
        let mut batches = 0usize;
        for chunk in order.chunks(config.batch_size) {
            let (x, y) = matrices(chunk.iter().map(|&i| &train_z[i]));
            let grads = Step::new(&current.layers).gradients(x, y, chunk.len())?;
            if !grads.loss.is_finite() {
                return Err(LearnError::Training(format!(
                    "the loss became {} in epoch {epoch}: lower the learning rate",
                    grads.loss
                )));
            }
            loss_sum += grads.loss;
            batches += 1;
            adam.step(&mut current.layers, &grads);
        }
        let validation_loss = Step::new(&current.layers).loss(val_x.clone(), &val_y)?;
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
        let zs: Vec<[f32; N_FEATURES]> = data.x.iter().map(|x| m.standardised_inputs(x)).collect();
        let flat: Vec<f32> = zs.iter().flatten().copied().collect();
        let x = matrix(flat, zs.len(), N_FEATURES);
        let burn_out = to_vec(Step::new(&m.layers).forward(x).0).unwrap();
        assert_eq!(burn_out.len(), zs.len());
        for (z, b) in zs.iter().zip(burn_out) {
            assert!((m.forward_standardised(z) - b).abs() < 1e-4);
        }
    }

    /// The hand-written backward pass gives burn autodiff's gradients (same network, same batch):
    /// the same forward pass written with burn's `Tensor` on an autodiff device.
    #[test]
    fn backward_pass_matches_autodiff() {
        use burn::tensor::{Device, Tensor};
        let cfg = MlpConfig {
            hidden_layers: 3,
            neurons: 7,
            ..MlpConfig::default()
        };
        let layers = initial_layers(&cfg, &mut ChaCha8Rng::seed_from_u64(6));
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let rows: Vec<([f32; N_FEATURES], f32)> = (0..13)
            .map(|_| {
                (
                    std::array::from_fn(|_| rng.random_range(-2.0..2.0)),
                    rng.random_range(-1.0..1.0),
                )
            })
            .collect();
        let (x, y) = matrices(rows.iter());
        let ours = Step::new(&layers).gradients(x, y, rows.len()).unwrap();

        #[allow(deprecated)] // burn-ndarray is deprecated in favour of flex
        let tape = Device::ndarray().autodiff();
        let tensor = |values: Vec<f32>, shape: [usize; 2]| {
            Tensor::<2>::from_data(TensorData::new(values, shape), &tape)
        };
        let params: Vec<(Tensor<2>, Tensor<2>)> = layers
            .iter()
            .map(|l| {
                (
                    tensor(l.weight.clone(), [l.inputs, l.outputs]).require_grad(),
                    tensor(l.bias.clone(), [1, l.outputs]).require_grad(),
                )
            })
            .collect();
        let mut h = tensor(
            rows.iter().flat_map(|(x, _)| *x).collect(),
            [rows.len(), N_FEATURES],
        );
        for (k, (w, b)) in params.iter().enumerate() {
            h = h.matmul(w.clone()) + b.clone();
            if k + 1 < params.len() {
                h = burn::tensor::activation::relu(h);
            }
        }
        let y = tensor(rows.iter().map(|(_, y)| *y).collect(), [rows.len(), 1]);
        let loss = (h - y).square().mean();
        assert!((f64::from(loss.clone().into_scalar::<f32>()) - ours.loss).abs() < 1e-6);
        let grads = loss.backward();
        for (k, ((w, b), (gw, gb))) in params.iter().zip(&ours.layers).enumerate() {
            for (param, ours) in [(w.clone(), gw), (b.clone(), gb)] {
                let theirs = param
                    .grad(&grads)
                    .unwrap()
                    .into_data()
                    .try_into_vec::<f32>()
                    .unwrap();
                assert_eq!(theirs.len(), ours.len());
                for (t, o) in theirs.iter().zip(ours) {
                    assert!(
                        (t - o).abs() <= 1e-5 * (1.0 + t.abs()),
                        "layer {k}: {t} vs {o}"
                    );
                }
            }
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
