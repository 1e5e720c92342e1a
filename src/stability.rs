//! The eigenvalues behind the viscous Δt limit (`timestep::VISCOUS_LIMIT`): the
//! discrete viscous operator of Zamanipour et al. (2017) eq. (7) (Cleary's form,
//! `physics::viscosity`) with the Wendland C2 kernel, on a periodic square lattice
//! of n × n particles of one fluid, assembled as the 2n² × 2n² matrix
//! A = ∂(dv/dt)/∂v and decomposed with faer. For a uniform lattice A is symmetric
//! (each pair contributes m_j k_ij F_ij r_ij r_ijᵀ), so its spectrum is real and
//! non-positive; the predictor–corrector, like forward Euler, is stable on the
//! negative real axis for |λ|Δt ≤ 2, so Δt ≤ 2/|λ_min| = (2/|λ_min h²/ν|) h²/ν.

use crate::kernel::{Wendland, SUPPORT};
use crate::params::ViscosityForm;
use crate::physics::viscosity::{cleary_viscosity, ViscousPair};
use faer::{Mat, Side};

/// The lattice and fluid of one analysis.
#[derive(Debug, Clone, Copy)]
pub struct Lattice {
    /// Particles per side of the periodic square.
    pub n: usize,
    /// h/Δx [-].
    pub h_factor: f64,
}

/// The viscous operator's most negative eigenvalue in units of ν/h² [-]
/// (independent of Δx, ν and ρ for one fluid on a lattice).
pub fn viscous_lambda_min(lat: Lattice) -> f64 {
    let (dx, nu, rho) = (1.0, 1.0, 1.0);
    let h = lat.h_factor * dx;
    let (n, m) = (lat.n, rho * dx * dx);
    let eta2 = 0.01 * h * h;
    let size = n as f64 * dx;
    let mut a = Mat::<f64>::zeros(2 * n * n, 2 * n * n);
    let reach = (SUPPORT * h / dx).ceil() as i64;
    for i in 0..n * n {
        let (ix, iz) = ((i % n) as i64, (i / n) as i64);
        for ox in -reach..=reach {
            for oz in -reach..=reach {
                if ox == 0 && oz == 0 {
                    continue;
                }
                // r_ij = r_i − r_j with the neighbour at lattice offset (ox, oz); periodic
                let (rx, rz) = (-(ox as f64) * dx, -(oz as f64) * dx);
                let r2 = rx * rx + rz * rz;
                let r = r2.sqrt();
                if r >= SUPPORT * h || r >= 0.5 * size {
                    continue;
                }
                let j = ((ix + ox).rem_euclid(n as i64) + (iz + oz).rem_euclid(n as i64) * n as i64) as usize;
                // the bracket is linear in v_ij·r_ij: k = Π_ij at v_ij·r_ij = 1
                let k = cleary_viscosity(ViscosityForm::Cleary, &ViscousPair { nu_i: nu, nu_j: nu, rho_i: rho, rho_j: rho, v_dot_r: 1.0, r2 }, h, eta2);
                // dv_i/dt ⊃ −m_j Π_ij ∇_iW_ij = −m_j k F (v_ij·r_ij) r_ij
                let c = -m * k * Wendland::grad_factor(r, h);
                let rv = [rx, rz];
                for p in 0..2 {
                    for q in 0..2 {
                        let e = c * rv[p] * rv[q];
                        a[(2 * i + p, 2 * i + q)] += e;
                        a[(2 * i + p, 2 * j + q)] -= e;
                    }
                }
            }
        }
    }
    let eig = a.self_adjoint_eigenvalues(Side::Lower).expect("a symmetric lattice operator has an eigendecomposition");
    eig.first().copied().unwrap_or(0.0) * h * h / nu
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::timestep::VISCOUS_LIMIT;

    /// At the default h = 1.3Δx the operator's stiffest mode sits near
    /// −17 ν/h², and the Δt limit keeps |λ_min|Δt below the predictor–corrector's 2.
    #[test]
    fn viscous_limit_is_inside_the_stability_bound() {
        let l = viscous_lambda_min(Lattice { n: 16, h_factor: 1.3 });
        assert!(l < 0.0, "{l}");
        let product = VISCOUS_LIMIT * l.abs();
        assert!(product < 2.0, "|λ_min| Δt = {product} at Δt = {VISCOUS_LIMIT} h²/ν");
        // FORMULATION's 0.125 h²/ν is outside it
        assert!(0.125 * l.abs() > 2.0, "0.125 · {l}");
    }
}
