//! The maze environment keeps Gymnasium's contract, detects the printed maze's unreachable goal,
//! and its search agrees with the paper's geometry once the goal is joined.

use snakelab::Error;
use snakelab::env::maze::{Maze, MazeConfig, MazeEnv, MazeSpec, Moves, PAPER_REPAIR};
use snakelab::env::{Env, TimeLimit};
use snakelab::grid::Heading;
use snakelab::planner::maze::{shortest_action_count, shortest_cell_path};
use snakelab::rng::Rng;

fn paper_env(config: MazeConfig) -> TimeLimit<MazeEnv> {
    TimeLimit::new(MazeEnv::new(Maze::paper_repaired(), config).expect("repaired maze"), 200)
        .expect("limit")
}

fn random_rollout(
    env: &mut TimeLimit<MazeEnv>,
    seed: u64,
    steps: usize,
) -> Vec<(usize, f64, bool, bool)> {
    let mut rng = Rng::seed(seed);
    let mut out = Vec::new();
    out.push((env.reset(Some(seed)), 0.0, false, false));
    for _ in 0..steps {
        let n = env.action_space().size();
        let step = env.step(&rng.below(n)).expect("step");
        out.push((step.obs, step.reward, step.terminated, step.truncated));
        if step.terminated || step.truncated {
            out.push((env.reset(None), 0.0, false, false));
        }
    }
    out
}

#[test]
fn same_seed_gives_the_same_trajectory() {
    let a = random_rollout(&mut paper_env(MazeConfig::default()), 3, 500);
    let b = random_rollout(&mut paper_env(MazeConfig::default()), 3, 500);
    let c = random_rollout(&mut paper_env(MazeConfig::default()), 4, 500);
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn observations_stay_inside_the_observation_space() {
    for encoding in
        [snakelab::env::maze::Encoding::Sensors, snakelab::env::maze::Encoding::Position]
    {
        for moves in [Moves::Relative, Moves::Absolute] {
            let mut env = paper_env(MazeConfig { encoding, moves, ..MazeConfig::default() });
            let space = env.observation_space();
            for (obs, ..) in random_rollout(&mut env, 1, 2000) {
                assert!(
                    space.contains_index(obs),
                    "{obs} outside {space:?} ({encoding:?}, {moves:?})"
                );
            }
        }
    }
}

#[test]
fn time_limit_truncates_and_step_after_the_end_is_refused() {
    let mut env =
        TimeLimit::new(MazeEnv::new(Maze::paper_repaired(), MazeConfig::default()).unwrap(), 3)
            .unwrap();
    env.reset(None);
    let turn_left = 0;
    assert!(!env.step(&turn_left).unwrap().truncated);
    assert!(!env.step(&turn_left).unwrap().truncated);
    let last = env.step(&turn_left).unwrap();
    assert!(last.truncated && !last.terminated);
    assert_eq!(env.step(&turn_left), Err(Error::EpisodeOver));
}

#[test]
fn out_of_range_action_is_an_error_not_a_panic() {
    let mut env = paper_env(MazeConfig::default());
    env.reset(None);
    let err = env.step(&3).unwrap_err();
    assert!(err.to_string().contains("3 is not in 0..3"), "{err}");
}

#[test]
fn sensor_bits_follow_the_papers_left_right_ahead_order() {
    let maze = Maze::paper_repaired();
    // At the start (0,0) facing right: left is outside the grid, right is the wall (1,0),
    // ahead (0,1) is open -> obstacle left, obstacle right, path ahead = 0b110.
    assert_eq!(maze.sensor_state((0, 0), Heading::Right), 0b110);
    // Facing up from (0,0): left outside, right (0,1) open, ahead outside -> 0b101.
    assert_eq!(maze.sensor_state((0, 0), Heading::Up), 0b101);
}

#[test]
fn printed_maze_is_refused_with_the_cells_that_would_join_it() {
    let err = MazeEnv::new(Maze::paper_printed(), MazeConfig::default()).unwrap_err();
    let Error::UnreachableGoal { goal, goal_region, bridges, .. } = &err else {
        panic!("wrong error {err:?}")
    };
    assert_eq!(*goal, (14, 11));
    assert_eq!(goal_region.len(), 5);
    assert!(bridges.contains(&PAPER_REPAIR), "{bridges:?}");
    let message = err.to_string();
    assert!(message.contains("goal (14,11) is not reachable from start (0,0)"), "{message}");
    assert!(message.contains("(13,11)"), "{message}");
}

#[test]
fn repaired_maze_shortest_path_is_25_moves_and_30_actions() {
    let maze = Maze::paper_repaired();
    let path = shortest_cell_path(&maze).expect("reachable");
    assert_eq!(path.len() - 1, 25);
    assert!(path.windows(2).all(|w| w[0].0.abs_diff(w[1].0) + w[0].1.abs_diff(w[1].1) == 1));
    assert!(path.iter().all(|&c| !maze.is_wall(c)));
    assert_eq!(shortest_action_count(&maze, Moves::Absolute), Some(25));
    assert_eq!(shortest_action_count(&maze, Moves::Relative), Some(30));
}

#[test]
fn generated_mazes_are_seeded_and_solvable() {
    let a = Maze::generate(15, 21, 0.1, 9).unwrap();
    assert_eq!(a, Maze::generate(15, 21, 0.1, 9).unwrap());
    assert_ne!(a, Maze::generate(15, 21, 0.1, 10).unwrap());
    for seed in 0..20 {
        let maze = Maze::generate(11, 13, 0.2, seed).unwrap();
        maze.check_reachable().unwrap();
        assert!(shortest_cell_path(&maze).unwrap().len() > 10, "seed {seed} too easy");
    }
}

#[test]
fn maze_spec_round_trips_through_json() {
    let maze = Maze::generate(9, 9, 0.0, 1).unwrap();
    let json = serde_json::to_string(&maze.to_spec()).unwrap();
    let spec: MazeSpec = serde_json::from_str(&json).unwrap();
    assert_eq!(Maze::new(&spec).unwrap(), maze);
}
