//! A deep learner's policy as a versioned policy file ([`crate::export::policy_file`]): SAC's
//! actor, DQN's Q-network. One implementation per learner, shared by every lab that saves it
//! (the deep lab's tasks and the Snake game's DQN), each lab naming its own task.

use crate::agent::dqn::Dqn;
use crate::agent::sac::Sac;
use crate::error::Result;
use crate::export::policy_file::{self, Expect};
use crate::nn::mlp::MlpData;
use crate::nn::nets::ActorData;

/// A learner whose policy a policy file carries.
pub trait PolicyFile {
    /// The learned policy as a policy file for `task`.
    fn export_policy(&self, task: &str) -> String;
    /// Loads a policy file for `task`; one for another task, learner kind or shape is refused
    /// and the current policy kept.
    fn import_policy(&mut self, task: &str, json: &str) -> Result<()>;
}

impl PolicyFile for Sac {
    fn export_policy(&self, task: &str) -> String {
        policy_file::to_json(task, "sac-actor", &self.actor().shape(), &self.actor().to_data())
    }

    fn import_policy(&mut self, task: &str, json: &str) -> Result<()> {
        let shape = self.actor().shape();
        let data: ActorData =
            policy_file::from_json(json, &Expect { task, kind: "sac-actor", shape: &shape })?;
        self.set_actor(&data)
    }
}

impl PolicyFile for Dqn {
    fn export_policy(&self, task: &str) -> String {
        let net = self.q_net().net();
        policy_file::to_json(task, "dqn-qnet", net.sizes(), &net.to_data())
    }

    fn import_policy(&mut self, task: &str, json: &str) -> Result<()> {
        let shape = self.q_net().net().sizes().to_vec();
        let data: MlpData =
            policy_file::from_json(json, &Expect { task, kind: "dqn-qnet", shape: &shape })?;
        self.set_q_net(&data)
    }
}
