//! CrossQ learns Pendulum: on seed 0, after 5,000 steps (one update per step) its greedy policy
//! beats its untrained one by far, and our SAC (its browser preset, (64, 64)) is trained on the
//! same seed and budget beside it for the comparison. Run it optimised:
//! `cargo test --profile learning --test crossq_learning -- --nocapture`; in the dev profile
//! (minutes of training) it is ignored.
//!
//! Measured (`--profile learning`, 2026-12-24), greedy return every 1,000 steps from 0:
//! CrossQ (critics (256, 256), actor (64, 64)) −1183, −1556, −753, −545, −185, −181; SAC
//! −1183, −1809, −1020, −636, −176, −171. CrossQ is ahead at 2,000 and 3,000 steps on this
//! seed, SAC at 4,000 and 5,000; over seeds 0–4 at 5,000 steps the medians are CrossQ −182,
//! SAC −168 (`examples/crossq_pendulum.rs`). So at this budget CrossQ does **not** reliably
//! reach a return SAC reaches only later, and nothing here says it does: the assertions are
//! that CrossQ learns, and that SAC learns too (so the printed comparison is of two learners).
//!
//! The test can fail: with the actor step left out of `CrossQ::update` the greedy policy stays
//! near its untrained return and the first assertion fails.

use snakelab::agent::crossq::{CrossQ, CrossQConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Agent, Mode, Runner, run_episode};
use snakelab::env::Env;
use snakelab::env::pendulum::Pendulum;

const STEPS: usize = 5_000;
const CHECKPOINT: usize = 1_000;
const SEED: u64 = 0;

/// The mean greedy return of 10 held-out episodes.
fn evaluate<A: Agent<Obs = Vec<f32>, Action = Vec<f32>>>(agent: &mut A) -> f64 {
    let mut eval = Pendulum::v1(SEED + 1);
    let returns =
        (0..10).map(|i| run_episode(&mut eval, agent, Mode::Greedy, Some(1_000 + i)).unwrap());
    returns.map(|stats| stats.total_reward).sum::<f64>() / 10.0
}

/// The greedy return before training and after every `CHECKPOINT` steps up to `STEPS`.
fn curve<A: Agent<Obs = Vec<f32>, Action = Vec<f32>>>(agent: &mut A) -> Vec<f64> {
    let mut env = Pendulum::v1(SEED);
    let mut runner = Runner::default();
    let mut curve = vec![evaluate(agent)];
    for step in 0..STEPS {
        runner.step(&mut env, agent, Mode::Train, (step == 0).then_some(SEED)).unwrap();
        if (step + 1) % CHECKPOINT == 0 {
            curve.push(evaluate(agent));
        }
    }
    curve
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes unoptimised: cargo test --profile learning --test crossq_learning"
)]
fn crossq_learns_to_swing_the_pendulum_up_beside_sac_on_the_same_seed_and_budget() {
    let env = Pendulum::new(SEED);
    let (obs, act) = (env.observation_space(), env.action_space());
    let mut crossq = CrossQ::new(&obs, &act, CrossQConfig::default(), SEED).unwrap();
    let crossq_curve = curve(&mut crossq);
    let mut sac = Sac::new(&obs, &act, SacConfig::browser(), SEED).unwrap();
    let sac_curve = curve(&mut sac);
    let show = |c: &[f64]| c.iter().map(|r| format!("{r:.0}")).collect::<Vec<_>>().join(", ");
    println!("greedy return every {CHECKPOINT} steps from 0 to {STEPS}, seed {SEED}:");
    println!("  CrossQ {}", show(&crossq_curve));
    println!("  SAC    {}", show(&sac_curve));
    let (untrained, trained) = (crossq_curve[0], crossq_curve[crossq_curve.len() - 1]);
    assert!(
        trained > untrained + 500.0 && trained > -400.0,
        "CrossQ: untrained {untrained:.0}, after {STEPS} steps {trained:.0}"
    );
    let sac_trained = sac_curve[sac_curve.len() - 1];
    assert!(sac_trained > -400.0, "SAC after {STEPS} steps {sac_trained:.0}: no comparison");
}
