//! Per-phase Shepard density filter (SPHysics' zeroth-order filter, applied every
//! N steps, N = 30 by default): `ρ_i ← Σ_j m_j W_ij / Σ_j (m_j/ρ_j) W_ij`, the sums
//! over j of i's own phase, including i itself (FORMULATION §1).

use crate::kernel::Wendland;
use crate::neighbours::NeighbourList;
use crate::params::ShepardForm;
use crate::particles::Particles;
use crate::physics::conservative_shepard::conservative_shepard_filter;
use rayon::prelude::*;

/// Apply the density filter of the given form (`numerics.shepard_form`): this
/// module's Shepard filter or the volume-conserving one.
pub fn density_filter(form: ShepardForm, p: &mut Particles, nl: &NeighbourList, h: f64, scratch: &mut Vec<f64>) {
    match form {
        ShepardForm::Shepard => shepard_filter(p, nl, h, scratch),
        ShepardForm::Conservative => conservative_shepard_filter(p, nl, h, scratch),
    }
}

/// Filter the fluid densities in place. `scratch` is reused storage (no
/// allocation once sized).
pub fn shepard_filter(p: &mut Particles, nl: &NeighbourList, h: f64, scratch: &mut Vec<f64>) {
    let n = p.n_fluid;
    scratch.resize(n, 0.0);
    let w0 = Wendland::w0(h);
    {
        let p = &*p;
        scratch.par_iter_mut().enumerate().for_each(|(i, out)| {
            let (xi, zi, ph) = (p.x[i], p.z[i], p.phase[i]);
            let mut num = p.mass[i] * w0;
            let mut den = p.mass[i] / p.rho[i] * w0;
            for &j in nl.fluid(i) {
                let j = j as usize;
                if p.phase[j] != ph {
                    continue;
                }
                let dx = xi - p.x[j];
                let dz = zi - p.z[j];
                let w = Wendland::w((dx * dx + dz * dz).sqrt(), h);
                num += p.mass[j] * w;
                den += p.mass[j] / p.rho[j] * w;
            }
            *out = num / den;
        });
    }
    p.rho[..n].copy_from_slice(&scratch[..n]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;

    #[test]
    fn uniform_field_is_unchanged_and_phases_do_not_mix() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut p = Particles::default();
        for i in 0..20 {
            for j in 0..20 {
                let (ph, rho) = if j < 10 { (Phase::Water, 1003.0) } else { (Phase::Air, 1.21) };
                let rho0 = if ph == Phase::Water { 1000.0 } else { 1.2 };
                p.push_fluid(i as f64 * dx, j as f64 * dx, rho, rho0 * dx * dx, ph);
            }
        }
        let mut nl = NeighbourList::new(2.0 * h, 0.0);
        nl.build(&p);
        let mut s = Vec::new();
        shepard_filter(&mut p, &nl, h, &mut s);
        for i in 0..p.n_fluid {
            let expect = if p.phase[i] == Phase::Water { 1003.0 } else { 1.21 };
            assert!((p.rho[i] - expect).abs() < 1e-9 * expect, "{i}: {}", p.rho[i]);
        }
    }

    #[test]
    fn smooths_a_spike() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut p = Particles::default();
        for i in 0..15 {
            for j in 0..15 {
                p.push_fluid(i as f64 * dx, j as f64 * dx, 1000.0, 0.1, Phase::Water);
            }
        }
        let c = 7 * 15 + 7;
        p.rho[c] = 1010.0;
        let mut nl = NeighbourList::new(2.0 * h, 0.0);
        nl.build(&p);
        let mut s = Vec::new();
        shepard_filter(&mut p, &nl, h, &mut s);
        assert!(p.rho[c] < 1010.0 && p.rho[c] > 1000.0);
        assert!(p.rho[c + 1] > 1000.0);
    }
}
