//! The crawler with a student's agent: the deep lab's crawler and time limit, trained up to a
//! step budget and then watched, with the deep lab's episode records (distance included).

use crate::agent::{EpisodeStats, Mode};
use crate::env::TimeLimit;
use crate::env::crawler::{self, Crawler};
use crate::error::{Error, Result};
use crate::lab::deep::{CrawlerTrace, DeepEpisode, DeepLabConfig, DeepTask, trace_crawler};

use super::{Episodes, StudentAgent};

/// The deep lab's crawler config run by a student's agent `A` (learner settings unused).
pub struct StudentCrawler<A> {
    config: DeepLabConfig,
    env: TimeLimit<Crawler>,
    agent: A,
    episodes: Episodes<Vec<f32>>,
    budget: u64,
    total_steps: u64,
    history: Vec<DeepEpisode>,
}

impl<A: StudentAgent<Obs = Vec<f32>, Action = Vec<f32>>> StudentCrawler<A> {
    /// The crawler of `config` (whose task must be the crawler), trained for `budget` steps.
    pub fn new(config: DeepLabConfig, budget: u64, agent: A) -> Result<Self> {
        if config.task != DeepTask::Crawler {
            return Err(Error::config("task", "a student's crawler agent runs the crawler task"));
        }
        Ok(StudentCrawler {
            env: Self::make_env(&config)?,
            config,
            agent,
            episodes: Episodes::default(),
            budget,
            total_steps: 0,
            history: Vec::new(),
        })
    }

    fn make_env(config: &DeepLabConfig) -> Result<TimeLimit<Crawler>> {
        let crawler = Crawler::new(config.crawler.clone()).map_err(|e| e.within("crawler"))?;
        TimeLimit::new(crawler, config.max_steps.unwrap_or(crawler::EPISODE_STEPS))
    }

    /// Up to `steps` steps: training until the budget is spent, then (or with `greedy`)
    /// watching. Returns the steps taken (fewer when the budget ran out within the call).
    pub fn advance(&mut self, steps: usize, greedy: bool) -> Result<usize> {
        let greedy = greedy || self.total_steps >= self.budget;
        let room = match greedy {
            true => steps,
            false => {
                steps.min(usize::try_from(self.budget - self.total_steps).unwrap_or(usize::MAX))
            }
        };
        let mode = if greedy { Mode::Greedy } else { Mode::Train };
        for _ in 0..room {
            let ended = self.episodes.step(&mut self.env, &mut self.agent, mode, None)?;
            if greedy {
                continue;
            }
            self.total_steps += 1;
            if let Some(stats) = ended {
                self.record(&stats);
            }
        }
        Ok(room)
    }

    fn record(&mut self, stats: &EpisodeStats) {
        self.history.push(DeepEpisode {
            episode: self.history.len() + 1,
            steps: stats.steps,
            total_reward: stats.total_reward,
            terminated: stats.terminated,
            end_step: self.total_steps,
            distance: Some(self.env.inner.distance() as f64),
        });
    }

    /// The agent acting greedily for `steps` steps from the start pose, on a crawler of its
    /// own (training is not disturbed): the paper's Fig. 4.
    pub fn trace(&mut self, steps: usize) -> Result<CrawlerTrace> {
        let mut env = Self::make_env(&self.config)?;
        // No `begin_episode`: the training episode the agent is in goes on after the trace.
        let agent = &mut self.agent;
        trace_crawler(&mut env, steps, |obs| agent.act(&obs.to_vec(), false))
    }

    /// The config it runs.
    pub fn config(&self) -> &DeepLabConfig {
        &self.config
    }

    /// The crawler.
    pub fn env(&self) -> &Crawler {
        &self.env.inner
    }

    /// The agent.
    pub fn agent_mut(&mut self) -> &mut A {
        &mut self.agent
    }

    /// The running episode so far.
    pub fn current(&self) -> &EpisodeStats {
        self.episodes.current()
    }

    /// True while the running episode is a watched (greedy) one.
    pub fn watching(&self) -> bool {
        self.episodes.mode() == Mode::Greedy
    }

    /// Training steps taken.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Training steps the agent may take before it is only watched.
    pub fn budget(&self) -> u64 {
        self.budget
    }

    /// A new budget (the steps already taken stay).
    pub fn set_budget(&mut self, budget: u64) {
        self.budget = budget;
    }

    /// Finished training episodes, as the deep lab records them.
    pub fn history(&self) -> &[DeepEpisode] {
        &self.history
    }
}
