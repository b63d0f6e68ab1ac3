//! Learners behind one interface, and the one training loop they all run:
//! act → step → store → update.

pub(crate) mod checks;
pub mod dqn;
pub mod q_table;
pub mod replay;
pub mod sac;

use serde::{Deserialize, Serialize};

use crate::env::Env;
use crate::error::Result;

/// One step of experience, as the agent stores it.
#[derive(Clone, Debug)]
pub struct Transition<'a, O, A> {
    pub obs: &'a O,
    pub action: &'a A,
    pub reward: f64,
    pub next_obs: &'a O,
    /// The MDP ended: the target is the reward alone.
    pub terminated: bool,
    /// Cut by a time limit: the target still bootstraps from `next_obs`.
    pub truncated: bool,
}

pub trait Agent {
    type Obs;
    type Action;

    /// Picks an action; `explore` turns the behaviour policy's exploration on.
    fn act(&mut self, obs: &Self::Obs, explore: bool) -> Result<Self::Action>;
    /// Stores one transition and learns from it (now, or when its schedule says).
    fn observe(&mut self, transition: &Transition<'_, Self::Obs, Self::Action>) -> Result<()>;
    /// Called after each training episode (exploration schedules advance here).
    fn end_episode(&mut self) {}
}

/// What an episode amounted to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeStats {
    /// Number of steps taken (the paper's "path length").
    pub steps: usize,
    /// Sum of rewards (the paper's "cumulative reward").
    pub total_reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

/// How an episode is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Explore and learn.
    Train,
    /// Act greedily, learn nothing.
    Greedy,
    /// Act with the behaviour policy's exploration, learn nothing.
    Behave,
}

/// Runs episodes one step at a time, so a page can draw between steps; [`run_episode`] is the
/// same loop run to the end of one episode.
#[derive(Clone, Debug)]
pub struct Runner<O> {
    obs: Option<O>,
    stats: EpisodeStats,
}

impl<O: Clone> Default for Runner<O> {
    fn default() -> Self {
        Runner { obs: None, stats: EpisodeStats::empty() }
    }
}

impl EpisodeStats {
    fn empty() -> Self {
        EpisodeStats { steps: 0, total_reward: 0.0, terminated: false, truncated: false }
    }
}

impl<O: Clone> Runner<O> {
    /// The running episode so far (zero before its first step).
    pub fn current(&self) -> &EpisodeStats {
        &self.stats
    }

    pub fn in_episode(&self) -> bool {
        self.obs.is_some()
    }

    /// Drops the running episode; the next step starts a new one.
    pub fn abandon(&mut self) {
        self.obs = None;
        self.stats = EpisodeStats::empty();
    }

    /// One step of act → step → store → update, resetting first when no episode is running.
    /// Returns the episode's stats when this step ended it.
    pub fn step<E, A>(
        &mut self,
        env: &mut E,
        agent: &mut A,
        mode: Mode,
        seed: Option<u64>,
    ) -> Result<Option<EpisodeStats>>
    where
        E: Env<Obs = O>,
        A: Agent<Obs = O, Action = E::Action>,
    {
        let obs = match self.obs.take() {
            Some(obs) => obs,
            None => {
                self.stats = EpisodeStats::empty();
                env.reset(seed)
            }
        };
        let action = agent.act(&obs, mode != Mode::Greedy)?;
        let step = env.step(&action)?;
        if mode == Mode::Train {
            agent.observe(&Transition {
                obs: &obs,
                action: &action,
                reward: step.reward,
                next_obs: &step.obs,
                terminated: step.terminated,
                truncated: step.truncated,
            })?;
        }
        self.stats.steps += 1;
        self.stats.total_reward += step.reward;
        if step.terminated || step.truncated {
            self.stats.terminated = step.terminated;
            self.stats.truncated = step.truncated;
            if mode == Mode::Train {
                agent.end_episode();
            }
            return Ok(Some(std::mem::replace(&mut self.stats, EpisodeStats::empty())));
        }
        self.obs = Some(step.obs);
        Ok(None)
    }
}

/// Runs one whole episode from a fresh reset.
pub fn run_episode<E, A>(
    env: &mut E,
    agent: &mut A,
    mode: Mode,
    seed: Option<u64>,
) -> Result<EpisodeStats>
where
    E: Env,
    A: Agent<Obs = E::Obs, Action = E::Action>,
{
    let mut runner = Runner::default();
    loop {
        if let Some(stats) = runner.step(env, agent, mode, seed)? {
            return Ok(stats);
        }
    }
}
