//! SPHysics-style predictor–corrector (Monaghan 1989; FORMULATION §1), kept
//! separate from the forces (PySPH style). With rates evaluated at φ^n:
//! predictor φ^{n+½} = φ^n + ½Δt·rate(φ^n); corrector φ^{n+½} = φ^n + ½Δt·rate(φ^{n+½});
//! final φ^{n+1} = 2φ^{n+½} − φ^n = φ^n + Δt·rate(φ^{n+½}), for φ ∈ {v, ρ, r, C}.
//! The filter rescales C with ρ so that each particle's solute C_i m_i/ρ_i is
//! unchanged by it. With `concentration.fixed_particles` only C is advanced (no Shepard filter,
//! positions, velocities and densities untouched).
//! Two rate evaluations per step (`numerics.integrator = "epec"`, default), or
//! one (`"pec"`, PySPH's `PECIntegrator`): the predictor then takes the previous
//! step's rate(φ^{n−½}), kept across steps (and in checkpoints). Δt comes from
//! the predictor's rates and their evaluation's sound speeds (those of φ^n where
//! the evaluation computes none; [`crate::timestep`]). The per-phase density
//! filter (`numerics.shepard_form`: the Shepard filter or its volume-conserving
//! form) runs at the start of every
//! N-th step. Every [`REORDER_BUILDS`] neighbour-list rebuilds the fluid
//! particles are re-sorted by cell (deterministically) so that neighbours stay
//! near in memory. All buffers are sized once; a step does not allocate.

use crate::neighbours::reorder::CellOrder;
use crate::neighbours::{NeighbourList, NeighbourState, PairKernel, SkinTest};
use crate::params::{IntegratorKind, SolverParams, WallModel};
use crate::particles::{permute, Particles, ReorderScratch};
use crate::physics::generalized_wall::GeneralizedWalls;
use crate::physics::eos::{sound_speed, tait_pressure};
use crate::physics::shepard::density_filter;
use crate::physics::surface_tension::{InterfaceFields, InterfaceOptions, Pairs};
use crate::scheme::Scheme;
use crate::symmetric_pass::PairBuffer;
use crate::rates::{concentration_norms, density_gradients, evaluate_with, needs_kernel_values, needs_pair_kernel, needs_sound_speeds, particle_fields, AuxFields, Rate, RateSink, Store};
use crate::case::schema::Domain;
use crate::params::PhaseConstants;
use crate::state_check::state_passes;
use crate::timestep::{from_limits, time_step, ParticleLimits, TimeStep};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What the integrator carries from one step to the next besides the particles:
/// time, step count (which also drives the Shepard period) and the neighbour
/// list's reference state. Everything else it holds (rates, φ^n, wall and
/// interface fields, scratch) is recomputed within each step before it is read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegratorState {
    /// Time [s].
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    pub neighbours: NeighbourState,
    /// `NeighbourList::builds` at the last cell-order sort of the particles.
    #[serde(default = "first_build")]
    pub sorted_at: u64,
    /// The last evaluation's rates, which the next predictor takes with
    /// `integrator = "pec"` (empty otherwise, and before the first evaluation).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rates: Vec<Rate>,
    /// The last evaluation's sound speeds [m/s], which the next time step takes
    /// with `integrator = "pec"` (empty otherwise or when it computed none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sound: Vec<f64>,
}

fn first_build() -> u64 {
    1
}

/// What a stage computes on its way besides φ and the pressures, for what
/// follows it: with `fields` the volumes m_i/ρ_i and, with `sound`, the sound
/// speeds c_i of the next evaluation (`rates::particle_fields`'s values); with
/// `limits` the next step's per-particle Δt limits ("pec": from the rates it
/// stepped with, as `timestep::time_step` computes them); with `domain` the state
/// check of `state_check`. Each saves a pass over the particles, and the wait
/// that ends it.
#[derive(Debug, Clone, Copy)]
struct StageOutputs {
    fields: bool,
    sound: bool,
    limits: bool,
    domain: Option<Domain>,
    /// Kernel length h [m] (of the Δt limits).
    h: f64,
}

/// One particle as a stage left it: mass m [kg/m], (x, z, vx, vz, ρ, C), whether
/// it moved beyond half the skin, and the sound speed of the evaluation whose
/// rates moved it (None: that evaluation computed none).
#[derive(Debug, Clone, Copy)]
struct Staged {
    m: f64,
    vals: [f64; 6],
    moved: bool,
    c_eval: Option<f64>,
}

impl StageOutputs {
    /// One particle's pressure (24) and, as asked, volume and sound speed from
    /// its new density into (p, V, c), and its report: its state check and,
    /// with `limits`, its Δt limits from its rates `r` (the sound speed its
    /// evaluation's, or computed from ρ, as `timestep::time_step` takes it).
    #[inline(always)]
    fn particle(&self, out: (&mut f64, &mut f64, &mut f64), k: &PhaseConstants, st: Staged, r: &Rate) -> StageReport {
        let (p, v, c) = out;
        let Staged { m, vals, moved, c_eval } = st;
        let [x, z, vx, vz, rho, conc] = vals;
        *p = tait_pressure(rho, k);
        if self.fields {
            *v = m / rho;
            if self.sound {
                *c = sound_speed(rho, k);
            }
        }
        let passed = self.domain.as_ref().is_some_and(|d| state_passes([x, z, vx, vz, rho, *p, conc], d));
        let limits = if self.limits { ParticleLimits::of(self.h, c_eval.unwrap_or_else(|| sound_speed(rho, k)), r) } else { ParticleLimits::NONE };
        StageReport { moved, passed, limits }
    }
}

/// What a stage found over all particles (combined exactly: independent of how
/// a parallel reduction groups the particles).
#[derive(Debug, Clone, Copy)]
struct StageReport {
    /// Some particle moved beyond half the skin since the last list build.
    moved: bool,
    /// Every particle passed the state check (false when none was made).
    passed: bool,
    /// The minima of the per-particle Δt limits (when asked).
    limits: ParticleLimits,
}

impl StageReport {
    const EMPTY: Self = Self { moved: false, passed: true, limits: ParticleLimits::NONE };

    fn join(self, o: Self) -> Self {
        Self { moved: self.moved | o.moved, passed: self.passed & o.passed, limits: self.limits.min(o.limits) }
    }
}

/// The state a fused final stage writes while its force pass still reads the
/// present one: x, z, v, ρ, C and p [SI] of every particle (the wall particles'
/// copied in before the swap) and the fluid volumes and sound speeds.
#[derive(Debug, Clone, Default)]
struct NextState {
    x: Vec<f64>,
    z: Vec<f64>,
    vx: Vec<f64>,
    vz: Vec<f64>,
    rho: Vec<f64>,
    conc: Vec<f64>,
    p: Vec<f64>,
    volume: Vec<f64>,
    sound: Vec<f64>,
}

impl NextState {
    /// Size the buffers for `p` (once: a step does not allocate).
    fn size(&mut self, p: &Particles) {
        let (all, n) = (p.x.len(), p.n_fluid);
        for v in [&mut self.x, &mut self.z, &mut self.vx, &mut self.vz, &mut self.rho, &mut self.conc, &mut self.p] {
            v.resize(all, 0.0);
        }
        self.volume.resize(n, 0.0);
        self.sound.resize(n, 0.0);
    }

    /// Make the written state the particles' (and, as `outs` wrote them, the
    /// volumes and sound speeds the integrator's); the wall particles' values
    /// carry over.
    fn swap_into(&mut self, p: &mut Particles, volume: &mut Vec<f64>, sound: &mut Vec<f64>, outs: &StageOutputs) {
        let n = p.n_fluid;
        let pairs = [(&mut p.x, &mut self.x), (&mut p.z, &mut self.z), (&mut p.vx, &mut self.vx), (&mut p.vz, &mut self.vz), (&mut p.rho, &mut self.rho), (&mut p.conc, &mut self.conc), (&mut p.p, &mut self.p)];
        for (now, next) in pairs {
            next[n..].copy_from_slice(&now[n..]);
            std::mem::swap(now, next);
        }
        if outs.fields {
            std::mem::swap(volume, &mut self.volume);
        }
        if outs.sound {
            std::mem::swap(sound, &mut self.sound);
        } else if outs.fields {
            // the evaluation that follows computes none
            sound.clear();
        }
    }

    fn heap_bytes(&self) -> usize {
        use crate::memory::vec_bytes;
        [&self.x, &self.z, &self.vx, &self.vz, &self.rho, &self.conc, &self.p, &self.volume, &self.sound].iter().map(|v| vec_bytes(v)).sum()
    }
}

/// The final stage as the force pass's sink (`rates::RateSink`): φ ← φ^n +
/// s·rate(φ) for r, v, ρ (the positions with the present velocity plus XSPH)
/// and, with `conc`, C; then the pressures p(ρ) and what `outs` asks — each
/// particle's as soon as its rates are formed, into [`NextState`].
struct FinalStage<'a> {
    /// The state the rates are evaluated at (φ^{n+½}).
    now: &'a Particles,
    /// φ^n: x, z, vx, vz, ρ, C.
    saved: [&'a [f64]; 6],
    next: &'a mut NextState,
    /// Where the sound speeds go when `outs.sound` is off (None: into `next`).
    snd_sink: Option<&'a mut [f64]>,
    /// The evaluation's sound speeds (read for the Δt limits when `outs.sound` is off).
    c_eval: &'a [f64],
    skin: SkinTest<'a>,
    /// The stage's time step [s].
    s: f64,
    conc: bool,
    params: &'a SolverParams,
    outs: StageOutputs,
}

impl RateSink for FinalStage<'_> {
    type Report = StageReport;

    fn drain<F: Fn(usize) -> Rate + Sync + Send>(self, out: &mut [Rate], rate_of: F) -> StageReport {
        let Self { now: p, saved: [x0, z0, vx0, vz0, rho0, conc0], next, snd_sink, c_eval, skin, s, conc, params, outs } = self;
        let n = p.n_fluid;
        let NextState { x, z, vx, vz, rho, conc: c, p: pr, volume, sound } = next;
        let snd = snd_sink.unwrap_or(&mut sound[..n]);
        let state = (&mut x[..n], &mut z[..n], &mut vx[..n], &mut vz[..n], &mut rho[..n]);
        let fields = (&mut c[..n], &mut pr[..n], &mut volume[..n], &mut snd[..n]);
        let report = (out, state, fields).into_par_iter().enumerate().map(|(i, (rate, (x, z, vx, vz, rho), (c, pr, v, snd)))| {
            let r = rate_of(i);
            *rate = r;
            *x = x0[i] + s * (p.vx[i] + r.xsph_vx);
            *z = z0[i] + s * (p.vz[i] + r.xsph_vz);
            *vx = vx0[i] + s * r.ax;
            *vz = vz0[i] + s * r.az;
            *rho = rho0[i] + s * r.drho;
            *c = if conc { conc0[i] + s * r.dconc } else { p.conc[i] };
            let k = &params.phases[p.phase[i].fluid_index()];
            let st = Staged { m: p.mass[i], vals: [*x, *z, *vx, *vz, *rho, *c], moved: skin.moved(i, *x, *z), c_eval: c_eval.get(i).copied() };
            outs.particle((pr, v, snd), k, st, &r)
        });
        report.reduce(|| StageReport::EMPTY, StageReport::join)
    }
}

/// Skin of the neighbour list as a fraction of h.
pub const SKIN_FRACTION: f64 = 0.15;
/// Neighbour-list rebuilds between two cell-order sorts of the particles. On a
/// fully mixed particle order a step at 160k particles is 2.5× slower than in
/// cell order (measured); the sort costs about one list build.
pub const REORDER_BUILDS: u64 = 10;

/// Time-stepping state: time, step counter, saved φ^n and reusable buffers.
#[derive(Debug, Clone)]
pub struct Integrator {
    /// Current time [s].
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    /// Neighbour lists (Verlet lists with a skin).
    pub nl: NeighbourList,
    /// Rates of the last evaluation.
    pub rates: Vec<Rate>,
    /// Whether `rates` belong to the particles' present order and run (false
    /// before the first evaluation and after [`Self::restart_clock`]).
    rates_valid: bool,
    rate_scratch: Vec<Rate>,
    /// Rate evaluations by this integrator (not saved in checkpoints).
    pub evaluations: u64,
    pair_buffer: PairBuffer,
    /// Dummy-particle states of the Adami wall model (empty for the repulsive one).
    pub walls: GeneralizedWalls,
    /// Colour, normal and curvature fields (surface tension; empty when σ = 0).
    pub interface: InterfaceFields,
    /// Concentration normalisation N_i (empty unless the consistent form normalises).
    pub conc_norm: Vec<f64>,
    /// Renormalised density gradients (δ-SPH's consistent form only).
    pub density_gradient: Vec<[f64; 2]>,
    /// Sound speed per fluid particle [m/s] (empty unless the force pass needs it).
    pub sound: Vec<f64>,
    /// Fluid volumes m_i/ρ_i of the last evaluation [m²].
    pub volume: Vec<f64>,
    /// Whether `p.p`, `volume` and `sound` hold the per-particle fields of the
    /// present densities, written by the stage that set them
    /// (`rates::particle_fields`'s values), so that the next evaluation in
    /// [`Self::advance`] skips that pass.
    fields_fresh: bool,
    /// The per-particle Δt limits of the next step, found by the last stage
    /// ("pec"; None: computed at the next step).
    next_limits: Option<ParticleLimits>,
    /// The domain the stages check the state against ([`Self::watch_domain`]).
    domain: Option<Domain>,
    /// Whether every fluid particle passed the state check at the end of the
    /// last step ([`Self::last_step_passed`]).
    state_passed: bool,
    /// Kernel values of every neighbour pair of the last evaluation.
    pub kernel: PairKernel,
    /// The terms of an evaluation, resolved from the parameters (again only when
    /// an evaluation is given other parameters).
    pub scheme: Scheme,
    /// Re-sort the fluid particles by cell at a neighbour-list rebuild due at the
    /// start of a step, once this many rebuilds have passed since the last sort
    /// (default [`REORDER_BUILDS`]; 0: never). `Particles::id` keeps the set-up order.
    pub reorder_builds: u64,
    cell_order: CellOrder,
    /// `nl.builds` after the last sort (the set-up order counts as sorted).
    sorted_at: u64,
    reorder_scratch: ReorderScratch,
    x0: Vec<f64>,
    z0: Vec<f64>,
    vx0: Vec<f64>,
    vz0: Vec<f64>,
    rho0: Vec<f64>,
    conc0: Vec<f64>,
    scratch: Vec<f64>,
    /// What the fused final stage writes ([`Self::evaluate_and_stage`]).
    next: NextState,
}

impl Integrator {
    pub fn new(p: &Particles, params: &SolverParams) -> Self {
        let scheme = Scheme::resolve(params);
        let mut nl = NeighbourList::new(2.0 * params.h, SKIN_FRACTION * params.h);
        nl.set_mirrored(crate::symmetric_pass::applies(&scheme));
        nl.build(p);
        let n = p.n_fluid;
        let mut walls = GeneralizedWalls::default();
        if params.wall_model == WallModel::Adami {
            // sizes the buffers; the states are refreshed at every evaluation
            walls.update(p, &nl, params);
        }
        Self {
            t: 0.0,
            step: 0,
            nl,
            rates: vec![Rate::default(); n],
            rates_valid: false,
            rate_scratch: Vec::with_capacity(n),
            evaluations: 0,
            pair_buffer: PairBuffer::default(),
            walls,
            interface: InterfaceFields::default(),
            conc_norm: Vec::new(),
            density_gradient: Vec::new(),
            sound: Vec::new(),
            volume: Vec::new(),
            fields_fresh: false,
            next_limits: None,
            domain: None,
            state_passed: false,
            kernel: PairKernel::default(),
            scheme,
            reorder_builds: REORDER_BUILDS,
            cell_order: CellOrder::default(),
            sorted_at: 1,
            reorder_scratch: ReorderScratch::default(),
            x0: vec![0.0; n],
            z0: vec![0.0; n],
            vx0: vec![0.0; n],
            vz0: vec![0.0; n],
            rho0: vec![0.0; n],
            conc0: vec![0.0; n],
            scratch: vec![0.0; n],
            next: NextState::default(),
        }
    }

    /// The state to save between steps.
    pub fn state(&self) -> IntegratorState {
        let carried = self.scheme.params.integrator == IntegratorKind::Pec && self.rates_valid;
        let (rates, sound) = if carried { (self.rates.clone(), self.sound.clone()) } else { (Vec::new(), Vec::new()) };
        IntegratorState { t: self.t, step: self.step, neighbours: self.nl.state(), sorted_at: self.sorted_at, rates, sound }
    }

    /// An integrator that continues from `s` with particles `p` exactly as the
    /// one that saved it would have (`s` must belong to `p`: same fluid count).
    pub fn from_state(p: &Particles, params: &SolverParams, s: &IntegratorState) -> Self {
        let mut integ = Self::new(p, params);
        integ.nl.restore(p, &s.neighbours);
        integ.t = s.t;
        integ.sorted_at = s.sorted_at;
        integ.step = s.step;
        if s.rates.len() == p.n_fluid {
            integ.rates.copy_from_slice(&s.rates);
            integ.sound.clone_from(&s.sound);
            integ.rates_valid = true;
        }
        // the Adami transposition is keyed on the build count: redo it from the
        // restored list
        integ.walls = GeneralizedWalls::default();
        if params.wall_model == WallModel::Adami {
            integ.walls.update(p, &integ.nl, params);
        }
        integ
    }

    /// Evaluate rates at the current state (refreshing pressures, lists and, with
    /// the Adami wall model, the dummy-particle pressures, before the force pass).
    pub fn eval(&mut self, p: &mut Particles, params: &SolverParams) {
        // `p` may have changed since the last stage
        self.forget_stage_fields();
        self.evaluate(p, params);
    }

    /// [`Self::eval`] taking what the last stage computed on its way (the skin
    /// test and, when fresh, the per-particle fields) instead of a pass of its
    /// own.
    fn evaluate(&mut self, p: &mut Particles, params: &SolverParams) {
        self.prepare(p, params);
        let Self { nl, kernel, volume, walls, interface, conc_norm, sound, density_gradient, scheme, pair_buffer, rates, .. } = self;
        let pairs = Pairs { p, nl, kernel, volume };
        let aux = AuxFields { walls, interface: Some(interface), conc_norm, sound, density_gradient };
        evaluate_with(&pairs, &aux, scheme, pair_buffer, rates, Store);
        self.rates_valid = true;
        self.evaluations += 1;
    }

    /// What an evaluation computes before its force pass: the list update, the
    /// per-particle fields (unless the last stage left them fresh), the wall
    /// states and the pair kernel, interface, normalisation and gradient fields.
    fn prepare(&mut self, p: &mut Particles, params: &SolverParams) {
        if self.scheme.params != *params {
            self.scheme = Scheme::resolve(params);
            self.nl.set_mirrored(crate::symmetric_pass::applies(&self.scheme));
            self.fields_fresh = false;
        }
        self.nl.update(p);
        if !std::mem::take(&mut self.fields_fresh) {
            particle_fields(p, params, &mut self.volume, &mut self.sound);
        }
        if params.wall_model == WallModel::Adami {
            self.walls.update(p, &self.nl, params);
        }
        if needs_pair_kernel(params) {
            self.kernel.compute(p, &self.nl, params.h, needs_kernel_values(params));
        }
        let pairs = Pairs { p, nl: &self.nl, kernel: &self.kernel, volume: &self.volume };
        let st = &params.surface_tension;
        if st.sigma > 0.0 {
            self.interface.compute_with(&pairs, params.h, InterfaceOptions::of(st));
        }
        concentration_norms(&pairs, params, &mut self.conc_norm);
        density_gradients(&pairs, params, &mut self.density_gradient);
    }

    /// An evaluation with the final stage fused into its force pass: each
    /// particle's φ ← φ^n + s·rate(φ) and what `outs` asks, as [`Self::stage`]
    /// computes them, as soon as its rates are formed ([`FinalStage`]); one
    /// parallel region fewer per step, the same values.
    fn evaluate_and_stage(&mut self, p: &mut Particles, s: f64, conc: bool, params: &SolverParams, outs: StageOutputs) {
        self.prepare(p, params);
        self.scratch.resize(p.n_fluid, 0.0);
        self.next.size(p);
        let report = {
            let Self { nl, kernel, volume, walls, interface, conc_norm, sound, density_gradient, scheme, pair_buffer, rates, next, scratch, x0, z0, vx0, vz0, rho0, conc0, .. } = self;
            let stage = FinalStage {
                now: p,
                saved: [&x0[..], &z0[..], &vx0[..], &vz0[..], &rho0[..], &conc0[..]],
                next,
                snd_sink: if outs.sound { None } else { Some(&mut scratch[..]) },
                c_eval: if outs.sound { &[] } else { &sound[..] },
                skin: nl.skin_test(),
                s,
                conc,
                params,
                outs,
            };
            let pairs = Pairs { p, nl, kernel, volume };
            let aux = AuxFields { walls, interface: Some(interface), conc_norm, sound, density_gradient };
            evaluate_with(&pairs, &aux, scheme, pair_buffer, rates, stage)
        };
        self.rates_valid = true;
        self.evaluations += 1;
        self.next.swap_into(p, &mut self.volume, &mut self.sound, &outs);
        self.take_report(report, &outs);
    }

    /// Drop what the last stage computed for the next evaluation (the particles
    /// changed since).
    fn forget_stage_fields(&mut self) {
        self.fields_fresh = false;
        self.next_limits = None;
        self.state_passed = false;
        self.nl.forget_moved();
    }

    /// Check every fluid particle against `d` in the last stage of each step
    /// ([`Self::last_step_passed`]).
    pub fn watch_domain(&mut self, d: Domain) {
        self.domain = Some(d);
    }

    /// Whether every fluid particle passed `state_check::check_state` against the
    /// watched domain at the end of the last step (false when no domain is
    /// watched or the step made no check: run `check_state` then).
    pub fn last_step_passed(&self) -> bool {
        self.state_passed
    }

    /// The state check after a step: None when its last stage passed every
    /// particle against the watched domain, else `state_check::check_state`
    /// against `d` (the first fluid particle that fails, with why).
    pub fn check_state(&self, p: &Particles, d: &Domain) -> Option<(usize, String)> {
        if self.state_passed {
            None
        } else {
            crate::state_check::check_state(p, d)
        }
    }

    /// Set the clock to t = 0, step 0 (after the relaxation) and drop the rates
    /// carried to the next predictor: the first step evaluates afresh.
    pub fn restart_clock(&mut self) {
        self.t = 0.0;
        self.step = 0;
        self.rates_valid = false;
        self.forget_stage_fields();
    }

    /// The predictor's rates and the time step from them and their evaluation's
    /// sound speeds: rate(φ^n) with "epec" (one evaluation here), the carried
    /// rate(φ^{n−½}) with "pec" (an evaluation only when none is carried).
    fn predictor_rates(&mut self, p: &mut Particles, params: &SolverParams) -> TimeStep {
        // Δt from the rates; with "pec" from the limits the last stage found for them
        let limits = if params.integrator != IntegratorKind::Pec || !self.rates_valid {
            self.evaluate(p, params);
            None
        } else {
            self.next_limits.take()
        };
        match limits {
            Some(limits) if !params.concentration.fixed_particles => from_limits(limits, params),
            _ => time_step(p, &self.rates, &self.sound, params),
        }
    }

    /// Advance one step, with Δt capped at `dt_cap` (to land on output times).
    /// Returns the time-step limits computed at φ^n (before the cap).
    pub fn advance(&mut self, p: &mut Particles, params: &SolverParams, dt_cap: f64) -> TimeStep {
        let n = p.n_fluid;
        if params.concentration.fixed_particles {
            return self.advance_concentration_only(p, params, dt_cap);
        }
        if self.reorder_builds > 0 && self.nl.builds >= self.sorted_at + self.reorder_builds && self.nl.needs_rebuild(p) {
            self.sort_by_cell(p);
        }
        if params.shepard_period > 0 && self.step > 0 && self.step % params.shepard_period as u64 == 0 {
            self.nl.update(p);
            let conc = params.concentration.active;
            if conc {
                self.rho0.copy_from_slice(&p.rho[..n]);
            }
            density_filter(params.shepard_form, p, &self.nl, params.h, &mut self.scratch);
            self.fields_fresh = false;
            self.next_limits = None;
            if conc {
                // keep each particle's solute C_i m_i/ρ_i: C/ρ is unchanged by the filter
                let (rho, rho0) = (&p.rho, &self.rho0);
                p.conc[..n].par_iter_mut().enumerate().for_each(|(i, c)| *c *= rho[i] / rho0[i]);
            }
        }
        let ts = self.predictor_rates(p, params);
        let dt = ts.dt.min(dt_cap);
        let half = 0.5 * dt;
        let conc = params.concentration.active;
        // predictor (saving φ^n on the way, with the fields of its evaluation)
        self.save_and_stage(p, half, conc, params);
        // corrector and final: φ^{n+1} = φ^n + Δt·rate(φ^{n+½}), with the pressures,
        // the state check and the next step's first evaluation's fields ("epec")
        // or its Δt limits ("pec", which carries this evaluation to the next step)
        let epec = params.integrator != IntegratorKind::Pec;
        let outs = StageOutputs { fields: epec, sound: epec && needs_sound_speeds(params), limits: !epec, domain: self.domain, h: params.h };
        self.evaluate_and_stage(p, dt, conc, params, outs);
        self.t += dt;
        self.step += 1;
        ts
    }

    /// Re-sort the fluid particles by cell and rebuild the neighbour lists
    /// (between steps; the time loop does it every `reorder_builds` rebuilds).
    pub fn sort_by_cell(&mut self, p: &mut Particles) {
        self.cell_order.compute(p, self.nl.radius);
        p.reorder_fluid(&self.cell_order.order, &mut self.reorder_scratch);
        if self.rates_valid {
            // the carried rates follow their particles
            let order = &self.cell_order.order;
            permute(&mut self.rates, order, &mut self.rate_scratch);
            if !self.sound.is_empty() {
                permute(&mut self.sound, order, &mut self.scratch);
            }
        }
        self.nl.build(p);
        self.sorted_at = self.nl.builds;
        self.fields_fresh = false;
        self.next_limits = None;
    }

    /// C ← C^n + dt·dC/dt (the last evaluation's rates).
    fn step_concentration(&self, p: &mut Particles, dt: f64) {
        let n = self.rates.len();
        (&mut p.conc[..n], &self.conc0[..], &self.rates[..]).into_par_iter().for_each(|(c, c0, r)| *c = c0 + dt * r.dconc);
    }

    /// Save φ^n of r, v, ρ (and, with `conc`, C), then advance them as
    /// [`FinalStage`] does, with the fields of the evaluation that follows (the
    /// predictor: v = v^n, so the positions advance with v^n).
    fn save_and_stage(&mut self, p: &mut Particles, s: f64, conc: bool, params: &SolverParams) {
        let n = p.n_fluid;
        let outs = StageOutputs { fields: true, sound: needs_sound_speeds(params), limits: false, domain: None, h: params.h };
        self.size_field_buffers(n, &outs);
        let Self { x0, z0, vx0, vz0, rho0, conc0, rates, volume, sound, scratch, nl, .. } = self;
        let skin = nl.skin_test();
        let sink = if outs.sound { &mut sound[..] } else { &mut scratch[..] };
        let state = (&mut p.x[..n], &mut p.z[..n], &mut p.vx[..n], &mut p.vz[..n], &mut p.rho[..n]);
        let saved = (&mut x0[..], &mut z0[..], &mut vx0[..], &mut vz0[..], &mut rho0[..]);
        let fields = (&mut p.p[..n], &mut volume[..], sink, &p.mass[..n], &p.phase[..n]);
        let report = (state, saved, (&mut p.conc[..n], &mut conc0[..]), fields, &rates[..]).into_par_iter().enumerate().map(|(i, ((x, z, vx, vz, rho), (x0, z0, vx0, vz0, rho0), (c, c0), (pr, v, snd, m, ph), r))| {
            (*x0, *z0, *vx0, *vz0, *rho0) = (*x, *z, *vx, *vz, *rho);
            *x = *x0 + s * (*vx0 + r.xsph_vx);
            *z = *z0 + s * (*vz0 + r.xsph_vz);
            *vx = *vx0 + s * r.ax;
            *vz = *vz0 + s * r.az;
            *rho = *rho0 + s * r.drho;
            if conc {
                *c0 = *c;
                *c = *c0 + s * r.dconc;
            }
            let k = &params.phases[ph.fluid_index()];
            let st = Staged { m: *m, vals: [*x, *z, *vx, *vz, *rho, *c], moved: skin.moved(i, *x, *z), c_eval: None };
            outs.particle((pr, v, snd), k, st, r)
        });
        let report = report.reduce(|| StageReport::EMPTY, StageReport::join);
        self.take_report(report, &outs);
    }

    /// Size the buffers a stage writes its particles' fields into (those it does
    /// not write keep the last evaluation's values; `scratch` stands in for a
    /// sound speed not written).
    fn size_field_buffers(&mut self, n: usize, outs: &StageOutputs) {
        self.volume.resize(n, 0.0);
        self.scratch.resize(n, 0.0);
        if outs.sound {
            self.sound.resize(n, 0.0);
        } else if outs.fields {
            self.sound.clear();
        }
    }

    /// Keep what a stage found for what follows it.
    fn take_report(&mut self, report: StageReport, outs: &StageOutputs) {
        self.nl.set_moved(report.moved);
        self.fields_fresh = outs.fields;
        self.state_passed = outs.domain.is_some() && report.passed;
        self.next_limits = outs.limits.then_some(report.limits);
    }

    /// The fixed-particle step: the same predictor–corrector for C alone.
    fn advance_concentration_only(&mut self, p: &mut Particles, params: &SolverParams, dt_cap: f64) -> TimeStep {
        let n = p.n_fluid;
        let ts = self.predictor_rates(p, params);
        let dt = ts.dt.min(dt_cap);
        self.x0.copy_from_slice(&p.x[..n]);
        self.z0.copy_from_slice(&p.z[..n]);
        self.vx0.copy_from_slice(&p.vx[..n]);
        self.vz0.copy_from_slice(&p.vz[..n]);
        self.rho0.copy_from_slice(&p.rho[..n]);
        self.conc0.copy_from_slice(&p.conc[..n]);
        self.step_concentration(p, 0.5 * dt);
        self.eval(p, params);
        self.step_concentration(p, dt);
        self.t += dt;
        self.step += 1;
        ts
    }

    /// Put back φ^n, the state before the last step (after a failed step).
    pub fn restore_previous(&mut self, p: &mut Particles) {
        let n = p.n_fluid;
        self.forget_stage_fields();
        p.x[..n].copy_from_slice(&self.x0);
        p.z[..n].copy_from_slice(&self.z0);
        p.vx[..n].copy_from_slice(&self.vx0);
        p.vz[..n].copy_from_slice(&self.vz0);
        p.rho[..n].copy_from_slice(&self.rho0);
        p.conc[..n].copy_from_slice(&self.conc0);
    }

    /// Heap held by the step's buffers, lists and auxiliary fields [B].
    pub fn heap_bytes(&self) -> usize {
        use crate::memory::{vec_bytes, HeapBytes};
        let saved = [&self.x0, &self.z0, &self.vx0, &self.vz0, &self.rho0, &self.conc0, &self.scratch, &self.conc_norm, &self.sound, &self.volume];
        saved.iter().map(|v| vec_bytes(v)).sum::<usize>() + vec_bytes(&self.rates) + self.nl.heap_bytes() + self.walls.heap_bytes() + self.interface.heap_bytes() + self.kernel.heap_bytes() + self.pair_buffer.heap_bytes() + self.next.heap_bytes()
    }

    /// The fluid particle whose CFL or force limit is the smallest at the last evaluation.
    pub fn limiting_particle(&self, p: &Particles, params: &SolverParams) -> usize {
        let h = params.h;
        (0..p.n_fluid)
            .map(|i| {
                let k = &params.phases[p.phase[i].fluid_index()];
                let r = &self.rates[i];
                let c = crate::physics::eos::sound_speed(p.rho[i], k);
                let a = (r.ax * r.ax + r.az * r.az).sqrt();
                let t = (h / (c + r.visc_speed)).min(if a > 0.0 { (h / a).sqrt() } else { f64::INFINITY });
                (i, if t.is_nan() { f64::NEG_INFINITY } else { t })
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |(i, _)| i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::coarse_still_water;

    /// The still-water tank at Δx = 0.05 m with `sets`, after `steps` steps.
    fn tank(sets: &[&str], steps: usize) -> (Particles, SolverParams, Integrator, Domain) {
        let (case, s) = coarse_still_water(sets);
        let (mut p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        integ.watch_domain(case.domain);
        for _ in 0..steps {
            integ.advance(&mut p, &params, f64::INFINITY);
        }
        (p, params, integ, case.domain)
    }

    #[test]
    fn what_a_stage_computes_on_its_way_is_what_the_passes_it_saves_compute() {
        for sets in [&["numerics.integrator=epec"][..], &["numerics.integrator=pec"], &["numerics.integrator=epec", "numerics.wall_model=adami"], &["numerics.integrator=pec", "numerics.wall_model=adami"]] {
            let (p, params, mut integ, domain) = tank(sets, 40);
            let pec = params.integrator == IntegratorKind::Pec;
            // the skin test
            let hinted = integ.nl.needs_rebuild(&p);
            integ.nl.forget_moved();
            assert_eq!(hinted, integ.nl.needs_rebuild(&p), "{sets:?}: skin test");
            // the state check
            assert!(integ.last_step_passed() && crate::state_check::check_state(&p, &domain).is_none(), "{sets:?}");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            if pec {
                // the next step's Δt limits, from the carried rates
                let next = integ.next_limits.expect("pec: the final stage found the limits");
                assert_eq!(from_limits(next, &params), time_step(&p, &integ.rates, &integ.sound, &params), "{sets:?}");
            } else {
                // the next evaluation's fields
                assert!(integ.fields_fresh, "{sets:?}");
                let (mut q, mut volume, mut sound) = (p.clone(), Vec::new(), Vec::new());
                particle_fields(&mut q, &params, &mut volume, &mut sound);
                assert_eq!(bits(&q.p), bits(&p.p), "{sets:?}: pressures");
                assert_eq!(bits(&volume), bits(&integ.volume), "{sets:?}: volumes");
                assert_eq!(bits(&sound), bits(&integ.sound), "{sets:?}: sound speeds");
            }
        }
    }

    #[test]
    fn a_particle_outside_the_watched_domain_fails_the_stages_check() {
        let (mut p, params, mut integ, domain) = tank(&[], 1);
        assert!(integ.last_step_passed());
        // a domain that ends below the highest fluid particle
        let top = (0..p.n_fluid).map(|i| p.z[i]).fold(f64::MIN, f64::max);
        let low = Domain { z_max: top - 1e-3, ..domain };
        integ.watch_domain(low);
        integ.advance(&mut p, &params, f64::INFINITY);
        assert!(!integ.last_step_passed());
        assert!(crate::state_check::check_state(&p, &low).is_some_and(|(_, msg)| msg.contains("left the domain")));
        // an evaluation from outside forgets the check
        integ.watch_domain(domain);
        integ.advance(&mut p, &params, f64::INFINITY);
        assert!(integ.last_step_passed());
        integ.eval(&mut p, &params);
        assert!(!integ.last_step_passed());
    }
}
