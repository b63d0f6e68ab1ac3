//! The page's side of the labs (`snakelab::lab::page`): a lab run by the page's worker through
//! `PageLab` advances exactly as its own methods do, hands out frames whose history and events
//! follow a cursor (each episode sent once, a restored lab's saved episodes never announced
//! again), runs named commands with metadata the worker's autosave reads, and says when it can be
//! saved.

use serde_json::{Value, json};
use snakelab::agent::Mode;
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::lab::page::{
    Arg, Args, FrameValue, MAZE_HISTORY_FIELDS, Pace, PageTask, STEP_SECONDS, over_defaults,
};

/// Position states and ε from 1: runs that reach the goal within a few thousand steps.
fn maze_config() -> Value {
    json!({"seed": 5, "max_steps": 200, "env": {"encoding": "position"},
        "learning": {"learning_rate": 0.2, "epsilon": {"start": 1.0, "decay": 0.9, "min": 0.0}}})
}

fn f64s<'a>(value: Option<&'a FrameValue>, name: &str) -> &'a [f64] {
    match value {
        Some(FrameValue::F64(v)) => v,
        other => panic!("{name} is not a Float64Array: {other:?}"),
    }
}

fn parsed(value: Option<&FrameValue>, name: &str) -> Value {
    match value {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("{name} is not JSON: {other:?}"),
    }
}

fn cell(row: usize, col: usize) -> Args {
    Args(vec![("row", Arg::Count(row)), ("col", Arg::Count(col))])
}

#[test]
fn the_maze_advances_for_the_page_as_through_its_own_advance() {
    let mut page = PageTask::Maze.build(maze_config()).unwrap();
    let config = serde_json::from_value::<MazeLabConfig>(over_defaults(
        PageTask::Maze.default_config(),
        maze_config(),
    ))
    .unwrap();
    let mut own = MazeLab::new(config).unwrap();
    let clock = page.clock();
    assert_eq!((clock.step_seconds, clock.learner_steps, clock.chunk), (None, 1.0, 256));
    for steps in [1, 256, 5_000] {
        assert_eq!(page.advance(steps, Pace::Train).unwrap(), steps);
        own.advance(steps, Mode::Train).unwrap();
    }
    assert!(page.snapshot().unwrap() == own.snapshot(), "the same lab, byte for byte");
}

#[test]
fn a_maze_frame_sends_each_episode_once_with_its_events() {
    let mut page = PageTask::Maze.build(maze_config()).unwrap();
    page.advance(20_000, Pace::Train).unwrap();
    let frame = page.frame();
    let info: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    let [states, actions] =
        [info["shape"][0].as_u64().unwrap(), info["shape"][1].as_u64().unwrap()];
    assert!(matches!(frame.get("pose"), Some(FrameValue::F32(p)) if p.len() == 8));
    assert!(matches!(frame.get("trail"), Some(FrameValue::U16(t)) if !t.is_empty()));
    assert_eq!(f64s(frame.get("qTable"), "qTable").len() as u64, states * actions);
    let history = f64s(frame.get("history"), "history");
    let width = MAZE_HISTORY_FIELDS.len();
    let episodes = history.len() / width;
    assert!(episodes > 10, "{episodes} episodes");
    let events = parsed(frame.get("events"), "events");
    let events = events.as_array().unwrap();
    let goals = history.chunks(width).filter(|r| r[3] == 1.0).count();
    assert!(goals > 0, "some episodes reach the goal");
    assert_eq!(events.len(), episodes + goals, "an episode event each, a goal event per goal");
    let first = &events[0];
    assert_eq!(first["type"], "episode");
    assert_eq!(first["detail"]["episode"], 1);
    assert_eq!(first["detail"]["steps"].as_f64(), Some(history[1]));
    assert_eq!(first["detail"]["reachedGoal"], history[3] == 1.0);

    // Nothing new: no episodes, no events; the next ones follow on.
    let again = page.frame();
    assert!(f64s(again.get("history"), "history").is_empty());
    assert_eq!(parsed(again.get("events"), "events"), json!([]));
    page.advance(2_000, Pace::Train).unwrap();
    let next = page.frame();
    let history = f64s(next.get("history"), "history");
    assert_eq!(history[0] as usize, episodes + 1, "numbered on from the last frame's");
}

#[test]
fn a_restored_maze_announces_only_episodes_after_the_restore() {
    let mut page = PageTask::Maze.build(maze_config()).unwrap();
    page.advance(3_000, Pace::Train).unwrap();
    let saved = page.frame();
    let saved_episodes = f64s(saved.get("history"), "history").len() / MAZE_HISTORY_FIELDS.len();
    let mut restored = PageTask::Maze.restore(&page.snapshot().unwrap(), &json!({})).unwrap();
    let frame = restored.frame();
    // The charts get the saved episodes back; the events do not announce them again.
    let history = f64s(frame.get("history"), "history");
    assert_eq!(history, f64s(saved.get("history"), "history"));
    assert_eq!(parsed(frame.get("events"), "events"), json!([]));
    restored.advance(3_000, Pace::Train).unwrap();
    let events = parsed(restored.frame().get("events"), "events");
    let numbers: Vec<u64> = events
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["detail"]["episode"].as_u64().unwrap())
        .collect();
    assert!(!numbers.is_empty());
    assert!(numbers.iter().all(|&n| n > saved_episodes as u64), "{numbers:?}");
}

#[test]
fn maze_commands_say_whether_they_change_saved_state() {
    let mut page = PageTask::Maze.build(Value::Null).unwrap();
    let spec = |name: &str| page.commands().iter().find(|c| c.name == name).copied().unwrap();
    assert!(spec("toggleWall").saves && spec("importJson").saves);
    assert!(!spec("exportJson").saves && !spec("deployPhysics").saves);
    let before: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    let grid = before["maze"]["grid"].as_array().unwrap().clone();
    // An open cell that is neither start nor goal, whose closing keeps the goal reachable.
    let toggled = (0..grid.len())
        .flat_map(|r| (0..grid[0].as_array().unwrap().len()).map(move |c| (r, c)))
        .find(|&(r, c)| grid[r][c] == 0 && page.command("toggleWall", &cell(r, c)).is_ok())
        .expect("a wall can be added");
    let after: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    assert_eq!(after["maze"]["grid"][toggled.0][toggled.1], 1);
    assert_eq!(after["config"]["maze"]["custom"]["grid"][toggled.0][toggled.1], 1);

    let exported: Value =
        serde_json::from_str(&page.command("exportJson", &Args::default()).unwrap()).unwrap();
    let text = exported.as_str().expect("exportJson answers the file's text").to_string();
    let import = Args(vec![("json", Arg::Text(text))]);
    assert_eq!(page.command("importJson", &import).unwrap(), "null");
    let error = page.command("reticulate", &Args::default()).unwrap_err().to_string();
    assert!(error.contains("unknown maze command 'reticulate'"), "{error}");
    let error = page.command("toggleWall", &Args::default()).unwrap_err().to_string();
    assert!(error.contains("row"), "{error}");
}

#[test]
fn the_maze_is_not_saved_while_it_watches_the_greedy_policy() {
    let mut page = PageTask::Maze.build(Value::Null).unwrap();
    assert!(page.can_snapshot());
    page.advance(10, Pace::Greedy).unwrap();
    assert!(!page.can_snapshot());
    page.advance(10, Pace::Train).unwrap();
    assert!(page.can_snapshot());
}

#[test]
fn a_config_is_laid_over_the_defaults_as_the_page_lays_its_form() {
    let defaults = json!({"a": {"x": 1, "y": 2}, "map": {"board": {"w": 3}}, "n": 4});
    let given = json!({"a": {"x": 9}, "map": {"endless": {}}, "m": 5});
    assert_eq!(
        over_defaults(defaults, given),
        json!({"a": {"x": 9, "y": 2}, "map": {"endless": {}}, "n": 4, "m": 5}),
        "nested fields merge; another enum variant replaces the default whole"
    );
    let error = PageTask::Maze.build(json!({"max_steps": -1})).err().unwrap();
    assert_eq!(error.field(), Some("max_steps"));
    assert!(PageTask::parse("gecko").unwrap_err().to_string().contains("known: maze, light-snake"));
}

#[test]
fn the_light_snake_plays_back_in_page_steps_and_freezes_in_the_pegs() {
    let mut page = PageTask::LightSnake.build(json!({"seed": 2, "trial_seconds": 10})).unwrap();
    let clock = page.clock();
    // The paper's 2.5 s decision is 500 page steps of 1/200 s.
    assert_eq!(clock.step_seconds, Some(STEP_SECONDS));
    assert_eq!(clock.chunk, 500);
    assert_eq!(clock.learner_steps, 1.0 / 500.0);
    let info: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    assert_eq!(info["stepsPerDecision"], 500);
    assert_eq!(page.advance(100, Pace::Train).unwrap(), 100);
    assert_eq!(page.advance(1, Pace::TrainFast).unwrap(), 500, "one whole decision");
    let first = page.frame();
    assert!(first.get("graphs").is_some(), "the first frame has the graphs");
    assert_eq!(parsed(first.get("mode"), "mode"), "train");
    assert!(page.frame().get("graphs").is_none(), "unchanged counts: no graphs");
    // Trains to the end of the trial (10 s: four decisions).
    while !page.can_snapshot() {
        page.advance(1, Pace::TrainFast).unwrap();
    }
    let frame = page.frame();
    let events = parsed(frame.get("events"), "events");
    assert_eq!(events[0]["type"], "trial");
    assert_eq!(events[0]["detail"]["trial"], 1);
    assert!(frame.get("graphs").is_some(), "new counts: the graphs again");

    page.command("applyInPegs", &Args::default()).unwrap();
    assert_eq!(page.saved_state(), r#"{"frozen":true}"#);
    page.advance(1, Pace::TrainFast).unwrap();
    let frame = page.frame();
    assert_eq!(parsed(frame.get("mode"), "mode"), "greedy", "frozen: greedy whatever is asked");
    assert_eq!(parsed(frame.get("arena"), "arena"), "pegs");
    let preset = Args(vec![("preset", Arg::Text("approach-the-light".into()))]);
    assert_eq!(page.command("setReward", &preset).unwrap(), r#""approach-the-light""#);
}

#[test]
fn a_restored_light_snake_keeps_its_page_state() {
    let mut page = PageTask::LightSnake.build(json!({"seed": 3, "trial_seconds": 5})).unwrap();
    page.command("applyInPegs", &Args::default()).unwrap();
    page.advance(1, Pace::TrainFast).unwrap();
    while !page.can_snapshot() {
        page.advance(1, Pace::TrainFast).unwrap();
    }
    let bytes = page.snapshot().unwrap();
    let state: Value = serde_json::from_str(&page.saved_state()).unwrap();
    let mut restored = PageTask::LightSnake.restore(&bytes, &state).unwrap();
    assert_eq!(restored.saved_state(), r#"{"frozen":true}"#);
    assert_eq!(
        parsed(restored.frame().get("events"), "events"),
        json!([]),
        "saved trials are not news"
    );
    let fresh = PageTask::LightSnake.restore(&bytes, &json!({})).unwrap();
    assert_eq!(fresh.saved_state(), r#"{"frozen":false}"#, "no page state: a new lab's");
}
