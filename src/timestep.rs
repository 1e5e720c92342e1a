//! Variable time step (FORMULATION §1, after SPHysics / Monaghan 1989):
//! `Δt = min( C_cfl · min_i( h/(c_i + max_j h|v_ij·r_ij|/(r²+η²)), √(h/|a_i|) ),
//!            C_ν h²/ν_max )`, C_ν = 0.1 (FORMULATION's 0.125 is above the
//!            stability limit of this viscous operator: see [`VISCOUS_LIMIT`]),
//! plus the capillary limit 0.25√(ρ_g h³/(2πσ)) with surface tension on and the
//! diffusive limit 0.125 h²/D_max with a diffusing solute. With fixed particles
//! (`concentration.fixed_particles`) only the diffusive limit applies.

use crate::params::SolverParams;
use crate::particles::Particles;
use crate::physics::concentration::diffusion_time_step;
use crate::physics::eos::sound_speed;
use crate::physics::surface_tension::capillary_time_step;
use crate::rates::{Rate, RateSink};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Viscous-diffusion coefficient C_ν of the Δt limit C_ν h²/ν.
///
/// FORMULATION §1 gives 0.125 (Morris et al. 1997), but that is above the
/// stability limit of this code's viscous operator: on a lattice the Cleary /
/// Morris term with the Wendland C2 kernel has its most negative eigenvalue at
/// −17.1 ν/h² for h = 1.3Δx (−13.3, −16.4, −17.5, −16.7, −16.1 at h/Δx = 1.0,
/// 1.2, 1.5, 2.0, 3.0), and the predictor–corrector, like forward Euler, is stable
/// on the negative real axis for λΔt ≤ 2: Δt ≤ 0.117 h²/ν at h = 1.3Δx. With
/// 0.125 a viscous-limited run grows a step-to-step (odd–even) velocity
/// oscillation from nothing (a viscous Laplace drop at rest reached 0.2 m/s);
/// 0.1 keeps a margin of 12 % or more over h/Δx ∈ [1, 3]. The limit binds only
/// in very viscous runs (for water and air at Δx ≥ 1 mm it is ≥ 0.1 s), so the
/// paper's cases are unaffected. The eigenvalues: `stability::viscous_lambda_min`
/// (faer; `cargo run --release --example viscous_spectrum`). Test: `tests/physics.rs`.
pub const VISCOUS_LIMIT: f64 = 0.1;

/// Which limit set Δt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStep {
    /// Δt [s].
    pub dt: f64,
    /// Acoustic/CFL limit [s] (with C_cfl).
    pub dt_cfl: f64,
    /// Force limit [s] (with C_cfl).
    pub dt_force: f64,
    /// Viscous limit [s].
    pub dt_visc: f64,
    /// Capillary limit 0.25√(ρ_g h³/(2πσ)) [s] (∞ without surface tension).
    pub dt_capillary: f64,
    /// Diffusive limit 0.125 h²/D_max [s] (∞ without diffusion).
    pub dt_diffusion: f64,
}

impl TimeStep {
    /// The limit that set [`TimeStep::dt`] (the first of equal ones in the order
    /// CFL, force, viscous, capillary, diffusion).
    pub fn binding(&self) -> DtLimit {
        let limits = [(self.dt_cfl, DtLimit::Cfl), (self.dt_force, DtLimit::Force), (self.dt_visc, DtLimit::Viscous), (self.dt_capillary, DtLimit::Capillary), (self.dt_diffusion, DtLimit::Diffusion)];
        limits.iter().find(|(t, _)| *t == self.dt).map_or(DtLimit::Cfl, |(_, l)| *l)
    }
}

/// One of the Δt limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtLimit {
    Cfl,
    Force,
    Viscous,
    Capillary,
    Diffusion,
}

/// How many steps each limit set Δt, and how many an output time (or the end
/// time) cut shorter than every limit (recorded in run.json as `dt_limited_by`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DtLimitCounts {
    pub cfl: u64,
    pub force: u64,
    pub viscous: u64,
    pub capillary: u64,
    pub diffusion: u64,
    pub output: u64,
}

impl DtLimitCounts {
    /// No step counted (a run.json written before the counts existed reads so).
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
    /// Count one step whose limits were `ts` and whose Δt was capped at `dt_cap` [s].
    pub fn count(&mut self, ts: &TimeStep, dt_cap: f64) {
        if dt_cap < ts.dt {
            self.output += 1;
            return;
        }
        *match ts.binding() {
            DtLimit::Cfl => &mut self.cfl,
            DtLimit::Force => &mut self.force,
            DtLimit::Viscous => &mut self.viscous,
            DtLimit::Capillary => &mut self.capillary,
            DtLimit::Diffusion => &mut self.diffusion,
        } += 1;
    }
}

/// The two per-particle limits of Δt before C_cfl [s]: h/(c_i + max_j h|v_ij·r_ij|/(r²+η²))
/// and √(h/|a_i|) (∞ for a_i = 0), or their minima over particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleLimits {
    pub cfl: f64,
    pub force: f64,
}

impl ParticleLimits {
    /// The minima over no particle.
    pub const NONE: Self = Self { cfl: f64::INFINITY, force: f64::INFINITY };

    /// The limits of a particle of sound speed `c` [m/s] with rates `r`, kernel length `h` [m].
    #[inline(always)]
    pub fn of(h: f64, c: f64, r: &Rate) -> Self {
        let a = (r.ax * r.ax + r.az * r.az).sqrt();
        Self { cfl: h / (c + r.visc_speed), force: if a > 0.0 { (h / a).sqrt() } else { f64::INFINITY } }
    }

    /// The smaller of each (exact: the minima over particles do not depend on
    /// how a parallel reduction groups them).
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        Self { cfl: self.cfl.min(o.cfl), force: self.force.min(o.force) }
    }
}

/// Compute Δt from the state and its rates; `sound` holds c_i [m/s] of this state
/// when the evaluation computed them (`rates::particle_fields`; empty: computed here).
/// The minimum is exact (no rounding), so the parallel reduction is deterministic.
pub fn time_step(p: &Particles, rates: &[Rate], sound: &[f64], params: &SolverParams) -> TimeStep {
    if params.concentration.fixed_particles {
        let dt_diffusion = diffusion_time_step(params.h, params.max_diffusivity());
        let inf = f64::INFINITY;
        return TimeStep { dt: dt_diffusion, dt_cfl: inf, dt_force: inf, dt_visc: inf, dt_capillary: inf, dt_diffusion };
    }
    let of = LimitsSink { p, sound, params };
    let limits = (0..p.n_fluid).into_par_iter().map(|i| of.particle(i, &rates[i])).reduce(|| ParticleLimits::NONE, ParticleLimits::min);
    from_limits(limits, params)
}

/// The per-particle Δt limits of an evaluation's rates as its force pass forms
/// them (a `rates::RateSink`), reduced to their minima: [`time_step`]'s values
/// without a pass of its own. `sound`: the evaluation's c_i [m/s] (empty:
/// computed from ρ_i).
#[derive(Debug, Clone, Copy)]
pub struct LimitsSink<'a> {
    pub p: &'a Particles,
    pub sound: &'a [f64],
    pub params: &'a SolverParams,
}

impl LimitsSink<'_> {
    #[inline(always)]
    fn particle(&self, i: usize, r: &Rate) -> ParticleLimits {
        let Self { p, sound, params } = *self;
        let c = if sound.is_empty() { sound_speed(p.rho[i], &params.phases[p.phase[i].fluid_index()]) } else { sound[i] };
        ParticleLimits::of(params.h, c, r)
    }
}

impl RateSink for LimitsSink<'_> {
    type Report = ParticleLimits;

    fn drain<F: Fn(usize) -> Rate + Sync + Send>(self, out: &mut [Rate], rate_of: F) -> ParticleLimits {
        out.par_iter_mut()
            .enumerate()
            .map(|(i, rate)| {
                *rate = rate_of(i);
                self.particle(i, rate)
            })
            .reduce(|| ParticleLimits::NONE, ParticleLimits::min)
    }
}

/// Δt from the per-particle limits' minima (those of [`time_step`]) and the
/// global limits (viscous, capillary, diffusive).
pub fn from_limits(limits: ParticleLimits, params: &SolverParams) -> TimeStep {
    let h = params.h;
    let dt_diffusion = diffusion_time_step(h, params.max_diffusivity());
    let nu_max = params.phases.iter().map(|k| k.nu).fold(0.0, f64::max);
    let dt_visc = if nu_max > 0.0 { VISCOUS_LIMIT * h * h / nu_max } else { f64::INFINITY };
    let dt_cap = capillary_time_step(params.phases[1].rho0, h, params.surface_tension.sigma);
    let dt_cfl = params.cfl * limits.cfl;
    let dt_force = params.cfl * limits.force;
    let dt = dt_cfl.min(dt_force).min(dt_visc).min(dt_cap).min(dt_diffusion);
    TimeStep { dt, dt_cfl, dt_force, dt_visc, dt_capillary: dt_cap, dt_diffusion }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_the_binding_limit_or_the_output_cap() {
        let inf = f64::INFINITY;
        let ts = TimeStep { dt: 2e-4, dt_cfl: 3e-4, dt_force: 2e-4, dt_visc: inf, dt_capillary: inf, dt_diffusion: inf };
        assert_eq!(ts.binding(), DtLimit::Force);
        let mut c = DtLimitCounts::default();
        c.count(&ts, 1.0);
        c.count(&ts, 1e-4);
        c.count(&TimeStep { dt: 3e-4, dt_force: 4e-4, ..ts }, 1.0);
        assert_eq!(c, DtLimitCounts { cfl: 1, force: 1, output: 1, ..Default::default() });
    }
}
