//! Co-adapting the serpent's body and behaviour (seed 002): FEAR (Luck et al. 2019, "Data-efficient
//! Co-Adaptation of Morphology and Behaviour with Deep Reinforcement Learning"), batched so that
//! several designs train at once and the run is still the same whatever the number of workers.
//!
//! - The coordinator ([`run::CodesignRun`]) owns the *population* SAC (its networks learn from the
//!   replay of every design's transitions), proposes the designs of each round and collects the
//!   finished ones.
//! - A job ([`job::DesignJob`]) trains *individual* SAC networks, which start as copies of the
//!   population's, on one design for a number of episodes, and hands back its episode returns
//!   and transitions. Jobs are independent, so they run on threads or in Web Workers.
//! - When every job of a round is in, the coordinator applies the results in job-id order: their
//!   transitions go into the population replay, then the population networks take
//!   `population_updates × (steps of the round)` gradient steps. Results may arrive in any order.
//!
//! Designs: [`CodesignConfig::initial_designs`] uniformly random ones, then
//! [`CodesignConfig::designs`] more from the proposer: FEAR alternates a design proposed by
//! particle swarm on the surrogate ([`pso`]) and a uniformly random one; the baselines propose
//! uniformly random designs only, or run CMA-ES ([`cmaes`]) on each design's simulated return.
//! All three train the same way (population and individual networks), so they differ in the
//! design choice alone and share the budget.
//!
//! The surrogate value of a design ξ is the population critics' `min(Q₁, Q₂)(s₀(ξ), π(s₀(ξ)))`
//! at the serpent's start state (every episode starts from the same pose, so `s₀` depends on ξ
//! alone); the minimum of the twins is SAC's own pessimistic estimate. A design's score, as in
//! the paper, is its largest episodic return during training.
//!
//! The default configuration is the browser schedule: 5 initial designs, then 15, 60 episodes of
//! 200 steps (10 s) each, 2 designs per round. In headless Chromium on this 2-core machine with
//! 2 workers it took 6.7 minutes (BENCHMARKS.md, "Co-design"); [`CodesignConfig::paper`] is the
//! paper's 5 + 55 × 300 episodes, for native runs.

pub mod cmaes;
mod fingerprint;
pub mod job;
pub mod learner;
#[cfg(not(target_arch = "wasm32"))]
pub mod pool;
pub mod pso;
pub mod run;
mod save;

use serde::{Deserialize, Serialize};

use crate::agent::crossq::CrossQConfig;
use crate::agent::sac::SacConfig;
use crate::env::serpent::{MAX_VARIABLE_LENGTH, SEGMENTS, SerpentConfig};
use crate::error::{Error, Result, check_range};
use crate::rng::Rng;

pub use cmaes::{Cmaes, CmaesConfig};
pub use learner::CodesignLearner;
use learner::LearnerConfig;
pub use pso::PsoConfig;

/// How designs after the initial ones are chosen.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProposerKind {
    /// Alternate surrogate-PSO and uniformly random designs. The default.
    #[default]
    Fear,
    /// Uniformly random designs only (the random-search baseline).
    Random,
    /// CMA-ES on each design's simulated return (max episodic return).
    Cmaes,
}

impl ProposerKind {
    /// The name a config gives it (`fear`, `random`, `cmaes`).
    pub fn name(self) -> &'static str {
        match self {
            ProposerKind::Fear => "fear",
            ProposerKind::Random => "random",
            ProposerKind::Cmaes => "cmaes",
        }
    }
}

/// Where a design came from.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DesignKind {
    /// One of the uniformly random designs the run starts with.
    Initial,
    /// FEAR's choice: the surrogate's best found by particle swarm.
    Optimised,
    /// A uniformly random design after the initial ones.
    Random,
    /// CMA-ES's choice.
    Cmaes,
}

/// A co-design run's settings; `Default` is the browser schedule (see the module docs).
///
/// The facade also takes `{preset: "paper"}` or `{preset: "paper-schedule"}`: a preset is a
/// whole config and is refused beside any other field ([`CodesignConfig::preset`]). A
/// proposer's own settings are refused, unless default, beside another proposer (`pso` and
/// `trust_region` are FEAR's, `cmaes` is CMA-ES's), as every lab refuses a sub-config it would
/// not use.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CodesignConfig {
    /// Default 0.
    pub seed: u64,
    /// Default [`ProposerKind::Fear`].
    pub proposer: ProposerKind,
    /// Uniformly random designs first. Default 5 (the paper's).
    pub initial_designs: usize,
    /// Designs after the initial ones. Default 15 (the browser schedule; the paper's is 55).
    pub designs: usize,
    /// Training episodes per design. Default 60 (the browser schedule; the paper's is 300).
    pub episodes: usize,
    /// Designs trained at once (one round). Default 2 (one per core here).
    pub batch: usize,
    /// Default [`SerpentConfig::default`] (200 decisions of 0.05 s per episode).
    pub env: SerpentConfig,
    /// Individual and population networks. Default [`CodesignConfig::default_sac`]; fields left
    /// out of a partial `sac` object keep those values (not SB3's).
    #[serde(deserialize_with = "sac_over_codesign_defaults")]
    #[cfg_attr(feature = "ts", specta(type = SacConfig))]
    pub sac: SacConfig,
    /// The learner of the designs and the population: `sac` or `crossq`. Default
    /// [`CodesignLearner::Sac`], the paper's (left out of the config's JSON then, so a SAC
    /// run's fingerprint is what it was before there was a choice).
    #[serde(skip_serializing_if = "CodesignLearner::is_sac")]
    pub learner: CodesignLearner,
    /// CrossQ's settings, with `learner: "crossq"` only; fields left out of a partial object
    /// keep [`CodesignConfig::default_crossq`]'s values. Default `None`: those values.
    #[serde(
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crossq_over_codesign_defaults"
    )]
    #[cfg_attr(feature = "ts", specta(type = Option<CrossQConfig>))]
    pub crossq: Option<CrossQConfig>,
    /// Population gradient steps per environment step of a round. Default 0.25 (FEAR's code
    /// takes a quarter as many population as individual steps).
    pub population_updates: f64,
    /// Default [`PsoConfig::default`].
    pub pso: PsoConfig,
    /// Default [`CmaesConfig::default`].
    pub cmaes: CmaesConfig,
    /// FEAR's particle swarm searches only within ± this many metres of the best finished design
    /// (per segment, clipped to the box), where the population critic has seen data; `None`
    /// searches the whole box, as the paper does. Default `None`.
    pub trust_region: Option<f64>,
}

impl Default for CodesignConfig {
    fn default() -> Self {
        CodesignConfig {
            seed: 0,
            proposer: ProposerKind::Fear,
            initial_designs: 5,
            designs: 15,
            episodes: 60,
            batch: 2,
            env: SerpentConfig::default(),
            sac: Self::default_sac(),
            learner: CodesignLearner::Sac,
            crossq: None,
            population_updates: 0.25,
            pso: PsoConfig::default(),
            cmaes: CmaesConfig::default(),
            trust_region: None,
        }
    }
}

impl CodesignConfig {
    /// SB3's SAC with (64, 64) networks, lr 1e-3, batch 128, 200 random warm-up steps per design
    /// (one episode), a population replay of 500,000 transitions, and rewards scaled by 0.1 for
    /// learning: the paper's reward is about −8 per step at the start, so unscaled values near
    /// −800 took the critics the whole budget to fit (one 80-episode design from scratch: mean
    /// of the last 10 episodes −1,532 unscaled, −741 at 0.1, −1,687 at 0.02).
    pub fn default_sac() -> SacConfig {
        SacConfig {
            hidden: vec![64, 64],
            learning_rate: 1e-3,
            batch_size: 128,
            learning_starts: 200,
            buffer_size: 500_000,
            reward_scale: 0.1,
            ..SacConfig::default()
        }
    }

    /// CrossQ at the co-design SAC's cost: [`CodesignConfig::default_sac`]'s step size, batch,
    /// warm-up, replay and reward scale, with (64, 64) actor and critics — the paper's wider
    /// critics cost several times as much per update, and a design's 12,000 steps at (64, 64)
    /// already take about as long as SAC's.
    pub fn default_crossq() -> CrossQConfig {
        let sac = Self::default_sac();
        CrossQConfig {
            actor_hidden: sac.hidden.clone(),
            critic_hidden: sac.hidden,
            learning_rate: sac.learning_rate,
            batch_size: sac.batch_size,
            learning_starts: sac.learning_starts,
            buffer_size: sac.buffer_size,
            reward_scale: sac.reward_scale,
            ..CrossQConfig::default()
        }
    }

    /// The settings of the learner the run uses (`sac`, or `crossq` over its co-design
    /// defaults).
    pub fn learner_config(&self) -> LearnerConfig {
        match self.learner {
            CodesignLearner::Sac => LearnerConfig::Sac(self.sac.clone()),
            CodesignLearner::CrossQ => {
                LearnerConfig::CrossQ(self.crossq.clone().unwrap_or_else(Self::default_crossq))
            }
        }
    }

    /// The paper's schedule: 5 initial designs, then 55, 300 episodes each; (256, 256) networks
    /// with batch 256 and a 1M replay (the paper does not give its SAC settings).
    pub fn paper() -> Self {
        CodesignConfig {
            designs: 55,
            episodes: 300,
            sac: SacConfig {
                hidden: vec![256, 256],
                batch_size: 256,
                buffer_size: 1_000_000,
                ..Self::default_sac()
            },
            ..Self::default()
        }
    }

    /// The paper's schedule (5 initial designs, then 55 alternating surrogate-optimised and
    /// random ones, 300 episodes each) with the browser's (64, 64) SAC
    /// ([`CodesignConfig::default_sac`]): the paper gives no SAC settings, and these cost about
    /// a fourteenth of [`CodesignConfig::paper`]'s per update, so five repetitions fit a
    /// two-core machine in about an hour and a half (`examples/codesign_paper_schedule.rs`).
    pub fn paper_schedule() -> Self {
        CodesignConfig { designs: 55, episodes: 300, ..Self::default() }
    }

    /// The config a preset names (`paper`, see [`CodesignConfig::paper`], or `paper-schedule`,
    /// see [`CodesignConfig::paper_schedule`]). A preset is a whole
    /// config, so `other_fields` given beside it (their names) are refused, never merged or
    /// ignored: give the preset alone, or the fields without it.
    pub fn preset(name: &str, other_fields: &[String]) -> Result<Self> {
        let config = match name {
            "paper" => Self::paper(),
            "paper-schedule" => Self::paper_schedule(),
            other => {
                return Err(Error::config(
                    "preset",
                    format!("unknown preset '{other}' (known: paper, paper-schedule)"),
                ));
            }
        };
        if let Some(field) = other_fields.first() {
            return Err(Error::config(
                "preset",
                format!(
                    "`preset` is a whole config: give it alone or the fields without it (got \
                     `{field}` too)"
                ),
            ));
        }
        Ok(config)
    }

    /// The configuration a JSON object describes (missing fields default).
    pub fn from_json(json: &str) -> Result<Self> {
        crate::error::config_from_json(json)
    }

    /// Designs the run trains in all: the initial ones and the proposer's.
    pub fn total_designs(&self) -> usize {
        self.initial_designs + self.designs
    }

    /// Refuses settings out of range, naming the field.
    pub fn validate(&self) -> Result<()> {
        check_range("seed", self.seed as f64, 0.0, 9_007_199_254_740_991.0)?;
        check_range("initial_designs", self.initial_designs as f64, 1.0, 10_000.0)?;
        check_range("designs", self.designs as f64, 0.0, 10_000.0)?;
        check_range("episodes", self.episodes as f64, 1.0, 1e6)?;
        check_range("batch", self.batch as f64, 1.0, 256.0)?;
        check_range("population_updates", self.population_updates, 0.0, 100.0)?;
        self.env.validate().map_err(|e| e.within("env"))?;
        self.sac.validate().map_err(|e| e.within("sac"))?;
        if let Some(crossq) = &self.crossq {
            crossq.validate().map_err(|e| e.within("crossq"))?;
        }
        self.refuse_other_learners_settings()?;
        self.pso.validate()?;
        if let Some(r) = self.trust_region {
            check_range("trust_region", r, 1e-3, MAX_VARIABLE_LENGTH)?;
        }
        self.cmaes.validate()?;
        self.refuse_other_proposers_settings()
    }

    /// One learner's settings given beside the other would be ignored: refused instead.
    fn refuse_other_learners_settings(&self) -> Result<()> {
        let unused = |field: &'static str| {
            let learner = if self.learner.is_sac() { "sac" } else { "crossq" };
            Err(Error::config(field, format!("`{field}` is given but the learner is {learner}")))
        };
        match self.learner {
            CodesignLearner::Sac if self.crossq.is_some() => unused("crossq"),
            CodesignLearner::CrossQ if self.sac != Self::default_sac() => unused("sac"),
            _ => Ok(()),
        }
    }

    /// A proposer's settings given beside another proposer would be ignored: refused instead.
    fn refuse_other_proposers_settings(&self) -> Result<()> {
        let unused = |field: &'static str| {
            let proposer = self.proposer.name();
            Err(Error::config(field, format!("`{field}` is given but the proposer is {proposer}")))
        };
        if self.proposer != ProposerKind::Fear {
            if self.pso != PsoConfig::default() {
                return unused("pso");
            }
            if self.trust_region.is_some() {
                return unused("trust_region");
            }
        }
        if self.proposer != ProposerKind::Cmaes && self.cmaes != CmaesConfig::default() {
            return unused("cmaes");
        }
        Ok(())
    }
}

/// Reads a partial `sac` object over [`CodesignConfig::default_sac`].
fn sac_over_codesign_defaults<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<SacConfig, D::Error> {
    use serde::de::Error as _;
    let given = serde_json::Value::deserialize(d)?;
    over_defaults(given, "sac", CodesignConfig::default_sac()).map_err(D::Error::custom)
}

/// Reads a partial `crossq` object over [`CodesignConfig::default_crossq`] (`null`: none).
fn crossq_over_codesign_defaults<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<CrossQConfig>, D::Error> {
    use serde::de::Error as _;
    let given = Option::<serde_json::Value>::deserialize(d)?;
    given
        .map(|v| over_defaults(v, "crossq", CodesignConfig::default_crossq()))
        .transpose()
        .map_err(D::Error::custom)
}

/// A partial object of a learner's settings (`field`) laid over `defaults`.
fn over_defaults<C: Serialize + serde::de::DeserializeOwned>(
    given: serde_json::Value,
    field: &str,
    defaults: C,
) -> std::result::Result<C, String> {
    let Some(fields) = given.as_object() else {
        return Err(format!("`{field}` must be an object of its settings"));
    };
    let mut merged = serde_json::to_value(defaults).map_err(|e| e.to_string())?;
    if let Some(base) = merged.as_object_mut() {
        base.extend(fields.iter().map(|(k, v)| (k.clone(), v.clone())));
    }
    serde_json::from_value(merged).map_err(|e| e.to_string())
}

/// Streams of the run's seeded choices: every choice takes its generator from `(seed, index,
/// stream)`, so nothing depends on the order in which workers finish, and a resumed run makes
/// the same choices.
#[derive(Clone, Copy)]
pub(crate) enum Stream {
    Design = 1,
    Pso = 2,
    Job = 3,
    Cmaes = 4,
    Population = 5,
}

pub(crate) fn rng_for(seed: u64, index: u64, stream: Stream) -> Rng {
    let mut mix = Rng::seed(seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let salt = mix.next_seed();
    Rng::seed(salt ^ (stream as u64).wrapping_mul(0xd1b5_4a32_d192_ed03))
}

/// A design drawn uniformly from the box.
pub(crate) fn random_design(rng: &mut Rng) -> Vec<f64> {
    (0..SEGMENTS).map(|_| rng.unit_f64() * MAX_VARIABLE_LENGTH).collect()
}

/// Pearson's correlation, from [`crate::stats`] (where the figures' tests live).
pub use crate::stats::pearson;

/// Population standard deviation of a design's lengths: its "within-design variation".
pub fn length_spread(design: &[f64]) -> f64 {
    let n = design.len() as f64;
    let m = design.iter().sum::<f64>() / n;
    (design.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n).sqrt()
}
