//! The deep lab trains step by step with a consistent history, watches the greedy policy without
//! learning, evaluates without disturbing training, and round-trips its policy through JSON.

use snakelab::agent::Mode;
use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn small_sac(seed: u64, use_sde: bool) -> DeepLab {
    let sac = SacConfig {
        hidden: vec![16, 16],
        batch_size: 32,
        learning_starts: 50,
        use_sde,
        ..SacConfig::default()
    };
    DeepLab::new(DeepLabConfig {
        task: DeepTask::Pendulum,
        sac: Some(sac),
        seed,
        ..DeepLabConfig::default()
    })
    .unwrap()
}

fn small_dqn(seed: u64) -> DeepLab {
    let dqn = DqnConfig {
        hidden: vec![16],
        batch_size: 32,
        learning_starts: 50,
        train_frequency: 1,
        total_timesteps: 2_000,
        ..DqnConfig::default()
    };
    DeepLab::new(DeepLabConfig {
        task: DeepTask::Cartpole,
        dqn: Some(dqn),
        seed,
        ..DeepLabConfig::default()
    })
    .unwrap()
}

#[test]
fn advancing_in_slices_records_every_episode_once_with_its_end_step() {
    let mut lab = small_dqn(1);
    let mut finished = 0;
    for _ in 0..30 {
        let summary = lab.advance(37, Mode::Train).unwrap();
        assert_eq!(summary.steps, 37);
        finished += summary.episodes_finished;
        assert_eq!(summary.total_steps, lab.total_steps());
    }
    let history = lab.history();
    assert_eq!(history.len(), finished);
    assert_eq!(lab.total_steps(), 30 * 37);
    let in_episodes: usize = history.iter().map(|e| e.steps).sum();
    assert_eq!(in_episodes + lab.current_episode().steps, 30 * 37);
    for (i, e) in history.iter().enumerate() {
        assert_eq!(e.episode, i + 1);
        assert_eq!(e.total_reward, e.steps as f64, "cart-pole pays 1 per step");
        assert!(e.terminated || e.steps == 500);
    }
    assert!(history.windows(2).all(|w| w[1].end_step == w[0].end_step + w[1].steps as u64));
}

#[test]
fn watching_the_greedy_policy_stops_at_its_episode_end_and_learns_nothing() {
    let mut lab = small_sac(2, false);
    lab.advance(300, Mode::Train).unwrap();
    let (updates, policy) = (lab.learner_stats().updates, lab.export_json());
    let watch = lab.advance(1_000, Mode::Greedy).unwrap();
    let episode = watch.greedy_episode.expect("a 200-step episode ends within 1000 steps");
    assert_eq!((watch.steps, episode.steps, episode.truncated), (200, 200, true));
    assert!(lab.watching());
    assert_eq!(lab.learner_stats().updates, updates);
    assert_eq!(lab.export_json(), policy);
    assert_eq!(lab.total_steps(), 300, "watch steps are not training steps");
    lab.advance(10, Mode::Train).unwrap();
    assert!(!lab.watching());
}

#[test]
fn evaluation_does_not_change_the_training_run() {
    let (mut a, mut b) = (small_sac(3, true), small_sac(3, true));
    for _ in 0..4 {
        a.advance(150, Mode::Train).unwrap();
        b.advance(150, Mode::Train).unwrap();
        b.evaluate(2, 77).unwrap();
    }
    assert_eq!(a.history(), b.history());
    assert_eq!(a.export_json(), b.export_json());
    assert_eq!(a.evaluate(3, 5).unwrap(), b.evaluate(3, 5).unwrap());
}

#[test]
fn an_exported_policy_acts_the_same_after_import_into_another_lab() {
    for (mut trained, mut fresh) in [
        (small_sac(4, false), small_sac(5, false)),
        (small_sac(4, true), small_sac(5, true)),
        (small_dqn(4), small_dqn(5)),
    ] {
        trained.advance(400, Mode::Train).unwrap();
        let json = trained.export_json();
        assert!(json.contains("\"format\": \"snakelab-policy\""));
        fresh.import_json(&json).unwrap();
        assert_eq!(fresh.export_json(), json, "the file must load back bit for bit");
        assert_eq!(fresh.evaluate(3, 9).unwrap(), trained.evaluate(3, 9).unwrap());
    }
}

#[test]
fn a_lab_reports_the_learner_and_the_preset_it_runs() {
    use snakelab::lab::deep::Algo;
    let lab = |config: DeepLabConfig| DeepLab::new(config).unwrap();
    let crawler = lab(DeepLabConfig { task: DeepTask::Crawler, ..DeepLabConfig::default() });
    assert_eq!(crawler.config().algo, Some(Algo::Sac));
    assert_eq!(crawler.config().preset.as_deref(), Some("crawler"));
    let cartpole = lab(DeepLabConfig { task: DeepTask::Cartpole, ..DeepLabConfig::default() });
    assert_eq!(cartpole.config().algo, Some(Algo::Dqn));
    assert_eq!(cartpole.config().preset.as_deref(), Some("browser"));
    let named = DeepLabConfig { preset: Some("paper".into()), ..DeepLabConfig::default() };
    assert_eq!(lab(named).config().preset.as_deref(), Some("paper"));
    // Settings given in full are not a preset.
    let given = small_sac(1, false);
    assert_eq!(given.config().preset, None);
    assert!(given.config().sac.is_some());
    // What a lab reports builds the same lab.
    for original in [crawler, cartpole, given] {
        let again = lab(original.config().clone());
        assert_eq!(again.config(), original.config());
        assert_eq!(again.export_json(), original.export_json());
    }
}
