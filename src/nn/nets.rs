//! The named networks the learners train: SAC's [`Actor`] and [`Critic`], DQN's [`QNet`].

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};
use crate::nn::activation::Activation;
use crate::nn::dist::{Gsde, LOG_STD_MAX, LOG_STD_MIN};
use crate::nn::mlp::{Mlp, MlpData, Tape};
use crate::rng::Rng;

/// How the actor explores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exploration {
    /// Network outputs mean and log σ (SB3's default).
    Gaussian,
    /// gSDE: network outputs the mean; log σ is a `latent × actions` parameter matrix.
    Gsde {
        /// Every entry of log σ at the start.
        log_std_init: f32,
        /// The hard-tanh bound on the mean before squashing (0 = none).
        clip_mean: f32,
    },
}

/// SAC's policy: observations → tanh-squashed Gaussian over actions in `[-1, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Actor {
    net: Mlp,
    act_dim: usize,
    /// gSDE's log σ (`latent × actions`), absent for the plain Gaussian.
    log_std: Option<Vec<f32>>,
    clip_mean: f32,
}

/// An actor as a policy file stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActorData {
    /// Action dimension; the network's output is `2·actions` (mean, log σ) without gSDE and
    /// `actions` (mean) with it.
    pub actions: usize,
    /// The network (its output head as `actions` says).
    pub net: MlpData,
    /// gSDE's log σ, row-major `[latent × actions]`.
    #[serde(default)]
    pub log_std: Option<Vec<f32>>,
    /// gSDE's hard-tanh bound on the mean (0 = none).
    #[serde(default)]
    pub clip_mean: f32,
}

impl Actor {
    /// A fresh actor: `obs_dim` inputs, `hidden` layers (at least one), and the head
    /// `exploration` needs; initial weights from `rng`.
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
        exploration: Exploration,
        rng: &mut Rng,
    ) -> Result<Actor> {
        if hidden.is_empty() {
            return Err(Error::config(
                "hidden",
                "the actor needs at least one hidden layer (its features drive gSDE's noise)",
            ));
        }
        let gsde = matches!(exploration, Exploration::Gsde { .. });
        let sizes: Vec<usize> = std::iter::once(obs_dim)
            .chain(hidden.iter().copied())
            .chain([if gsde { act_dim } else { 2 * act_dim }])
            .collect();
        let net = Mlp::new(&sizes, Activation::Relu, rng)?;
        let (log_std, clip_mean) = match exploration {
            Exploration::Gaussian => (None, 0.0),
            Exploration::Gsde { log_std_init, clip_mean } => {
                check_range(
                    "log_std_init",
                    log_std_init as f64,
                    LOG_STD_MIN as f64,
                    LOG_STD_MAX as f64,
                )?;
                check_range("clip_mean", clip_mean as f64, 0.0, 1e6)?;
                (Some(vec![log_std_init; hidden[hidden.len() - 1] * act_dim]), clip_mean)
            }
        };
        Ok(Actor { net, act_dim, log_std, clip_mean })
    }

    /// The network.
    pub fn net(&self) -> &Mlp {
        &self.net
    }

    /// The network, for an optimiser step.
    pub fn net_mut(&mut self) -> &mut Mlp {
        &mut self.net
    }

    /// Numbers per observation.
    pub fn obs_dim(&self) -> usize {
        self.net.inputs()
    }

    /// Numbers per action.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Width of the last hidden layer, gSDE's features.
    pub fn latent_dim(&self) -> usize {
        self.net.sizes()[self.net.layers() - 1]
    }

    /// gSDE's log σ (`latent × actions`), or `None` without gSDE.
    pub fn log_std(&self) -> Option<&[f32]> {
        self.log_std.as_deref()
    }

    /// gSDE's log σ, for an optimiser step.
    pub fn log_std_mut(&mut self) -> Option<&mut [f32]> {
        self.log_std.as_deref_mut()
    }

    /// gSDE's hard-tanh bound on the mean (0 = none).
    pub fn clip_mean(&self) -> f32 {
        self.clip_mean
    }

    /// The layer sizes a policy file names, `[obs, hidden…, actions]`.
    pub fn shape(&self) -> Vec<usize> {
        let sizes = self.net.sizes();
        sizes[..sizes.len() - 1].iter().copied().chain([self.act_dim]).collect()
    }

    /// The deterministic action `tanh(mean)` for each of `batch` observations.
    pub fn deterministic(&self, obs: &[f32], batch: usize, tape: &mut Tape, out: &mut [f32]) {
        let head = self.net.forward(obs, batch, tape);
        let width = self.net.outputs();
        for (row, a) in head.chunks_exact(width).zip(out.chunks_exact_mut(self.act_dim)) {
            for (a, &m) in a.iter_mut().zip(&row[..self.act_dim]) {
                *a = libm::tanhf(Gsde::clip(m, self.clip_mean));
            }
        }
    }

    /// The policy's Gaussian before the tanh at one observation: per action its mean (gSDE's
    /// clipped, as acting uses it) and σ (`exp` of the clamped log σ head; gSDE's
    /// `√(latent²·σ² + ε)`), as the sampling in [`crate::nn::dist`] defines them. Evaluation
    /// only: `&self` and a tape of its own, so it changes nothing a learner keeps.
    pub fn gaussian(&self, obs: &[f32]) -> (Vec<f32>, Vec<f32>) {
        let mut tape = Tape::default();
        let a = self.act_dim;
        let head = self.net.forward(obs, 1, &mut tape);
        let mean: Vec<f32> = head[..a].iter().map(|&m| Gsde::clip(m, self.clip_mean)).collect();
        let std = match &self.log_std {
            None => head[a..2 * a]
                .iter()
                .map(|&ls| libm::expf(ls.clamp(LOG_STD_MIN, LOG_STD_MAX)))
                .collect(),
            Some(log_std) => Gsde::std(tape.layer_input(self.net.layers() - 1), log_std),
        };
        (mean, std)
    }

    /// The actor as a policy file stores it.
    pub fn to_data(&self) -> ActorData {
        ActorData {
            actions: self.act_dim,
            net: self.net.to_data(),
            log_std: self.log_std.clone(),
            clip_mean: self.clip_mean,
        }
    }

    /// The actor a policy file describes; refuses inconsistent shapes.
    pub fn from_data(data: &ActorData) -> Result<Actor> {
        let net = Mlp::from_data(&data.net)?;
        if net.layers() < 2 {
            return Err(Error::PolicyFile("an actor needs at least one hidden layer".into()));
        }
        let latent = net.sizes()[net.layers() - 1];
        // Means and log-stds unless the file holds a state-independent log-std; `actions` comes
        // from the file, so doubling it may overflow (then no network matches).
        let expected_out =
            if data.log_std.is_some() { Some(data.actions) } else { data.actions.checked_mul(2) };
        if data.actions == 0 || expected_out != Some(net.outputs()) {
            let expected_out =
                expected_out.map_or("more than memory holds".into(), |n| n.to_string());
            return Err(Error::PolicyFile(format!(
                "an actor for {} actions must output {expected_out} numbers, this one outputs {}",
                data.actions,
                net.outputs()
            )));
        }
        if let Some(ls) = &data.log_std
            && (ls.len() != latent * data.actions || ls.iter().any(|v| !v.is_finite()))
        {
            return Err(Error::PolicyFile(format!(
                "gSDE log_std must hold {} finite numbers",
                latent * data.actions
            )));
        }
        if !data.clip_mean.is_finite() || data.clip_mean < 0.0 {
            return Err(Error::PolicyFile("clip_mean must be a finite number ≥ 0".into()));
        }
        Ok(Actor {
            net,
            act_dim: data.actions,
            log_std: data.log_std.clone(),
            clip_mean: data.clip_mean,
        })
    }
}

/// SAC's Q-function: `[observation | action] → Q`.
#[derive(Clone, Debug, PartialEq)]
pub struct Critic {
    net: Mlp,
    obs_dim: usize,
}

impl Critic {
    /// A fresh critic on `[observation | action]` rows; initial weights from `rng`.
    pub fn new(obs_dim: usize, act_dim: usize, hidden: &[usize], rng: &mut Rng) -> Result<Critic> {
        let sizes: Vec<usize> =
            std::iter::once(obs_dim + act_dim).chain(hidden.iter().copied()).chain([1]).collect();
        Ok(Critic { net: Mlp::new(&sizes, Activation::Relu, rng)?, obs_dim })
    }

    /// The network.
    pub fn net(&self) -> &Mlp {
        &self.net
    }

    /// The network, for an optimiser step.
    pub fn net_mut(&mut self) -> &mut Mlp {
        &mut self.net
    }

    /// Numbers per observation (the first part of each input row).
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// `Q(obs, act)` for `batch` rows, recorded on `tape`.
    pub fn forward<'t>(
        &self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        tape: &'t mut Tape,
    ) -> &'t [f32] {
        let (o, a) = (self.obs_dim, self.net.inputs() - self.obs_dim);
        self.net.forward_with(batch, tape, |input| {
            for ((row, ob), ac) in
                input.chunks_exact_mut(o + a).zip(obs.chunks_exact(o)).zip(act.chunks_exact(a))
            {
                row[..o].copy_from_slice(ob);
                row[o..].copy_from_slice(ac);
            }
        })
    }
}

/// DQN's action-value network: observation → one Q per discrete action.
#[derive(Clone, Debug, PartialEq)]
pub struct QNet {
    net: Mlp,
}

impl QNet {
    /// A fresh Q-network with one output per action; initial weights from `rng`.
    pub fn new(obs_dim: usize, actions: usize, hidden: &[usize], rng: &mut Rng) -> Result<QNet> {
        let sizes: Vec<usize> =
            std::iter::once(obs_dim).chain(hidden.iter().copied()).chain([actions]).collect();
        Ok(QNet { net: Mlp::new(&sizes, Activation::Relu, rng)? })
    }

    /// A Q-network from a network read elsewhere (its outputs are the actions).
    pub fn from_mlp(net: Mlp) -> QNet {
        QNet { net }
    }

    /// The network.
    pub fn net(&self) -> &Mlp {
        &self.net
    }

    /// The network, for an optimiser step.
    pub fn net_mut(&mut self) -> &mut Mlp {
        &mut self.net
    }

    /// Discrete actions (the network's outputs).
    pub fn actions(&self) -> usize {
        self.net.outputs()
    }

    /// The first action with the highest Q (as `torch.argmax`).
    pub fn greedy(&self, obs: &[f32], tape: &mut Tape) -> usize {
        argmax(self.net.forward(obs, 1, tape))
    }
}

/// Index of the first maximum.
pub fn argmax(xs: &[f32]) -> usize {
    (0..xs.len()).fold(0, |best, i| if xs[i] > xs[best] { i } else { best })
}
