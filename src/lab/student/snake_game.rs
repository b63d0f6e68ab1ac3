//! The Snake game with a student's agent: it trains on its own map env with the Snake lab's
//! learners' episode records, is evaluated as they are (greedy games on the seeds
//! [`EVAL_SEED`]` + i`, apart from the training and race seeds, summed up by [`Spread`]; once
//! before its first training game too, so a curve starts from the untrained agent), and races
//! greedily on a board of its own, round after round on consecutive seeds.

use crate::agent::Mode;
use crate::env::snake::{End, GameResult, MapEnv, state_bits};
use crate::error::Result;
use crate::lab::History;
use crate::lab::snake_game::leaderboard::Spread;
use crate::lab::snake_game::learners::{EVAL_SEED, EpisodeRecord, Evaluation};
use crate::lab::snake_game::{AgentKind, SnakeGameLabConfig};
use crate::planner::snake::PlannerKind;

use super::{Episodes, StudentAgent};

/// Evaluation steps one [`StudentSnakeGame::advance`] tick takes while an evaluation runs.
const EVAL_STEPS_PER_TICK: usize = 64;

/// A greedy evaluation in progress: its map env, the game being played and the games done.
struct Evaluating {
    map_env: MapEnv,
    episodes: Episodes<usize>,
    games: Vec<GameResult>,
}

/// The Snake lab's config run by a student's agent `A` (its racers and learner settings unused).
pub struct StudentSnakeGame<A> {
    config: SnakeGameLabConfig,
    agent: A,
    train_env: MapEnv,
    training: Episodes<usize>,
    episode_epsilon: f64,
    steps_trained: u64,
    history: History<EpisodeRecord>,
    evaluations: Vec<Evaluation>,
    evaluating: Option<Evaluating>,
    /// Training episodes done when the last evaluation started.
    evaluated: Option<usize>,
    race_env: MapEnv,
    race: Episodes<usize>,
    race_seed: u64,
    race_done: bool,
    race_games: Vec<GameResult>,
}

impl<A: StudentAgent<Obs = usize, Action = usize>> StudentSnakeGame<A> {
    /// The lab's map, seeds and evaluation schedule from `config` (checked as the lab checks
    /// it, whatever its racers), run by `agent`.
    pub fn new(config: SnakeGameLabConfig, agent: A) -> Result<Self> {
        // The lab's racers never play here, so one that fits any map stands in for the check.
        let racers = vec![AgentKind::Planner(PlannerKind::Random)];
        SnakeGameLabConfig { racers, ..config.clone() }.validate()?;
        Ok(StudentSnakeGame {
            train_env: MapEnv::new(&config.map, config.seed)?,
            race_env: MapEnv::new(&config.map, config.seed)?,
            race_seed: config.seed,
            config,
            agent,
            training: Episodes::default(),
            episode_epsilon: 0.0,
            steps_trained: 0,
            history: History::default(),
            evaluations: Vec::new(),
            evaluating: None,
            evaluated: None,
            race: Episodes::default(),
            race_done: false,
            race_games: Vec::new(),
        })
    }

    /// Up to `ticks` ticks: a tick is one training step, or, while an evaluation is due or
    /// running, up to 64 of its greedy steps. Returns the training steps taken.
    pub fn advance(&mut self, ticks: usize) -> Result<usize> {
        let mut trained = 0;
        for _ in 0..ticks {
            if self.evaluating.is_none() && self.evaluation_due() {
                self.evaluated = Some(self.history.total());
                self.evaluating = Some(Evaluating {
                    map_env: MapEnv::new(&self.config.map, EVAL_SEED)?,
                    episodes: Episodes::default(),
                    games: Vec::new(),
                });
            }
            if self.evaluating.is_some() {
                self.evaluate_some(EVAL_STEPS_PER_TICK)?;
            } else {
                self.train_step()?;
                trained += 1;
            }
        }
        Ok(trained)
    }

    /// Due before the first training game and every `eval_every` games after it.
    fn evaluation_due(&self) -> bool {
        let every = self.config.eval_every;
        let episodes = self.history.total();
        every > 0 && self.evaluated != Some(episodes) && episodes.is_multiple_of(every)
    }

    fn train_step(&mut self) -> Result<()> {
        if self.training.start(&mut self.agent, Mode::Train)? {
            self.episode_epsilon = self.agent.epsilon()?;
        }
        let ended = self.training.step(&mut self.train_env, &mut self.agent, Mode::Train, None)?;
        self.steps_trained += 1;
        if let Some(stats) = ended {
            self.history.push(EpisodeRecord {
                episode: self.history.total() + 1,
                length: self.train_env.length(),
                steps: stats.steps,
                total_reward: stats.total_reward,
                epsilon: self.episode_epsilon,
                end: self.train_env.end(stats.truncated).unwrap_or(End::Starved),
            });
        }
        Ok(())
    }

    /// Up to `steps` steps of the running evaluation; records it once its games are played.
    fn evaluate_some(&mut self, steps: usize) -> Result<()> {
        let games = self.config.eval_games.max(1);
        let Some(eval) = self.evaluating.as_mut() else { return Ok(()) };
        for _ in 0..steps {
            let seed = EVAL_SEED.wrapping_add(eval.games.len() as u64);
            let ended =
                eval.episodes.step(&mut eval.map_env, &mut self.agent, Mode::Greedy, Some(seed))?;
            if let Some(stats) = ended {
                let end = eval.map_env.end(stats.truncated).unwrap_or(End::Starved);
                eval.games.push(GameResult {
                    length: eval.map_env.length(),
                    steps: stats.steps,
                    end,
                });
                if eval.games.len() == games {
                    self.evaluations.push(Evaluation {
                        episode: self.history.total(),
                        steps_trained: self.steps_trained,
                        length: Spread::of(eval.games.iter().map(|g| g.length as f64)),
                        steps: Spread::of(eval.games.iter().map(|g| g.steps as f64)),
                    });
                    self.evaluating = None;
                    return Ok(());
                }
            }
        }
        Ok(())
    }

    /// Up to `ticks` moves of the race board, greedily: a finished round's board stays up for
    /// one tick, then the next round (its seed + 1) starts.
    pub fn race_step(&mut self, ticks: usize) -> Result<()> {
        for _ in 0..ticks {
            if self.race_done {
                self.race_reset(Some(self.race_seed.wrapping_add(1)));
                continue;
            }
            let seed = Some(self.race_seed);
            let ended = self.race.step(&mut self.race_env, &mut self.agent, Mode::Greedy, seed)?;
            if let Some(stats) = ended {
                let end = self.race_env.end(stats.truncated).unwrap_or(End::Starved);
                let length = self.race_env.length();
                self.race_games.push(GameResult { length, steps: stats.steps, end });
                self.race_done = true;
            }
        }
        Ok(())
    }

    /// Starts a race round on `seed` (the running round's when `None`).
    pub fn race_reset(&mut self, seed: Option<u64>) {
        self.race_seed = seed.unwrap_or(self.race_seed);
        self.race = Episodes::default();
        self.race_done = false;
    }

    /// The config it runs.
    pub fn config(&self) -> &SnakeGameLabConfig {
        &self.config
    }

    /// The agent.
    pub fn agent_mut(&mut self) -> &mut A {
        &mut self.agent
    }

    /// Finished training episodes, as the Snake lab's learners record them.
    pub fn history(&self) -> &History<EpisodeRecord> {
        &self.history
    }

    /// Greedy evaluations so far, oldest first.
    pub fn evaluations(&self) -> &[Evaluation] {
        &self.evaluations
    }

    /// Training steps taken.
    pub fn steps_trained(&self) -> u64 {
        self.steps_trained
    }

    /// The race board.
    pub fn race_env(&self) -> &MapEnv {
        &self.race_env
    }

    /// The seed of the running race round.
    pub fn race_seed(&self) -> u64 {
        self.race_seed
    }

    /// The race's finished games, oldest first.
    pub fn race_games(&self) -> &[GameResult] {
        &self.race_games
    }

    /// The 11-bit state the agent sees on the race board, while a race game runs.
    pub fn race_state(&self) -> Option<usize> {
        self.race.in_episode().then(|| state_bits(&self.race_env.view()))
    }
}
