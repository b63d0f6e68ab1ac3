//! The never-ending map generates cells only as they come into the observation window, from its
//! seed, the same way every time; the charging point is the target (reaching it scores, grows
//! the snake and places the next one within the configured distance); obstacles and the body
//! kill; the window view agents see matches the world.

use snakelab::Error;
use snakelab::env::Env;
use snakelab::env::snake::{Death, STRAIGHT};
use snakelab::env::snake::{EndlessConfig, EndlessEnv};
use snakelab::lab::snake_game::rollout::play;
use snakelab::planner::snake::PlannerKind;
use snakelab::rng::Rng;

fn env(seed: u64) -> EndlessEnv {
    EndlessEnv::new(EndlessConfig::default(), seed).unwrap()
}

fn window_generated(env: &EndlessEnv) -> bool {
    let r = env.config().view_radius as i64;
    let (hr, hc) = env.head();
    (-r..=r).all(|dr| (-r..=r).all(|dc| env.cell((hr + dr, hc + dc)).is_some()))
}

#[test]
fn cells_appear_at_the_window_edge_as_the_snake_travels() {
    let mut e = env(4);
    e.reset(Some(4));
    let r = e.config().view_radius as i64;
    let side = e.config().side();
    let mut seen = std::collections::BTreeSet::new();
    let mut look = |e: &EndlessEnv| {
        let (hr, hc) = e.head();
        for dr in -r..=r {
            for dc in -r..=r {
                seen.insert((hr + dr, hc + dc));
            }
        }
        seen.len()
    };
    assert_eq!(look(&e), e.generated(), "after reset exactly the window exists");
    assert_eq!(e.generated(), side * side);
    let (hr, hc) = e.head();
    assert_eq!(e.cell((hr - r - 1, hc)), None, "nothing beyond the window yet");
    let mut rng = Rng::seed(1);
    let mut moves = 0;
    for _ in 0..200 {
        let safe: Vec<usize> = (0..3).filter(|&a| !e.view().is_fatal(a)).collect();
        if safe.is_empty() {
            break;
        }
        let before = e.generated();
        let step = e.step(&safe[rng.below(safe.len())]).unwrap();
        moves += 1;
        assert!(window_generated(&e), "the whole window is always known");
        assert!(e.generated() - before <= side, "at most one new edge per move");
        assert_eq!(
            look(&e),
            e.generated(),
            "generated cells are exactly the cells that have been in view"
        );
        if step.terminated || step.truncated {
            break;
        }
    }
    assert!(moves > 10);
}

#[test]
fn same_seed_same_map_and_game() {
    let run = |seed: u64| {
        let mut e = env(0);
        e.reset(Some(seed));
        let mut planner =
            PlannerKind::AStar.build(&snakelab::env::snake::SnakeConfig::square(11), 0).unwrap();
        let mut trace = Vec::new();
        for _ in 0..300 {
            let a = planner.act(&e.view()).unwrap();
            let s = e.step(&a).unwrap();
            trace.push((e.head(), e.charger(), e.generated(), s.reward.to_bits()));
            if s.terminated || s.truncated {
                break;
            }
        }
        trace
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}

#[test]
fn reaching_the_charger_scores_grows_and_places_the_next_within_range() {
    let config = EndlessConfig::default();
    let mut charged = 0;
    for seed in 0..10 {
        let mut e = EndlessEnv::new(config.clone(), seed).unwrap();
        e.reset(Some(seed));
        let mut planner = PlannerKind::AStar
            .build(&snakelab::env::snake::SnakeConfig::square(config.side()), 0)
            .unwrap();
        for _ in 0..400 {
            let (len, charges) = (e.body().len(), e.charges());
            let a = planner.act(&e.view()).unwrap();
            let s = e.step(&a).unwrap();
            if e.charges() > charges {
                charged += 1;
                assert_eq!(s.reward, config.rewards.food);
                assert_eq!(e.body().len(), len + 1);
                assert_eq!(e.steps_since_charge(), 0);
                let (hr, hc) = e.head();
                let (cr, cc) = e.charger();
                let d = (hr - cr).unsigned_abs() + (hc - cc).unsigned_abs();
                assert!(
                    (config.charger_min_distance as u64..=config.charger_max_distance as u64)
                        .contains(&d),
                    "distance {d}"
                );
                assert_ne!(e.cell(e.charger()), Some(true), "no obstacle under a charger");
            }
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    assert!(charged >= 20, "A* should charge often ({charged})");
}

#[test]
fn obstacles_kill_and_long_hunger_truncates() {
    let mut died_on_obstacle = false;
    for seed in 0..30 {
        let mut e = env(seed);
        e.reset(Some(seed));
        for _ in 0..200 {
            let s = e.step(&STRAIGHT).unwrap();
            if s.terminated {
                assert_eq!(s.reward, -10.0);
                if e.death() == Some(Death::Obstacle) {
                    died_on_obstacle = true;
                }
                assert_eq!(e.step(&STRAIGHT).unwrap_err(), Error::EpisodeOver);
                break;
            }
        }
        if died_on_obstacle {
            break;
        }
    }
    assert!(died_on_obstacle, "running straight on a 12% map hits a rock");
    // No rocks, no reachable charger within the limit: circling truncates.
    let config = EndlessConfig {
        obstacle_density: 0.0,
        max_steps_per_charge: 9,
        ..EndlessConfig::default()
    };
    let mut e = EndlessEnv::new(config, 0).unwrap();
    e.reset(Some(0));
    let mut last = None;
    for _ in 0..9 {
        last = Some(e.step(&snakelab::env::snake::LEFT).unwrap());
    }
    let last = last.unwrap();
    assert!(last.truncated && !last.terminated);
}

#[test]
fn the_view_is_the_window_around_the_head() {
    let mut e = env(8);
    e.reset(Some(8));
    for _ in 0..30 {
        let view = e.view();
        let r = e.config().view_radius;
        assert_eq!((view.rows(), view.cols()), (2 * r + 1, 2 * r + 1));
        assert_eq!(view.head(), (r, r));
        assert_eq!(view.heading(), e.heading());
        let (hr, hc) = e.head();
        for vr in 0..view.rows() {
            for vc in 0..view.cols() {
                let world = (hr + vr as i64 - r as i64, hc + vc as i64 - r as i64);
                if e.cell(world) == Some(true) {
                    assert!(view.is_obstacle((vr, vc)));
                }
            }
        }
        let food = view.food().expect("a target in view");
        let (cr, cc) = e.charger();
        let clamp = |v: i64| v.clamp(0, 2 * r as i64) as usize;
        let aim = (clamp(cr - hr + r as i64), clamp(cc - hc + r as i64));
        if !view.is_blocked(aim) || food == aim {
            assert_eq!(food, aim, "the charger, or where the window's edge is nearest to it");
        }
        let safe = (0..3).find(|&a| !view.is_fatal(a));
        match safe {
            Some(a) => {
                let s = e.step(&a).unwrap();
                if s.terminated || s.truncated {
                    break;
                }
            }
            None => break,
        }
    }
}

#[test]
fn bad_endless_configs_are_refused() {
    for (config, expected) in [
        (EndlessConfig { view_radius: 0, ..EndlessConfig::default() }, "view_radius"),
        (EndlessConfig { obstacle_density: 0.9, ..EndlessConfig::default() }, "obstacle_density"),
        (
            EndlessConfig { obstacle_density: f64::NAN, ..EndlessConfig::default() },
            "obstacle_density",
        ),
        (
            EndlessConfig {
                charger_min_distance: 9,
                charger_max_distance: 3,
                ..EndlessConfig::default()
            },
            "charger_min_distance/charger_max_distance",
        ),
        (EndlessConfig { initial_length: 20, ..EndlessConfig::default() }, "initial_length"),
        (
            EndlessConfig { max_steps_per_charge: 0, ..EndlessConfig::default() },
            "max_steps_per_charge",
        ),
    ] {
        match EndlessEnv::new(config.clone(), 0) {
            Err(Error::InvalidConfig { field, .. }) => assert_eq!(field, expected, "{config:?}"),
            other => panic!("{config:?} should be refused for `{expected}`, got {:?}", other.err()),
        }
    }
}

#[test]
fn the_total_step_limit_ends_even_a_good_game() {
    use snakelab::env::snake::{End, MapConfig, MapEnv};
    let config = EndlessConfig { obstacle_density: 0.0, max_steps: 40, ..EndlessConfig::default() };
    let mut map_env = MapEnv::new(&MapConfig::Endless(config.clone()), 0).unwrap();
    let mut planner = PlannerKind::AStar
        .build(&snakelab::env::snake::SnakeConfig::square(config.side()), 0)
        .unwrap();
    for seed in 0..5 {
        let result = play(&mut map_env, planner.as_mut(), seed).unwrap();
        assert_eq!(
            (result.steps, result.end),
            (40, End::TimeUp),
            "seed {seed}: an open map and A* last until the limit"
        );
        assert!(result.length > 2, "and charge on the way");
    }
}
