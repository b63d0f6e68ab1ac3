//! Multi-layer perceptrons: dense layers with a hidden activation and a linear output, one flat
//! parameter vector, batched forward and backward passes through [`gemm`].

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::nn::activation::Activation;
use crate::nn::elementwise;
use crate::nn::gemm::gemm;
use crate::rng::Rng;

/// Largest layer width accepted; far above what trains in a browser, it only stops a typo from
/// allocating gigabytes.
pub const MAX_WIDTH: usize = 4096;

/// A dense network `sizes[0] → sizes\[1\] → … → sizes[last]`. Layer `l` maps `x` to
/// `x·W_l + b_l` with `W_l` stored row-major as `[inputs × outputs]`, followed by the activation
/// on every layer but the last. Parameters are `W_0, b_0, W_1, b_1, …` in one vector, so the
/// optimiser and the target-network average see one slice.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    sizes: Vec<usize>,
    activation: Activation,
    params: Vec<f32>,
}

/// Activations saved by a forward pass for the backward pass, plus scratch. Reused across calls,
/// so a training loop allocates only on its first step.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    batch: usize,
    /// `outs[0]` is the input; `outs[l + 1]` the output of layer `l` (after its activation).
    outs: Vec<Vec<f32>>,
    delta: Vec<f32>,
    delta_prev: Vec<f32>,
}

impl Tape {
    /// Rows of the last pass recorded.
    pub fn batch(&self) -> usize {
        self.batch
    }

    /// The network's last output (`batch × outputs`).
    pub fn output(&self) -> &[f32] {
        self.outs.last().map(Vec::as_slice).unwrap_or(&[])
    }

    /// The input to layer `l` (layer 0's is the network input).
    pub fn layer_input(&self, l: usize) -> &[f32] {
        &self.outs[l]
    }
}

/// Checks layer sizes: at least an input and an output, each in `1..=MAX_WIDTH`.
pub(crate) fn check_sizes(field: &'static str, sizes: &[usize]) -> Result<()> {
    if sizes.len() < 2 {
        return Err(Error::config(
            field,
            format!("a network needs an input and an output size, got {sizes:?}"),
        ));
    }
    if let Some(&bad) = sizes.iter().find(|&&s| s == 0 || s > MAX_WIDTH) {
        return Err(Error::config(
            field,
            format!("every layer size must be in 1..={MAX_WIDTH}, got {bad} in {sizes:?}"),
        ));
    }
    Ok(())
}

impl Mlp {
    /// PyTorch's `nn.Linear` initialisation: weights and biases uniform in `±1/√fan_in`.
    pub fn new(sizes: &[usize], activation: Activation, rng: &mut Rng) -> Result<Mlp> {
        check_sizes("layer sizes", sizes)?;
        let mut params = Vec::with_capacity(Self::count(sizes));
        for pair in sizes.windows(2) {
            let bound = 1.0 / (pair[0] as f32).sqrt();
            params.extend((0..pair[0] * pair[1] + pair[1]).map(|_| rng.uniform_f32(-bound, bound)));
        }
        Ok(Mlp { sizes: sizes.to_vec(), activation, params })
    }

    /// A network with the given parameters (checked for length and finiteness).
    pub fn from_params(sizes: &[usize], activation: Activation, params: Vec<f32>) -> Result<Mlp> {
        check_sizes("layer sizes", sizes)?;
        let expected = Self::count(sizes);
        if params.len() != expected {
            return Err(Error::ShapeMismatch {
                what: "network parameters",
                expected: expected.to_string(),
                got: params.len().to_string(),
            });
        }
        if let Some(i) = params.iter().position(|p| !p.is_finite()) {
            return Err(Error::PolicyFile(format!("network parameter {i} is not a finite number")));
        }
        Ok(Mlp { sizes: sizes.to_vec(), activation, params })
    }

    fn count(sizes: &[usize]) -> usize {
        sizes.windows(2).map(|p| p[0] * p[1] + p[1]).sum()
    }

    /// Layer widths, input first: `[inputs, hidden…, outputs]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// The hidden layers' nonlinearity.
    pub fn activation(&self) -> Activation {
        self.activation
    }

    /// Numbers per input row.
    pub fn inputs(&self) -> usize {
        self.sizes[0]
    }

    /// Numbers per output row.
    pub fn outputs(&self) -> usize {
        self.sizes[self.sizes.len() - 1]
    }

    /// Dense layers (one fewer than [`Mlp::sizes`]).
    pub fn layers(&self) -> usize {
        self.sizes.len() - 1
    }

    /// Every weight and bias, layer by layer, as one vector.
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The parameters, for an optimiser step.
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// Multiply-adds of one forward pass per sample.
    pub fn macs_per_sample(&self) -> usize {
        self.sizes.windows(2).map(|p| p[0] * p[1]).sum()
    }

    /// `(weight offset, bias offset, inputs, outputs)` of layer `l`.
    fn layer(&self, l: usize) -> (usize, usize, usize, usize) {
        let w = Self::count(&self.sizes[..=l]);
        let (i, o) = (self.sizes[l], self.sizes[l + 1]);
        (w, w + i * o, i, o)
    }

    /// Forward pass on `batch` rows of `x` (`batch × inputs`), recorded on `tape`.
    pub fn forward<'t>(&self, x: &[f32], batch: usize, tape: &'t mut Tape) -> &'t [f32] {
        self.forward_with(batch, tape, |input| input.copy_from_slice(&x[..input.len()]))
    }

    /// Forward pass whose input `fill` writes straight into the tape (saves a copy when the
    /// input is assembled from parts, as a critic's `[obs | action]` is).
    pub fn forward_with<'t>(
        &self,
        batch: usize,
        tape: &'t mut Tape,
        fill: impl FnOnce(&mut [f32]),
    ) -> &'t [f32] {
        tape.batch = batch;
        tape.outs.resize_with(self.sizes.len(), Vec::new);
        for (out, &size) in tape.outs.iter_mut().zip(&self.sizes) {
            out.resize(batch * size, 0.0);
        }
        fill(&mut tape.outs[0]);
        for l in 0..self.layers() {
            let (w, b, i, o) = self.layer(l);
            let (before, after) = tape.outs.split_at_mut(l + 1);
            let (x, y) = (&before[l], &mut after[0]);
            gemm(batch, o, i, x, false, &self.params[w..b], false, y, false);
            let hidden = l + 1 < self.layers();
            elementwise::bias_activation(
                y,
                &self.params[b..b + o],
                hidden.then_some(self.activation),
            );
        }
        tape.output()
    }

    /// Backward pass for the forward pass on `tape`, given `d_out = ∂L/∂output`
    /// (`batch × outputs`). Adds `∂L/∂params` into `grads` when given and writes `∂L/∂input`
    /// into `d_in` when given (skipping the work for whichever is `None`).
    pub fn backward(
        &self,
        tape: &mut Tape,
        d_out: &[f32],
        grads: Option<&mut [f32]>,
        d_in: Option<&mut [f32]>,
    ) {
        let cols = 0..self.inputs();
        self.backward_cols(tape, d_out, grads, d_in.map(|d| (d, cols)))
    }

    /// [`Mlp::backward`] computing `∂L/∂input` only for the input columns `cols`, written
    /// `batch × cols.len()` (a critic's action gradient without its observation part).
    pub fn backward_cols(
        &self,
        tape: &mut Tape,
        d_out: &[f32],
        mut grads: Option<&mut [f32]>,
        mut d_in: Option<(&mut [f32], std::ops::Range<usize>)>,
    ) {
        let batch = tape.batch;
        let Tape { outs, delta, delta_prev, .. } = tape;
        delta.clear();
        delta.extend_from_slice(&d_out[..batch * self.outputs()]);
        for l in (0..self.layers()).rev() {
            let (w, b, i, o) = self.layer(l);
            if l + 1 < self.layers() {
                elementwise::backprop(self.activation, &outs[l + 1], delta);
            }
            if let Some(g) = grads.as_deref_mut() {
                gemm(i, o, batch, &outs[l], true, delta, false, &mut g[w..b], true);
                elementwise::add_rows(&mut g[b..b + o], delta);
            }
            if l > 0 {
                delta_prev.resize(batch * i, 0.0);
                gemm(batch, i, o, delta, false, &self.params[w..b], true, delta_prev, false);
                std::mem::swap(delta, delta_prev);
            } else if let Some((d_in, cols)) = d_in.take() {
                let rows = &self.params[w + cols.start * o..w + cols.end * o];
                gemm(batch, cols.len(), o, delta, false, rows, true, d_in, false);
            }
        }
    }
}

/// `target ← (1 − τ)·target + τ·source`, as SB3's `polyak_update`.
pub fn polyak(target: &mut [f32], source: &[f32], tau: f32) {
    assert_eq!(target.len(), source.len(), "polyak: parameter vectors differ in length");
    let keep = 1.0 - tau;
    target.iter_mut().zip(source).for_each(|(t, &s)| *t = *t * keep + tau * s);
}

/// One dense layer as it appears in a policy file: `weight` row-major `[inputs × outputs]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerData {
    /// The layer's input width.
    pub inputs: usize,
    /// The layer's output width.
    pub outputs: usize,
    /// `inputs × outputs` weights, row-major.
    pub weight: Vec<f32>,
    /// `outputs` biases.
    pub bias: Vec<f32>,
}

/// A network as it appears in a policy file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MlpData {
    /// The hidden layers' nonlinearity.
    pub activation: Activation,
    /// The dense layers, input first.
    pub layers: Vec<LayerData>,
}

impl Mlp {
    /// The network as a policy file stores it.
    pub fn to_data(&self) -> MlpData {
        let layers = (0..self.layers())
            .map(|l| {
                let (w, b, i, o) = self.layer(l);
                LayerData {
                    inputs: i,
                    outputs: o,
                    weight: self.params[w..b].to_vec(),
                    bias: self.params[b..b + o].to_vec(),
                }
            })
            .collect();
        MlpData { activation: self.activation, layers }
    }

    /// Rebuilds a network from a file's data, checking that consecutive layers fit together and
    /// every array has its stated length.
    pub fn from_data(data: &MlpData) -> Result<Mlp> {
        let Some(first) = data.layers.first() else {
            return Err(Error::PolicyFile("the network has no layers".into()));
        };
        let mut sizes = vec![first.inputs];
        let mut params = Vec::new();
        for (l, layer) in data.layers.iter().enumerate() {
            if layer.inputs != sizes[l] {
                return Err(Error::PolicyFile(format!(
                    "layer {l} takes {} inputs but the layer before gives {}",
                    layer.inputs, sizes[l]
                )));
            }
            let weights = layer
                .inputs
                .checked_mul(layer.outputs)
                .filter(|_| layer.inputs <= MAX_WIDTH && layer.outputs <= MAX_WIDTH);
            let Some(weights) = weights else {
                return Err(Error::PolicyFile(format!(
                    "layers[{l}] is {}x{}, wider than {MAX_WIDTH}",
                    layer.inputs, layer.outputs
                )));
            };
            if layer.weight.len() != weights || layer.bias.len() != layer.outputs {
                return Err(Error::PolicyFile(format!(
                    "layer {l} ({}x{}) has {} weights and {} biases",
                    layer.inputs,
                    layer.outputs,
                    layer.weight.len(),
                    layer.bias.len()
                )));
            }
            for (part, values) in [("weight", &layer.weight), ("bias", &layer.bias)] {
                if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                    return Err(Error::PolicyFile(format!(
                        "layers[{l}].{part}[{i}] is {}, not a finite number",
                        values[i]
                    )));
                }
            }
            sizes.push(layer.outputs);
            params.extend_from_slice(&layer.weight);
            params.extend_from_slice(&layer.bias);
        }
        Mlp::from_params(&sizes, data.activation, params)
    }
}
