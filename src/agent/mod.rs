//! Learners behind one interface, and the one training loop they all run:
//! act → step → store → update.

mod action_box;
pub(crate) mod checks;
pub mod crossq;
pub mod dqn;
pub mod dqn_update;
pub mod nstep;
pub mod q_table;
pub mod q_update;
pub mod replay;
pub mod sac;
pub mod sac_explain;

use serde::{Deserialize, Serialize};

use crate::env::Env;
use crate::error::Result;

/// One step of experience, as the agent stores it.
#[derive(Clone, Debug)]
pub struct Transition<'a, O, A> {
    /// The observation the action was taken in.
    pub obs: &'a O,
    /// The action taken.
    pub action: &'a A,
    /// The reward the step returned.
    pub reward: f64,
    /// The observation after the step.
    pub next_obs: &'a O,
    /// The MDP ended: the target is the reward alone.
    pub terminated: bool,
    /// Cut by a time limit: the target still bootstraps from `next_obs`.
    pub truncated: bool,
}

/// A learner: picks actions and learns from the transitions they led to. [`Runner`] drives
/// one through an [`Env`] whose observation and action types match (its docs have an example).
pub trait Agent {
    /// What the agent observes.
    type Obs;
    /// What the agent does.
    type Action;

    /// Picks an action; `explore` turns the behaviour policy's exploration on.
    fn act(&mut self, obs: &Self::Obs, explore: bool) -> Result<Self::Action>;
    /// Stores one transition and learns from it (now, or when its schedule says).
    fn observe(&mut self, transition: &Transition<'_, Self::Obs, Self::Action>) -> Result<()>;
    /// Called after each training episode (exploration schedules advance here).
    fn end_episode(&mut self) {}
}

/// What an episode amounted to.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeStats {
    /// Number of steps taken (the paper's "path length").
    pub steps: usize,
    /// Sum of rewards (the paper's "cumulative reward").
    pub total_reward: f64,
    /// The episode ended the MDP (a goal or a failure).
    pub terminated: bool,
    /// The episode hit its step limit.
    pub truncated: bool,
}

/// How an episode is run.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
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
///
/// ```
/// use snakelab::agent::q_table::{QLearning, QLearningConfig};
/// use snakelab::agent::{Mode, Runner};
/// use snakelab::env::{Env, Step};
/// use snakelab::error::Result;
/// use snakelab::space::Space;
///
/// /// Five cells in a row: action 0 steps right, 1 steps left; the right end pays 1.
/// struct Corridor(usize);
///
/// impl Env for Corridor {
///     type Obs = usize;
///     type Action = usize;
///     fn observation_space(&self) -> Space {
///         Space::Discrete { n: 5 }
///     }
///     fn action_space(&self) -> Space {
///         Space::Discrete { n: 2 }
///     }
///     fn reset(&mut self, _seed: Option<u64>) -> usize {
///         self.0 = 0;
///         0
///     }
///     fn step(&mut self, action: &usize) -> Result<Step<usize>> {
///         self.0 = if *action == 0 { self.0 + 1 } else { self.0.saturating_sub(1) };
///         let end = self.0 == 4;
///         let reward = if end { 1.0 } else { 0.0 };
///         Ok(Step { obs: self.0, reward, terminated: end, truncated: false })
///     }
/// }
///
/// let mut env = Corridor(0);
/// let mut agent = QLearning::new(5, 2, QLearningConfig::default(), 1)?;
/// let mut runner = Runner::default();
/// let mut episodes = 0;
/// while episodes < 10 {
///     // One step of act → step → store → update; `Some` when it ended the episode.
///     if let Some(stats) = runner.step(&mut env, &mut agent, Mode::Train, None)? {
///         assert!(stats.terminated && stats.total_reward == 1.0);
///         episodes += 1;
///     }
/// }
/// assert_eq!(agent.episodes_done(), 10);
/// # Ok::<(), snakelab::error::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Runner<O> {
    obs: Option<O>,
    /// The observation the last step acted on, kept (moved, never copied) so a page can explain
    /// that step's decision.
    last_obs: Option<O>,
    stats: EpisodeStats,
}

impl<O: Clone> Default for Runner<O> {
    fn default() -> Self {
        Runner { obs: None, last_obs: None, stats: EpisodeStats::empty() }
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

    /// The observation the next step acts on; `None` between episodes (the next step resets).
    pub fn obs(&self) -> Option<&O> {
        self.obs.as_ref()
    }

    /// The observation the last step acted on (`None` before the first step).
    pub fn last_obs(&self) -> Option<&O> {
        self.last_obs.as_ref()
    }

    /// True while an episode is running.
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
        self.last_obs = Some(obs);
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
