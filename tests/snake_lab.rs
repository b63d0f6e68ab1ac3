//! The Snake lab as the page drives it: race boards play the same seed side by side and roll
//! over to the next seed together, the board layout says what its docs say, the tabular agent's
//! Q-values are those of its board's state, tables round-trip through JSON and foreign files are
//! refused, the leaderboard plays in slices, and bad configs are refused with a message.

use snakelab::Error;
use snakelab::env::snake::EndlessConfig;
use snakelab::env::snake::{Features, LAYOUT_HEADER, MapConfig};
use snakelab::env::snake::{SnakeConfig, state_bits};
use snakelab::lab::snake_game::leaderboard::LeaderboardConfig;
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};
use snakelab::planner::snake::PlannerKind;

fn config(map: MapConfig, racers: &[&str]) -> SnakeGameLabConfig {
    let racers = racers
        .iter()
        .map(|name| serde_json::from_str(&format!("\"{name}\"")).expect("racer name"))
        .collect();
    SnakeGameLabConfig { map, racers, eval_every: 0, ..SnakeGameLabConfig::default() }
}

/// Splits the layout into boards: (header, cells).
fn boards(layout: &[u16]) -> Vec<(&[u16], &[u16])> {
    let mut out = Vec::new();
    let mut rest = layout;
    while !rest.is_empty() {
        let cells = rest[0] as usize * rest[1] as usize;
        let (board, tail) = rest.split_at(LAYOUT_HEADER + cells);
        out.push((&board[..LAYOUT_HEADER], &board[LAYOUT_HEADER..]));
        rest = tail;
    }
    out
}

#[test]
fn race_boards_start_on_the_same_seed_and_move_on_together() {
    let mut lab = SnakeGameLab::new(config(
        MapConfig::Board(SnakeConfig::square(8)),
        &["tabular-q", "hamiltonian", "flood-fill", "random"],
    ))
    .unwrap();
    assert_eq!(lab.racer_names(), ["tabular-q", "hamiltonian", "flood-fill", "random"]);
    let start = lab.boards_layout();
    let parts = boards(&start);
    assert_eq!(parts.len(), 4);
    for (header, cells) in &parts[1..] {
        assert_eq!(*header, parts[0].0, "same start header");
        assert_eq!(*cells, parts[0].1, "same snake and food on every board");
    }
    let first_seed = lab.race_seed();
    let mut rounds = 0;
    while rounds < 2 {
        rounds += lab.race_step(500).unwrap().rounds_finished;
    }
    assert_eq!(lab.rounds(), rounds);
    assert_eq!(lab.race_seed(), first_seed + rounds as u64);
    let standings = lab.race_standings();
    assert!(standings.iter().all(|s| s.games >= 2));
    let ham = standings.iter().find(|s| s.name == "hamiltonian").unwrap();
    assert_eq!(ham.won, ham.games, "the Hamiltonian planner fills every race board");
    lab.race_reset(Some(first_seed));
    assert_eq!(lab.boards_layout(), start, "the race replays a seed exactly");
}

#[test]
fn board_layout_matches_the_game() {
    let mut lab = SnakeGameLab::new(config(
        MapConfig::Board(SnakeConfig { rows: 6, cols: 9, ..SnakeConfig::default() }),
        &["a-star"],
    ))
    .unwrap();
    for _ in 0..40 {
        lab.race_step(1).unwrap();
        let layout = lab.boards_layout();
        let (header, cells) = boards(&layout)[0];
        assert_eq!((header[0], header[1]), (6, 9));
        let length = header[2] as usize;
        assert!(header[3] < 4, "heading code");
        assert!(header[4] <= 6, "end code");
        assert_eq!(cells.len(), 54);
        assert_eq!(cells.iter().filter(|&&v| v == 3).count(), 1, "one head");
        let mut body: Vec<u16> = cells.iter().copied().filter(|&v| v >= 3).collect();
        body.sort();
        assert_eq!(
            body,
            (3..3 + length as u16).collect::<Vec<_>>(),
            "body cells numbered from the head"
        );
        assert!(cells.iter().filter(|&&v| v == 1).count() <= 1);
        assert_eq!(cells.iter().filter(|&&v| v == 2).count(), 0, "no obstacles on a plain board");
        // Consecutive body numbers sit on neighbouring cells.
        let pos = |v: u16| cells.iter().position(|&x| x == v).map(|i| (i / 9, i % 9)).unwrap();
        for v in 3..2 + length as u16 {
            let (a, b) = (pos(v), pos(v + 1));
            assert_eq!(a.0.abs_diff(b.0) + a.1.abs_diff(b.1), 1);
        }
    }
}

#[test]
fn endless_race_shows_obstacles_and_the_window() {
    let mut lab = SnakeGameLab::new(config(
        MapConfig::Endless(EndlessConfig::default()),
        &["tabular-q", "flood-fill", "a-star"],
    ))
    .unwrap();
    lab.race_step(50).unwrap();
    for (header, cells) in boards(&lab.boards_layout()) {
        assert_eq!((header[0], header[1]), (11, 11));
        assert!(cells.contains(&2), "the window has rocks");
        if header[4] == 0 {
            assert_eq!(cells[5 * 11 + 5], 3, "a live snake's head is in the middle of its window");
            assert_eq!(
                cells.iter().filter(|&&v| v == 1).count(),
                1,
                "the charger or its projection"
            );
        }
    }
    let err =
        SnakeGameLab::new(config(MapConfig::Endless(EndlessConfig::default()), &["hamiltonian"]))
            .err();
    // The racer that asked for the planner: `hamiltonian` is `racers[0]`.
    assert!(
        matches!(&err, Some(Error::InvalidConfig { field, reason })
            if field == "racers[0]" && reason.contains("even side; 11x11")),
        "no Hamiltonian cycle on an 11x11 window: {err:?}"
    );
}

#[test]
fn q_values_are_those_of_the_tabular_boards_state() {
    let mut lab =
        SnakeGameLab::new(config(MapConfig::Board(SnakeConfig::square(8)), &["bfs", "tabular-q"]))
            .unwrap();
    lab.learner_mut(LearnerKind::TabularQ).unwrap().train_episodes(50).unwrap();
    lab.race_step(3).unwrap();
    let view = lab.q_view(LearnerKind::TabularQ).unwrap().expect("a tabular racer");
    let layout = lab.boards_layout();
    let (header, cells) = boards(&layout)[1];
    // Rebuild the game from the layout to recompute its state independently.
    let cols = header[1] as usize;
    let mut body: Vec<(u16, (usize, usize))> = cells
        .iter()
        .enumerate()
        .filter(|(_, v)| **v >= 3)
        .map(|(i, v)| (*v, (i / cols, i % cols)))
        .collect();
    body.sort();
    let food = cells.iter().position(|&v| v == 1).map(|i| (i / cols, i % cols));
    let heading = snakelab::grid::Heading::from_index(header[3] as usize);
    let spec = snakelab::env::snake::GameSpec {
        rows: header[0] as usize,
        cols,
        body: body.into_iter().map(|(_, c)| c).collect(),
        heading,
        food,
        obstacles: Vec::new(),
    };
    let game = snakelab::env::snake::Game::from_spec(&spec, 0).unwrap();
    assert_eq!(view.state, state_bits(&game));
    assert_eq!(view.values.as_slice(), lab.table().row(view.state));
    assert_eq!(view.greedy, lab.table().argmax(view.state));
    let mut no_learner =
        SnakeGameLab::new(config(MapConfig::Board(SnakeConfig::square(8)), &["bfs"])).unwrap();
    assert!(no_learner.q_view(LearnerKind::TabularQ).unwrap().is_none());
    let err = no_learner.learner(LearnerKind::Dqn).err().expect("no DQN unless it races");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "racers"), "{err}");
}

#[test]
fn tables_round_trip_and_foreign_files_are_refused() {
    let mut trained =
        SnakeGameLab::new(config(MapConfig::Board(SnakeConfig::square(8)), &["tabular-q"]))
            .unwrap();
    trained.learner_mut(LearnerKind::TabularQ).unwrap().train_episodes(100).unwrap();
    let json = trained.learner(LearnerKind::TabularQ).unwrap().export_json();
    assert!(json.contains("\"snake/state-bits\""));
    let mut fresh =
        SnakeGameLab::new(config(MapConfig::Board(SnakeConfig::square(8)), &["tabular-q"]))
            .unwrap();
    fresh.learner_mut(LearnerKind::TabularQ).unwrap().import_json(&json).unwrap();
    assert_eq!(fresh.table(), trained.table());
    let before = fresh.table().clone();
    let maze = snakelab::lab::maze::MazeLab::new(Default::default()).unwrap().export_json();
    for bad in [
        maze.as_str(),
        "{}",
        "not json",
        &json.replace("\"snake/state-bits\"", "\"snake/grid\""),
        &json.replace("2048", "2047"),
    ] {
        assert!(
            matches!(
                fresh.learner_mut(LearnerKind::TabularQ).unwrap().import_json(bad),
                Err(Error::PolicyFile(_))
            ),
            "should refuse {:.60}",
            bad
        );
        assert_eq!(fresh.table(), &before, "a refused file leaves the table alone");
    }
}

#[test]
fn dqn_networks_round_trip_and_mismatched_ones_are_refused() {
    let map = MapConfig::Board(SnakeConfig::square(8));
    let dqn_lab = |features: Features| {
        let mut c = config(map.clone(), &["dqn", "tabular-q"]);
        c.dqn_features = features;
        c.dqn.learning_starts = 50;
        SnakeGameLab::new(c).unwrap()
    };
    let mut trained = dqn_lab(Features::StateFeatures);
    trained.learner_mut(LearnerKind::Dqn).unwrap().train(300).unwrap();
    let json = trained.learner(LearnerKind::Dqn).unwrap().export_json();
    assert!(json.contains("\"snake/state-features\"") && json.contains("\"dqn-qnet\""));
    let mut fresh = dqn_lab(Features::StateFeatures);
    fresh.learner_mut(LearnerKind::Dqn).unwrap().import_json(&json).unwrap();
    for lab in [&mut fresh, &mut trained] {
        lab.race_reset(Some(3));
        lab.race_step(5).unwrap();
    }
    assert_eq!(
        fresh.boards_layout(),
        trained.boards_layout(),
        "the imported network races the same moves"
    );
    let (a, b) = (
        fresh.q_view(LearnerKind::Dqn).unwrap().unwrap(),
        trained.q_view(LearnerKind::Dqn).unwrap().unwrap(),
    );
    assert_eq!(a, b, "the imported network gives the same Q-values on the same board");
    let mut grid = dqn_lab(Features::Grid);
    assert!(
        matches!(
            grid.learner_mut(LearnerKind::Dqn).unwrap().import_json(&json),
            Err(Error::PolicyFile(_))
        ),
        "features differ"
    );
    assert!(
        matches!(
            fresh.learner_mut(LearnerKind::TabularQ).unwrap().import_json(&json),
            Err(Error::PolicyFile(_))
        ),
        "a network is not a table"
    );
    let table = fresh.learner(LearnerKind::TabularQ).unwrap().export_json();
    assert!(
        matches!(
            fresh.learner_mut(LearnerKind::Dqn).unwrap().import_json(&table),
            Err(Error::PolicyFile(_))
        ),
        "a table is not a network"
    );
    let grid_json = grid.learner(LearnerKind::Dqn).unwrap().export_json();
    let mut other_size = SnakeGameLab::new(SnakeGameLabConfig {
        dqn_features: Features::Grid,
        ..config(MapConfig::Board(SnakeConfig::square(6)), &["dqn"])
    })
    .unwrap();
    let err = other_size.learner_mut(LearnerKind::Dqn).unwrap().import_json(&grid_json);
    assert!(
        matches!(&err, Err(Error::PolicyFile(why)) if why.contains("shape")),
        "a grid net for another board size: {err:?}"
    );
}

#[test]
fn leaderboard_plays_in_slices_with_the_learners_training_noted() {
    let mut lab = SnakeGameLab::new(config(
        MapConfig::Board(SnakeConfig::square(8)),
        &["tabular-q", "hamiltonian", "bfs"],
    ))
    .unwrap();
    lab.learner_mut(LearnerKind::TabularQ).unwrap().train_episodes(30).unwrap();
    let err = lab.leaderboard_play(1).unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "leaderboard"), "{err}");
    lab.leaderboard_start(LeaderboardConfig { games: 12, ..LeaderboardConfig::default() }).unwrap();
    let mut slices = 0;
    while !lab.leaderboard_play(5).unwrap() {
        slices += 1;
    }
    assert_eq!(slices, 2);
    let board = lab.leaderboard().unwrap();
    let rows = board.standings();
    assert_eq!(rows[0].name, "hamiltonian");
    let q = rows.iter().find(|r| r.name == "tabular-q").unwrap();
    assert!(q.note.contains("30 training episodes"), "{}", q.note);
    assert!(rows.iter().all(|r| r.games == 12));
}

#[test]
fn bad_lab_configs_are_refused_with_a_message() {
    let board = MapConfig::Board(SnakeConfig::square(7));
    let odd = SnakeGameLab::new(SnakeGameLabConfig {
        map: board.clone(),
        ..SnakeGameLabConfig::default()
    });
    // The default racers: tabular-q, hamiltonian, ...
    assert!(
        matches!(&odd, Err(Error::InvalidConfig { field, reason })
            if field == "racers[1]" && reason.contains("even side; 7x7")),
        "default racers include the Hamiltonian planner: {:?}",
        odd.as_ref().err()
    );
    let none =
        SnakeGameLab::new(SnakeGameLabConfig { racers: vec![], ..SnakeGameLabConfig::default() });
    assert!(matches!(none, Err(Error::InvalidConfig { field, .. }) if field == "racers"));
    let no_eval = SnakeGameLab::new(SnakeGameLabConfig {
        eval_every: 10,
        eval_games: 0,
        ..SnakeGameLabConfig::default()
    });
    let err = no_eval.err().expect("evaluations of no games are refused");
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "eval_games"), "{err}");
    let err =
        serde_json::from_str::<SnakeGameLabConfig>(r#"{"racers": ["teleporter"]}"#).unwrap_err();
    assert!(err.to_string().contains("unknown agent 'teleporter'"), "{err}");
    let err = serde_json::from_str::<SnakeGameLabConfig>(r#"{"speed": 3}"#).unwrap_err();
    assert!(err.to_string().contains("unknown field `speed`"), "unknown fields are refused: {err}");
    let parsed: SnakeGameLabConfig =
        serde_json::from_str(r#"{"map": {"board": {"rows": 6}}, "racers": ["dfs", "tabular-q"]}"#)
            .unwrap();
    assert_eq!(
        parsed.racers,
        vec![AgentKind::Planner(PlannerKind::Dfs), AgentKind::Learner(LearnerKind::TabularQ)]
    );
    assert_eq!(parsed.map, MapConfig::Board(SnakeConfig { rows: 6, ..SnakeConfig::default() }));
}
