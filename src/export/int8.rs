//! 8-bit weights for small flash: each layer's weights become `round(w / scale)` in −127..=127
//! with one scale per layer (`max |w| / 127`), biases stay floats. [`Int8Net::forward`] is the
//! exact float arithmetic of the C int8 export, so the error it measures is the error the robot
//! will see.

use crate::error::{Error, Result};
use crate::export::neural::{Head, NeuralPolicy};
use crate::nn::activation::Activation;
use crate::nn::mlp::Mlp;

/// Observations an int8 export is measured on: a learner's newest this many (its replay buffer).
pub const MEASURED_OBSERVATIONS: usize = 1000;

/// One dense layer with 8-bit weights.
#[derive(Clone, Debug, PartialEq)]
pub struct QuantLayer {
    /// The layer's input width.
    pub inputs: usize,
    /// The layer's output width.
    pub outputs: usize,
    /// `inputs × outputs` quantised weights, row-major as in [`Mlp`].
    pub weight: Vec<i8>,
    /// What one unit of `weight` is worth.
    pub scale: f32,
    /// `outputs` float biases.
    pub bias: Vec<f32>,
}

/// A network with 8-bit weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Int8Net {
    /// The dense layers, input first.
    pub layers: Vec<QuantLayer>,
    /// The hidden layers' nonlinearity.
    pub activation: Activation,
}

/// The worst the 8-bit network does against the float one on a set of observations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Int8Error {
    /// The largest difference of an output: an action component in the action's units for SAC,
    /// a Q-value for DQN.
    pub max_abs: f32,
    /// Observations on which the discrete greedy action differs (always 0 for SAC).
    pub disagreements: usize,
    /// Observations measured.
    pub observations: usize,
}

impl Int8Net {
    /// Quantises every layer of `net` with its own scale.
    pub fn quantise(net: &Mlp) -> Int8Net {
        let layers = net
            .to_data()
            .layers
            .into_iter()
            .map(|layer| {
                let largest = layer.weight.iter().fold(0.0f32, |m, w| m.max(w.abs()));
                let scale = if largest > 0.0 { largest / 127.0 } else { 1.0 };
                QuantLayer {
                    inputs: layer.inputs,
                    outputs: layer.outputs,
                    weight: layer
                        .weight
                        .iter()
                        .map(|w| (w / scale).round().clamp(-127.0, 127.0) as i8)
                        .collect(),
                    scale,
                    bias: layer.bias,
                }
            })
            .collect();
        Int8Net { layers, activation: net.activation() }
    }

    /// Bytes the weights, scales and biases take in flash.
    pub fn bytes(&self) -> usize {
        self.layers.iter().map(|l| l.weight.len() + 4 * (1 + l.bias.len())).sum()
    }

    /// The outputs for one observation: per output `Σ x·q` in input order, times the scale, plus
    /// the bias, then the activation on hidden layers (the C export's loop, operation for
    /// operation).
    pub fn forward(&self, obs: &[f32]) -> Result<Vec<f32>> {
        let expected = self.layers.first().map_or(0, |l| l.inputs);
        if obs.len() != expected {
            return Err(Error::ShapeMismatch {
                what: "observation",
                expected: expected.to_string(),
                got: obs.len().to_string(),
            });
        }
        let mut x = obs.to_vec();
        for (l, layer) in self.layers.iter().enumerate() {
            let mut y: Vec<f32> = (0..layer.outputs)
                .map(|o| {
                    let mut acc = 0.0f32;
                    for (i, &xi) in x.iter().enumerate() {
                        acc += xi * layer.weight[i * layer.outputs + o] as f32;
                    }
                    acc * layer.scale + layer.bias[o]
                })
                .collect();
            if l + 1 < self.layers.len() {
                self.activation.apply(&mut y);
            }
            x = y;
        }
        Ok(x)
    }

    /// How far this network's outputs (after `policy`'s head for SAC) stray from `policy`'s
    /// on `observations`.
    pub fn error(&self, policy: &NeuralPolicy, observations: &[Vec<f32>]) -> Result<Int8Error> {
        let mut worst = Int8Error { max_abs: 0.0, disagreements: 0, observations: 0 };
        for obs in observations {
            let (exact, quant) = (policy.outputs(obs)?, self.forward(obs)?);
            let (exact, quant) = match policy.head {
                Head::Squashed { .. } => (policy.head.apply(&exact), policy.head.apply(&quant)),
                Head::Argmax => {
                    if policy.head.apply(&exact) != policy.head.apply(&quant) {
                        worst.disagreements += 1;
                    }
                    (exact, quant)
                }
            };
            for (a, b) in exact.iter().zip(&quant) {
                worst.max_abs = worst.max_abs.max((a - b).abs());
            }
            worst.observations += 1;
        }
        Ok(worst)
    }
}
