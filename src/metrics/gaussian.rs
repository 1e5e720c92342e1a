//! Analytical solutions for a Gaussian of solute (Zamanipour et al. 2017,
//! eqs. (30)–(32); FORMULATION §4–5) and the field measures the concentration
//! analyses share. A Gaussian of peak A and width² 4D·t_0 at t = 0:
//! - exact 2D pure diffusion: C = A·t_0/(t + t_0)·exp(−r²/(4D(t + t_0)));
//! - the paper's (31): C = c_0/√(t + t_0)·exp(−r²/(4D(t + t_0))), c_0 = A√t_0
//!   (the 1D decay rate; with A = 1 and t_0 = 1 s, c_0 = 1 kg s^½/m³ as printed),
//!   its centre moving up at the rise velocity V of (32).

use crate::particles::Particles;

/// A diffusing Gaussian: peak A [kg/m³] at t = 0, age t_0 [s], D [m²/s], centre
/// (x_0, z_0) [m] at t = 0, rising at V [m/s] (0 for pure diffusion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffusingGaussian {
    pub amplitude: f64,
    pub t0: f64,
    pub d: f64,
    pub cx: f64,
    pub cz: f64,
    pub rise: f64,
}

impl DiffusingGaussian {
    /// exp(−r²/(4D(t+t_0))) about the (moving) centre.
    fn shape(&self, t: f64, x: f64, z: f64) -> f64 {
        let r2 = (x - self.cx).powi(2) + (z - self.cz - self.rise * t).powi(2);
        (-r2 / (4.0 * self.d * (t + self.t0))).exp()
    }
    /// The exact 2D solution of pure diffusion [kg/m³].
    pub fn exact_2d(&self, t: f64, x: f64, z: f64) -> f64 {
        self.amplitude * self.t0 / (t + self.t0) * self.shape(t, x, z)
    }
    /// The paper's analytical form (31) [kg/m³].
    pub fn paper_31(&self, t: f64, x: f64, z: f64) -> f64 {
        self.amplitude * (self.t0 / (t + self.t0)).sqrt() * self.shape(t, x, z)
    }
}

/// The rise velocity (32), V = ½√(g r (ρ_l − ρ_g)/ρ_l) [m/s].
pub fn rise_velocity_32(g: f64, r: f64, rho_l: f64, rho_g: f64) -> f64 {
    0.5 * (g * r * (rho_l - rho_g) / rho_l).sqrt()
}

/// Volume m_i/ρ_i [m²] of fluid particle i.
pub fn volume(p: &Particles, i: usize) -> f64 {
    p.mass[i] / p.rho[i]
}

/// Σ C_i V_i [kg/m] and the second moment Σ C V r² / Σ C V [m²] about (cx, cz).
pub fn solute_and_moment(p: &Particles, centre: (f64, f64)) -> (f64, f64) {
    let (mut s, mut m) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        let cv = p.conc[i] * volume(p, i);
        s += cv;
        m += cv * ((p.x[i] - centre.0).powi(2) + (p.z[i] - centre.1).powi(2));
    }
    (s, m / s)
}

/// The solute's total and moments over the fluid particles: Σ C V [kg/m], the
/// centroid (x̄, z̄) = Σ C V (x, z)/Σ C V [m] and the spreads σ_x, σ_z [m] (the
/// C V-weighted standard deviations about it). A Gaussian diffusing as in (31)
/// with its centre carried rigidly keeps σ_x = σ_z = √(2D(t + t_0)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoluteMoments {
    pub total: f64,
    pub x: f64,
    pub z: f64,
    pub spread_x: f64,
    pub spread_z: f64,
}

/// [`SoluteMoments`] of the fluid particles (two passes: centroid, then spreads).
pub fn solute_moments(p: &Particles) -> SoluteMoments {
    let (mut s, mut sx, mut sz) = (0.0, 0.0, 0.0);
    for i in 0..p.n_fluid {
        let cv = p.conc[i] * volume(p, i);
        s += cv;
        sx += cv * p.x[i];
        sz += cv * p.z[i];
    }
    let (x, z) = (sx / s, sz / s);
    let (mut vx, mut vz) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        let cv = p.conc[i] * volume(p, i);
        vx += cv * (p.x[i] - x).powi(2);
        vz += cv * (p.z[i] - z).powi(2);
    }
    SoluteMoments { total: s, x, z, spread_x: (vx / s).sqrt(), spread_z: (vz / s).sqrt() }
}

/// Relative L2 error sqrt(Σ V (C − C_ref)² / Σ V C_ref²) [-] and the largest
/// |C − C_ref| [kg/m³] over the given particles.
pub fn errors(pairs: impl Iterator<Item = (f64, f64, f64)>) -> (f64, f64) {
    let (mut num, mut den, mut max) = (0.0, 0.0, 0.0f64);
    for (v, c, c_ref) in pairs {
        num += v * (c - c_ref).powi(2);
        den += v * c_ref * c_ref;
        max = max.max((c - c_ref).abs());
    }
    ((num / den).sqrt(), max)
}

/// (min, max) of C over the fluid particles [kg/m³].
pub fn extrema(p: &Particles) -> (f64, f64) {
    p.conc[..p.n_fluid].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| (a.min(c), b.max(c)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::colour::test_lattice;

    #[test]
    fn moments_recover_the_sampled_gaussians_centre_and_width() {
        // width² 4 D t_0 = 4e-3 m², so σ = √(2 D t_0) = 0.0447 m, on a lattice of 0.005 m out to 6σ
        // centred on the lattice's middle (108 cells of 0.005 m a side)
        let (dx, n) = (0.005, 108);
        let g = DiffusingGaussian { amplitude: 1.0, t0: 1.0, d: 1e-3, cx: 0.27, cz: 0.27, rise: 0.0 };
        let mut p = test_lattice(dx, n, |_, _| false);
        for i in 0..p.n_fluid {
            p.conc[i] = g.exact_2d(0.0, p.x[i], p.z[i]);
        }
        let m = solute_moments(&p);
        let sigma = (2.0 * g.d * g.t0).sqrt();
        assert!((m.x - g.cx).abs() < 1e-12 && (m.z - g.cz).abs() < 1e-12, "{m:?}");
        // the midpoint rule on a smooth, decayed integrand: relative error far below 1e-6
        assert!((m.spread_x / sigma - 1.0).abs() < 1e-6 && (m.spread_z / sigma - 1.0).abs() < 1e-6, "{m:?} against {sigma}");
        // the lattice's particles have unit volume, so Σ C V dx² is the integral
        assert!((m.total * dx * dx / (std::f64::consts::PI * 4.0 * g.d * g.t0) - 1.0).abs() < 1e-6, "{m:?}");
    }
    #[test]
    fn forms_agree_at_t0_and_decay_as_stated() {
        let g = DiffusingGaussian { amplitude: 1.0, t0: 1.0, d: 1e-3, cx: 0.0, cz: 0.0, rise: 0.0 };
        assert_eq!(g.exact_2d(0.0, 0.0, 0.0), 1.0);
        assert_eq!(g.paper_31(0.0, 0.0, 0.0), 1.0);
        assert!((g.exact_2d(1.0, 0.0, 0.0) - 0.5).abs() < 1e-15);
        assert!((g.paper_31(1.0, 0.0, 0.0) - 0.5f64.sqrt()).abs() < 1e-15);
        assert!((rise_velocity_32(9.81, 0.2, 1000.0, 1.2) - 0.5 * (9.81f64 * 0.2 * 0.9988).sqrt()).abs() < 1e-12);
    }
}
