//! A co-design run is a pure function of its seed: the same with 1 or 2 threads, whatever the
//! order results arrive in, and the same when saved mid-round and resumed; the coordinator
//! refuses results that do not belong to the running round.

use snakelab::Error;
use snakelab::codesign::job::{DesignJob, JobResult};
use snakelab::codesign::run::{CodesignRun, run_jobs};
use snakelab::codesign::{CodesignConfig, DesignKind, ProposerKind, PsoConfig};
use snakelab::env::serpent::SerpentConfig;

/// A schedule small enough for the dev profile: 2 + 4 designs of 2 episodes of 20 steps.
fn tiny(proposer: ProposerKind) -> CodesignConfig {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![16, 16];
    sac.batch_size = 16;
    sac.learning_starts = 10;
    CodesignConfig {
        seed: 11,
        proposer,
        initial_designs: 2,
        designs: 4,
        episodes: 2,
        batch: 2,
        env: SerpentConfig { episode_steps: 20, ..SerpentConfig::default() },
        sac,
        pso: if proposer == ProposerKind::Fear {
            PsoConfig { particles: 8, iterations: 4, ..PsoConfig::default() }
        } else {
            PsoConfig::default()
        },
        ..CodesignConfig::default()
    }
}

fn fingerprint(run: &CodesignRun) -> String {
    run.designs()
        .iter()
        .map(|r| {
            format!(
                "{} {:?} {:?} {:?}\n",
                r.index,
                r.kind,
                r.design.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                r.returns.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            )
        })
        .collect()
}

#[test]
fn one_and_two_threads_give_the_same_run() {
    let mut one = CodesignRun::new(tiny(ProposerKind::Fear)).expect("run");
    one.run_to_end(1).expect("1 thread");
    let mut two = CodesignRun::new(tiny(ProposerKind::Fear)).expect("run");
    two.run_to_end(2).expect("2 threads");
    assert_eq!(one.designs().len(), 6);
    assert_eq!(fingerprint(&one), fingerprint(&two));
    let kinds: Vec<DesignKind> = one.designs().iter().map(|r| r.kind).collect();
    use DesignKind::*;
    assert_eq!(kinds, [Initial, Initial, Optimised, Random, Optimised, Random]);
    assert!(one.next_jobs().expect("next").is_empty(), "a finished run has no more jobs");

    // CMA-ES generations of 3 split the rounds at their boundaries: [0, 1], [2, 3], [4], [5].
    let mut config = tiny(ProposerKind::Cmaes);
    config.cmaes.population = 3;
    let mut one = CodesignRun::new(config.clone()).expect("run");
    one.run_to_end(1).expect("1 thread");
    let mut two = CodesignRun::new(config).expect("run");
    two.run_to_end(2).expect("2 threads");
    assert_eq!(fingerprint(&one), fingerprint(&two));
    assert_eq!(one.progress().round, 4);
    assert_eq!(one.designs().iter().filter(|r| r.kind == Cmaes).count(), 4);
}

#[test]
fn results_in_reverse_order_give_the_same_run() {
    let mut forward = CodesignRun::new(tiny(ProposerKind::Random)).expect("run");
    forward.run_to_end(1).expect("run");
    let mut reverse = CodesignRun::new(tiny(ProposerKind::Random)).expect("run");
    loop {
        let jobs = reverse.next_jobs().expect("jobs");
        if jobs.is_empty() {
            break;
        }
        for result in run_jobs(&jobs, 1).expect("jobs").into_iter().rev() {
            reverse.submit(result).expect("submit");
        }
    }
    assert_eq!(fingerprint(&forward), fingerprint(&reverse));
}

#[test]
fn a_run_saved_mid_round_and_resumed_continues_as_the_uninterrupted_one() {
    for proposer in [ProposerKind::Fear, ProposerKind::Cmaes] {
        let mut config = tiny(proposer);
        if proposer == ProposerKind::Cmaes {
            config.cmaes.population = 4;
        }
        let mut whole = CodesignRun::new(config.clone()).expect("run");
        whole.run_to_end(2).expect("run");

        let mut part = CodesignRun::new(config).expect("run");
        for _ in 0..2 {
            for r in run_jobs(&part.next_jobs().expect("jobs"), 2).expect("jobs") {
                part.submit(r).expect("submit");
            }
        }
        // Half of the third round is in when the page stops.
        let jobs = part.next_jobs().expect("jobs");
        let first = DesignJob::new(&jobs[0]).and_then(DesignJob::run).expect("job");
        part.submit(first).expect("submit");
        let saved = part.save_state();
        let mut resumed = CodesignRun::resume(&saved).expect("resume");
        assert_eq!(resumed.designs().len(), 4, "finished designs are kept");
        let again = resumed.next_jobs().expect("jobs");
        assert_eq!(again.len(), 1, "only the job in flight is issued again");
        assert_eq!(again[0].id, jobs[1].id);
        resumed.run_to_end(1).expect("finish");
        assert_eq!(fingerprint(&whole), fingerprint(&resumed), "{proposer:?}");
        assert_eq!(whole.population().nets(), resumed.population().nets(), "{proposer:?}");
    }
}

#[test]
fn results_that_do_not_fit_the_round_are_refused() {
    let mut run = CodesignRun::new(tiny(ProposerKind::Fear)).expect("run");
    let jobs = run.next_jobs().expect("jobs");
    let result = DesignJob::new(&jobs[0]).and_then(DesignJob::run).expect("job");
    let err = run.submit(JobResult { id: 7, ..result.clone() }).unwrap_err().to_string();
    assert!(err.contains("job 7") && err.contains("running jobs are [0, 1]"), "{err}");
    let err =
        run.submit(JobResult { returns: vec![1.0], ..result.clone() }).unwrap_err().to_string();
    assert!(err.contains("2 finite episode returns"), "{err}");
    let mut short = result.clone();
    short.transitions.pop();
    let err = run.submit(short).unwrap_err();
    assert!(matches!(&err, Error::Codesign(why) if why.contains("transitions must be")), "{err}");
    run.submit(result.clone()).expect("first submit");
    let err = run.submit(result).unwrap_err().to_string();
    assert!(err.contains("already been submitted"), "{err}");
    let err = CodesignRun::resume("{\"task\":\"maze\"}").err().expect("a maze file is not a run");
    assert!(matches!(&err, Error::Codesign(why) if why.contains("unreadable saved run")), "{err}");
    let mut bad = jobs[0].clone();
    bad.design[2] = 0.5;
    let err = DesignJob::new(&bad).err().expect("refused").to_string();
    assert!(err.contains("segment 2") && err.contains("outside"), "{err}");
    assert!(run.surrogate(&[0.1; 8]).expect("surrogate").is_finite());
    let err = run.surrogate(&[f64::NAN; 8]).unwrap_err();
    assert!(matches!(&err, Error::InvalidDesign(why) if why.contains("NaN")), "{err}");
}

#[test]
fn a_partial_sac_config_keeps_the_codesign_defaults() {
    let config = CodesignConfig::from_json(r#"{"sac": {"hidden": [32, 32]}, "episodes": 3}"#)
        .expect("config");
    assert_eq!(config.sac.hidden, vec![32, 32]);
    assert_eq!(config.sac.batch_size, CodesignConfig::default_sac().batch_size);
    assert_eq!(config.sac.learning_rate, CodesignConfig::default_sac().learning_rate);
    let err = CodesignConfig::from_json(r#"{"sac": {"hiden": [32]}}"#).unwrap_err().to_string();
    assert!(err.contains("hiden"), "{err}");
}

#[test]
fn a_sliced_resume_replays_round_by_round_and_ends_as_the_whole_resume() {
    let config = tiny(ProposerKind::Fear);
    let mut part = CodesignRun::new(config).expect("run");
    for _ in 0..2 {
        for r in run_jobs(&part.next_jobs().expect("jobs"), 2).expect("jobs") {
            part.submit(r).expect("submit");
        }
    }
    let saved = part.save_state();
    let whole = CodesignRun::resume(&saved).expect("resume");
    let mut sliced = CodesignRun::resume_sliced(&saved).expect("resume");
    assert!(sliced.resuming() && sliced.designs().is_empty());
    let mut slices = 0;
    let mut seen = Vec::new();
    while sliced.train(5).expect("slice") > 0 {
        slices += 1;
        seen.push(sliced.designs().len());
    }
    assert!(!sliced.resuming());
    assert!(slices > 2 && seen.contains(&2), "designs reappear round by round: {seen:?}");
    assert_eq!(fingerprint(&whole), fingerprint(&sliced));
    assert_eq!(whole.population().nets(), sliced.population().nets());
}

#[test]
fn the_paper_preset_is_the_config_its_runs_started_with() {
    // The fingerprint a paper-scale run saved on 2026-12-15 (seed 0): a default the preset
    // inherits (the browser schedule's) may change, the preset must not, or such a run could
    // no longer be resumed.
    assert_eq!(CodesignConfig::paper().fingerprint(), "efa12b702c0f1e55");
}
