//! Work on consecutive blocks of frames, shared out to all cores.
//!
//! The blocks are fixed by the frame count alone and each block's result is
//! returned in block order, so a sum over blocks is the same on any number
//! of threads: fits stay bit-identical from machine to machine.

use std::ops::Range;

/// The blocks of `len` items, `size` at a time (the last may be shorter).
pub fn ranges(len: usize, size: usize) -> Vec<Range<usize>> {
    (0..len)
        .step_by(size.max(1))
        .map(|s| s..(s + size.max(1)).min(len))
        .collect()
}

/// How many threads to use for `jobs` jobs: the cores, at most one per job.
pub fn threads_for(jobs: usize) -> usize {
    cores().min(jobs).max(1)
}

/// The cores available, asked once: the answer reads the cgroup's files,
/// and a fit asks before every iteration.
fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// `f` of every item of `jobs`, in order, on up to [`threads_for`] threads;
/// each thread gets its own scratch made by `scratch` (job k runs on thread
/// k mod threads).
pub fn map<J: Sync, S, R: Send>(
    jobs: &[J],
    scratch: impl Fn() -> S + Sync,
    f: impl Fn(&J, &mut S) -> R + Sync,
) -> Vec<R> {
    let threads = threads_for(jobs.len());
    if threads == 1 {
        let mut s = scratch();
        return jobs.iter().map(|j| f(j, &mut s)).collect();
    }
    let mut slots: Vec<Option<R>> = (0..jobs.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let mut handles = Vec::with_capacity(threads);
        for t in 0..threads {
            let (f, scratch) = (&f, &scratch);
            handles.push(scope.spawn(move || {
                let mut s = scratch();
                (t..jobs.len())
                    .step_by(threads)
                    .map(|k| (k, f(&jobs[k], &mut s)))
                    .collect::<Vec<_>>()
            }));
        }
        for h in handles {
            match h.join() {
                Ok(done) => {
                    for (k, r) in done {
                        slots[k] = Some(r);
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_the_items_and_results_come_in_order() {
        assert_eq!(ranges(5, 2), vec![0..2, 2..4, 4..5]);
        assert!(ranges(0, 3).is_empty());
        let jobs: Vec<usize> = (0..37).collect();
        let out = map(
            &jobs,
            || 0usize,
            |j, seen| {
                *seen += 1;
                j * j
            },
        );
        assert_eq!(out, jobs.iter().map(|j| j * j).collect::<Vec<_>>());
    }
}
