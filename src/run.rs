//! Run one case: set up, step to the end time, write frames at each output
//! interval and `run.json` at the end. A NaN, a particle leaving the domain or Δt
//! collapsing below `DT_COLLAPSE` of its initial value stops the run with an error
//! naming the step, time and particle, after writing the last good state.

use crate::case::{build, Case};
use crate::error::{Result, SphError};
use crate::integrator::Integrator;
use crate::output::frames::ExtraColumn;
use crate::output::{FrameWriter, RunSummary};
use crate::particles::{Particles, Phase};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Δt below this fraction of the first step's Δt stops the run.
pub const DT_COLLAPSE: f64 = 1e-4;

/// Write a frame, with colour and curvature when surface tension is on (the
/// interface fields recomputed at this state).
fn write_frame(frames: &mut FrameWriter, integ: &mut Integrator, p: &Particles, params: &crate::params::SolverParams) -> Result<()> {
    let st = params.surface_tension;
    if st.sigma > 0.0 {
        integ.nl.update(p);
        integ.interface.compute(p, &integ.nl, params.h, st.curvature_correction);
        let f = &integ.interface;
        let extra = [
            ExtraColumn { header: "colour [-]", name: "colour", values: &f.colour },
            ExtraColumn { header: "curvature [1/m]", name: "curvature", values: &f.kappa },
        ];
        frames.write_with(p, integ.t, &extra)?;
    } else {
        frames.write(p, integ.t)?;
    }
    Ok(())
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Show a progress bar (only when stderr is a terminal).
    pub progress: bool,
    /// Write `.vtu` frames beside the CSV ones.
    pub vtu: bool,
}

/// The final state and summary of a finished run.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub summary: RunSummary,
    pub particles: Particles,
    /// Frame times [s], in order.
    pub frame_times: Vec<f64>,
}

/// The first fluid particle whose state is not finite or lies outside the domain.
pub fn check_state(p: &Particles, d: &crate::case::schema::Domain) -> Option<(usize, String)> {
    (0..p.n_fluid).find_map(|i| {
        let vals = [p.x[i], p.z[i], p.vx[i], p.vz[i], p.rho[i], p.p[i], p.conc[i]];
        if vals.iter().any(|v| !v.is_finite()) {
            return Some((i, format!("non-finite state (x, z, vx, vz, rho, p, C) = {vals:?}")));
        }
        if p.rho[i] <= 0.0 {
            return Some((i, format!("non-positive density {}", p.rho[i])));
        }
        let (x, z) = (p.x[i], p.z[i]);
        if x < d.x_min || x > d.x_max || z < d.z_min || z > d.z_max {
            return Some((i, format!("left the domain at ({x:.6}, {z:.6}) m")));
        }
        None
    })
}

fn per_phase<T>(f: impl Fn(Phase) -> T, phases: &[Phase]) -> BTreeMap<String, T> {
    phases.iter().map(|&ph| (ph.name().to_string(), f(ph))).collect()
}

/// Run a validated case; `file` names it in errors.
pub fn run_case(case: &Case, file: &str, opts: &RunOptions) -> Result<RunOutcome> {
    let setup = build(case, file)?;
    let params = setup.params;
    let mut p = setup.particles;
    std::fs::create_dir_all(&opts.out).map_err(|e| SphError::io(&opts.out, e))?;
    let mut frames = FrameWriter::new(&opts.out)?;
    frames.vtu = opts.vtu;
    let mut frame_times = Vec::new();
    let mut integ = Integrator::new(&p, &params);
    crate::rates::update_pressure(&mut p, &params);
    write_frame(&mut frames, &mut integ, &p, &params)?;
    frame_times.push(0.0);
    let mass_start = per_phase(|ph| p.total_mass(ph), &Phase::FLUIDS);
    let t_end = case.time.end;
    let interval = case.time.output_interval;
    let eps_t = 1e-12 * t_end;
    let bar = if opts.progress && std::io::stderr().is_terminal() {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let (mut dt_min, mut dt_max, mut dt_first) = (f64::INFINITY, 0.0f64, None::<f64>);
    let mut next_frame = 1u64;
    let start = Instant::now();
    let mut failure: Option<SphError> = None;
    while integ.t < t_end - eps_t {
        let t_out = (next_frame as f64 * interval).min(t_end);
        let ts = integ.advance(&mut p, &params, t_out - integ.t);
        let dt0 = *dt_first.get_or_insert(ts.dt);
        dt_min = dt_min.min(ts.dt);
        dt_max = dt_max.max(ts.dt);
        if let Some((i, msg)) = check_state(&p, &case.domain) {
            integ.restore_previous(&mut p);
            crate::rates::update_pressure(&mut p, &params);
            failure = Some(SphError::Blowup { step: integ.step, t: integ.t, particle: i, phase: p.phase[i].name(), message: msg });
        } else if ts.dt < DT_COLLAPSE * dt0 || !ts.dt.is_finite() {
            let i = integ.limiting_particle(&p, &params);
            failure = Some(SphError::Blowup {
                step: integ.step,
                t: integ.t,
                particle: i,
                phase: p.phase[i].name(),
                message: format!("time step collapsed to {:.3e} s, below {DT_COLLAPSE:e} of the initial {dt0:.3e} s (cfl {:.3e}, force {:.3e}, viscous {:.3e})", ts.dt, ts.dt_cfl, ts.dt_force, ts.dt_visc),
            });
        }
        if failure.is_some() {
            break;
        }
        if integ.t >= t_out - eps_t {
            write_frame(&mut frames, &mut integ, &p, &params)?;
            frame_times.push(integ.t);
            next_frame += 1;
            bar.set_position((1000.0 * integ.t / t_end) as u64);
            bar.set_message(format!("{:.4} s, step {}", integ.t, integ.step));
        }
    }
    bar.finish_and_clear();
    let wall_s = start.elapsed().as_secs_f64();
    if failure.is_some() {
        write_frame(&mut frames, &mut integ, &p, &params)?;
        frame_times.push(integ.t);
    }
    let summary = RunSummary {
        case: case.case.name.clone(),
        params: serde_json::to_value(case).unwrap_or(serde_json::Value::Null),
        solver: params,
        particles: per_phase(|ph| p.count(ph), &Phase::ALL),
        steps: integ.step,
        t_end: integ.t,
        dt_min,
        dt_max,
        wall_s,
        threads: rayon::current_num_threads(),
        particle_steps_per_s: if wall_s > 0.0 { p.n_fluid as f64 * integ.step as f64 / wall_s } else { 0.0 },
        mass_start,
        mass_end: per_phase(|ph| p.total_mass(ph), &Phase::FLUIDS),
        status: failure.as_ref().map_or_else(|| "ok".to_string(), |e| e.to_string()),
        frames: frames.count(),
        neighbour_builds: integ.nl.builds,
        neighbours_mean: integ.nl.mean_neighbours(),
        max_speed_end: p.max_fluid_speed(),
    };
    summary.write(&opts.out)?;
    match failure {
        Some(e) => Err(e),
        None => Ok(RunOutcome { summary, particles: p, frame_times }),
    }
}
