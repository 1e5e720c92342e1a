//! Walls of the Riemann scheme (`numerics.scheme = "riemann"` with
//! `wall_model = "adami"`): the fluid–wall Riemann problem of Zhang, Hu & Adams
//! (2017), J. Comput. Phys. 335:605, §3.3, as Rezavand et al. (2020) use it. The
//! dummy particles k are the Adami layers behind each wall line
//! (`physics::generalized_wall`), but their state is not extrapolated: fluid
//! particle i sees each k with its own state mirrored,
//!
//! `p_k = p_i + ρ_i g (z_i − z_k)` (floored for the water, below), ρ_k = ρ_i,
//! c_k = c_i, u_R = −u_L
//! (v_k = −v_i: no penetration), volume V_k = V_i = m_i/ρ_i (with the paper's
//! masses ρ_0Δx², a dummy of volume Δx² pushed the compressed column off the
//! wall at 0.7 m/s², bottom of the 1 m tank, Δx = 0.04 m, measured),
//!
//! and the pair goes through the fluid's own [`interface_state`] (the wall term
//! wraps the inner one). The hydrostatic continuation is two-sided: with the
//! one-sided increment max(0, z_i − z_k) (the form SPHinXsys builds its wall state
//! with) a side wall pushes a resting column off itself at 10 % of g
//! (`tests/riemann_scheme.rs`). For the water it is floored at min(p_i, 0): beside a
//! side wall above the water level the continuation p_i − ρ_w g(z_k − z_i) would
//! suck the water up the wall, where the wall really carries the air's pressure
//! (≈ 0 in the Tait gauge). The air's is not floored: its hydrostatic range over
//! 2h (≈ 1 Pa) is below every other pressure in the tank, and a floor at 0 under a
//! lid pushes the top air row down at 2.8 m/s² (measured). The
//! hydrostatic difference is removed from the density diffusion as within a
//! phase, so u* = 0 on the wall. Viscosity: the fluid's form with v_k = 0
//! (no-slip), as in the Adami model; none from a free-slip segment's dummies.
//!
//! The dissipative part of p* (β's term) takes its velocity jump along the pair
//! direction by default (`numerics.riemann_wall_jump = "pair"`), so a particle
//! sliding along a wall approaches the dummies ahead of it and is pushed back
//! along d: a tangential drag, also on free-slip walls. With `"normal"` the jump
//! is 2 v_i·(−n_k) along the dummy's wall normal n_k and the dissipative pressure
//! acts along n_k (the form SPHinXsys's fluid–wall terms evaluate); the pressure
//! part stays along d.

use crate::kernel::{Wendland, SUPPORT};
use crate::params::{RiemannWallJump, SolverParams};
use crate::particles::Particles;
use crate::physics::generalized_wall::{add_wall_sums, WallSums};
use crate::physics::momentum::{bracket_with, BracketContext};
use crate::physics::pair::{Fields, Own, Sums, WallTerm};
use crate::physics::riemann::{interface_state, Side};
use crate::physics::viscosity::ViscousPair;

/// Phase index of the water, whose wall pressure is floored (module doc).
pub const HEAVY_PHASE: usize = 0;

/// Sum the wall terms of `fi` over its dummy neighbours `walls` (indices into `p`).
#[inline]
pub fn riemann_wall_terms(fi: &Own, walls: &[u32], p: &Particles, params: &SolverParams) -> WallSums {
    let h = params.h;
    let eta2 = params.eta2();
    let r_max2 = SUPPORT * SUPPORT * h * h;
    let k = &params.phases[fi.phase];
    // the mirror image of i has i's volume
    let vol = fi.m / fi.rho;
    let ctx = BracketContext { chi_coef: 0.0, ..BracketContext::new(params) };
    // a free-slip dummy: no viscous stress
    let slip_ctx = BracketContext { viscous: false, ..ctx };
    let mut s = WallSums::default();
    for &w in walls {
        let w = w as usize;
        let (rx, rz) = (fi.x - p.x[w], fi.z - p.z[w]);
        let r2 = rx * rx + rz * rz;
        if r2 >= r_max2 {
            continue;
        }
        let r = r2.sqrt();
        let f = Wendland::grad_factor(r, h);
        let (dx, dz) = (-rx / r, -rz / r);
        let u = fi.vx * dx + fi.vz * dz;
        let l = Side { rho: fi.rho, c: fi.c, u, p: fi.p };
        let p_k = fi.p + fi.rho * params.gravity * rz;
        let p_k = if fi.phase == HEAVY_PHASE { p_k.max(fi.p.min(0.0)) } else { p_k };
        let wall = Side { rho: fi.rho, c: fi.c, u: -u, p: p_k };
        // p* along d (with the normal jump without its dissipation, which is taken
        // apart along n_k); u* = 0 either way, the two sides' impedances being equal
        let (star, normal_dissipation) = match params.riemann_wall_jump {
            RiemannWallJump::Pair => (interface_state(&l, &wall, 0.0), 0.0),
            RiemannWallJump::Normal => {
                let still = interface_state(&Side { u: 0.0, ..l }, &Side { u: 0.0, ..wall }, 0.0);
                let u_n = -(fi.vx * p.nx[w] + fi.vz * p.nz[w]);
                let jump = interface_state(&Side { u: u_n, p: 0.0, ..l }, &Side { u: -u_n, p: 0.0, ..wall }, 0.0).p;
                (still, jump)
            }
        };
        s.drho += 2.0 * fi.rho * vol * (u - star.u) * (-f * r);
        let v_dot_r = fi.vx * rx + fi.vz * rz;
        let pair = ViscousPair { nu_i: k.nu, nu_j: k.nu, rho_i: fi.rho, rho_j: fi.rho, v_dot_r, r2 };
        // the fluid's own bracket; the mirror's sound speed and density are i's
        let ctx = if p.is_slip(w) { &slip_ctx } else { &ctx };
        let bracket = bracket_with(ctx, 2.0 * (star.p + params.background_pressure) / (fi.rho * fi.rho), &pair, || fi.c);
        // m_k = ρ_k V_k = ρ_i V_i
        let m = fi.rho * vol;
        s.ax -= m * bracket * f * rx;
        s.az -= m * bracket * f * rz;
        if normal_dissipation != 0.0 {
            // along n_k with the kernel gradient's magnitude: a dummy straight
            // behind the wall (r_ik = r n_k) gets the pair form's force
            let g = m * 2.0 * normal_dissipation / (fi.rho * fi.rho) * f * r;
            s.ax -= g * p.nx[w];
            s.az -= g * p.nz[w];
        }
        s.visc_speed = s.visc_speed.max(h * v_dot_r.abs() / (r2 + eta2));
    }
    s
}

/// The mirrored walls of the Riemann scheme.
#[derive(Debug, Clone, Copy)]
pub struct MirrorWalls<'a> {
    pub params: &'a SolverParams,
}

impl MirrorWalls<'_> {
    /// What the walls are, for a scheme's description.
    pub fn describe(jump: RiemannWallJump) -> String {
        let along = match jump {
            RiemannWallJump::Pair => "the pair direction",
            RiemannWallJump::Normal => "the wall normal",
        };
        format!("mirrored walls through the fluid's Riemann problem (Zhang, Hu & Adams 2017, §3.3), Adami dummy layers, the dissipation's velocity jump along {along}")
    }
}

impl WallTerm for MirrorWalls<'_> {
    #[inline(always)]
    fn add(&self, i: &Own, walls: &[u32], f: &Fields, s: &mut Sums) {
        add_wall_sums(&riemann_wall_terms(i, walls, f.p, self.params), s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A resting particle above a floor of dummies at its own pressure gradient:
    /// the wall holds it with ρ_i g per unit volume only through the hydrostatic
    /// increment (no density change, no sideways force).
    #[test]
    fn resting_particle_sees_no_density_change_and_no_side_force() {
        use crate::particles::Phase;
        let params = crate::physics::generalized_wall::tests::params();
        let dx = params.dx;
        let mut p = Particles::default();
        p.push_fluid(0.0, 0.5 * dx, 1000.0, 1000.0 * dx * dx, Phase::Water);
        for layer in 0..3 {
            for c in -3i32..=3 {
                p.push_wall(c as f64 * dx, -(0.5 + layer as f64) * dx, 0.0, 1.0);
            }
        }
        let walls: Vec<u32> = (1..p.len() as u32).collect();
        let fi = Own { i: 0, x: 0.0, z: 0.5 * dx, vx: 0.0, vz: 0.0, rho: 1000.0, p: 500.0, m: 1000.0 * dx * dx, c: 20.0, phase: 0 };
        let s = riemann_wall_terms(&fi, &walls, &p, &params);
        assert_eq!(s.drho, 0.0);
        assert!(s.ax.abs() < 1e-9 * s.az.abs(), "{s:?}");
        assert!(s.az > 0.0, "{s:?}");
    }

    /// A floor of dummies with a particle at its own pressure at height z.
    fn floor_and_particle(z: f64, vx: f64, vz: f64) -> (Particles, Own, Vec<u32>) {
        use crate::particles::Phase;
        let dx = crate::physics::generalized_wall::tests::params().dx;
        let mut p = Particles::default();
        p.push_fluid(0.0, z, 1000.0, 1000.0 * dx * dx, Phase::Water);
        for layer in 0..3 {
            for c in -4i32..=4 {
                p.push_wall(c as f64 * dx, -(0.5 + layer as f64) * dx, 0.0, 1.0);
            }
        }
        let walls: Vec<u32> = (1..p.len() as u32).collect();
        let fi = Own { i: 0, x: 0.0, z, vx, vz, rho: 1000.0, p: 500.0, m: 1000.0 * dx * dx, c: 20.0, phase: 0 };
        (p, fi, walls)
    }

    /// Sliding along a floor: the pair jump drags the particle back (the dummies
    /// ahead are approached), the normal jump leaves no tangential force beyond
    /// the viscous one; approaching the floor, both push it back up.
    #[test]
    fn the_normal_jump_has_no_tangential_drag_the_pair_jump_has() {
        let base = crate::physics::generalized_wall::tests::params();
        let dx = base.dx;
        let inviscid = |jump: RiemannWallJump| SolverParams { riemann_wall_jump: jump, phases: base.phases.map(|k| crate::params::PhaseConstants { nu: 0.0, ..k }), ..base };
        let (p, fi, walls) = floor_and_particle(0.5 * dx, 2.0, 0.0);
        let pair = riemann_wall_terms(&fi, &walls, &p, &inviscid(RiemannWallJump::Pair));
        let normal = riemann_wall_terms(&fi, &walls, &p, &inviscid(RiemannWallJump::Normal));
        assert!(pair.ax < 0.0, "{pair:?}");
        assert!(normal.ax.abs() < 1e-9 * pair.ax.abs(), "{normal:?} against {pair:?}");
        // at rest the two forms are one
        let (p, still, walls) = floor_and_particle(0.5 * dx, 0.0, 0.0);
        assert_eq!(riemann_wall_terms(&still, &walls, &p, &inviscid(RiemannWallJump::Pair)), riemann_wall_terms(&still, &walls, &p, &inviscid(RiemannWallJump::Normal)));
        let (p, falling, walls) = floor_and_particle(0.5 * dx, 0.0, -2.0);
        let at_rest = riemann_wall_terms(&still, &walls, &p, &inviscid(RiemannWallJump::Normal));
        let normal = riemann_wall_terms(&falling, &walls, &p, &inviscid(RiemannWallJump::Normal));
        let pair = riemann_wall_terms(&falling, &walls, &p, &inviscid(RiemannWallJump::Pair));
        assert!(normal.az > at_rest.az && pair.az > at_rest.az, "{normal:?} {pair:?} against {at_rest:?}");
    }
}
