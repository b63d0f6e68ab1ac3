//! The light-seeking snake of [1] end to end: learn "circle the light" for 50 trials in the empty arena, run the
//! greedy table for 120 s, apply it unchanged among pegs and compare the two arenas' state
//! visits; then learn "approach the light" and count how often it reaches the light. Untrained
//! tables run on the same seeds for comparison.
//!
//! cargo run --release --example light_snake [-- SEED]

use snakelab::agent::q_table::QLearning;
use snakelab::env::light_snake::{
    ACTIONS, ArenaKind, LightSnakeConfig, RewardPreset, STATES, TAIL_ANGLES_DEG,
};
use snakelab::lab::light_snake::{
    LightSnakeLab, LightSnakeLabConfig, StateGraph, evaluate, paper_learning,
};

fn learn(reward: RewardPreset, seed: u64) -> Result<QLearning, snakelab::Error> {
    let config = LightSnakeLabConfig {
        env: LightSnakeConfig { reward, ..LightSnakeConfig::default() },
        seed,
        ..LightSnakeLabConfig::default()
    };
    let mut lab = LightSnakeLab::new(config)?;
    let trials = lab.train_trials(50)?;
    let rewards: Vec<String> = trials.iter().map(|t| format!("{:.0}", t.total_reward)).collect();
    let full = trials.iter().filter(|t| t.end == "time-limit").count();
    println!(
        "{}: 50 trials, {full} lasted the full 50 s; reward per trial: {}",
        reward.name(),
        rewards.join(" ")
    );
    Ok(lab.agent().clone())
}

/// The most frequent transitions, as `from -> to (count)` with states as (light bin, tail °).
fn top_transitions(g: &StateGraph, n: usize) -> String {
    let nodes = g.visits.len();
    let name = |s: usize| {
        if s == STATES {
            "out".to_string()
        } else {
            format!("L{}/{:+}", s / 5, TAIL_ANGLES_DEG[s % 5])
        }
    };
    let mut edges: Vec<(u64, usize)> =
        g.transitions.iter().copied().zip(0..).filter(|(c, _)| *c > 0).collect();
    edges.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    edges
        .iter()
        .take(n)
        .map(|(c, i)| format!("{}->{} ({c})", name(i / nodes), name(i % nodes)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn main() -> Result<(), snakelab::Error> {
    let seed: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let untrained = QLearning::new(STATES, ACTIONS, paper_learning(), 99)?;

    let circle = learn(RewardPreset::CircleTheLight, seed)?;
    let empty = LightSnakeConfig::default();
    let pegs = LightSnakeConfig { arena: ArenaKind::Pegs, ..LightSnakeConfig::default() };
    let (mut g_empty, mut g_pegs) = (StateGraph::default(), StateGraph::default());
    println!("\ngreedy, 120 s per start:");
    for s in 100..105 {
        let e = evaluate(&empty, &circle, 120.0, s)?;
        let p = evaluate(&pegs, &circle, 120.0, s)?;
        let u = evaluate(&empty, &untrained, 120.0, s)?;
        println!("  start {s} empty    {}", e);
        println!("  start {s} pegs     {}", p);
        println!("  start {s} untrained{}", u);
        g_empty.merge(&e.graph);
        g_pegs.merge(&p.graph);
    }
    println!(
        "\nstate visits, total variation distance empty vs pegs: {:.3}",
        g_empty.total_variation(&g_pegs)
    );
    println!("  empty arena, top transitions: {}", top_transitions(&g_empty, 6));
    println!("  peg arena,   top transitions: {}", top_transitions(&g_pegs, 6));

    let approach = learn(RewardPreset::ApproachTheLight, seed)?;
    let config =
        LightSnakeConfig { reward: RewardPreset::ApproachTheLight, ..LightSnakeConfig::default() };
    let (mut reached, mut baseline, mut secs) = (0, 0, 0.0);
    for s in 200..220 {
        let e = evaluate(&config, &approach, 50.0, s)?;
        if e.reached_light() {
            reached += 1;
            secs += e.seconds;
        }
        baseline += evaluate(&config, &untrained, 50.0, s)?.reached_light() as usize;
    }
    println!(
        "\napproach: reached the light from {reached}/20 random starts (mean {:.1} s), untrained {baseline}/20",
        secs / reached.max(1) as f64
    );
    Ok(())
}
