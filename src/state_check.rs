//! What stops a run or a relaxation after a step: a fluid particle whose state is
//! not finite, whose density is not positive, or that left the case's `[domain]`.

use crate::case::schema::Domain;
use crate::particles::Particles;
use rayon::prelude::*;

/// The first fluid particle (lowest index, on any thread count) whose state is
/// not finite or lies outside the domain.
pub fn check_state(p: &Particles, d: &Domain) -> Option<(usize, String)> {
    (0..p.n_fluid).into_par_iter().find_map_first(|i| {
        let vals = [p.x[i], p.z[i], p.vx[i], p.vz[i], p.rho[i], p.p[i], p.conc[i]];
        if state_passes(vals, d) {
            return None;
        }
        if vals.iter().any(|v| !v.is_finite()) {
            return Some((i, format!("non-finite state (x, z, vx, vz, rho, p, C) = {vals:?}")));
        }
        if p.rho[i] <= 0.0 {
            return Some((i, format!("non-positive density {}", p.rho[i])));
        }
        let (x, z) = (p.x[i], p.z[i]);
        if x < d.x_min || x > d.x_max || z < d.z_min || z > d.z_max {
            return Some((i, format!("left the domain at ({x:.6}, {z:.6}) m")));
        }
        None
    })
}

/// Whether a fluid particle's state (x, z, vx, vz, ρ, p, C) passes
/// [`check_state`]: finite, ρ > 0, inside the domain (for a pass that tests
/// every particle on its way; `check_state` then names the first that fails).
#[inline(always)]
pub fn state_passes(vals: [f64; 7], d: &Domain) -> bool {
    let [x, z, .., rho, _, _] = vals;
    vals.iter().all(|v| v.is_finite()) && rho > 0.0 && x >= d.x_min && x <= d.x_max && z >= d.z_min && z <= d.z_max
}
