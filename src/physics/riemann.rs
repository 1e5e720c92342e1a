//! The pair interaction of the Riemann-based multiphase scheme
//! (`numerics.scheme = "riemann"`): Zhang, Hu & Adams (2017), *A weakly
//! compressible SPH method based on a low-dissipation Riemann solver*, J. Comput.
//! Phys. 335:605–620, eqs. (13)–(19), as extended to two phases by Rezavand,
//! Zhang & Hu (2020), J. Comput. Phys. 402:109092, §3 (the two-phase acoustic
//! Riemann problem between particles of different impedance ρc).
//!
//! Along the line from i (left) to j (right), d = (r_j − r_i)/|r_j − r_i|, the
//! states are u_L = v_i·d, u_R = v_j·d, p_L = p_i, p_R = p_j, Z = ρc. The
//! linearised Riemann problem gives
//!
//! `p* = (Z_R p_L + Z_L p_R + β Z_L Z_R (u_L − u_R)) / (Z_L + Z_R)`,
//! `u* = (Z_L u_L + Z_R u_R + (p_L − p_R)_d) / (Z_L + Z_R)`,
//!
//! which for equal impedances are Zhang et al.'s p* = p̄ + ½βρ̄c̄(u_L − u_R) and
//! u* = ū + (p_L − p_R)/(2ρ̄c̄). β = min(η max(u_L − u_R, 0)/c̄, 1), η = 3, is
//! their low-dissipation limiter (no dissipation in expansion). The rates are
//!
//! `dv_i/dt = −2 Σ_j m_j p*/(ρ_i ρ_j) ∇_iW_ij`,
//! `dρ_i/dt = 2ρ_i Σ_j (m_j/ρ_j)(u_L − u*)(d·∇_iW_ij)`,
//!
//! so with no dissipation (u* = ū, p* = p̄ and equal impedances) they are the
//! paper's momentum (6) and the volume-form continuity (5).
//!
//! Where the scheme is ours: the pressure difference (p_L − p_R)_d that diffuses
//! density in u* has the hydrostatic difference ρ̄ g (z_j − z_i) removed within a
//! phase (the correction Fourtakas et al. 2019 make to δ-SPH's diffusion: without
//! it a resting column's density diffuses towards a linear pressure through the
//! interface) and is left out between phases, where the hydrostatic difference
//! depends on the unknown interface height. `numerics.riemann_diffusion` = κ_d
//! scales it (1 by default, 0 off). With `numerics.riemann_diffusion_csf` the CSF
//! force's share is removed too: at rest ∇p = ρg + f_CSF, so within a phase
//! (p_L − p_R)_d = p_i − p_j − (ρ̄ g + ½(f_i + f_j))·r_ij, f = ρ a_CSF (eq. 20), g = (0, −g).
//! `numerics.riemann_diffusion_band` = κ_b takes κ_d's place for the pairs in the
//! CSF band (either particle flagged with an interface normal, σ > 0): 0 keeps the
//! diffusion out of the band, where at rest ∇p balances the CSF force; with
//! κ_d = 0, κ_b = 1 keeps it in the band only.
//!
//! With `numerics.chi` > 0 the paper's interface term (8) is added between phases
//! in the same form as in the paper's pair: R_ij = χ(ρ_l−ρ_g)/(ρ_l+ρ_g) times the
//! pair's pressure part, here 2(p* + P_b)/(ρ_iρ_j) (for equal impedances and no
//! dissipation p* = p̄, and R_ij is the paper's). χ = 0 is the scheme's own
//! default; χ > 0 runs the paper's Table 2 variants with the Riemann core.

use crate::params::{PhaseConstants, SolverParams};
use crate::physics::interface_pressure::interface_pressure;
use crate::physics::momentum::{BracketContext, ViscousTerms};
use crate::physics::pair::{Fields, Own, Pair, PairCore, Sums};
use crate::physics::surface_tension::Csf;
use crate::physics::viscosity::ViscousPair;

/// η of the limiter β = min(η max(u_L − u_R, 0)/c̄, 1) (Zhang et al. 2017, eq. 19).
pub const LIMITER_ETA: f64 = 3.0;

/// One side of a pair's Riemann problem.
#[derive(Debug, Clone, Copy)]
pub struct Side {
    /// Density ρ [kg/m³].
    pub rho: f64,
    /// Sound speed c [m/s].
    pub c: f64,
    /// Velocity along d = (r_j − r_i)/r [m/s].
    pub u: f64,
    /// Pressure p [Pa].
    pub p: f64,
}

/// The interface state of one pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Star {
    /// Interface pressure p* [Pa].
    pub p: f64,
    /// Interface velocity u* along d [m/s].
    pub u: f64,
}

/// p* and u* of the pair (L = i, R = j). `dp_diffusion` is the pressure difference
/// [Pa] that enters u* (p_L − p_R less its hydrostatic part, or 0 between phases).
#[inline(always)]
pub fn interface_state(l: &Side, r: &Side, dp_diffusion: f64) -> Star {
    let (zl, zr) = (l.rho * l.c, r.rho * r.c);
    let inv = 1.0 / (zl + zr);
    let du = l.u - r.u;
    let c_bar = 0.5 * (l.c + r.c);
    let beta = (LIMITER_ETA * du.max(0.0) / c_bar).min(1.0);
    Star {
        p: (zr * l.p + zl * r.p + beta * zl * zr * du) * inv,
        u: (zl * l.u + zr * r.u + dp_diffusion) * inv,
    }
}

/// The coefficients of the Riemann pair core.
#[derive(Debug, Clone, Copy)]
pub struct RiemannPair {
    /// The viscous part of the bracket and χ's prefactor of the interface term (8).
    pub bracket: BracketContext,
    /// P_b [Pa], added to p* in the momentum equation.
    pub background_pressure: f64,
    /// g [m/s²], for the hydrostatic part removed from (p_L − p_R)_d.
    pub gravity: f64,
    /// κ_d [-] multiplying (p_L − p_R)_d (`numerics.riemann_diffusion`).
    pub diffusion: f64,
    /// The CSF force whose equilibrium share is removed from (p_L − p_R)_d
    /// (`numerics.riemann_diffusion_csf` with σ > 0; None otherwise).
    pub csf_share: Option<Csf>,
    /// κ_b [-] in place of κ_d for the pairs in the CSF band
    /// (`numerics.riemann_diffusion_band` with σ > 0; None: κ_d there too).
    pub band: Option<f64>,
    pub phases: [PhaseConstants; 2],
}

impl RiemannPair {
    pub fn new(params: &SolverParams) -> Self {
        let csf_share = if params.riemann_diffusion_csf { Csf::from_params(params) } else { None };
        let band = params.riemann_diffusion_band.filter(|_| params.surface_tension.sigma > 0.0);
        Self { bracket: BracketContext::new(params), background_pressure: params.background_pressure, gravity: params.gravity, diffusion: params.riemann_diffusion, csf_share, band, phases: params.phases }
    }

    /// The pair's diffusion coefficient: κ_b when i or j is in the CSF band, else κ_d.
    #[inline(always)]
    fn diffusion_of(&self, i: &Own, j: &Pair, f: &Fields) -> f64 {
        match (self.band, f.interface) {
            (Some(kb), Some(fields)) if fields.flag[i.i] || fields.flag[j.j] => kb,
            _ => self.diffusion,
        }
    }

    /// (p_L − p_R)_d within a phase: p_i − p_j less the equilibrium difference of
    /// gravity and, with [`Self::csf_share`], of the CSF force density.
    #[inline(always)]
    fn diffused_difference(&self, i: &Own, j: &Pair, f: &Fields) -> f64 {
        let rho_bar = 0.5 * (i.rho + j.rho);
        let dp = i.p - j.p + rho_bar * self.gravity * j.rz;
        match (self.csf_share, f.interface) {
            (Some(csf), Some(fields)) => {
                let (ax_i, az_i) = csf.acceleration(fields, i.i, i.rho);
                let (ax_j, az_j) = csf.acceleration(fields, j.j, j.rho);
                dp - 0.5 * ((i.rho * ax_i + j.rho * ax_j) * j.rx + (i.rho * az_i + j.rho * az_j) * j.rz)
            }
            _ => dp,
        }
    }
}

/// One pair's density-rate terms [kg/(m³ s)] and momentum brackets
/// [Pa/(kg/m³)²] as each side sees it: `[0]` i's (what [`PairCore::bracket`]
/// adds and returns), `[1]` j's, bit for bit what the same function gives from
/// j's side (`crate::symmetric_pass` computes a pair once for both).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sides {
    pub drho: [f64; 2],
    pub bracket: [f64; 2],
}

impl RiemannPair {
    /// The pair (i, j) from both sides: dρ_i/dt += 2ρ_i V_j (u_L − u*)(d·∇_iW_ij),
    /// bracket 2(p* + P_b)/(ρ_iρ_j) + R_ij + Π_ij. From j's side d reverses, so
    /// every velocity along it and the diffused difference negate exactly and the
    /// states' sums are the same sums in the other order; p* is formed again for j
    /// (its βZ_LZ_R rounds in the other order) and the viscous terms are shared.
    #[inline(always)]
    pub fn sides(&self, i: &Own, j: &Pair, f: &Fields) -> Sides {
        // along d = −r_ij/r: d·∇_iW = −F r
        let r = j.r2.sqrt();
        let (dx, dz) = (-j.rx / r, -j.rz / r);
        let dp = if j.same { self.diffusion_of(i, j, f) * self.diffused_difference(i, j, f) } else { 0.0 };
        let (ki, kj) = (&self.phases[i.phase], &self.phases[j.phase]);
        let c_j = f.sound(j.j, j.rho, kj);
        let l = Side { rho: i.rho, c: i.c, u: i.vx * dx + i.vz * dz, p: i.p };
        let rr = Side { rho: j.rho, c: c_j, u: f.p.vx[j.j] * dx + f.p.vz[j.j] * dz, p: j.p };
        let (l_j, r_j) = (Side { u: -rr.u, ..rr }, Side { u: -l.u, ..l });
        let (star, star_j) = (interface_state(&l, &rr, dp), interface_state(&l_j, &r_j, -dp));
        let nfr = -j.f * r;
        let drho = [2.0 * i.rho * f.volume[j.j] * (l.u - star.u) * nfr, 2.0 * j.rho * f.volume[i.i] * (l_j.u - star_j.u) * nfr];
        let visc = ViscousPair { nu_i: ki.nu, nu_j: kj.nu, rho_i: i.rho, rho_j: j.rho, v_dot_r: j.v_dot_r, r2: j.r2 };
        let visc = ViscousTerms::new(&self.bracket, &visc, || 0.5 * (i.c + c_j));
        let bracket = |p_star: f64, rho_l: f64, rho_r: f64| {
            let pressure = 2.0 * (p_star + self.background_pressure) / (rho_l * rho_r);
            visc.bracket(pressure + interface_pressure(self.bracket.chi_coef, pressure, j.same))
        };
        Sides { drho, bracket: [bracket(star.p, i.rho, j.rho), bracket(star_j.p, j.rho, i.rho)] }
    }
}

impl PairCore for RiemannPair {
    /// i's side of [`RiemannPair::sides`] (j's is left to the optimiser to drop).
    #[inline(always)]
    fn bracket(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) -> f64 {
        let sides = self.sides(i, j, f);
        s.drho += sides.drho[0];
        sides.bracket[0]
    }

    fn describe(&self) -> String {
        format!(
            "Riemann pair (Zhang, Hu & Adams 2017; Rezavand, Zhang & Hu 2020): p*, u* of the two-phase acoustic Riemann problem, limiter η = {LIMITER_ETA}, hydrostatic part removed within a phase{}{}{}; {}{}; P_b = {} Pa",
            if self.csf_share.is_some() { ", and the CSF force's share" } else { "" },
            if self.diffusion != 1.0 { format!(", scaled by κ_d = {}", self.diffusion) } else { String::new() },
            self.band.map_or_else(String::new, |kb| format!(", κ_b = {kb} in place of κ_d in the CSF band")),
            self.bracket.describe(),
            if self.bracket.chi_coef != 0.0 { format!("; the χ interface term (8) on 2(p* + P_b)/(ρ_iρ_j), χ(ρ_l−ρ_g)/(ρ_l+ρ_g) = {}", self.bracket.chi_coef) } else { String::new() },
            self.background_pressure
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(rho: f64, c: f64, u: f64, p: f64) -> Side {
        Side { rho, c, u, p }
    }

    #[test]
    fn equal_impedances_give_zhang_et_al() {
        let (l, r) = (side(1000.0, 20.0, 0.3, 500.0), side(1000.0, 20.0, -0.1, 300.0));
        let s = interface_state(&l, &r, l.p - r.p);
        let du: f64 = 0.4;
        let beta = (LIMITER_ETA * du / 20.0).min(1.0);
        assert!((s.p - (400.0 + 0.5 * beta * 1000.0 * 20.0 * du)).abs() < 1e-9);
        assert!((s.u - (0.1 + 200.0 / (2.0 * 1000.0 * 20.0))).abs() < 1e-12);
    }

    #[test]
    fn no_dissipation_in_expansion() {
        let (l, r) = (side(1000.0, 20.0, -0.2, 500.0), side(1000.0, 20.0, 0.2, 300.0));
        assert_eq!(interface_state(&l, &r, 0.0).p, 400.0);
    }

    #[test]
    fn heavy_side_sees_the_light_pressure_light_side_the_heavy_velocity() {
        // water (Z = 2e4) against air (Z = 24): p* is the air's, u* the water's
        let (w, a) = (side(1000.0, 20.0, 0.05, 1000.0), side(1.2, 20.0, -0.3, 10.0));
        let s = interface_state(&w, &a, 0.0);
        assert!((s.p - 10.0).abs() < 1.5 + 0.2 * 1.2 * 20.0, "{s:?}");
        assert!((s.u - 0.05).abs() < 1e-3, "{s:?}");
        // symmetric: the same state seen from the air particle (d reversed)
        let (a2, w2) = (side(1.2, 20.0, 0.3, 10.0), side(1000.0, 20.0, -0.05, 1000.0));
        let s2 = interface_state(&a2, &w2, 0.0);
        assert!((s2.p - s.p).abs() < 1e-9 && (s2.u + s.u).abs() < 1e-12);
    }

    /// The Riemann scheme's parameters for the pair tests (χ = 0).
    fn riemann_params() -> SolverParams {
        let mut params = crate::physics::generalized_wall::tests::params();
        params.scheme = crate::params::SchemeKind::Riemann;
        params.chi = 0.0;
        params
    }

    /// Two water particles at rest, i at the origin and j at (Δx, 0), with
    /// pressures `p_i`, `p_j`: the density rate and the momentum bracket of i's
    /// pair with j under `params`.
    fn resting_water_pair(params: &SolverParams, p_i: f64, p_j: f64, interface: Option<&crate::physics::surface_tension::InterfaceFields>) -> (f64, f64) {
        use crate::particles::{Particles, Phase};
        let dx = params.dx;
        let mut p = Particles::default();
        p.push_fluid(0.0, 0.0, 1000.0, 1000.0 * dx * dx, Phase::Water);
        p.push_fluid(dx, 0.0, 1000.0, 1000.0 * dx * dx, Phase::Water);
        p.p[0] = p_i;
        p.p[1] = p_j;
        let volume = [dx * dx, dx * dx];
        let fields = Fields { p: &p, volume: &volume, sound: &[], conc_norm: &[], interface, density_gradient: &[] };
        let grad = crate::kernel::GradFactor::new(params.h);
        let own = fields.own(0, &params.phases);
        let pair = fields.pair(&own, 1, &grad, 4.0 * params.h * params.h);
        let mut s = Sums::default();
        let b = RiemannPair::new(params).bracket(&own, &pair, &fields, &mut s);
        (s.drho, b)
    }

    #[test]
    fn kappa_d_scales_only_the_density_diffusion() {
        let params = riemann_params();
        // i at 200 Pa more than j
        let rates = |kappa: f64| resting_water_pair(&SolverParams { riemann_diffusion: kappa, ..params }, 300.0, 100.0, None);
        let (full, half, off) = (rates(1.0), rates(0.5), rates(0.0));
        // at rest the density rate is the diffusion alone: the higher pressure loses density
        assert!(full.0 < 0.0 && off.0 == 0.0, "{full:?} {off:?}");
        assert!((half.0 - 0.5 * full.0).abs() < 1e-12 * full.0.abs());
        // the momentum bracket does not depend on it
        assert_eq!(full.1, off.1);
    }

    #[test]
    fn the_csf_share_leaves_a_pressure_step_that_balances_the_csf_force_undiffused() {
        use crate::physics::surface_tension::InterfaceFields;
        let mut params = riemann_params();
        params.surface_tension.sigma = 1.0;
        // a CSF force density f = −σκn (κ = 20 1/m, n = (50, 0) 1/m: f = (−1000, 0)
        // N/m³), and pressures that differ as at rest, p_i − p_j = f·r_ij with
        // r_ij = (−Δx, 0)
        let interface = InterfaceFields { colour: vec![1.0; 2], nx: vec![50.0; 2], nz: vec![0.0; 2], nhx: vec![1.0; 2], nhz: vec![0.0; 2], flag: vec![true; 2], kappa: vec![20.0; 2] };
        let p_j = 100.0;
        let p_i = p_j + (-1000.0) * (-params.dx);
        let rates = |share: bool| resting_water_pair(&SolverParams { riemann_diffusion_csf: share, ..params }, p_i, p_j, Some(&interface));
        let (plain, shared) = (rates(false), rates(true));
        // Zhang et al.'s diffusion moves density down the step; with the share removed it does not
        assert!(plain.0 < 0.0, "{plain:?}");
        assert!(shared.0.abs() < 1e-9 * plain.0.abs(), "{shared:?} against {plain:?}");
        assert_eq!(plain.1, shared.1);
    }

    #[test]
    fn kappa_b_replaces_kappa_d_for_the_pairs_in_the_csf_band_only() {
        use crate::physics::surface_tension::InterfaceFields;
        let mut params = riemann_params();
        params.surface_tension.sigma = 1.0;
        // i flagged (in the band), j not
        let fields = |flag_i: bool| InterfaceFields { colour: vec![1.0; 2], nx: vec![0.0; 2], nz: vec![0.0; 2], nhx: vec![0.0; 2], nhz: vec![0.0; 2], flag: vec![flag_i, false], kappa: vec![0.0; 2] };
        let (banded, bulk) = (fields(true), fields(false));
        let rates = |kd: f64, kb: Option<f64>, f: &InterfaceFields| resting_water_pair(&SolverParams { riemann_diffusion: kd, riemann_diffusion_band: kb, ..params }, 300.0, 100.0, Some(f));
        let full = rates(1.0, None, &banded);
        assert!(full.0 < 0.0, "{full:?}");
        assert_eq!(rates(1.0, Some(1.0), &banded), full);
        // the band's own coefficient, whatever κ_d is
        assert_eq!(rates(1.0, Some(0.0), &banded).0, 0.0);
        assert!((rates(1.0, Some(0.5), &banded).0 - 0.5 * full.0).abs() < 1e-12 * full.0.abs());
        assert_eq!(rates(0.0, Some(1.0), &banded).0, full.0);
        // outside the band κ_d
        assert_eq!(rates(1.0, Some(0.0), &bulk).0, full.0);
        assert_eq!(rates(0.0, Some(1.0), &bulk).0, 0.0);
        // and the momentum bracket does not depend on either
        assert_eq!(rates(0.0, Some(0.0), &banded).1, full.1);
    }
}
