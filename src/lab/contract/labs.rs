//! [`Lab`] for each lab, by delegation: every method calls the lab's own, in training mode.

use super::{Clock, Lab, LabInfo, Records, to_json};
use crate::agent::Mode;
use crate::env::{cartpole, pendulum};
use crate::error::Result;
use crate::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
use crate::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use crate::lab::maze::{MazeLab, MazeLabConfig};
use crate::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};

/// Whether a record's flag is set, as a number.
fn flag(set: bool) -> f64 {
    if set { 1.0 } else { 0.0 }
}

const MAZE_FIELDS: &[&str; 4] = &["steps", "total_reward", "reached_goal", "epsilon"];

impl Lab for MazeLab {
    fn from_config_json(json: &str, seed: u64) -> Result<Self> {
        MazeLab::new(MazeLabConfig { seed, ..MazeLabConfig::from_json(json)? })
    }

    fn restore(bytes: &[u8]) -> Result<Self> {
        MazeLab::restore(bytes)
    }

    fn info(&self) -> LabInfo {
        LabInfo {
            lab: "maze",
            task: "maze",
            clock: Clock { step: "move", seconds_per_step: None },
            record: "episode",
            fields: MAZE_FIELDS,
            steps_field: "steps",
            config: to_json(self.config()),
        }
    }

    fn advance(&mut self, steps: usize) -> Result<usize> {
        Ok(MazeLab::advance(self, steps, Mode::Train)?.steps)
    }

    fn record_count(&self) -> usize {
        self.history().total()
    }

    fn records_since(&self, from: usize) -> Records {
        let history = self.history();
        let first = from.max(history.dropped()) + 1;
        Records::collect(MAZE_FIELDS, first, history.since(from), |e| {
            [e.steps as f64, e.total_reward, flag(e.reached_goal), e.epsilon]
        })
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        Ok(MazeLab::snapshot(self))
    }
}

const LIGHT_SNAKE_FIELDS: &[&str; 4] = &["decisions", "total_reward", "seconds", "epsilon"];

impl Lab for LightSnakeLab {
    fn from_config_json(json: &str, seed: u64) -> Result<Self> {
        LightSnakeLab::new(LightSnakeLabConfig { seed, ..LightSnakeLabConfig::from_json(json)? })
    }

    fn restore(bytes: &[u8]) -> Result<Self> {
        LightSnakeLab::restore(bytes)
    }

    fn info(&self) -> LabInfo {
        // The env's config, not the built one: the reward and arena may have been switched.
        let env = self.env().config();
        let config = LightSnakeLabConfig { env: env.clone(), ..self.config().clone() };
        LabInfo {
            lab: "light-snake",
            task: "light-snake",
            clock: Clock {
                step: "decision",
                seconds_per_step: Some(env.steps_per_decision() as f64 * env.world.dt),
            },
            record: "trial",
            fields: LIGHT_SNAKE_FIELDS,
            steps_field: "decisions",
            config: to_json(&config),
        }
    }

    fn advance(&mut self, steps: usize) -> Result<usize> {
        Ok(self.advance_decisions(steps, Mode::Train)?.decisions)
    }

    fn record_count(&self) -> usize {
        self.history().len()
    }

    fn records_since(&self, from: usize) -> Records {
        let history = self.history();
        let from = from.min(history.len());
        Records::collect(LIGHT_SNAKE_FIELDS, from + 1, history[from..].iter(), |t| {
            [t.decisions as f64, t.total_reward, t.seconds, t.epsilon]
        })
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        LightSnakeLab::snapshot(self)
    }
}

const DEEP_FIELDS: &[&str; 4] = &["steps", "total_reward", "terminated", "end_step"];
const CRAWLER_FIELDS: &[&str; 5] = &["steps", "total_reward", "terminated", "end_step", "distance"];

impl Lab for DeepLab {
    fn from_config_json(json: &str, seed: u64) -> Result<Self> {
        DeepLab::new(DeepLabConfig { seed, ..DeepLabConfig::from_json(json)? })
    }

    fn restore(bytes: &[u8]) -> Result<Self> {
        DeepLab::restore(bytes)
    }

    fn info(&self) -> LabInfo {
        let config = self.config();
        let clock = match config.task {
            DeepTask::Pendulum => Clock { step: "step", seconds_per_step: Some(pendulum::DT) },
            DeepTask::Cartpole => Clock { step: "step", seconds_per_step: Some(cartpole::TAU) },
            DeepTask::Crawler => Clock {
                step: "action",
                seconds_per_step: Some(
                    config.crawler.steps_per_action() as f64 * config.crawler.world.dt,
                ),
            },
        };
        let fields: &'static [&'static str] = match config.task {
            DeepTask::Crawler => CRAWLER_FIELDS,
            _ => DEEP_FIELDS,
        };
        LabInfo {
            lab: "deep",
            task: config.task.name(),
            clock,
            record: "episode",
            fields,
            steps_field: "steps",
            config: to_json(config),
        }
    }

    fn advance(&mut self, steps: usize) -> Result<usize> {
        Ok(DeepLab::advance(self, steps, Mode::Train)?.steps)
    }

    fn record_count(&self) -> usize {
        self.history().len()
    }

    fn records_since(&self, from: usize) -> Records {
        let history = self.history();
        let from = from.min(history.len());
        let episodes = history[from..].iter();
        match self.task() {
            DeepTask::Crawler => Records::collect(CRAWLER_FIELDS, from + 1, episodes, |e| {
                let distance = e.distance.unwrap_or(f64::NAN);
                [e.steps as f64, e.total_reward, flag(e.terminated), e.end_step as f64, distance]
            }),
            _ => Records::collect(DEEP_FIELDS, from + 1, episodes, |e| {
                [e.steps as f64, e.total_reward, flag(e.terminated), e.end_step as f64]
            }),
        }
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        DeepLab::snapshot(self)
    }
}

const SNAKE_FIELDS: &[&str; 4] = &["length", "steps", "total_reward", "epsilon"];

impl SnakeGameLab {
    /// The learner whose curve the contract reports: the first learner among the racers, the
    /// tabular one (which always trains) when none races.
    fn curve_learner(&self) -> LearnerKind {
        self.config()
            .racers
            .iter()
            .find_map(|r| match r {
                AgentKind::Learner(l) => Some(*l),
                AgentKind::Planner(_) => None,
            })
            .unwrap_or(LearnerKind::TabularQ)
    }

    fn learner_kinds(&self) -> impl Iterator<Item = LearnerKind> + '_ {
        [LearnerKind::TabularQ, LearnerKind::Dqn].into_iter().filter(|&l| self.learner(l).is_ok())
    }
}

impl Lab for SnakeGameLab {
    fn from_config_json(json: &str, seed: u64) -> Result<Self> {
        let config: SnakeGameLabConfig = crate::error::config_from_json(json)?;
        SnakeGameLab::new(SnakeGameLabConfig { seed, ..config })
    }

    fn restore(bytes: &[u8]) -> Result<Self> {
        SnakeGameLab::restore(bytes)
    }

    fn info(&self) -> LabInfo {
        LabInfo {
            lab: "snake-game",
            task: "snake-game",
            clock: Clock { step: "move", seconds_per_step: None },
            record: "episode",
            fields: SNAKE_FIELDS,
            steps_field: "steps",
            config: to_json(self.config()),
        }
    }

    /// Every learner the lab has trains `steps` steps, as the page's clock trains them.
    fn advance(&mut self, steps: usize) -> Result<usize> {
        let (kinds, curve) = (self.learner_kinds().collect::<Vec<_>>(), self.curve_learner());
        let mut taken = 0;
        for kind in kinds {
            let done = self.learner_mut(kind)?.train(steps)?;
            if kind == curve {
                taken = done.steps;
            }
        }
        Ok(taken)
    }

    fn record_count(&self) -> usize {
        self.learner(self.curve_learner()).map_or(0, |l| l.history().total())
    }

    fn records_since(&self, from: usize) -> Records {
        let Ok(learner) = self.learner(self.curve_learner()) else {
            return Records { fields: SNAKE_FIELDS, first: from + 1, values: Vec::new() };
        };
        let history = learner.history();
        let first = from.max(history.dropped()) + 1;
        Records::collect(SNAKE_FIELDS, first, history.since(from), |e| {
            [e.length as f64, e.steps as f64, e.total_reward, e.epsilon]
        })
    }

    fn snapshot(&self) -> Result<Vec<u8>> {
        SnakeGameLab::snapshot(self)
    }
}
