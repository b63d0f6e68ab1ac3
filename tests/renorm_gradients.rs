//! Batch renormalisation and CrossQ's critic: the analytic gradients (in f32) match central
//! finite differences of an independent f64 reference (the bound of `gradcheck`), in training
//! (where every row's input reaches every row's output through the batch statistics, and `r`
//! and `d` are constants) and in evaluation, for both places a critic's hidden layer can
//! renormalise (before or after its ReLU); and the running statistics move as documented.

use snakelab::nn::batch_renorm::{BatchRenorm, NormMode, RenormSettings, RenormState, RenormTape};
use snakelab::nn::renorm_critic::{RenormCritic, RenormCriticTape, RenormLayout};
use snakelab::rng::Rng;

mod gradcheck;
use gradcheck::{assert_close, f64s, finite_diff, randn};

const SETTINGS: RenormSettings =
    RenormSettings { momentum: 0.1, eps: 1e-3, warmup: 0, r_max: 1.5, d_max: 0.5 };

/// The layer's function with `r` and `d` held at the given constants (`None`: evaluation with
/// the running `(mean, var)`).
struct NormRef<'a> {
    n: usize,
    eps: f64,
    train: Option<(&'a [f64], &'a [f64])>,
    running: (&'a [f64], &'a [f64]),
}

impl NormRef<'_> {
    fn forward(&self, x: &[f64], scale: &[f64], shift: &[f64]) -> Vec<f64> {
        let (n, rows) = (self.n, x.len() / self.n);
        let (mut mean, mut var) = (vec![0.0; n], vec![0.0; n]);
        match self.train {
            Some(_) => {
                for j in 0..n {
                    mean[j] = (0..rows).map(|i| x[i * n + j]).sum::<f64>() / rows as f64;
                    var[j] = (0..rows).map(|i| (x[i * n + j] - mean[j]).powi(2)).sum::<f64>()
                        / rows as f64;
                }
            }
            None => {
                mean.copy_from_slice(self.running.0);
                var.copy_from_slice(self.running.1);
            }
        }
        let mut y = vec![0.0; x.len()];
        for i in 0..rows {
            for j in 0..n {
                let z = (x[i * n + j] - mean[j]) / (var[j] + self.eps).sqrt();
                let (r, d) = self.train.map_or((1.0, 0.0), |(r, d)| (r[j], d[j]));
                y[i * n + j] = scale[j] * (r * z + d) + shift[j];
            }
        }
        y
    }
}

/// Checks one layer's three gradients in `mode`; returns the tape for further checks.
fn check_layer(layer: &BatchRenorm, mode: NormMode, batch: usize, seed: u64) -> RenormTape {
    let n = layer.features();
    let mut rng = Rng::seed(seed);
    let x: Vec<f32> = randn(&mut rng, batch * n, 2.0).iter().map(|v| v + 1.0).collect();
    let scale: Vec<f32> = randn(&mut rng, n, 0.5).iter().map(|v| v + 1.0).collect();
    let shift = randn(&mut rng, n, 0.5);
    let upstream = randn(&mut rng, batch * n, 1.0);
    let mut tape = RenormTape::default();
    let mut y = vec![0.0; batch * n];
    layer.forward(&x, batch, &scale, &shift, mode, &mut tape, &mut y);
    let (r, d) = (f64s(tape.r()), f64s(tape.d()));
    let (rm, rv) = (f64s(layer.running_mean()), f64s(layer.running_var()));
    let reference = NormRef {
        n,
        eps: SETTINGS.eps as f64,
        train: (mode == NormMode::Train).then_some((&r[..], &d[..])),
        running: (&rm, &rv),
    };
    let (x64, s64, b64, up) = (f64s(&x), f64s(&scale), f64s(&shift), f64s(&upstream));
    for (a, b) in y.iter().zip(reference.forward(&x64, &s64, &b64)) {
        assert!((*a as f64 - b).abs() < 1e-4 * (1.0 + b.abs()), "forward: {a} vs {b}");
    }
    let loss = |x: &[f64], s: &[f64], b: &[f64]| {
        reference.forward(x, s, b).iter().zip(&up).map(|(y, u)| y * u).sum::<f64>()
    };
    let (mut d_scale, mut d_shift, mut d_x) = (vec![0.0; n], vec![0.0; n], vec![0.0; batch * n]);
    layer.backward(&mut tape, &scale, &upstream, &mut d_scale, &mut d_shift, &mut d_x);
    assert_close("input gradient", &d_x, &finite_diff(&x64, |x| loss(x, &s64, &b64)));
    assert_close("scale gradient", &d_scale, &finite_diff(&s64, |s| loss(&x64, s, &b64)));
    assert_close("shift gradient", &d_shift, &finite_diff(&b64, |b| loss(&x64, &s64, b)));
    tape
}

#[test]
fn warm_up_training_is_batch_norm_and_its_gradients_match_finite_differences() {
    let layer = BatchRenorm::new(5, RenormSettings { warmup: 3, ..SETTINGS });
    assert!(layer.warming_up());
    let tape = check_layer(&layer, NormMode::Train, 7, 1);
    assert!(tape.r().iter().all(|&r| r == 1.0) && tape.d().iter().all(|&d| d == 0.0));
}

#[test]
fn renormalised_training_gradients_hold_r_and_d_constant_clipped_or_not() {
    let mut layer = BatchRenorm::new(6, SETTINGS);
    // Running statistics some features' batches lie far from (clipped r and d), some near.
    let state = RenormState {
        mean: vec![1.0, 1.2, -4.0, 0.8, 6.0, 1.1],
        var: vec![4.0, 3.0, 0.2, 30.0, 4.2, 4.5],
        steps: 0,
    };
    layer.restore(&state).unwrap();
    assert!(!layer.warming_up());
    let tape = check_layer(&layer, NormMode::Train, 9, 2);
    let clipped =
        |v: f32, bound: f32| (v.abs() - bound).abs() < 1e-6 || (v - 1.0 / bound).abs() < 1e-6;
    let r_clipped = tape.r().iter().filter(|&&r| clipped(r, SETTINGS.r_max)).count();
    let d_clipped = tape.d().iter().filter(|&&d| clipped(d, SETTINGS.d_max)).count();
    assert!(r_clipped > 0 && r_clipped < 6, "r {:?}", tape.r());
    assert!(d_clipped > 0 && d_clipped < 6, "d {:?}", tape.d());
}

#[test]
fn evaluation_uses_the_running_statistics_and_its_gradients_match_finite_differences() {
    let mut layer = BatchRenorm::new(4, SETTINGS);
    let state =
        RenormState { mean: vec![0.5, -1.0, 2.0, 0.0], var: vec![2.0, 0.5, 9.0, 1.0], steps: 4 };
    layer.restore(&state).unwrap();
    check_layer(&layer, NormMode::Eval, 5, 3);
}

#[test]
fn a_training_pass_moves_the_running_statistics_only_when_committed() {
    let mut layer = BatchRenorm::new(2, RenormSettings { warmup: 2, ..SETTINGS });
    let x = [1.0, 10.0, 3.0, 10.0, 5.0, 16.0];
    let mut tape = RenormTape::default();
    let mut y = [0.0; 6];
    layer.forward(&x, 3, &[1.0; 2], &[0.0; 2], NormMode::Train, &mut tape, &mut y);
    assert_eq!((layer.running_mean(), layer.steps()), (&[0.0, 0.0][..], 0));
    layer.commit(&tape);
    // Batch means 3 and 12, unbiased variances 4 and 12; momentum 0.1 from (0, 1).
    let close = |a: &[f32], b: [f32; 2]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-5);
    assert!(close(layer.running_mean(), [0.3, 1.2]), "{:?}", layer.running_mean());
    assert!(close(layer.running_var(), [1.3, 2.1]), "{:?}", layer.running_var());
    layer.forward(&x, 3, &[1.0; 2], &[0.0; 2], NormMode::Eval, &mut tape, &mut y);
    layer.commit(&tape);
    assert_eq!(layer.steps(), 1, "an evaluation pass is not a training step");
    layer.forward(&x, 3, &[1.0; 2], &[0.0; 2], NormMode::Train, &mut tape, &mut y);
    layer.commit(&tape);
    assert!(!layer.warming_up(), "two training passes end a warm-up of two");
}

/// The critic's function in f64, read from its parameter vector (layout in its docs), with
/// every normalisation in training with `r = 1, d = 0` (the warm-up) or in evaluation with the
/// critic's running statistics, each hidden layer as the critic's [`RenormLayout`] orders it.
fn critic_ref(
    critic: &RenormCritic,
    hidden: &[usize],
    train: bool,
    p: &[f64],
    x: &[f64],
) -> Vec<f64> {
    let widths: Vec<usize> =
        std::iter::once(critic.inputs()).chain(hidden.iter().copied()).collect();
    let batch = x.len() / widths[0];
    let eps = SETTINGS.eps as f64;
    let norm = |l: usize, x: &[f64], at: usize| {
        let n = widths[l];
        let (rm, rv) =
            (f64s(critic.norms()[l].running_mean()), f64s(critic.norms()[l].running_var()));
        let (ones, zeros) = (vec![1.0; n], vec![0.0; n]);
        let reference = NormRef {
            n,
            eps,
            train: train.then_some((&ones[..], &zeros[..])),
            running: (&rm, &rv),
        };
        reference.forward(x, &p[at..at + n], &p[at + n..at + 2 * n])
    };
    let mut cur = norm(0, x, 0);
    let mut at = 2 * widths[0];
    for l in 0..hidden.len() {
        let (i, o) = (widths[l], widths[l + 1]);
        let mut pre = vec![0.0; batch * o];
        for r in 0..batch {
            for j in 0..o {
                pre[r * o + j] = (0..i).map(|k| cur[r * i + k] * p[at + k * o + j]).sum();
            }
        }
        at += i * o;
        cur = match critic.layout() {
            RenormLayout::BeforeRelu => norm(l + 1, &pre, at).iter().map(|v| v.max(0.0)).collect(),
            RenormLayout::AfterRelu => {
                let relu: Vec<f64> =
                    pre.iter().enumerate().map(|(k, v)| (v + p[at + k % o]).max(0.0)).collect();
                at += o;
                norm(l + 1, &relu, at)
            }
        };
        at += 2 * o;
    }
    let last = widths[widths.len() - 1];
    (0..batch)
        .map(|r| (0..last).map(|k| cur[r * last + k] * p[at + k]).sum::<f64>() + p[at + last])
        .collect()
}

fn check_critic(layout: RenormLayout, mode: NormMode, seed: u64) {
    let (obs_dim, act_dim, hidden, batch) = (3, 2, [6, 5], 8);
    let mut rng = Rng::seed(seed);
    let settings = RenormSettings { warmup: 1_000, ..SETTINGS };
    let mut critic =
        RenormCritic::new(obs_dim, act_dim, &hidden, layout, settings, &mut rng).unwrap();
    let obs = randn(&mut rng, batch * obs_dim, 1.5);
    let act = randn(&mut rng, batch * act_dim, 0.5);
    // Some training passes first, so the running statistics and the affine parts are not
    // their initial values.
    let mut tape = RenormCriticTape::default();
    for _ in 0..5 {
        critic.forward_train(&obs, &act, batch, &mut tape);
    }
    critic.params_mut().iter_mut().zip(randn(&mut rng, 200, 0.1)).for_each(|(p, n)| *p += n);
    let upstream = randn(&mut rng, batch, 1.0);
    let before = critic.clone();
    critic.forward(&obs, &act, batch, mode, &mut tape);
    assert_eq!(critic, before, "a forward pass alone changes nothing");
    let x: Vec<f64> = obs
        .chunks(obs_dim)
        .zip(act.chunks(act_dim))
        .flat_map(|(o, a)| f64s(o).into_iter().chain(f64s(a)))
        .collect();
    let p0 = f64s(critic.params());
    let train = mode == NormMode::Train;
    for (a, b) in tape.output().iter().zip(critic_ref(&critic, &hidden, train, &p0, &x)) {
        assert!((*a as f64 - b).abs() < 1e-4 * (1.0 + b.abs()), "critic forward: {a} vs {b}");
    }
    let up = f64s(&upstream);
    let loss = |p: &[f64], x: &[f64]| {
        critic_ref(&critic, &hidden, train, p, x).iter().zip(&up).map(|(q, u)| q * u).sum::<f64>()
    };
    let mut grads = vec![0.0; p0.len()];
    let mut d_act = vec![0.0; batch * act_dim];
    critic.backward(&mut tape, &upstream, Some(&mut grads), Some(&mut d_act));
    assert_close("critic parameter gradient", &grads, &finite_diff(&p0, |p| loss(p, &x)));
    let fd_x = finite_diff(&x, |x| loss(&p0, x));
    let fd_act: Vec<f64> =
        fd_x.chunks(obs_dim + act_dim).flat_map(|r| r[obs_dim..].to_vec()).collect();
    assert_close("critic action gradient", &d_act, &fd_act);
    // Without parameter gradients the action gradient is the same.
    let mut alone = vec![0.0; d_act.len()];
    critic.backward(&mut tape, &upstream, None, Some(&mut alone));
    assert_eq!(alone, d_act);
}

#[test]
fn critic_gradients_in_training_match_finite_differences() {
    check_critic(RenormLayout::BeforeRelu, NormMode::Train, 4);
}

#[test]
fn critic_gradients_in_evaluation_match_finite_differences() {
    check_critic(RenormLayout::BeforeRelu, NormMode::Eval, 5);
}

#[test]
fn critic_renormalising_after_relu_gradients_in_training_match_finite_differences() {
    check_critic(RenormLayout::AfterRelu, NormMode::Train, 6);
}

#[test]
fn critic_renormalising_after_relu_gradients_in_evaluation_match_finite_differences() {
    check_critic(RenormLayout::AfterRelu, NormMode::Eval, 7);
}

#[test]
fn a_critic_renormalising_after_relu_has_a_bias_per_hidden_unit() {
    let mut rng = Rng::seed(0);
    let mut count = |layout| {
        RenormCritic::new(3, 2, &[6, 5], layout, SETTINGS, &mut rng).unwrap().params().len()
    };
    assert_eq!(count(RenormLayout::AfterRelu), count(RenormLayout::BeforeRelu) + 6 + 5);
}
