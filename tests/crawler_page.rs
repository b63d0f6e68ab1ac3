//! The crawler as the page runs it (`snakelab::lab::page::CrawlerPage` through `PageTask`): it
//! trains exactly as the deep lab does until its budget, then only watches the greedy policy; its
//! clock is the config's `action_seconds`; frames send each episode once and announce
//! `budgetdone` once per budget; when a save is due it stops at an episode's end, where it can
//! be saved; a restored lab keeps its budget and announces nothing it had saved.

use serde_json::{Value, json};
use snakelab::agent::Mode;
use snakelab::lab::deep::{DeepLab, DeepLabConfig};
use snakelab::lab::page::{Arg, Args, FrameValue, Pace, PageTask};

/// Short episodes and a small, quick SAC: a few hundred steps see many episodes and updates.
fn config(budget: u64) -> Value {
    json!({"seed": 4, "budget": budget, "max_steps": 20, "crawler": {"action_seconds": 0.25},
        "sac": {"hidden": [16, 16], "batch_size": 16, "learning_starts": 32}})
}

/// The deep lab the page's config stands for (without the page's budget).
fn own_lab() -> DeepLab {
    let mut config = config(0);
    let fields = config.as_object_mut().unwrap();
    fields.remove("budget");
    fields.insert("task".into(), json!("crawler"));
    DeepLab::new(serde_json::from_value::<DeepLabConfig>(config).unwrap()).unwrap()
}

fn parsed(value: Option<&FrameValue>, name: &str) -> Value {
    match value {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("{name} is not JSON: {other:?}"),
    }
}

fn events_of(frame: &snakelab::lab::page::Frame, kind: &str) -> Vec<Value> {
    let events = parsed(frame.get("events"), "events");
    events.as_array().unwrap().iter().filter(|e| e["type"] == kind).cloned().collect()
}

#[test]
fn the_crawler_trains_as_its_deep_lab_until_the_budget_then_watches() {
    let mut page = PageTask::Crawler.build(config(160)).unwrap();
    let clock = page.clock();
    assert_eq!(clock.step_seconds, Some(0.25), "the config's action_seconds, not a copy");
    assert_eq!((clock.learner_steps, clock.chunk), (1.0, 4));
    let info: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    assert_eq!((info["stepSeconds"].as_f64(), info["maxSteps"].as_u64()), (Some(0.25), Some(20)));
    assert_eq!((info["budget"].as_u64(), info["modules"].as_u64()), (Some(160), Some(6)));
    assert_eq!(info["joints"], 5);
    assert_eq!(info["learnerName"], "SAC");
    assert_eq!(info["learner"], Value::Null, "its own SAC settings are no menu entry");
    assert_eq!(info["defaults"]["budget"], 20_000);

    let mut own = own_lab();
    let mut trained = 0;
    for steps in [1, 4, 60, 1_000] {
        let done = page.advance(steps, Pace::Train).unwrap();
        assert_eq!(done, steps.min(160 - trained), "never past the budget");
        own.advance(done, Mode::Train).unwrap();
        trained += done;
    }
    assert_eq!(trained, 160);
    assert!(page.snapshot().unwrap() == own.snapshot().unwrap(), "the same lab, byte for byte");
    // Spent: it watches the greedy policy, whatever is asked, and trains no more.
    assert_eq!(page.advance(10, Pace::Train).unwrap(), 10);
    let frame = page.frame();
    assert_eq!(parsed(frame.get("mode"), "mode"), "greedy");
    assert_eq!(parsed(frame.get("totalSteps"), "totalSteps"), 160);
    assert!(!page.can_snapshot(), "not while watching");
}

#[test]
fn a_crawler_frame_sends_each_episode_once_and_the_budget_once() {
    let mut page = PageTask::Crawler.build(config(100)).unwrap();
    page.advance(100, Pace::Train).unwrap();
    let frame = page.frame();
    let names: Vec<&str> = frame.fields.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "pose",
            "action",
            "distance",
            "episodeSteps",
            "episodeReturn",
            "watching",
            "totalSteps",
            "budget",
            "mode",
            "history",
            "learner",
            "explain",
            "events"
        ]
    );
    assert!(matches!(frame.get("pose"), Some(FrameValue::F32(p)) if p.len() == 6 * 3));
    assert!(matches!(frame.get("action"), Some(FrameValue::F32(a)) if a.len() == 5));
    let history = parsed(frame.get("history"), "history");
    let history = history.as_array().unwrap();
    assert_eq!(history.len(), 5, "100 steps of 20-step episodes");
    assert_eq!(history[0]["episode"], 1);
    assert_eq!(history[4]["end_step"], 100);
    assert!(history[0]["distance"].is_f64());
    let episodes = events_of(&frame, "episode");
    assert_eq!(episodes.len(), 5);
    assert_eq!(episodes[2]["detail"]["reward"], history[2]["reward"]);
    assert_eq!(
        events_of(&frame, "budgetdone"),
        [json!({"type": "budgetdone", "detail": {"steps": 100}})]
    );
    assert!(parsed(frame.get("learner"), "learner")["updates"].as_u64().unwrap() > 0);

    let again = page.frame();
    assert_eq!(parsed(again.get("history"), "history"), json!([]));
    assert_eq!(parsed(again.get("events"), "events"), json!([]), "the budget is spent once");
    // A raised budget trains on and announces its own end.
    let raise = Args(vec![("budget", Arg::Count(120))]);
    assert_eq!(page.command("setBudget", &raise).unwrap(), "120");
    assert_eq!(page.advance(50, Pace::Train).unwrap(), 20);
    let frame = page.frame();
    assert_eq!(parsed(frame.get("history"), "history")[0]["episode"], 6, "numbered on");
    assert_eq!(events_of(&frame, "budgetdone")[0]["detail"]["steps"], 120);
    let files = page.history_files();
    assert_eq!(files.len(), 1, "one CSV file");
    let records: Value = serde_json::from_str(&files[0].records).unwrap();
    assert_eq!(records.as_array().unwrap().len(), 6, "the CSV has every episode");
}

#[test]
fn a_due_save_stops_the_crawler_at_an_episode_end_with_the_same_steps() {
    let mut page = PageTask::Crawler.build(config(1_000)).unwrap();
    let mut own = own_lab();
    page.advance(7, Pace::Train).unwrap();
    own.advance(7, Mode::Train).unwrap();
    assert!(!page.can_snapshot(), "inside an episode");
    assert!(page.snapshot().is_err());
    // 13 steps finish the first episode; a chunk of 30 stops there.
    assert_eq!(page.advance_to_save(30, Pace::Train).unwrap(), 13);
    own.advance(13, Mode::Train).unwrap();
    assert!(page.can_snapshot());
    let bytes = page.snapshot().unwrap();
    assert!(bytes == own.snapshot().unwrap(), "the steps advance would have taken");
    // No episode ends within the chunk: all of it.
    assert_eq!(page.advance_to_save(4, Pace::Train).unwrap(), 4);
    // Watching: no save, the chunk as asked.
    assert_eq!(page.advance_to_save(4, Pace::Greedy).unwrap(), 4);
    assert!(!page.can_snapshot());
}

#[test]
fn a_restored_crawler_keeps_its_budget_and_announces_nothing_it_saved() {
    let mut page = PageTask::Crawler.build(config(40)).unwrap();
    page.advance(40, Pace::Train).unwrap();
    assert!(page.can_snapshot());
    let state: Value = serde_json::from_str(&page.saved_state()).unwrap();
    assert_eq!(state, json!({"budget": 40, "totalSteps": 40}));
    let mut restored = PageTask::Crawler.restore(&page.snapshot().unwrap(), &state).unwrap();
    let frame = restored.frame();
    assert_eq!(parsed(frame.get("history"), "history").as_array().unwrap().len(), 2);
    assert_eq!(parsed(frame.get("events"), "events"), json!([]), "saved episodes, spent budget");
    assert_eq!(parsed(frame.get("budget"), "budget"), 40);
    let raise = Args(vec![("budget", Arg::Count(60))]);
    restored.command("setBudget", &raise).unwrap();
    restored.advance(20, Pace::Train).unwrap();
    let frame = restored.frame();
    let numbers: Vec<_> =
        events_of(&frame, "episode").iter().map(|e| e["detail"]["episode"].clone()).collect();
    assert_eq!(numbers, [json!(3)]);
    assert_eq!(events_of(&frame, "budgetdone").len(), 1);

    let pendulum = DeepLab::new(DeepLabConfig::default()).unwrap().snapshot().unwrap();
    let error = PageTask::Crawler.restore(&pendulum, &state).err().unwrap();
    assert_eq!(error.kind(), "snapshot", "{error}");
    let error = PageTask::Crawler.restore(&page.snapshot().unwrap(), &json!({"budget": -1}));
    assert_eq!(error.err().unwrap().field(), Some("budget"));
}

#[test]
fn crawler_commands_trace_export_and_refuse_bad_settings() {
    let mut page = PageTask::Crawler.build(config(100)).unwrap();
    let trace: Value = serde_json::from_str(
        &page.command("trace", &Args(vec![("steps", Arg::Count(100))])).unwrap(),
    )
    .unwrap();
    assert_eq!(trace["steps"], 20, "the episode's time limit ends Fig. 4's run");
    let choice = |value: Value| Args(vec![("choice", Arg::Object(value))]);
    let header: String =
        serde_json::from_str(&page.command("exportC", &choice(Value::Null)).unwrap()).unwrap();
    assert!(header.contains("#include"), "{header}");
    let error = page.command("exportC", &choice(json!({"int9": true}))).unwrap_err();
    assert!(error.field().is_some_and(|f| f.starts_with("choice")), "{error}");
    match page.command_value("exportOnnx", &Args::default()).unwrap() {
        FrameValue::U8(bytes) => assert!(bytes.len() > 1_000),
        other => panic!("exportOnnx answers bytes, got {other:?}"),
    }
    let exported: String =
        serde_json::from_str(&page.command("exportJson", &Args::default()).unwrap()).unwrap();
    let import = Args(vec![("json", Arg::Text(exported))]);
    assert_eq!(page.command_value("importJson", &import).unwrap(), FrameValue::Json("null".into()));
    let error = page.command("reticulate", &Args::default()).unwrap_err().to_string();
    assert!(error.contains("unknown crawler command 'reticulate'"), "{error}");
    let error = PageTask::Crawler.build(json!({"budget": "lots"})).err().unwrap();
    assert_eq!(error.field(), Some("budget"));
    let error = PageTask::Crawler.build(json!({"crawler": {"action_seconds": 0.0}})).err().unwrap();
    assert!(error.field().is_some_and(|f| f.contains("action_seconds")), "{error}");
}

#[test]
fn the_learner_menu_names_what_each_entry_runs_and_builds_it() {
    let info = |page: &dyn snakelab::lab::page::PageLab| -> Value {
        serde_json::from_str(&page.info().unwrap()).unwrap()
    };
    let page = PageTask::Crawler.build(json!({"learner": "crossq", "max_steps": 20})).unwrap();
    let shown = info(page.as_ref());
    assert_eq!(shown["config"]["algo"], "crossq");
    assert_eq!(shown["config"]["preset"], "crawler");
    assert_eq!((&shown["learner"], &shown["learnerName"]), (&json!("crossq"), &json!("CrossQ")));
    let labels: Vec<&str> = shown["learners"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        [
            "SAC, browser default (lr 1e-3, (64, 64), 4-step returns, 1 update every step)",
            "CrossQ (lr 1e-3, actor (64, 64), critics (256, 256), 4-step returns, 1 update every step)",
            "SAC, paper (lr 7.3e-4, (256, 256), gSDE, 8 updates every 8 steps)",
        ]
    );
    // With no learner named, the lab's default is the menu's first entry.
    let page = PageTask::Crawler.build(json!({})).unwrap();
    assert_eq!(info(page.as_ref())["learner"], "browser");
    let page = PageTask::Crawler.build(json!({"learner": "paper"})).unwrap();
    assert_eq!(info(page.as_ref())["config"]["preset"], "paper");

    let error = PageTask::Crawler.build(json!({"learner": "ppo"})).err().unwrap();
    assert_eq!(error.field(), Some("learner"));
    assert!(error.to_string().contains("browser, crossq, paper"), "{error}");
    let both = json!({"learner": "crossq", "algo": "sac"});
    assert_eq!(PageTask::Crawler.build(both).err().unwrap().field(), Some("learner"));
}
