//! Co-design with CrossQ as its learner (`learner: "crossq"`): the designs' and the
//! population's learners are CrossQ's, the run is a pure function of its seed (threads, save
//! and resume), its settings are read over the co-design defaults, and settings of the learner
//! not in use are refused, naming the field.

use snakelab::agent::crossq::CrossQConfig;
use snakelab::codesign::job::{DesignJob, PopulationSnapshot};
use snakelab::codesign::learner::{DesignLearner, LearnerConfig, LearnerNets};
use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::{CodesignConfig, CodesignLearner, PsoConfig};
use snakelab::env::serpent::SerpentConfig;

/// 2 + 2 designs of 2 episodes of 20 steps, with small CrossQ networks.
fn tiny_crossq() -> CodesignConfig {
    CodesignConfig {
        seed: 5,
        initial_designs: 2,
        designs: 2,
        episodes: 2,
        env: SerpentConfig { episode_steps: 20, ..SerpentConfig::default() },
        learner: CodesignLearner::CrossQ,
        crossq: Some(CrossQConfig {
            actor_hidden: vec![16, 16],
            critic_hidden: vec![16, 16],
            batch_size: 16,
            learning_starts: 10,
            ..CodesignConfig::default_crossq()
        }),
        pso: PsoConfig { particles: 8, iterations: 4, ..PsoConfig::default() },
        ..CodesignConfig::default()
    }
}

/// Every finished design's index, lengths and returns, bit for bit.
fn designs(run: &CodesignRun) -> Vec<(usize, Vec<u64>, Vec<u64>)> {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect();
    run.designs().iter().map(|r| (r.index, bits(&r.design), bits(&r.returns))).collect()
}

#[test]
fn a_crossq_run_trains_designs_and_population_with_crossq() {
    let mut run = CodesignRun::new(tiny_crossq()).expect("run");
    let jobs = run.next_jobs().expect("jobs");
    let snapshot: PopulationSnapshot = serde_json::from_str(&jobs[0].population).expect("snapshot");
    assert!(matches!(snapshot.learner, LearnerConfig::CrossQ(_)), "{:?}", snapshot.learner);
    assert!(matches!(snapshot.nets, LearnerNets::CrossQ(_)), "the jobs start from CrossQ's nets");
    let before = run.population().nets();
    for spec in jobs {
        run.submit(DesignJob::new(&spec).and_then(DesignJob::run).expect("job")).expect("submit");
    }
    run.run_to_end(2).expect("run");
    assert!(matches!(run.population(), DesignLearner::CrossQ(_)));
    assert_eq!(run.designs().len(), 4);
    assert_ne!(run.population().nets(), before, "the population learned from the designs");
    let surrogate = run.surrogate(&[0.05; 8]).expect("surrogate");
    assert!(surrogate.is_finite());
}

#[test]
fn a_crossq_run_is_the_same_with_two_threads_and_after_a_resume() {
    let mut one = CodesignRun::new(tiny_crossq()).expect("run");
    one.run_to_end(1).expect("1 thread");
    let mut two = CodesignRun::new(tiny_crossq()).expect("run");
    for spec in two.next_jobs().expect("jobs") {
        two.submit(DesignJob::new(&spec).and_then(DesignJob::run).expect("job")).expect("submit");
    }
    let mut resumed = CodesignRun::resume(&two.save_state()).expect("resume");
    resumed.run_to_end(2).expect("2 threads");
    assert_eq!(designs(&one), designs(&resumed));
    assert_eq!(one.population().nets(), resumed.population().nets());
}

#[test]
fn crossq_and_sac_runs_are_told_apart() {
    let crossq = tiny_crossq();
    let sac = CodesignConfig { learner: CodesignLearner::Sac, crossq: None, ..crossq.clone() };
    assert_ne!(crossq.fingerprint(), sac.fingerprint());
    let (mut a, mut b) =
        (CodesignRun::new(crossq).expect("run"), CodesignRun::new(sac).expect("run"));
    a.run_to_end(2).expect("crossq");
    b.run_to_end(2).expect("sac");
    assert_ne!(designs(&a), designs(&b));
    // A CrossQ job refuses SAC's population networks.
    let mut spec = CodesignRun::new(tiny_crossq()).and_then(|mut r| r.next_jobs()).expect("jobs");
    let mut spec = spec.remove(0);
    let mut snapshot: PopulationSnapshot = serde_json::from_str(&spec.population).expect("json");
    snapshot.nets = b.population().nets();
    spec.population = serde_json::to_string(&snapshot).expect("json");
    let err = DesignJob::new(&spec).err().expect("refused");
    assert!(err.to_string().contains("population networks"), "{err}");
}

#[test]
fn a_partial_crossq_object_keeps_the_codesign_defaults() {
    let config = CodesignConfig::from_json(
        r#"{"learner": "crossq", "crossq": {"critic_hidden": [32, 32]}}"#,
    )
    .expect("config");
    let LearnerConfig::CrossQ(crossq) = config.learner_config() else { panic!("not CrossQ") };
    assert_eq!(crossq.critic_hidden, vec![32, 32]);
    let defaults = CodesignConfig::default_crossq();
    assert_eq!(crossq, CrossQConfig { critic_hidden: vec![32, 32], ..defaults.clone() });
    assert_eq!(defaults.reward_scale, CodesignConfig::default_sac().reward_scale);
    // Without a `crossq` object, the co-design defaults.
    let bare = CodesignConfig::from_json(r#"{"learner": "crossq"}"#).expect("config");
    assert_eq!(bare.learner_config(), LearnerConfig::CrossQ(defaults.clone()));
    let null = CodesignConfig::from_json(r#"{"learner": "crossq", "crossq": null}"#).expect("null");
    assert_eq!(null.learner_config(), LearnerConfig::CrossQ(defaults));
}

#[test]
fn the_other_learners_settings_are_refused_naming_the_field() {
    let refused = |json: &str, field: &str| {
        let err = CodesignConfig::from_json(json).and_then(|c| c.validate()).expect_err(json);
        assert!(err.to_string().contains(&format!("`{field}`")), "{json}: {err}");
    };
    refused(r#"{"crossq": {"batch_size": 64}}"#, "crossq");
    refused(r#"{"learner": "crossq", "sac": {"batch_size": 64}}"#, "sac");
    refused(r#"{"learner": "crossq", "crossq": {"policy_delay": 0}}"#, "crossq.policy_delay");
    refused(r#"{"learner": "td3"}"#, "learner");
}
