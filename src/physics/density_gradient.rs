//! The renormalised density gradient of δ-SPH's consistent diffusion (Antuono,
//! Colagrossi, Marrone & Molteni 2010, Comput. Phys. Commun. 181:532, §2, the
//! gradient in ψ_ij), over the fluid neighbours of a particle's own phase (the
//! multiphase use of Hammani et al. 2020, Ocean Eng. 201):
//!
//! `⟨∇ρ⟩^L_i = L_i Σ_j (ρ_j − ρ_i) ∇_iW_ij V_j`, `L_i = [Σ_j (r_j − r_i) ⊗ ∇_iW_ij V_j]^{−1}`,
//!
//! in [kg/m⁴]. L_i makes it exact for a linear density field however the support
//! is truncated (at a wall, an interface, a free surface). Where the matrix is
//! nearly singular (fewer than two independent directions of same-phase
//! neighbours: det below [`SINGULAR_FRACTION`] of its trace²/4) the gradient is 0,
//! and the diffusion of that pair falls back to Molteni & Colagrossi's plain form.

use crate::neighbours::{NeighbourList, PairKernel};
use crate::particles::Particles;
use rayon::prelude::*;

/// det(M) below this fraction of (tr M/2)² counts as singular [-].
pub const SINGULAR_FRACTION: f64 = 1e-6;

/// The gradient [kg/m⁴] from the sums M = Σ (r_j − r_i) ⊗ ∇_iW V_j (symmetric:
/// m_xx, m_xz, m_zz) and b = Σ (ρ_j − ρ_i) ∇_iW V_j; 0 when M is singular.
#[inline]
pub fn renormalised(m_xx: f64, m_xz: f64, m_zz: f64, bx: f64, bz: f64) -> [f64; 2] {
    let det = m_xx * m_zz - m_xz * m_xz;
    let half_trace = 0.5 * (m_xx + m_zz);
    if !(det > SINGULAR_FRACTION * half_trace * half_trace) {
        return [0.0, 0.0];
    }
    let inv = 1.0 / det;
    [(m_zz * bx - m_xz * bz) * inv, (m_xx * bz - m_xz * bx) * inv]
}

/// ⟨∇ρ⟩^L of every fluid particle into `out` (resized), from the fluid neighbour
/// lists and their kernel factors F (∇_iW_ij = F r_ij) and the volumes V_j = m_j/ρ_j.
pub fn compute(p: &Particles, nl: &NeighbourList, kernel: &PairKernel, volume: &[f64], out: &mut Vec<[f64; 2]>) {
    out.clear();
    out.resize(p.n_fluid, [0.0, 0.0]);
    out.par_iter_mut().enumerate().for_each(|(i, g)| {
        let (mut m_xx, mut m_xz, mut m_zz, mut bx, mut bz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (&j, &f) in nl.fluid(i).iter().zip(kernel.f(nl, i)) {
            let j = j as usize;
            if f == 0.0 || p.phase[j] != p.phase[i] {
                continue;
            }
            // r_j − r_i and ∇_iW = F (r_i − r_j)
            let (rx, rz) = (p.x[j] - p.x[i], p.z[j] - p.z[i]);
            let w = -f * volume[j];
            m_xx += w * rx * rx;
            m_xz += w * rx * rz;
            m_zz += w * rz * rz;
            let d = (p.rho[j] - p.rho[i]) * w;
            bx += d * rx;
            bz += d * rz;
        }
        *g = renormalised(m_xx, m_xz, m_zz, bx, bz);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_field_is_recovered_from_a_one_sided_support() {
        // neighbours on one side only (a wall or interface cuts the support)
        let (a, b) = (3.0, -7.0);
        let (mut m, mut bb) = ([0.0; 3], [0.0; 2]);
        for (rx, rz) in [(0.01, 0.0), (0.02, 0.01), (0.0, 0.01), (0.01, 0.02), (0.03, 0.005)] {
            let f = -1.0e4 / (1.0 + rx * rx + rz * rz);
            let w: f64 = -f * 1e-4;
            m[0] += w * rx * rx;
            m[1] += w * rx * rz;
            m[2] += w * rz * rz;
            let d = (a * rx + b * rz) * w;
            bb[0] += d * rx;
            bb[1] += d * rz;
        }
        let g = renormalised(m[0], m[1], m[2], bb[0], bb[1]);
        assert!((g[0] - a).abs() < 1e-9 && (g[1] - b).abs() < 1e-9, "{g:?}");
    }

    #[test]
    fn collinear_neighbours_give_no_gradient() {
        // all along x: M has rank 1
        let g = renormalised(2.0, 0.0, 0.0, 1.0, 0.0);
        assert_eq!(g, [0.0, 0.0]);
        assert_eq!(renormalised(0.0, 0.0, 0.0, 0.0, 0.0), [0.0, 0.0]);
    }
}
