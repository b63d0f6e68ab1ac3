//! A deep lab (SAC and CrossQ on Pendulum and on the crawler, DQN on CartPole) snapshotted between
//! episodes and restored trains on bit for bit as the uninterrupted lab: train n, snapshot,
//! restore, train m ends where training n + m does. A bad or foreign snapshot is a typed error.

use snakelab::agent::Mode;
use snakelab::agent::crossq::CrossQConfig;
use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::env::crawler::CrawlerConfig;
use snakelab::error::Error;
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};
use snakelab::snapshot;

fn pendulum(use_sde: bool) -> DeepLabConfig {
    let sac = SacConfig {
        hidden: vec![16, 16],
        batch_size: 16,
        learning_starts: 40,
        buffer_size: 150,
        use_sde,
        sde_sample_freq: 8,
        ..SacConfig::default()
    };
    DeepLabConfig {
        task: DeepTask::Pendulum,
        sac: Some(sac),
        max_steps: Some(60),
        seed: 3,
        ..Default::default()
    }
}

fn cartpole() -> DeepLabConfig {
    let dqn = DqnConfig {
        hidden: vec![16],
        batch_size: 16,
        learning_starts: 30,
        train_frequency: 1,
        buffer_size: 120,
        total_timesteps: 1_000,
        ..DqnConfig::default()
    };
    DeepLabConfig { task: DeepTask::Cartpole, dqn: Some(dqn), seed: 5, ..Default::default() }
}

fn crawler() -> DeepLabConfig {
    let sac = SacConfig {
        hidden: vec![16, 16],
        batch_size: 16,
        learning_starts: 20,
        ..SacConfig::crawler()
    };
    DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac),
        crawler: CrawlerConfig::default(),
        max_steps: Some(25),
        seed: 7,
        ..Default::default()
    }
}

/// CrossQ with small networks and a short renormalisation warm-up, so the runs below cross it
/// (its `r` and `d` read the running statistics the snapshot carries).
fn small_crossq(base: CrossQConfig) -> CrossQConfig {
    CrossQConfig {
        actor_hidden: vec![8, 8],
        critic_hidden: vec![16, 16],
        batch_size: 16,
        learning_starts: 30,
        buffer_size: 150,
        renorm_warmup: 20,
        ..base
    }
}

fn crossq_pendulum() -> DeepLabConfig {
    DeepLabConfig {
        algo: Some(Algo::CrossQ),
        sac: None,
        crossq: Some(small_crossq(CrossQConfig::default())),
        ..pendulum(false)
    }
}

/// The crawler preset's 4-step returns leave transitions waiting at a snapshot.
fn crossq_crawler() -> DeepLabConfig {
    DeepLabConfig {
        algo: Some(Algo::CrossQ),
        sac: None,
        crossq: Some(CrossQConfig { learning_starts: 20, ..small_crossq(CrossQConfig::crawler()) }),
        ..crawler()
    }
}

/// Trains `n` steps and on to the end of that episode, snapshots, restores, then trains both
/// the original and the restored lab `m` more steps and to the end of that episode: both must
/// agree with each other, and with a lab that trained the same total in one call.
fn resumes_bit_for_bit(config: DeepLabConfig, n: usize, m: usize) {
    let mut original = DeepLab::new(config.clone()).unwrap();
    original.advance(n, Mode::Train).unwrap();
    original.advance_to_episode_end(100_000).unwrap();
    assert!(original.at_episode_boundary());
    let bytes = original.snapshot().unwrap();
    let mut restored = DeepLab::restore(&bytes).unwrap();
    assert_eq!(restored.snapshot().unwrap(), bytes, "a restore holds what was saved");
    assert_eq!(restored.history(), original.history());
    assert!(!restored.history().is_empty());
    let fresh = DeepLab::new(config.clone()).unwrap();
    assert_ne!(restored.export_json(), fresh.export_json(), "the snapshot holds trained weights");

    for lab in [&mut original, &mut restored] {
        lab.advance(m, Mode::Train).unwrap();
        lab.advance_to_episode_end(100_000).unwrap();
    }
    assert_eq!(restored.history(), original.history());
    assert_eq!(restored.export_json(), original.export_json());
    assert_eq!(restored.learner_stats(), original.learner_stats());
    assert_eq!(restored.snapshot().unwrap(), original.snapshot().unwrap());

    let mut whole = DeepLab::new(config).unwrap();
    whole.advance(original.total_steps() as usize, Mode::Train).unwrap();
    assert_eq!(whole.history(), original.history(), "stopping at episode ends changes nothing");
    assert_eq!(whole.snapshot().unwrap(), original.snapshot().unwrap());
}

#[test]
fn sac_pendulum_resumes_bit_for_bit() {
    resumes_bit_for_bit(pendulum(false), 100, 200);
}

#[test]
fn sac_pendulum_with_gsde_resumes_bit_for_bit() {
    resumes_bit_for_bit(pendulum(true), 70, 130);
}

#[test]
fn dqn_cartpole_resumes_bit_for_bit() {
    resumes_bit_for_bit(cartpole(), 80, 300);
}

#[test]
fn sac_crawler_resumes_bit_for_bit() {
    resumes_bit_for_bit(crawler(), 30, 60);
}

#[test]
fn crossq_pendulum_resumes_bit_for_bit() {
    resumes_bit_for_bit(crossq_pendulum(), 100, 200);
}

#[test]
fn crossq_crawler_resumes_bit_for_bit() {
    resumes_bit_for_bit(crossq_crawler(), 30, 60);
}

/// A CrossQ snapshot's running statistics are checked like its weights: a negative variance is
/// refused, and so is a critic without its normalisations.
#[test]
fn a_crossq_snapshot_with_bad_running_statistics_is_refused() {
    let mut lab = DeepLab::new(crossq_pendulum()).unwrap();
    lab.advance(80, Mode::Train).unwrap();
    lab.advance_to_episode_end(1_000).unwrap();
    let text = String::from_utf8(lab.snapshot().unwrap()).unwrap();
    let refused =
        |text: &str| DeepLab::restore(&snapshot::reseal(text.as_bytes()).unwrap()).unwrap_err();
    let key = "\"var\":\"";
    let start = text.find(key).unwrap() + key.len();
    let end = start + text[start..].find('"').unwrap();
    let mut var = snapshot::decode_floats(&text[start..end]).unwrap();
    assert!(var[0] >= 0.0);
    var[0] = -1.0;
    let negative = format!("{}{}{}", &text[..start], snapshot::encode_floats(&var), &text[end..]);
    let err = refused(&negative);
    assert!(matches!(&err, Error::Snapshot(why) if why.contains("negative")), "{err}");
    let key = "\"norms\":[";
    let start = text.find(key).unwrap() + key.len() - 1;
    let end = start + text[start..].find("]").unwrap() + 1;
    let none = format!("{}[]{}", &text[..start], &text[end..]);
    assert!(matches!(refused(&none), Error::ShapeMismatch { .. }), "{}", refused(&none));
}

#[test]
fn a_snapshot_is_refused_mid_episode_and_while_watching() {
    let mut lab = DeepLab::new(pendulum(false)).unwrap();
    lab.advance(5, Mode::Train).unwrap();
    assert!(!lab.at_episode_boundary());
    assert!(matches!(lab.snapshot(), Err(Error::Snapshot(_))));
    lab.advance_to_episode_end(1_000).unwrap();
    assert!(lab.snapshot().is_ok());
    lab.advance(3, Mode::Greedy).unwrap();
    assert!(matches!(lab.snapshot(), Err(Error::Snapshot(_))));
}

#[test]
fn bad_and_foreign_snapshots_are_typed_errors() {
    let mut lab = DeepLab::new(cartpole()).unwrap();
    lab.advance_to_episode_end(1_000).unwrap();
    let text = String::from_utf8(lab.snapshot().unwrap()).unwrap();
    // An edit is refused by the checksum; resealed on purpose, by the checks behind it.
    let edited = text.replacen("\"hidden\":[16]", "\"hidden\":[17]", 1);
    let err = DeepLab::restore(edited.as_bytes()).unwrap_err();
    assert!(err.to_string().contains("does not match its checksum"), "{err}");
    let refused = |text: &str| {
        DeepLab::restore(&snapshot::reseal(text.as_bytes()).unwrap_or(text.into())).unwrap_err()
    };

    assert!(matches!(refused(""), Error::Snapshot(_)));
    assert!(matches!(refused("[1, 2]"), Error::Snapshot(_)));
    assert!(matches!(refused(&text[..text.len() / 2]), Error::Snapshot(_)));
    let other_lab = text.replacen("\"lab\":\"deep\"", "\"lab\":\"maze\"", 1);
    assert!(refused(&other_lab).to_string().contains("maze lab"));
    // Another shape than the config builds: the networks' lengths are checked.
    let wider = text.replacen("\"hidden\":[16]", "\"hidden\":[17]", 1);
    assert!(matches!(refused(&wider), Error::ShapeMismatch { .. }), "{}", refused(&wider));
    // A replay count that does not fit its rows.
    let short = text.replacen("\"len\":", "\"len\":1", 1);
    let err = refused(&short);
    assert!(
        matches!(&err, Error::Snapshot(why) if why.starts_with("replay holds 1") && why.contains("does not fit a buffer")),
        "{err}"
    );
    assert_eq!((err.kind(), err.field()), ("snapshot", None));
    // CartPole's episodes start from a generator the snapshot must carry.
    let no_rng = with_null(&text, "\"env_rng\":");
    assert!(refused(&no_rng).to_string().contains("env_rng"), "{}", refused(&no_rng));
}

/// `text` with the JSON value after `key` replaced by `null` (the value is a generator,
/// `{"s":[four numbers]}`, here).
fn with_null(text: &str, key: &str) -> String {
    let start = text.find(key).unwrap() + key.len();
    let end = start + text[start..].find('}').unwrap() + 1;
    format!("{}null{}", &text[..start], &text[end..])
}
