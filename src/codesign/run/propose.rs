//! The proposers' side of [`CodesignRun`]: the next design from random search, FEAR's particle
//! swarm on the surrogate, or CMA-ES's current generation.

use crate::codesign::run::{CodesignRun, DesignRecord};
use crate::codesign::{Cmaes, DesignKind, ProposerKind, Stream, pso, random_design, rng_for};
use crate::env::serpent::{MAX_VARIABLE_LENGTH, OBS_DIM, SEGMENTS, SerpentEnv, check_design};
use crate::error::{Error, Result};

/// CMA-ES's state between rounds: one generation of points (unit box), which design indices got
/// them and the returns told so far.
#[derive(Clone, Debug)]
pub(super) struct CmaesState {
    es: Cmaes,
    generation: u64,
    points: Vec<Vec<f64>>,
    ids: Vec<usize>,
    values: Vec<Option<f64>>,
}

impl CmaesState {
    /// Points of the current generation not yet given to a design.
    pub(super) fn unassigned(&self) -> usize {
        self.points.len() - self.ids.len()
    }

    /// Notes design `id`'s return if the design is one of this generation's.
    pub(super) fn record(&mut self, id: usize, max_return: f64) {
        if let Some(pos) = self.ids.iter().position(|&i| i == id) {
            self.values[pos] = Some(max_return);
        }
    }

    /// Tells the strategy the generation's returns once all are in, and clears it for the next.
    pub(super) fn tell_if_complete(&mut self) -> Result<()> {
        if !self.values.is_empty() && self.values.iter().all(Option::is_some) {
            let values: Vec<f64> =
                self.values.iter().map(|v| v.unwrap_or(f64::NEG_INFINITY)).collect();
            self.es.tell(&self.points, &values)?;
            self.generation += 1;
            self.points.clear();
            self.ids.clear();
            self.values.clear();
        }
        Ok(())
    }
}

impl CodesignRun {
    /// CMA-ES's current generation, starting the strategy at the best initial design and asking
    /// a new generation once the last is told.
    pub(super) fn cmaes_state(&mut self) -> Result<&mut CmaesState> {
        if self.cmaes.is_none() {
            let best =
                best_design(&self.records[..self.records.len().min(self.config.initial_designs)]);
            let mean: Vec<f64> = best.map_or(vec![0.5; SEGMENTS], |r| {
                r.design.iter().map(|x| x / MAX_VARIABLE_LENGTH).collect()
            });
            let es = Cmaes::new(&self.config.cmaes, &mean)?;
            self.cmaes = Some(CmaesState {
                es,
                generation: 0,
                points: Vec::new(),
                ids: Vec::new(),
                values: Vec::new(),
            });
        }
        let seed = self.config.seed;
        let state = self
            .cmaes
            .as_mut()
            .ok_or_else(|| Error::Codesign("internal: CMA-ES state missing".into()))?;
        if state.points.is_empty() {
            state.points = state.es.ask(&mut rng_for(seed, state.generation, Stream::Cmaes));
            state.values = vec![None; state.points.len()];
        }
        Ok(state)
    }

    /// Design `index`: random while initial, then the proposer's choice.
    pub(super) fn propose(&mut self, index: usize) -> Result<(DesignKind, Vec<f64>)> {
        let seed = self.config.seed;
        let random = |kind| (kind, random_design(&mut rng_for(seed, index as u64, Stream::Design)));
        if index < self.config.initial_designs {
            return Ok(random(DesignKind::Initial));
        }
        match self.config.proposer {
            ProposerKind::Random => Ok(random(DesignKind::Random)),
            ProposerKind::Fear if (index - self.config.initial_designs) % 2 == 1 => {
                Ok(random(DesignKind::Random))
            }
            ProposerKind::Fear => {
                let (mut low, mut high) = ([0.0; SEGMENTS], [MAX_VARIABLE_LENGTH; SEGMENTS]);
                if let (Some(radius), Some(best)) =
                    (self.config.trust_region, best_design(&self.records))
                {
                    for (i, &x) in best.design.iter().enumerate() {
                        (low[i], high[i]) =
                            ((x - radius).max(0.0), (x + radius).min(MAX_VARIABLE_LENGTH));
                    }
                }
                let mut rng = rng_for(seed, index as u64, Stream::Pso);
                let pso_config = self.config.pso.clone();
                let found = pso::maximise(&pso_config, &low, &high, &mut rng, |points| {
                    self.surrogate_batch(points)
                })?;
                Ok((DesignKind::Optimised, found.best))
            }
            ProposerKind::Cmaes => {
                let state = self.cmaes_state()?;
                let point = state.points[state.ids.len()].clone();
                state.ids.push(index);
                Ok((
                    DesignKind::Cmaes,
                    point
                        .iter()
                        .map(|u| (u * MAX_VARIABLE_LENGTH).clamp(0.0, MAX_VARIABLE_LENGTH))
                        .collect(),
                ))
            }
        }
    }

    /// Surrogate values of designs given as rows of `SEGMENTS` lengths (unchecked: PSO keeps its
    /// particles in the box).
    fn surrogate_batch(&mut self, designs: &[f64]) -> Result<Vec<f64>> {
        let mut obs = Vec::with_capacity(designs.len() / SEGMENTS * OBS_DIM);
        for d in designs.chunks_exact(SEGMENTS) {
            let mut design = [0.0; SEGMENTS];
            design.copy_from_slice(d);
            obs.extend(SerpentEnv::start_observation(&self.config.env, &design));
        }
        Ok(self.population.greedy_values(&obs)?.into_iter().map(f64::from).collect())
    }

    /// The population's value estimate for a design (see the module docs of
    /// [`crate::codesign`]).
    pub fn surrogate(&mut self, design: &[f64]) -> Result<f64> {
        let design = check_design(design)?;
        Ok(self.surrogate_batch(&design)?[0])
    }
}

/// The design with the largest max return (the earliest of equals).
fn best_design(records: &[DesignRecord]) -> Option<&DesignRecord> {
    records.iter().fold(None, |b: Option<&DesignRecord>, r| match b {
        Some(b) if b.max_return >= r.max_return => Some(b),
        _ => Some(r),
    })
}
