//! A student's own agent in a task's lab: the task's environment run through the one
//! [`Runner`] the lab's own learners use, with their history records,
//! their evaluation seeds and spread, and the numbers the task's view draws. Each lab here is
//! generic over any [`StudentAgent`] of its environment's types: the page's agent calls a
//! student's JS module (the wasm layer), the tests wrap a Rust learner.

pub mod crawler;
pub mod light_snake;
pub mod maze;
pub mod snake_game;

use crate::agent::q_table::QLearning;
use crate::agent::{Agent, EpisodeStats, Mode, Runner};
use crate::env::Env;
use crate::error::Result;

/// What a student lab needs of an agent besides [`Agent`]; every method has a default, so any
/// agent becomes one with an empty `impl`.
pub trait StudentAgent: Agent {
    /// Called as each episode starts, before its first `act`; `greedy` for a watched or an
    /// evaluation episode (nothing is learned from it).
    fn begin_episode(&mut self, _greedy: bool) -> Result<()> {
        Ok(())
    }

    /// The exploration rate ε to show (0 when the agent says nothing of it).
    fn epsilon(&mut self) -> Result<f64> {
        Ok(0.0)
    }

    /// Its values, row-major (`values[state * actions + action]`), for the view's Q-table;
    /// `None` when it has none to show.
    fn values(&mut self) -> Result<Option<Vec<f64>>> {
        Ok(None)
    }
}

impl StudentAgent for QLearning {
    fn epsilon(&mut self) -> Result<f64> {
        Ok(QLearning::epsilon(self))
    }

    fn values(&mut self) -> Result<Option<Vec<f64>>> {
        Ok(Some(self.table().values.clone()))
    }
}

/// The runner and the mode of its running episode: a change of mode drops the running episode,
/// and each new episode is announced to the agent before its first step.
#[derive(Clone, Debug)]
pub struct Episodes<O> {
    runner: Runner<O>,
    mode: Mode,
    /// The agent has been told of the episode the next step starts.
    begun: bool,
}

impl<O: Clone> Default for Episodes<O> {
    fn default() -> Self {
        Episodes { runner: Runner::default(), mode: Mode::Train, begun: false }
    }
}

impl<O: Clone> Episodes<O> {
    /// Makes sure an episode in `mode` is running or announced: drops the running one when the
    /// mode changes, and tells the agent of a new one. True when it announced one (so a lab
    /// reads what the agent starts the episode with, ε, after the agent's own `reset`).
    pub fn start<A: StudentAgent>(&mut self, agent: &mut A, mode: Mode) -> Result<bool> {
        if mode != self.mode {
            self.runner.abandon();
            self.mode = mode;
            self.begun = false;
        }
        if self.runner.in_episode() || self.begun {
            return Ok(false);
        }
        agent.begin_episode(mode == Mode::Greedy)?;
        self.begun = true;
        Ok(true)
    }

    /// One step in `mode` (a new episode, announced first, starts from `reset(seed)` when none
    /// is running). Returns the episode's stats when this step ended it.
    pub fn step<E, A>(
        &mut self,
        env: &mut E,
        agent: &mut A,
        mode: Mode,
        seed: Option<u64>,
    ) -> Result<Option<EpisodeStats>>
    where
        E: Env<Obs = O>,
        A: StudentAgent<Obs = O, Action = E::Action>,
    {
        self.start(agent, mode)?;
        // Whatever the step does, the announced episode is now running, over, or (when the
        // agent failed) to be started and announced again.
        self.begun = false;
        self.runner.step(env, agent, mode, seed)
    }

    /// True while an episode is running.
    pub fn in_episode(&self) -> bool {
        self.runner.in_episode()
    }

    /// The running episode so far.
    pub fn current(&self) -> &EpisodeStats {
        self.runner.current()
    }

    /// The mode of the running (or last) episode.
    pub fn mode(&self) -> Mode {
        self.mode
    }
}
