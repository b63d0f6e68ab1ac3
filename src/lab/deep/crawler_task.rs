//! What only the crawler task has: its pose, travel and commanded rates while it runs, its
//! reward switched live, and the paper's Fig. 4 trace. On another task these are refused with
//! an error naming the task the lab runs.

use serde::{Deserialize, Serialize};

use super::continuous::ContinuousEnv;
use super::trainer::Trainer;
use super::{DeepLab, Session};
use crate::agent::Agent;
use crate::agent::sac_explain::SacExplain;
use crate::env::crawler::{Crawler, CrawlerReward};
use crate::env::{Env, TimeLimit};
use crate::error::{Error, Result};

/// The paper's Fig. 4: the greedy policy run from the start pose, step by step.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CrawlerTrace {
    /// Steps run.
    pub steps: usize,
    /// Reward of each step.
    pub rewards: Vec<f64>,
    /// Commanded joint rates, rad/s, `steps × joints` row by row.
    pub actions: Vec<f32>,
    /// Joint angles after each step, rad, `steps × joints`.
    pub angles: Vec<f32>,
    /// Centre of the last module (the paper's module 6), `[x, y]` in m, at the start and after
    /// each step: `(steps + 1) × 2`.
    pub path: Vec<f32>,
    /// Poses ([`Crawler::pose`]) at the start and after each step: `(steps + 1) × modules × 3`.
    pub poses: Vec<f32>,
    /// Forward travel of the centre of mass at the end, m.
    pub distance: f64,
    /// Reward summed over the run.
    pub total_reward: f64,
}

/// Runs `act` (a greedy policy) for `steps` steps (at most one episode) on `env` from
/// `reset(None)` and records the paper's Fig. 4: the lab's own SAC or CrossQ and a student's
/// agent trace alike.
pub fn trace_crawler(
    env: &mut TimeLimit<Crawler>,
    steps: usize,
    mut act: impl FnMut(&[f32]) -> Result<Vec<f32>>,
) -> Result<CrawlerTrace> {
    let joints = env.inner.config().joints();
    let last = env.inner.config().modules - 1;
    let mut obs = env.reset(None);
    let mut trace = CrawlerTrace::default();
    trace.path.extend(env.inner.module_centre(last));
    trace.poses.extend(env.inner.pose());
    for _ in 0..steps.min(env.max_steps()) {
        let action = act(&obs)?;
        let step = env.step(&action)?;
        trace.rewards.push(step.reward);
        trace.total_reward += step.reward;
        trace.actions.extend(&action[..joints]);
        trace.angles.extend(env.inner.joint_angles());
        trace.path.extend(env.inner.module_centre(last));
        trace.poses.extend(env.inner.pose());
        trace.steps += 1;
        obs = step.obs;
        if step.terminated || step.truncated {
            break;
        }
    }
    trace.distance = env.inner.distance() as f64;
    Ok(trace)
}

impl DeepLab {
    /// The error for a crawler-only call on another task.
    fn not_the_crawler(&self) -> Error {
        Error::config(
            "task",
            format!("only the crawler has this; the lab runs {}", self.task().name()),
        )
    }

    /// The training environment's crawler, whichever learner trains it.
    fn crawler_env(&self) -> Result<&Crawler> {
        let env = match &self.session {
            Session::Sac(t) => t.env.crawler(),
            Session::CrossQ(t) => t.env.crawler(),
            Session::Dqn(_) => None,
        };
        env.ok_or_else(|| self.not_the_crawler())
    }

    /// The running episode's crawler pose ([`Crawler::pose`]: `[x, y, angle]` per module, front
    /// first).
    pub fn crawler_pose(&self) -> Result<Vec<f32>> {
        Ok(self.crawler_env()?.pose())
    }

    /// The running episode's forward travel so far, m.
    pub fn crawler_distance(&self) -> Result<f64> {
        Ok(self.crawler_env()?.distance() as f64)
    }

    /// The commanded joint rates of the running step.
    pub fn crawler_action(&self) -> Result<Vec<f32>> {
        Ok(self.crawler_env()?.last_action().to_vec())
    }

    /// The last step's decision as its learner explains it ([`SacExplain`]: the critics' Q of
    /// the rates it commanded at the observation it acted on, which the runner keeps; α; the
    /// policy there; the last update's losses), or `None` before the first step. Evaluation
    /// only: the training goes on with the same bits.
    pub fn crawler_explain(&self) -> Result<Option<SacExplain>> {
        let action = self.crawler_env()?.last_action();
        match &self.session {
            Session::Sac(t) => t.runner.last_obs().map(|obs| t.agent.explain(obs, action)),
            Session::CrossQ(t) => t.runner.last_obs().map(|obs| t.agent.explain(obs, action)),
            Session::Dqn(_) => return Err(self.not_the_crawler()),
        }
        .transpose()
    }

    /// Switches the crawler's reward (training and evaluation) from the next step on; the
    /// running episode goes on, the replay buffer keeps the old rewards.
    pub fn set_crawler_reward(&mut self, reward: CrawlerReward) -> Result<()> {
        let set = match &mut self.session {
            Session::Sac(t) => set_reward(t, reward),
            Session::CrossQ(t) => set_reward(t, reward),
            Session::Dqn(_) => false,
        };
        if !set {
            return Err(self.not_the_crawler());
        }
        self.config.crawler.reward = reward;
        Ok(())
    }

    /// Runs the greedy policy for `steps` steps (at most one episode) from the start pose on the
    /// evaluation environment and records the paper's Fig. 4 (training is not disturbed).
    pub fn crawler_trace(&mut self, steps: usize) -> Result<CrawlerTrace> {
        let trace = match &mut self.session {
            Session::Sac(t) => trace_greedy(t, steps),
            Session::CrossQ(t) => trace_greedy(t, steps),
            Session::Dqn(_) => None,
        };
        trace.unwrap_or_else(|| Err(self.not_the_crawler()))
    }
}

/// Switches the reward of a crawler trainer's training and evaluation environments; false when
/// the trainer runs another task.
fn set_reward<A>(t: &mut Trainer<ContinuousEnv, A>, reward: CrawlerReward) -> bool {
    match (t.env.crawler_mut(), t.eval_env.crawler_mut()) {
        (Some(env), Some(eval_env)) => {
            env.inner.set_reward(reward);
            eval_env.inner.set_reward(reward);
            true
        }
        _ => false,
    }
}

/// The Fig. 4 trace of a crawler trainer's greedy policy, on its evaluation environment; `None`
/// when the trainer runs another task.
fn trace_greedy<A>(t: &mut Trainer<ContinuousEnv, A>, steps: usize) -> Option<Result<CrawlerTrace>>
where
    A: Agent<Obs = Vec<f32>, Action = Vec<f32>>,
{
    let agent = &mut t.agent;
    let eval_env = t.eval_env.crawler_mut()?;
    Some(trace_crawler(eval_env, steps, |obs| agent.act(&obs.to_vec(), false)))
}
