//! Monaghan's (2000) artificial stress against the tensile instability (J. Comput.
//! Phys. 159:290, eqs. 4.5–4.7 in the fluid form of Gray, Monaghan & Swift 2001),
//! an option beyond Zamanipour et al. (2017) (`numerics.artificial_stress` = ε,
//! 0 by default): where a particle's pressure is negative, a short-range repulsion
//! is added to the momentum equation,
//! `dv_i/dt −= Σ_j m_j (R_i + R_j) f_ij^n ∇_iW_ij`, `R_i = ε max(−p_i, 0)/ρ_i²`,
//! `f_ij = W(r_ij)/W(Δx)`, n = 4 (Monaghan's exponent; ε ≈ 0.2 in his tests),
//! over every fluid neighbour (not the walls). At p ≥ 0 it is exactly zero.

use crate::kernel::Wendland;
use crate::params::SolverParams;
use crate::physics::pair::{Fields, Own, Pair, PairTerm, Sums};

/// Monaghan's exponent n of f_ij^n.
pub const EXPONENT: i32 = 4;

/// R_i = ε max(−p, 0)/ρ² [Pa/(kg/m³)²] of one particle.
#[inline(always)]
pub fn stress(epsilon: f64, p: f64, rho: f64) -> f64 {
    epsilon * (-p).max(0.0) / (rho * rho)
}

/// The artificial-stress term of a scheme's pass list.
#[derive(Debug, Clone, Copy)]
pub struct ArtificialStress {
    /// ε [-].
    pub epsilon: f64,
    /// h [m].
    pub h: f64,
    /// 1/W(Δx) [m²].
    pub inv_w_dx: f64,
}

impl ArtificialStress {
    /// The term, or None when ε = 0.
    pub fn from_params(params: &SolverParams) -> Option<Self> {
        (params.artificial_stress != 0.0).then(|| Self {
            epsilon: params.artificial_stress,
            h: params.h,
            inv_w_dx: 1.0 / Wendland::w(params.dx, params.h),
        })
    }

    /// (R_i + R_j) f_ij^n [Pa/(kg/m³)²] of a pair at |r_ij| = r [m].
    #[inline(always)]
    pub fn bracket(&self, r: f64, p_i: f64, rho_i: f64, p_j: f64, rho_j: f64) -> f64 {
        let f = Wendland::w(r, self.h) * self.inv_w_dx;
        (stress(self.epsilon, p_i, rho_i) + stress(self.epsilon, p_j, rho_j)) * f.powi(EXPONENT)
    }
}

impl PairTerm for ArtificialStress {
    #[inline(always)]
    fn add(&self, i: &Own, j: &Pair, _: &Fields, s: &mut Sums) {
        // F = 0 outside the support, so the skin's entries add exact zeros
        let b = j.m * self.bracket(j.r2.sqrt(), i.p, i.rho, j.p, j.rho);
        s.ax -= b * j.gx;
        s.az -= b * j.gz;
    }

    fn describe(&self, out: &mut Vec<String>) {
        out.push(format!("artificial stress (Monaghan 2000), R = ε max(−p, 0)/ρ², f = W(r)/W(Δx), n = {EXPONENT}, ε = {}", self.epsilon));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term() -> ArtificialStress {
        let (dx, h) = (0.01, 0.013);
        ArtificialStress { epsilon: 0.2, h, inv_w_dx: 1.0 / Wendland::w(dx, h) }
    }

    #[test]
    fn only_negative_pressure_is_stressed() {
        let t = term();
        assert_eq!(t.bracket(0.01, 100.0, 1000.0, 50.0, 1000.0), 0.0);
        // at r = Δx, f = 1: R_i + R_j = 0.2·(500 + 0)/1000²
        let b = t.bracket(0.01, -500.0, 1000.0, 20.0, 1000.0);
        assert!((b - 0.2 * 500.0 / 1e6).abs() < 1e-18, "{b}");
        // it falls off as W⁴: at r = 1.5 Δx far below its value at Δx
        let far = t.bracket(0.015, -500.0, 1000.0, 20.0, 1000.0);
        let ratio = (Wendland::w(0.015, 0.013) / Wendland::w(0.01, 0.013)).powi(4);
        assert!((far / b - ratio).abs() < 1e-12 && ratio < 0.2, "{ratio}");
    }

    #[test]
    fn it_repels_a_pair_under_tension() {
        // i right of j, both at −500 Pa: the term pushes i further right
        let t = term();
        let (rx, rz) = (0.01, 0.0);
        let f = Wendland::grad_factor(0.01, t.h);
        let pair = Pair { j: 1, rx, rz, r2: rx * rx, f, gx: f * rx, gz: 0.0, vx: 0.0, vz: 0.0, v_dot_grad: 0.0, v_dot_r: 0.0, rho: 1000.0, p: -500.0, m: 0.1, phase: 0, same: true };
        let own = Own { i: 0, x: 0.01, z: 0.0, vx: 0.0, vz: 0.0, rho: 1000.0, p: -500.0, m: 0.1, c: 20.0, phase: 0 };
        let particles = crate::particles::Particles::default();
        let fields = Fields { p: &particles, volume: &[], sound: &[], conc_norm: &[], interface: None, density_gradient: &[] };
        let mut s = Sums::default();
        t.add(&own, &pair, &fields, &mut s);
        assert!(s.ax > 0.0 && s.az == 0.0, "{s:?}");
    }
}
