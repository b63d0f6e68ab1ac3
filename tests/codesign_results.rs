//! A co-design run takes only its own results: each job spec and result carries the run's
//! fingerprint (a hash of its config, seed included), the job's id and the job's own seed, and a
//! result from another run, another job's result under this job's id, a duplicate, an unknown id
//! or one of another round is refused with `Error::Codesign`, leaving the run exactly as it was.

use snakelab::codesign::CodesignConfig;
use snakelab::codesign::job::{DesignJob, JobResult, JobSpec};
use snakelab::env::serpent::SerpentConfig;
use snakelab::{CodesignRun, Error};

/// One round of two designs and then one more, each a single 10-step episode.
fn quick(seed: u64) -> CodesignRun {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![8];
    sac.batch_size = 8;
    sac.learning_starts = 5;
    CodesignRun::new(CodesignConfig {
        seed,
        initial_designs: 2,
        designs: 1,
        episodes: 1,
        batch: 2,
        env: SerpentConfig { episode_steps: 10, ..SerpentConfig::default() },
        sac,
        ..CodesignConfig::default()
    })
    .unwrap()
}

fn run_job(spec: &JobSpec) -> JobResult {
    DesignJob::new(spec).unwrap().run().unwrap()
}

/// `result` is refused with a co-design error whose message has `names`, and the run's saved
/// state is the same afterwards.
fn refused(run: &mut CodesignRun, result: JobResult, names: &str) {
    let before = run.save_state();
    match run.submit(result) {
        Err(e @ Error::Codesign(_)) => {
            let message = e.to_string();
            assert!(message.contains(names), "message {message:?} does not name {names:?}");
        }
        other => panic!("expected a co-design error naming {names}, got {other:?}"),
    }
    assert_eq!(run.save_state(), before, "a refused result changed the run");
}

#[test]
fn every_job_carries_the_runs_fingerprint() {
    let mut run = quick(1);
    let other = quick(2);
    assert_ne!(run.fingerprint(), other.fingerprint(), "the seed is part of the fingerprint");
    assert_eq!(run.fingerprint(), quick(1).fingerprint());
    for spec in run.next_jobs().unwrap() {
        assert_eq!(spec.run, run.fingerprint());
        assert_eq!(run_job(&spec).run, run.fingerprint());
    }
}

#[test]
fn a_result_from_another_run_is_refused() {
    let mut run = quick(1);
    let mut other = quick(2);
    let theirs = run_job(&other.next_jobs().unwrap()[0]);
    run.next_jobs().unwrap();
    refused(&mut run, theirs.clone(), "another run");
    // A result that lost its fingerprint on the way is refused the same way.
    refused(&mut run, JobResult { run: String::new(), ..theirs }, "another run");
}

#[test]
fn duplicates_unknown_ids_and_other_rounds_are_refused() {
    let mut run = quick(1);
    let first_round = run.next_jobs().unwrap();
    let results: Vec<JobResult> = first_round.iter().map(run_job).collect();
    run.submit(results[0].clone()).unwrap();
    refused(&mut run, results[0].clone(), "already been submitted");
    refused(&mut run, JobResult { id: 7, ..results[1].clone() }, "job 7");
    run.submit(results[1].clone()).unwrap();
    // The next round holds design 2 only: round one's results are out of turn now.
    let next = run.next_jobs().unwrap();
    assert_eq!(next.iter().map(|s| s.id).collect::<Vec<_>>(), [2]);
    refused(&mut run, results[0].clone(), "job 0");
    run.submit(run_job(&next[0])).unwrap();
    assert_eq!(run.designs().len(), 3);
}

#[test]
fn another_jobs_result_under_this_jobs_id_is_refused() {
    let mut run = quick(1);
    let first_round = run.next_jobs().unwrap();
    let results: Vec<JobResult> = first_round.iter().map(run_job).collect();
    // Same size, same run, a running job's id: only the seed tells it is job 0's result.
    let swapped = JobResult { id: results[1].id, ..results[0].clone() };
    refused(&mut run, swapped, "job 0's (job 1's is");
    refused(
        &mut run,
        JobResult { seed: results[0].seed ^ 1, ..results[0].clone() },
        "no running job's",
    );
    run.submit(results[1].clone()).unwrap();
    // Job 0's result, now that job 1's is in, is still refused under id 1, and taken under its own.
    refused(&mut run, JobResult { id: 1, ..results[0].clone() }, "another job's result");
    run.submit(results[0].clone()).unwrap();
    assert_eq!(run.designs().len(), 2);
}

#[test]
fn a_job_issued_before_a_save_is_taken_after_the_resume() {
    let mut run = quick(1);
    let jobs = run.next_jobs().unwrap();
    run.submit(run_job(&jobs[0])).unwrap();
    let in_flight = run_job(&jobs[1]);
    let mut resumed = CodesignRun::resume(&run.save_state()).unwrap();
    assert_eq!(resumed.fingerprint(), run.fingerprint());
    resumed.submit(in_flight).unwrap();
    assert_eq!(resumed.designs().len(), 2);
}
