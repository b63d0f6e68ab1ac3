//! The deep lab's crawler task: its Fig. 4 trace has the documented layout and leaves training
//! alone, the reward switch takes effect at once, a saved policy loads back (and a pendulum one
//! is refused), and crawler-only calls on another task say so.

use snakelab::agent::Mode;
use snakelab::agent::sac::SacConfig;
use snakelab::env::crawler::{CrawlerConfig, CrawlerReward, POSE_STRIDE};
use snakelab::error::Error;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn small(reward: CrawlerReward, seed: u64) -> DeepLab {
    let sac = SacConfig {
        hidden: vec![16, 16],
        batch_size: 32,
        learning_starts: 50,
        ..SacConfig::crawler()
    };
    let crawler = CrawlerConfig { reward, ..CrawlerConfig::default() };
    DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac),
        crawler,
        seed,
        ..DeepLabConfig::default()
    })
    .unwrap()
}

#[test]
fn trace_has_the_fig4_layout_and_does_not_disturb_training() {
    let mut lab = small(CrawlerReward::Forward, 2);
    lab.advance(120, Mode::Train).unwrap();
    let pose = lab.crawler_pose().unwrap();
    let trace = lab.crawler_trace(100).unwrap();
    assert_eq!(trace.steps, 100);
    assert_eq!((trace.rewards.len(), trace.actions.len(), trace.angles.len()), (100, 500, 500));
    assert_eq!(trace.path.len(), 101 * 2);
    assert_eq!(trace.poses.len(), 101 * 6 * POSE_STRIDE);
    // Module 6's path starts at its resting centre, 2.5 m behind the middle.
    assert!((trace.path[0] + 2.5).abs() < 1e-4, "{:?}", &trace.path[..2]);
    assert!(trace.actions.iter().all(|a| a.abs() <= 1.0));
    let sum: f64 = trace.rewards.iter().sum();
    assert!(
        (sum - trace.total_reward).abs() < 1e-9
            && (trace.total_reward - trace.distance).abs() < 1e-3,
        "forward reward sums to the distance"
    );
    assert_eq!(lab.crawler_pose().unwrap(), pose, "the trace runs on its own environment");
    assert_eq!(lab.total_steps(), 120);
    // The same policy traces the same run.
    assert_eq!(lab.crawler_trace(100).unwrap(), trace);
}

#[test]
fn history_records_each_episodes_distance() {
    let mut lab = small(CrawlerReward::Paper, 3);
    lab.advance(401, Mode::Train).unwrap();
    let history = lab.history();
    assert_eq!(history.len(), 2);
    assert!(history.iter().all(|e| e.steps == 200 && e.distance.is_some_and(f64::is_finite)));
}

#[test]
fn reward_switch_applies_from_the_next_step() {
    let mut lab = small(CrawlerReward::Paper, 4);
    lab.set_crawler_reward(CrawlerReward::Forward).unwrap();
    assert_eq!(lab.config().crawler.reward, CrawlerReward::Forward);
    let trace = lab.crawler_trace(30).unwrap();
    assert!((trace.total_reward - trace.distance).abs() < 1e-3);
}

#[test]
fn saved_policy_loads_back_and_other_tasks_policies_are_refused() {
    let mut lab = small(CrawlerReward::Forward, 5);
    lab.advance(300, Mode::Train).unwrap();
    let saved = lab.export_json();
    let trace = lab.crawler_trace(40).unwrap();
    let mut fresh = small(CrawlerReward::Forward, 6);
    assert_ne!(fresh.crawler_trace(40).unwrap(), trace);
    fresh.import_json(&saved).unwrap();
    assert_eq!(fresh.crawler_trace(40).unwrap(), trace, "the loaded policy drives the same run");

    let pendulum =
        DeepLab::new(DeepLabConfig { task: DeepTask::Pendulum, ..DeepLabConfig::default() })
            .unwrap();
    match fresh.import_json(&pendulum.export_json()) {
        Err(Error::PolicyFile(why)) => {
            assert!(why.contains("pendulum") || why.contains("crawler"), "{why}")
        }
        other => panic!("a pendulum policy loaded into the crawler: {other:?}"),
    }
}

#[test]
fn crawler_calls_on_another_task_say_so() {
    let mut lab =
        DeepLab::new(DeepLabConfig { task: DeepTask::Pendulum, ..DeepLabConfig::default() })
            .unwrap();
    for err in [
        lab.crawler_pose().unwrap_err(),
        lab.crawler_trace(5).unwrap_err(),
        lab.set_crawler_reward(CrawlerReward::Forward).unwrap_err(),
    ] {
        assert!(
            err.to_string().contains("only the crawler") && err.to_string().contains("pendulum"),
            "{err}"
        );
    }
    let err = DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        algo: Some(snakelab::lab::deep::Algo::Dqn),
        ..DeepLabConfig::default()
    })
    .unwrap_err();
    assert!(err.to_string().contains("use SAC"), "{err}");
}
