//! Relaxation of the initial particles before t = 0 (`numerics.relax_time`,
//! `numerics.relax_damping`): the case's own equations stepped with the
//! velocities damped, v ← v·exp(−Δt/τ) after every step (dynamic relaxation, as
//! used to settle SPH initial conditions under gravity), so that the lattice sites
//! next to the walls and the interface move to where their forces balance. Then
//! every velocity is set to zero and the clock and step count to 0: the run starts
//! at rest from the relaxed positions and densities. Masses are untouched; the
//! initial concentration field is evaluated again at the relaxed positions.

use crate::case::schema::Case;
use crate::error::{Result, SphError};
use crate::integrator::Integrator;
use crate::params::SolverParams;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// What the relaxation did (kept in `run.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxSummary {
    /// Relaxation time [s] and damping time τ [s].
    pub time: f64,
    pub damping: f64,
    /// Steps taken.
    pub steps: u64,
    /// Largest fluid speed at its end, before the velocities are zeroed [m/s].
    pub max_speed_end: f64,
}

/// Relax `p` for `case.numerics.relax_time` (nothing when it is 0), leaving `integ`
/// at t = 0, step 0. A particle whose state turns non-finite or leaves the domain
/// stops it with an error naming the particle and the relaxation step.
pub fn relax(case: &Case, p: &mut Particles, integ: &mut Integrator, params: &SolverParams) -> Result<Option<RelaxSummary>> {
    let n = &case.numerics;
    let Some(tau) = n.relax_damping.filter(|_| n.relax_time > 0.0) else {
        return Ok(None);
    };
    while integ.t < n.relax_time {
        let cap = n.relax_time - integ.t;
        let ts = integ.advance(p, params, cap);
        // the step taken: `advance` reports Δt before its cap
        let keep = (-ts.dt.min(cap) / tau).exp();
        for i in 0..p.n_fluid {
            p.vx[i] *= keep;
            p.vz[i] *= keep;
        }
        if let Some((i, msg)) = integ.check_state(p, &case.domain) {
            return Err(SphError::Blowup { step: integ.step, t: integ.t, particle: p.id[i] as usize, phase: p.phase[i].name(), message: format!("during the relaxation before t = 0: {msg}") });
        }
        if !(ts.dt > 0.0) {
            let i = integ.limiting_particle(p, params);
            return Err(SphError::Blowup { step: integ.step, t: integ.t, particle: p.id[i] as usize, phase: p.phase[i].name(), message: format!("during the relaxation before t = 0: time step {:e} s", ts.dt) });
        }
    }
    let summary = RelaxSummary { time: n.relax_time, damping: tau, steps: integ.step, max_speed_end: p.max_fluid_speed() };
    p.vx[..p.n_fluid].fill(0.0);
    p.vz[..p.n_fluid].fill(0.0);
    crate::case::setup::fill_initial_field(case, p);
    integ.restart_clock();
    Ok(Some(summary))
}
