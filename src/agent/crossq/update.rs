//! One CrossQ gradient step ([`CrossQ::update`]) and the buffers it reuses.

use crate::agent::crossq::CrossQ;
use crate::agent::replay::Batch;
use crate::error::Result;
use crate::nn::Tape;
use crate::nn::dist::Squashed;
use crate::nn::loss;
use crate::nn::renorm_critic::RenormCriticTape;

/// Buffers reused by every step and by acting, so training allocates only on its first step.
/// Shapes use `b` for the batch size, `o` for the observation and `a` for the action dimension;
/// actions are in `[-1, 1]`, rows are row-major.
#[derive(Clone, Debug, Default)]
pub(super) struct Workspace {
    /// The sampled minibatch.
    pub(super) batch: Batch,
    /// The actor's forward pass on the batch's next observations (the targets' actions).
    tape_next: Tape,
    /// The actor's forward pass on the batch's observations, kept for the actor step.
    tape_pi: Tape,
    /// The actor's forward pass when acting.
    pub(super) tape_act: Tape,
    /// Each critic's forward pass: on the joint batch (critic step), then on the policy's
    /// actions (actor step).
    tape_q: [RenormCriticTape; 2],
    /// `b × a` standard normals of a policy sample (`a` of them for one exploring action).
    pub(super) eps: Vec<f32>,
    /// `b × a` policy actions at the next observations, and their `b` log-probabilities.
    a_next: Vec<f32>,
    logp_next: Vec<f32>,
    /// `b × a` policy actions at the observations, and their `b` log-probabilities.
    a_pi: Vec<f32>,
    logp_pi: Vec<f32>,
    /// `2b × o`: the observations, then the next observations.
    joint_obs: Vec<f32>,
    /// `2b × a`: the stored actions, then the policy's actions at the next observations.
    joint_act: Vec<f32>,
    /// `b` critic targets.
    y: Vec<f32>,
    /// Each critic's gradient of the loss in its Q: `2b` in the critic step (zero on the next
    /// half), `b` in the actor step.
    dq: [Vec<f32>; 2],
    /// Each critic's parameter gradient.
    g_critic: [Vec<f32>; 2],
    /// The actor network's parameter gradient.
    g_actor: Vec<f32>,
    /// `b × a`: the actor loss's gradient in the actions, through the first critic and then
    /// both; through the second critic alone.
    d_a: Vec<f32>,
    d_in: Vec<f32>,
    /// `b`: the actor loss's gradient in `logp_pi`.
    d_logp: Vec<f32>,
    /// `b × 2a`: the gradient at the actor network's output.
    d_head: Vec<f32>,
    /// `a`: one action in `[-1, 1]` (acting, or an observed action before storing).
    pub(super) one: Vec<f32>,
}

impl CrossQ {
    /// One gradient step on a batch from the replay buffer (see the module docs for the order).
    pub fn update(&mut self) -> Result<()> {
        let (b, a) = (self.config.batch_size, self.act_dim);
        let ws = &mut self.ws;

        // --- The batch, buffers sized. ---
        self.buffer.sample(b, &mut self.rng_replay, &mut ws.batch)?;
        for v in [&mut ws.a_next, &mut ws.a_pi, &mut ws.eps, &mut ws.d_a, &mut ws.d_in] {
            v.resize(b * a, 0.0);
        }
        for v in [&mut ws.logp_next, &mut ws.logp_pi, &mut ws.y, &mut ws.d_logp] {
            v.resize(b, 0.0);
        }
        let alpha = libm::expf(self.log_alpha);
        self.stats.alpha = alpha;

        // --- a′ ~ π(s′), no gradient: the targets' actions. ---
        self.actor.net().forward(&ws.batch.next_obs, b, &mut ws.tape_next);
        self.rng_noise.fill_normal(&mut ws.eps);
        Squashed::forward(ws.tape_next.output(), &ws.eps, a, &mut ws.a_next, &mut ws.logp_next);

        // --- The joint forward pass: both critics on [s | s′], [a | a′] in training mode, so
        // the current and next halves are normalised by the same batch statistics (which the
        // critics then fold into their running ones). ---
        ws.joint_obs.clear();
        ws.joint_obs.extend_from_slice(&ws.batch.obs);
        ws.joint_obs.extend_from_slice(&ws.batch.next_obs);
        ws.joint_act.clear();
        ws.joint_act.extend_from_slice(&ws.batch.actions);
        ws.joint_act.extend_from_slice(&ws.a_next);
        for (critic, tape) in self.critics.iter_mut().zip(&mut ws.tape_q) {
            critic.forward_train(&ws.joint_obs, &ws.joint_act, 2 * b, tape);
        }

        // --- Targets from the next half: y = r + γᵏ(1 − terminated)(min Q(s′, a′) − α·logp′),
        // k the row's horizon (1 for a one-step learner); constants for the critic step. ---
        let (q0, q1) = (ws.tape_q[0].output(), ws.tape_q[1].output());
        for i in 0..b {
            let (n0, n1) = (q0[b + i], q1[b + i]);
            let soft = if n0 <= n1 { n0 } else { n1 } - alpha * ws.logp_next[i];
            let discount = self.nstep.discount(ws.batch.horizon[i] as usize);
            ws.y[i] = ws.batch.rewards[i] + (1.0 - ws.batch.terminated[i]) * discount * soft;
        }
        self.stats.mean_q = q0[..b].iter().sum::<f32>() / b as f32;

        // --- Critic step: each critic on ½·mse(Q(s, a), y); the next half's Q gets no
        // gradient of its own, but the gradient through the shared batch statistics reaches
        // every row. ---
        let mut critic_loss = 0.0;
        for c in 0..2 {
            let dq = &mut ws.dq[c];
            dq.clear();
            dq.resize(2 * b, 0.0);
            critic_loss += 0.5 * loss::mse(&ws.tape_q[c].output()[..b], &ws.y, &mut dq[..b]);
            dq[..b].iter_mut().for_each(|d| *d *= 0.5);
            let g = &mut ws.g_critic[c];
            g.clear();
            g.resize(self.critics[c].params().len(), 0.0);
            self.critics[c].backward(&mut ws.tape_q[c], dq, Some(g), None);
            self.opt_critics[c].step(self.critics[c].params_mut(), g);
        }
        self.stats.critic_loss = critic_loss;

        self.updates += 1;
        if self.updates.is_multiple_of(self.config.policy_delay as u64) {
            self.actor_step(alpha);
        }
        Ok(())
    }

    /// The delayed step: policy actions at the batch's observations, then the temperature on
    /// `−log α·(logp + target)` and the actor on `mean(α·logp − min Q(s, π(s)))`, with the
    /// critics in evaluation mode and the step's pre-update `alpha`, as sb3-contrib does.
    fn actor_step(&mut self, alpha: f32) {
        let (b, a) = (self.config.batch_size, self.act_dim);
        let ws = &mut self.ws;
        self.actor.net().forward(&ws.batch.obs, b, &mut ws.tape_pi);
        self.rng_noise.fill_normal(&mut ws.eps);
        Squashed::forward(ws.tape_pi.output(), &ws.eps, a, &mut ws.a_pi, &mut ws.logp_pi);
        self.stats.entropy = -ws.logp_pi.iter().sum::<f32>() / b as f32;
        if self.config.auto_entropy {
            let (loss, grad) = loss::entropy_coef(self.log_alpha, &ws.logp_pi, self.target_entropy);
            let mut p = [self.log_alpha];
            self.opt_alpha.step(&mut p, &[grad]);
            self.log_alpha = p[0];
            self.stats.alpha_loss = loss;
        }

        for (critic, tape) in self.critics.iter().zip(&mut ws.tape_q) {
            critic.forward_eval(&ws.batch.obs, &ws.a_pi, b, tape);
        }
        let [dq0, dq1] = &mut ws.dq;
        dq0.resize(b, 0.0);
        dq1.resize(b, 0.0);
        let (q0, q1) = (ws.tape_q[0].output(), ws.tape_q[1].output());
        self.stats.actor_loss =
            loss::soft_actor(alpha, &ws.logp_pi, q0, q1, &mut ws.d_logp, dq0, dq1);
        for c in 0..2 {
            let d_in = if c == 0 { &mut ws.d_a } else { &mut ws.d_in };
            self.critics[c].backward(&mut ws.tape_q[c], &ws.dq[c], None, Some(d_in));
        }
        ws.d_a.iter_mut().zip(&ws.d_in).for_each(|(d, &g)| *d += g);
        ws.d_head.resize(b * self.actor.net().outputs(), 0.0);
        Squashed::backward(
            ws.tape_pi.output(),
            &ws.eps,
            a,
            &ws.a_pi,
            &ws.d_a,
            &ws.d_logp,
            &mut ws.d_head,
        );
        ws.g_actor.clear();
        ws.g_actor.resize(self.actor.net().params().len(), 0.0);
        self.actor.net().backward(&mut ws.tape_pi, &ws.d_head, Some(&mut ws.g_actor), None);
        self.opt_actor.step(self.actor.net_mut().params_mut(), &ws.g_actor);
    }
}
