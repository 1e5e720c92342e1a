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
//! `--cases` ([`cases`]) times whole runs of shipped cases instead, as child
//! processes, with a peer code's command beside them.
//!
//! Timing ([`timing`]): per thread count [`WARMUP_STEPS`] untimed steps, then
//! [`WINDOWS`] windows of at least [`MIN_STEPS`] steps and [`MIN_SECONDS`] of wall
//! time each, the thread counts' windows interleaved (1, 2, 1, 2, …); the
//! fastest window of each is reported. Set-up is not timed.

pub mod cases;
pub mod cases_report;
pub mod count;
pub mod criteria;
pub mod machine;
pub mod report;
pub mod timing;

pub use count::{PairCounts, EVALUATIONS_PER_STEP};
pub use timing::{MIN_SECONDS, MIN_STEPS, WARMUP_STEPS, WINDOWS};

use crate::case::load_case;
use crate::error::{Result, SphError};
use crate::memory::HeapBytes;
use serde::Serialize;
use std::path::Path;
use timing::{run_interleaved, Timed, Windows};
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
    /// Thread counts, measured with interleaved windows ([`timing`]).
    pub threads: &'a [usize],
    /// Timed steps exactly (one window, no minimum wall time), for profiling;
    /// None: [`WINDOWS`] windows of at least [`MIN_STEPS`] and [`MIN_SECONDS`].
    pub steps: Option<usize>,
}

/// Refuse a particle count whose planned memory (for `setups` simultaneous
/// set-ups, one per thread count) exceeds [`MEMORY_FRACTION`] of the available
/// memory (when that is known).
pub fn check_memory(particles: usize, setups: usize) -> Result<()> {
    let planned = particles as f64 * setups.max(1) as f64 * PLANNED_BYTES_PER_PARTICLE;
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

/// Measure one (case, particle count) point on each of the thread counts: one
/// row per thread count, in the order given.
pub fn measure(spec: &BenchSpec) -> Result<Vec<BenchRow>> {
    if spec.particles == Some(0) || spec.threads.contains(&0) || spec.threads.is_empty() || spec.steps == Some(0) {
        return Err(SphError::Usage("--particles and --threads must be positive".into()));
    }
    let sets: Vec<String> = spec.particles.map(|n| format!("numerics.dx={}", (BENCH_FLUID_AREA / n as f64).sqrt())).into_iter().collect();
    if let Some(n) = spec.particles {
        check_memory(n, spec.threads.len())?;
    }
    let case = load_case(spec.case, &sets)?;
    let runs = run_interleaved(&case, &spec.case.display().to_string(), spec.threads, &Windows::new(spec.steps))?;
    Ok(runs.iter().map(|r| row(&case, r)).collect())
}

/// The row of one thread count's fastest window.
fn row(case: &crate::case::Case, r: &Timed) -> BenchRow {
    let (p, params, steps, seconds) = (&r.p, &r.params, r.steps, r.seconds);
    let pairs = r.pairs();
    let nf = p.n_fluid as f64;
    let pair_rate = pairs.per_step(params) * steps as f64 / seconds;
    let step_rate = nf * steps as f64 / seconds;
    BenchRow {
        case: case.case.name.clone(),
        dx: case.numerics.dx,
        particles: p.n_fluid,
        threads: r.threads,
        neighbours_mean: pairs.neighbours_mean(p.n_fluid),
        particle_steps_per_s: step_rate,
        particle_evaluations_per_s: step_rate * EVALUATIONS_PER_STEP,
        pair_interactions_per_s: pair_rate,
        pair_interactions_per_s_per_thread: pair_rate / r.threads as f64,
        bytes_per_particle: (p.heap_bytes() + r.integ.heap_bytes()) as f64 / p.len() as f64,
        steps,
        seconds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn memory_guard_refuses_absurd_counts() {
        if machine::available_memory().is_some() {
            assert!(check_memory(usize::MAX / 4096, 1).is_err());
        }
        assert!(check_memory(1000, 2).is_ok());
    }
}
