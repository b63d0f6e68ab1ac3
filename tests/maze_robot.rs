//! The table learned on the grid drives the physical maze robot unchanged: in rapier2d, with
//! walls as colliders and three ray-cast range sensors at 30 cm, the robot reads the grid's sensor
//! state in every pose and, driven by the greedy table, takes the grid's route to the goal.

use snakelab::agent::q_table::QTable;
use snakelab::env::Env;
use snakelab::env::maze::{Maze, MazeConfig, MazeEnv, MazeRobot, MazeRobotConfig, Pose};
use snakelab::grid::Heading;
use snakelab::lab::maze::{MazeLab, MazeLabConfig, deploy_table};

#[test]
fn ray_cast_sensors_read_the_grid_state_in_every_pose() {
    let maze = Maze::paper_repaired();
    let mut robot = MazeRobot::new(&maze, MazeRobotConfig::default()).unwrap();
    let mut checked = 0;
    for r in 0..maze.rows() {
        for c in 0..maze.cols() {
            if maze.is_wall((r, c)) {
                continue;
            }
            for heading in Heading::ALL {
                robot.place(Pose { cell: (r, c), heading });
                assert_eq!(
                    robot.sensor_state(),
                    maze.sensor_state((r, c), heading),
                    "at ({r},{c}) facing {heading:?}: ranges {:?}",
                    robot.ranges()
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 4 * 68);
}

/// The cells the grid robot visits under the table's first-best greedy actions.
fn grid_route(maze: &Maze, table: &QTable, max_actions: usize) -> (Vec<(usize, usize)>, bool) {
    let mut env = MazeEnv::new(maze.clone(), MazeConfig::default()).unwrap();
    let mut state = env.reset(None);
    let mut cells = vec![maze.start()];
    for _ in 0..max_actions {
        let step = env.step(&table.argmax(state)).unwrap();
        cells.push(env.pose().cell);
        if step.terminated {
            return (cells, true);
        }
        state = step.obs;
    }
    (cells, false)
}

#[test]
fn the_grid_table_drives_the_physical_robot_along_the_grid_route() {
    let maze = Maze::paper_repaired();
    let mut deployed = 0;
    for seed in 0..6 {
        let mut lab = MazeLab::new(MazeLabConfig { seed, ..MazeLabConfig::default() }).unwrap();
        lab.train_episodes(50).unwrap();
        let (route, reached) = grid_route(&maze, lab.table(), 60);
        if !reached {
            continue; // an aliased table that loops on the grid loops in physics too; nothing to compare
        }
        let mut robot = MazeRobot::new(&maze, MazeRobotConfig::default()).unwrap();
        let run = deploy_table(&mut robot, lab.table(), 60).unwrap();
        assert!(run.reached_goal, "seed {seed}: the robot did not arrive; cells {:?}", run.cells);
        assert_eq!(run.cells, route, "seed {seed}");
        deployed += 1;
    }
    assert!(deployed >= 2, "only {deployed} seeds gave a table that reaches the goal on the grid");
}

#[test]
fn a_wrong_sized_table_is_refused() {
    let mut robot = MazeRobot::new(&Maze::paper_repaired(), MazeRobotConfig::default()).unwrap();
    let table = QTable::new(720, 3, 0.0).unwrap();
    let err = deploy_table(&mut robot, &table, 10).unwrap_err().to_string();
    assert_eq!(err, "wrong shape for deployed table: expected 8x3 (sensor states), got 720x3");
    let err = MazeRobot::new(
        &Maze::paper_repaired(),
        MazeRobotConfig { radius: 0.3, ..MazeRobotConfig::default() },
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.starts_with("invalid config `radius`"), "{err}");
}
