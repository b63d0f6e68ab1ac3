//! The light snake with a student's agent: the light-snake lab's snake, arena and trials, one
//! decision per step of the runner, with the lab's trial records and state-graph counts. The
//! page's clock counts physics steps; [`StudentLightSnake::advance`] turns them into decisions
//! as the lab does (`env.steps_per_decision()` of them per decision).

use crate::agent::Mode;
use crate::env::TimeLimit;
use crate::env::light_snake::{ArenaKind, LightSnakeEnv};
use crate::error::Result;
use crate::lab::light_snake::{LightSnakeLabConfig, StateGraph, TrialRecord, end_name, mode_name};

use super::{Episodes, StudentAgent};

/// The light-snake lab's config run by a student's agent `A` (learning settings unused).
pub struct StudentLightSnake<A> {
    config: LightSnakeLabConfig,
    env: TimeLimit<LightSnakeEnv>,
    agent: A,
    episodes: Episodes<usize>,
    /// Clock steps not yet worth a whole decision.
    credit: usize,
    trials: Vec<TrialRecord>,
    graphs: [StateGraph; 2],
}

impl<A: StudentAgent<Obs = usize, Action = usize>> StudentLightSnake<A> {
    /// The lab's snake and arena from `config`, checked as the lab checks it, run by `agent`.
    pub fn new(config: LightSnakeLabConfig, agent: A) -> Result<Self> {
        config.validate()?;
        let env = LightSnakeEnv::new(config.env.clone(), config.seed)?;
        Ok(StudentLightSnake {
            env: TimeLimit::new(env, config.trial_decisions())?,
            config,
            agent,
            episodes: Episodes::default(),
            credit: 0,
            trials: Vec::new(),
            graphs: [StateGraph::default(), StateGraph::default()],
        })
    }

    /// Physics steps of the page's clock one decision stands for.
    pub fn steps_per_decision(&self) -> usize {
        self.config.env.steps_per_decision()
    }

    /// Moves the clock on by `steps` physics steps, taking a decision (training, or with
    /// `greedy` acting greedily) for each whole [`Self::steps_per_decision`]; returns `steps`.
    pub fn advance(&mut self, steps: usize, greedy: bool) -> Result<usize> {
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        self.credit = self.credit.saturating_add(steps);
        while self.credit >= self.steps_per_decision() {
            self.credit -= self.steps_per_decision();
            self.decide(mode)?;
        }
        Ok(steps)
    }

    /// One decision through the runner, with the lab's bookkeeping.
    fn decide(&mut self, mode: Mode) -> Result<()> {
        self.episodes.start(&mut self.agent, mode)?;
        let epsilon = if mode == Mode::Greedy { 0.0 } else { self.agent.epsilon()? };
        let ended = self.episodes.step(&mut self.env, &mut self.agent, mode, None)?;
        let env = &self.env.inner;
        if let Some((from, to)) = env.last_transition() {
            self.graphs[env.config().arena.index()].record(from, to);
        }
        if let Some(stats) = ended {
            self.trials.push(TrialRecord {
                trial: self.trials.len() + 1,
                mode: mode_name(mode).into(),
                arena: env.config().arena,
                reward_preset: env.config().reward,
                decisions: stats.steps,
                total_reward: stats.total_reward,
                seconds: env.trial_time(),
                end: end_name(env.trial_end()),
                epsilon,
            });
        }
        Ok(())
    }

    /// The config it runs.
    pub fn config(&self) -> &LightSnakeLabConfig {
        &self.config
    }

    /// The snake, its arena and the light.
    pub fn env(&self) -> &LightSnakeEnv {
        &self.env.inner
    }

    /// The agent.
    pub fn agent_mut(&mut self) -> &mut A {
        &mut self.agent
    }

    /// True while the running trial is a greedy one.
    pub fn watching(&self) -> bool {
        self.episodes.mode() == Mode::Greedy
    }

    /// Finished trials, oldest first, as the light-snake lab records them.
    pub fn history(&self) -> &[TrialRecord] {
        &self.trials
    }

    /// Counts of `arena`'s state graph.
    pub fn graph(&self, arena: ArenaKind) -> &StateGraph {
        &self.graphs[arena.index()]
    }

    /// Forgets the counted state transitions.
    pub fn clear_graphs(&mut self) {
        self.graphs = [StateGraph::default(), StateGraph::default()];
    }
}
