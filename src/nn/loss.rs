//! The learners' losses, each returning its value and writing its gradient, so they can be
//! checked against finite differences on their own.

/// `mean((pred − target)²)`; writes `∂/∂pred`.
pub fn mse(pred: &[f32], target: &[f32], d_pred: &mut [f32]) -> f32 {
    let n = pred.len() as f32;
    let mut sum = 0.0;
    for ((d, &p), &t) in d_pred.iter_mut().zip(pred).zip(target) {
        let e = p - t;
        sum += e * e;
        *d = 2.0 * e / n;
    }
    sum / n
}

/// DQN's TD loss: `mean((Q(s, a) − target)²)` over rows of `q` (`batch × actions`) at the
/// taken actions; writes `∂/∂q` (zero off the taken actions).
pub fn gathered_mse(q: &[f32], actions: &[usize], target: &[f32], d_q: &mut [f32]) -> f32 {
    let n_actions = q.len() / target.len();
    let n = target.len() as f32;
    d_q.fill(0.0);
    let mut sum = 0.0;
    for (row, (&a, &t)) in actions.iter().zip(target).enumerate() {
        let i = row * n_actions + a;
        let e = q[i] - t;
        sum += e * e;
        d_q[i] = 2.0 * e / n;
    }
    sum / n
}

/// SAC's policy loss `mean(α·logp − min(q1, q2))`; writes `∂/∂logp` and `∂/∂q1`, `∂/∂q2`
/// (the gradient goes to the smaller Q, to `q1` on ties, as `torch.min` over a stack).
pub fn soft_actor(
    alpha: f32,
    logp: &[f32],
    q1: &[f32],
    q2: &[f32],
    d_logp: &mut [f32],
    d_q1: &mut [f32],
    d_q2: &mut [f32],
) -> f32 {
    let n = logp.len() as f32;
    let mut sum = 0.0;
    for i in 0..logp.len() {
        let first = q1[i] <= q2[i];
        let q = if first { q1[i] } else { q2[i] };
        sum += alpha * logp[i] - q;
        d_logp[i] = alpha / n;
        d_q1[i] = if first { -1.0 / n } else { 0.0 };
        d_q2[i] = if first { 0.0 } else { -1.0 / n };
    }
    sum / n
}

/// SB3's entropy-coefficient loss `−mean(log α · (logp + target_entropy))` with `logp`
/// detached; returns the loss and `∂/∂log α`.
pub fn entropy_coef(log_alpha: f32, logp: &[f32], target_entropy: f32) -> (f32, f32) {
    let mean = logp.iter().map(|&l| l + target_entropy).sum::<f32>() / logp.len() as f32;
    (-log_alpha * mean, -mean)
}
