//! Run one case: set up, step to the end time, write frames at each output
//! interval and `run.json` at the end. A NaN, a particle leaving the domain or Δt
//! collapsing below `DT_COLLAPSE` of its initial value stops the run with an error
//! naming the step, time and particle, after writing the last good state.
//!
//! With a [`CheckpointPolicy`] the run writes checkpoints (`output::checkpoint`)
//! after every K-th step and/or every S seconds of wall time; with
//! `RunOptions::resume` it continues from the newest valid one (`crate::resume`)
//! and reaches bit for bit the state, frames and `run.json` numbers (but wall
//! time) of an uninterrupted run. The checkpoints are deleted once the run
//! finishes. A failed write (full disk, unwritable folder) stops the run with an
//! I/O error naming the path; the checkpoints written before stay valid.

use crate::case::schema::DEFAULT_CHECKPOINTS_KEPT;
use crate::case::{build, Case};
use crate::cpu_time::pool_cpu_s;
use crate::error::{Result, SphError};
use crate::integrator::Integrator;
use crate::output::frame_writer::OwnedColumn;
use crate::output::checkpoint::{self, Checkpoint};
use crate::output::{FrameWriter, RunSummary};
use crate::params::SolverParams;
use crate::particles::{Particles, Phase};
use crate::resume::{LoopState, SavedRef};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Δt below this fraction of the first step's Δt stops the run.
pub const DT_COLLAPSE: f64 = 1e-4;

/// Hand a frame in set-up particle order to the writer (the time loop re-sorts
/// particles by cell), with colour and curvature when surface tension is on (the
/// interface fields recomputed at this state).
fn write_frame(frames: &mut FrameWriter, integ: &mut Integrator, p: &Particles, params: &SolverParams) -> Result<()> {
    let st = params.surface_tension;
    let ordered = p.to_setup_order();
    let extra = if st.sigma > 0.0 {
        integ.nl.update(p);
        integ.interface.compute(p, &integ.nl, params.h, crate::physics::surface_tension::InterfaceOptions::of(&st));
        let f = &integ.interface;
        vec![
            OwnedColumn { header: "colour [-]", name: "colour", values: p.fluid_field_in_setup_order(&f.colour) },
            OwnedColumn { header: "curvature [1/m]", name: "curvature", values: p.fluid_field_in_setup_order(&f.kappa) },
        ]
    } else {
        Vec::new()
    };
    frames.write(ordered, integ.t, extra)?;
    Ok(())
}

/// When to write checkpoints: after a step once `every_steps` steps or
/// `every_seconds` of wall time have passed since the last one (or the start).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CheckpointPolicy {
    /// Steps between checkpoints; None: not by step count.
    pub every_steps: Option<u64>,
    /// Wall time between checkpoints [s]; None: not by time.
    pub every_seconds: Option<f64>,
    /// Checkpoints kept (the newest); 0 means the default, 2.
    pub keep: usize,
}

impl CheckpointPolicy {
    /// The case file's `[checkpoint]` table (none: never).
    pub fn from_case(c: &Case) -> Self {
        c.checkpoint.map_or_else(Self::default, |k| Self { every_steps: k.steps, every_seconds: k.seconds, keep: k.keep })
    }
    /// Whether any checkpoint is written.
    pub fn enabled(&self) -> bool {
        self.every_steps.is_some() || self.every_seconds.is_some()
    }
    fn kept(&self) -> usize {
        if self.keep == 0 { DEFAULT_CHECKPOINTS_KEPT } else { self.keep }
    }
}

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Show a progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// Write `.vtu` frames beside the CSV ones.
    pub vtu: bool,
    /// When to write checkpoints (default: never).
    pub checkpoint: CheckpointPolicy,
    /// Continue from the newest valid checkpoint in `out/checkpoints/` instead of
    /// starting afresh (which deletes any checkpoints there).
    pub resume: bool,
}

impl RunOptions {
    /// Defaults: no progress bar, `.vtu` frames, no checkpoints, a fresh start.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self { out: out.into(), vtu: true, ..Self::default() }
    }
}

/// The final state and summary of a finished run.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub summary: RunSummary,
    pub particles: Particles,
    /// Frame times [s], in order.
    pub frame_times: Vec<f64>,
}

fn per_phase<T>(f: impl Fn(Phase) -> T, phases: &[Phase]) -> BTreeMap<String, T> {
    phases.iter().map(|&ph| (ph.name().to_string(), f(ph))).collect()
}

fn progress_bar(show: bool) -> ProgressBar {
    if !(show && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(1000);
    b.set_style(
        ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b
}

/// A run in progress: the state that is stepped and the state a checkpoint saves.
struct Session<'a> {
    case: &'a Case,
    opts: &'a RunOptions,
    params: SolverParams,
    p: Particles,
    integ: Integrator,
    frames: FrameWriter,
    state: LoopState,
    /// Wall time of earlier sessions of this run [s] (a resumed run).
    wall_before: f64,
    start: Instant,
    /// CPU time of earlier sessions [s], and the pool's CPU clock at this one's start.
    cpu_before: f64,
    cpu_start: f64,
    /// Step and instant of the last checkpoint (or of the start).
    last_checkpoint: (u64, Instant),
}

impl<'a> Session<'a> {
    /// A fresh start: the initial state and frame 0; old checkpoints are deleted.
    fn fresh(case: &'a Case, opts: &'a RunOptions, params: SolverParams, mut p: Particles) -> Result<Self> {
        checkpoint::remove_all(&opts.out)?;
        let mut frames = FrameWriter::new(&opts.out)?;
        frames.vtu = opts.vtu;
        let mut integ = Integrator::new(&p, &params);
        integ.watch_domain(case.domain);
        let (relax_start, relax_cpu_start) = (Instant::now(), pool_cpu_s());
        let relax = crate::relax::relax(case, &mut p, &mut integ, &params)?;
        crate::rates::update_pressure(&mut p, &params);
        write_frame(&mut frames, &mut integ, &p, &params)?;
        let state = LoopState {
            dt_min: f64::INFINITY,
            dt_max: 0.0,
            dt_first: None,
            next_frame: 1,
            frames: Vec::new(),
            mass_start: per_phase(|ph| p.total_mass(ph), &Phase::FLUIDS),
            // the relaxation's wall time counts towards the run's
            wall_s: if relax.is_some() { relax_start.elapsed().as_secs_f64() } else { 0.0 },
            cpu_s: if relax.is_some() { pool_cpu_s() - relax_cpu_start } else { 0.0 },
            relax,
            dt_limited_by: Default::default(),
        };
        Ok(Self::assemble(case, opts, params, p, integ, frames, state))
    }

    /// Continue from the newest valid checkpoint of `opts.out`.
    fn resumed(case: &'a Case, opts: &'a RunOptions, params: SolverParams, initial: &Particles) -> Result<Self> {
        let saved = crate::resume::load(case, initial, &opts.out)?;
        let mut integ = Integrator::from_state(&saved.particles, &params, &saved.integrator);
        integ.watch_domain(case.domain);
        let frames = FrameWriter::resume(&opts.out, saved.run.frames.clone(), opts.vtu)?;
        let summary = opts.out.join("run.json");
        if summary.exists() {
            std::fs::remove_file(&summary).map_err(|e| SphError::io(&summary, e))?;
        }
        Ok(Self::assemble(case, opts, params, saved.particles, integ, frames, saved.run))
    }

    fn assemble(case: &'a Case, opts: &'a RunOptions, params: SolverParams, p: Particles, integ: Integrator, frames: FrameWriter, state: LoopState) -> Self {
        let now = Instant::now();
        let step = integ.step;
        let (wall_before, cpu_before) = (state.wall_s, state.cpu_s);
        Self { case, opts, params, p, integ, frames, state, wall_before, start: now, cpu_before, cpu_start: pool_cpu_s(), last_checkpoint: (step, now) }
    }

    fn wall_s(&self) -> f64 {
        self.wall_before + self.start.elapsed().as_secs_f64()
    }

    fn cpu_s(&self) -> f64 {
        self.cpu_before + pool_cpu_s() - self.cpu_start
    }

    /// Write a checkpoint if one is due.
    fn maybe_checkpoint(&mut self) -> Result<()> {
        let policy = &self.opts.checkpoint;
        let (step, at) = self.last_checkpoint;
        let by_steps = policy.every_steps.is_some_and(|k| self.integ.step >= step + k);
        let by_time = policy.every_seconds.is_some_and(|s| at.elapsed().as_secs_f64() >= s);
        if !(by_steps || by_time) {
            return Ok(());
        }
        // the checkpoint lists the frames so far: they must be on disk
        self.frames.flush()?;
        self.state.frames = self.frames.entries().to_vec();
        self.state.wall_s = self.wall_s();
        self.state.cpu_s = self.cpu_s();
        let identity = crate::resume::case_identity(self.case);
        let c = Checkpoint {
            code_version: checkpoint::code_version(),
            case_fingerprint: crate::resume::fingerprint(&identity),
            case: identity,
            step: self.integ.step,
            state: SavedRef { particles: &self.p, integrator: self.integ.state(), run: &self.state },
        };
        checkpoint::write(&self.opts.out, &c, policy.kept())?;
        self.last_checkpoint = (self.integ.step, Instant::now());
        Ok(())
    }

    /// Step to the end time (or a failure, returned); writes frames and checkpoints.
    fn step_to_end(&mut self) -> Result<Option<SphError>> {
        let t_end = self.case.time.end;
        let interval = self.case.time.output_interval;
        let eps_t = 1e-12 * t_end;
        let bar = progress_bar(self.opts.progress);
        let mut failure = None;
        while self.integ.t < t_end - eps_t {
            let (p, integ, params, st) = (&mut self.p, &mut self.integ, &self.params, &mut self.state);
            let t_out = (st.next_frame as f64 * interval).min(t_end);
            let dt_cap = t_out - integ.t;
            let ts = integ.advance(p, params, dt_cap);
            st.dt_limited_by.count(&ts, dt_cap);
            let dt0 = *st.dt_first.get_or_insert(ts.dt);
            st.dt_min = st.dt_min.min(ts.dt);
            st.dt_max = st.dt_max.max(ts.dt);
            if let Some((i, msg)) = integ.check_state(p, &self.case.domain) {
                integ.restore_previous(p);
                crate::rates::update_pressure(p, params);
                failure = Some(SphError::Blowup { step: integ.step, t: integ.t, particle: p.id[i] as usize, phase: p.phase[i].name(), message: msg });
            } else if ts.dt < DT_COLLAPSE * dt0 || !ts.dt.is_finite() {
                let i = integ.limiting_particle(p, params);
                failure = Some(SphError::Blowup {
                    step: integ.step,
                    t: integ.t,
                    particle: p.id[i] as usize,
                    phase: p.phase[i].name(),
                    message: format!("time step collapsed to {:.3e} s, below {DT_COLLAPSE:e} of the initial {dt0:.3e} s (cfl {:.3e}, force {:.3e}, viscous {:.3e})", ts.dt, ts.dt_cfl, ts.dt_force, ts.dt_visc),
                });
            }
            if failure.is_some() {
                break;
            }
            if integ.t >= t_out - eps_t {
                write_frame(&mut self.frames, integ, p, params)?;
                st.next_frame += 1;
                bar.set_position((1000.0 * integ.t / t_end) as u64);
                bar.set_message(format!("{:.4} s, step {}", integ.t, integ.step));
            }
            if self.integ.t < t_end - eps_t {
                self.maybe_checkpoint()?;
            }
        }
        bar.finish_and_clear();
        Ok(failure)
    }

    fn summary(&self, failure: Option<&SphError>, wall_s: f64, cpu_s: f64) -> RunSummary {
        let (p, integ) = (&self.p, &self.integ);
        RunSummary {
            case: self.case.case.name.clone(),
            params: serde_json::to_value(self.case).unwrap_or(serde_json::Value::Null),
            solver: self.params,
            particles: per_phase(|ph| p.count(ph), &Phase::ALL),
            steps: integ.step,
            t_end: integ.t,
            dt_min: self.state.dt_min,
            dt_max: self.state.dt_max,
            wall_s,
            threads: rayon::current_num_threads(),
            cpu_s: Some(cpu_s),
            // the relaxation's steps are in the wall time, so they count here too
            particle_steps_per_s: if wall_s > 0.0 { p.n_fluid as f64 * (integ.step + self.state.relax.map_or(0, |r| r.steps)) as f64 / wall_s } else { 0.0 },
            mass_start: self.state.mass_start.clone(),
            mass_end: per_phase(|ph| p.total_mass(ph), &Phase::FLUIDS),
            status: failure.map_or_else(|| "ok".to_string(), |e| e.to_string()),
            frames: self.frames.count(),
            neighbour_builds: integ.nl.builds,
            neighbours_mean: integ.nl.mean_neighbours(),
            max_speed_end: p.max_fluid_speed(),
            relax: self.state.relax,
            dt_limited_by: self.state.dt_limited_by,
        }
    }
}

/// Run a validated case; `file` names it in errors.
pub fn run_case(case: &Case, file: &str, opts: &RunOptions) -> Result<RunOutcome> {
    let setup = build(case, file)?;
    let mut s = if opts.resume {
        Session::resumed(case, opts, setup.params, &setup.particles)?
    } else {
        std::fs::create_dir_all(&opts.out).map_err(|e| SphError::io(&opts.out, e))?;
        Session::fresh(case, opts, setup.params, setup.particles)?
    };
    let failure = s.step_to_end()?;
    if failure.is_some() {
        write_frame(&mut s.frames, &mut s.integ, &s.p, &s.params)?;
    }
    // every frame on disk before run.json names them; the wait is run time
    s.frames.flush()?;
    let (wall_s, cpu_s) = (s.wall_s(), s.cpu_s());
    let summary = s.summary(failure.as_ref(), wall_s, cpu_s);
    summary.write(&opts.out)?;
    match failure {
        Some(e) => Err(e),
        None => {
            checkpoint::remove_all(&opts.out)?;
            let frame_times = s.frames.entries().iter().map(|e| e.0).collect();
            Ok(RunOutcome { summary, particles: s.p.to_setup_order(), frame_times })
        }
    }
}
