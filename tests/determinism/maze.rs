//! A seeded Q-learning run on the repaired paper maze gives the same learning curve, episode by
//! episode, natively and in wasm.

use snakelab::lab::maze::{EpisodeRecord, MazeLab, MazeLabConfig};

/// The golden run's lab, untrained.
pub fn golden_lab() -> MazeLab {
    MazeLab::new(MazeLabConfig { seed: 7, ..MazeLabConfig::default() }).expect("lab")
}

/// Episodes the golden run trains.
pub const GOLDEN_EPISODES: usize = 40;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn maze_learning_curve_matches_golden() {
    let mut lab = golden_lab();
    let curve = lab.train_episodes(GOLDEN_EPISODES).expect("train");
    check_golden(&curve, &lab);
}

/// Checks the golden run's curve and table.
pub fn check_golden(curve: &[EpisodeRecord], lab: &MazeLab) {
    let lines: Vec<String> = curve
        .iter()
        .map(|r| format!("{} {} {:?} {}", r.episode, r.steps, r.total_reward, r.reached_goal))
        .collect();
    let table: Vec<String> =
        lab.table().values.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
    let actual = format!("{}\ntable {}\n", lines.join("\n"), table.join(" "));
    super::golden::check(
        "maze_curve_seed7.txt",
        include_str!("../fixtures/maze_curve_seed7.txt"),
        &actual,
    );
}
