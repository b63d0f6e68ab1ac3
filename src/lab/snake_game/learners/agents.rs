//! The two learners the Snake lab trains, as it drives them: tabular Q-learning on the 11-bit
//! state and DQN on [`Features`] of the view, with their greedy copies, exports and the maps
//! they train on.

use super::TABLE_TASK;
use crate::agent::dqn::Dqn;
use crate::agent::q_table::{QLearning, QTable};
use crate::agent::{Agent, Transition};
use crate::env::Env;
use crate::env::snake::{
    Featured, Features, Game, MapEnv, Observe, STATE_COUNT, StateBits, state_bits,
};
use crate::error::{Error, Result};
use crate::export::c_mlp::{self, CChoice};
use crate::export::int8::MEASURED_OBSERVATIONS;
use crate::export::neural::NeuralPolicy;
use crate::export::policy_file::{self, Expect};
use crate::export::{c_table, onnx};
use crate::lab::policy::PolicyFile;
use crate::nn::{QNet, Tape};
use crate::planner::snake::SnakePolicy;

/// What the lab needs of a learner besides [`Agent`].
pub trait SnakeAgent: Agent<Action = usize> {
    /// Current exploration rate ε.
    fn epsilon(&self) -> f64;
    /// Q(state, straight / left / right) for `game` as this learner observes it.
    fn q_values(&mut self, game: &Game) -> Result<[f64; 3]>;
    /// A frozen copy acting greedily (first best action on ties).
    fn greedy_policy(&self) -> Box<dyn SnakePolicy>;
    /// The learned policy as a versioned JSON policy file.
    fn export_json(&self) -> String;
    /// Refuses a file for another task or shape, keeping what it has.
    fn import_json(&mut self, json: &str) -> Result<()>;
    /// The learned policy as a C header a sketch compiles (`choice` is about networks: a table
    /// has no weights to shrink and no tanh).
    fn export_c(&self, choice: CChoice) -> Result<String>;
    /// The learned policy as ONNX; refused for a table, which has no network to write.
    fn export_onnx(&self) -> Result<Vec<u8>>;
    /// What it observes, named as its saved policies name it (`state-bits`, or a [`Features`]
    /// name).
    fn observes(&self) -> &'static str;
}

/// A Q-table acting greedily (first best action on ties) on the 11-bit state.
#[derive(Clone, Debug)]
pub struct GreedyTable(pub QTable);

impl SnakePolicy for GreedyTable {
    fn act(&mut self, game: &Game) -> Result<usize> {
        Ok(self.0.argmax(state_bits(game)))
    }
}

impl SnakeAgent for QLearning {
    fn epsilon(&self) -> f64 {
        QLearning::epsilon(self)
    }

    fn q_values(&mut self, game: &Game) -> Result<[f64; 3]> {
        let row = self.table().row(state_bits(game));
        Ok([row[0], row[1], row[2]])
    }

    fn greedy_policy(&self) -> Box<dyn SnakePolicy> {
        Box::new(GreedyTable(self.table().clone()))
    }

    fn export_json(&self) -> String {
        policy_file::to_json(TABLE_TASK, "q-table", &[STATE_COUNT, 3], self.table())
    }

    fn import_json(&mut self, json: &str) -> Result<()> {
        let table: QTable = policy_file::from_json(
            json,
            &Expect { task: TABLE_TASK, kind: "q-table", shape: &[STATE_COUNT, 3] },
        )?;
        self.set_table(table)
    }

    fn export_c(&self, _: CChoice) -> Result<String> {
        Ok(c_table::snake_game_header(self.table(), TABLE_TASK))
    }

    fn export_onnx(&self) -> Result<Vec<u8>> {
        Err(Error::config("learner", "the tabular learner's policy is a table: export it as C"))
    }

    fn observes(&self) -> &'static str {
        StateBits::NAME
    }
}

/// A Q-network acting greedily on `features`.
#[derive(Clone, Debug)]
pub struct GreedyNet {
    /// The Q-network.
    pub net: QNet,
    /// How it observes the game.
    pub features: Features,
    tape: Tape,
}

impl GreedyNet {
    /// A greedy policy over `net`, observing through `features`.
    pub fn new(net: QNet, features: Features) -> Self {
        GreedyNet { net, features, tape: Tape::default() }
    }
}

impl SnakePolicy for GreedyNet {
    fn act(&mut self, game: &Game) -> Result<usize> {
        Ok(self.net.greedy(&self.features.encode(game), &mut self.tape))
    }
}

/// DQN observing [`Features`] of the view.
#[derive(Clone, Debug)]
pub struct SnakeDqn {
    /// The DQN learner.
    pub dqn: Dqn,
    /// How it observes the game.
    pub features: Features,
}

impl SnakeDqn {
    fn task(&self) -> String {
        format!("snake/{}", self.features.name())
    }

    /// The Q-network as the C and ONNX writers read it.
    pub fn neural_policy(&self) -> NeuralPolicy {
        NeuralPolicy::from_q_net(&self.task(), self.dqn.q_net())
    }
}

impl Agent for SnakeDqn {
    type Obs = Vec<f32>;
    type Action = usize;

    fn act(&mut self, obs: &Vec<f32>, explore: bool) -> Result<usize> {
        self.dqn.act(obs, explore)
    }

    fn observe(&mut self, t: &Transition<'_, Vec<f32>, usize>) -> Result<()> {
        self.dqn.observe(t)
    }

    fn end_episode(&mut self) {
        self.dqn.end_episode()
    }
}

impl SnakeAgent for SnakeDqn {
    fn epsilon(&self) -> f64 {
        self.dqn.epsilon()
    }

    fn q_values(&mut self, game: &Game) -> Result<[f64; 3]> {
        let q = self.dqn.q_values(&self.features.encode(game))?;
        Ok([q[0] as f64, q[1] as f64, q[2] as f64])
    }

    fn greedy_policy(&self) -> Box<dyn SnakePolicy> {
        Box::new(GreedyNet::new(self.dqn.q_net().clone(), self.features))
    }

    fn export_json(&self) -> String {
        self.dqn.export_policy(&self.task())
    }

    fn import_json(&mut self, json: &str) -> Result<()> {
        let task = self.task();
        self.dqn.import_policy(&task, json)
    }

    fn export_c(&self, choice: CChoice) -> Result<String> {
        let observations = self.dqn.buffer().recent_observations(MEASURED_OBSERVATIONS);
        c_mlp::export(&self.neural_policy(), choice, &observations)
    }

    fn export_onnx(&self) -> Result<Vec<u8>> {
        Ok(onnx::model(&self.neural_policy()))
    }

    fn observes(&self) -> &'static str {
        self.features.name()
    }
}

/// Environments that are a map env underneath, so records can read length and ending.
pub trait OnMapEnv: Env<Action = usize> {
    /// The map env underneath.
    fn map_env(&self) -> &MapEnv;
    /// The map env underneath, to put a snapshot's generator back.
    fn map_env_mut(&mut self) -> &mut MapEnv;
}

impl OnMapEnv for MapEnv {
    fn map_env(&self) -> &MapEnv {
        self
    }

    fn map_env_mut(&mut self) -> &mut MapEnv {
        self
    }
}

impl OnMapEnv for Featured {
    fn map_env(&self) -> &MapEnv {
        &self.map_env
    }

    fn map_env_mut(&mut self) -> &mut MapEnv {
        &mut self.map_env
    }
}
