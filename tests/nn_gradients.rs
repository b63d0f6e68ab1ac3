//! Every layer and loss's analytic gradient (computed in f32) matches central finite
//! differences of an independent f64 reference: |g − fd| ≤ 1e-3·max(|fd|, 1e-3·max|fd|).

use snakelab::nn::dist::{GSDE_EPS, Gsde, LOG_STD_MAX, LOG_STD_MIN, Squashed, TANH_EPS};
use snakelab::nn::loss;
use snakelab::nn::{Activation, Mlp, Tape};
use snakelab::rng::Rng;

mod gradcheck;
use gradcheck::{assert_close, f64s, finite_diff, randn};

/// The reference forward pass: same layout as `Mlp` (W row-major inputs × outputs, then b).
fn mlp_ref(sizes: &[usize], act: Activation, params: &[f64], x: &[f64], batch: usize) -> Vec<f64> {
    let mut cur = x.to_vec();
    let mut off = 0;
    for (l, pair) in sizes.windows(2).enumerate() {
        let (i, o) = (pair[0], pair[1]);
        let (w, b) = (&params[off..off + i * o], &params[off + i * o..off + i * o + o]);
        off += i * o + o;
        let mut next = vec![0.0; batch * o];
        for r in 0..batch {
            for j in 0..o {
                let mut s = b[j];
                for k in 0..i {
                    s += cur[r * i + k] * w[k * o + j];
                }
                next[r * o + j] = if l + 2 < sizes.len() {
                    match act {
                        Activation::Relu => s.max(0.0),
                        Activation::Tanh => s.tanh(),
                    }
                } else {
                    s
                };
            }
        }
        cur = next;
    }
    cur
}

fn check_mlp(sizes: &[usize], act: Activation, batch: usize, seed: u64) {
    let mut rng = Rng::seed(seed);
    let net = Mlp::new(sizes, act, &mut rng).unwrap();
    let x = randn(&mut rng, batch * sizes[0], 1.0);
    let upstream = randn(&mut rng, batch * net.outputs(), 1.0);
    let mut tape = Tape::default();
    let out = net.forward(&x, batch, &mut tape).to_vec();
    let reference = mlp_ref(sizes, act, &f64s(net.params()), &f64s(&x), batch);
    for (a, b) in out.iter().zip(&reference) {
        assert!(
            (*a as f64 - b).abs() < 1e-4 * (1.0 + b.abs()),
            "forward differs from the reference: {a} vs {b}"
        );
    }
    let mut grads = vec![0.0; net.params().len()];
    let mut d_in = vec![0.0; x.len()];
    net.backward(&mut tape, &upstream, Some(&mut grads), Some(&mut d_in));
    let up = f64s(&upstream);
    let loss = |p: &[f64], xs: &[f64]| {
        mlp_ref(sizes, act, p, xs, batch).iter().zip(&up).map(|(a, b)| a * b).sum::<f64>()
    };
    let (p0, x0) = (f64s(net.params()), f64s(&x));
    assert_close("mlp parameter gradient", &grads, &finite_diff(&p0, |p| loss(p, &x0)));
    assert_close("mlp input gradient", &d_in, &finite_diff(&x0, |xs| loss(&p0, xs)));
}

#[test]
fn input_gradient_for_a_column_range_is_that_part_of_the_full_one() {
    let mut rng = Rng::seed(12);
    let net = Mlp::new(&[6, 8, 1], Activation::Relu, &mut rng).unwrap();
    let x = randn(&mut rng, 3 * 6, 1.0);
    let d_out = randn(&mut rng, 3, 1.0);
    let mut tape = Tape::default();
    net.forward(&x, 3, &mut tape);
    let mut full = vec![0.0; 18];
    net.backward(&mut tape, &d_out, None, Some(&mut full));
    let mut part = vec![0.0; 3 * 2];
    net.backward_cols(&mut tape, &d_out, None, Some((&mut part, 4..6)));
    let expected: Vec<f32> = full.chunks(6).flat_map(|row| row[4..6].to_vec()).collect();
    assert_eq!(part, expected);
}

#[test]
fn dense_relu_network_gradients_match_finite_differences() {
    check_mlp(&[5, 7, 6, 3], Activation::Relu, 4, 1);
}

#[test]
fn dense_tanh_network_gradients_match_finite_differences() {
    check_mlp(&[4, 9, 2], Activation::Tanh, 3, 2);
}

#[test]
fn single_linear_layer_gradients_match_finite_differences() {
    check_mlp(&[6, 1], Activation::Relu, 5, 3);
}

#[test]
fn wide_layers_through_the_tiled_kernel_match_finite_differences() {
    // 40 outputs and a batch of 33 take the tiled path with edge tiles in both directions.
    check_mlp(&[3, 40, 37, 20], Activation::Relu, 33, 4);
}

/// Reference for the squashed Gaussian head, `Σ ra·actions + Σ rl·logp`.
fn squashed_ref(head: &[f64], eps: &[f64], a_dim: usize, ra: &[f64], rl: &[f64]) -> f64 {
    let mut total = 0.0;
    for (r, (h, e)) in head.chunks(2 * a_dim).zip(eps.chunks(a_dim)).enumerate() {
        let mut logp = 0.0;
        for j in 0..a_dim {
            let ls = h[a_dim + j].clamp(LOG_STD_MIN as f64, LOG_STD_MAX as f64);
            let std = ls.exp();
            let u = h[j] + std * e[j];
            let a = u.tanh();
            let z = (u - h[j]) / std;
            logp += -0.5 * z * z
                - ls
                - 0.5 * (2.0 * std::f64::consts::PI).ln()
                - (1.0 - a * a + TANH_EPS as f64).ln();
            total += ra[r * a_dim + j] * a;
        }
        total += rl[r] * logp;
    }
    total
}

#[test]
fn squashed_gaussian_head_gradients_match_finite_differences() {
    let (batch, a_dim) = (5, 3);
    let mut rng = Rng::seed(5);
    let mut head = randn(&mut rng, batch * 2 * a_dim, 0.7);
    // One log σ beyond each clamp: its gradient must be zero there, as the reference's.
    head[a_dim] = LOG_STD_MAX + 0.5;
    head[2 * a_dim + a_dim + 1] = LOG_STD_MIN - 0.5;
    let mut eps = randn(&mut rng, batch * a_dim, 1.0);
    // σ = e² there: keep u small enough that tanh does not saturate in f32.
    eps[0] = 0.05;
    let ra = randn(&mut rng, batch * a_dim, 1.0);
    let rl = randn(&mut rng, batch, 1.0);
    let mut actions = vec![0.0; batch * a_dim];
    let mut logp = vec![0.0; batch];
    Squashed::forward(&head, &eps, a_dim, &mut actions, &mut logp);
    let mut d_head = vec![0.0; head.len()];
    Squashed::backward(&head, &eps, a_dim, &actions, &ra, &rl, &mut d_head);
    let (e, ra64, rl64) = (f64s(&eps), f64s(&ra), f64s(&rl));
    let fd = finite_diff(&f64s(&head), |h| squashed_ref(h, &e, a_dim, &ra64, &rl64));
    assert_close("squashed head gradient", &d_head, &fd);
    assert_eq!(d_head[a_dim], 0.0);
}

/// Reference for gSDE: latent detached, mean through a hard tanh at ±clip.
#[allow(clippy::too_many_arguments)]
fn gsde_ref(
    mean_raw: &[f64],
    log_std: &[f64],
    latent: &[f64],
    eps_mat: &[f64],
    a_dim: usize,
    clip: f64,
    ra: &[f64],
    rl: &[f64],
) -> f64 {
    let l_dim = log_std.len() / a_dim;
    let batch = mean_raw.len() / a_dim;
    let mut total = 0.0;
    for r in 0..batch {
        let mut logp = 0.0;
        for j in 0..a_dim {
            let mut noise = 0.0;
            let mut var = GSDE_EPS as f64;
            for i in 0..l_dim {
                let std = log_std[i * a_dim + j].exp();
                noise += latent[r * l_dim + i] * std * eps_mat[i * a_dim + j];
                var += latent[r * l_dim + i].powi(2) * std * std;
            }
            let mean = mean_raw[r * a_dim + j].clamp(-clip, clip);
            let u = mean + noise;
            let a = u.tanh();
            logp += -(u - mean).powi(2) / (2.0 * var)
                - 0.5 * var.ln()
                - 0.5 * (2.0 * std::f64::consts::PI).ln()
                - (1.0 - a * a + TANH_EPS as f64).ln();
            total += ra[r * a_dim + j] * a;
        }
        total += rl[r] * logp;
    }
    total
}

#[test]
fn gsde_head_gradients_match_finite_differences() {
    let (batch, a_dim, l_dim, clip) = (4, 2, 5, 2.0f32);
    let mut rng = Rng::seed(6);
    let mut mean_raw = randn(&mut rng, batch * a_dim, 1.0);
    mean_raw[1] = 2.6; // beyond the clip: no gradient
    let latent: Vec<f32> =
        randn(&mut rng, batch * l_dim, 1.0).iter().map(|x| x.max(0.0) + 0.1).collect();
    let log_std = randn(&mut rng, l_dim * a_dim, 0.5).iter().map(|x| x - 1.0).collect::<Vec<_>>();
    let eps_mat = randn(&mut rng, l_dim * a_dim, 1.0);
    let ra = randn(&mut rng, batch * a_dim, 1.0);
    let rl = randn(&mut rng, batch, 1.0);
    let mut gsde = Gsde::default();
    let mut actions = vec![0.0; batch * a_dim];
    let mut logp = vec![0.0; batch];
    gsde.forward(&mean_raw, &latent, &log_std, &eps_mat, batch, clip, &mut actions, &mut logp);
    let mut d_mean = vec![0.0; mean_raw.len()];
    let mut d_log_std = vec![0.0; log_std.len()];
    gsde.backward(&actions, &ra, &rl, &mut d_mean, &mut d_log_std);
    let (lat, em, ra64, rl64, ls64, m64) =
        (f64s(&latent), f64s(&eps_mat), f64s(&ra), f64s(&rl), f64s(&log_std), f64s(&mean_raw));
    let fd_mean =
        finite_diff(&m64, |m| gsde_ref(m, &ls64, &lat, &em, a_dim, clip as f64, &ra64, &rl64));
    let fd_ls =
        finite_diff(&ls64, |ls| gsde_ref(&m64, ls, &lat, &em, a_dim, clip as f64, &ra64, &rl64));
    assert_close("gSDE mean gradient", &d_mean, &fd_mean);
    assert_close("gSDE log σ gradient", &d_log_std, &fd_ls);
    assert_eq!(d_mean[1], 0.0);
}

#[test]
fn mse_loss_gradient_matches_finite_differences() {
    let mut rng = Rng::seed(7);
    let pred = randn(&mut rng, 9, 1.0);
    let target = randn(&mut rng, 9, 1.0);
    let mut d = vec![0.0; 9];
    let value = loss::mse(&pred, &target, &mut d);
    let t = f64s(&target);
    let f =
        |p: &[f64]| p.iter().zip(&t).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / p.len() as f64;
    assert!((value as f64 - f(&f64s(&pred))).abs() < 1e-5);
    assert_close("mse gradient", &d, &finite_diff(&f64s(&pred), f));
}

#[test]
fn td_loss_gradient_matches_finite_differences() {
    let mut rng = Rng::seed(8);
    let (batch, n) = (6, 3);
    let q = randn(&mut rng, batch * n, 1.0);
    let actions: Vec<usize> = (0..batch).map(|_| rng.below(n)).collect();
    let target = randn(&mut rng, batch, 1.0);
    let mut d = vec![0.0; q.len()];
    loss::gathered_mse(&q, &actions, &target, &mut d);
    let t = f64s(&target);
    let f = |q: &[f64]| {
        actions.iter().enumerate().map(|(r, &a)| (q[r * n + a] - t[r]).powi(2)).sum::<f64>()
            / batch as f64
    };
    assert_close("td gradient", &d, &finite_diff(&f64s(&q), f));
}

#[test]
fn soft_actor_loss_gradient_matches_finite_differences() {
    let mut rng = Rng::seed(9);
    let n = 7;
    let (logp, q1, q2) =
        (randn(&mut rng, n, 1.0), randn(&mut rng, n, 1.0), randn(&mut rng, n, 1.0));
    let alpha = 0.3f32;
    let (mut dl, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    loss::soft_actor(alpha, &logp, &q1, &q2, &mut dl, &mut d1, &mut d2);
    let joined: Vec<f64> = f64s(&logp).into_iter().chain(f64s(&q1)).chain(f64s(&q2)).collect();
    let f = |x: &[f64]| {
        (0..n).map(|i| alpha as f64 * x[i] - x[n + i].min(x[2 * n + i])).sum::<f64>() / n as f64
    };
    let analytic: Vec<f32> = dl.into_iter().chain(d1).chain(d2).collect();
    assert_close("soft actor loss gradient", &analytic, &finite_diff(&joined, f));
}

#[test]
fn entropy_coefficient_loss_gradient_matches_finite_differences() {
    let logp = [0.4f32, -1.2, 0.9];
    let (log_alpha, target) = (-0.7f32, -1.0f32);
    let (_, d) = loss::entropy_coef(log_alpha, &logp, target);
    let f = |x: &[f64]| -x[0] * logp.iter().map(|&l| l as f64 + target as f64).sum::<f64>() / 3.0;
    assert_close("entropy coefficient gradient", &[d], &finite_diff(&[log_alpha as f64], f));
}
