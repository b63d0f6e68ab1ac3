//! A lab restored from a snapshot taken partway through a golden run finishes that run with the
//! golden figures, natively and in wasm; and the snapshot itself is the same bytes on both
//! (its length and FNV-1a hash are golden).

use snakelab::agent::Mode;
use snakelab::lab::deep::DeepLab;
use snakelab::lab::maze::MazeLab;

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3))
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_restored_crawler_finishes_the_golden_run() {
    let mut lab = super::crawler::golden_lab();
    // Into the first episode (learning starts at step 200), then to its end.
    lab.advance(150, Mode::Train).expect("train");
    lab.advance_to_episode_end(10_000).expect("train");
    let taken = lab.total_steps() as usize;
    let bytes = lab.snapshot().expect("a snapshot between episodes");
    drop(lab);
    let mut resumed = DeepLab::restore(&bytes).expect("restore");
    resumed.advance(super::crawler::GOLDEN_STEPS - taken, Mode::Train).expect("train");
    super::crawler::check_golden(&mut resumed);
    super::golden::check(
        "snapshot_crawler_seed9.txt",
        include_str!("../fixtures/snapshot_crawler_seed9.txt"),
        &format!("after {taken} steps: {} bytes, fnv1a {:016x}\n", bytes.len(), fnv1a(&bytes)),
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_restored_maze_finishes_the_golden_run() {
    let mut lab = super::maze::golden_lab();
    lab.train_episodes(17).expect("train");
    // Partway into episode 18: a tabular lab is saved at any step.
    lab.advance(5, Mode::Train).expect("train");
    let bytes = lab.snapshot();
    drop(lab);
    let mut resumed = MazeLab::restore(&bytes).expect("restore");
    let rest = super::maze::GOLDEN_EPISODES - resumed.history().total();
    resumed.train_episodes(rest).expect("train");
    let curve: Vec<_> = resumed.history().since(0).cloned().collect();
    super::maze::check_golden(&curve, &resumed);
    super::golden::check(
        "snapshot_maze_seed7.txt",
        include_str!("../fixtures/snapshot_maze_seed7.txt"),
        &format!(
            "after 17 episodes and 5 steps: {} bytes, fnv1a {:016x}\n",
            bytes.len(),
            fnv1a(&bytes)
        ),
    );
}
