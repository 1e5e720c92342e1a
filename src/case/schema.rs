//! The case-file schema (TOML). Every field states its unit and default; unknown
//! fields are rejected. See `verification/cases/still_water.toml` for an example.

use serde::{Deserialize, Serialize};

/// A whole case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub case: CaseInfo,
    pub domain: Domain,
    pub phases: Phases,
    /// Fluid blocks, filled in order with a square lattice.
    #[serde(default)]
    pub fluid: Vec<FluidBlock>,
    /// Walls as polylines of boundary particles.
    #[serde(default)]
    pub wall: Vec<WallLine>,
    pub numerics: Numerics,
    pub time: TimeSpec,
    /// The concentration equation (eqs. 21–23). Absent: C = 0 everywhere, not evolved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concentration: Option<ConcentrationSpec>,
    /// When `sph run` writes checkpoints (optional; not part of the case's
    /// identity: a run may resume under other checkpoint settings).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint: Option<CheckpointSpec>,
}

/// `[checkpoint]`: write a checkpoint into `OUT/checkpoints/` every `steps` steps
/// and/or every `seconds` of wall time, whichever comes first; `--checkpoint-steps`
/// and `--checkpoint-seconds` override these. No checkpoints unless one is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointSpec {
    /// Steps between checkpoints [-] (≥ 1). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// Wall time between checkpoints [s] (> 0). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seconds: Option<f64>,
    /// Checkpoints kept, the newest (1 ..= 100). Default 2.
    #[serde(default = "d_keep")]
    pub keep: usize,
}

/// Default number of checkpoints kept.
pub const DEFAULT_CHECKPOINTS_KEPT: usize = 2;
/// Most checkpoints a run may keep.
pub const MAX_CHECKPOINTS_KEPT: usize = 100;

fn d_keep() -> usize {
    DEFAULT_CHECKPOINTS_KEPT
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_unit(v: &f64) -> bool {
    *v == 1.0
}

fn is_false(v: &bool) -> bool {
    !*v
}

/// `[concentration]`: the discrete form, fixed particles, the initial field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConcentrationSpec {
    /// "consistent" (default: symmetric pairwise flux with the harmonic-mean D,
    /// conserves Σ C_i V_i) or "printed" (eq. 23 with m_j/ρ_i in its advective term).
    #[serde(default)]
    pub form: crate::physics::concentration::ConcentrationForm,
    /// Keep every particle where it starts and advance only C (pure diffusion on a
    /// fixed lattice: no flow update, no Shepard filter; Δt is the diffusive
    /// limit 0.125 h²/D_max alone). Default false.
    #[serde(default, skip_serializing_if = "is_false")]
    pub fixed_particles: bool,
    /// Divide the consistent form's pair flux by the lattice normalisation
    /// N̄_ij = ½(N_i + N_j), N_i = −½ Σ_j V_j r_ij² F_ij (`physics::concentration`):
    /// without it the measured D is 0.963 D at h = 1.3Δx. Default true.
    #[serde(default = "d_true")]
    pub normalise: bool,
    /// Initial field; absent: C = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialGaussian>,
}

/// A Gaussian initial field C = amplitude·exp(−((x−cx)² + (z−cz)²)/w²), with either
/// w² = 4·D·t0 (eq. 30 is t0 = 1 s) or an explicit `width` w [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialGaussian {
    /// Centre [m].
    pub cx: f64,
    pub cz: f64,
    /// Peak value [kg/m³]. Default 1 (eq. 30).
    #[serde(default = "d_amplitude")]
    pub amplitude: f64,
    /// Age t_0 [s] of the Gaussian: w² = 4 D t_0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t0: Option<f64>,
    /// D [m²/s] in w² = 4 D t_0. Default: phases.water.diffusivity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diffusivity: Option<f64>,
    /// Explicit width w [m] (instead of t0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
}

fn d_true() -> bool {
    true
}

fn d_amplitude() -> f64 {
    1.0
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseInfo {
    /// Case name (used in reports).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// Bounding box [m]; a fluid particle leaving it stops the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    pub x_min: f64,
    pub x_max: f64,
    pub z_min: f64,
    pub z_max: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phases {
    pub water: PhaseSpec,
    pub air: PhaseSpec,
}

/// Properties of one fluid phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Reference density ρ_0 [kg/m³] (water 1000, air 1.2).
    pub rho0: f64,
    /// Tait exponent γ [-] (water 7, air 1.4).
    pub gamma: f64,
    /// Kinematic viscosity ν [m²/s] (water 1e-6, air 1.5e-5).
    pub nu: f64,
    /// Reference sound speed c_0 [m/s]. Absent: water 10·√(g·H_water), air from
    /// β_air = β_water (Colagrossi & Landrini 2003).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c0: Option<f64>,
    /// Solute diffusivity D [m²/s] (eq. 21). Default 0: no diffusion.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub diffusivity: f64,
}

/// Which fluid a block holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FluidPhase {
    Water,
    Air,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    Rectangle,
    Circle,
}

/// A block of one fluid. A rectangle needs `x_min, x_max, z_min, z_max` [m]; a
/// circle `cx, cz, r` [m]. Blocks may not overlap, unless the later one sets
/// `replace = true`, which removes the earlier blocks' particles inside it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    pub phase: FluidPhase,
    pub shape: Shape,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cx: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    /// Carve this block out of earlier ones. Default false.
    #[serde(default)]
    pub replace: bool,
}

/// Which side of the polyline's direction the fluid lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Fluid to the left of the direction of travel (a counter-clockwise tank).
    #[default]
    Left,
    Right,
}

impl Side {
    /// The factor of a segment's normal (−t_z, t_x)/|t| that turns it to the fluid:
    /// +1 for fluid on the left of the direction of travel, −1 on the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// Unit tangent and unit normal (to the fluid side `sign`, [`Side::sign`]) of
/// segment s of the polyline `pts`.
pub fn segment_frame(pts: &[[f64; 2]], s: usize, sign: f64) -> ((f64, f64), (f64, f64)) {
    let (a, b) = (pts[s], pts[s + 1]);
    let (tx, tz) = (b[0] - a[0], b[1] - a[1]);
    let l = (tx * tx + tz * tz).sqrt();
    ((tx / l, tz / l), (-tz / l * sign, tx / l * sign))
}

/// A wall: a polyline of boundary particles at spacing Δb.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallLine {
    /// Vertices [[x, z], ...] [m], at least two.
    pub points: Vec<[f64; 2]>,
    /// Side of the fluid. Default "left".
    #[serde(default)]
    pub fluid_side: Side,
    /// Segments (0: points[0] → points[1], …) that are free-slip: no viscous
    /// stress on the fluid (the Adami walls' Cleary term left out; artificial
    /// viscosity and pressure kept). Default none: every segment no-slip.
    /// Adami walls only; a corner dummy is free-slip only if both its segments are.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub free_slip: Vec<usize>,
}

/// Numerical parameters. Only `dx` is required.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Particle spacing Δx [m].
    pub dx: f64,
    /// h/Δx [-]. Default 1.3.
    #[serde(default = "d_h_factor")]
    pub h_factor: f64,
    /// Courant number [-]. Default 0.2.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// Interface-term coefficient χ [-]. Default 0.08.
    #[serde(default = "d_chi")]
    pub chi: f64,
    /// Shepard filter period [steps], 0 = off. Default 30.
    #[serde(default = "d_shepard")]
    pub shepard_period: u32,
    /// "shepard" (default: the per-phase Shepard filter of SPHysics and the paper)
    /// or "conservative" (volume-conserving form, not in the paper: each phase's
    /// Σ m/ρ unchanged by the filter).
    #[serde(default)]
    pub shepard_form: crate::params::ShepardForm,
    /// Gravity g [m/s²] along −z. Default 9.81.
    #[serde(default = "d_gravity")]
    pub gravity: f64,
    /// "cleary" (default) or "printed".
    #[serde(default = "d_viscosity")]
    pub viscosity: crate::params::ViscosityForm,
    /// Surface tension coefficient σ [N/m] (air–water 0.072). Default 0 (off).
    #[serde(default)]
    pub sigma: f64,
    /// Divide the curvature by Morris's neighbour-count correction. Default false.
    #[serde(default)]
    pub curvature_correction: bool,
    /// Density-scaled CSF (Brackbill et al. 1992): the surface force density
    /// σκ∇c weighted by 2ρ_i/(ρ_0,l + ρ_0,g), so that it acts mostly on the water
    /// (same total force). Not in the paper. Default false.
    #[serde(default)]
    pub csf_density_scaled: bool,
    /// Divide the smoothed colour (12) by its kernel sum Σ_j V_j W_ij
    /// (Shepard-normalised), so that it is 1 throughout the water beside a wall
    /// too. As printed (false, the default), the truncated sum falls below 1 at a
    /// wall, and a wall's water gets a normal and, at a corner, a curvature and a
    /// CSF force (`docs/FINDINGS.md`). Not in the paper. Read only with σ > 0.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub csf_colour_normalised: bool,
    /// Background pressure P_b [Pa] in the momentum equation. Default 0.
    #[serde(default)]
    pub background_pressure: f64,
    /// Monaghan artificial viscosity α [-]. Default 0.
    #[serde(default)]
    pub alpha: f64,
    /// δ-SPH density diffusion δ [-] within each phase (not in the paper; 0.1 is
    /// the usual value). Default 0 (off).
    #[serde(default)]
    pub delta: f64,
    /// What the δ-SPH diffusion subtracts from ρ_j − ρ_i: "hydrostatic" (default:
    /// the pair's hydrostatic density difference, Fourtakas et al. 2019) or
    /// "consistent" (the renormalised density gradients of Antuono et al. 2010,
    /// `physics::density_gradient`). Read only with `delta` > 0.
    #[serde(default, skip_serializing_if = "crate::params::DeltaForm::is_hydrostatic")]
    pub delta_form: crate::params::DeltaForm,
    /// XSPH ε [-]. Default 0 (off).
    #[serde(default)]
    pub xsph: f64,
    /// Monaghan's (2000) artificial stress ε [-] against the tensile instability
    /// at negative pressure (`physics::artificial_stress`; 0.2 is his value).
    /// Default 0 (off).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub artificial_stress: f64,
    /// "volume" (default, consistent across phases) or "mass" (as printed).
    #[serde(default = "d_continuity")]
    pub continuity: crate::params::ContinuityForm,
    /// "paper" (default: momentum (6) with the χ term (8), continuity (5)) or
    /// "riemann" (the two-phase Riemann pair terms of Zhang et al. 2017 and
    /// Rezavand et al. 2020, `physics::riemann`; needs χ = 0 and the volume form).
    #[serde(default, skip_serializing_if = "crate::params::SchemeKind::is_paper")]
    pub scheme: crate::params::SchemeKind,
    /// κ_d [-] multiplying the pressure difference (p_i − p_j less its hydrostatic
    /// part) in the Riemann scheme's interface velocity u*, the scheme's density
    /// diffusion (`physics::riemann`). Default 1 (Zhang et al. 2017); 0 turns it
    /// off. Read only with `scheme = "riemann"`.
    #[serde(default = "crate::params::unit_scale", skip_serializing_if = "is_unit")]
    pub riemann_diffusion: f64,
    /// Also remove the CSF force's share of the equilibrium pressure difference
    /// from that term within a phase, as the hydrostatic share is (∇p = ρ a_CSF at
    /// rest; `physics::riemann`). Default false (Zhang et al. 2017's diffusion,
    /// which leaks a drop's Laplace jump: `docs/FINDINGS.md`). Read only with
    /// `scheme = "riemann"` and σ > 0.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub riemann_diffusion_csf: bool,
    /// κ_b [-] in place of κ_d for the pairs in the CSF band, where either
    /// particle carries an interface normal (`physics::riemann`). Default: unset
    /// (κ_d in the band too). 0 keeps the density diffusion out of the band, where
    /// at rest ∇p balances the CSF force; with κ_d = 0, 1 keeps it in the band
    /// only (`docs/FINDINGS.md`). Read only with `scheme = "riemann"` and σ > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub riemann_diffusion_band: Option<f64>,
    /// "pair" (default: the Riemann wall dissipation's velocity jump along the
    /// pair direction, u_R = −u_L) or "normal" (along the dummy's wall normal, the
    /// dissipative pressure applied along it, as SPHinXsys's fluid–wall terms:
    /// no dissipation from sliding along a wall; `physics::riemann_wall`). Read
    /// only with `scheme = "riemann"`.
    #[serde(default, skip_serializing_if = "crate::params::RiemannWallJump::is_pair")]
    pub riemann_wall_jump: crate::params::RiemannWallJump,
    /// "epec" (default: the paper's predictor–corrector, the predictor from
    /// rate(φ^n), two evaluations per step) or "pec" (PySPH's default: the
    /// predictor from the previous step's rate(φ^{n−½}), one evaluation per step).
    #[serde(default, skip_serializing_if = "crate::params::IntegratorKind::is_epec")]
    pub integrator: crate::params::IntegratorKind,
    /// "repulsive" (default: Monaghan & Kos / Rogers et al. force from one line of
    /// boundary particles) or "adami" (Adami et al. 2012 generalised wall: layers
    /// of dummy particles behind each wall line, pressure extrapolated per phase).
    #[serde(default = "d_wall_model")]
    pub wall_model: crate::params::WallModel,
    /// Calibration of the repulsive wall's strength: "balanced" (default: the
    /// initial lattice, its first row as high above the floor as placed, carries
    /// exactly the hydrostatic load at rest) or "sphysics"
    /// (SPHysics2D's A = 0.01 c²/h as it stands).
    #[serde(default, skip_serializing_if = "is_balanced")]
    pub wall_strength: crate::params::WallStrength,
    /// "partition" (default) or "printed" P(ξ).
    #[serde(default = "d_wall_tangential")]
    pub wall_tangential: crate::params::WallTangential,
    /// Boundary particle spacing Δb [m] of the repulsive model. Default Δx. The
    /// Adami model's dummy particles always sit on the Δx lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_spacing: Option<f64>,
    /// Still-water level z_0 [m] for ε(z). Default: top of the water blocks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub still_water_level: Option<f64>,
    /// Still-water depth h_0 [m] for ε(z). Default: height of the water blocks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub still_water_depth: Option<f64>,
    /// "square" (default: one cell-centred lattice of spacing Δx, mass ρ_0Δx²),
    /// "staggered" (SPHysics2D's: a second lattice shifted by (Δx/2, Δx/2), every
    /// particle of mass ½ρ_0Δx²; repulsive walls only) or "hexagonal" (a
    /// triangular lattice fitted to each block, same particle density; a `replace`
    /// block takes over the sites of the blocks it lies in; Adami walls only).
    #[serde(default, skip_serializing_if = "is_square")]
    pub lattice: crate::params::Lattice,
    /// Random displacement of every fluid particle from its lattice site, as a
    /// fraction of Δx in each direction (uniform in ±jitter·Δx), in [0, 0.5).
    /// Default 0 (the lattice). Deterministic for a given `jitter_seed`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub lattice_jitter: f64,
    /// Seed of the lattice jitter. Default 1.
    #[serde(default = "d_seed", skip_serializing_if = "is_default_seed")]
    pub jitter_seed: u64,
    /// Relaxation before t = 0 [s] (`crate::relax`): the case's own equations
    /// stepped this long with the velocities damped, then every velocity set to
    /// zero and the clock to 0. Default 0 (none: the run starts from the lattice).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub relax_time: f64,
    /// Damping time τ [s] of the relaxation: v ← v·exp(−Δt/τ) after each step.
    /// Required when `relax_time` > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relax_damping: Option<f64>,
}

fn is_balanced(v: &crate::params::WallStrength) -> bool {
    *v == crate::params::WallStrength::Balanced
}

fn is_square(v: &crate::params::Lattice) -> bool {
    *v == crate::params::Lattice::Square
}

fn d_seed() -> u64 {
    1
}
fn is_default_seed(v: &u64) -> bool {
    *v == 1
}

fn d_h_factor() -> f64 {
    1.3
}
fn d_cfl() -> f64 {
    0.2
}
fn d_chi() -> f64 {
    0.08
}
fn d_shepard() -> u32 {
    30
}
fn d_gravity() -> f64 {
    9.81
}
fn d_viscosity() -> crate::params::ViscosityForm {
    crate::params::ViscosityForm::Cleary
}
fn d_continuity() -> crate::params::ContinuityForm {
    crate::params::ContinuityForm::Volume
}
fn d_wall_model() -> crate::params::WallModel {
    crate::params::WallModel::Repulsive
}
fn d_wall_tangential() -> crate::params::WallTangential {
    crate::params::WallTangential::Partition
}

/// Time span and output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// End time [s].
    pub end: f64,
    /// Interval between output frames [s].
    pub output_interval: f64,
}
