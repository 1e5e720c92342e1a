//! What `sph bench` counts as a pair interaction.
//!
//! A pair interaction is one fluid particle i visiting one neighbour j with
//! |r_ij| < 2h (the kernel's support) in one neighbour pass; pairs in the list's
//! skin (2h ≤ |r_ij| < 2h + skin) are visited but contribute nothing and are not
//! counted. Per rate evaluation the passes are, when their physics is on:
//!
//! 1. smoothed colour (surface tension): every fluid pair;
//! 2. colour gradient / normal (surface tension): every fluid pair;
//! 3. curvature (surface tension): the pairs whose two particles are both flagged
//!    as interface particles (N_i = N_j = 1; the others are skipped);
//! 4. the concentration's lattice normalisation N_i (consistent form with
//!    `normalise`): every fluid pair;
//! 5. the fused force pass (continuity, momentum, Cleary viscosity, interface
//!    term, δ-SPH, concentration diffusion): every fluid pair, plus every
//!    fluid–wall pair (the repulsive wall force). The CSF acceleration uses the
//!    fields of passes 1–3 and adds no pair work.
//!
//! The predictor–corrector evaluates the rates [`EVALUATIONS_PER_STEP`] times per
//! step; the Shepard filter (every `shepard_period` steps) adds one pass over the
//! same-phase fluid pairs, counted as 1/period of a pass per step. The Adami
//! wall-state pass is not counted (the benchmark cases use repulsive walls).
//! Pair counts change slowly; they are taken as the mean of the counts at the
//! start and at the end of the timed windows.

use crate::integrator::Integrator;
use crate::params::SolverParams;
use crate::particles::Particles;
use rayon::prelude::*;

/// Rate evaluations per predictor–corrector step (φ^n and φ^{n+½}).
pub const EVALUATIONS_PER_STEP: f64 = 2.0;

/// Pairs within the support at one state, per kind [-] (ordered pairs: (i, j)
/// and (j, i) are two interactions, as each particle gathers its own sums).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairCounts {
    /// Fluid–fluid pairs.
    pub fluid: f64,
    /// Fluid–wall pairs.
    pub wall: f64,
    /// Fluid pairs with both particles flagged as interface particles.
    pub interface: f64,
    /// Fluid pairs of one phase.
    pub same_phase: f64,
}

impl PairCounts {
    /// Count at the current state (the interface flags of the last evaluation).
    pub fn at(p: &Particles, integ: &Integrator, h: f64) -> Self {
        let r2 = 4.0 * h * h;
        let nl = &integ.nl;
        let flags = &integ.interface.flag;
        let near = |i: usize, j: usize| {
            let (dx, dz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
            dx * dx + dz * dz < r2
        };
        let (fluid, wall, interface, same_phase) = (0..p.n_fluid)
            .into_par_iter()
            .map(|i| {
                let (mut f, mut s, mut itf) = (0u64, 0u64, 0u64);
                let flagged = flags.get(i).copied().unwrap_or(false);
                for &j in nl.fluid(i) {
                    let j = j as usize;
                    if near(i, j) {
                        f += 1;
                        s += u64::from(p.phase[i] == p.phase[j]);
                        itf += u64::from(flagged && flags.get(j).copied().unwrap_or(false));
                    }
                }
                let w = nl.walls(i).iter().filter(|&&k| near(i, k as usize)).count() as u64;
                (f, w, itf, s)
            })
            .reduce(|| (0, 0, 0, 0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2, a.3 + b.3));
        Self { fluid: fluid as f64, wall: wall as f64, interface: interface as f64, same_phase: same_phase as f64 }
    }

    /// The mean of two counts.
    pub fn mean(&self, other: &Self) -> Self {
        Self {
            fluid: 0.5 * (self.fluid + other.fluid),
            wall: 0.5 * (self.wall + other.wall),
            interface: 0.5 * (self.interface + other.interface),
            same_phase: 0.5 * (self.same_phase + other.same_phase),
        }
    }

    /// Pairs within the support per fluid particle (fluid and wall neighbours).
    pub fn neighbours_mean(&self, n_fluid: usize) -> f64 {
        (self.fluid + self.wall) / n_fluid.max(1) as f64
    }

    /// Pair interactions of one rate evaluation, over the passes listed above.
    pub fn per_evaluation(&self, params: &SolverParams) -> f64 {
        let mut n = self.fluid + self.wall;
        if params.surface_tension.sigma > 0.0 {
            n += 2.0 * self.fluid + self.interface;
        }
        if crate::rates::needs_concentration_norms(params) {
            n += self.fluid;
        }
        n
    }

    /// Pair interactions of one time step.
    pub fn per_step(&self, params: &SolverParams) -> f64 {
        let shepard = if params.shepard_period > 0 { self.same_phase / params.shepard_period as f64 } else { 0.0 };
        EVALUATIONS_PER_STEP * self.per_evaluation(params) + shepard
    }
}
