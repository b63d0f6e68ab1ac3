//! One SAC gradient step ([`Sac::update`]), the buffers it reuses, and the policy sampling it
//! does twice per step.

use crate::agent::replay::Batch;
use crate::agent::sac::Sac;
use crate::error::Result;
use crate::nn::dist::{Gsde, Squashed};
use crate::nn::{Actor, Tape, loss, polyak};
use crate::rng::Rng;

/// Buffers reused by every step and by acting, so training allocates only on its first step.
/// Shapes use `b` for the batch size, `o` for the observation and `a` for the action dimension;
/// actions are in `[-1, 1]`, rows are row-major.
#[derive(Clone, Debug, Default)]
pub(super) struct Workspace {
    /// The sampled minibatch.
    pub(super) batch: Batch,
    /// The actor's forward pass on the batch's observations, kept for the actor step.
    pub(super) tape_pi: Tape,
    /// The actor's forward pass on the batch's next observations (critic targets).
    pub(super) tape_next: Tape,
    /// Each critic's forward pass: on the stored actions (critic step), then on the policy's
    /// actions (actor step); also [`Sac::greedy_values`]'.
    pub(super) tape_q: [Tape; 2],
    /// Each target critic's forward pass on the next observations and actions.
    pub(super) tape_target: [Tape; 2],
    /// The actor's forward pass when acting (one observation, or `greedy_values`' rows).
    pub(super) tape_act: Tape,
    /// gSDE's head at the batch's observations, kept for the actor step.
    pub(super) gsde_pi: Gsde,
    /// gSDE's head at the batch's next observations.
    pub(super) gsde_next: Gsde,
    /// `b × a` standard normals of the policy actions at the observations (`a` of them for one
    /// exploring action).
    pub(super) eps: Vec<f32>,
    /// `b × a` standard normals of the policy actions at the next observations.
    pub(super) eps_next: Vec<f32>,
    /// gSDE's standard-normal draw for a noise matrix, `log σ`'s shape (`latent × a`).
    pub(super) eps_mat: Vec<f32>,
    /// `b × a` policy actions at the observations (also `greedy_values`' actions).
    pub(super) a_pi: Vec<f32>,
    /// `b` log-probabilities of `a_pi`.
    pub(super) logp_pi: Vec<f32>,
    /// `b × a` policy actions at the next observations.
    pub(super) a_next: Vec<f32>,
    /// `b` log-probabilities of `a_next`.
    pub(super) logp_next: Vec<f32>,
    /// `b` critic targets.
    pub(super) y: Vec<f32>,
    /// `b` gradients of the loss in each critic's Q: the critic step's, then the actor step's.
    pub(super) dq: [Vec<f32>; 2],
    /// The actor network's parameter gradient.
    pub(super) g_actor: Vec<f32>,
    /// The gradient in gSDE's `log σ` (`latent × a`).
    pub(super) g_log_std: Vec<f32>,
    /// Each critic's parameter gradient.
    pub(super) g_critic: [Vec<f32>; 2],
    /// `b × a`: the actor loss's gradient in the actions through the second critic.
    pub(super) d_in: Vec<f32>,
    /// `b × a`: the actor loss's gradient in the actions, through both critics.
    pub(super) d_a: Vec<f32>,
    /// `b`: the actor loss's gradient in `logp_pi`.
    pub(super) d_logp: Vec<f32>,
    /// `b × (actor outputs)`: the gradient at the actor network's output.
    pub(super) d_head: Vec<f32>,
    /// `a`: one action in `[-1, 1]` (acting, or an observed action before storing).
    pub(super) one: Vec<f32>,
    /// `a`: gSDE's noise on one exploring action.
    pub(super) noise: Vec<f32>,
}

impl Sac {
    /// One gradient step on a batch from the replay buffer (see the module docs for the order).
    pub fn update(&mut self) -> Result<()> {
        let (b, o, a) = (self.config.batch_size, self.obs_dim, self.act_dim);
        let ws = &mut self.ws;

        // --- The batch: transitions, gSDE's noise matrix for this step, buffers sized. ---
        self.buffer.sample(b, &mut self.rng_replay, &mut ws.batch)?;
        if let Some(log_std) = self.actor.log_std() {
            ws.eps_mat.resize(log_std.len(), 0.0);
            self.rng_noise.fill_normal(&mut ws.eps_mat);
        }
        for v in [&mut ws.a_pi, &mut ws.a_next, &mut ws.eps, &mut ws.eps_next, &mut ws.d_a] {
            v.resize(b * a, 0.0);
        }
        let [dq0, dq1] = &mut ws.dq;
        for v in [&mut ws.logp_pi, &mut ws.logp_next, &mut ws.y, &mut ws.d_logp, dq0, dq1] {
            v.resize(b, 0.0);
        }

        // --- Policy actions at the batch's observations (for the temperature and actor). ---
        let policy = Policy { actor: &self.actor, eps_mat: &ws.eps_mat, batch: b };
        policy.sample(
            &ws.batch.obs,
            &mut ws.tape_pi,
            &mut ws.gsde_pi,
            &mut ws.eps,
            &mut self.rng_noise,
            &mut ws.a_pi,
            &mut ws.logp_pi,
        );
        // --- Temperature: one step on `−log α·(logp + target)`; the targets and the actor
        // below use the pre-step α, as SB3 does. ---
        let alpha = libm::expf(self.log_alpha);
        self.stats.alpha = alpha;
        self.stats.entropy = -ws.logp_pi.iter().sum::<f32>() / b as f32;
        if self.config.auto_entropy {
            let (loss, grad) = loss::entropy_coef(self.log_alpha, &ws.logp_pi, self.target_entropy);
            let mut p = [self.log_alpha];
            self.opt_alpha.step(&mut p, &[grad]);
            self.log_alpha = p[0];
            self.stats.alpha_loss = loss;
        }

        // --- Critic targets: y = r + γᵏ(1 − terminated)(min Q'(s', a') − α·logp'), k the
        // row's horizon (1 for a one-step learner). ---
        policy.sample(
            &ws.batch.next_obs,
            &mut ws.tape_next,
            &mut ws.gsde_next,
            &mut ws.eps_next,
            &mut self.rng_noise,
            &mut ws.a_next,
            &mut ws.logp_next,
        );
        let [t0, t1] = &mut ws.tape_target;
        let q_next0 = self.targets[0].forward(&ws.batch.next_obs, &ws.a_next, b, t0);
        let q_next1 = self.targets[1].forward(&ws.batch.next_obs, &ws.a_next, b, t1);
        for i in 0..b {
            let q_min = if q_next0[i] <= q_next1[i] { q_next0[i] } else { q_next1[i] };
            let soft = q_min - alpha * ws.logp_next[i];
            let discount = self.nstep.discount(ws.batch.horizon[i] as usize);
            ws.y[i] = ws.batch.rewards[i] + (1.0 - ws.batch.terminated[i]) * discount * soft;
        }

        // --- Critic step: each critic on ½·mse(Q(s, a), y). ---
        let mut critic_loss = 0.0;
        for c in 0..2 {
            let q = self.critics[c].forward(&ws.batch.obs, &ws.batch.actions, b, &mut ws.tape_q[c]);
            if c == 0 {
                self.stats.mean_q = q.iter().sum::<f32>() / b as f32;
            }
            critic_loss += 0.5 * loss::mse(q, &ws.y, &mut ws.dq[c]);
            ws.dq[c].iter_mut().for_each(|d| *d *= 0.5);
            let g = &mut ws.g_critic[c];
            g.clear();
            g.resize(self.critics[c].net().params().len(), 0.0);
            self.critics[c].net().backward(&mut ws.tape_q[c], &ws.dq[c], Some(g), None);
            self.opt_critics[c].step(self.critics[c].net_mut().params_mut(), g);
        }
        self.stats.critic_loss = critic_loss;

        // --- Actor step: mean(α·logp − min Q(s, π(s))) through the updated critics, back
        // through both critics' action inputs into the policy head and the actor. ---
        let [tq0, tq1] = &mut ws.tape_q;
        let q0 = self.critics[0].forward(&ws.batch.obs, &ws.a_pi, b, tq0);
        let q1 = self.critics[1].forward(&ws.batch.obs, &ws.a_pi, b, tq1);
        let [dq0, dq1] = &mut ws.dq;
        self.stats.actor_loss =
            loss::soft_actor(alpha, &ws.logp_pi, q0, q1, &mut ws.d_logp, dq0, dq1);
        ws.d_in.resize(b * a, 0.0);
        for c in 0..2 {
            let d_in = if c == 0 { &mut ws.d_a } else { &mut ws.d_in };
            self.critics[c].net().backward_cols(
                &mut ws.tape_q[c],
                &ws.dq[c],
                None,
                Some((d_in, o..o + a)),
            );
        }
        ws.d_a.iter_mut().zip(&ws.d_in).for_each(|(d, &g)| *d += g);
        ws.g_actor.clear();
        ws.g_actor.resize(self.actor.net().params().len(), 0.0);
        ws.d_head.resize(b * self.actor.net().outputs(), 0.0);
        match self.actor.log_std_mut() {
            None => {
                Squashed::backward(
                    ws.tape_pi.output(),
                    &ws.eps,
                    a,
                    &ws.a_pi,
                    &ws.d_a,
                    &ws.d_logp,
                    &mut ws.d_head,
                );
                self.actor.net().backward(&mut ws.tape_pi, &ws.d_head, Some(&mut ws.g_actor), None);
            }
            Some(log_std) => {
                ws.g_log_std.clear();
                ws.g_log_std.resize(log_std.len(), 0.0);
                ws.gsde_pi.backward(
                    &ws.a_pi,
                    &ws.d_a,
                    &ws.d_logp,
                    &mut ws.d_head,
                    &mut ws.g_log_std,
                );
                self.opt_log_std.step(log_std, &ws.g_log_std);
                self.actor.net().backward(&mut ws.tape_pi, &ws.d_head, Some(&mut ws.g_actor), None);
            }
        }
        self.opt_actor.step(self.actor.net_mut().params_mut(), &ws.g_actor);

        // --- Polyak: the targets follow the critics every `target_update_interval` steps. ---
        self.updates += 1;
        if self.updates.is_multiple_of(self.config.target_update_interval as u64) {
            let tau = self.config.tau as f32;
            for c in 0..2 {
                polyak(self.targets[c].net_mut().params_mut(), self.critics[c].net().params(), tau);
            }
        }
        Ok(())
    }
}

/// Samples the policy on a batch: one forward pass, then the squashed Gaussian or gSDE head.
struct Policy<'a> {
    actor: &'a Actor,
    eps_mat: &'a [f32],
    batch: usize,
}

impl Policy<'_> {
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &self,
        obs: &[f32],
        tape: &mut Tape,
        gsde: &mut Gsde,
        eps: &mut [f32],
        rng: &mut Rng,
        actions: &mut [f32],
        logp: &mut [f32],
    ) {
        let net = self.actor.net();
        net.forward(obs, self.batch, tape);
        match self.actor.log_std() {
            None => {
                rng.fill_normal(eps);
                Squashed::forward(tape.output(), eps, self.actor.act_dim(), actions, logp);
            }
            Some(log_std) => {
                let latent = tape.layer_input(net.layers() - 1);
                gsde.forward(
                    tape.output(),
                    latent,
                    log_std,
                    self.eps_mat,
                    self.batch,
                    self.actor.clip_mean(),
                    actions,
                    logp,
                );
            }
        }
    }
}
