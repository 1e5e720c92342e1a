//! Pressure term of the momentum equation, Zamanipour et al. (2017) eq. (6):
//! `dv_i/dt = −Σ_j m_j [(P_i+P_j)/(ρ_iρ_j) + Π_ij + R_ij] ∇_iW_ij + f`.
//! This file holds the `(P_i+P_j)/(ρ_iρ_j)` factor, [`bracket_with`] (a pressure part
//! plus the viscous terms) and [`paper_bracket`], the whole bracket of the paper's
//! scheme for one pair (Π_ij from `viscosity`, R_ij from
//! `interface_pressure`); `rates` sums it over fluid neighbours and the Adami walls'
//! dummy particles (`generalized_wall`) with the same function.

use crate::params::{SolverParams, ViscosityForm};
use crate::physics::interface_pressure::interface_pressure;
use crate::physics::viscosity::{artificial_viscosity, cleary_viscosity, ViscousPair};

/// `(P_i + P_j)/(ρ_i ρ_j)` [m²/s²·m³/kg = J/kg·m³/kg...], i.e. [Pa/(kg/m³)²].
#[inline(always)]
pub fn pressure_term(p_i: f64, p_j: f64, rho_i: f64, rho_j: f64) -> f64 {
    (p_i + p_j) / (rho_i * rho_j)
}

/// What the paper's bracket needs besides the pair: set once per evaluation.
#[derive(Debug, Clone, Copy)]
pub struct BracketContext {
    /// χ(ρ_0,l − ρ_0,g)/(ρ_0,l + ρ_0,g) [-] of the interface term (8).
    pub chi_coef: f64,
    pub viscosity: ViscosityForm,
    /// Monaghan's α [-] (0: no artificial viscosity).
    pub alpha: f64,
    /// h [m] and η² [m²].
    pub h: f64,
    pub eta2: f64,
    /// Whether the physical (Cleary) viscosity enters: false for a free-slip
    /// wall's dummy particles (pressure part and α only).
    pub viscous: bool,
}

impl BracketContext {
    /// The case's: χ's prefactor, viscosity form, α, h, η².
    pub fn new(params: &SolverParams) -> Self {
        Self { chi_coef: params.interface_coefficient(), viscosity: params.viscosity, alpha: params.alpha, h: params.h, eta2: params.eta2(), viscous: true }
    }

    /// The viscous part, for a scheme's description.
    pub fn describe(&self) -> String {
        let visc = match self.viscosity {
            ViscosityForm::Cleary => "Cleary viscosity (7), |r|² + η² denominator",
            ViscosityForm::Printed => "Cleary viscosity (7), printed h|r| denominator",
        };
        if self.alpha != 0.0 {
            format!("{visc}; Monaghan artificial viscosity α = {}", self.alpha)
        } else {
            visc.to_string()
        }
    }
}

/// A pair's bracket given its pressure part [Pa/(kg/m³)²]: `pressure + Π_ij`, the
/// case's viscosity (7) plus, when α > 0, Monaghan's term; `c_mean` gives
/// ½(c_i + c_j) [m/s] and is called only then. Every scheme's bracket, fluid or
/// wall pair, ends here.
#[inline(always)]
pub fn bracket_with(ctx: &BracketContext, pressure: f64, pair: &ViscousPair, c_mean: impl FnOnce() -> f64) -> f64 {
    ViscousTerms::new(ctx, pair, c_mean).bracket(pressure)
}

/// A pair's viscous terms [Pa/(kg/m³)²]: the case's viscosity (7) (None for a
/// free-slip wall's dummy particle) and Monaghan's term (None when α = 0). Both
/// are symmetric in i and j bit for bit, so one pair's two sides share them.
#[derive(Debug, Clone, Copy)]
pub struct ViscousTerms {
    pub cleary: Option<f64>,
    pub monaghan: Option<f64>,
}

impl ViscousTerms {
    /// The terms of `pair`; `c_mean` as in [`bracket_with`].
    #[inline(always)]
    pub fn new(ctx: &BracketContext, pair: &ViscousPair, c_mean: impl FnOnce() -> f64) -> Self {
        Self {
            cleary: ctx.viscous.then(|| cleary_viscosity(ctx.viscosity, pair, ctx.h, ctx.eta2)),
            monaghan: (ctx.alpha != 0.0).then(|| artificial_viscosity(ctx.alpha, c_mean(), 0.5 * (pair.rho_i + pair.rho_j), pair, ctx.h, ctx.eta2)),
        }
    }

    /// The bracket `pressure + Π_ij` (the viscosity added first, then Monaghan's term).
    #[inline(always)]
    pub fn bracket(self, pressure: f64) -> f64 {
        let bracket = self.cleary.map_or(pressure, |c| pressure + c);
        self.monaghan.map_or(bracket, |m| bracket + m)
    }
}

/// One pair's bracket `(P_i+P_j)/(ρ_iρ_j) + R_ij + Π_ij` [Pa/(kg/m³)²] of the paper's
/// scheme. `p_i`, `p_j` include any background pressure; `same_phase` switches R_ij
/// off (always true for a wall's dummy particle); `c_mean` as in [`bracket_with`].
#[inline(always)]
pub fn paper_bracket(ctx: &BracketContext, p_i: f64, p_j: f64, same_phase: bool, pair: &ViscousPair, c_mean: impl FnOnce() -> f64) -> f64 {
    let pt = pressure_term(p_i, p_j, pair.rho_i, pair.rho_j);
    bracket_with(ctx, pt + interface_pressure(ctx.chi_coef, pt, same_phase), pair, c_mean)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn symmetric_in_i_and_j() {
        assert_eq!(pressure_term(10.0, 20.0, 1000.0, 1.2), pressure_term(20.0, 10.0, 1.2, 1000.0));
        assert_eq!(pressure_term(1000.0, 1000.0, 1000.0, 1000.0), 0.002);
    }
    #[test]
    fn bracket_adds_the_interface_term_only_between_phases() {
        let ctx = BracketContext { chi_coef: 0.08, viscosity: ViscosityForm::Cleary, alpha: 0.0, h: 0.026, eta2: 0.01 * 0.026 * 0.026, viscous: true };
        let pair = ViscousPair { nu_i: 1e-6, nu_j: 1.5e-5, rho_i: 1000.0, rho_j: 1.2, v_dot_r: 0.0, r2: 4e-4 };
        let same = paper_bracket(&ctx, 100.0, 50.0, true, &pair, || unreachable!());
        let cross = paper_bracket(&ctx, 100.0, 50.0, false, &pair, || unreachable!());
        assert_eq!(same, pressure_term(100.0, 50.0, 1000.0, 1.2));
        assert!((cross / same - 1.08).abs() < 1e-12);
    }
}
