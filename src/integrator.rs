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
use crate::physics::shepard::density_filter;
use crate::physics::surface_tension::{InterfaceFields, InterfaceOptions, Pairs};
use crate::scheme::Scheme;
use crate::symmetric_pass::PairBuffer;
use crate::rates::{concentration_norms, density_gradients, evaluate_with, needs_kernel_values, needs_pair_kernel, needs_sound_speeds, particle_fields, AuxFields, Rate, RateSink, Store};
use crate::stage::{advance, FinalStage, NextState, StageOutputs, StageReport, Staged};
use crate::case::schema::Domain;
use crate::timestep::{from_limits, time_step, LimitsSink, ParticleLimits, TimeStep};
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

/// What an evaluation leaves for the sink of its force pass
/// ([`Integrator::evaluate_into`]): the state it is evaluated at, its sound
/// speeds c_i [m/s] (empty when it computes none), the list's skin test, φ^n
/// (x, z, vx, vz, ρ, C as the predictor saved it) and the buffers a fused
/// stage writes.
struct SinkInputs<'a> {
    p: &'a Particles,
    sound: &'a [f64],
    skin: SkinTest<'a>,
    saved: [&'a [f64]; 6],
    next: &'a mut NextState,
    scratch: &'a mut [f64],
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
    pub(crate) pair_buffer: PairBuffer,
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
        self.evaluate_into(p, params, |_| Store);
    }

    /// [`Self::evaluate`] with each particle's rates handed on, as the force pass
    /// forms them, to the sink that `sink` makes from what the evaluation leaves
    /// for it ([`SinkInputs`]).
    fn evaluate_into<'s, S: RateSink + 's>(&'s mut self, p: &'s mut Particles, params: &'s SolverParams, sink: impl FnOnce(SinkInputs<'s>) -> S) -> S::Report {
        self.prepare(p, params);
        let Self { nl, kernel, volume, walls, interface, conc_norm, sound, density_gradient, scheme, pair_buffer, rates, rates_valid, evaluations, next, scratch, x0, z0, vx0, vz0, rho0, conc0, .. } = self;
        let p = &*p;
        let inputs = SinkInputs { p, sound, skin: nl.skin_test(), saved: [x0, z0, vx0, vz0, rho0, conc0], next, scratch };
        let pairs = Pairs { p, nl, kernel, volume };
        let aux = AuxFields { walls, interface: Some(interface), conc_norm, sound, density_gradient };
        let report = evaluate_with(&pairs, &aux, scheme, pair_buffer, rates, sink(inputs));
        *rates_valid = true;
        *evaluations += 1;
        report
    }

    /// What an evaluation computes before its force pass: the list update, the
    /// per-particle fields (unless the last stage left them fresh), the wall
    /// states and the pair kernel, interface, normalisation and gradient fields.
    fn prepare(&mut self, p: &mut Particles, params: &SolverParams) {
        if self.scheme.params != *params {
            self.scheme = Scheme::resolve(params);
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
    /// particle's φ ← φ^n + s·rate(φ) and what `outs` asks as soon as its rates
    /// are formed ([`FinalStage`]; the values of an evaluation followed by a
    /// stage of its own), one parallel region fewer per step.
    fn evaluate_and_stage(&mut self, p: &mut Particles, s: f64, conc: bool, params: &SolverParams, outs: StageOutputs) {
        self.scratch.resize(p.n_fluid, 0.0);
        self.next.size(p);
        let report = self.evaluate_into(p, params, |i| FinalStage {
            now: i.p,
            saved: i.saved,
            next: i.next,
            snd_sink: if outs.sound { None } else { Some(i.scratch) },
            c_eval: if outs.sound { &[] } else { i.sound },
            skin: i.skin,
            s,
            conc,
            params,
            outs,
        });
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
        // Δt from the rates: their limits found by the evaluation's force pass, or
        // with "pec" by the last stage
        let fixed = params.concentration.fixed_particles;
        let limits = if params.integrator == IntegratorKind::Pec && self.rates_valid {
            self.next_limits.take()
        } else if fixed {
            self.evaluate(p, params);
            None
        } else {
            Some(self.evaluate_into(p, params, |i| LimitsSink { p: i.p, sound: i.sound, params }))
        };
        match limits {
            Some(limits) if !fixed => from_limits(limits, params),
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
            if conc {
                *c0 = *c;
            }
            let vals = advance([*x0, *z0, *vx0, *vz0, *rho0, *c], [*vx0, *vz0], r, s, conc);
            [*x, *z, *vx, *vz, *rho, *c] = vals;
            let k = &params.phases[ph.fluid_index()];
            let st = Staged { m: *m, vals, moved: skin.moved(i, vals[0], vals[1]), c_eval: None };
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
    fn the_fused_final_stage_is_an_evaluation_then_the_stage() {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for sets in [&["numerics.integrator=epec"][..], &["numerics.integrator=pec", "numerics.wall_model=adami"], &["numerics.scheme=riemann", "numerics.shepard_period=0", "numerics.chi=0"]] {
            let (mut p, params, mut integ, domain) = tank(sets, 20);
            let dt = 1.0e-4;
            integ.save_and_stage(&mut p, 0.5 * dt, false, &params);
            // the evaluation on its own, then φ^{n+1} = φ^n + Δt·rate(φ^{n+½}) by hand
            let (mut q, mut alone) = (p.clone(), integ.clone());
            alone.evaluate(&mut q, &params);
            let n = p.n_fluid;
            let r = &alone.rates;
            let step = |saved: &[f64], rate: &dyn Fn(&Rate) -> f64| (0..n).map(|i| saved[i] + dt * rate(&r[i])).collect::<Vec<_>>();
            let x: Vec<f64> = (0..n).map(|i| integ.x0[i] + dt * (q.vx[i] + r[i].xsph_vx)).collect();
            let rho = step(&integ.rho0, &|r| r.drho);
            let pressure: Vec<f64> = (0..n).map(|i| crate::physics::eos::tait_pressure(rho[i], &params.phases[q.phase[i].fluid_index()])).collect();
            let outs = StageOutputs { fields: true, sound: needs_sound_speeds(&params), limits: false, domain: Some(domain), h: params.h };
            integ.evaluate_and_stage(&mut p, dt, false, &params, outs);
            assert_eq!(integ.rates, alone.rates, "{sets:?}: rates");
            assert_eq!(bits(&p.x[..n]), bits(&x), "{sets:?}: x");
            assert_eq!(bits(&p.vz[..n]), bits(&step(&integ.vz0, &|r| r.az)), "{sets:?}: vz");
            assert_eq!(bits(&p.rho[..n]), bits(&rho), "{sets:?}: ρ");
            assert_eq!(bits(&p.p[..n]), bits(&pressure), "{sets:?}: p");
            // the wall particles carry over
            assert_eq!(bits(&p.x[n..]), bits(&q.x[n..]), "{sets:?}: walls");
            assert!(integ.last_step_passed() && integ.fields_fresh, "{sets:?}");
        }
    }

    #[test]
    fn the_limits_the_force_pass_finds_are_the_time_steps() {
        for sets in [&[][..], &["numerics.wall_model=adami"], &["numerics.alpha=0"]] {
            let (mut p, params, mut integ, _) = tank(sets, 10);
            integ.forget_stage_fields();
            let limits = integ.evaluate_into(&mut p, &params, |i| LimitsSink { p: i.p, sound: i.sound, params: &params });
            assert!(limits.cfl.is_finite() && limits.force.is_finite(), "{sets:?}");
            assert_eq!(from_limits(limits, &params), time_step(&p, &integ.rates, &integ.sound, &params), "{sets:?}");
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
