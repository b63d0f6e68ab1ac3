//! The hidden layers' nonlinearities, applied one value at a time: shared by the networks
//! ([`crate::nn::mlp`]), their batched element-wise passes and the exports that write them out.

use serde::{Deserialize, Serialize};

/// The hidden layers' nonlinearity. The output layer is always linear.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// `max(x, 0)`, the default.
    #[default]
    Relu,
    /// `tanh(x)`.
    Tanh,
}

impl Activation {
    /// The nonlinearity of one value.
    #[inline(always)]
    pub fn of(self, x: f32) -> f32 {
        match self {
            // A comparison, not `f32::max`: in wasm that is a call to `fmaxf` per element.
            Activation::Relu => {
                if x > 0.0 {
                    x
                } else {
                    0.0
                }
            }
            Activation::Tanh => libm::tanhf(x),
        }
    }

    /// Applies the nonlinearity in place.
    #[inline(always)]
    pub fn apply(self, x: &mut [f32]) {
        x.iter_mut().for_each(|v| *v = self.of(*v))
    }

    /// Turns `d`, the gradient with respect to the outputs `y = f(x)`, into the gradient with
    /// respect to `x`. ReLU's derivative at 0 is taken as 0, as PyTorch does.
    #[inline(always)]
    pub fn backprop(self, y: &[f32], d: &mut [f32]) {
        match self {
            // A select rather than a conditional store, so it vectorises.
            Activation::Relu => {
                d.iter_mut().zip(y).for_each(|(d, &y)| *d = if y > 0.0 { *d } else { 0.0 })
            }
            Activation::Tanh => d.iter_mut().zip(y).for_each(|(d, &y)| *d *= 1.0 - y * y),
        }
    }
}
