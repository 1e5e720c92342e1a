//! δ-SPH density diffusion, an option beyond Zamanipour et al. (2017), who have
//! none: Molteni & Colagrossi (2009), with the hydrostatic correction of Fourtakas,
//! Dominguez, Vacondio & Rogers (2019, Comput. Fluids 190) so that a fluid at rest
//! under gravity is not diffused away from its hydrostatic density; applied only
//! between particles of the same phase (the multiphase use of Hammani et al. 2020,
//! Ocean Eng. 201): the density jump at the interface is physical.
//!
//! `D_i = δ h c_0 Σ_j ψ_ji·∇_iW_ij V_j`, `ψ_ji = 2(ρ_j − ρ_i − ρ^H_ji) r_ji/(|r_ij|² + η²)`,
//! `ρ^H_ji = ρ_0[(1 + ρ_0 g (z_i − z_j)/β)^{1/γ} − 1]` (the hydrostatic density of j
//! relative to i under the Tait EOS (24)), `V_j = m_j/ρ_j`, c_0 and ρ_0, β, γ of the
//! pair's phase. With ∇_iW_ij = F r_ij this is
//! `−2 δ h c_0 (ρ_j − ρ_i − ρ^H_ji) F |r|²/(|r|² + η²) V_j` per pair.
//! `numerics.delta` = δ, 0 by default (off, as in the paper); 0.1 is the usual value.
//!
//! With `numerics.delta_form = "consistent"` the reference subtracted is Antuono,
//! Colagrossi, Marrone & Molteni's (2010, Comput. Phys. Commun. 181:532, §2)
//! instead: `ψ_ji = 2(ρ_j − ρ_i) r_ji/|r_ij|² − (⟨∇ρ⟩^L_i + ⟨∇ρ⟩^L_j)`, with the
//! renormalised gradients of `physics::density_gradient` (same phase), which
//! vanishes for any linear density field, the hydrostatic one included, however
//! the support is cut. Per pair `−δ h c_0 F V_j [2(ρ_j − ρ_i) − (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·r_ji]`
//! (no η: F r² is bounded as r → 0, and an η² in one of the two parts would
//! leave a linear field a residual).

use crate::params::{DeltaForm, PhaseConstants, SolverParams};
use crate::physics::pair::{Fields, Own, Pair, PairTerm, Sums};

/// One same-phase pair for the diffusion term.
#[derive(Debug, Clone, Copy)]
pub struct DiffusionPair {
    /// ρ_j − ρ_i [kg/m³].
    pub rho_ji: f64,
    /// z_i − z_j [m].
    pub z_ij: f64,
    /// Kernel gradient factor F = (dW/dr)/r [1/m⁴] (∇_iW_ij = F r_ij).
    pub f: f64,
    /// |r_ij|² and |r_ij|² + η² [m²].
    pub r2: f64,
    pub r2_eta: f64,
    /// V_j = m_j/ρ_j [m²].
    pub v_j: f64,
}

/// Hydrostatic density of j relative to i [kg/m³], gravity g [m/s²] along −z.
#[inline(always)]
pub fn hydrostatic_density_difference(z_ij: f64, g: f64, k: &PhaseConstants) -> f64 {
    k.rho0 * ((1.0 + k.rho0 * g * z_ij / k.beta).powf(1.0 / k.gamma) - 1.0)
}

/// Terms of the binomial series used by [`HydrostaticDensity`].
pub const SERIES_TERMS: usize = 10;
/// Largest |x| = |ρ_0 g z_ij/β| at which the series replaces `powf` [-]: its
/// truncation error there is below 1e-17 of the result (a pair at 2h apart in
/// water at c_0 = 10√(gH) has |x| ≈ 2h/(7·100·H) < 1e-3).
pub const SERIES_MAX: f64 = 1e-2;

/// The hydrostatic density difference of one phase, ρ_0((1 + x)^{1/γ} − 1) with
/// x = ρ_0 g z_ij/β, evaluated by its binomial series Σ_k C(1/γ, k) x^k (Horner,
/// [`SERIES_TERMS`] terms) for |x| ≤ [`SERIES_MAX`] and by `exp_m1(ln_1p(x)/γ)`
/// beyond: one `powf` per pair was 40 % of a δ-SPH step. Both are accurate to
/// ~1e-16 relative; [`hydrostatic_density_difference`]'s `(1 + x)^{1/γ} − 1`
/// loses digits to cancellation (~1e-16/|x| relative: 1e-11 at x = 1e-5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticDensity {
    rho0: f64,
    /// ρ_0 g/β [1/m].
    slope: f64,
    inv_gamma: f64,
    /// C(1/γ, k + 1), k = 0..SERIES_TERMS.
    coef: [f64; SERIES_TERMS],
}

impl HydrostaticDensity {
    pub fn new(g: f64, k: &PhaseConstants) -> Self {
        let a = 1.0 / k.gamma;
        let mut coef = [0.0; SERIES_TERMS];
        let mut c = 1.0;
        for (n, slot) in coef.iter_mut().enumerate() {
            c *= (a - n as f64) / (n as f64 + 1.0);
            *slot = c;
        }
        Self { rho0: k.rho0, slope: k.rho0 * g / k.beta, inv_gamma: a, coef }
    }

    /// Hydrostatic density of j relative to i [kg/m³]; `z_ij` = z_i − z_j [m].
    #[inline(always)]
    pub fn at(&self, z_ij: f64) -> f64 {
        let x = self.slope * z_ij;
        if x.abs() <= SERIES_MAX {
            let mut acc = self.coef[SERIES_TERMS - 1];
            for &c in self.coef[..SERIES_TERMS - 1].iter().rev() {
                acc = c + x * acc;
            }
            self.rho0 * (x * acc)
        } else {
            self.rho0 * (self.inv_gamma * x.ln_1p()).exp_m1()
        }
    }
}

/// dρ_i/dt contribution of one same-phase pair [kg/(m³ s)]; `delta_h_c0` = δ h c_0 [m²/s].
#[inline(always)]
pub fn density_diffusion(delta_h_c0: f64, pair: &DiffusionPair, hydro: &HydrostaticDensity) -> f64 {
    let psi = pair.rho_ji - hydro.at(pair.z_ij);
    -2.0 * delta_h_c0 * psi * pair.f * pair.r2 / pair.r2_eta * pair.v_j
}

/// dρ_i/dt contribution of one same-phase pair in the consistent form
/// [kg/(m³ s)]; `grad_sum_dot_rji` = (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(r_j − r_i) [kg/m³].
#[inline(always)]
pub fn consistent_density_diffusion(delta_h_c0: f64, pair: &DiffusionPair, grad_sum_dot_rji: f64) -> f64 {
    -delta_h_c0 * pair.f * pair.v_j * (2.0 * pair.rho_ji - grad_sum_dot_rji)
}

/// The δ-SPH term of a scheme's pass list, per phase.
#[derive(Debug, Clone, Copy)]
pub struct DeltaSph {
    /// δ [-].
    pub delta: f64,
    /// The reference subtracted from ρ_j − ρ_i.
    pub form: DeltaForm,
    /// δ h c_0 of each fluid phase [m²/s].
    pub delta_h_c0: [f64; 2],
    pub hydro: [HydrostaticDensity; 2],
    /// η² [m²].
    pub eta2: f64,
}

impl DeltaSph {
    /// The term, or None when δ = 0.
    pub fn from_params(params: &SolverParams) -> Option<Self> {
        let delta_h = params.delta * params.h;
        (delta_h != 0.0).then(|| Self {
            delta: params.delta,
            form: params.delta_form,
            delta_h_c0: params.phases.map(|k| delta_h * k.c0),
            hydro: params.phases.map(|k| HydrostaticDensity::new(params.gravity, &k)),
            eta2: params.eta2(),
        })
    }
}

impl PairTerm for DeltaSph {
    /// Same-phase pairs only, into `s.ddiff` (kept apart from the flow's dρ/dt).
    #[inline(always)]
    fn add(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) {
        if j.same {
            let pair = DiffusionPair { rho_ji: j.rho - i.rho, z_ij: j.rz, f: j.f, r2: j.r2, r2_eta: j.r2 + self.eta2, v_j: f.volume[j.j] };
            s.ddiff += match self.form {
                DeltaForm::Hydrostatic => density_diffusion(self.delta_h_c0[i.phase], &pair, &self.hydro[i.phase]),
                DeltaForm::Consistent => {
                    let (gi, gj) = (f.density_gradient[i.i], f.density_gradient[j.j]);
                    // r_ji = −r_ij
                    let g_dot = -((gi[0] + gj[0]) * j.rx + (gi[1] + gj[1]) * j.rz);
                    consistent_density_diffusion(self.delta_h_c0[i.phase], &pair, g_dot)
                }
            };
        }
    }

    fn describe(&self, out: &mut Vec<String>) {
        out.push(match self.form {
            DeltaForm::Hydrostatic => format!("δ-SPH density diffusion (Molteni & Colagrossi 2009, hydrostatic correction of Fourtakas et al. 2019), same phase only, δ = {}", self.delta),
            DeltaForm::Consistent => format!("δ-SPH density diffusion, consistent form (Antuono et al. 2010: renormalised density gradients of the own phase), same phase only, δ = {}", self.delta),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::{tait_beta, tait_density};
    fn water() -> PhaseConstants {
        PhaseConstants { rho0: 1000.0, gamma: 7.0, beta: tait_beta(1000.0, 20.0, 7.0), c0: 20.0, nu: 1e-6, diffusivity: 0.0 }
    }
    #[test]
    fn hydrostatic_pair_gives_no_flux_and_a_denser_neighbour_raises_the_density() {
        let k = water();
        let g = 9.81;
        // j is 0.01 m below i: its hydrostatic pressure is ρ_0 g 0.01 higher.
        let (zi, zj) = (0.5, 0.49);
        let pi = 1000.0;
        let rho_i = tait_density(pi, &k);
        let rho_j = tait_density(pi + k.rho0 * g * (zi - zj), &k);
        let base = DiffusionPair { rho_ji: rho_j - rho_i, z_ij: zi - zj, f: -5.0e4, r2: 1e-4, r2_eta: 1.01e-4, v_j: 1e-4 };
        let dhc = 0.1 * 0.013 * 20.0;
        let denser = DiffusionPair { rho_ji: base.rho_ji + 1.0, ..base };
        let unit = density_diffusion(dhc, &denser, &HydrostaticDensity::new(g, &k));
        assert!(unit > 0.0);
        // ρ^H is taken about ρ_0 rather than ρ_i: the hydrostatic pair's residual is
        // second order (p_i Δp/β²), here below 1 % of a 1 kg/m³ excess.
        assert!(density_diffusion(dhc, &base, &HydrostaticDensity::new(g, &k)).abs() < 1e-2 * unit);
        // without the correction the same pair would diffuse its ρ_0 g Δz/c_0² = 0.245 kg/m³ hydrostatic jump
        assert!((base.rho_ji - 0.245).abs() < 0.01);
        assert!(density_diffusion(0.0, &denser, &HydrostaticDensity::new(g, &k)) == 0.0);
    }

    #[test]
    fn series_matches_powf_to_round_off() {
        let air = PhaseConstants { rho0: 1.2, gamma: 1.4, beta: tait_beta(1000.0, 20.0, 7.0), c0: 20.0, nu: 1.5e-5, diffusivity: 0.0 };
        for k in [water(), air] {
            let hd = HydrostaticDensity::new(9.81, &k);
            for &z in &[0.0, 1e-4, -3e-3, 0.026, -0.026, 1.0, -5.0, 40.0] {
                // accurate reference without the cancellation of (1 + x)^{1/γ} − 1
                let x = k.rho0 * 9.81 * z / k.beta;
                let exact = k.rho0 * (x.ln_1p() / k.gamma).exp_m1();
                let (a, printed) = (hd.at(z), hydrostatic_density_difference(z, 9.81, &k));
                assert!((a - exact).abs() <= 1e-14 * exact.abs(), "z = {z}: {a} vs {exact}");
                assert!((printed - exact).abs() <= (1e-15 / x.abs().max(1e-300) + 1e-15) * exact.abs(), "z = {z}: printed {printed}");
            }
        }
    }
}
