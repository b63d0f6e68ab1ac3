//! Seed 000's result, seeded and against an untrained table on the same seeds: after 50 trials
//! of "circle the light" the greedy policy circles (120 s with the tip-to-light distance inside a
//! band and the light on the right), after 50 trials of "approach the light" it reaches the light
//! from most random starts, and the circling table, unchanged, keeps circling among pegs with a
//! state-visit distribution close to the empty arena's.

use std::sync::OnceLock;

use snakelab::agent::q_table::QLearning;
use snakelab::env::light_snake::{ACTIONS, ArenaKind, LightSnakeConfig, RewardPreset, STATES};
use snakelab::lab::light_snake::{
    Evaluation, LightSnakeLab, LightSnakeLabConfig, StateGraph, evaluate, paper_learning,
};

const LEARN_SEED: u64 = 1;
/// The circling band for the head's tip, m (the trained robot starts 0.45–0.55 m out).
const BAND: (f32, f32) = (0.15, 1.0);

fn learned(reward: RewardPreset) -> QLearning {
    let config = LightSnakeLabConfig {
        env: LightSnakeConfig { reward, ..LightSnakeConfig::default() },
        seed: LEARN_SEED,
        ..LightSnakeLabConfig::default()
    };
    let mut lab = LightSnakeLab::new(config).unwrap();
    let trials = lab.train_trials(50).unwrap();
    let full = trials.iter().filter(|t| t.end == "time-limit").count();
    println!(
        "{}: 50 trials, {full} ran the full 50 s, last 10 rewards {:?}",
        reward.name(),
        trials[40..].iter().map(|t| t.total_reward).collect::<Vec<_>>()
    );
    lab.agent().clone()
}

fn circle_table() -> &'static QLearning {
    static CIRCLE: OnceLock<QLearning> = OnceLock::new();
    CIRCLE.get_or_init(|| learned(RewardPreset::CircleTheLight))
}

fn untrained() -> QLearning {
    QLearning::new(STATES, ACTIONS, paper_learning(), 99).unwrap()
}

fn circles(e: &Evaluation) -> bool {
    e.end == "time-limit"
        && e.min_distance >= BAND.0
        && e.max_distance <= BAND.1
        && e.light_right_fraction >= 0.95
}

#[test]
fn after_fifty_trials_the_greedy_policy_circles_the_light() {
    let config = LightSnakeConfig::default();
    let (mut trained_ok, mut untrained_ok) = (0, 0);
    for seed in 100..105 {
        let t = evaluate(&config, circle_table(), 120.0, seed).unwrap();
        let u = evaluate(&config, &untrained(), 120.0, seed).unwrap();
        println!("seed {seed}: trained {} | untrained {}", t, u);
        trained_ok += circles(&t) as usize;
        untrained_ok += circles(&u) as usize;
    }
    println!("circling for 120 s: trained {trained_ok}/5, untrained {untrained_ok}/5");
    assert!(trained_ok >= 4, "trained table circled in only {trained_ok}/5 runs");
    assert!(
        untrained_ok <= 1,
        "untrained table circled in {untrained_ok}/5 runs: the test cannot tell learning apart"
    );
}

#[test]
fn after_fifty_trials_of_approach_the_greedy_policy_reaches_the_light() {
    let table = learned(RewardPreset::ApproachTheLight);
    let config =
        LightSnakeConfig { reward: RewardPreset::ApproachTheLight, ..LightSnakeConfig::default() };
    let (mut trained, mut baseline) = (0, 0);
    for seed in 200..210 {
        let t = evaluate(&config, &table, 50.0, seed).unwrap();
        let u = evaluate(&config, &untrained(), 50.0, seed).unwrap();
        trained += t.reached_light() as usize;
        baseline += u.reached_light() as usize;
    }
    println!(
        "approach: reached the light from {trained}/10 random starts, untrained {baseline}/10"
    );
    assert!(trained >= 7, "reached the light from only {trained}/10 starts");
    assert!(
        trained >= baseline + 3,
        "trained {trained}/10 is no better than untrained {baseline}/10"
    );
}

#[test]
fn the_circling_table_unchanged_keeps_circling_among_pegs() {
    let table = circle_table();
    let before = table.table().clone();
    let empty = LightSnakeConfig::default();
    let pegs = LightSnakeConfig { arena: ArenaKind::Pegs, ..LightSnakeConfig::default() };
    let (mut g_empty, mut g_pegs, mut g_untrained) =
        (StateGraph::default(), StateGraph::default(), StateGraph::default());
    let (mut circling, mut untrained_circling, mut touched) = (0, 0, 0);
    for seed in 300..305 {
        let e = evaluate(&empty, table, 120.0, seed).unwrap();
        let p = evaluate(&pegs, table, 120.0, seed).unwrap();
        let u = evaluate(&empty, &untrained(), 120.0, seed).unwrap();
        let up = evaluate(&pegs, &untrained(), 120.0, seed).unwrap();
        println!("seed {seed}: empty {} | pegs {} | untrained among pegs {}", e, p, up);
        // Circling among pegs, judged the same way for the trained and the untrained table.
        let circles_among_pegs =
            |e: &Evaluation| e.end == "time-limit" && e.light_right_fraction >= 0.9;
        circling += circles_among_pegs(&p) as usize;
        untrained_circling += circles_among_pegs(&up) as usize;
        touched += (p.touching_fraction > 0.0) as usize;
        g_empty.merge(&e.graph);
        g_pegs.merge(&p.graph);
        g_untrained.merge(&u.graph);
    }
    let transfer = g_empty.total_variation(&g_pegs);
    let versus_untrained = g_empty.total_variation(&g_untrained);
    println!(
        "among pegs: circled 120 s in {circling}/5, untrained {untrained_circling}/5; TV(empty, pegs) = {transfer:.3}, TV(empty, untrained) = {versus_untrained:.3}"
    );
    assert_eq!(table.table(), &before, "evaluation changed the table");
    assert!(circling >= 4, "circled among pegs in only {circling}/5 runs");
    assert!(
        untrained_circling <= 1,
        "an untrained table circled among pegs in {untrained_circling}/5 runs: the count cannot tell learning apart"
    );
    assert!(
        touched >= 4,
        "the body touched pegs in only {touched}/5 runs: the pegs were not in the way"
    );
    assert!(transfer < 0.35, "state visits differ by TV {transfer:.3} between the arenas");
    assert!(
        transfer < versus_untrained,
        "pegs changed the visits ({transfer:.3}) as much as not learning ({versus_untrained:.3})"
    );
}
