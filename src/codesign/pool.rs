//! Native runs' thread pool: a round's jobs on scoped threads (the page uses Web Workers).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::codesign::job::{DesignJob, JobResult, JobSpec};
use crate::error::{Error, Result};

/// Runs `jobs` on up to `threads` scoped threads, each taking the next job when it is free;
/// results come back in job order.
pub fn run_jobs(jobs: &[JobSpec], threads: usize) -> Result<Vec<JobResult>> {
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<JobResult>>>> =
        jobs.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, jobs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = jobs.get(i) else { break };
                    let result = DesignJob::new(spec).and_then(DesignJob::run);
                    if let Ok(mut slot) = slots[i].lock() {
                        *slot = Some(result);
                    }
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|slot| {
            slot.into_inner().ok().flatten().unwrap_or_else(|| {
                Err(Error::Codesign("a worker thread stopped without a result".into()))
            })
        })
        .collect()
}
