//! Resolved solver parameters: one documented struct, every field with its unit and
//! default (rapier style). Built from a case file by `case::setup`; the physics
//! modules read only this, never the case file.

use serde::{Deserialize, Serialize};

/// Per-fluid-phase constants (index 0 water, 1 air).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhaseConstants {
    /// Reference density ρ_0 [kg/m³]. Default water 1000, air 1.2.
    pub rho0: f64,
    /// Tait exponent γ [-]. Default water 7, air 1.4 (eq. 24).
    pub gamma: f64,
    /// Tait coefficient β = ρ_0 c_0²/γ [Pa].
    pub beta: f64,
    /// Reference sound speed c_0 [m/s]. Default water 10·√(g·H_water,max); air from β_air = β_water.
    pub c0: f64,
    /// Kinematic viscosity ν [m²/s]. Default water 1e-6, air 1.5e-5.
    pub nu: f64,
    /// Solute diffusivity D [m²/s] (eq. 21). Default 0 (no diffusion).
    #[serde(default)]
    pub diffusivity: f64,
}

/// Viscosity formulation (FORMULATION §1, eq. 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ViscosityForm {
    /// Cleary / Monaghan (2005) multi-viscosity, denominator |r|² + η² (default).
    Cleary,
    /// The paper's printed denominator h·|r|.
    Printed,
}

/// Continuity formulation (eq. 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContinuityForm {
    /// As printed: dρ_i/dt = Σ_j m_j v_ij·∇_iW_ij. Across the interface an air
    /// particle then sees the water neighbour's mass (833× its own), so its density
    /// responds √833 ≈ 29× too stiffly and the CFL step is violated: the still-water
    /// tank blows up within ten steps (see `tests/still_water.rs`).
    Mass,
    /// Volume form (Colagrossi & Landrini 2003): dρ_i/dt = ρ_i Σ_j (m_j/ρ_j) v_ij·∇_iW_ij,
    /// identical to the printed form within one phase and consistent across phases
    /// (default).
    Volume,
}

/// Form of the density filter applied every `shepard_period` steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShepardForm {
    /// Per-phase Shepard filter ρ_i ← Σ_j m_j W_ij / Σ_j (m_j/ρ_j) W_ij, as in
    /// SPHysics and the paper (default; `physics::shepard`).
    #[default]
    Shepard,
    /// Volume-conserving form (not in the paper): the volumes smoothed with
    /// symmetric weights W_ij/max(S_i, S_j), so that each phase's Σ m/ρ is
    /// unchanged (`physics::conservative_shepard`).
    Conservative,
}

/// Tangential weighting P(ξ) of the repulsive wall force (FORMULATION §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallTangential {
    /// P(ξ) = ½(1 + cos(πξ/Δb)), |ξ| < Δb: neighbouring boundary particles sum to
    /// exactly 1 along a straight wall (default; see `physics::repulsive_wall`).
    Partition,
    /// P(ξ) = ½(1 + cos(2πξ/Δb)), |ξ| < Δb, as printed; its sum along a wall
    /// oscillates between 0 and 2.
    Printed,
}

/// Wall model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallModel {
    /// Monaghan & Kos (1999) repulsive force with Rogers et al. (2009) modification
    /// (default): one line of boundary particles per wall.
    Repulsive,
    /// Generalised wall boundary condition of Adami, Hu & Adams (2012): several
    /// layers of fixed dummy particles behind each wall line, whose pressure is
    /// extrapolated from the fluid each rate evaluation, per phase
    /// (`physics::generalized_wall`).
    Adami,
}

/// Parameters of the repulsive wall force (FORMULATION §2). The Adami model uses
/// none of them (its dummy particles sit on the Δx lattice).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallParams {
    /// Boundary particle spacing Δb [m]. Default Δx.
    pub spacing: f64,
    /// Still-water level z_0 [m] used by ε(z). Default: top of the water blocks.
    pub still_water_level: f64,
    /// Still-water depth h_0 [m] used by ε(z). Default: height of the water blocks.
    pub still_water_depth: f64,
    /// Tangential weighting. Default `Partition`.
    pub tangential: WallTangential,
    /// s = 10√(g h_0)/c_0,water [-] in the strength A = 0.01(s c_i)²/h
    /// (`physics::repulsive_wall`; SPHysics2D's 1/β_coef). Absent (1) in a run.json
    /// written before it existed.
    #[serde(default = "unit_scale")]
    pub speed_scale: f64,
    /// Calibration κ [-] multiplying A: 1 for [`WallStrength::Sphysics`], 1/B for
    /// [`WallStrength::Balanced`] (`physics::repulsive_wall::balanced_calibration`).
    /// Absent (1) in a run.json written before it existed.
    #[serde(default = "unit_scale")]
    pub calibration: f64,
}

/// Calibration of the repulsive wall's strength A (`physics::repulsive_wall`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallStrength {
    /// A scaled so that the initial lattice's rows in front of a straight wall,
    /// the first as high above the floor as the case places it (`case::floor_gap`),
    /// carry exactly the hydrostatic load ρ_0 g h_0 of the still-water depth at rest
    /// (default): no launch at t = 0.
    #[default]
    Balanced,
    /// SPHysics2D's A = 0.01(s c)²/h as it stands: the floor pushes a resting
    /// column with 1.9× (square lattice) or 1.4× (staggered) its weight.
    Sphysics,
}

pub(crate) fn unit_scale() -> f64 {
    1.0
}

/// Initial arrangement of the fluid particles in each block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lattice {
    /// One square lattice of spacing Δx, cell-centred, mass ρ_0Δx² (default).
    #[default]
    Square,
    /// SPHysics2D's staggered ("BCC") lattice: the square lattice plus a copy
    /// shifted by (Δx/2, Δx/2), each particle of mass ½ρ_0Δx². The copy's points
    /// are those inside the block: on a block a whole number of Δx wide and high it
    /// has one column and one row fewer (as SPHysics2D's generator places them).
    Staggered,
    /// A triangular ("hexagonal") lattice fitted to each block (a circle: to its
    /// bounding square; a `replace` block takes over the sites inside it): rows
    /// about Δx·(√3/2)^½ apart, every other row shifted by half a spacing, the
    /// counts rounded so that the rows and columns fill the block exactly, each
    /// particle carrying its cell (mass ρ·Δx_h·Δz_h). The packing SPH keeps at rest
    /// under compression: a square lattice rearranges into it (docs/SCHEMES.md).
    Hexagonal,
}

/// Surface tension (CSF, Morris 2000; eqs. 9–20; `physics::surface_tension`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceTensionParams {
    /// Surface tension coefficient σ [N/m]; 0.072 for air–water.
    pub sigma: f64,
    /// Divide the curvature by Morris's neighbour-count correction. Default false.
    pub curvature_correction: bool,
    /// Density-scaled CSF: a_i = −2σκ_i n_i/(ρ_0,l + ρ_0,g) instead of −(σ/ρ_i)κ_i n_i
    /// (Brackbill, Kothe & Zemach 1992, §2: the smoothed delta function weighted by
    /// ρ/ρ̄ keeps the total force and moves it onto the heavy phase). Default false.
    #[serde(default)]
    pub density_scaled: bool,
    /// Divide the smoothed colour (12) by its kernel sum Σ_j V_j W_ij, so that it
    /// is 1 throughout the water beside walls too (`physics::surface_tension`).
    /// Default false; absent (false) in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub colour_normalised: bool,
}

/// Which discrete concentration equation (eqs. 21–23; `physics::concentration`)
/// to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ConcentrationForm {
    /// Symmetric pairwise flux with the harmonic-mean D and −C_i∇·v_i (default).
    #[default]
    Consistent,
    /// Eq. (23) as printed, with m_j/ρ_i in its advective term.
    Printed,
}

/// Resolved concentration parameters (the per-phase D lives in `PhaseConstants`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConcentrationParams {
    /// Discrete form. Default consistent.
    pub form: ConcentrationForm,
    /// Keep the particles fixed and advance only C (pure-diffusion studies).
    pub fixed_particles: bool,
    /// Whether C is evolved at all: some D > 0 or a non-zero initial field.
    pub active: bool,
    /// Divide the consistent form's flux by the pair's lattice normalisation N̄_ij.
    /// Default true.
    #[serde(default = "yes")]
    pub normalise: bool,
}

fn yes() -> bool {
    true
}

impl Default for ConcentrationParams {
    fn default() -> Self {
        Self { form: ConcentrationForm::Consistent, fixed_particles: false, active: false, normalise: true }
    }
}

/// Which scheme's terms an evaluation runs (`numerics.scheme`; resolved into its
/// pass list by `crate::scheme::Scheme`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SchemeKind {
    /// Zamanipour et al. (2017) as corrected in FORMULATION (default): momentum (6)
    /// with the χ interface term (8), continuity (5) in the configured form.
    #[default]
    Paper,
    /// Riemann-based multiphase pair terms (Zhang, Hu & Adams 2017; Rezavand, Zhang
    /// & Hu 2020; `physics::riemann`): interface pressure and velocity of the
    /// two-phase acoustic Riemann problem in momentum and continuity, no χ term.
    Riemann,
}

impl SchemeKind {
    pub fn is_paper(&self) -> bool {
        *self == SchemeKind::Paper
    }
}

/// The reference that δ-SPH's density diffusion subtracts from ρ_j − ρ_i
/// (`numerics.delta_form`; `physics::density_diffusion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DeltaForm {
    /// The hydrostatic density difference of the pair (Fourtakas et al. 2019;
    /// default).
    #[default]
    Hydrostatic,
    /// ½(⟨∇ρ⟩^L_i + ⟨∇ρ⟩^L_j)·(r_j − r_i) with the renormalised density gradients
    /// (Antuono et al. 2010): zero for any linear density field, at walls and
    /// interfaces too (`physics::density_gradient`).
    Consistent,
}

impl DeltaForm {
    pub fn is_hydrostatic(&self) -> bool {
        *self == DeltaForm::Hydrostatic
    }
}

/// The velocity jump of the Riemann scheme's wall dissipation
/// (`numerics.riemann_wall_jump`; `physics::riemann_wall`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RiemannWallJump {
    /// Along the pair direction d = (r_k − r_i)/r, u_R = −u_L (default; every
    /// committed run): a fluid particle sliding along a wall approaches the dummies
    /// ahead of it and is pushed back along d, a tangential drag.
    #[default]
    Pair,
    /// Along the dummy's wall normal n_k: jump 2 v_i·(−n_k), the dissipative
    /// pressure applied along n_k (the form SPHinXsys's fluid–wall terms evaluate),
    /// so tangential motion meets no dissipation.
    Normal,
}

impl RiemannWallJump {
    pub fn is_pair(&self) -> bool {
        *self == RiemannWallJump::Pair
    }
}

/// How a step advances the state (`numerics.integrator`; `crate::integrator`).
/// Both are the predictor–corrector φ^{n+1} = φ^n + Δt·rate(φ^{n+½}); they differ in
/// the rates of the predictor φ^{n+½} = φ^n + ½Δt·rate(·), in PySPH's names:
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Evaluate–predict–evaluate–correct (default; SPHysics, the paper): the
    /// predictor takes rate(φ^n), two evaluations per step.
    #[default]
    Epec,
    /// Predict–evaluate–correct (PySPH's `PECIntegrator`, the default of its WCSPH
    /// scheme): the predictor takes the previous step's rate(φ^{n−½}), one
    /// evaluation per step.
    Pec,
}

impl IntegratorKind {
    pub fn is_epec(&self) -> bool {
        *self == IntegratorKind::Epec
    }
}

/// Everything the time loop and the force evaluation need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverParams {
    /// Initial particle spacing Δx [m].
    pub dx: f64,
    /// Smoothing length h = h_factor·Δx [m]; h_factor default 1.3.
    pub h: f64,
    /// Courant number C_cfl [-]. Default 0.2.
    pub cfl: f64,
    /// Interface-term coefficient χ [-] (eq. 8). Default 0.08.
    pub chi: f64,
    /// Shepard filter period N [steps]; 0 disables. Default 30.
    pub shepard_period: u32,
    /// Filter form. Default `Shepard`; absent in a run.json written before it existed.
    #[serde(default)]
    pub shepard_form: ShepardForm,
    /// Gravity magnitude g [m/s²], acting along −z. Default 9.81.
    pub gravity: f64,
    /// Viscosity formulation. Default Cleary.
    pub viscosity: ViscosityForm,
    /// Background pressure P_b [Pa] added to every particle's pressure in the
    /// momentum equation only (Colagrossi & Landrini 2003). Default 0 (the paper).
    pub background_pressure: f64,
    /// Monaghan artificial viscosity α [-]. Default 0 (off).
    pub alpha: f64,
    /// δ-SPH density diffusion coefficient δ [-] (Molteni & Colagrossi 2009, with
    /// the hydrostatic correction of Fourtakas et al. 2019; same phase only).
    /// Default 0 (off, as in the paper); absent in a run.json written before it existed.
    #[serde(default)]
    pub delta: f64,
    /// What δ-SPH's diffusion subtracts from ρ_j − ρ_i. Default `Hydrostatic`;
    /// absent in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "DeltaForm::is_hydrostatic")]
    pub delta_form: DeltaForm,
    /// XSPH coefficient ε [-]. Default 0 (off).
    pub xsph: f64,
    /// Artificial stress ε [-] (Monaghan 2000). Default 0 (off); absent in a
    /// run.json written before it existed.
    #[serde(default)]
    pub artificial_stress: f64,
    /// Continuity formulation. Default `Volume` (the printed `Mass` is an option).
    pub continuity: ContinuityForm,
    /// Pair terms. Default `Paper`; absent in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "SchemeKind::is_paper")]
    pub scheme: SchemeKind,
    /// κ_d [-] multiplying the Riemann scheme's pressure-difference term in u*
    /// (its density diffusion, `physics::riemann`). Default 1 (Zhang et al.
    /// 2017); absent (1) in a run.json written before it existed.
    #[serde(default = "unit_scale")]
    pub riemann_diffusion: f64,
    /// Remove the CSF force's share of the equilibrium pressure difference from
    /// the Riemann density diffusion within a phase (`physics::riemann`). Default
    /// false; absent (false) in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub riemann_diffusion_csf: bool,
    /// κ_b [-] in place of κ_d for the pairs in the CSF band (either particle
    /// flagged with an interface normal, σ > 0; `physics::riemann`). Default None
    /// (κ_d there too); absent in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub riemann_diffusion_band: Option<f64>,
    /// Velocity jump of the Riemann scheme's wall dissipation. Default `Pair`;
    /// absent in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "RiemannWallJump::is_pair")]
    pub riemann_wall_jump: RiemannWallJump,
    /// Time integrator. Default `Epec`; absent in a run.json written before it existed.
    #[serde(default, skip_serializing_if = "IntegratorKind::is_epec")]
    pub integrator: IntegratorKind,
    /// Wall model. Default repulsive.
    pub wall_model: WallModel,
    /// Wall force parameters.
    pub wall: WallParams,
    /// Surface tension (CSF, Morris 2000; eqs. 9–20). σ = 0 (default) turns it off.
    pub surface_tension: SurfaceTensionParams,
    /// Concentration equation (eqs. 21–23; `physics::concentration`). Default off.
    #[serde(default)]
    pub concentration: ConcentrationParams,
    /// Fluid phase constants, index 0 water, 1 air.
    pub phases: [PhaseConstants; 2],
}

impl SolverParams {
    /// η² = 0.01 h² [m²], the regularisation in viscous and CFL terms.
    #[inline(always)]
    pub fn eta2(&self) -> f64 {
        0.01 * self.h * self.h
    }
    /// Largest per-phase diffusivity D_max [m²/s].
    pub fn max_diffusivity(&self) -> f64 {
        self.phases.iter().map(|k| k.diffusivity).fold(0.0, f64::max)
    }
    /// Interface-term prefactor χ (ρ_0,l − ρ_0,g)/(ρ_0,l + ρ_0,g) (eq. 8).
    pub fn interface_coefficient(&self) -> f64 {
        let (l, g) = (self.phases[0].rho0, self.phases[1].rho0);
        self.chi * (l - g) / (l + g)
    }
}
