//! Q-learning on the repaired paper maze learns: with position states it finds a shortest route;
//! with the paper's aliased sensor states it still beats an untrained table on the same seeds.

use snakelab::agent::q_table::{EpsilonSchedule, QLearningConfig};
use snakelab::env::maze::{Encoding, MazeConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};

#[test]
fn position_encoding_learns_a_shortest_route() {
    for seed in 0..3 {
        let config = MazeLabConfig {
            env: MazeConfig { encoding: Encoding::Position, ..MazeConfig::default() },
            learning: QLearningConfig {
                learning_rate: 0.2,
                epsilon: EpsilonSchedule { start: 1.0, decay: 0.9, min: 0.0 },
                ..QLearningConfig::default()
            },
            seed,
            ..MazeLabConfig::default()
        };
        let mut lab = MazeLab::new(config).unwrap();
        let untrained = lab.greedy_steps_to_goal().unwrap();
        lab.train_episodes(200).unwrap();
        let shortest = lab.shortest().unwrap().actions;
        let learned = lab.greedy_steps_to_goal().unwrap();
        assert_eq!(
            untrained, None,
            "seed {seed}: an all-zero table should not find the goal greedily"
        );
        assert!(
            learned.is_some_and(|steps| steps <= shortest),
            "seed {seed}: greedy {learned:?} vs shortest {shortest}"
        );
    }
}

/// Mean steps to the goal over greedy runs (ties broken at random), with failures counted as
/// the time limit.
fn mean_greedy_steps(lab: &MazeLab, runs: usize) -> f64 {
    let limit = lab.config().max_steps as f64;
    let mut total = 0.0;
    let mut lab = lab.clone();
    for _ in 0..runs {
        // Each call runs on a copy; advancing the lab's own generator makes the runs differ.
        total += lab.greedy_steps_to_goal().unwrap().map_or(limit, |s| s as f64);
        lab.advance(1, snakelab::agent::Mode::Greedy).unwrap();
    }
    total / runs as f64
}

#[test]
fn aliased_sensor_encoding_beats_an_untrained_table_on_the_same_seeds() {
    let (mut learned_sum, mut untrained_sum) = (0.0, 0.0);
    let seeds: Vec<u64> = (0..16).collect();
    for &seed in &seeds {
        let mut lab = MazeLab::new(MazeLabConfig { seed, ..MazeLabConfig::default() }).unwrap();
        untrained_sum += mean_greedy_steps(&lab, 5);
        lab.train_episodes(50).unwrap();
        learned_sum += mean_greedy_steps(&lab, 5);
    }
    let n = seeds.len() as f64;
    let (learned, untrained) = (learned_sum / n, untrained_sum / n);
    eprintln!(
        "sensor encoding, 50 paper episodes: learned {learned:.1} mean steps vs untrained {untrained:.1}"
    );
    assert!(learned < 0.6 * untrained, "learned {learned} vs untrained {untrained}");
}
