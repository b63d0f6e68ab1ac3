//! The Snake game as the page's worker runs it (`PageTask::SnakeGame`): one page step trains
//! every learner one step, as the lab's own learners train; a due save stops each learner at
//! its episode's end; frames send each learner's episodes once, and a restored lab's saved
//! episodes are never announced again; the leaderboard plays in pieces (a `sliced` command);
//! the names the page shows come from Rust.

use serde_json::{Value, json};
use snakelab::lab::page::{Arg, Args, FrameValue, Pace, PageLab, PageTask};
use snakelab::lab::snake_game::{LearnerKind, SnakeGameLab, SnakeGameLabConfig};

/// A small race of both learners and a planner; DQN small enough to train in a test.
fn config() -> Value {
    json!({"seed": 3, "map": {"board": {"rows": 6, "cols": 6}},
        "racers": ["tabular-q", "dqn", "hamiltonian"],
        "dqn": {"hidden": [8], "batch_size": 8, "learning_starts": 16}})
}

fn own_lab() -> SnakeGameLab {
    let config = snakelab::lab::page::over_defaults(PageTask::SnakeGame.default_config(), config());
    SnakeGameLab::new(serde_json::from_value::<SnakeGameLabConfig>(config).unwrap()).unwrap()
}

fn learner<'a>(
    frame: &'a snakelab::lab::page::Frame,
    name: &str,
) -> &'a snakelab::lab::page::Frame {
    match frame.get("learners") {
        Some(FrameValue::Record(learners)) => match learners.get(name) {
            Some(FrameValue::Record(learner)) => learner,
            other => panic!("learners.{name} is not a record: {other:?}"),
        },
        other => panic!("learners is not a record: {other:?}"),
    }
}

fn f64s<'a>(frame: &'a snakelab::lab::page::Frame, name: &str) -> &'a [f64] {
    match frame.get(name) {
        Some(FrameValue::F64(v)) => v,
        other => panic!("{name} is not a Float64Array: {other:?}"),
    }
}

fn events(frame: &snakelab::lab::page::Frame) -> Vec<Value> {
    match frame.get("events") {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("events is not JSON: {other:?}"),
    }
}

fn build() -> Box<dyn PageLab> {
    PageTask::SnakeGame.build(config()).unwrap()
}

#[test]
fn a_page_step_trains_every_racing_learner_one_step() {
    let mut page = build();
    let mut own = own_lab();
    let clock = page.clock();
    assert_eq!((clock.step_seconds, clock.learner_steps, clock.chunk), (None, 1.0, 16));
    for steps in [1, 16, 700] {
        assert_eq!(page.advance(steps, Pace::Train).unwrap(), steps);
        for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
            own.learner_mut(kind).unwrap().train(steps).unwrap();
        }
    }
    // Saved where the page saves: each learner at the end of its running episode.
    page.advance_to_save(10_000, Pace::Train).unwrap();
    for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
        own.train_to_episode_end(kind, 10_000).unwrap();
    }
    assert!(page.snapshot().unwrap() == own.snapshot().unwrap(), "the same lab, byte for byte");
    let tabular_only = PageTask::SnakeGame.build(json!({"racers": ["tabular-q", "bfs"]})).unwrap();
    assert_eq!(
        tabular_only.clock().chunk,
        512,
        "without DQN the worker looks at the clock less often"
    );
}

#[test]
fn a_due_save_stops_every_learner_at_its_episode_end() {
    let mut page = build();
    page.advance(37, Pace::Train).unwrap();
    assert!(!page.can_snapshot(), "mid-episode after 37 steps on this seed");
    let done = page.advance_to_save(10_000, Pace::Train).unwrap();
    assert!(done > 0 && done < 10_000, "{done} steps to the episodes' ends");
    assert!(page.can_snapshot());
}

#[test]
fn frames_send_each_episode_once_and_a_restore_announces_only_new_ones() {
    let mut page = build();
    page.advance(2_000, Pace::Train).unwrap();
    let frame = page.frame();
    let width = 6; // episode, length, steps, reward, epsilon, end
    let dqn = f64s(learner(&frame, "dqn"), "history");
    let tabular = f64s(learner(&frame, "tabular-q"), "history");
    assert!(dqn.len() / width > 3 && tabular.len() / width > 3);
    let episodes = events(&frame);
    let of = |name: &str| episodes.iter().filter(|e| e["detail"]["learner"] == name).count();
    assert_eq!((of("dqn"), of("tabular-q")), (dqn.len() / width, tabular.len() / width));
    assert_eq!(episodes[0]["type"], "episode");
    let again = page.frame();
    assert!(f64s(learner(&again, "dqn"), "history").is_empty(), "each episode is sent once");
    assert!(events(&again).is_empty());

    page.advance_to_save(10_000, Pace::Train).unwrap();
    let saved = page.snapshot().unwrap();
    let mut restored = PageTask::SnakeGame.restore(&saved, &json!({})).unwrap();
    let first = restored.frame();
    assert!(!f64s(learner(&first, "dqn"), "history").is_empty(), "the charts get the history back");
    assert!(events(&first).is_empty(), "saved episodes are not news");
    let saved_episodes = f64s(learner(&first, "tabular-q"), "history").len() / width;
    restored.advance(500, Pace::Train).unwrap();
    let news = events(&restored.frame());
    assert!(!news.is_empty());
    let tabular_news = news.iter().filter(|e| e["detail"]["learner"] == "tabular-q");
    assert!(
        tabular_news
            .into_iter()
            .all(|e| e["detail"]["episode"].as_u64().unwrap() > saved_episodes as u64)
    );
}

#[test]
fn the_leaderboard_is_the_one_budgeted_command_and_plays_to_its_end() {
    let mut page = build();
    let sliced: Vec<_> = page.commands().iter().filter(|c| c.sliced).map(|c| c.name).collect();
    assert_eq!(sliced, ["leaderboardPlay"]);
    let start = Args(vec![(
        "config",
        Arg::Object(json!({"games": 3, "map": {"board": {"rows": 6, "cols": 6}}})),
    )]);
    let view: Value =
        serde_json::from_str(&page.command("leaderboardStart", &start).unwrap()).unwrap();
    assert_eq!((view["done"].as_bool(), view["games_played"].as_u64()), (Some(false), Some(0)));
    let one = Args(vec![("games", Arg::Count(1))]);
    let mut calls = 0;
    let view = loop {
        calls += 1;
        let view: Value =
            serde_json::from_str(&page.command("leaderboardPlay", &one).unwrap()).unwrap();
        if view["done"] == true {
            break view;
        }
    };
    assert_eq!(calls, 3, "one game per entrant per call");
    assert_eq!(view["games_played"], 3);
    assert_eq!(view["standings"].as_array().unwrap().len(), 3);
    assert!(view["markdown"].as_str().unwrap().contains("hamiltonian"));
}

#[test]
fn a_learner_argument_defaults_to_the_table_and_an_unknown_one_is_named() {
    let mut page = build();
    let none = Args(vec![("learner", Arg::OptionalText(None))]);
    let table: Value = serde_json::from_str(&page.command("exportJson", &none).unwrap()).unwrap();
    assert!(table.as_str().unwrap().contains("q-table"), "the tabular learner's file");
    let dqn = Args(vec![("learner", Arg::OptionalText(Some("dqn".into())))]);
    assert!(
        page.command_value("exportOnnx", &dqn)
            .is_ok_and(|v| matches!(v, FrameValue::U8(b) if b.len() > 100))
    );
    let sarsa = Args(vec![("learner", Arg::OptionalText(Some("sarsa".into())))]);
    let error = page.command("exportJson", &sarsa).unwrap_err().to_string();
    assert!(error.contains("sarsa"), "{error}");
    let error = page.command("reticulate", &Args::default()).unwrap_err().to_string();
    assert!(error.contains("unknown snake-game command 'reticulate'"), "{error}");
}

#[test]
fn the_page_names_and_history_files_come_from_the_lab() {
    let mut page = build();
    let info: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    assert_eq!(info["racers"], json!(["tabular-q", "dqn", "hamiltonian"]));
    assert_eq!(info["learners"], json!(["tabular-q", "dqn"]));
    assert_eq!(
        info["defaults"]["racers"],
        json!(["tabular-q", "hamiltonian", "flood-fill", "a-star"])
    );
    let agents: Vec<&str> =
        info["agents"].as_array().unwrap().iter().map(|a| a["name"].as_str().unwrap()).collect();
    assert_eq!(agents.len(), 9);
    assert_eq!(
        info["agents"][0],
        json!({"name": "tabular-q", "label": "tabular Q-learning", "learns": true})
    );
    assert_eq!(info["learnerTitles"]["tabular-q"], "Tabular Q (11-bit state)");
    assert_eq!(info["ends"][2], "dead: wall");
    assert_eq!(info["dqnFeatures"][0]["name"], "state-features");
    page.advance(300, Pace::Train).unwrap();
    let files = page.history_files();
    let names: Vec<&str> = files.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(
        names,
        [
            "snake-tabular-q-episodes.csv",
            "snake-tabular-q-evaluations.csv",
            "snake-dqn-episodes.csv",
            "snake-dqn-evaluations.csv"
        ]
    );
    // The CSV's columns follow the layout: the first record's keys in its order.
    let text = &files[0].records;
    let at: Vec<usize> = ["episode", "length", "steps", "reward", "epsilon", "end"]
        .iter()
        .map(|field| text.find(&format!("\"{field}\":")).unwrap())
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{text:.120}");
    let episodes: Value = serde_json::from_str(text).unwrap();
    assert_eq!(episodes[0]["episode"].as_f64(), Some(1.0));
}

#[test]
fn a_game_played_by_hand_enters_the_leaderboard_by_its_moves_and_bad_moves_are_named() {
    let mut page = build();
    let moves = |text: &str| Args(vec![("moves", Arg::Text(text.into()))]);
    let field = |page: &mut Box<dyn PageLab>, text: &str| match page
        .command("leaderboardPlayer", &moves(text))
    {
        Err(snakelab::Error::InvalidConfig { field, .. }) => field,
        other => panic!("{text:?}: {other:?}"),
    };
    assert_eq!(field(&mut page, "000"), "leaderboard", "no table to enter yet");
    let start = Args(vec![(
        "config",
        Arg::Object(json!({"games": 2, "map": {"board": {"rows": 6, "cols": 6}}})),
    )]);
    page.command("leaderboardStart", &start).unwrap();
    assert_eq!(field(&mut page, "01x"), "moves", "only the digits 0, 1 and 2");
    assert_eq!(field(&mut page, "0"), "moves", "one move does not end a game on 6×6");
    // Straight on from the start runs into a wall: the game of that many moves, and no more.
    let mut straight = String::new();
    let view: Value = loop {
        straight.push('0');
        if let Ok(view) = page.command("leaderboardPlayer", &moves(&straight)) {
            break serde_json::from_str(&view).unwrap();
        }
    };
    assert_eq!(field(&mut page, &format!("{straight}0")), "moves", "a move past the end");
    let you = view["standings"].as_array().unwrap().iter().find(|r| r["name"] == "you").unwrap();
    assert_eq!(you["games"], 1);
    assert_eq!(you["steps"]["mean"], straight.len() as f64);
    assert_eq!(you["died_wall"], 1);
}
