//! The planners never choose a move that dies this step while a safe one exists (so never a
//! wall) on open boards, odd boards and boards with obstacles; the Hamiltonian planner fills an
//! 8×8 board on every seed tried and refuses boards with no Hamiltonian cycle.

use snakelab::Error;
use snakelab::env::snake::{Game, GameSpec, SnakeConfig, Status};
use snakelab::grid::Heading;
use snakelab::planner::snake::{Hamiltonian, PlannerKind, SnakePolicy};

/// Plays `game` to its end (or `cap` moves) checking every decision; returns the final game.
fn play_checked(mut game: Game, policy: &mut dyn SnakePolicy, name: &str, cap: usize) -> Game {
    policy.reset(&game);
    while !game.is_over() && game.steps() < cap {
        let action = policy.act(&game).expect("planners do not fail");
        assert!(action < 3, "{name}: action {action}");
        let safe_exists = (0..3).any(|a| !game.is_fatal(a));
        if safe_exists {
            assert!(
                !game.is_fatal(action),
                "{name}: chose a fatal move with a safe one available at step {} ({:?})",
                game.steps(),
                game.to_spec()
            );
        }
        game.step(action).unwrap();
    }
    game
}

const PLANNERS: [PlannerKind; 6] = [
    PlannerKind::Hamiltonian,
    PlannerKind::FloodFill,
    PlannerKind::Bfs,
    PlannerKind::AStar,
    PlannerKind::Dfs,
    PlannerKind::WallFollower,
];

#[test]
fn no_planner_moves_into_a_wall_or_the_body_while_it_has_a_choice() {
    for (rows, cols) in [(8, 8), (6, 10), (7, 9), (5, 4)] {
        let config = SnakeConfig { rows, cols, ..SnakeConfig::default() };
        for kind in PLANNERS {
            let Ok(mut planner) = kind.build(&config, 1) else {
                assert_eq!(
                    kind,
                    PlannerKind::Hamiltonian,
                    "only the Hamiltonian planner may refuse a board"
                );
                continue;
            };
            for seed in 0..12 {
                let game = Game::new(rows, cols, 2, seed).unwrap();
                play_checked(game, planner.as_mut(), kind.name(), 3000);
            }
        }
    }
}

#[test]
fn planners_keep_clear_of_obstacles() {
    // A 9×9 board with a wall segment and scattered rocks; starts are drawn clear of them.
    let obstacles = vec![(2, 2), (2, 3), (2, 4), (2, 5), (6, 1), (5, 6), (6, 6), (4, 8), (8, 4)];
    let template = GameSpec {
        rows: 9,
        cols: 9,
        body: vec![(0, 0)],
        heading: Heading::Right,
        food: Some((0, 8)),
        obstacles,
    };
    let config = SnakeConfig::square(9);
    for kind in PLANNERS.into_iter().filter(|&k| k != PlannerKind::Hamiltonian) {
        let mut planner = kind.build(&config, 2).unwrap();
        for seed in 0..12 {
            let mut game = Game::from_spec(&template, seed).unwrap();
            game.restart();
            play_checked(game, planner.as_mut(), kind.name(), 3000);
        }
    }
    // The Hamiltonian planner, off its cycle, falls back on the flood-fill planner and stays safe.
    let mut hamiltonian = PlannerKind::Hamiltonian.build(&SnakeConfig::square(8), 0).unwrap();
    let rocks = GameSpec {
        rows: 8,
        cols: 8,
        body: vec![(0, 0)],
        heading: Heading::Right,
        food: Some((7, 7)),
        obstacles: vec![(3, 3), (4, 4)],
    };
    for seed in 0..5 {
        let mut game = Game::from_spec(&rocks, seed).unwrap();
        game.restart();
        play_checked(game, hamiltonian.as_mut(), "hamiltonian with obstacles", 2000);
    }
}

#[test]
fn hamiltonian_fills_an_8x8_board_on_every_seed() {
    let mut planner = PlannerKind::Hamiltonian.build(&SnakeConfig::square(8), 0).unwrap();
    for seed in 0..150 {
        let game =
            play_checked(Game::new(8, 8, 2, seed).unwrap(), planner.as_mut(), "hamiltonian", 5000);
        assert_eq!(
            game.status(),
            Status::Won,
            "seed {seed}: length {} after {} steps",
            game.len(),
            game.steps()
        );
        assert_eq!(game.len(), 64);
    }
}

#[test]
fn hamiltonian_without_shortcuts_and_on_other_even_boards_also_fills() {
    for (rows, cols) in [(4, 6), (7, 6), (6, 5), (10, 10)] {
        for shortcuts in [0.0, 0.5] {
            let mut planner = Hamiltonian::new(rows, cols).unwrap().with_shortcuts_below(shortcuts);
            for seed in 0..6 {
                let game = play_checked(
                    Game::new(rows, cols, 2, seed).unwrap(),
                    &mut planner,
                    "hamiltonian",
                    20_000,
                );
                assert_eq!(
                    game.status(),
                    Status::Won,
                    "{rows}x{cols} shortcuts {shortcuts} seed {seed}"
                );
            }
        }
    }
}

#[test]
fn hamiltonian_cycle_visits_every_cell_once_through_neighbours() {
    for (rows, cols) in [(2, 2), (8, 8), (3, 4), (6, 7)] {
        let cycle = Hamiltonian::new(rows, cols).unwrap().cycle();
        assert_eq!(cycle.len(), rows * cols);
        let mut seen = vec![false; rows * cols];
        for (i, &(r, c)) in cycle.iter().enumerate() {
            assert!(
                !std::mem::replace(&mut seen[r * cols + c], true),
                "{rows}x{cols}: ({r},{c}) twice"
            );
            let (nr, nc) = cycle[(i + 1) % cycle.len()];
            assert_eq!(
                r.abs_diff(nr) + c.abs_diff(nc),
                1,
                "{rows}x{cols}: step {i} is not to a neighbour"
            );
        }
    }
    let err = Hamiltonian::new(7, 9).expect_err("odd by odd has no Hamiltonian cycle");
    assert!(
        matches!(&err, Error::InvalidConfig { field, reason } if field == "planner" && reason.contains("even side")),
        "{err}"
    );
}
