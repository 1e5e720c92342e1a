//! Normalised 2D Wendland C2 kernel, Zamanipour et al. (2017) eq. (25).
//!
//! The paper prints `W = κ/h^ν (1+2q)(2−q)^4` with κ_2D = 7/(4π); with `(2−q)^4`
//! that integrates to 16, not 1 (FORMULATION §1). We implement the normalised form
//!
//! `W(r, h) = 7/(4πh²) · (1 − q/2)^4 · (1 + 2q)`,  `q = r/h < 2`,
//!
//! whose gradient is `∇_i W_ij = F(r_ij) · r_ij` with
//! `F(r) = −35/(4πh⁴) · (1 − q/2)^3` (no division by `r`, so it is finite at r = 0).
//! The unit tests check ∫W dA = 1, ∫∇W dA = 0 and ∫x ⊗ ∇W dA = −I on a lattice.

use std::f64::consts::PI;

/// Support radius in units of h.
pub const SUPPORT: f64 = 2.0;

/// Zero-sized Wendland C2 kernel (2D).
#[derive(Debug, Clone, Copy, Default)]
pub struct Wendland;

impl Wendland {
    /// Kernel value W(r, h) [1/m²].
    #[inline(always)]
    pub fn w(r: f64, h: f64) -> f64 {
        let q = r / h;
        if q >= SUPPORT {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a2 = a * a;
        7.0 / (4.0 * PI * h * h) * a2 * a2 * (1.0 + 2.0 * q)
    }

    /// Kernel value at r = 0 [1/m²].
    #[inline(always)]
    pub fn w0(h: f64) -> f64 {
        7.0 / (4.0 * PI * h * h)
    }

    /// Gradient factor F(r, h) [1/m⁴] such that ∇_i W_ij = F · (r_i − r_j).
    #[inline(always)]
    pub fn grad_factor(r: f64, h: f64) -> f64 {
        GradFactor::new(h).at(r)
    }

    /// dW/dr [1/m³].
    #[inline(always)]
    pub fn dw_dr(r: f64, h: f64) -> f64 {
        Self::grad_factor(r, h) * r
    }
}

/// F(r, h) of [`Wendland::grad_factor`] at a fixed h, its prefactor −35/(4πh⁴)
/// computed once (bit-identical: the same operations in the same order).
#[derive(Debug, Clone, Copy)]
pub struct GradFactor {
    h: f64,
    prefactor: f64,
}

impl GradFactor {
    #[inline(always)]
    pub fn new(h: f64) -> Self {
        let h2 = h * h;
        Self { h, prefactor: -35.0 / (4.0 * PI * h2 * h2) }
    }

    /// F(r) [1/m⁴]; zero (−0.0) for q ≥ 2, without a branch.
    #[inline(always)]
    pub fn at(&self, r: f64) -> f64 {
        let q = r / self.h;
        let a = (1.0 - 0.5 * q).max(0.0);
        self.prefactor * a * a * a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lattice sums over the support of a particle at the origin, with a lattice
    /// offset so the origin is not a lattice point (a generic position).
    fn lattice_moments(h: f64, dx: f64, off: (f64, f64)) -> ([f64; 1], [f64; 2], [[f64; 4]; 1]) {
        let n = (3.0 * h / dx).ceil() as i64;
        let (mut s, mut gx, mut gz) = (0.0, 0.0, 0.0);
        let mut m = [0.0; 4];
        let v = dx * dx;
        for i in -n..=n {
            for j in -n..=n {
                // position of neighbour j relative to i: r_ij = r_i - r_j = -(xj)
                let xj = i as f64 * dx + off.0;
                let zj = j as f64 * dx + off.1;
                let r = (xj * xj + zj * zj).sqrt();
                s += v * Wendland::w(r, h);
                let f = Wendland::grad_factor(r, h);
                let (rx, rz) = (-xj, -zj);
                gx += v * f * rx;
                gz += v * f * rz;
                // ∫ (x_j - x_i) ⊗ ∇_i W_ij dV_j = -I ... using ∇_j W = -∇_i W:
                // Σ V_j (r_j - r_i) ⊗ ∇_i W_ij  → +I? We check the standard
                // ∫ x ⊗ ∇W(x) dx = −I, with x = r_j − r_i and ∇W(x) = ∇_j W_ij = −∇_i W_ij.
                let (gjx, gjz) = (-f * rx, -f * rz);
                m[0] += v * xj * gjx;
                m[1] += v * xj * gjz;
                m[2] += v * zj * gjx;
                m[3] += v * zj * gjz;
            }
        }
        ([s], [gx, gz], [m])
    }

    /// The moment conditions hold to 1e-3 on a lattice that resolves the kernel
    /// (h = 3Δx). At the paper's h = 1.3Δx the lattice quadrature itself is only
    /// ~1% accurate for ∫W (a property of the particle spacing, not of the kernel);
    /// ∫∇W vanishes by symmetry for a particle on the lattice; at an off-lattice
    /// position it does only once the lattice resolves the kernel.
    #[test]
    fn moments_on_lattice() {
        let dx = 0.01;
        let on = [(0.0, 0.0)];
        let both = [(0.0, 0.0), (0.37 * dx, 0.11 * dx)];
        for (hf, tol_w, tol_m, offsets) in [(3.0, 1e-3, 1e-3, &both[..]), (1.3, 1.2e-2, 3e-2, &on[..])] {
            let h = hf * dx;
            for &off in offsets {
                let (s, g, m) = lattice_moments(h, dx, off);
                assert!((s[0] - 1.0).abs() < tol_w, "h/dx={hf}: ∫W = {}", s[0]);
                assert!(g[0].abs() * h < 1e-3 && g[1].abs() * h < 1e-3, "h/dx={hf}: ∫∇W = {g:?}");
                let m = m[0];
                assert!((m[0] + 1.0).abs() < tol_m, "h/dx={hf}: xx {}", m[0]);
                assert!((m[3] + 1.0).abs() < tol_m, "h/dx={hf}: zz {}", m[3]);
                assert!(m[1].abs() < tol_m && m[2].abs() < tol_m, "h/dx={hf}: off-diagonal {m:?}");
            }
        }
    }

    #[test]
    fn continuous_integral_is_one() {
        // radial quadrature ∫0^2h 2πr W dr
        let h = 0.7;
        let n = 20000;
        let dr = 2.0 * h / n as f64;
        let s: f64 = (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                2.0 * PI * r * Wendland::w(r, h) * dr
            })
            .sum();
        assert!((s - 1.0).abs() < 1e-8, "{s}");
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let h = 0.013;
        for &r in &[0.001, 0.005, 0.012, 0.02, 0.025] {
            let e = 1e-7;
            let fd = (Wendland::w(r + e, h) - Wendland::w(r - e, h)) / (2.0 * e);
            let an = Wendland::dw_dr(r, h);
            assert!((fd - an).abs() <= 1e-5 * an.abs().max(1.0), "r={r}: {fd} vs {an}");
        }
        assert_eq!(Wendland::w(2.0 * h, h), 0.0);
        assert_eq!(Wendland::grad_factor(2.0 * h, h), 0.0);
        assert_eq!(Wendland::w(0.0, h), Wendland::w0(h));
    }
}
