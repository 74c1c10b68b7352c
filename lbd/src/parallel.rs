//! Independent jobs spread over the cores: the K sweep's fits and the leave-one-out folds.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The cores this process may use (1 when the OS will not say).
pub(crate) fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `run(job)` for every job on up to `threads` threads, each taking the next job in `jobs`'
/// order as it finishes one (put the longest first, so the threads run out of work together).
/// The results come back in `jobs`' order, whatever the thread count.
pub(crate) fn map_jobs<J: Sync, R: Send>(
    jobs: &[J],
    threads: usize,
    run: impl Fn(&J) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, jobs.len().max(1));
    if threads == 1 {
        return jobs.iter().map(run).collect();
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(job) = jobs.get(i) else {
                return done;
            };
            done.push((i, run(job)));
        }
    };
    let mut indexed: Vec<(usize, R)> = Vec::with_capacity(jobs.len());
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads).map(|_| scope.spawn(work)).collect();
        for worker in workers {
            let done = worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            indexed.extend(done);
        }
    });
    indexed.sort_by_key(|(i, _)| *i);
    indexed.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_jobs_order_on_any_thread_count() {
        let jobs: Vec<u64> = (0..37).collect();
        let expected: Vec<u64> = jobs.iter().map(|j| j * j).collect();
        for threads in [1, 2, 5, 64] {
            assert_eq!(map_jobs(&jobs, threads, |j| j * j), expected);
        }
        assert!(map_jobs(&[] as &[u64], 4, |j| *j).is_empty());
    }
}
