//! The paper's pair core (Zamanipour et al. 2017, `numerics.scheme = "paper"`):
//! continuity (5) in the configured form (`continuity`) and the momentum bracket
//! of (6), `(P_i+P_j)/(ρ_iρ_j) + R_ij + Π_ij`, with Cleary's viscosity (7), the χ
//! interface term (8) between phases and, when α > 0, Monaghan's artificial
//! viscosity (`momentum::paper_bracket`). P includes the background pressure.

use crate::params::{ContinuityForm, PhaseConstants, SolverParams};
use crate::physics::continuity::continuity_term;
use crate::physics::momentum::{paper_bracket, BracketContext};
use crate::physics::pair::{Fields, Own, Pair, PairCore, Sums};
use crate::physics::viscosity::ViscousPair;

/// The coefficients of the paper's pair.
#[derive(Debug, Clone, Copy)]
pub struct PaperPair {
    pub continuity: ContinuityForm,
    pub bracket: BracketContext,
    /// P_b [Pa].
    pub background_pressure: f64,
    pub phases: [PhaseConstants; 2],
}

impl PaperPair {
    pub fn new(params: &SolverParams) -> Self {
        Self { continuity: params.continuity, bracket: BracketContext::new(params), background_pressure: params.background_pressure, phases: params.phases }
    }
}

impl PaperPair {
    /// The pair's continuity term (5) [kg/(m³ s)] (not symmetric in i and j).
    #[inline(always)]
    pub fn density_rate(&self, i: &Own, j: &Pair) -> f64 {
        continuity_term(self.continuity, j.m, i.rho, j.rho, j.v_dot_grad)
    }

    /// The bracket B_ij of (6) [Pa/(kg/m³)²]: bit for bit B_ji, every operation
    /// in it commutative under the swap (sums and products of two factors, 16·x
    /// exact), so `crate::symmetric_pass` computes it once per pair.
    #[inline(always)]
    pub fn symmetric_bracket(&self, i: &Own, j: &Pair, f: &Fields) -> f64 {
        let (ki, kj) = (&self.phases[i.phase], &self.phases[j.phase]);
        let pair = ViscousPair { nu_i: ki.nu, nu_j: kj.nu, rho_i: i.rho, rho_j: j.rho, v_dot_r: j.v_dot_r, r2: j.r2 };
        let pb = self.background_pressure;
        paper_bracket(&self.bracket, i.p + pb, j.p + pb, j.same, &pair, || 0.5 * (i.c + f.sound(j.j, j.rho, kj)))
    }
}

impl PairCore for PaperPair {
    #[inline(always)]
    fn bracket(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) -> f64 {
        s.drho += self.density_rate(i, j);
        self.symmetric_bracket(i, j, f)
    }

    fn describe(&self) -> String {
        let form = match self.continuity {
            ContinuityForm::Volume => "volume form",
            ContinuityForm::Mass => "mass form, as printed",
        };
        format!("paper's pair: continuity (5), {form}; momentum (6) with the χ interface term (8), χ(ρ_l−ρ_g)/(ρ_l+ρ_g) = {}; {}; P_b = {} Pa", self.bracket.chi_coef, self.bracket.describe(), self.background_pressure)
    }
}
