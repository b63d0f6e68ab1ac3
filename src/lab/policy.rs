//! A deep learner's policy as a versioned policy file ([`crate::export::policy_file`]): SAC's
//! actor, CrossQ's, DQN's Q-network. One implementation per learner, shared by every lab that saves it
//! (the deep lab's tasks and the Snake game's DQN), each lab naming its own task.

use crate::agent::crossq::CrossQ;
use crate::agent::dqn::Dqn;
use crate::agent::sac::Sac;
use crate::error::Result;
use crate::export::policy_file::{self, Expect};
use crate::nn::mlp::MlpData;
use crate::nn::nets::{Actor, ActorData};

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
        actor_file(task, "sac-actor", self.actor())
    }

    fn import_policy(&mut self, task: &str, json: &str) -> Result<()> {
        self.set_actor(&read_actor(task, "sac-actor", json, self.actor())?)
    }
}

/// CrossQ's actor is SAC's Gaussian MLP; its file names its learner, so each lab loads only
/// what its own learner wrote.
impl PolicyFile for CrossQ {
    fn export_policy(&self, task: &str) -> String {
        actor_file(task, "crossq-actor", self.actor())
    }

    fn import_policy(&mut self, task: &str, json: &str) -> Result<()> {
        self.set_actor(&read_actor(task, "crossq-actor", json, self.actor())?)
    }
}

/// An actor as a policy file of `kind`.
fn actor_file(task: &str, kind: &str, actor: &Actor) -> String {
    policy_file::to_json(task, kind, &actor.shape(), &actor.to_data())
}

/// The actor a policy file of `kind` holds, refused unless it is for `task` with `own`'s shape.
fn read_actor(task: &str, kind: &str, json: &str, own: &Actor) -> Result<ActorData> {
    policy_file::from_json(json, &Expect { task, kind, shape: &own.shape() })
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
