//! CrossQ's Q-function: `[observation | action]` through batch renormalisation, then hidden
//! layers, then a linear output, with its forward and backward passes through [`gemm`].
//!
//! The input is renormalised too (as both the paper's code and sb3-contrib's do), so the
//! observation's and action's scales need no tuning. Where a hidden layer normalises is a
//! choice ([`RenormLayout`]): before its ReLU (`Linear → BatchRenorm → ReLU`, where Ioffe's
//! batch norm puts it; the linear layer has no bias, as the renormalisation after it removes
//! any constant and adds its own learned shift), or after it (`Linear + bias → ReLU →
//! BatchRenorm`, the order of the paper's code and of sb3-contrib, so every linear layer,
//! the output's too, reads normalised inputs).

use crate::error::{Error, Result};
use crate::nn::batch_renorm::{BatchRenorm, NormMode, RenormSettings, RenormState, RenormTape};
use crate::nn::gemm::gemm;
use crate::nn::mlp::check_sizes;
use crate::rng::Rng;

/// Where each hidden layer of a [`RenormCritic`] renormalises.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RenormLayout {
    /// `Linear → BatchRenorm → ReLU`, the linear layer without a bias. The default.
    #[default]
    BeforeRelu,
    /// `Linear + bias → ReLU → BatchRenorm`: the paper's code's and sb3-contrib's order.
    AfterRelu,
}

/// A critic of batch-renormalised layers: one flat parameter vector (per layer its weights,
/// then its normalisation's scale and shift) and one [`BatchRenorm`] per normalised width.
///
/// Parameters, in order: the input's scale and shift (`inputs` each); for each hidden layer
/// `l` its weights `W_l` (row-major `[in × out]`), its bias (`out`, [`RenormLayout::AfterRelu`]
/// only), then its scale and shift (`out` each); the output's weights (`[last hidden × 1]`)
/// and bias.
#[derive(Clone, Debug, PartialEq)]
pub struct RenormCritic {
    obs_dim: usize,
    layout: RenormLayout,
    /// `[inputs, hidden…]`: the widths each [`BatchRenorm`] normalises.
    widths: Vec<usize>,
    params: Vec<f32>,
    norms: Vec<BatchRenorm>,
}

/// A forward pass's activations, kept for the backward pass; reused across calls.
#[derive(Clone, Debug, Default)]
pub struct RenormCriticTape {
    batch: usize,
    /// The raw `[observation | action]` rows.
    input: Vec<f32>,
    /// `outs[0]`: the renormalised input; `outs[l + 1]`: hidden layer `l`'s output (after its
    /// ReLU, or after its renormalisation when that follows the ReLU).
    outs: Vec<Vec<f32>>,
    /// [`RenormLayout::AfterRelu`]: hidden layer `l` after its ReLU, before its
    /// renormalisation (what the backward pass masks by).
    relus: Vec<Vec<f32>>,
    /// Each normalisation's record.
    norms: Vec<RenormTape>,
    /// A hidden layer's linear output before its normalisation (scratch).
    pre: Vec<f32>,
    /// `batch` Q-values.
    q: Vec<f32>,
    /// Backward scratch: the gradient at a layer's output, and at its normalisation's input.
    delta: Vec<f32>,
    delta_pre: Vec<f32>,
    /// Where a backward pass without parameter gradients puts the scale and shift gradients.
    affine: Vec<f32>,
}

impl RenormCriticTape {
    /// The Q-values of the last pass.
    pub fn output(&self) -> &[f32] {
        &self.q
    }

    /// Each normalisation's record of the last pass, the input's first.
    pub fn norms(&self) -> &[RenormTape] {
        &self.norms
    }
}

/// Offsets of one hidden layer's parts in the parameter vector.
struct Hidden {
    w: usize,
    /// The bias's offset ([`RenormLayout::AfterRelu`] only; `scale` follows it).
    bias: Option<usize>,
    scale: usize,
    shift: usize,
    inputs: usize,
    outputs: usize,
}

impl RenormCritic {
    /// A fresh critic on `[observation | action]` rows with `hidden` widths (at least one),
    /// normalising as `layout` says. Weights and biases uniform in `±1/√fan_in` (PyTorch's
    /// `nn.Linear`), scales 1, shifts 0.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
        layout: RenormLayout,
        settings: RenormSettings,
        rng: &mut Rng,
    ) -> Result<RenormCritic> {
        let inputs = obs_dim
            .checked_add(act_dim)
            .ok_or_else(|| Error::config("critic_hidden", "the input width overflows"))?;
        let widths: Vec<usize> = std::iter::once(inputs).chain(hidden.iter().copied()).collect();
        check_sizes("critic_hidden", &[widths.as_slice(), &[1]].concat())?;
        if hidden.is_empty() {
            return Err(Error::config("critic_hidden", "needs at least one hidden layer"));
        }
        let mut params = Vec::new();
        let affine = |params: &mut Vec<f32>, n: usize| {
            params.extend(std::iter::repeat_n(1.0, n));
            params.extend(std::iter::repeat_n(0.0, n));
        };
        affine(&mut params, widths[0]);
        for pair in widths.windows(2) {
            let bound = 1.0 / (pair[0] as f32).sqrt();
            params.extend((0..pair[0] * pair[1]).map(|_| rng.uniform_f32(-bound, bound)));
            if layout == RenormLayout::AfterRelu {
                params.extend((0..pair[1]).map(|_| rng.uniform_f32(-bound, bound)));
            }
            affine(&mut params, pair[1]);
        }
        let last = widths[widths.len() - 1];
        let bound = 1.0 / (last as f32).sqrt();
        params.extend((0..last + 1).map(|_| rng.uniform_f32(-bound, bound)));
        let norms = widths.iter().map(|&n| BatchRenorm::new(n, settings)).collect();
        Ok(RenormCritic { obs_dim, layout, widths, params, norms })
    }

    /// Numbers per observation (the first part of each input row).
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Numbers per input row, observation and action.
    pub fn inputs(&self) -> usize {
        self.widths[0]
    }

    /// Every parameter (see the type's docs for the order).
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The parameters, for an optimiser step.
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// The normalisations' running statistics, the input's first.
    pub fn norms(&self) -> &[BatchRenorm] {
        &self.norms
    }

    /// Every normalisation's running statistics, for a snapshot.
    pub fn norm_states(&self) -> Vec<RenormState> {
        self.norms.iter().map(BatchRenorm::state).collect()
    }

    /// Puts back what [`RenormCritic::norm_states`] took (one per normalisation, each of its
    /// width).
    pub fn restore_norms(&mut self, states: &[RenormState]) -> Result<()> {
        if states.len() != self.norms.len() {
            return Err(Error::ShapeMismatch {
                what: "batch renorm layers",
                expected: self.norms.len().to_string(),
                got: states.len().to_string(),
            });
        }
        self.norms.iter_mut().zip(states).try_for_each(|(n, s)| n.restore(s))
    }

    /// Where each hidden layer renormalises.
    pub fn layout(&self) -> RenormLayout {
        self.layout
    }

    fn hidden(&self, l: usize) -> Hidden {
        let biases = usize::from(self.layout == RenormLayout::AfterRelu);
        let mut at = 2 * self.widths[0];
        for pair in self.widths[..=l].windows(2) {
            at += pair[0] * pair[1] + (2 + biases) * pair[1];
        }
        let (inputs, outputs) = (self.widths[l], self.widths[l + 1]);
        let w = at;
        let scale = w + inputs * outputs + biases * outputs;
        let bias = (biases == 1).then_some(w + inputs * outputs);
        Hidden { w, bias, scale, shift: scale + outputs, inputs, outputs }
    }

    /// Offset of the output layer's weights (its bias follows them).
    fn head(&self) -> usize {
        self.params.len() - self.widths[self.widths.len() - 1] - 1
    }

    /// Hidden layers.
    fn layers(&self) -> usize {
        self.widths.len() - 1
    }

    /// `Q(obs, act)` for `batch` rows in training mode: normalised by the batch's statistics,
    /// which are then folded into the running ones. CrossQ hands it the current and the next
    /// transitions as one batch, so the statistics are those of both.
    pub fn forward_train<'t>(
        &mut self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        tape: &'t mut RenormCriticTape,
    ) -> &'t [f32] {
        self.forward(obs, act, batch, NormMode::Train, tape);
        self.norms.iter_mut().zip(&tape.norms).for_each(|(n, t)| n.commit(t));
        &tape.q
    }

    /// `Q(obs, act)` for `batch` rows in evaluation mode (the running statistics); changes
    /// nothing.
    pub fn forward_eval<'t>(
        &self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        tape: &'t mut RenormCriticTape,
    ) -> &'t [f32] {
        self.forward(obs, act, batch, NormMode::Eval, tape);
        &tape.q
    }

    /// The forward pass in `mode`, recorded on `tape`; the running statistics are untouched.
    pub fn forward(
        &self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        mode: NormMode,
        tape: &mut RenormCriticTape,
    ) {
        let (o, n_in) = (self.obs_dim, self.inputs());
        let a = n_in - o;
        tape.batch = batch;
        tape.input.resize(batch * n_in, 0.0);
        let rows =
            tape.input.chunks_exact_mut(n_in).zip(obs.chunks_exact(o)).zip(act.chunks_exact(a));
        for ((row, ob), ac) in rows.take(batch) {
            row[..o].copy_from_slice(ob);
            row[o..].copy_from_slice(ac);
        }
        tape.outs.resize_with(self.widths.len(), Vec::new);
        tape.relus.resize_with(self.layers(), Vec::new);
        tape.norms.resize_with(self.widths.len(), RenormTape::default);
        for (out, &n) in tape.outs.iter_mut().zip(&self.widths) {
            out.resize(batch * n, 0.0);
        }
        let p = &self.params;
        self.norms[0].forward(
            &tape.input,
            batch,
            &p[..n_in],
            &p[n_in..2 * n_in],
            mode,
            &mut tape.norms[0],
            &mut tape.outs[0],
        );
        for l in 0..self.layers() {
            let h = self.hidden(l);
            tape.pre.resize(batch * h.outputs, 0.0);
            gemm(
                batch,
                h.outputs,
                h.inputs,
                &tape.outs[l],
                false,
                &p[h.w..h.scale],
                false,
                &mut tape.pre,
                false,
            );
            let relu = |v: &mut f32| *v = if *v > 0.0 { *v } else { 0.0 };
            let (scale, shift) = (&p[h.scale..h.shift], &p[h.shift..h.shift + h.outputs]);
            let (norm, record) = (&self.norms[l + 1], &mut tape.norms[l + 1]);
            let out = &mut tape.outs[l + 1];
            match h.bias {
                None => {
                    norm.forward(&tape.pre, batch, scale, shift, mode, record, out);
                    out.iter_mut().for_each(relu);
                }
                Some(b) => {
                    let act = &mut tape.relus[l];
                    act.clear();
                    act.extend(tape.pre.chunks_exact(h.outputs).flat_map(|row| {
                        row.iter().zip(&p[b..b + h.outputs]).map(|(v, bias)| v + bias)
                    }));
                    act.iter_mut().for_each(relu);
                    norm.forward(act, batch, scale, shift, mode, record, out);
                }
            }
        }
        let (head, last) = (self.head(), self.widths[self.widths.len() - 1]);
        tape.q.resize(batch, 0.0);
        gemm(
            batch,
            1,
            last,
            &tape.outs[self.layers()],
            false,
            &p[head..head + last],
            false,
            &mut tape.q,
            false,
        );
        let bias = p[head + last];
        tape.q.iter_mut().for_each(|q| *q += bias);
    }

    /// Backward pass for the forward pass on `tape`, given `d_q = ∂L/∂Q` (`batch` values):
    /// adds `∂L/∂params` into `grads` when given and writes `∂L/∂action` (`batch × actions`)
    /// into `d_act` when given (skipping the weights' products without `grads`).
    pub fn backward(
        &self,
        tape: &mut RenormCriticTape,
        d_q: &[f32],
        grads: Option<&mut [f32]>,
        d_act: Option<&mut [f32]>,
    ) {
        let batch = tape.batch;
        let p = &self.params;
        let RenormCriticTape { outs, relus, norms, delta, delta_pre, affine, .. } = tape;
        let want_params = grads.is_some();
        // Without `grads` the scale and shift gradients land in scratch (the normalisation's
        // backward writes them alongside the input gradient).
        let g: &mut [f32] = match grads {
            Some(g) => g,
            None => {
                affine.clear();
                affine.resize(p.len(), 0.0);
                affine
            }
        };
        let (head, last) = (self.head(), self.widths[self.widths.len() - 1]);
        if want_params {
            let top = &outs[self.layers()];
            gemm(last, 1, batch, top, true, d_q, false, &mut g[head..head + last], true);
            g[head + last] += d_q[..batch].iter().sum::<f32>();
        }
        delta.resize(batch * last, 0.0);
        gemm(batch, last, 1, d_q, false, &p[head..head + last], true, delta, false);
        // `∂L/∂y` zeroed where the ReLU's output `y` was.
        let mask = |d: &mut [f32], y: &[f32]| {
            d.iter_mut().zip(y).for_each(|(d, &y)| *d = if y > 0.0 { *d } else { 0.0 })
        };
        for l in (0..self.layers()).rev() {
            let h = self.hidden(l);
            delta_pre.resize(batch * h.outputs, 0.0);
            let (gw, gn) = g[h.w..h.shift + h.outputs].split_at_mut(h.scale - h.w);
            let (g_scale, g_shift) = gn.split_at_mut(h.outputs);
            let (scale, norm, record) =
                (&p[h.scale..h.shift], &self.norms[l + 1], &mut norms[l + 1]);
            // `delta_pre` ends as the gradient at the linear layer's output.
            if h.bias.is_none() {
                mask(delta, &outs[l + 1]);
                norm.backward(record, scale, delta, g_scale, g_shift, delta_pre);
            } else {
                norm.backward(record, scale, delta, g_scale, g_shift, delta_pre);
                mask(delta_pre, &relus[l]);
            }
            let gw = match h.bias {
                Some(_) => {
                    let (gw, g_bias) = gw.split_at_mut(h.inputs * h.outputs);
                    if want_params {
                        for row in delta_pre.chunks_exact(h.outputs) {
                            g_bias.iter_mut().zip(row).for_each(|(g, d)| *g += d);
                        }
                    }
                    gw
                }
                None => gw,
            };
            if want_params {
                gemm(h.inputs, h.outputs, batch, &outs[l], true, delta_pre, false, gw, true);
            }
            delta.resize(batch * h.inputs, 0.0);
            let w = &p[h.w..h.w + h.inputs * h.outputs];
            gemm(batch, h.inputs, h.outputs, delta_pre, false, w, true, delta, false);
        }
        let n_in = self.inputs();
        delta_pre.resize(batch * n_in, 0.0);
        let (g_scale, g_shift) = g[..2 * n_in].split_at_mut(n_in);
        self.norms[0].backward(&mut norms[0], &p[..n_in], delta, g_scale, g_shift, delta_pre);
        if let Some(d_act) = d_act {
            let (o, a) = (self.obs_dim, n_in - self.obs_dim);
            let rows = d_act.chunks_exact_mut(a).zip(delta_pre.chunks_exact(n_in));
            rows.take(batch).for_each(|(da, row)| da.copy_from_slice(&row[o..]));
        }
    }
}
