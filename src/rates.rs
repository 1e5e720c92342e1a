//! Rate evaluation: the passes before the force pass (pressures (24), sound
//! speeds, the concentration normalisation) and the fused force pass, one gather
//! loop per fluid particle over the terms its [`Scheme`] lists (`crate::scheme`):
//! the pair core (continuity (5) and momentum (6)–(8) of Zamanipour et al. 2017,
//! or the Riemann pair), the optional pair terms (δ-SPH, the solute flux (23),
//! XSPH), the wall model, the body terms — and the CFL viscous-speed term of the
//! time-step limit. Pair geometry (r_ij, |r_ij|, ∇_iW_ij) is computed once per pair
//! (`physics::pair`) and shared by every term. Each particle writes only its own
//! rates, in neighbour order, so results are bit-identical on any thread count.

use crate::kernel::{GradFactor, SUPPORT};
use crate::neighbours::NeighbourList;
use crate::params::{DeltaForm, SchemeKind, SolverParams, WallModel};
use crate::particles::Particles;
use crate::physics::concentration::{self, ConcentrationForm};
use crate::physics::eos::{sound_speed, tait_pressure};
use crate::physics::generalized_wall::{AdamiWalls, GeneralizedWalls};
use crate::physics::pair::{Fields, Own, PairCore, PairTerm, Sums, WallTerm};
use crate::physics::riemann_wall::MirrorWalls;
use crate::physics::surface_tension::{InterfaceFields, Pairs};
use crate::scheme::{Core, Scheme, Walls};
use crate::symmetric_pass::{self, PairBuffer, SharedCore};
use rayon::prelude::*;

/// Rates of one fluid particle.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rate {
    /// dv_x/dt [m/s²].
    pub ax: f64,
    /// dv_z/dt [m/s²].
    pub az: f64,
    /// dρ/dt [kg/(m³ s)].
    pub drho: f64,
    /// dC/dt [kg/(m³ s)] (zero when the concentration is off).
    pub dconc: f64,
    /// max_j h|v_ij·r_ij|/(r²+η²) [m/s], for the CFL limit.
    pub visc_speed: f64,
    /// XSPH velocity correction ε Σ_j (m_j/ρ̄_ij)(v_j − v_i)W_ij [m/s] (zero when off).
    pub xsph_vx: f64,
    pub xsph_vz: f64,
}

/// Update pressure from density with the Tait EOS (24), per phase.
pub fn update_pressure(p: &mut Particles, params: &SolverParams) {
    let n = p.n_fluid;
    let (rho, phase) = (&p.rho, &p.phase);
    p.p[..n].par_iter_mut().enumerate().for_each(|(i, pi)| {
        *pi = tait_pressure(rho[i], &params.phases[phase[i].fluid_index()]);
    });
}

/// The per-particle fields of one evaluation in one pass over the fluid
/// particles: the pressures (24) into `p.p`, the volumes V_i = m_i/ρ_i into
/// `volume` and, when [`needs_sound_speeds`], the sound speeds
/// c_i = c_0(ρ_i/ρ_0)^((γ−1)/2) into `sound` (one `powf` per particle instead of
/// one per pair; left empty otherwise) — the values of [`update_pressure`] and
/// `particles::fluid_volumes`, in one parallel region.
pub fn particle_fields(p: &mut Particles, params: &SolverParams, volume: &mut Vec<f64>, sound: &mut Vec<f64>) {
    let n = p.n_fluid;
    volume.resize(n, 0.0);
    sound.clear();
    let (rho, mass, phase) = (&p.rho[..n], &p.mass[..n], &p.phase[..n]);
    let k = |i: usize| &params.phases[phase[i].fluid_index()];
    if needs_sound_speeds(params) {
        sound.resize(n, 0.0);
        (&mut p.p[..n], &mut volume[..], &mut sound[..]).into_par_iter().enumerate().for_each(|(i, (pi, v, c))| {
            *pi = tait_pressure(rho[i], k(i));
            *v = mass[i] / rho[i];
            *c = sound_speed(rho[i], k(i));
        });
    } else {
        (&mut p.p[..n], &mut volume[..]).into_par_iter().enumerate().for_each(|(i, (pi, v))| {
            *pi = tait_pressure(rho[i], k(i));
            *v = mass[i] / rho[i];
        });
    }
}

/// Whether the force pass needs the sound speed of every particle (artificial
/// viscosity, the Adami walls' terms or the Riemann scheme).
pub fn needs_sound_speeds(params: &SolverParams) -> bool {
    params.alpha != 0.0 || params.wall_model == WallModel::Adami || params.scheme == SchemeKind::Riemann
}

/// The concentration's lattice normalisation N_i per fluid particle
/// (`physics::concentration::normalisation`) when the consistent form with
/// normalisation is on; otherwise `out` is left empty (N̄_ij = 1). Each pair's F
/// is computed here, as `neighbours::PairKernel` computes it (same function of
/// the same |r_ij|²), rather than read from a pass of its own.
pub fn concentration_norms(pairs: &Pairs, params: &SolverParams, out: &mut Vec<f64>) {
    let Pairs { p, nl, volume, .. } = *pairs;
    out.clear();
    if !needs_concentration_norms(params) {
        return;
    }
    out.resize(p.n_fluid, 1.0);
    let eta2 = params.eta2();
    let (grad, r_max2) = (GradFactor::new(params.h), (SUPPORT * params.h) * (SUPPORT * params.h));
    out.par_iter_mut().enumerate().for_each(|(i, n)| {
        let (xi, zi) = (p.x[i], p.z[i]);
        let mut sum = -0.0;
        for block in nl.fluid(i).chunks(NORM_BLOCK) {
            // the block's neighbours (padded with particle i itself: r = 0, unused)
            let (mut x, mut z, mut v) = ([xi; NORM_BLOCK], [zi; NORM_BLOCK], [0.0; NORM_BLOCK]);
            for (k, &j) in block.iter().enumerate() {
                let j = j as usize;
                (x[k], z[k], v[k]) = (p.x[j], p.z[j], volume[j]);
            }
            // every entry's term without a branch: beyond the support F = −0.0 and the
            // term is −0.0, which leaves any sum as it is (the skipped pair of a filter)
            let mut term = [0.0; NORM_BLOCK];
            for k in 0..NORM_BLOCK {
                let (rx, rz) = (xi - x[k], zi - z[k]);
                let r2 = rx * rx + rz * rz;
                let f = grad.at(r2.sqrt());
                let f = if r2 < r_max2 { f } else { -0.0 };
                term[k] = concentration::norm_term(v[k], r2, f * r2 / (r2 + eta2));
            }
            // added in list order
            for &t in &term[..block.len()] {
                sum += t;
            }
        }
        *n = concentration::normalised(sum);
    });
}

/// Neighbours per block of [`concentration_norms`]: each block's terms are
/// formed in one branch-free loop over fixed-size arrays (so the compiler may
/// take two square roots and divisions at a time), then added in list order.
const NORM_BLOCK: usize = 4;

/// Whether the concentration's consistent form with its normalisation is on.
pub fn needs_concentration_norms(params: &SolverParams) -> bool {
    let c = &params.concentration;
    c.active && c.normalise && c.form == ConcentrationForm::Consistent
}

/// Per-particle fields computed in passes before the force pass: the Adami
/// wall states and, with surface tension on, the colour/normal/curvature fields.
#[derive(Debug, Clone, Copy)]
pub struct AuxFields<'a> {
    pub walls: &'a GeneralizedWalls,
    /// Required when σ > 0.
    pub interface: Option<&'a InterfaceFields>,
    /// Concentration normalisation N_i ([`concentration_norms`]); empty: N̄_ij = 1.
    pub conc_norm: &'a [f64],
    /// Sound speeds c_i ([`particle_fields`]); empty: computed where needed.
    pub sound: &'a [f64],
    /// Renormalised density gradients ([`density_gradients`]); empty unless δ-SPH's consistent form is on.
    pub density_gradient: &'a [[f64; 2]],
}

/// Whether the passes need the kernel values W as well as F (the colour pass of
/// the surface tension).
pub fn needs_kernel_values(params: &SolverParams) -> bool {
    params.surface_tension.sigma > 0.0
}

/// Whether a pass before the force pass reads the pairs' F and W from
/// `neighbours::PairKernel` (the surface tension's and the renormalised density
/// gradients'; the concentration normalisation and the force pass compute their own).
pub fn needs_pair_kernel(params: &SolverParams) -> bool {
    needs_kernel_values(params) || needs_density_gradient(params)
}

/// Whether δ-SPH's consistent form is on (it reads the renormalised density gradients).
pub fn needs_density_gradient(params: &SolverParams) -> bool {
    params.delta > 0.0 && params.delta_form == DeltaForm::Consistent
}

/// The renormalised density gradients of δ-SPH's consistent form
/// (`physics::density_gradient`) into `out`; left empty when the form is off.
pub fn density_gradients(pairs: &Pairs, params: &SolverParams, out: &mut Vec<[f64; 2]>) {
    if !needs_density_gradient(params) {
        out.clear();
        return;
    }
    let Pairs { p, nl, kernel, volume } = *pairs;
    crate::physics::density_gradient::compute(p, nl, kernel, volume, out);
}

/// Where the force pass puts each fluid particle's rates as it forms them: into
/// `out` ([`Store`]), or into `out` and on to per-particle work fused with the
/// pass (`stage::FinalStage`, `timestep::LimitsSink`), whose results it combines.
pub trait RateSink: Send {
    /// What the sink found over all particles.
    type Report;
    /// Form every fluid particle's rates with `rate_of(i)` (in parallel, each
    /// once, independently of how the particles are split) into `out[i]`.
    fn drain<F: Fn(usize) -> Rate + Sync + Send>(self, out: &mut [Rate], rate_of: F) -> Self::Report;
}

/// The rates into `out`, nothing more.
#[derive(Debug, Clone, Copy)]
pub struct Store;

impl RateSink for Store {
    type Report = ();
    fn drain<F: Fn(usize) -> Rate + Sync + Send>(self, out: &mut [Rate], rate_of: F) {
        out.par_iter_mut().enumerate().for_each(|(i, r)| *r = rate_of(i));
    }
}

/// Evaluate all rates given the auxiliary fields of this state, with the terms of
/// `scheme`, into `out` and on through `sink`: one fused gather pass, generic over
/// the pair core and the wall model so that the choice is made once per
/// evaluation, not per pair.
pub fn evaluate_with<S: RateSink>(pairs: &Pairs, aux: &AuxFields, scheme: &Scheme, buf: &mut PairBuffer, out: &mut Vec<Rate>, sink: S) -> S::Report {
    let Pairs { p, nl, volume, .. } = *pairs;
    let fields = Fields { p, volume, sound: aux.sound, conc_norm: aux.conc_norm, interface: aux.interface, density_gradient: aux.density_gradient };
    out.resize(p.n_fluid, Rate::default());
    let params = &scheme.params;
    let walls = WallModels { adami: AdamiWalls { params, states: aux.walls }, mirror: MirrorWalls { params } };
    // each pair's symmetric part once (bit-identical to the pair loop) where the
    // scheme allows it
    let symmetric = symmetric_pass::applies(scheme);
    let pass = Pass { nl, fields, scheme, symmetric };
    match &scheme.core {
        Core::Paper(c) => pass.with_walls(c, &walls, buf, out, sink),
        Core::Riemann(c) => pass.with_walls(c, &walls, buf, out, sink),
    }
}

/// The wall models whose terms need more than the scheme's parameters.
struct WallModels<'a> {
    adami: AdamiWalls<'a>,
    mirror: MirrorWalls<'a>,
}

/// What the fused pass reads (it computes each pair's F itself, as
/// `neighbours::PairKernel` does, rather than reading it back from memory).
struct Pass<'a> {
    nl: &'a NeighbourList,
    fields: Fields<'a>,
    scheme: &'a Scheme,
    /// Run the symmetric pass (`crate::symmetric_pass`), else the pair loop.
    symmetric: bool,
}

impl Pass<'_> {
    /// The pass of `core` with the scheme's wall model: the symmetric pass or the pair loop.
    fn with_walls<C: PairCore + SharedCore, S: RateSink>(&self, core: &C, walls: &WallModels, buf: &mut PairBuffer, out: &mut [Rate], sink: S) -> S::Report {
        let (nl, fields, scheme) = (self.nl, &self.fields, self.scheme);
        let shared = symmetric_pass::Pass { nl, fields, scheme, core };
        match (&scheme.walls, self.symmetric) {
            (Walls::Repulsive(w), true) => shared.run(w, buf, out, sink),
            (Walls::Adami, true) => shared.run(&walls.adami, buf, out, sink),
            (Walls::Mirror, true) => shared.run(&walls.mirror, buf, out, sink),
            (Walls::Repulsive(w), false) => self.run(core, w, out, sink),
            (Walls::Adami, false) => self.run(core, &walls.adami, out, sink),
            (Walls::Mirror, false) => self.run(core, &walls.mirror, out, sink),
        }
    }

    fn run<C: PairCore, W: WallTerm, S: RateSink>(&self, core: &C, walls: &W, out: &mut [Rate], sink: S) -> S::Report {
        let Self { nl, fields, scheme, .. } = self;
        let phases = &scheme.params.phases;
        sink.drain(out, |i| {
            let own = fields.own(i, phases);
            let mut s = Sums::default();
            for &j in nl.fluid(i) {
                let pair = fields.pair(&own, j as usize, &scheme.grad, scheme.r_max2);
                // momentum (6): −m_j B_ij ∇_iW_ij, B_ij from the scheme's core
                let bracket = core.bracket(&own, &pair, fields, &mut s);
                scheme.terms.add(&own, &pair, fields, &mut s);
                s.ax -= pair.m * bracket * pair.gx;
                s.az -= pair.m * bracket * pair.gz;
                s.visc_speed = s.visc_speed.max(pair.cfl_speed(scheme.params.h, scheme.eta2));
            }
            walls.add(&own, nl.walls(i), fields, &mut s);
            finish(scheme, fields, &own, s)
        })
    }
}

/// The body terms (CSF (20), the solute's compression, gravity) and the rates.
#[inline(always)]
pub(crate) fn finish(scheme: &Scheme, fields: &Fields, own: &Own, mut s: Sums) -> Rate {
    if let (Some(csf), Some(f)) = (&scheme.csf, fields.interface) {
        let (sx, sz) = csf.acceleration(f, own.i, own.rho);
        s.ax += sx;
        s.az += sz;
    }
    if let Some(c) = scheme.solute_compression(fields.p.conc[own.i], own.rho, s.drho) {
        s.dconc += c;
    }
    Rate {
        ax: s.ax,
        az: s.az - scheme.params.gravity,
        drho: s.drho + s.ddiff,
        dconc: s.dconc,
        visc_speed: s.visc_speed,
        xsph_vx: scheme.params.xsph * s.xsph_vx,
        xsph_vz: scheme.params.xsph * s.xsph_vz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator;

    /// The rates of the still-water tank (two phases, Δx = 0.05 m) with stirred
    /// velocities and disturbed densities, by the symmetric pass and by the pair loop.
    fn both_passes(sets: &[&str]) -> (Vec<Rate>, Vec<Rate>) {
        // the solute's configurations on the paper's bubble (its case has the
        // concentration), the others on the still-water tank
        let (_, s) = if sets.iter().any(|s| s.starts_with("concentration.")) { crate::case::coarse_case("rising_bubble.toml", 0.08, sets) } else { crate::case::coarse_still_water(sets) };
        let (mut p, params) = (s.particles, s.params);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..p.n_fluid {
            (p.vx[i], p.vz[i]) = (0.3 * next(), 0.3 * next());
            p.rho[i] *= 1.0 + 0.01 * next();
            p.conc[i] = 1.0 + next();
        }
        let mut integ = Integrator::new(&p, &params);
        integ.eval(&mut p, &params);
        let symmetric = integ.rates.clone();
        let scheme = Scheme::resolve(&params);
        assert!(symmetric_pass::applies(&scheme) && integ.pair_buffer.mirrors().is_current(&integ.nl), "the symmetric pass ran");
        let pairs = Pairs { p: &p, nl: &integ.nl, kernel: &integ.kernel, volume: &integ.volume };
        let fields = Fields { p: &p, volume: &integ.volume, sound: &integ.sound, conc_norm: &integ.conc_norm, interface: Some(&integ.interface), density_gradient: &[] };
        let pass = Pass { nl: pairs.nl, fields, scheme: &scheme, symmetric: false };
        let mut looped = vec![Rate::default(); p.n_fluid];
        let walls = WallModels { adami: AdamiWalls { params: &params, states: &integ.walls }, mirror: MirrorWalls { params: &params } };
        let mut unused = PairBuffer::default();
        match &scheme.core {
            Core::Paper(c) => pass.with_walls(c, &walls, &mut unused, &mut looped, Store),
            Core::Riemann(c) => pass.with_walls(c, &walls, &mut unused, &mut looped, Store),
        }
        (symmetric, looped)
    }

    #[test]
    fn concentration_norms_take_the_pair_kernels_f() {
        let (_, s) = crate::case::coarse_case("rising_bubble.toml", 0.08, &[]);
        let (p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        let mut kernel = crate::neighbours::PairKernel::default();
        kernel.compute(&p, &integ.nl, params.h, false);
        let volume: Vec<f64> = (0..p.n_fluid).map(|i| p.mass[i] / p.rho[i]).collect();
        let pairs = Pairs { p: &p, nl: &integ.nl, kernel: &kernel, volume: &volume };
        concentration_norms(&pairs, &params, &mut integ.conc_norm);
        assert_eq!(integ.conc_norm.len(), p.n_fluid, "the paper's bubble normalises");
        let eta2 = params.eta2();
        for i in 0..p.n_fluid {
            let terms = integ.nl.fluid(i).iter().zip(kernel.f(&integ.nl, i)).filter(|(_, &f)| f != 0.0).map(|(&j, &f)| {
                let j = j as usize;
                let (rx, rz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
                let r2 = rx * rx + rz * rz;
                (volume[j], r2, f * r2 / (r2 + eta2))
            });
            assert_eq!(integ.conc_norm[i].to_bits(), concentration::normalisation(terms).to_bits(), "particle {i}");
        }
        assert!(integ.conc_norm.iter().any(|&n| n != 1.0 && n > concentration::NORM_FLOOR));
    }

    /// The modern scheme's settings (the Riemann pair, no χ, no filter).
    const RIEMANN: [&str; 3] = ["numerics.scheme=riemann", "numerics.shepard_period=0", "numerics.chi=0"];

    #[test]
    fn symmetric_pass_gives_the_pair_loops_rates_bit_for_bit() {
        let bits = |r: &[Rate]| r.iter().map(|r| [r.ax, r.az, r.drho, r.dconc, r.visc_speed, r.xsph_vx, r.xsph_vz].map(f64::to_bits)).collect::<Vec<_>>();
        for sets in [
            &[][..],
            &["numerics.alpha=0.1", "numerics.background_pressure=100"],
            &["numerics.viscosity=printed", "numerics.continuity=mass"],
            &["numerics.wall_model=adami", "numerics.lattice=square"],
            // the solute flux (23), consistent form with and without the
            // normalisation, and as printed
            &["phases.water.diffusivity=1e-3", "phases.air.diffusivity=1e-2"],
            &["concentration.form=consistent"],
            &["concentration.normalise=false"],
            &["concentration.form=printed", "numerics.alpha=0.1"],
            // the Riemann pair: its mirrored walls, the repulsive ones, χ and α,
            // κ_d, the CSF share and κ_b, P_b, and with the solute flux
            &RIEMANN,
            &[RIEMANN[0], RIEMANN[1], "numerics.wall_model=repulsive", "numerics.chi=0.08", "numerics.alpha=0.05"],
            &[RIEMANN[0], RIEMANN[1], "numerics.wall_model=adami", "numerics.riemann_diffusion=0.5", "numerics.background_pressure=100"],
            &[RIEMANN[0], RIEMANN[1], "numerics.wall_model=adami", "numerics.sigma=0.072", "numerics.riemann_diffusion_csf=true", "numerics.riemann_diffusion_band=0.25"],
            &[RIEMANN[0], RIEMANN[1], "numerics.wall_model=adami", "numerics.sigma=0.072", "numerics.csf_colour_normalised=true", "numerics.riemann_wall_jump=normal"],
            &[RIEMANN[0], RIEMANN[1], "numerics.wall_model=adami", "concentration.form=consistent"],
        ] {
            let (a, b) = both_passes(sets);
            assert!(a.iter().any(|r| r.ax != 0.0 && r.drho != 0.0), "{sets:?}: something happens");
            if sets.iter().any(|s| s.contains("diffusivity") || s.starts_with("concentration.")) {
                assert!(a.iter().any(|r| r.dconc != 0.0), "{sets:?}: the solute moves");
            }
            assert_eq!(bits(&a), bits(&b), "{sets:?}");
        }
    }
}
