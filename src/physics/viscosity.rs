//! Viscous term Π_ij of the momentum equation, Zamanipour et al. (2017) eq. (7).
//!
//! Cleary's multi-viscosity (Monaghan 2005) — the default —
//! `Π_ij = −16 ν_iν_j/(ν_iρ_i + ν_jρ_j) · v_ij·r_ij/(|r_ij|² + η²)`, η² = 0.01h²,
//! and, as an option, the printed denominator `h·|r_ij|` (FORMULATION §1 explains
//! why that is a garbled form). For one fluid this is `8ν/ρ · v·r/(r²+η²)`, the 2D
//! Morris–Monaghan Laplacian of velocity.
//!
//! Optional Monaghan (1992) artificial viscosity, `Π_ij = −α c̄ μ/ρ̄` with
//! `μ = h v_ij·r_ij/(r²+η²)` for approaching pairs, α = 0 by default.

use crate::params::ViscosityForm;

/// Inputs of one pair's viscous term.
#[derive(Debug, Clone, Copy)]
pub struct ViscousPair {
    pub nu_i: f64,
    pub nu_j: f64,
    pub rho_i: f64,
    pub rho_j: f64,
    /// v_ij·r_ij [m²/s].
    pub v_dot_r: f64,
    /// |r_ij|² [m²].
    pub r2: f64,
}

/// Cleary multi-viscosity Π_ij [m⁵/(kg s²)], in the units of (P_i+P_j)/(ρ_iρ_j).
#[inline(always)]
pub fn cleary_viscosity(form: ViscosityForm, pair: &ViscousPair, h: f64, eta2: f64) -> f64 {
    // an inviscid pair (ν_i = ν_j = 0) has no viscous term, not 0/0
    let weight = pair.nu_i * pair.rho_i + pair.nu_j * pair.rho_j;
    let coef = if weight > 0.0 { 16.0 * pair.nu_i * pair.nu_j / weight } else { 0.0 };
    let denom = match form {
        ViscosityForm::Cleary => pair.r2 + eta2,
        ViscosityForm::Printed => h * pair.r2.sqrt().max(1e-12 * h),
    };
    -coef * pair.v_dot_r / denom
}

/// Monaghan artificial viscosity Π_ij (zero for separating pairs or α = 0).
#[inline(always)]
pub fn artificial_viscosity(alpha: f64, c_mean: f64, rho_mean: f64, pair: &ViscousPair, h: f64, eta2: f64) -> f64 {
    // without a branch on the sign of v_ij·r_ij (a coin toss per pair, which the
    // processor mispredicts): a separating pair's min(v_ij·r_ij, 0) = 0 gives
    // Π_ij = ±0, which adds nothing
    let mu = h * pair.v_dot_r.min(0.0) / (pair.r2 + eta2);
    -alpha * c_mean * mu / rho_mean
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Wendland;

    #[test]
    fn single_phase_reduces_to_8nu_over_rho() {
        let pair = ViscousPair { nu_i: 1e-6, nu_j: 1e-6, rho_i: 1000.0, rho_j: 1000.0, v_dot_r: 2e-3, r2: 1e-4 };
        let h = 0.013;
        let eta2 = 0.01 * h * h;
        let pi = cleary_viscosity(ViscosityForm::Cleary, &pair, h, eta2);
        let expect = -8.0 * 1e-6 / 1000.0 * 2e-3 / (1e-4 + eta2);
        assert!((pi - expect).abs() < 1e-15 * expect.abs().max(1.0));
    }

    #[test]
    fn inviscid_pair_has_no_viscous_term() {
        let mut pair = ViscousPair { nu_i: 0.0, nu_j: 0.0, rho_i: 1000.0, rho_j: 1.2, v_dot_r: 2e-3, r2: 1e-4 };
        let h = 0.013;
        assert_eq!(cleary_viscosity(ViscosityForm::Cleary, &pair, h, 0.01 * h * h), 0.0);
        assert_eq!(cleary_viscosity(ViscosityForm::Printed, &pair, h, 0.0), 0.0);
        // one inviscid side: the harmonic-type mean is zero as well
        pair.nu_j = 1e-6;
        assert_eq!(cleary_viscosity(ViscosityForm::Cleary, &pair, h, 0.01 * h * h), 0.0);
    }

    #[test]
    fn printed_form_uses_h_times_r() {
        let pair = ViscousPair { nu_i: 1e-6, nu_j: 1e-6, rho_i: 1000.0, rho_j: 1000.0, v_dot_r: 2e-3, r2: 1e-4 };
        let h = 0.013;
        let pi = cleary_viscosity(ViscosityForm::Printed, &pair, h, 0.0);
        let expect = -8.0 * 1e-6 / 1000.0 * 2e-3 / (h * 1e-2);
        assert!((pi - expect).abs() < 1e-12 * expect.abs());
    }

    /// Viscous acceleration of v = (z², 0) at the origin of a lattice: the
    /// continuum limit of the Cleary/Morris term is ν∇²v_x = 2ν (v is
    /// divergence-free). It converges as h/Δx grows (3% at h = 4Δx, the η² bias
    /// remains); at the paper's h = 1.3Δx the lattice gives ≈ 0.80 of it — a
    /// measured property of the resolution, asserted here so a change shows.
    /// A linear profile gives exactly zero.
    #[test]
    fn laplacian_of_quadratic_velocity() {
        for (hf, lo, hi) in [(4.0f64, 0.97, 1.0), (1.3, 0.79, 0.81)] {
            let dx = 0.002;
            let h = hf * dx;
            let eta2 = 0.01 * h * h;
            let (nu, rho) = (1e-3, 1000.0);
            let m = rho * dx * dx;
            let n = (2.0 * hf).ceil() as i64 + 1;
            let (mut a_lin, mut a_quad) = (0.0, 0.0);
            for i in -n..=n {
                for j in -n..=n {
                    if i == 0 && j == 0 {
                        continue;
                    }
                    let (xj, zj) = (i as f64 * dx, j as f64 * dx);
                    let (rx, rz) = (-xj, -zj);
                    let r2 = rx * rx + rz * rz;
                    let f = Wendland::grad_factor(r2.sqrt(), h);
                    for (k, vj) in [(0, zj), (1, zj * zj)] {
                        let vx_ij = 0.0 - vj; // v_i = 0 at the origin for both profiles
                        let pair = ViscousPair { nu_i: nu, nu_j: nu, rho_i: rho, rho_j: rho, v_dot_r: vx_ij * rx, r2 };
                        let pi = cleary_viscosity(ViscosityForm::Cleary, &pair, h, eta2);
                        let ax = -m * pi * f * rx;
                        if k == 0 {
                            a_lin += ax
                        } else {
                            a_quad += ax
                        }
                    }
                }
            }
            assert!(a_lin.abs() < 1e-12, "{a_lin}");
            let ratio = a_quad / (2.0 * nu);
            assert!(ratio > lo && ratio < hi, "h/dx = {hf}: {ratio}");
        }
    }

    #[test]
    fn artificial_viscosity_only_for_approach() {
        let mut pair = ViscousPair { nu_i: 0.0, nu_j: 0.0, rho_i: 1000.0, rho_j: 1000.0, v_dot_r: 1e-3, r2: 1e-4 };
        assert_eq!(artificial_viscosity(0.1, 20.0, 1000.0, &pair, 0.013, 1e-6), 0.0);
        pair.v_dot_r = -1e-3;
        assert!(artificial_viscosity(0.1, 20.0, 1000.0, &pair, 0.013, 1e-6) > 0.0);
        assert_eq!(artificial_viscosity(0.0, 20.0, 1000.0, &pair, 0.013, 1e-6), 0.0);
    }
}
