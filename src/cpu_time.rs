//! CPU time of the threads that step a run [s]: each thread's own clock
//! (`CLOCK_THREAD_CPUTIME_ID`), summed over the rayon pool the run executes in.
//! Unlike wall time × threads, it stays the run's own when other runs or jobs
//! share the cores (the plan's cost per particle-evaluation reads it).

/// CPU time the calling thread has used [s] (0 where the clock cannot be read).
pub fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into the value we own.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0;
    if ok {
        ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
    } else {
        0.0
    }
}

/// CPU time used so far by every thread of the current rayon pool [s] (the global
/// pool when called outside one), summed in thread-index order.
pub fn pool_cpu_s() -> f64 {
    rayon::broadcast(|_| thread_cpu_s()).iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pool_counts_the_work_of_each_of_its_threads() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let (before, after) = pool.install(|| {
            let before = pool_cpu_s();
            // each thread spins for 0.05 s of its own CPU time
            rayon::broadcast(|_| {
                let start = thread_cpu_s();
                while thread_cpu_s() - start < 0.05 {
                    std::hint::spin_loop();
                }
            });
            (before, pool_cpu_s())
        });
        assert!(after - before >= 0.1, "both threads' 0.05 s counted: {before} → {after}");
    }
}
