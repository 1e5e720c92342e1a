//! Advection–diffusion of a concentration C [kg/m³], Zamanipour et al. (2017)
//! eqs. (21)–(23) (FORMULATION §4). The continuum equation (22),
//! dC/dt = D∇²C − ∇·(vC), reads in a Lagrangian frame dC/dt = D∇²C − C∇·v.
//!
//! **Consistent form** ([`ConcentrationForm::Consistent`], the default):
//! - diffusion: dC_i/dt ⊃ Σ_j V_j · 2D̄_ij · C_ij F_ij, with V_j = m_j/ρ_j the
//!   particle volume at the current density [m²], D̄_ij = 2D_iD_j/(D_i+D_j) the
//!   harmonic mean [m²/s] (0 when either is 0), C_ij = C_i − C_j and
//!   F_ij = r_ij·∇_iW_ij/(r_ij² + η²) [1/m²] (Brookshaw 1985; Cleary & Monaghan
//!   1999). V_i·(rate of i) = V_iV_j·2D̄_ij C_ij F_ij is antisymmetric in (i, j), so
//!   Σ_i C_i V_i is conserved pair by pair;
//! - normalisation (default on, `concentration.normalise`): on a square lattice
//!   with h = 1.3Δx the Brookshaw sum applied to r² falls 3.7 % short of ∇²r² = 4
//!   (the kernel's discrete second moment and η²), so the measured D is 0.963 D
//!   at every Δx. Each pair's flux is divided by N̄_ij = ½(N_i + N_j), with
//!   N_i = −½ Σ_j V_j r_ij² F_ij (= 1 for an exact operator), floored at
//!   [`NORM_FLOOR`] where the support is truncated (free edges). N̄_ij is
//!   symmetric, so the flux stays antisymmetric and Σ C_i V_i conserved;
//! - compression: −C_i∇·v_i = (C_i/ρ_i)·dρ_i/dt, with dρ_i/dt the particle's own
//!   continuity rate (5) (walls included), so that C_i/ρ_i, i.e. the solute per
//!   unit mass, is only changed by diffusion.
//!
//! **Printed form** ([`ConcentrationForm::Printed`], eq. (23) with the paper's
//! stability swap): dC_i/dt = Σ_j m_j/(ρ_iρ_j)·4D_iD_j/(D_i+D_j)·(ρ_i+ρ_j)·F_ij C_ij
//! − Σ_j (m_j/ρ_i) C_j v_ij·∇_iW_ij. The swap m_j/ρ_j → m_j/ρ_i is applied to the
//! second term, the only one where m_j/ρ_j stands alone. For one phase the first
//! term is twice the Brookshaw Laplacian (effective diffusivity 2D), and across
//! the interface it is not antisymmetric: an air particle sees a water neighbour
//! with the weight (1 + ρ_w/ρ_a)·V_j ≈ 834 V_j.

use crate::params::SolverParams;
use crate::physics::pair::{Fields, Own, Pair, PairTerm, Sums};
use serde::{Deserialize, Serialize};

pub use crate::params::{ConcentrationForm, ConcentrationParams};

/// Smallest N_i used (a particle at a free edge or corner has a truncated
/// support, N_i ≈ ½ or less; the floor keeps the flux within 2× of Brookshaw's,
/// inside the Δt limit's margin).
pub const NORM_FLOOR: f64 = 0.5;

/// N_i = −½ Σ_j V_j r_ij² F_ij over fluid neighbours, floored at [`NORM_FLOOR`]
/// (1 for an exact Laplacian). `pairs` yields (V_j [m²], r_ij² [m²], F_ij [1/m²]).
pub fn normalisation(pairs: impl Iterator<Item = (f64, f64, f64)>) -> f64 {
    normalised(pairs.map(|(v_j, r2, f)| norm_term(v_j, r2, f)).sum())
}

/// One neighbour's term V_j r_ij² F_ij of [`normalisation`]'s sum
/// (V_j [m²], r_ij² [m²], F_ij [1/m²]).
#[inline(always)]
pub fn norm_term(v_j: f64, r2: f64, f: f64) -> f64 {
    v_j * r2 * f
}

/// N_i from the sum Σ_j V_j r_ij² F_ij [-] (the floor of [`normalisation`]).
#[inline(always)]
pub fn normalised(sum: f64) -> f64 {
    (-0.5 * sum).max(NORM_FLOOR)
}

/// Harmonic mean 2D_iD_j/(D_i + D_j) [m²/s]; 0 when both are 0.
#[inline(always)]
pub fn harmonic_mean(d_i: f64, d_j: f64) -> f64 {
    let s = d_i + d_j;
    if s > 0.0 {
        2.0 * d_i * d_j / s
    } else {
        0.0
    }
}

/// One neighbour pair, as the concentration terms need it.
#[derive(Debug, Clone, Copy)]
pub struct ConcentrationPair {
    /// C_i, C_j [kg/m³].
    pub c_i: f64,
    pub c_j: f64,
    /// D̄_ij = [`harmonic_mean`](D_i, D_j) [m²/s] (a per-phase-pair constant).
    pub d_bar: f64,
    /// ρ_i, ρ_j [kg/m³].
    pub rho_i: f64,
    pub rho_j: f64,
    /// m_j [kg/m].
    pub m_j: f64,
    /// V_j = m_j/ρ_j [m²].
    pub v_j: f64,
    /// F_ij = r_ij·∇_iW_ij/(r_ij² + η²) [1/m²].
    pub f_ij: f64,
    /// v_ij·∇_iW_ij [1/(m² s)].
    pub v_dot_grad: f64,
    /// N̄_ij = ½(N_i + N_j) [-] (1 without normalisation); the consistent form only.
    pub norm_ij: f64,
}

/// One neighbour's contribution to dC_i/dt [kg/(m³ s)]. The consistent form's
/// compression term is not a pair sum: add [`compression`] once per particle.
#[inline(always)]
pub fn pair_rate(form: ConcentrationForm, q: &ConcentrationPair) -> f64 {
    let c_ij = q.c_i - q.c_j;
    match form {
        ConcentrationForm::Consistent => {
            q.v_j * 2.0 * q.d_bar * c_ij * q.f_ij / q.norm_ij
        }
        ConcentrationForm::Printed => {
            let diff = q.m_j / (q.rho_i * q.rho_j) * 2.0 * q.d_bar * (q.rho_i + q.rho_j) * q.f_ij * c_ij;
            diff - q.m_j / q.rho_i * q.c_j * q.v_dot_grad
        }
    }
}

/// The consistent form's compression term −C_i∇·v_i = (C_i/ρ_i)·dρ_i/dt [kg/(m³ s)].
#[inline(always)]
pub fn compression(form: ConcentrationForm, c_i: f64, rho_i: f64, drho_i: f64) -> f64 {
    match form {
        ConcentrationForm::Consistent => c_i / rho_i * drho_i,
        ConcentrationForm::Printed => 0.0,
    }
}

/// The solute's pair term of a scheme's pass list: eq. (23) in the configured form.
#[derive(Debug, Clone, Copy)]
pub struct SoluteFlux {
    pub form: ConcentrationForm,
    /// D̄ of each pair of fluid phases [m²/s].
    pub d_bar: [[f64; 2]; 2],
    /// η² [m²].
    pub eta2: f64,
}

impl SoluteFlux {
    /// The term, or None when the concentration is not evolved.
    pub fn from_params(params: &SolverParams) -> Option<Self> {
        let d = |a: usize, b: usize| harmonic_mean(params.phases[a].diffusivity, params.phases[b].diffusivity);
        params.concentration.active.then(|| Self { form: params.concentration.form, d_bar: [[d(0, 0), d(0, 1)], [d(1, 0), d(1, 1)]], eta2: params.eta2() })
    }
}

impl SoluteFlux {
    /// F_ij = r_ij·∇_iW_ij/(r_ij² + η²) [1/m²] of the pair: bit for bit F_ji (the
    /// swap negates both factors of each product).
    #[inline(always)]
    pub fn flux_factor(&self, j: &Pair) -> f64 {
        (j.rx * j.gx + j.rz * j.gz) / (j.r2 + self.eta2)
    }

    /// Fluid neighbour j's contribution to dC_i/dt [kg/(m³ s)], given the pair's
    /// [`Self::flux_factor`] and v_ij·∇_iW_ij (both symmetric in i and j).
    #[inline(always)]
    pub fn rate(&self, i: &Own, j: usize, f_ij: f64, v_dot_grad: f64, f: &Fields) -> f64 {
        let p = f.p;
        let q = ConcentrationPair {
            c_i: p.conc[i.i],
            c_j: p.conc[j],
            d_bar: self.d_bar[i.phase][p.phase[j].fluid_index()],
            rho_i: i.rho,
            rho_j: p.rho[j],
            m_j: p.mass[j],
            v_j: f.volume[j],
            f_ij,
            v_dot_grad,
            norm_ij: if f.conc_norm.is_empty() { 1.0 } else { 0.5 * (f.conc_norm[i.i] + f.conc_norm[j]) },
        };
        pair_rate(self.form, &q)
    }
}

impl PairTerm for SoluteFlux {
    #[inline(always)]
    fn add(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) {
        s.dconc += self.rate(i, j.j, self.flux_factor(j), j.v_dot_grad, f);
    }

    fn describe(&self, out: &mut Vec<String>) {
        let form = match self.form {
            ConcentrationForm::Consistent => "consistent form (harmonic-mean D, −C∇·v)",
            ConcentrationForm::Printed => "as printed",
        };
        out.push(format!("solute advection–diffusion (21)–(23), {form}, D̄ water/air/mixed = {:e}/{:e}/{:e} m²/s", self.d_bar[0][0], self.d_bar[1][1], self.d_bar[0][1]));
    }
}

/// Coefficient of the diffusive Δt limit 0.125 h²/D_max (FORMULATION §1).
pub const DIFFUSION_LIMIT: f64 = 0.125;

/// The diffusive limit 0.125 h²/D_max [s] (∞ when no phase diffuses).
pub fn diffusion_time_step(h: f64, d_max: f64) -> f64 {
    if d_max > 0.0 {
        DIFFUSION_LIMIT * h * h / d_max
    } else {
        f64::INFINITY
    }
}

/// A Gaussian initial field C = A·exp(−|r − r_0|²/w²) [kg/m³].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gaussian {
    /// Centre x_0, z_0 [m].
    pub cx: f64,
    pub cz: f64,
    /// Peak A [kg/m³].
    pub amplitude: f64,
    /// w² [m²]: 4D·t_0 for eq. (30)'s form, or an explicit width squared.
    pub width2: f64,
}

impl Gaussian {
    /// C at (x, z) [kg/m³].
    pub fn at(&self, x: f64, z: f64) -> f64 {
        let r2 = (x - self.cx).powi(2) + (z - self.cz).powi(2);
        self.amplitude * (-r2 / self.width2).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn pair(c_i: f64, c_j: f64, rho_i: f64, rho_j: f64) -> ConcentrationPair {
        ConcentrationPair { c_i, c_j, d_bar: harmonic_mean(1e-3, 1e-3), rho_i, rho_j, m_j: rho_j * 1e-4, v_j: 1e-4, f_ij: -2.0e4, v_dot_grad: 0.0, norm_ij: 1.0 }
    }
    #[test]
    fn printed_is_twice_consistent_in_one_phase() {
        let q = pair(1.0, 0.5, 1000.0, 1000.0);
        let a = pair_rate(ConcentrationForm::Consistent, &q);
        let b = pair_rate(ConcentrationForm::Printed, &q);
        assert!(a < 0.0, "the higher C loses solute");
        assert!((b / a - 2.0).abs() < 1e-12);
    }
    #[test]
    fn consistent_flux_is_antisymmetric_across_phases() {
        let (vi, vj) = (1e-4, 1e-4);
        let ij = pair_rate(ConcentrationForm::Consistent, &pair(1.0, 0.5, 1.2, 1000.0));
        let ji = pair_rate(ConcentrationForm::Consistent, &pair(0.5, 1.0, 1000.0, 1.2));
        assert!((vi * ij + vj * ji).abs() < 1e-18);
    }
    #[test]
    fn harmonic_mean_of_zero_is_zero() {
        assert_eq!(harmonic_mean(0.0, 0.0), 0.0);
        assert_eq!(harmonic_mean(0.0, 1.0), 0.0);
        assert!((harmonic_mean(1.0, 1.0) - 1.0).abs() < 1e-15);
    }
}
