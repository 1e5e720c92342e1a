//! Repulsive wall force (Monaghan & Kos 1999, as modified by Rogers, Dalrymple &
//! Stansby 2009) in the form SPHysics2D v2.2 runs it (`monaghanBC_2D.f`, the
//! paper's base code); FORMULATION §2 and its 2026-12-15 correction. A fluid
//! particle i near boundary particle k gets the acceleration
//!
//! `f_ik = n_k · R(ψ) · P(ξ) · ε(z, u⊥)`, `R(ψ) = A q^{−1/2} (1 − q)`, q = ψ/(2h) < 1,
//!
//! with ψ = (r_i − r_k)·n_k and ξ = (r_i − r_k)·t_k. Where SPHysics2D and the
//! paper's words differ, SPHysics2D is followed:
//!
//! 1. A = 0.01 (s c_i)²/h with c_i = c_0(ρ_i/ρ_0)^((γ−1)/2) the particle's *current*
//!    sound speed and s = 10√(g h_0)/c_0,water (SPHysics2D's 1/β_coef, β_coef =
//!    coef/10): the strength is that of c_0 = 10√(g h_0) whatever sound speed the
//!    case chooses, so A ≈ g h_0/h on water at rest. The air's A keeps its ratio
//!    (c_air/c_water)² to the water's.
//! 2. When i moves away from the wall (u⊥ = v_i·n_k > 0), A is lowered by s c_i u⊥/h:
//!    the rebound is damped (the force turns attractive above u⊥ = 0.01 s c_i).
//! 3. ε(u⊥) = 40|u⊥|/c_0,water for an approaching particle (capped at 1), 0 when it
//!    moves away.
//! 4. ε(z) is evaluated at the *boundary* particle's height z_k: with
//!    e = (z_0 − z_k)/h_0, ε = 1 where e > 0.98 (the floor), 0.02 where the fluid
//!    particle is above the still-water level z_0, else 0.02 + e. SPHysics2D takes
//!    |1 − z_k/h_SWL|, which is 1 again on a lid 2h_0 above its floor; here a boundary
//!    particle above z_0 gives the floor value 0.02 (a closed two-phase tank's lid
//!    must not press its air down with the floor's strength). SPHysics2D's dynamic
//!    head of a moving boundary is left out: our walls do not move.
//!
//! The strength's calibration is ours: SPHysics2D's 0.01 makes the initial
//! lattice's rows in front of a floor carry B = 1.88 (square lattice, h = 1.3Δx)
//! or 1.42 (staggered) times the hydrostatic load ρ_0 g h_0, so a resting column is
//! launched at t = 0 (the walls issue). [`Balanced`](crate::params::WallStrength::Balanced) (default)
//! multiplies the static part of A by κ = 1/B ([`balanced_calibration`], for the
//! first row as high above the floor as the case places it), leaving
//! the rebound's damping s c u⊥/h as SPHysics2D has it; [`Sphysics`](crate::params::WallStrength::Sphysics)
//! keeps κ = 1. On SPHysics2D's Case 1 (`dam_break_sphysics.toml`) κ = 1 reproduces
//! SPHysics2D's own run (floor force 1.51 Mg at t = 0, front error 0.22 against
//! Koshizuka & Oka); the numbers of the balanced form are in `reports/`.
//!
//! P(ξ) is [`WallTangential::Partition`] ½(1 + cos(πξ/Δb)) (SPHysics2D's, default)
//! or the printed [`WallTangential::Printed`] ½(1 + cos(2πξ/Δb)), both for |ξ| < Δb.
//! A particle that has reached or crossed the wall line (ψ ≤ 0) is treated as at
//! q = `Q_MIN`, so the force stays finite and points back into the fluid
//! (SPHysics2D gives it no force at all and loses it through the wall).

use crate::params::{Lattice, SolverParams, WallParams, WallTangential};
use crate::physics::pair::{Fields, Own, Sums, WallTerm};
use std::f64::consts::PI;

/// Smallest q = ψ/(2h) used in R(ψ), to keep the force finite at the wall line.
pub const Q_MIN: f64 = 0.01;
/// Prefactor of A = 0.01 c²/h (Rogers et al. 2009).
pub const A_FACTOR: f64 = 0.01;
/// ε(z) floor above the still-water level.
pub const EPS_Z_FLOOR: f64 = 0.02;
/// Velocity factor in ε(u⊥) (SPHysics2D: 40).
pub const EPS_U_FACTOR: f64 = 40.0;
/// SPHysics2D's reference coefficient of the sound speed, c_0 = 10√(g h_0), at
/// which the wall strength is calibrated.
pub const REFERENCE_SPEED_COEFFICIENT: f64 = 10.0;

/// The fluid particle's side of a wall interaction.
#[derive(Debug, Clone, Copy)]
pub struct WallContact {
    /// r_i − r_k [m].
    pub rx: f64,
    pub rz: f64,
    /// Wall normal n_k (unit, into the fluid).
    pub nx: f64,
    pub nz: f64,
    /// Fluid velocity v_i [m/s].
    pub vx: f64,
    pub vz: f64,
    /// Fluid particle height z_i [m].
    pub z: f64,
    /// Boundary particle height z_k [m] (enters ε(z)).
    pub z_wall: f64,
    /// Current sound speed c_i of the particle [m/s] (enters A).
    pub c: f64,
    /// Reference sound speed [m/s] of ε(u⊥): the water's c_0 (SPHysics' single c_0).
    pub c_ref: f64,
}

/// s = 10√(g h_0)/c_0,water [-]: SPHysics2D's 1/β_coef.
pub fn speed_scale(gravity: f64, depth: f64, c0_water: f64) -> f64 {
    REFERENCE_SPEED_COEFFICIENT * (gravity * depth).sqrt() / c0_water
}

/// κ = 1/B [-] of the balanced strength: B = (1/h) Σ_rows (λ_row/ρ_0) R(ψ_row)/A is
/// the load, in units of ρ_0 g h_0, that the rows of the initial lattice in front
/// of a straight wall (first row `gap` from it, `case::floor_gap`; λ_row the row's
/// mass per unit length) receive from A = g h_0/h, the strength at rest at s = 1.
/// Square lattice: rows every Δx of λ = ρ_0Δx; staggered: rows every Δx/2 of
/// λ = ½ρ_0Δx. With the first row at Δx/2 (the lattice's own placement) and
/// h = 1.3Δx, B = 1.88 and 1.42: SPHysics2D's calibration pushes a resting column
/// up with that multiple of its weight. At 1.0Δx (SPHysics2D's generator) B = 0.97.
pub fn balanced_calibration(lattice: Lattice, dx: f64, h: f64, gap: f64) -> f64 {
    let (pitch, share) = match lattice {
        // the hexagonal lattice is refused with repulsive walls (case::validate);
        // its rows, Δx·0.93 apart, would take the square lattice's figure
        Lattice::Square | Lattice::Hexagonal => (dx, 1.0),
        Lattice::Staggered => (0.5 * dx, 0.5),
    };
    let mut b = 0.0;
    let mut psi = gap;
    while psi < 2.0 * h {
        b += share * dx * repulsion_shape(psi, h) / h;
        psi += pitch;
    }
    1.0 / b
}

/// A [m/s²]: κ·0.01(s c)²/h, lowered by s c u⊥/h when the particle moves away
/// (u⊥ > 0; the damping is not calibrated: κ sets the static load only).
#[inline(always)]
pub fn strength(c: f64, u_perp: f64, scale: f64, calibration: f64, h: f64) -> f64 {
    let sc = scale * c;
    let a = calibration * A_FACTOR * sc * sc;
    if u_perp > 0.0 {
        (a - sc * u_perp) / h
    } else {
        a / h
    }
}

/// R(ψ)/A [-], zero for ψ ≥ 2h.
#[inline(always)]
pub fn repulsion_shape(psi: f64, h: f64) -> f64 {
    let q = psi / (2.0 * h);
    if q >= 1.0 {
        return 0.0;
    }
    let q = q.max(Q_MIN);
    (1.0 - q) / q.sqrt()
}

/// P(ξ), zero for |ξ| ≥ Δb.
#[inline(always)]
pub fn tangential_weight(xi: f64, db: f64, form: WallTangential) -> f64 {
    let s = xi.abs() / db;
    if s >= 1.0 {
        return 0.0;
    }
    let arg = match form {
        WallTangential::Partition => PI * s,
        WallTangential::Printed => 2.0 * PI * s,
    };
    0.5 * (1.0 + arg.cos())
}

/// ε(z) [-] of a fluid particle at height `z` near a boundary particle at `z_wall`.
#[inline(always)]
pub fn depth_factor(z: f64, z_wall: f64, z0: f64, h0: f64) -> f64 {
    let e = (z0 - z_wall) / h0;
    if e > 1.0 - EPS_Z_FLOOR {
        1.0
    } else if z > z0 || e <= 0.0 {
        EPS_Z_FLOOR
    } else {
        EPS_Z_FLOOR + e
    }
}

/// ε(u⊥) [-]; `u_perp` = v_i·n_k.
#[inline(always)]
pub fn velocity_factor(u_perp: f64, c_ref: f64) -> f64 {
    if u_perp > 0.0 {
        return 0.0;
    }
    (EPS_U_FACTOR * u_perp.abs() / c_ref).min(1.0)
}

/// Acceleration (x, z) [m/s²] on the fluid particle from one boundary particle.
#[inline(always)]
pub fn wall_acceleration(c: &WallContact, wall: &WallParams, h: f64) -> (f64, f64) {
    let psi = c.rx * c.nx + c.rz * c.nz;
    // tangent t = (n_z, −n_x)
    let xi = c.rx * c.nz - c.rz * c.nx;
    if psi >= 2.0 * h || xi.abs() >= wall.spacing {
        return (0.0, 0.0);
    }
    let u_perp = c.vx * c.nx + c.vz * c.nz;
    let a = strength(c.c, u_perp, wall.speed_scale, wall.calibration, h);
    let p = tangential_weight(xi, wall.spacing, wall.tangential);
    let eps = depth_factor(c.z, c.z_wall, wall.still_water_level, wall.still_water_depth) + velocity_factor(u_perp, c.c_ref);
    let f = a * repulsion_shape(psi, h) * p * eps;
    (f * c.nx, f * c.nz)
}

/// The repulsive walls of a scheme's pass list.
#[derive(Debug, Clone, Copy)]
pub struct RepulsiveWalls {
    pub wall: WallParams,
    /// h [m].
    pub h: f64,
    /// The water's c_0 [m/s], ε(u⊥)'s reference.
    pub c_ref: f64,
}

impl RepulsiveWalls {
    pub fn new(params: &SolverParams) -> Self {
        Self { wall: params.wall, h: params.h, c_ref: params.phases[0].c0 }
    }

    /// What the walls are, for a scheme's description.
    pub fn describe(&self) -> String {
        format!(
            "repulsive walls (Monaghan & Kos 1999, Rogers et al. 2009; FORMULATION §2), Δb = {} m, strength scale s = {}, calibration κ = {}",
            self.wall.spacing, self.wall.speed_scale, self.wall.calibration
        )
    }
}

impl WallTerm for RepulsiveWalls {
    #[inline(always)]
    fn add(&self, i: &Own, walls: &[u32], f: &Fields, s: &mut Sums) {
        let p = f.p;
        for &k in walls {
            let k = k as usize;
            let c = WallContact { rx: i.x - p.x[k], rz: i.z - p.z[k], nx: p.nx[k], nz: p.nz[k], vx: i.vx, vz: i.vz, z: i.z, z_wall: p.z[k], c: i.c, c_ref: self.c_ref };
            let (wx, wz) = wall_acceleration(&c, &self.wall, self.h);
            s.ax += wx;
            s.az += wz;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(form: WallTangential) -> WallParams {
        WallParams { spacing: 0.02, still_water_level: 0.5, still_water_depth: 0.5, tangential: form, speed_scale: 1.0, calibration: 1.0 }
    }

    #[test]
    fn partition_weights_sum_to_one_along_a_wall() {
        let db = 0.02;
        for k in 0..=20 {
            let xi = k as f64 / 20.0 * db;
            let s: f64 = (-3..=3)
                .map(|m| tangential_weight(xi - m as f64 * db, db, WallTangential::Partition))
                .sum();
            assert!((s - 1.0).abs() < 1e-12, "ξ={xi}: {s}");
        }
        // The printed form vanishes midway between two boundary particles.
        let s: f64 = (-3..=3)
            .map(|m| tangential_weight(0.5 * db - m as f64 * db, db, WallTangential::Printed))
            .sum();
        assert!(s.abs() < 1e-12, "{s}");
    }

    #[test]
    fn repulsion_decays_to_zero_at_2h_and_is_finite_at_wall() {
        let h = 0.026;
        assert_eq!(repulsion_shape(2.0 * h, h), 0.0);
        assert!(repulsion_shape(1.999 * h, h) < 1e-2 * repulsion_shape(0.5 * h, h));
        assert!(repulsion_shape(0.0, h).is_finite());
        assert_eq!(repulsion_shape(-0.01, h), repulsion_shape(0.0, h));
        assert!(repulsion_shape(0.1 * h, h) > repulsion_shape(0.5 * h, h));
    }

    #[test]
    fn strength_is_sphysics_at_reference_speed_and_damps_a_rebound() {
        let (g, h0, h): (f64, f64, f64) = (9.81, 2.0, 0.039);
        // PySPH's c_0 = 10√(2gH) at H = 2 m is √2 × SPHysics2D's 10√(g h_0): s = 1/√2
        let c0 = 10.0 * (2.0 * g * h0).sqrt();
        let s = speed_scale(g, h0, c0);
        assert!((s - 0.5f64.sqrt()).abs() < 1e-12);
        // at rest A = 0.01 (10√(g h_0))²/h = g h_0/h, whatever c_0 the case chose
        assert!((strength(c0, 0.0, s, 1.0, h) - g * h0 / h).abs() < 1e-9);
        assert_eq!(strength(c0, -0.5, s, 1.0, h), strength(c0, 0.0, s, 1.0, h));
        // moving away: lowered by s c u⊥/h, attractive above u⊥ = 0.01 s c
        let u = 0.1;
        assert!((strength(c0, u, s, 1.0, h) - (g * h0 - s * c0 * u) / h).abs() < 1e-9);
        assert!(strength(c0, 0.011 * s * c0, s, 1.0, h) < 0.0);
    }

    #[test]
    fn balanced_calibration_matches_the_lattice_sums() {
        let (dx, h) = (0.03, 1.3 * 0.03);
        // B at h = 1.3Δx: 1.877 (square), 1.421 (staggered, h = 1.301Δx as SPHysics2D's 0.92√2)
        let square = 1.0 / balanced_calibration(Lattice::Square, dx, h, 0.5 * dx);
        assert!((square - 1.877).abs() < 2e-3, "{square}");
        let stag = 1.0 / balanced_calibration(Lattice::Staggered, dx, 1.301076 * dx, 0.5 * dx);
        assert!((stag - 1.421).abs() < 2e-3, "{stag}");
        // the load on a resting floor, summed row by row, is then exactly ρ_0 g h_0,
        // with the first row at Δx/2 and at SPHysics2D's 1.0 Δx
        let (g, h0, rho0) = (9.81, 0.5, 1000.0);
        for first in [0.5, 1.0] {
            let a = balanced_calibration(Lattice::Square, dx, h, first * dx) * g * h0 / h;
            let load: f64 = (0..4).map(|k| rho0 * dx * a * repulsion_shape((k as f64 + first) * dx, h)).sum();
            assert!((load / (rho0 * g * h0) - 1.0).abs() < 1e-12, "first row at {first} Δx: {load}");
        }
        // SPHysics2D's generator's lattice is nearly balanced by its own calibration
        let raised = 1.0 / balanced_calibration(Lattice::Square, dx, h, dx);
        assert!((raised - 0.965).abs() < 2e-3, "{raised}");
    }

    #[test]
    fn epsilon_factors() {
        let (z0, h0) = (0.5, 0.5);
        // the floor (boundary particle at the bottom, z_0 − z_k = h_0): 1 for any fluid height
        assert_eq!(depth_factor(0.01, 0.0, z0, h0), 1.0);
        assert_eq!(depth_factor(0.6, 0.0, z0, h0), 1.0);
        // a side wall's particle halfway down: 0.02 + ½ below the level, 0.02 above it
        assert!((depth_factor(0.24, 0.25, z0, h0) - 0.52).abs() < 1e-12);
        assert_eq!(depth_factor(0.51, 0.25, z0, h0), EPS_Z_FLOOR);
        // a lid above the level: the floor value, not SPHysics2D's |1 − z_k/h_SWL| = 1
        assert_eq!(depth_factor(0.99, 1.0, z0, h0), EPS_Z_FLOOR);
        assert_eq!(velocity_factor(0.3, 20.0), 0.0);
        assert!((velocity_factor(-0.25, 20.0) - 0.5).abs() < 1e-12);
        assert_eq!(velocity_factor(-5.0, 20.0), 1.0);
    }

    #[test]
    fn force_points_along_normal_into_fluid() {
        let w = params(WallTangential::Partition);
        let c = WallContact { rx: 0.003, rz: 0.01, nx: 0.0, nz: 1.0, vx: 0.0, vz: 0.0, z: 0.01, z_wall: 0.0, c: 22.0, c_ref: 22.0 };
        let (ax, az) = wall_acceleration(&c, &w, 0.026);
        assert_eq!(ax, 0.0);
        assert!(az > 0.0);
        // beyond 2h: nothing
        let far = WallContact { rz: 0.053, ..c };
        assert_eq!(wall_acceleration(&far, &w, 0.026), (0.0, 0.0));
    }
}
