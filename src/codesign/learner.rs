//! The learner a co-design run trains its designs and its population with: SAC (FEAR's) or
//! CrossQ, one setting of the run ([`crate::codesign::CodesignConfig::learner`]). Both keep
//! twin critics whose `min(Q₁, Q₂)` at a design's start state is FEAR's surrogate, and both
//! hand their networks from the population to each design's individual learner.

use serde::{Deserialize, Serialize};

use crate::agent::crossq::{CrossQ, CrossQConfig, CrossQNets};
use crate::agent::replay::ReplayBuffer;
use crate::agent::sac::{Sac, SacConfig, SacNets};
use crate::agent::{Agent, Transition};
use crate::error::{Error, Result};
use crate::export::neural::NeuralPolicy;
use crate::space::Space;

/// Which learner a co-design run uses.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CodesignLearner {
    /// Soft Actor-Critic, the paper's. The default.
    #[default]
    Sac,
    /// CrossQ: no target networks, batch-renormalised critics.
    CrossQ,
}

impl CodesignLearner {
    /// Whether this is SAC, the default (a config leaves the field out then, so the
    /// fingerprints of SAC runs stay those they always had).
    pub fn is_sac(&self) -> bool {
        *self == CodesignLearner::Sac
    }
}

/// A learner's settings, as a population snapshot carries them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearnerConfig {
    /// SAC's.
    Sac(SacConfig),
    /// CrossQ's.
    CrossQ(CrossQConfig),
}

impl LearnerConfig {
    /// The settings of one design's learner: these, with a replay that holds the whole job and
    /// never overwrites (it is handed back whole); refuses `episodes × steps` that overflow.
    pub fn for_job(&self, episodes: usize, steps: usize) -> Result<LearnerConfig> {
        let capacity = episodes.checked_mul(steps).ok_or_else(|| {
            Error::config(
                "episodes",
                format!("{episodes} episodes of {steps} steps overflow a replay size"),
            )
        })?;
        Ok(match self {
            LearnerConfig::Sac(c) => LearnerConfig::Sac(SacConfig {
                buffer_size: capacity.max(c.batch_size),
                ..c.clone()
            }),
            LearnerConfig::CrossQ(c) => LearnerConfig::CrossQ(CrossQConfig {
                buffer_size: capacity.max(c.batch_size),
                ..c.clone()
            }),
        })
    }

    /// Refuses, before anything is allocated, a learner these settings would not fit in memory.
    pub fn check_memory(&self, obs_dim: usize, act_dim: usize) -> Result<()> {
        match self {
            LearnerConfig::Sac(c) => c.check_memory(obs_dim, act_dim),
            LearnerConfig::CrossQ(c) => c.check_memory(obs_dim, act_dim),
        }
    }
}

/// A learner's networks, which a design's learner starts from. Written as the learner's own
/// networks are (untagged: SAC's have target networks, CrossQ's none), so a SAC population's
/// JSON is what it was before there was a choice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LearnerNets {
    /// SAC's networks, targets included.
    Sac(SacNets),
    /// CrossQ's networks with their running statistics.
    CrossQ(CrossQNets),
}

/// The population's or one design's learner (boxed: each holds its networks' workspaces).
pub enum DesignLearner {
    /// SAC.
    Sac(Box<Sac>),
    /// CrossQ.
    CrossQ(Box<CrossQ>),
}

impl DesignLearner {
    /// A fresh learner of `config` for these spaces; every random draw follows from `seed`.
    pub fn new(
        observation_space: &Space,
        action_space: &Space,
        config: &LearnerConfig,
        seed: u64,
    ) -> Result<DesignLearner> {
        let (o, a) = (observation_space, action_space);
        Ok(match config {
            LearnerConfig::Sac(c) => DesignLearner::Sac(Box::new(Sac::new(o, a, c.clone(), seed)?)),
            LearnerConfig::CrossQ(c) => {
                DesignLearner::CrossQ(Box::new(CrossQ::new(o, a, c.clone(), seed)?))
            }
        })
    }

    /// Numbers per observation.
    pub fn obs_dim(&self) -> usize {
        match self {
            DesignLearner::Sac(l) => l.obs_dim(),
            DesignLearner::CrossQ(l) => l.obs_dim(),
        }
    }

    /// Numbers per action.
    pub fn act_dim(&self) -> usize {
        match self {
            DesignLearner::Sac(l) => l.act_dim(),
            DesignLearner::CrossQ(l) => l.act_dim(),
        }
    }

    /// The replay buffer (actions stored in `[-1, 1]`).
    pub fn buffer(&self) -> &ReplayBuffer {
        match self {
            DesignLearner::Sac(l) => l.buffer(),
            DesignLearner::CrossQ(l) => l.buffer(),
        }
    }

    /// A copy of the networks, for [`DesignLearner::load_nets`] on another learner.
    pub fn nets(&self) -> LearnerNets {
        match self {
            DesignLearner::Sac(l) => LearnerNets::Sac(l.nets()),
            DesignLearner::CrossQ(l) => LearnerNets::CrossQ(l.nets()),
        }
    }

    /// Takes over another learner's networks: of the same kind and shapes, or refused.
    pub fn load_nets(&mut self, nets: &LearnerNets) -> Result<()> {
        match (self, nets) {
            (DesignLearner::Sac(l), LearnerNets::Sac(n)) => l.load_nets(n),
            (DesignLearner::CrossQ(l), LearnerNets::CrossQ(n)) => l.load_nets(n),
            (own, _) => Err(Error::ShapeMismatch {
                what: "population networks",
                expected: own.name().into(),
                got: match nets {
                    LearnerNets::Sac(_) => "SAC's",
                    LearnerNets::CrossQ(_) => "CrossQ's",
                }
                .into(),
            }),
        }
    }

    fn name(&self) -> &'static str {
        match self {
            DesignLearner::Sac(_) => "SAC's",
            DesignLearner::CrossQ(_) => "CrossQ's",
        }
    }

    /// One gradient step on the replay.
    pub fn update(&mut self) -> Result<()> {
        match self {
            DesignLearner::Sac(l) => l.update(),
            DesignLearner::CrossQ(l) => l.update(),
        }
    }

    /// Stores transitions (in [`ReplayBuffer::to_flat`]'s layout) without learning from them.
    pub fn store_flat(&mut self, rows: &[f32]) -> Result<()> {
        match self {
            DesignLearner::Sac(l) => l.store_flat(rows),
            DesignLearner::CrossQ(l) => l.store_flat(rows),
        }
    }

    /// `min(Q₁, Q₂)` of the deterministic policy from each of the rows of `obs`.
    pub fn greedy_values(&mut self, obs: &[f32]) -> Result<Vec<f32>> {
        match self {
            DesignLearner::Sac(l) => l.greedy_values(obs),
            DesignLearner::CrossQ(l) => l.greedy_values(obs),
        }
    }

    /// The actor as the C and ONNX writers read it.
    pub fn neural_policy(&self, task: &str) -> Result<NeuralPolicy> {
        match self {
            DesignLearner::Sac(l) => NeuralPolicy::from_sac(task, l),
            DesignLearner::CrossQ(l) => NeuralPolicy::from_crossq(task, l),
        }
    }
}

impl Agent for DesignLearner {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;

    fn act(&mut self, obs: &Vec<f32>, explore: bool) -> Result<Vec<f32>> {
        match self {
            DesignLearner::Sac(l) => l.act(obs, explore),
            DesignLearner::CrossQ(l) => l.act(obs, explore),
        }
    }

    fn observe(&mut self, transition: &Transition<'_, Vec<f32>, Vec<f32>>) -> Result<()> {
        match self {
            DesignLearner::Sac(l) => l.observe(transition),
            DesignLearner::CrossQ(l) => l.observe(transition),
        }
    }

    fn end_episode(&mut self) {
        match self {
            DesignLearner::Sac(l) => l.end_episode(),
            DesignLearner::CrossQ(l) => l.end_episode(),
        }
    }
}
