//! The Snake lab's learners behind one interface: tabular Q-learning on the 11-bit state and DQN
//! on float features (the 11 bits, or the whole board), each training on its own map env with its
//! episode history and greedy evaluations.

use serde::{Deserialize, Serialize};

use crate::agent::dqn::{Dqn, DqnConfig};
use crate::agent::dqn_update::DqnUpdate;
use crate::agent::q_table::{EpsilonSchedule, QLearning, QLearningConfig};
use crate::agent::{Mode, Runner};
use crate::env::Env;
use crate::env::snake::{End, Featured, Features, MapConfig, MapEnv};
use crate::env::snake::{Game, STATE_COUNT};
use crate::error::Result;
use crate::export::c_mlp::CChoice;
use crate::lab::History;
use crate::lab::snake_game::leaderboard::Spread;
use crate::lab::snake_game::rollout::play_games;
use crate::planner::snake::SnakePolicy;

mod agents;
mod snapshot;
pub use agents::{GreedyNet, GreedyTable, OnMapEnv, SnakeAgent, SnakeDqn};
pub use snapshot::{LearnerState, Snapshotted};

/// Seeds of the evaluation games: apart from training and race seeds.
pub const EVAL_SEED: u64 = 1_000_000;

/// The task name saved tables carry (the same table drives both maps).
pub const TABLE_TASK: &str = "snake/state-bits";

/// The tabular learner's defaults, tuned on 10×10 (see BENCHMARKS.md): α 0.3, γ 0.9, ε from 1
/// decaying by 0.995 per episode.
pub fn snake_learning() -> QLearningConfig {
    QLearningConfig {
        learning_rate: 0.3,
        discount: 0.9,
        epsilon: EpsilonSchedule { start: 1.0, decay: 0.995, min: 0.0 },
        initial_value: 0.0,
    }
}

/// DQN's defaults for Snake (CleanRL's otherwise): (64, 64) ReLU, Adam 1e-3, γ 0.99, batch 64,
/// 50,000 replay, training every step from step 1,000, target copy every 500 steps, ε from 1 to
/// 0.01 over the first 30,000 steps. γ 0.99 rather than 0.9: on 8×8 after 100,000 steps it gave
/// mean length 47.1 / 47.5 against 32.0 / 30.9 on the `safe-moves` features (seeds 0, 1) and
/// 19.4 / 18.8 against 17.9 / 18.3 on the 11 state features (`examples/snake_dqn_curve.rs`).
pub fn snake_dqn() -> DqnConfig {
    DqnConfig {
        hidden: vec![64, 64],
        learning_rate: 1e-3,
        buffer_size: 50_000,
        gamma: 0.99,
        target_network_frequency: 500,
        batch_size: 64,
        start_e: 1.0,
        end_e: 0.01,
        exploration_fraction: 0.3,
        total_timesteps: 100_000,
        learning_starts: 1_000,
        train_frequency: 1,
        ..DqnConfig::default()
    }
}

/// One finished training episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// 1-based.
    pub episode: usize,
    /// Final body length.
    pub length: usize,
    /// Moves made.
    pub steps: usize,
    /// Reward summed.
    pub total_reward: f64,
    /// ε the episode started with.
    pub epsilon: f64,
    /// How it ended.
    pub end: End,
}

/// A greedy evaluation (the learning curve without exploration).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
// Its TypeScript name (the light-snake lab has an `Evaluation` too); JSON never shows it.
#[serde(rename = "SnakeLearnerEvaluation")]
pub struct Evaluation {
    /// Training episodes done when it ran.
    pub episode: usize,
    /// Training steps done when it ran.
    pub steps_trained: u64,
    /// Final body length over the games.
    pub length: Spread,
    /// Moves made over the games.
    pub steps: Spread,
}

/// What one training call did.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrainAdvance {
    /// Environment steps taken in the call.
    pub steps: usize,
    /// Training episodes that ended during the call.
    pub episodes_finished: usize,
    /// Evaluations run during the call.
    pub evaluations: usize,
}

/// A learner, its training env, its history and its evaluations.
pub struct Learner<A: SnakeAgent, E: OnMapEnv<Obs = A::Obs>> {
    /// The learner.
    pub agent: A,
    env: E,
    runner: Runner<E::Obs>,
    map: MapConfig,
    eval_every: usize,
    eval_games: usize,
    steps_trained: u64,
    /// ε the running episode started with (kept across training calls, so the record does not
    /// depend on where one call ended and the next began).
    episode_epsilon: f64,
    history: History<EpisodeRecord>,
    evaluations: Vec<Evaluation>,
}

/// Tabular Q-learning on the 11-bit state.
pub type TabularLearner = Learner<QLearning, MapEnv>;
/// DQN on float features.
pub type DqnLearner = Learner<SnakeDqn, Featured>;

impl TabularLearner {
    /// A tabular learner on `map`, seeded with `seed`.
    pub fn tabular(
        map: &MapConfig,
        config: QLearningConfig,
        seed: u64,
        eval_every: usize,
        eval_games: usize,
    ) -> Result<Self> {
        let agent = QLearning::new(STATE_COUNT, 3, config, seed)?;
        Learner::new(agent, MapEnv::new(map, seed)?, map, eval_every, eval_games)
    }
}

impl DqnLearner {
    /// A DQN learner on `map`, seeded with `seed`.
    pub fn dqn(
        map: &MapConfig,
        config: DqnConfig,
        features: Features,
        seed: u64,
        eval_every: usize,
        eval_games: usize,
    ) -> Result<Self> {
        let env = Featured { map_env: MapEnv::new(map, seed)?, features };
        let dqn = Dqn::new(&env.observation_space(), &env.action_space(), config, seed)?;
        Learner::new(SnakeDqn { dqn, features }, env, map, eval_every, eval_games)
    }
}

impl DqnLearner {
    /// What DQN's newest gradient step did (see [`Dqn::last_update`]), with the greedy action
    /// at the observation its next training step acts on.
    pub fn last_update(&mut self) -> Option<DqnUpdate> {
        let current = self.runner.obs().cloned();
        self.agent.dqn.last_update(current.as_deref())
    }
}

/// A learner of either kind, as the lab drives it.
pub trait LearnerOps {
    /// Up to `steps` training steps (episodes run on across calls), with a greedy evaluation
    /// every `eval_every` finished episodes.
    fn train(&mut self, steps: usize) -> Result<TrainAdvance>;
    /// Trains until `episodes` more episodes have finished.
    fn train_episodes(&mut self, episodes: usize) -> Result<TrainAdvance>;
    /// Plays `eval_games` greedy games on the evaluation seeds and records their spread.
    fn evaluate(&mut self) -> Result<&Evaluation>;
    /// Finished training episodes.
    fn history(&self) -> &History<EpisodeRecord>;
    /// Evaluations so far, oldest first.
    fn evaluations(&self) -> &[Evaluation];
    /// Environment steps trained.
    fn steps_trained(&self) -> u64;
    /// What the leaderboard says of its training.
    fn training_note(&self) -> String;
    /// Current exploration rate ε.
    fn epsilon(&self) -> f64;
    /// Q(state, straight / left / right) for `game`.
    fn q_values(&mut self, game: &Game) -> Result<[f64; 3]>;
    /// A frozen copy acting greedily (first best action on ties).
    fn greedy_policy(&self) -> Box<dyn SnakePolicy>;
    /// The learned policy as a versioned JSON policy file.
    fn export_json(&self) -> String;
    /// Loads a policy file; refuses one for another task or shape, keeping what it has.
    fn import_json(&mut self, json: &str) -> Result<()>;
    /// The learned policy as a C header (see [`SnakeAgent::export_c`]).
    fn export_c(&self, choice: CChoice) -> Result<String>;
    /// The learned policy as ONNX (see [`SnakeAgent::export_onnx`]).
    fn export_onnx(&self) -> Result<Vec<u8>>;
}

impl<A: SnakeAgent, E: OnMapEnv<Obs = A::Obs>> Learner<A, E>
where
    E::Obs: Clone,
{
    fn new(
        agent: A,
        env: E,
        map: &MapConfig,
        eval_every: usize,
        eval_games: usize,
    ) -> Result<Self> {
        Ok(Learner {
            agent,
            env,
            runner: Runner::default(),
            map: map.clone(),
            eval_every,
            eval_games: eval_games.max(1),
            steps_trained: 0,
            episode_epsilon: 0.0,
            history: History::default(),
            evaluations: Vec::new(),
        })
    }

    fn train_until(&mut self, steps: usize, episodes: usize) -> Result<TrainAdvance> {
        let mut done = TrainAdvance::default();
        while done.steps < steps && done.episodes_finished < episodes {
            if !self.runner.in_episode() {
                self.episode_epsilon = self.agent.epsilon();
            }
            let ended = self.runner.step(&mut self.env, &mut self.agent, Mode::Train, None)?;
            self.steps_trained += 1;
            done.steps += 1;
            if let Some(stats) = ended {
                let map_env = self.env.map_env();
                let end = map_env.end(stats.truncated).unwrap_or(End::Starved);
                self.history.push(EpisodeRecord {
                    episode: self.history.total() + 1,
                    length: map_env.length(),
                    steps: stats.steps,
                    total_reward: stats.total_reward,
                    epsilon: self.episode_epsilon,
                    end,
                });
                done.episodes_finished += 1;
                if self.eval_every > 0 && self.history.total().is_multiple_of(self.eval_every) {
                    self.evaluate()?;
                    done.evaluations += 1;
                }
            }
        }
        Ok(done)
    }
}

impl<A: SnakeAgent, E: OnMapEnv<Obs = A::Obs>> LearnerOps for Learner<A, E>
where
    E::Obs: Clone,
{
    fn train(&mut self, steps: usize) -> Result<TrainAdvance> {
        self.train_until(steps, usize::MAX)
    }

    fn train_episodes(&mut self, episodes: usize) -> Result<TrainAdvance> {
        self.train_until(usize::MAX, episodes)
    }

    fn evaluate(&mut self) -> Result<&Evaluation> {
        let mut map_env = MapEnv::new(&self.map, EVAL_SEED)?;
        let mut policy = self.agent.greedy_policy();
        let results = play_games(&mut map_env, policy.as_mut(), self.eval_games, EVAL_SEED)?;
        self.evaluations.push(Evaluation {
            episode: self.history.total(),
            steps_trained: self.steps_trained,
            length: Spread::of(results.iter().map(|r| r.length as f64)),
            steps: Spread::of(results.iter().map(|r| r.steps as f64)),
        });
        Ok(&self.evaluations[self.evaluations.len() - 1])
    }

    fn history(&self) -> &History<EpisodeRecord> {
        &self.history
    }

    fn evaluations(&self) -> &[Evaluation] {
        &self.evaluations
    }

    fn steps_trained(&self) -> u64 {
        self.steps_trained
    }

    fn training_note(&self) -> String {
        format!(
            "{} training episodes, {} steps, observes {}",
            self.history.total(),
            self.steps_trained,
            self.agent.observes()
        )
    }

    fn epsilon(&self) -> f64 {
        self.agent.epsilon()
    }

    fn q_values(&mut self, game: &Game) -> Result<[f64; 3]> {
        self.agent.q_values(game)
    }

    fn greedy_policy(&self) -> Box<dyn SnakePolicy> {
        self.agent.greedy_policy()
    }

    fn export_json(&self) -> String {
        self.agent.export_json()
    }

    fn import_json(&mut self, json: &str) -> Result<()> {
        self.agent.import_json(json)
    }

    fn export_c(&self, choice: CChoice) -> Result<String> {
        self.agent.export_c(choice)
    }

    fn export_onnx(&self) -> Result<Vec<u8>> {
        self.agent.export_onnx()
    }
}
