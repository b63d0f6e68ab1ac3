//! The learned policies the export tests write out, each briefly trained (so the weights are a
//! learner's, not an initialisation's) and with the 1,000 observations it saw last.

use snakelab::agent::Mode;
use snakelab::agent::crossq::CrossQConfig;
use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::codesign::CodesignConfig;
use snakelab::codesign::job::DesignJob;
use snakelab::codesign::run::CodesignRun;
use snakelab::env::serpent::SerpentConfig;
use snakelab::env::snake::{Features, MapConfig};
use snakelab::export::int8::MEASURED_OBSERVATIONS;
use snakelab::export::neural::NeuralPolicy;
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};
use snakelab::lab::snake_game::learners::{DqnLearner, LearnerOps, snake_dqn};

/// A policy and the observations it is checked on.
pub struct Case {
    /// Names the case in messages and file names.
    pub name: &'static str,
    /// What is exported.
    pub policy: NeuralPolicy,
    /// The newest observations of its replay buffer.
    pub observations: Vec<Vec<f32>>,
    /// The lab's own greedy action on each (SAC's scaled action, DQN's index), where the lab
    /// offers one; `None` where the reference is the network itself.
    pub lab_actions: Option<Vec<Vec<f32>>>,
}

/// Trains just past `learning_starts` so a few hundred updates change the initial weights.
const STEPS: usize = MEASURED_OBSERVATIONS + 300;

fn sac(hidden: &[usize], base: SacConfig) -> SacConfig {
    SacConfig { hidden: hidden.to_vec(), learning_starts: 1000, batch_size: 32, ..base }
}

fn deep(name: &'static str, config: DeepLabConfig) -> Case {
    let mut lab = DeepLab::new(config).expect("lab");
    lab.advance(STEPS, Mode::Train).expect("training");
    let observations = lab.recorded_observations();
    assert_eq!(observations.len(), MEASURED_OBSERVATIONS);
    let actions = observations.iter().map(|o| lab.policy_action(o).expect("action")).collect();
    Case {
        name,
        policy: lab.neural_policy().expect("policy"),
        observations,
        lab_actions: Some(actions),
    }
}

fn snake(name: &'static str, features: Features) -> Case {
    let dqn = DqnConfig { learning_starts: 1000, batch_size: 32, ..snake_dqn() };
    let mut learner =
        DqnLearner::dqn(&MapConfig::default(), dqn, features, 3, 0, 1).expect("learner");
    learner.train(STEPS).expect("training");
    Case {
        name,
        policy: learner.agent.neural_policy(),
        observations: learner.agent.dqn.buffer().recent_observations(MEASURED_OBSERVATIONS),
        lab_actions: None,
    }
}

fn serpent() -> Case {
    let mut config = CodesignConfig::default();
    config.sac = sac(&[64, 64], config.sac.clone());
    config.env = SerpentConfig { episode_steps: 100, ..SerpentConfig::default() };
    config.episodes = STEPS.div_ceil(100);
    let mut run = CodesignRun::new(config).expect("run");
    let spec = run.next_jobs().expect("jobs").remove(0);
    let mut job = DesignJob::new(&spec).expect("job");
    job.advance(STEPS).expect("training");
    Case {
        name: "serpent",
        policy: job.neural_policy().expect("policy"),
        observations: job.recorded_observations(),
        lab_actions: None,
    }
}

/// Every kind of network policy the crate learns.
pub fn all() -> Vec<Case> {
    let pendulum = DeepLabConfig {
        sac: Some(sac(&[64, 64], SacConfig::browser())),
        ..DeepLabConfig::default()
    };
    let crawler = |hidden: &[usize]| DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac(hidden, SacConfig::crawler())),
        ..DeepLabConfig::default()
    };
    // CrossQ's actor is SAC's Gaussian MLP and is exported through the same path.
    let crossq = CrossQConfig {
        critic_hidden: vec![64, 64],
        learning_starts: 1000,
        batch_size: 32,
        ..CrossQConfig::crawler()
    };
    let crawler_crossq = DeepLabConfig {
        task: DeepTask::Crawler,
        algo: Some(Algo::CrossQ),
        crossq: Some(crossq),
        ..DeepLabConfig::default()
    };
    let cartpole = DeepLabConfig {
        task: DeepTask::Cartpole,
        dqn: Some(DqnConfig { learning_starts: 1000, batch_size: 32, ..DqnConfig::browser() }),
        ..DeepLabConfig::default()
    };
    vec![
        deep("pendulum", pendulum),
        deep("crawler_browser", crawler(&[64, 64])),
        deep("crawler_paper", crawler(&[256, 256])),
        deep("crawler_crossq", crawler_crossq),
        serpent(),
        deep("cartpole", cartpole),
        snake("snake_features", Features::StateFeatures),
        snake("snake_grid", Features::Grid),
    ]
}
