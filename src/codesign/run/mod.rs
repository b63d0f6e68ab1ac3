//! The co-design coordinator: the round protocol, the population learner, saving and resuming. The
//! proposers that choose each design are in `run/propose.rs`, the finished designs and their
//! exports in `run/report.rs`. See the module docs of [`crate::codesign`] for the algorithm.
//!
//! Protocol: [`CodesignRun::next_jobs`] starts a round (or repeats its unfinished jobs);
//! every job's result goes back through [`CodesignRun::submit`], in any order; once the round is
//! complete its results are applied in job-id order and the population owes
//! [`CodesignRun::pending_updates`] gradient steps, which [`CodesignRun::train`] does in slices
//! (so a page can spread them over frames) and `next_jobs` finishes before it proposes anything.
//!
//! Saving keeps the configuration and every job result received; resuming replays them through
//! the same protocol, which redoes the population's training and the proposers' choices exactly
//! (the run is a pure function of its seed and results), so a resumed run continues as the
//! uninterrupted one would.

mod propose;
mod report;

use std::collections::{BTreeMap, VecDeque};

use serde::{Deserialize, Serialize};

use crate::codesign::job::{JobResult, JobSpec, PopulationSnapshot};
use crate::codesign::learner::DesignLearner;
#[cfg(not(target_arch = "wasm32"))]
pub use crate::codesign::pool::run_jobs;
use crate::codesign::save::{SavedResult, SavedRun};
use crate::codesign::{CodesignConfig, DesignKind, ProposerKind, Stream, rng_for};
use crate::env::Env;
use crate::env::serpent::{SEGMENTS, SerpentEnv};
use crate::error::{Error, Result};
use propose::CmaesState;
pub use report::{DesignRecord, Summary};

/// A running job, as [`CodesignRun::progress`] lists it.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunningJob {
    /// The job's id, which is its design's index.
    pub id: usize,
    /// Which proposer the design came from.
    pub kind: DesignKind,
    /// Variable lengths, m.
    pub design: Vec<f64>,
}

/// Where a run stands, for a progress display.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Designs finished.
    pub designs_done: usize,
    /// Designs the run will train in all.
    pub designs_total: usize,
    /// Rounds started.
    pub round: usize,
    /// The current round's jobs whose results are not in yet.
    pub running: Vec<RunningJob>,
    /// Population gradient steps still owed by the last complete round.
    pub pending_updates: usize,
}

/// A co-design run's coordinator (see the module docs for its protocol).
///
/// ```
/// use snakelab::codesign::CodesignConfig;
/// use snakelab::codesign::job::DesignJob;
/// use snakelab::codesign::run::CodesignRun;
/// use snakelab::env::serpent::SerpentConfig;
///
/// // Two initial designs of one 20-step episode each, with tiny networks.
/// let mut sac = CodesignConfig::default_sac();
/// (sac.hidden, sac.batch_size, sac.learning_starts) = (vec![16, 16], 16, 10);
/// let config = CodesignConfig {
///     initial_designs: 2,
///     designs: 0,
///     episodes: 1,
///     env: SerpentConfig { episode_steps: 20, ..SerpentConfig::default() },
///     sac,
///     ..CodesignConfig::default()
/// };
/// let mut run = CodesignRun::new(config)?;
/// while !run.finished() {
///     // A page hands each job to a Web Worker; here they run one after the other.
///     for spec in run.next_jobs()? {
///         run.submit(DesignJob::new(&spec)?.run()?)?;
///     }
/// }
/// run.train(usize::MAX)?;
/// assert_eq!(run.designs().len(), 2);
/// // A saved run resumes where it was.
/// let resumed = CodesignRun::resume(&run.save_state())?;
/// assert_eq!(resumed.designs(), run.designs());
/// # Ok::<(), snakelab::error::Error>(())
/// ```
pub struct CodesignRun {
    config: CodesignConfig,
    population: DesignLearner,
    records: Vec<DesignRecord>,
    round: usize,
    /// The current round's jobs (their population snapshots dropped once issued).
    issued: Vec<RunningJob>,
    received: BTreeMap<usize, JobResult>,
    /// Every applied result, kept for [`CodesignRun::save_state`].
    log: Vec<SavedResult>,
    /// Saved results still to be replayed after [`CodesignRun::resume_sliced`], in id order.
    replay: VecDeque<SavedResult>,
    pending_updates: usize,
    cmaes: Option<CmaesState>,
    /// Numbers per stored transition.
    transition_width: usize,
    /// Steps per episode, bounding a job's transitions.
    episode_steps: usize,
    /// [`CodesignConfig::fingerprint`], which every job spec and result carries.
    fingerprint: String,
}

impl CodesignRun {
    /// A run at its start; refuses an invalid configuration.
    pub fn new(config: CodesignConfig) -> Result<CodesignRun> {
        config.validate()?;
        let probe = SerpentEnv::new(config.env.clone(), &[0.0; SEGMENTS])?;
        let seed = rng_for(config.seed, 0, Stream::Population).next_seed();
        let learner = config.learner_config();
        let (observations, actions) = (probe.observation_space(), probe.action_space());
        let population = DesignLearner::new(&observations, &actions, &learner, seed)?;
        // Every job this run issues must fit too: refuse it now, not at its first job.
        learner
            .for_job(config.episodes, config.env.episode_steps)?
            .check_memory(population.obs_dim(), population.act_dim())?;
        let transition_width = population.buffer().row_len();
        Ok(CodesignRun {
            episode_steps: config.env.episode_steps,
            fingerprint: config.fingerprint(),
            config,
            population,
            records: Vec::new(),
            round: 0,
            issued: Vec::new(),
            received: BTreeMap::new(),
            log: Vec::new(),
            replay: Default::default(),
            pending_updates: 0,
            cmaes: None,
            transition_width,
        })
    }

    /// The run's fingerprint, carried by its job specs and results.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// The run's configuration.
    pub fn config(&self) -> &CodesignConfig {
        &self.config
    }

    /// The finished designs, in the order their rounds completed (job-id order within one).
    pub fn designs(&self) -> &[DesignRecord] {
        &self.records
    }

    /// The population learner, trained on every design's transitions.
    pub fn population(&self) -> &DesignLearner {
        &self.population
    }

    /// Gradient steps the population still owes the last complete round.
    pub fn pending_updates(&self) -> usize {
        self.pending_updates
    }

    /// True once every design of the schedule is done.
    pub fn finished(&self) -> bool {
        self.records.len() >= self.config.total_designs()
    }

    /// Takes up to `max` of the population's owed gradient steps — and, after
    /// [`CodesignRun::resume_sliced`], replays the saved rounds as their turn comes — and returns
    /// how many steps are left (0 when there is nothing left to do before the next round).
    pub fn train(&mut self, max: usize) -> Result<usize> {
        let mut allowed = max;
        loop {
            let n = allowed.min(self.pending_updates);
            for _ in 0..n {
                self.population.update()?;
                self.pending_updates -= 1;
            }
            allowed -= n;
            if self.pending_updates > 0 || self.replay.is_empty() {
                break;
            }
            self.replay_round()?;
        }
        let queued: usize =
            self.replay.iter().map(|r| r.transition_floats() / self.transition_width).sum();
        Ok(self.pending_updates
            + libm::round(self.config.population_updates * queued as f64) as usize)
    }

    /// Starts the next round and hands in its saved results.
    fn replay_round(&mut self) -> Result<()> {
        if self.issued.is_empty() {
            self.start_round()?;
        }
        let mut used = 0;
        while let Some(r) = self.replay.pop_front() {
            let Some(job) =
                self.issued.iter().find(|j| j.id == r.id && !self.received.contains_key(&j.id))
            else {
                self.replay.push_front(r);
                break;
            };
            if job.design != r.design {
                self.replay.clear();
                return Err(Error::Codesign(format!(
                    "saved design {} differs from the one this run proposes: the file was edited or made by another version",
                    r.id
                )));
            }
            let transitions = r.decode_transitions()?;
            let run = self.fingerprint.clone();
            let seed = self.job_seed(r.id);
            self.submit(JobResult { run, id: r.id, seed, returns: r.returns, transitions })?;
            used += 1;
        }
        if used == 0
            && let Some(r) = self.replay.front()
        {
            let id = r.id;
            self.replay.clear();
            return Err(Error::Codesign(format!(
                "saved result {id} does not belong to any round of this run"
            )));
        }
        Ok(())
    }

    /// True while saved rounds are still being replayed (see [`CodesignRun::resume_sliced`]).
    pub fn resuming(&self) -> bool {
        !self.replay.is_empty()
    }

    /// The jobs of the current round that have no result yet, starting the next round (after
    /// the population's owed training) when the current one is complete. Empty when every
    /// design is done.
    pub fn next_jobs(&mut self) -> Result<Vec<JobSpec>> {
        if !self.replay.is_empty() {
            self.train(usize::MAX)?;
        }
        if self.issued.is_empty() {
            self.train(usize::MAX)?;
            self.start_round()?;
        }
        let outstanding: Vec<&RunningJob> =
            self.issued.iter().filter(|j| !self.received.contains_key(&j.id)).collect();
        if outstanding.is_empty() {
            return Ok(Vec::new());
        }
        let population = self.snapshot()?;
        Ok(outstanding
            .into_iter()
            .map(|j| JobSpec {
                run: self.fingerprint.clone(),
                id: j.id,
                design: j.design.clone(),
                kind: j.kind,
                seed: self.job_seed(j.id),
                episodes: self.config.episodes,
                population: population.clone(),
            })
            .collect())
    }

    /// Job `id`'s own seed, below 2³² (see [`JobSpec::seed`]): its result hands it back, which
    /// tells it from another job's result of the same run.
    fn job_seed(&self, id: usize) -> u64 {
        rng_for(self.config.seed, id as u64, Stream::Job).next_seed() >> 32
    }

    /// The population's networks as the JSON a job starts from.
    fn snapshot(&self) -> Result<String> {
        let snapshot = PopulationSnapshot {
            env: self.config.env.clone(),
            learner: self.config.learner_config(),
            nets: self.population.nets(),
        };
        serde_json::to_string(&snapshot)
            .map_err(|e| Error::Codesign(format!("cannot serialise the population: {e}")))
    }

    /// Proposes the next round's designs (up to `batch`, fewer at the end or of a CMA-ES
    /// generation).
    fn start_round(&mut self) -> Result<()> {
        let total = self.config.total_designs();
        let first = self.records.len();
        if first >= total {
            return Ok(());
        }
        let mut count = self.config.batch.min(total - first);
        let cmaes_phase =
            self.config.proposer == ProposerKind::Cmaes && first >= self.config.initial_designs;
        if cmaes_phase {
            count = count.min(self.cmaes_state()?.unassigned());
        }
        let mut jobs = Vec::with_capacity(count);
        for index in first..first + count {
            let (kind, design) = self.propose(index)?;
            jobs.push(RunningJob { id: index, kind, design });
        }
        self.issued = jobs;
        self.received.clear();
        self.round += 1;
        Ok(())
    }

    /// Hands in one job's result. Refuses a result from another run (another fingerprint), for
    /// a job not running in this round, another job's result handed in under this job's id (its
    /// seed is the other job's), a second result for the same job, or one of the wrong size,
    /// leaving the run as it was; applies the round once it is complete.
    pub fn submit(&mut self, result: JobResult) -> Result<()> {
        if result.run != self.fingerprint {
            return Err(Error::Codesign(format!(
                "result for job {} comes from another run (fingerprint '{}', this run's is '{}')",
                result.id, result.run, self.fingerprint
            )));
        }
        let Some(job) = self.issued.iter().find(|j| j.id == result.id) else {
            let running: Vec<usize> = self.issued.iter().map(|j| j.id).collect();
            return Err(Error::Codesign(format!(
                "result for job {} but the running jobs are {running:?}",
                result.id
            )));
        };
        let seed = self.job_seed(job.id);
        if result.seed != seed {
            let whose = match self.issued.iter().find(|j| self.job_seed(j.id) == result.seed) {
                Some(other) => format!("job {}'s", other.id),
                None => "no running job's".to_string(),
            };
            return Err(Error::Codesign(format!(
                "result handed in as job {} was trained with seed {}, {whose} (job {}'s is {seed}): \
                 it is another job's result",
                job.id, result.seed, job.id
            )));
        }
        if self.received.contains_key(&result.id) {
            return Err(Error::Codesign(format!("job {} has already been submitted", job.id)));
        }
        if result.returns.len() != self.config.episodes
            || result.returns.iter().any(|r| !r.is_finite())
        {
            return Err(Error::Codesign(format!(
                "job {} must return {} finite episode returns, got {}",
                job.id,
                self.config.episodes,
                result.returns.len()
            )));
        }
        let w = self.transition_width;
        let rows = result.transitions.len() / w;
        let most = self.config.episodes.saturating_mul(self.episode_steps);
        if !result.transitions.len().is_multiple_of(w) || rows < self.config.episodes || rows > most
        {
            return Err(Error::Codesign(format!(
                "job {}: transitions must be {w} numbers each, between {} and {most} of them; got {} numbers",
                job.id,
                self.config.episodes,
                result.transitions.len()
            )));
        }
        if let Some(i) = result.transitions.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFinite {
                what: "transitions",
                index: Some(i),
                value: result.transitions[i] as f64,
            });
        }
        self.received.insert(result.id, result);
        if self.received.len() == self.issued.len() {
            self.apply_round()?;
        }
        Ok(())
    }

    /// Applies a complete round in job-id order: transitions into the population's replay,
    /// records, owed training, and CMA-ES's tell once its generation is in.
    fn apply_round(&mut self) -> Result<()> {
        let mut steps = 0usize;
        for job in std::mem::take(&mut self.issued) {
            let Some(result) = self.received.remove(&job.id) else {
                return Err(Error::Codesign(format!("internal: job {} has no result", job.id)));
            };
            self.population.store_flat(&result.transitions)?;
            steps += result.transitions.len() / self.transition_width;
            let max_return = result.returns.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if let Some(state) = self.cmaes.as_mut() {
                state.record(job.id, max_return);
            }
            self.log.push(SavedResult::new(
                job.id,
                &job.design,
                &result.returns,
                &result.transitions,
            ));
            self.records.push(DesignRecord {
                index: job.id,
                kind: job.kind,
                lengths_mm: job.design.iter().map(|x| x * 1000.0).collect(),
                total_length: job.design.iter().sum(),
                design: job.design,
                max_return,
                returns: result.returns,
            });
        }
        self.pending_updates += libm::round(self.config.population_updates * steps as f64) as usize;
        if let Some(state) = self.cmaes.as_mut() {
            state.tell_if_complete()?;
        }
        Ok(())
    }

    /// Where the run stands.
    pub fn progress(&self) -> Progress {
        Progress {
            designs_done: self.records.len(),
            designs_total: self.config.total_designs(),
            round: self.round,
            running: self
                .issued
                .iter()
                .filter(|j| !self.received.contains_key(&j.id))
                .cloned()
                .collect(),
            pending_updates: self.pending_updates,
        }
    }

    /// Everything needed to continue: the configuration and every result received.
    pub fn save_state(&self) -> String {
        let mut results = self.log.clone();
        for (id, r) in &self.received {
            let design = self
                .issued
                .iter()
                .find(|j| j.id == *id)
                .map(|j| j.design.clone())
                .unwrap_or_default();
            results.push(SavedResult::new(*id, &design, &r.returns, &r.transitions));
        }
        SavedRun::new(self.config.clone(), results).to_json()
    }

    /// Continues a run saved by [`CodesignRun::save_state`]: replays its results, redoing the
    /// population's training, so the continued run is the one that was interrupted.
    pub fn resume(json: &str) -> Result<CodesignRun> {
        let mut run = Self::resume_sliced(json)?;
        run.train(usize::MAX)?;
        Ok(run)
    }

    /// [`CodesignRun::resume`] without the replay: the saved rounds are replayed by
    /// [`CodesignRun::train`] in slices (their designs reappear round by round), or all at once by
    /// the next [`CodesignRun::next_jobs`].
    pub fn resume_sliced(json: &str) -> Result<CodesignRun> {
        let saved = SavedRun::parse(json)?;
        let mut run = CodesignRun::new(saved.config)?;
        run.replay = saved.results.into();
        Ok(run)
    }

    /// Runs every remaining round to the end, the jobs of each round on up to `threads` threads.
    /// The result does not depend on `threads`.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run_to_end(&mut self, threads: usize) -> Result<()> {
        loop {
            let jobs = self.next_jobs()?;
            if jobs.is_empty() {
                return self.train(usize::MAX).map(|_| ());
            }
            for result in run_jobs(&jobs, threads)? {
                self.submit(result)?;
            }
        }
    }
}
