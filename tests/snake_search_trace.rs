//! What the Snake planners report of each decision's search (`SnakePolicy::trace`, the Snake
//! game frames' `searches`): tracing changes no decision; the trace names the action taken and
//! the path it steps onto; a search's path is a walk through cells it expanded, ending at the
//! food; BFS and A* find paths of one length and A* expands fewer cells; the flood-fill check's
//! verdict decides whether the food path is taken; the Hamiltonian cycle covers the board.

use std::collections::BTreeSet;

use serde_json::Value;
use snakelab::env::snake::{Game, SnakeConfig};
use snakelab::grid::Cell;
use snakelab::lab::page::{FrameValue, PageTask};
use snakelab::planner::snake::PlannerKind;
use snakelab::planner::snake::trace::SearchTrace;

fn adjacent(a: Cell, b: Cell) -> bool {
    a.0.abs_diff(b.0) + a.1.abs_diff(b.1) == 1
}

/// Checks one decision's trace against the game it was made in.
fn check_trace(kind: PlannerKind, game: &Game, action: usize, t: &SearchTrace) {
    let name = kind.name();
    assert_eq!(t.action, action, "{name}: the trace names the action taken");
    if matches!(t.rule, "path" | "shortcut" | "tail" | "cycle") {
        assert_eq!(game.cell_after(action), t.path.first().copied(), "{name}: steps onto its path");
        assert!(
            t.path.windows(2).all(|w| adjacent(w[0], w[1])),
            "{name}: the path is a walk: {:?}",
            t.path
        );
    } else {
        assert_eq!(t.rule, "roomiest", "{name}: a known rule");
    }
    if matches!(t.rule, "path" | "shortcut") {
        assert_eq!(t.path.last().copied(), t.goal, "{name}: a food path ends at the food");
    }
    let expanded: BTreeSet<Cell> = t.expansion.expanded.iter().copied().collect();
    let frontier: BTreeSet<Cell> = t.expansion.frontier.iter().copied().collect();
    assert_eq!(expanded.len(), t.expansion.expanded.len(), "{name}: each cell expanded once");
    assert_eq!(frontier.len(), t.expansion.frontier.len(), "{name}: frontier cells once");
    assert!(expanded.is_disjoint(&frontier), "{name}: expanded or waiting, not both");
    if t.fresh {
        assert!(!t.search.is_empty() && t.goal == game.food(), "{name}: a search for the food");
        assert_eq!(t.expansion.expanded.first(), Some(&game.head()), "{name}: head expanded first");
        if matches!(t.rule, "path" | "shortcut") {
            // The path a search returns runs through cells it expanded, to the food.
            for cell in &t.path[..t.path.len() - 1] {
                assert!(expanded.contains(cell), "{name}: path cell {cell:?} was expanded");
            }
        }
    } else if t.rule == "path" {
        assert!(!expanded.is_empty(), "{name}: a kept plan keeps its search");
    }
    for cell in expanded.iter().chain(&frontier) {
        assert!(!game.is_obstacle(*cell), "{name}: searched a wall {cell:?}");
    }
}

#[test]
fn every_traced_decision_reports_its_search_and_tracing_changes_no_decision() {
    let config = SnakeConfig { rows: 8, cols: 8, ..SnakeConfig::default() };
    let kinds = [
        PlannerKind::Bfs,
        PlannerKind::AStar,
        PlannerKind::Dfs,
        PlannerKind::FloodFill,
        PlannerKind::Hamiltonian,
        PlannerKind::WallFollower,
    ];
    let (mut checks, mut unsafe_seen, mut shortcuts) = (0usize, 0usize, 0usize);
    for kind in kinds {
        for seed in 0..6 {
            let mut traced = kind.build(&config, 1).unwrap();
            let mut plain = kind.build(&config, 1).unwrap();
            traced.set_tracing(true);
            let mut game = Game::new(8, 8, 2, seed).unwrap();
            traced.reset(&game);
            plain.reset(&game);
            assert!(traced.trace().is_none(), "no decision yet");
            while !game.is_over() && game.steps() < 2_000 {
                let action = traced.act(&game).unwrap();
                assert_eq!(
                    action,
                    plain.act(&game).unwrap(),
                    "{}: tracing changed a move",
                    kind.name()
                );
                assert!(plain.trace().is_none(), "an untraced planner records nothing");
                match (kind, traced.trace()) {
                    (PlannerKind::WallFollower, None) => {}
                    (PlannerKind::WallFollower, Some(_)) => {
                        panic!("the wall follower has no search")
                    }
                    (_, None) => panic!("{}: no trace", kind.name()),
                    (_, Some(t)) => {
                        check_trace(kind, &game, action, t);
                        if kind == PlannerKind::FloodFill && game.food().is_some() {
                            if let Some(c) = &t.check {
                                assert_eq!(c.safe, t.rule == "path", "the verdict decides: {t:?}");
                                assert!(!c.safe || c.survived);
                                assert!(c.free < game.capacity(), "free cells after eating");
                                unsafe_seen += !c.safe as usize;
                                assert!(
                                    !c.survived
                                        || c.safe
                                        || !c.reached.is_empty()
                                        || game.len() == 1
                                );
                            } else {
                                assert_ne!(t.rule, "path", "no food path without a check");
                            }
                        }
                        if kind == PlannerKind::Hamiltonian {
                            let cells: BTreeSet<Cell> = t.cycle.iter().copied().collect();
                            assert_eq!((t.cycle.len(), cells.len()), (64, 64), "every cell once");
                            let n = t.cycle.len();
                            assert!((0..n).all(|k| adjacent(t.cycle[k], t.cycle[(k + 1) % n])));
                            if t.rule == "cycle" {
                                let k = t.cycle.iter().position(|&c| c == game.head()).unwrap();
                                assert_eq!(t.path, [t.cycle[(k + 1) % n]], "the next cycle cell");
                            }
                            shortcuts += (t.rule == "shortcut") as usize;
                        }
                        checks += 1;
                    }
                }
                game.step(action).unwrap();
            }
        }
    }
    assert!(
        checks > 5_000 && unsafe_seen > 0 && shortcuts > 10,
        "{checks} {unsafe_seen} {shortcuts}"
    );
}

#[test]
fn bfs_and_a_star_find_paths_of_one_length_and_a_star_expands_fewer_cells() {
    let config = SnakeConfig { rows: 10, cols: 10, ..SnakeConfig::default() };
    let (mut bfs_cells, mut astar_cells, mut compared) = (0, 0, 0);
    for seed in 0..20 {
        let mut bfs = PlannerKind::Bfs.build(&config, 0).unwrap();
        let mut astar = PlannerKind::AStar.build(&config, 0).unwrap();
        bfs.set_tracing(true);
        astar.set_tracing(true);
        let mut game = Game::new(10, 10, 3, seed).unwrap();
        bfs.reset(&game);
        astar.reset(&game);
        // Both plan from the same states (the game follows BFS's moves).
        while !game.is_over() && game.steps() < 300 {
            let action = bfs.act(&game).unwrap();
            astar.reset(&game);
            astar.act(&game).unwrap();
            let (b, a) = (bfs.trace().unwrap(), astar.trace().unwrap());
            if b.fresh && b.rule == "path" {
                assert!(a.fresh, "a reset A* searches");
                assert_eq!(a.path.len(), b.path.len(), "both shortest, seed {seed}");
                bfs_cells += b.expansion.expanded.len();
                astar_cells += a.expansion.expanded.len();
                compared += 1;
            }
            game.step(action).unwrap();
        }
    }
    assert!(compared > 100, "{compared} searches compared");
    assert!(astar_cells * 2 < bfs_cells, "A* expanded {astar_cells}, BFS {bfs_cells}");
}

fn json(value: Option<&FrameValue>) -> Value {
    match value {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("not JSON: {other:?}"),
    }
}

#[test]
fn the_snake_games_frames_carry_each_race_boards_search() {
    let config = serde_json::json!({
        "seed": 2, "map": {"board": {"rows": 8, "cols": 8}},
        "racers": ["tabular-q", "a-star", "flood-fill", "hamiltonian", "random"],
    });
    let mut page = PageTask::SnakeGame.build(config).unwrap();
    let searches = json(page.frame().get("searches"));
    assert_eq!(searches, serde_json::json!([null, null, null, null, null]), "no move yet");
    let ticks = snakelab::lab::page::Args(vec![("ticks", snakelab::lab::page::Arg::Count(1))]);
    let mut drawn = 0;
    for _ in 0..40 {
        page.command("raceStep", &ticks).unwrap();
        let s = json(page.frame().get("searches"));
        let s = s.as_array().unwrap();
        assert_eq!(s.len(), 5);
        assert!(s[0].is_null() && s[4].is_null(), "a learner and random search nothing");
        for (i, t) in s.iter().enumerate().skip(1).take(3) {
            let cells = |name: &str| {
                t[name].as_array().unwrap_or_else(|| panic!("{i}: {name} in {t}")).len()
            };
            if t.is_null() {
                continue; // a board whose round ended and restarted
            }
            assert!(cells("path") > 0 || t["rule"] == "roomiest", "{t}");
            assert!(t["expanded"].as_array().unwrap().iter().all(|c| c.as_u64().unwrap() < 64));
            drawn += cells("expanded");
        }
        assert_eq!(s[3]["cycle"].as_array().map(Vec::len).unwrap_or(64), 64, "the cycle");
    }
    assert!(drawn > 100, "cells searched in the frames: {drawn}");
}
