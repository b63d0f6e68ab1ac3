//! A Q-learner's explanation of its newest update (`QLearning::last_update`, the page frames'
//! `explain`): its numbers are the update's own (`new = old + α·(target − old)`, the target from
//! `r`, γ and `max Q(s′, ·)` as the table held them) and the table's cell moved by exactly that.

use serde_json::Value;
use snakelab::agent::q_table::{QLearning, QLearningConfig};
use snakelab::agent::q_update::QUpdate;
use snakelab::agent::{Agent, Transition};
use snakelab::lab::page::{Arg, Args, FrameValue, Pace, PageTask};

/// Checks `u` against the table before (`before`) and after (`after`) the update it explains.
fn check_update(u: &QUpdate, before: &[f64], after: &[f64], actions: usize, cfg: &QLearningConfig) {
    let cell = u.state * actions + u.action;
    assert_eq!(u.old, before[cell], "old is the cell before the update");
    assert_eq!(u.new, after[cell], "new is the cell after it");
    assert_eq!(u.new, u.old + u.alpha * (u.target - u.old), "new = old + α (target − old)");
    assert_eq!(u.td_error, u.target - u.old);
    assert_eq!((u.alpha, u.gamma), (cfg.learning_rate, cfg.discount));
    let next = &before[u.next_state * actions..(u.next_state + 1) * actions];
    let max_next = next.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if u.terminated {
        assert_eq!((u.max_next, u.target), (None, u.reward), "a terminal target is r alone");
    } else {
        assert_eq!(u.max_next, Some(max_next), "max Q(s′, ·) as the table held it");
        assert_eq!(u.target, u.reward + u.gamma * max_next, "target = r + γ max Q(s′, ·)");
    }
    let changed: Vec<usize> = (0..before.len()).filter(|&i| before[i] != after[i]).collect();
    assert!(changed.is_empty() || changed == [cell], "only the named cell changed: {changed:?}");
    // ε-greedy's probability of the action, from the row the choice saw.
    let row = &before[u.state * actions..(u.state + 1) * actions];
    let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ties = row.iter().filter(|&&v| v == best).count() as f64;
    assert_eq!(u.greedy, row[u.action] == best);
    let greedy_share = if u.greedy { (1.0 - u.epsilon) / ties } else { 0.0 };
    assert!((u.probability - (u.epsilon / actions as f64 + greedy_share)).abs() < 1e-12);
    assert!(u.explored || u.greedy, "a greedy choice picks a greedy action");
}

#[test]
fn every_update_explains_itself_with_the_tables_numbers() {
    // A 5-state chain: action 1 moves right (−1 a step, +10 at the end), action 0 stays (−1).
    let cfg = QLearningConfig { learning_rate: 0.3, discount: 0.8, ..QLearningConfig::paper() };
    let mut q = QLearning::new(5, 2, cfg.clone(), 7).unwrap();
    assert_eq!(q.last_update(), None, "no update yet");
    let (mut state, mut explored, mut terminals) = (0usize, 0, 0);
    for n in 1..=2_000u64 {
        let action = q.act(&state, true).unwrap();
        let next = if action == 1 { state + 1 } else { state };
        let terminated = next == 4;
        let reward = if terminated { 10.0 } else { -1.0 };
        let before = q.table().values.clone();
        let t = Transition {
            obs: &state,
            action: &action,
            reward,
            next_obs: &next,
            terminated,
            truncated: false,
        };
        q.observe(&t).unwrap();
        let u = q.last_update().expect("an update was made");
        assert_eq!(
            (u.update, u.state, u.action, u.next_state, u.reward),
            (n, state, action, next, reward)
        );
        assert_eq!(u.epsilon, q.epsilon(), "the episode's ε");
        let sent: Value = serde_json::from_str(&q.last_update_json()).unwrap();
        assert_eq!(explain_of(&sent), u, "the page's JSON reads back to the same numbers");
        check_update(&u, &before, &q.table().values, 2, &cfg);
        explored += u.explored as usize;
        if terminated {
            terminals += 1;
            q.end_episode();
            state = 0;
        } else {
            state = next;
        }
    }
    assert!(
        explored > 0 && terminals > 10,
        "both kinds seen: {explored} explored, {terminals} ends"
    );
    // A loaded table has no update of its own to explain.
    q.set_table(q.table().clone()).unwrap();
    assert_eq!(q.last_update(), None);
}

fn frame_json(value: Option<&FrameValue>) -> Value {
    match value {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("not JSON: {other:?}"),
    }
}

fn table(value: Option<&FrameValue>) -> Vec<f64> {
    match value {
        Some(FrameValue::F64(v)) => v.clone(),
        other => panic!("not a Float64Array: {other:?}"),
    }
}

/// Steps a page lab one page step at a time and checks each frame's `explain` against its
/// `qTable` before and after.
fn check_page(task: PageTask, config: Value, actions: usize, steps: usize) {
    let mut page = task.build(config).unwrap();
    let first = page.frame();
    assert_eq!(frame_json(first.get("explain")), Value::Null, "{task:?}: nothing to explain yet");
    let mut before = table(first.get("qTable"));
    let (mut seen, mut last_update) = (0, 0);
    for _ in 0..steps {
        page.advance(1, Pace::Train).unwrap();
        let frame = page.frame();
        let after = table(frame.get("qTable"));
        let explain = frame_json(frame.get("explain"));
        if !explain.is_null() {
            let u = explain_of(&explain);
            if u.update != last_update {
                // One page step of the light snake is a slice of a decision: an update only now
                // and then, and then exactly one.
                assert_eq!(u.update, last_update + 1, "{task:?}: one update per step at most");
                let cfg = QLearningConfig::default();
                let cfg = QLearningConfig { learning_rate: u.alpha, discount: u.gamma, ..cfg };
                check_update(&u, &before, &after, actions, &cfg);
                (seen, last_update) = (seen + 1, u.update);
            }
        }
        before = after;
    }
    assert!(seen > 0, "{task:?}: some update explained");
}

/// A frame's `explain` back as a [`QUpdate`] (the page reads the same names).
fn explain_of(v: &Value) -> QUpdate {
    let f = |name: &str| v[name].as_f64().unwrap_or_else(|| panic!("{name} in {v}"));
    let n = |name: &str| v[name].as_u64().unwrap_or_else(|| panic!("{name} in {v}"));
    let b = |name: &str| v[name].as_bool().unwrap_or_else(|| panic!("{name} in {v}"));
    QUpdate {
        update: n("update"),
        state: n("state") as usize,
        action: n("action") as usize,
        reward: f("reward"),
        next_state: n("nextState") as usize,
        terminated: b("terminated"),
        old: f("old"),
        max_next: v["maxNext"].as_f64(),
        alpha: f("alpha"),
        gamma: f("gamma"),
        target: f("target"),
        td_error: f("tdError"),
        new: f("new"),
        epsilon: f("epsilon"),
        explored: b("explored"),
        greedy: b("greedy"),
        probability: f("probability"),
    }
}

#[test]
fn the_maze_page_explains_each_step_by_its_table() {
    let config = serde_json::json!({"seed": 3, "learning": {"epsilon": {"start": 0.5}}});
    check_page(PageTask::Maze, config, 3, 400);
}

#[test]
fn the_light_snake_page_explains_each_decision_by_its_table() {
    check_page(PageTask::LightSnake, serde_json::json!({"seed": 2}), 3, 6_000);
}

/// The Snake game's tabular table, through the page's `exportJson` (its policy file).
fn snake_table(page: &mut Box<dyn snakelab::lab::page::PageLab>) -> Vec<f64> {
    let args = Args(vec![("learner", Arg::OptionalText(Some("tabular-q".into())))]);
    let text: String = serde_json::from_str(&page.command("exportJson", &args).unwrap()).unwrap();
    let file: Value = serde_json::from_str(&text).unwrap();
    file["data"]["values"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
}

#[test]
fn the_snake_games_tabular_learner_explains_its_update() {
    let mut page = PageTask::SnakeGame.build(serde_json::json!({"seed": 1})).unwrap();
    let (mut before, mut last, mut moved) = (snake_table(&mut page), 0, 0);
    for _ in 0..3_000 {
        page.advance(1, Pace::Train).unwrap();
        let frame = page.frame();
        let Some(FrameValue::Record(learners)) = frame.get("learners") else {
            panic!("no learners")
        };
        let Some(FrameValue::Record(tabular)) = learners.get("tabular-q") else {
            panic!("no table")
        };
        let after = snake_table(&mut page);
        let u = explain_of(&frame_json(tabular.get("explain")));
        if u.update == last + 1 {
            let cfg =
                QLearningConfig { learning_rate: u.alpha, discount: u.gamma, ..Default::default() };
            check_update(&u, &before, &after, 3, &cfg);
            moved += (u.new != u.old) as usize;
        }
        (before, last) = (after, u.update);
    }
    assert!(moved > 10, "updates that moved a value: {moved}");
}
