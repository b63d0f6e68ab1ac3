//! One design's training: individual networks (SAC's or CrossQ's), copied from the population's
//! snapshot, learn on the design for its episodes. A job is a pure function of its [`JobSpec`], so it can run on
//! any thread or in any worker and give the same result.

use serde::{Deserialize, Serialize};

use crate::agent::{Mode, Runner};
use crate::codesign::DesignKind;
use crate::codesign::learner::{DesignLearner, LearnerConfig, LearnerNets};
use crate::env::serpent::{SerpentConfig, SerpentEnv};
use crate::env::{Env, TimeLimit};
use crate::error::{Error, Result};
use crate::export::int8::MEASURED_OBSERVATIONS;
use crate::export::neural::NeuralPolicy;

/// What a worker needs besides the design: the environment and learner settings and the
/// population networks at the start of the round (serialised once per round as
/// [`JobSpec::population`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationSnapshot {
    /// The serpent environment's settings.
    pub env: SerpentConfig,
    /// The learner's settings.
    pub learner: LearnerConfig,
    /// The population's networks, which the job's individual networks start from.
    pub nets: LearnerNets,
}

/// One job as the coordinator issues it.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobSpec {
    /// The issuing run's fingerprint ([`crate::codesign::CodesignConfig::fingerprint`]), handed
    /// back in the result.
    pub run: String,
    /// The design's index in the run (0 = the first initial design).
    pub id: usize,
    /// Variable lengths, m.
    pub design: Vec<f64>,
    /// Which proposer the design came from.
    pub kind: DesignKind,
    /// Below 2³² so that it survives a trip through JavaScript.
    pub seed: u64,
    /// Training episodes the job runs.
    pub episodes: usize,
    /// A [`PopulationSnapshot`] as JSON.
    pub population: String,
}

/// What a finished job hands back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobResult {
    /// The run's fingerprint, as the job's [`JobSpec`] gave it.
    pub run: String,
    /// The job's id, as its [`JobSpec`] gave it.
    pub id: usize,
    /// The job's seed, as its [`JobSpec`] gave it: each job of a run has its own, so a result
    /// handed in under another job's id is told apart and refused.
    pub seed: u64,
    /// Return of every training episode, in order.
    pub returns: Vec<f64>,
    /// Every transition, oldest first, in `ReplayBuffer::to_flat`'s layout.
    pub transitions: Vec<f32>,
}

/// Where a job stands, after [`DesignJob::advance`].
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobProgress {
    /// Environment steps taken.
    pub steps_done: u64,
    /// Episodes finished.
    pub episodes_done: usize,
    /// The running episode's return so far.
    pub episode_return: f64,
    /// The last finished episode's return.
    pub last_return: Option<f64>,
    /// True once every episode is done.
    pub done: bool,
}

/// One design's training: individual networks, started from the population's, on the serpent
/// with that design, for the spec's episodes.
pub struct DesignJob {
    run: String,
    id: usize,
    seed: u64,
    episodes: usize,
    env: TimeLimit<SerpentEnv>,
    agent: DesignLearner,
    runner: Runner<Vec<f32>>,
    returns: Vec<f64>,
    steps: u64,
}

impl DesignJob {
    /// The job a spec describes; refuses an unreadable snapshot, a bad design or no episodes.
    pub fn new(spec: &JobSpec) -> Result<DesignJob> {
        let snapshot: PopulationSnapshot =
            crate::error::json_from_str(&spec.population).map_err(|e| {
                Error::Codesign(format!("job {}: unreadable population snapshot: {e}", spec.id))
            })?;
        if spec.episodes == 0 {
            return Err(Error::config("episodes", "a job needs at least one episode"));
        }
        let env = SerpentEnv::new(snapshot.env.clone(), &spec.design)?;
        let steps = snapshot.env.episode_steps;
        let learner = snapshot.learner.for_job(spec.episodes, steps)?;
        let (observations, actions) = (env.observation_space(), env.action_space());
        let mut agent = DesignLearner::new(&observations, &actions, &learner, spec.seed)?;
        agent.load_nets(&snapshot.nets)?;
        Ok(DesignJob {
            run: spec.run.clone(),
            id: spec.id,
            seed: spec.seed,
            episodes: spec.episodes,
            env: TimeLimit::new(env, steps)?,
            agent,
            runner: Runner::default(),
            returns: Vec::new(),
            steps: 0,
        })
    }

    /// The job's id.
    pub fn id(&self) -> usize {
        self.id
    }

    /// True once every episode is done.
    pub fn done(&self) -> bool {
        self.returns.len() >= self.episodes
    }

    /// The serpent it trains on.
    pub fn env(&self) -> &SerpentEnv {
        &self.env.inner
    }

    /// The design's individual actor as the C and ONNX writers read it.
    pub fn neural_policy(&self) -> Result<NeuralPolicy> {
        self.agent.neural_policy(crate::env::serpent::TASK)
    }

    /// The newest observations of the job's replay (what an int8 export is measured on).
    pub fn recorded_observations(&self) -> Vec<Vec<f32>> {
        self.agent.buffer().recent_observations(MEASURED_OBSERVATIONS)
    }

    /// Trains up to `steps` environment steps (fewer when the last episode ends).
    pub fn advance(&mut self, steps: usize) -> Result<JobProgress> {
        for _ in 0..steps {
            if self.done() {
                break;
            }
            self.steps += 1;
            if let Some(stats) =
                self.runner.step(&mut self.env, &mut self.agent, Mode::Train, None)?
            {
                self.returns.push(stats.total_reward);
            }
        }
        Ok(self.progress())
    }

    /// Where the job stands.
    pub fn progress(&self) -> JobProgress {
        JobProgress {
            steps_done: self.steps,
            episodes_done: self.returns.len(),
            episode_return: self.runner.current().total_reward,
            last_return: self.returns.last().copied(),
            done: self.done(),
        }
    }

    /// Trains to the end and hands back the result.
    pub fn run(mut self) -> Result<JobResult> {
        while !self.done() {
            self.advance(10_000)?;
        }
        self.result()
    }

    /// The result, once every episode has run.
    pub fn result(&self) -> Result<JobResult> {
        if !self.done() {
            return Err(Error::Codesign(format!(
                "job {} has run {} of its {} episodes",
                self.id,
                self.returns.len(),
                self.episodes
            )));
        }
        Ok(JobResult {
            run: self.run.clone(),
            id: self.id,
            seed: self.seed,
            returns: self.returns.clone(),
            transitions: self.agent.buffer().to_flat(),
        })
    }
}
