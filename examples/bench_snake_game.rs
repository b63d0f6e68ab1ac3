//! Snake game speed, natively; `bench/snake_game.mjs` runs the same workloads through the wasm
//! package. Prints one JSON line per figure:
//! - game steps/s: a race of one random-action board on 10×10 (each tick one decision, one game
//!   step; resets included);
//! - planner decisions/s: a race of one planner on 8×8 (decision and step, as the page runs it);
//! - tabular Q-learning training steps/s on 10×10 with the lab's defaults;
//! - DQN training steps/s on 8×8 with the lab's defaults (a gradient step on a batch of 64
//!   every step after the first 1,000), on the 11 state features and on the grid;
//! - milliseconds (and training episodes) until the greedy tabular agent's mean length over the
//!   lab's 100 evaluation games, run every 100 training episodes, first reaches 20 on 10×10;
//!   evaluation time included; median over seeds 0–4.
//!
//! cargo run --release --example bench_snake_game

use std::time::Instant;

use snakelab::env::snake::SnakeConfig;
use snakelab::env::snake::{Features, MapConfig};
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};

fn lab(
    side: usize,
    racer: &str,
    seed: u64,
    eval_every: usize,
) -> Result<SnakeGameLab, snakelab::Error> {
    let racers = vec![AgentKind::parse(racer)?];
    SnakeGameLab::new(SnakeGameLabConfig {
        map: MapConfig::Board(SnakeConfig::square(side)),
        racers,
        seed,
        eval_every,
        eval_games: 100,
        ..SnakeGameLabConfig::default()
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn emit(bench: &str, value: f64) {
    println!("{{\"bench\":\"{bench}\",\"target\":\"native\",\"value\":{value:.2}}}");
}

/// Race ticks per second for one racer, best-of-rounds median after a warm-up round.
fn race_rate(side: usize, racer: &str, ticks: usize) -> Result<f64, snakelab::Error> {
    let mut rates = Vec::new();
    for round in 0..6 {
        let mut lab = lab(side, racer, round, 0)?;
        let t0 = Instant::now();
        lab.race_step(ticks)?;
        if round > 0 {
            rates.push(ticks as f64 / t0.elapsed().as_secs_f64());
        }
    }
    Ok(median(rates))
}

fn main() -> Result<(), snakelab::Error> {
    emit("snake game steps/s (10x10, random actions)", race_rate(10, "random", 2_000_000)?);
    for planner in ["hamiltonian", "flood-fill", "bfs", "a-star", "dfs", "wall-follower"] {
        let ticks = if planner == "flood-fill" { 100_000 } else { 400_000 };
        emit(&format!("snake {planner} decisions/s (8x8)"), race_rate(8, planner, ticks)?);
    }
    let mut rates = Vec::new();
    for seed in 0..5 {
        let mut lab = lab(10, "tabular-q", seed, 0)?;
        let t0 = Instant::now();
        lab.learner_mut(LearnerKind::TabularQ)?.train(2_000_000)?;
        rates.push(2_000_000.0 / t0.elapsed().as_secs_f64());
    }
    emit("snake tabular-q training steps/s (10x10)", median(rates));
    for features in [Features::StateFeatures, Features::Grid] {
        let mut rates = Vec::new();
        for seed in 0..3 {
            let racers = vec![AgentKind::Learner(LearnerKind::Dqn)];
            let config = SnakeGameLabConfig {
                map: MapConfig::Board(SnakeConfig::square(8)),
                racers,
                seed,
                eval_every: 0,
                dqn_features: features,
                ..SnakeGameLabConfig::default()
            };
            let mut lab = SnakeGameLab::new(config)?;
            let dqn = lab.learner_mut(LearnerKind::Dqn)?;
            dqn.train(1_000)?;
            let t0 = Instant::now();
            dqn.train(10_000)?;
            rates.push(10_000.0 / t0.elapsed().as_secs_f64());
        }
        emit(&format!("snake dqn ({}) training steps/s (8x8)", features.name()), median(rates));
    }
    let (mut secs, mut episodes) = (Vec::new(), Vec::new());
    for seed in 0..5 {
        let mut lab = lab(10, "tabular-q", seed, 100)?;
        let t0 = Instant::now();
        let q = lab.learner_mut(LearnerKind::TabularQ)?;
        while !q.evaluations().iter().any(|e| e.length.mean >= 20.0) && q.history().total() < 20_000
        {
            q.train(10_000)?;
        }
        secs.push(t0.elapsed().as_secs_f64());
        let reached = q
            .evaluations()
            .iter()
            .find(|e| e.length.mean >= 20.0)
            .map_or(f64::NAN, |e| e.episode as f64);
        episodes.push(reached);
    }
    emit("snake tabular-q ms to mean length 20 (10x10)", 1000.0 * median(secs));
    emit("snake tabular-q episodes to mean length 20 (10x10)", median(episodes));
    Ok(())
}
