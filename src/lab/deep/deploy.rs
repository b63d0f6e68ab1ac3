//! The lab's policy as the robot runs it: C and ONNX written from the learner's network
//! ([`crate::export`]), an int8 export measured on the newest observations of the replay buffer.

use super::{DeepLab, Session};
use crate::error::Result;
use crate::export::c_mlp::{self, CChoice};
use crate::export::int8::MEASURED_OBSERVATIONS;
use crate::export::neural::NeuralPolicy;
use crate::export::onnx;

impl DeepLab {
    /// The policy reduced to what the greedy action needs: SAC's or CrossQ's actor with its
    /// action bounds,
    /// or DQN's Q-network.
    pub fn neural_policy(&self) -> Result<NeuralPolicy> {
        let task = self.task().name();
        match &self.session {
            Session::Sac(t) => NeuralPolicy::from_sac(task, &t.agent),
            Session::CrossQ(t) => NeuralPolicy::from_crossq(task, &t.agent),
            Session::Dqn(t) => Ok(NeuralPolicy::from_q_net(task, t.agent.q_net())),
        }
    }

    /// The newest observations of the replay buffer (up to [`MEASURED_OBSERVATIONS`]).
    pub fn recorded_observations(&self) -> Vec<Vec<f32>> {
        with_trainer!(&self.session, t => t.agent.buffer().recent_observations(MEASURED_OBSERVATIONS))
    }

    /// The policy as a C99 header (functions named after the task: `pendulum_act`, …).
    pub fn export_c(&self, choice: CChoice) -> Result<String> {
        c_mlp::export(&self.neural_policy()?, choice, &self.recorded_observations())
    }

    /// The policy as an ONNX model's bytes.
    pub fn export_onnx(&self) -> Result<Vec<u8>> {
        Ok(onnx::model(&self.neural_policy()?))
    }
}
