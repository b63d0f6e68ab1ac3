//! Snake's rules: the body grows by one per food and only then, the snake dies on the walls and
//! on its body (the tail included), food never appears on the body, a full board is won, bad
//! positions are refused with a message, and relative actions turn the way they say.

use snakelab::Error;
use snakelab::env::Env;
use snakelab::env::snake::{
    Death, Game, GameSpec, LEFT, RIGHT, STRAIGHT, SnakeConfig, SnakeEnv, Status, action_towards,
    turned,
};
use snakelab::grid::Heading;
use snakelab::rng::Rng;

fn spec(
    rows: usize,
    cols: usize,
    body: &[(usize, usize)],
    heading: Heading,
    food: Option<(usize, usize)>,
) -> GameSpec {
    GameSpec { rows, cols, body: body.to_vec(), heading, food, obstacles: Vec::new() }
}

fn game(s: GameSpec) -> Game {
    Game::from_spec(&s, 7).expect("valid position")
}

#[test]
fn eating_grows_the_body_by_one_and_moving_does_not() {
    let mut g = game(spec(5, 5, &[(2, 2), (2, 1)], Heading::Right, Some((2, 3))));
    let outcome = g.step(STRAIGHT).unwrap();
    assert!(outcome.ate && outcome.death.is_none());
    assert_eq!(g.len(), 3);
    assert_eq!(
        g.body().iter().copied().collect::<Vec<_>>(),
        vec![(2, 3), (2, 2), (2, 1)],
        "the tail stays put when eating"
    );
    assert_eq!(g.steps_since_food(), 0);
    let food = g.food().expect("a new food");
    assert!(!g.is_body(food));
    // A move that eats nothing shifts the body: same length, tail gone.
    let before = g.len();
    let action = if g.cell_after(STRAIGHT) == Some(food) { LEFT } else { STRAIGHT };
    let outcome = g.step(action).unwrap();
    assert!(!outcome.ate);
    assert_eq!(g.len(), before);
    assert!(!g.is_body((2, 1)), "the old tail cell is free again");
}

#[test]
fn running_off_the_board_is_a_wall_death() {
    let mut g = game(spec(4, 4, &[(1, 3), (1, 2)], Heading::Right, Some((3, 0))));
    let outcome = g.step(STRAIGHT).unwrap();
    assert_eq!(outcome.death, Some(Death::Wall));
    assert_eq!(g.status(), Status::Dead(Death::Wall));
    assert_eq!(g.head(), (1, 3), "a dead snake stays where it was");
    assert_eq!(g.step(STRAIGHT), Err(Error::EpisodeOver));
}

#[test]
fn running_into_the_body_is_a_body_death() {
    // A hook: turning right twice runs the head into its own side.
    let mut g =
        game(spec(5, 5, &[(2, 2), (2, 1), (3, 1), (3, 2), (3, 3)], Heading::Right, Some((0, 0))));
    assert_eq!(
        g.step(RIGHT).unwrap().death,
        Some(Death::Body),
        "down from (2,2) is (3,2), a body cell"
    );
}

#[test]
fn the_tail_does_not_move_out_of_the_way_first() {
    // A 2×2 loop of four cells: the head's next cell is the tail's.
    let mut g = game(spec(4, 4, &[(0, 0), (1, 0), (1, 1), (0, 1)], Heading::Up, Some((3, 3))));
    assert!(g.is_fatal(RIGHT), "right of up is (0,1), where the tail is");
    assert_eq!(g.step(RIGHT).unwrap().death, Some(Death::Body));
}

#[test]
fn food_never_lands_on_the_body_over_many_random_games() {
    let mut rng = Rng::seed(11);
    let mut foods = 0;
    for seed in 0..200 {
        let mut g = Game::new(6, 7, 2, seed).unwrap();
        while !g.is_over() {
            let food = g.food().expect("food while playing");
            assert!(!g.is_body(food), "seed {seed}: food {food:?} on the body");
            // Random safe moves when there are any, so the snakes get long.
            let safe: Vec<usize> = (0..3).filter(|&a| !g.is_fatal(a)).collect();
            let action = if safe.is_empty() { STRAIGHT } else { safe[rng.below(safe.len())] };
            if g.step(action).unwrap().ate {
                foods += 1;
            }
            if g.steps_since_food() > 200 {
                break;
            }
        }
    }
    assert!(foods > 500, "the games should have eaten a fair amount ({foods})");
}

#[test]
fn eating_the_last_free_cell_wins() {
    // 2×3 board, five cells of body, food on the last one.
    let mut g =
        game(spec(2, 3, &[(0, 1), (0, 2), (1, 2), (1, 1), (1, 0)], Heading::Left, Some((0, 0))));
    let outcome = g.step(STRAIGHT).unwrap();
    assert!(outcome.ate && outcome.won);
    assert_eq!(g.status(), Status::Won);
    assert_eq!(g.food(), None);
    assert_eq!(g.len(), 6);
}

#[test]
fn a_fresh_game_is_straight_with_a_free_cell_ahead_and_food_off_the_body() {
    for seed in 0..300 {
        for (rows, cols, len) in [(8, 8, 2), (3, 5, 2), (10, 4, 3), (2, 2, 1)] {
            let g = Game::new(rows, cols, len, seed).unwrap();
            assert_eq!(g.len(), len);
            assert!(
                !g.is_fatal(STRAIGHT),
                "seed {seed} {rows}x{cols}: straight must be safe at the start"
            );
            let body: Vec<_> = g.body().iter().copied().collect();
            for w in body.windows(2) {
                assert_eq!(
                    snakelab::grid::heading_between(w[1], w[0]),
                    Some(g.heading()),
                    "a straight body behind the head"
                );
            }
            assert!(g.food().is_some_and(|f| !g.is_body(f)));
        }
    }
}

#[test]
fn same_seed_same_game() {
    let run = |seed| {
        let mut g = Game::new(8, 8, 2, seed).unwrap();
        let mut trace = vec![(g.head(), g.food())];
        for i in 0..40 {
            if g.is_over() {
                break;
            }
            g.step(i % 3).unwrap();
            trace.push((g.head(), g.food()));
        }
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn bad_positions_and_configs_are_refused_with_a_reason() {
    let cases = [
        (spec(4, 4, &[], Heading::Up, Some((0, 0))), "board", "the body is empty"),
        (spec(4, 4, &[(1, 1), (1, 3)], Heading::Up, Some((0, 0))), "board", "not adjacent"),
        (
            spec(4, 4, &[(1, 1), (1, 2), (1, 1)], Heading::Up, Some((0, 0))),
            "board",
            "occupied twice",
        ),
        (
            spec(4, 4, &[(1, 1), (1, 2)], Heading::Right, Some((0, 0))),
            "board",
            "points into the neck",
        ),
        (spec(4, 4, &[(1, 1), (1, 2)], Heading::Up, Some((1, 2))), "board", "on the body"),
        (spec(4, 4, &[(1, 1), (1, 2)], Heading::Up, None), "board", "no food"),
        (spec(4, 4, &[(5, 1)], Heading::Up, Some((0, 0))), "board", "outside the 4x4 board"),
        (spec(1, 4, &[(0, 1)], Heading::Up, Some((0, 0))), "rows/cols", "got 1x4"),
    ];
    for (case, want_field, want_reason) in cases {
        match Game::from_spec(&case, 0) {
            Err(Error::InvalidConfig { field, reason }) => assert!(
                field == want_field && reason.contains(want_reason),
                "{case:?} refused for `{field}`: {reason}"
            ),
            other => panic!("{case:?} should be refused, got {other:?}"),
        }
    }
    let err = Game::new(8, 8, 8, 0).expect_err("a start length that leaves no cell ahead");
    assert!(
        matches!(&err, Error::InvalidConfig { field, .. } if field == "initial_length"),
        "{err}"
    );
    let err = Game::new(65, 8, 2, 0).expect_err("a side over 64");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "rows/cols"), "{err}");
    let zero_hunger = SnakeConfig { max_steps_per_food: Some(0), ..SnakeConfig::default() };
    let err =
        SnakeEnv::<snakelab::env::snake::StateBits>::new(zero_hunger, 0).expect_err("refused");
    assert!(
        matches!(&err, Error::InvalidConfig { field, .. } if field == "max_steps_per_food"),
        "{err}"
    );
    let nan_reward = SnakeConfig {
        rewards: snakelab::env::snake::SnakeRewards { food: f64::NAN, ..Default::default() },
        ..SnakeConfig::default()
    };
    let err = nan_reward.validate().unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "rewards.food"), "{err}");
    let mut g = Game::new(5, 5, 2, 0).unwrap();
    assert!(matches!(g.step(3), Err(Error::InvalidAction(_))));
}

#[test]
fn relative_actions_turn_relative_to_the_heading() {
    // Centre of a 5×5 board with a one-cell body, so every turn is possible.
    for heading in Heading::ALL {
        for (action, expect) in
            [(STRAIGHT, heading), (LEFT, heading.turned_left()), (RIGHT, heading.turned_right())]
        {
            let mut g = game(spec(5, 5, &[(2, 2)], heading, Some((0, 0))));
            g.step(action).unwrap();
            let (dr, dc) = expect.delta();
            assert_eq!(
                g.head(),
                ((2 + dr) as usize, (2 + dc) as usize),
                "{heading:?} + action {action}"
            );
            assert_eq!(g.heading(), expect);
            assert_eq!(action_towards(heading, expect), Some(action));
        }
        assert_eq!(
            action_towards(heading, heading.turned_left().turned_left()),
            None,
            "no reverse"
        );
    }
    // The concrete compass: facing up, left is left and right is right; facing down, they swap.
    assert_eq!(turned(Heading::Up, LEFT).unwrap(), Heading::Left);
    assert_eq!(turned(Heading::Up, RIGHT).unwrap(), Heading::Right);
    assert_eq!(turned(Heading::Down, LEFT).unwrap(), Heading::Right);
    assert_eq!(turned(Heading::Right, LEFT).unwrap(), Heading::Up);
    // Four left turns come back to the start cell.
    let mut g = game(spec(5, 5, &[(2, 2)], Heading::Up, Some((0, 0))));
    for _ in 0..4 {
        g.step(LEFT).unwrap();
    }
    assert_eq!(g.head(), (2, 2));
}

#[test]
fn env_terminates_on_death_and_truncates_when_starving() {
    let config =
        SnakeConfig { rows: 6, cols: 6, max_steps_per_food: Some(7), ..SnakeConfig::default() };
    let mut env: SnakeEnv = SnakeEnv::new(config, 3).unwrap();
    // Circling a 2×2 square never reaches the food in the far corner.
    env.reset_to(&spec(6, 6, &[(2, 2)], Heading::Up, Some((5, 5))), 0).unwrap();
    for i in 1..=7 {
        let step = env.step(&LEFT).unwrap();
        assert!(!step.terminated);
        assert_eq!(step.truncated, i == 7, "step {i}");
        assert_eq!(step.reward, 0.0);
    }
    assert_eq!(env.step(&LEFT), Err(Error::EpisodeOver));
    env.reset_to(&spec(6, 6, &[(0, 0)], Heading::Up, Some((5, 5))), 0).unwrap();
    let step = env.step(&STRAIGHT).unwrap();
    assert!(step.terminated && !step.truncated);
    assert_eq!(step.reward, -10.0);
    env.reset_to(&spec(6, 6, &[(0, 0)], Heading::Right, Some((0, 1))), 0).unwrap();
    assert_eq!(env.step(&STRAIGHT).unwrap().reward, 10.0);
}
