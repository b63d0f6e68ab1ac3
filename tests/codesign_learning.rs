//! Co-design's search helps on real return: FEAR (with its ±30 mm trust region) proposes designs
//! that, actually trained, score higher than the random-search baseline's on the same seed and
//! budget. Run it optimised: `cargo test --profile learning --test codesign_learning`; with debug
//! assertions on (the dev profile, where its runs take many minutes) it is ignored, so plain
//! `cargo test` skips it.
//!
//! Budget: 3 initial + 6 proposed designs × 60 episodes of 100 decisions, (32, 32) SAC with batch
//! 64, on seeds 0 and 1. The score is the mean max return of the 6 proposed designs: the 3
//! initial designs are the same in both runs, and the best single design is noisier than the
//! mean. Measured (`--profile learning`, 2026-12-15): FEAR −727 vs random −754 on seed 0, −704
//! vs −765 on seed 1, and −737 vs −771 on seed 2 (left out of the test for time), so the margin
//! below is about half the smallest difference seen (an agent that stays put scores about −805).
//!
//! **CMA-ES is not asserted**, because at this budget it does not reliably beat random search:
//! −764 vs random −754 on seed 0 (worse), −717 vs −765 on seed 1. With λ = 10 and 6 proposed
//! designs its first generation is never complete, so it only samples around the best initial
//! design and never adapts; its advantage needs budgets far beyond a CI test (BENCHMARKS.md,
//! "Co-design": 280 vs random 99 at 9 designs × 60 episodes of 200 steps, minutes per run).
//!
//! The test can fail: with `ProposerKind::Random` in place of `ProposerKind::Fear` the two runs
//! are the same run and the margin is not met.

use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::{CodesignConfig, ProposerKind};
use snakelab::env::serpent::SerpentConfig;

/// Uniformly random designs every run starts with (identical across proposers for one seed).
const INITIAL_DESIGNS: usize = 3;

/// How much higher the proposer's mean max return must be than random search's, per seed.
const MARGIN: f64 = 15.0;

/// The test's reduced schedule for one seed and proposer.
fn config(seed: u64, proposer: ProposerKind) -> CodesignConfig {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![32, 32];
    sac.batch_size = 64;
    // One episode of random warm-up, as the default schedule's 200 for its 200-step episodes.
    sac.learning_starts = 100;
    CodesignConfig {
        seed,
        proposer,
        initial_designs: INITIAL_DESIGNS,
        designs: 6,
        episodes: 60,
        env: SerpentConfig { episode_steps: 100, ..SerpentConfig::default() },
        sac,
        // FEAR's own setting (another proposer refuses it).
        trust_region: (proposer == ProposerKind::Fear).then_some(0.03),
        ..CodesignConfig::default()
    }
}

/// The mean max return of the designs the proposer chose (the ones after the initial designs).
fn proposed_mean(seed: u64, proposer: ProposerKind) -> f64 {
    let mut run = CodesignRun::new(config(seed, proposer)).expect("valid config");
    run.run_to_end(2).expect("run");
    let proposed: Vec<f64> =
        run.designs().iter().filter(|r| r.index >= INITIAL_DESIGNS).map(|r| r.max_return).collect();
    assert!(!proposed.is_empty());
    proposed.iter().sum::<f64>() / proposed.len() as f64
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes unoptimised: cargo test --profile learning --test codesign_learning"
)]
fn fear_proposes_designs_that_train_better_than_random_search() {
    for seed in [0, 1] {
        let fear = proposed_mean(seed, ProposerKind::Fear);
        let random = proposed_mean(seed, ProposerKind::Random);
        eprintln!("seed {seed}: FEAR {fear:.1}, random {random:.1}");
        assert!(
            fear > random + MARGIN,
            "seed {seed}: FEAR's proposed designs {fear:.1} do not beat random search's {random:.1} by {MARGIN}"
        );
    }
}
