//! Volume-conserving Shepard filter (not in the paper; an option beside the
//! per-phase Shepard filter of SPHysics, `physics::shepard`).
//!
//! With equal masses within a phase the Shepard filter
//! `ρ_i ← Σ_j m_j W_ij / Σ_j V_j W_ij` replaces each particle volume V = m/ρ by
//! the kernel-weighted mean of its same-phase neighbours' volumes,
//! `V_i ← Σ_j w_ij V_j`, `w_ij = W_ij/S_i`, `S_i = Σ_k W_ik` (self included).
//! The weights are row-stochastic but not column-stochastic on a disordered or
//! truncated (wall, interface) support, so the total volume Σ_i V_i of a phase
//! changes by Σ_j V_j(Σ_i w_ij − 1) at each filtering. Where the volumes are
//! consistent with the particle positions (small V where particles cluster),
//! this change is negative: every filtering compresses the phase a little, and
//! in a closed tank the air's mean pressure climbs (issue 2: the drift of the
//! still-water air pressure; `examples` bookkeeping in the README).
//!
//! This form smooths the volumes with symmetric weights instead:
//!
//!   `V_i ← V_i + Σ_{j≠i} a_ij (V_j − V_i)`,  `a_ij = W_ij / max(S_i, S_j)`,
//!
//! over the same-phase neighbours j. Since a_ij = a_ji, Σ_i V_i is unchanged (to
//! round-off); since Σ_{j≠i} a_ij ≤ 1 − W_0/S_i < 1 the new volume is a convex
//! combination of old ones (bounded, positive). On a uniform lattice S_i = S_j
//! and it is exactly the Shepard filter. Then ρ_i = m_i/V_i.

use crate::kernel::Wendland;
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use rayon::prelude::*;

/// Filter the fluid densities in place, conserving each phase's Σ m/ρ.
/// `scratch` is reused storage (no allocation once sized).
pub fn conservative_shepard_filter(p: &mut Particles, nl: &NeighbourList, h: f64, scratch: &mut Vec<f64>) {
    let n = p.n_fluid;
    scratch.resize(2 * n, 0.0);
    let w0 = Wendland::w0(h);
    let (sums, out) = scratch.split_at_mut(n);
    {
        let p = &*p;
        // S_i = Σ_k W_ik over i's own phase, self included
        sums.par_iter_mut().enumerate().for_each(|(i, s)| {
            let (xi, zi, ph) = (p.x[i], p.z[i], p.phase[i]);
            let mut acc = w0;
            for &j in nl.fluid(i) {
                let j = j as usize;
                if p.phase[j] == ph {
                    let (dx, dz) = (xi - p.x[j], zi - p.z[j]);
                    acc += Wendland::w((dx * dx + dz * dz).sqrt(), h);
                }
            }
            *s = acc;
        });
        let sums = &*sums;
        out[..n].par_iter_mut().enumerate().for_each(|(i, o)| {
            let (xi, zi, ph) = (p.x[i], p.z[i], p.phase[i]);
            let vi = p.mass[i] / p.rho[i];
            let mut dv = 0.0;
            for &j in nl.fluid(i) {
                let j = j as usize;
                if p.phase[j] == ph {
                    let (dx, dz) = (xi - p.x[j], zi - p.z[j]);
                    let w = Wendland::w((dx * dx + dz * dz).sqrt(), h);
                    dv += w / sums[i].max(sums[j]) * (p.mass[j] / p.rho[j] - vi);
                }
            }
            *o = p.mass[i] / (vi + dv);
        });
    }
    p.rho[..n].copy_from_slice(&out[..n]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    use crate::physics::shepard::shepard_filter;

    fn block(n: usize, dx: f64, jitter: f64) -> Particles {
        let mut p = Particles::default();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..n {
            for j in 0..n {
                let (ph, rho0) = if j < n / 2 { (Phase::Water, 1000.0) } else { (Phase::Air, 1.2) };
                let x = (i as f64 + 0.5 + jitter * rnd()) * dx;
                let z = (j as f64 + 0.5 + jitter * rnd()) * dx;
                p.push_fluid(x, z, rho0 * (1.0 + 0.01 * rnd()), rho0 * dx * dx, ph);
            }
        }
        p
    }

    fn volume(p: &Particles, ph: Phase) -> f64 {
        (0..p.n_fluid).filter(|&i| p.phase[i] == ph).map(|i| p.mass[i] / p.rho[i]).sum()
    }

    #[test]
    fn conserves_each_phase_volume_where_shepard_does_not() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut p = block(24, dx, 0.4);
        let mut nl = NeighbourList::new(2.0 * h, 0.0);
        nl.build(&p);
        let (va, vw) = (volume(&p, Phase::Air), volume(&p, Phase::Water));
        let mut q = p.clone();
        let mut s = Vec::new();
        conservative_shepard_filter(&mut p, &nl, h, &mut s);
        assert!((volume(&p, Phase::Air) / va - 1.0).abs() < 1e-13);
        assert!((volume(&p, Phase::Water) / vw - 1.0).abs() < 1e-13);
        // the Shepard filter changes them by far more than round-off on this layout
        shepard_filter(&mut q, &nl, h, &mut s);
        assert!((volume(&q, Phase::Air) / va - 1.0).abs() > 1e-6);
    }

    #[test]
    fn equals_shepard_on_a_uniform_lattice_interior_and_is_bounded() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut p = block(20, dx, 0.0);
        let mut nl = NeighbourList::new(2.0 * h, 0.0);
        nl.build(&p);
        let mut q = p.clone();
        let (mut s1, mut s2) = (Vec::new(), Vec::new());
        let before = p.rho.clone();
        conservative_shepard_filter(&mut p, &nl, h, &mut s1);
        shepard_filter(&mut q, &nl, h, &mut s2);
        // support radius 2h in lattice spacings: a particle this far from the block's
        // sides and from the interface at z = 10Δx has a full same-phase support
        let support = (2.0 * h / dx).ceil() as usize;
        let inside = |k: usize, lo: usize, hi: usize| k >= lo + support && k + support < hi;
        for i in 0..p.n_fluid {
            let (ix, iz) = ((p.x[i] / dx) as usize, (p.z[i] / dx) as usize);
            if inside(ix, 0, 20) && (inside(iz, 0, 10) || inside(iz, 10, 20)) {
                assert!((p.rho[i] - q.rho[i]).abs() < 1e-12 * q.rho[i], "{i}");
            }
            // bounded by the old same-phase densities (within 1 %: the block's spread)
            let rho0 = if p.phase[i] == Phase::Water { 1000.0 } else { 1.2 };
            assert!((p.rho[i] / rho0 - 1.0).abs() <= 0.005 + 1e-12 && (before[i] / rho0 - 1.0).abs() <= 0.005 + 1e-12);
        }
    }
}
