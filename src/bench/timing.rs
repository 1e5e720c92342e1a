//! The timed windows of `sph bench`. Each thread count of a measurement gets its
//! own set-up on its own rayon pool and [`WARMUP_STEPS`] untimed steps; then, in
//! each of [`WINDOWS`] rounds, every thread count in turn runs one window of at
//! least [`MIN_STEPS`] steps and [`MIN_SECONDS`] of wall time (1, 2, 1, 2, …), and
//! the fastest window of each thread count is kept. Interleaving the windows
//! means that a disturbance of a shared machine (another tenant's job) falls on
//! every thread count alike rather than on all the windows of one of them, so
//! the speed-up between thread counts is measured under the same conditions.
//! The set-ups evolve independently (bit-identically, whatever the thread count).

use super::count::PairCounts;
use crate::case::{build, Case};
use crate::error::{Result, SphError};
use crate::integrator::Integrator;
use crate::params::SolverParams;
use crate::particles::Particles;
use std::time::Instant;

/// Steps run before timing starts.
pub const WARMUP_STEPS: usize = 3;
/// Minimum timed steps per window.
pub const MIN_STEPS: usize = 5;
/// Minimum timed wall time per window [s].
pub const MIN_SECONDS: f64 = 2.0;
/// Timed windows per thread count, interleaved across the thread counts; the
/// fastest is reported (the machine is shared: slower windows measure other
/// tenants, not this code).
pub const WINDOWS: usize = 5;

/// How long each window runs and how many there are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Windows {
    /// Minimum steps per window.
    pub min_steps: usize,
    /// Minimum wall time per window [s].
    pub min_seconds: f64,
    /// Windows per thread count.
    pub count: usize,
}

impl Windows {
    /// The standard timing ([`MIN_STEPS`], [`MIN_SECONDS`], [`WINDOWS`]), or with
    /// `steps`, one window of exactly that many steps (for profiling).
    pub fn new(steps: Option<usize>) -> Self {
        steps.map_or(Self { min_steps: MIN_STEPS, min_seconds: MIN_SECONDS, count: WINDOWS }, |n| Self { min_steps: n, min_seconds: 0.0, count: 1 })
    }
}

/// One thread count's run: its pool, state and fastest window so far.
pub struct Timed {
    pub threads: usize,
    pool: rayon::ThreadPool,
    pub p: Particles,
    pub params: SolverParams,
    pub integ: Integrator,
    /// Pair counts at the start of the timed windows.
    pub before: PairCounts,
    /// Steps and wall time [s] of the fastest window (0 steps in ∞ s before any).
    pub steps: usize,
    pub seconds: f64,
}

impl Timed {
    /// Set `case` up on a pool of `threads` threads and run the warm-up steps.
    pub fn new(case: &Case, file: &str, threads: usize) -> Result<Self> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| SphError::Usage(e.to_string()))?;
        let (p, params, integ) = pool.install(|| -> Result<_> {
            let s = build(case, file)?;
            let (mut p, params) = (s.particles, s.params);
            let mut integ = Integrator::new(&p, &params);
            for _ in 0..WARMUP_STEPS {
                integ.advance(&mut p, &params, f64::INFINITY);
            }
            Ok((p, params, integ))
        })?;
        let before = pool.install(|| PairCounts::at(&p, &integ, params.h));
        Ok(Self { threads, pool, p, params, integ, before, steps: 0, seconds: f64::INFINITY })
    }

    /// Run one window; keep it if it is the fastest so far.
    pub fn window(&mut self, w: &Windows) {
        let Self { pool, p, params, integ, .. } = self;
        let (k, s) = pool.install(|| {
            let start = Instant::now();
            let mut k = 0;
            while k < w.min_steps || start.elapsed().as_secs_f64() < w.min_seconds {
                integ.advance(p, params, f64::INFINITY);
                k += 1;
            }
            (k, start.elapsed().as_secs_f64())
        });
        if k as f64 / s > self.steps as f64 / self.seconds {
            (self.steps, self.seconds) = (k, s);
        }
    }

    /// Mean pair counts over the timed windows (start and now).
    pub fn pairs(&self) -> PairCounts {
        self.before.mean(&self.pool.install(|| PairCounts::at(&self.p, &self.integ, self.params.h)))
    }
}

/// Set up every thread count, then run the interleaved windows.
pub fn run_interleaved(case: &Case, file: &str, threads: &[usize], w: &Windows) -> Result<Vec<Timed>> {
    let mut runs = threads.iter().map(|&t| Timed::new(case, file, t)).collect::<Result<Vec<_>>>()?;
    for _ in 0..w.count {
        for r in &mut runs {
            r.window(w);
        }
    }
    Ok(runs)
}
