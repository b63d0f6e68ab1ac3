//! Bad maze and learner input is refused with a message that says what is wrong.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use snakelab::agent::q_table::QLearningConfig;
use snakelab::env::maze::{Maze, MazeSpec};
use snakelab::grid::Heading;
use snakelab::lab::maze::{MazeChoice, MazeLab, MazeLabConfig};

fn spec(grid: Vec<Vec<u8>>, start: (usize, usize), goal: (usize, usize)) -> MazeSpec {
    MazeSpec { grid, start, heading: Heading::Right, goal }
}

fn maze_error(spec: MazeSpec) -> String {
    Maze::new(&spec).unwrap_err().to_string()
}

#[test]
fn empty_maze_is_refused() {
    assert_eq!(maze_error(spec(vec![], (0, 0), (0, 1))), "invalid maze: the grid has no rows");
    assert_eq!(
        maze_error(spec(vec![vec![]], (0, 0), (0, 1))),
        "invalid maze: the grid's first row is empty"
    );
}

#[test]
fn ragged_rows_are_refused() {
    let err = maze_error(spec(vec![vec![0, 0, 0], vec![0, 0]], (0, 0), (0, 2)));
    assert_eq!(err, "invalid maze: ragged rows: row 0 has 3 cells but row 1 has 2");
}

#[test]
fn start_or_goal_on_a_wall_or_outside_is_refused() {
    let grid = vec![vec![1, 0, 0], vec![0, 0, 1]];
    assert_eq!(
        maze_error(spec(grid.clone(), (0, 0), (0, 2))),
        "invalid maze: start (0,0) is on a wall"
    );
    assert_eq!(
        maze_error(spec(grid.clone(), (0, 1), (1, 2))),
        "invalid maze: goal (1,2) is on a wall"
    );
    assert_eq!(
        maze_error(spec(grid.clone(), (0, 1), (5, 0))),
        "invalid maze: goal (5,0) is outside the 2x3 grid"
    );
    assert_eq!(
        maze_error(spec(vec![vec![0, 2]], (0, 0), (0, 1))),
        "invalid maze: cell (0,1) is 2; use 0 for path, 1 for wall"
    );
}

#[test]
fn nan_or_negative_rates_are_refused() {
    let cases = [
        (
            QLearningConfig { learning_rate: f64::NAN, ..Default::default() },
            "invalid config `learning.learning_rate`: must be a finite number, got NaN",
        ),
        (
            QLearningConfig { learning_rate: -0.1, ..Default::default() },
            "invalid config `learning.learning_rate`: must be in [0, 1], got -0.1",
        ),
        (
            QLearningConfig { discount: 1.5, ..Default::default() },
            "invalid config `learning.discount`: must be in [0, 1], got 1.5",
        ),
    ];
    for (learning, expected) in cases {
        let err =
            MazeLab::new(MazeLabConfig { learning, ..Default::default() }).unwrap_err().to_string();
        assert_eq!(err, expected);
    }
    let mut eps = QLearningConfig::default();
    eps.epsilon.decay = -1.0;
    let err = MazeLab::new(MazeLabConfig { learning: eps, ..Default::default() })
        .unwrap_err()
        .to_string();
    assert_eq!(err, "invalid config `learning.epsilon.decay`: must be in [0, 1], got -1");
}

#[test]
fn wrong_config_json_is_refused_with_the_field() {
    let err = MazeLabConfig::from_json(r#"{"seed": 1, "learnign": {}}"#).unwrap_err().to_string();
    assert!(err.contains("unknown field `learnign`"), "{err}");
    let err = MazeLabConfig::from_json(r#"{"learning": {"learning_rate": "fast"}}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains("invalid type: string \"fast\""), "{err}");
    let err = MazeLabConfig::from_json(r#"{"max_steps": 0}"#)
        .and_then(MazeLab::new)
        .unwrap_err()
        .to_string();
    assert_eq!(err, "invalid config `max_steps`: must be at least 1");
    let parsed = MazeLabConfig::from_json(
        r#"{"seed": 4, "maze": {"generated": {"rows": 7, "cols": 9, "loops": 0.1, "seed": 2}}}"#,
    )
    .unwrap();
    assert_eq!(parsed.maze, MazeChoice::Generated { rows: 7, cols: 9, loops: 0.1, seed: 2 });
}

#[test]
fn an_edit_that_cuts_off_the_goal_is_undone() {
    let mut lab = MazeLab::new(MazeLabConfig::default()).unwrap();
    lab.train_episodes(5).unwrap();
    let before = lab.table().clone();
    // (13,11) is the repair: walling it again cuts the goal off.
    let err = lab.toggle_wall((13, 11)).unwrap_err().to_string();
    assert!(err.starts_with("goal (14,11) is not reachable"), "{err}");
    assert!(!lab.env().maze().is_wall((13, 11)));
    assert_eq!(lab.table(), &before);
    assert_eq!(lab.history().total(), 5);
    assert!(lab.toggle_wall((14, 11)).unwrap_err().to_string().contains("cannot be walls"));
}

#[test]
fn episode_lengths_past_the_bound_are_refused() {
    // A greedy rollout of a policy that loops runs the whole episode: 4,294,967,295 steps grew
    // its trail to gigabytes in wasm before this bound.
    for max_steps in [snakelab::env::MAX_EPISODE_STEPS + 1, 4_294_967_295] {
        let err = MazeLab::new(MazeLabConfig { max_steps, ..Default::default() })
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            format!("invalid config `max_steps`: must be at most 1000000, got {max_steps}")
        );
        let deep =
            snakelab::lab::deep::DeepLabConfig { max_steps: Some(max_steps), ..Default::default() };
        let err = snakelab::lab::deep::DeepLab::new(deep).unwrap_err().to_string();
        assert!(err.contains("`max_steps`: must be at most 1000000"), "{err}");
    }
    let max_steps = snakelab::env::MAX_EPISODE_STEPS;
    let mut lab = MazeLab::new(MazeLabConfig { max_steps, ..Default::default() }).unwrap();
    // A table whose greedy action is always "turn left" (action 0) spins on the spot for ever.
    let mut file: serde_json::Value = serde_json::from_str(&lab.export_json()).unwrap();
    for (i, value) in file["data"]["values"].as_array_mut().unwrap().iter_mut().enumerate() {
        *value = serde_json::json!(if i % 3 == 0 { 1.0 } else { 0.0 });
    }
    lab.import_json(&file.to_string()).unwrap();
    // The longest allowed rollout then runs all its steps holding one episode's trail: max_steps
    // + 1 poses of 4 bytes, at most twice that with Vec's doubling.
    let (steps, peak) = peak_bytes_during(|| lab.greedy_steps_to_goal().unwrap());
    assert_eq!(steps, None, "the spinning policy arrived, so the rollout was not the longest");
    let bound = 2 * 4 * (max_steps + 1);
    println!("greedy rollout of {max_steps} steps: peak {peak} bytes allocated (bound {bound})");
    assert!(peak <= bound, "the rollout of {max_steps} steps peaked at {peak} bytes, over {bound}");
}

/// Counts the bytes each thread holds, so that a test measures what one call allocates at its
/// peak (each test runs on a thread of its own).
struct Counting;

#[global_allocator]
static COUNTING: Counting = Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn count(bytes: isize) {
    let _ = LIVE.try_with(|live| {
        live.set(live.get() + bytes);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(live.get())));
    });
}

// SAFETY: every call is System's, with the caller's arguments; counting allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let ptr = unsafe { System.alloc(layout) };
        if !ptr.is_null() {
            count(layout.size() as isize);
        }
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        count(-(layout.size() as isize));
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let new = unsafe { System.realloc(ptr, layout, new_size) };
        if !new.is_null() {
            count(new_size as isize - layout.size() as isize);
        }
        new
    }
}

/// `f()` and the most bytes this thread held during it beyond what it held before.
fn peak_bytes_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let start = LIVE.with(Cell::get);
    PEAK.with(|peak| peak.set(start));
    let result = f();
    (result, (PEAK.with(Cell::get) - start) as usize)
}
