//! `sph bench`: throughput of full time steps on a standard two-phase case
//! (`verification/cases/bench_bubble.toml`: still water with an air bubble, all
//! physics on — surface tension, δ-SPH and the concentration included) at several
//! particle counts and thread counts, and on any other case file (the
//! PySPH-comparable single-phase dam break, `dam_break_pysph.toml`).
//!
//! Reported per measurement: fluid particles N; mean neighbours within 2h per
//! fluid particle (fluid and wall); particle-steps per second (N × steps / wall
//! time); particle-evaluations per second (× [`EVALUATIONS_PER_STEP`] = 2: the
//! predictor–corrector evaluates the rates twice per step); pair interactions per
//! second over every neighbour pass of a step (exactly what is counted:
//! [`count`]); and the heap held per particle (fluid and wall) by the particle
//! arrays, the integrator's buffers, the neighbour lists with their cell list and
//! the interface fields [B].
//!
//! Timing: [`WARMUP_STEPS`] untimed steps, then [`WINDOWS`] windows of at least
//! [`MIN_STEPS`] steps and [`MIN_SECONDS`] of wall time each; the fastest window
//! is reported. Set-up is not timed.

pub mod count;
pub mod criteria;
pub mod machine;
pub mod report;

pub use count::{PairCounts, EVALUATIONS_PER_STEP};

use crate::case::{build, load_case};
use crate::error::{Result, SphError};
use crate::integrator::Integrator;
use crate::memory::HeapBytes;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Steps run before timing starts.
pub const WARMUP_STEPS: usize = 3;
/// Minimum timed steps per measurement.
pub const MIN_STEPS: usize = 5;
/// Minimum timed wall time per window [s].
pub const MIN_SECONDS: f64 = 2.0;
/// Timed windows per measurement; the fastest is reported (the machine is
/// shared: slower windows measure other tenants, not this code).
pub const WINDOWS: usize = 3;
/// Fluid area of the benchmark case [m²]: `--particles N` sets Δx = √(area/N).
pub const BENCH_FLUID_AREA: f64 = 1.0;
/// Upper estimate of the memory a particle needs during set-up and stepping [B]
/// (the measured heap is ~1050 B per particle; set-up holds a few more arrays).
pub const PLANNED_BYTES_PER_PARTICLE: f64 = 2000.0;
/// Largest fraction of the available memory a measurement may plan to use.
pub const MEMORY_FRACTION: f64 = 0.5;

/// One measurement.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BenchRow {
    /// Case name.
    pub case: String,
    /// Particle spacing Δx [m].
    pub dx: f64,
    /// Fluid particles.
    pub particles: usize,
    pub threads: usize,
    /// Neighbours within 2h per fluid particle (fluid + wall).
    pub neighbours_mean: f64,
    /// Fluid particles × steps per second [1/s].
    pub particle_steps_per_s: f64,
    /// Fluid particles × rate evaluations per second [1/s].
    pub particle_evaluations_per_s: f64,
    /// Pair interactions per second, all passes of a step ([`count`]) [1/s].
    pub pair_interactions_per_s: f64,
    /// The same per thread [1/s].
    pub pair_interactions_per_s_per_thread: f64,
    /// Heap per particle (fluid and wall) [B].
    pub bytes_per_particle: f64,
    /// Steps of the fastest timed window and its wall time [s].
    pub steps: usize,
    pub seconds: f64,
}

/// What to measure.
#[derive(Debug, Clone, Copy)]
pub struct BenchSpec<'a> {
    pub case: &'a Path,
    /// Target fluid particle count (sets Δx); None: the case's own Δx.
    pub particles: Option<usize>,
    pub threads: usize,
    /// Timed steps exactly (no minimum wall time), for profiling; None: at least
    /// [`MIN_STEPS`] and [`MIN_SECONDS`].
    pub steps: Option<usize>,
}

/// Refuse a particle count whose planned memory exceeds [`MEMORY_FRACTION`] of
/// the available memory (when that is known).
pub fn check_memory(particles: usize) -> Result<()> {
    let planned = particles as f64 * PLANNED_BYTES_PER_PARTICLE;
    match machine::available_memory() {
        Some(avail) if planned > MEMORY_FRACTION * avail as f64 => Err(SphError::Usage(format!(
            "--particles {particles}: needs about {:.1} GB, more than {:.0} % of the {:.1} GB available",
            planned / 1e9,
            100.0 * MEMORY_FRACTION,
            avail as f64 / 1e9
        ))),
        _ => Ok(()),
    }
}

/// Measure one (case, particle count, thread count) point.
pub fn measure(spec: &BenchSpec) -> Result<BenchRow> {
    if spec.particles == Some(0) || spec.threads == 0 || spec.steps == Some(0) {
        return Err(SphError::Usage("--particles and --threads must be positive".into()));
    }
    let sets: Vec<String> = spec.particles.map(|n| format!("numerics.dx={}", (BENCH_FLUID_AREA / n as f64).sqrt())).into_iter().collect();
    if let Some(n) = spec.particles {
        check_memory(n)?;
    }
    let case = load_case(spec.case, &sets)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(spec.threads).build().map_err(|e| SphError::Usage(e.to_string()))?;
    pool.install(|| {
        let s = build(&case, &spec.case.display().to_string())?;
        let (mut p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        for _ in 0..WARMUP_STEPS {
            integ.advance(&mut p, &params, f64::INFINITY);
        }
        let before = PairCounts::at(&p, &integ, params.h);
        let (min_steps, min_seconds, windows) = spec.steps.map_or((MIN_STEPS, MIN_SECONDS, WINDOWS), |n| (n, 0.0, 1));
        let (mut steps, mut seconds) = (0usize, f64::INFINITY);
        for _ in 0..windows {
            let start = Instant::now();
            let mut k = 0;
            while k < min_steps || start.elapsed().as_secs_f64() < min_seconds {
                integ.advance(&mut p, &params, f64::INFINITY);
                k += 1;
            }
            let s = start.elapsed().as_secs_f64();
            if k as f64 / s > steps as f64 / seconds {
                (steps, seconds) = (k, s);
            }
        }
        let pairs = before.mean(&PairCounts::at(&p, &integ, params.h));
        let nf = p.n_fluid as f64;
        let pair_rate = pairs.per_step(&params) * steps as f64 / seconds;
        let step_rate = nf * steps as f64 / seconds;
        Ok(BenchRow {
            case: case.case.name.clone(),
            dx: case.numerics.dx,
            particles: p.n_fluid,
            threads: spec.threads,
            neighbours_mean: pairs.neighbours_mean(p.n_fluid),
            particle_steps_per_s: step_rate,
            particle_evaluations_per_s: step_rate * EVALUATIONS_PER_STEP,
            pair_interactions_per_s: pair_rate,
            pair_interactions_per_s_per_thread: pair_rate / spec.threads as f64,
            bytes_per_particle: (p.heap_bytes() + integ.heap_bytes()) as f64 / p.len() as f64,
            steps,
            seconds,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn memory_guard_refuses_absurd_counts() {
        if machine::available_memory().is_some() {
            assert!(check_memory(usize::MAX / 4096).is_err());
        }
        assert!(check_memory(1000).is_ok());
    }
}
