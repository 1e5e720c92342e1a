//! What a profile costs before it runs (`verify plan`): per run, the fluid
//! particles, Δt of the first step from the set-up (the case's own integrator and
//! limits, `crate::timestep`), the steps and rate evaluations to the end time (and
//! through the relaxation before t = 0), whether the run is finished, can be taken
//! from another report (`--reuse-from`) or resumes from a checkpoint, and the CPU
//! time it should take at the rate per thread that the same study's finished runs
//! reached. An estimate: Δt at rest is an upper bound on a run's Δt, so the steps
//! are a lower bound wherever the flow speeds up (a finished run's table row shows
//! both).

use super::plan::RunPlan;
use super::result::RunResult;
use super::runner::{find_import, finished_run_here};
use super::study::Study;
use super::Profile;
use crate::error::Result;
use crate::integrator::Integrator;
use crate::output::{checkpoint, RunSummary};
use crate::params::IntegratorKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Rate evaluations per step of an integrator.
fn evaluations_per_step(k: IntegratorKind) -> f64 {
    match k {
        IntegratorKind::Epec => 2.0,
        IntegratorKind::Pec => 1.0,
    }
}

/// Where a planned run stands.
#[derive(Debug, Clone, PartialEq)]
pub enum Standing {
    /// Finished in this report folder.
    Done,
    /// A finished run of the same case in another report folder (its run folder).
    Importable(PathBuf),
    /// A checkpoint at this step: the run resumes from it.
    Checkpoint(u64),
    ToRun,
}

/// One run's estimate.
#[derive(Debug, Clone)]
pub struct RunCost {
    pub study: String,
    pub run: String,
    pub n_fluid: usize,
    pub t_end: f64,
    /// Relaxation before t = 0 [s].
    pub relax_time: f64,
    /// Δt of the first step [s].
    pub dt0: f64,
    /// Steps to the end time and through the relaxation at Δt(0).
    pub steps_estimate: f64,
    pub evaluations_per_step: f64,
    pub standing: Standing,
    /// The finished run's steps (relaxation included) and CPU time [s] ([`cpu_seconds`]), when finished.
    pub done: Option<(u64, f64)>,
}

impl RunCost {
    /// Particle-evaluations of the whole run.
    pub fn work(&self) -> f64 {
        self.n_fluid as f64 * self.steps_estimate * self.evaluations_per_step
    }

    /// The share of the run still to go: 0 when finished or importable, the steps
    /// after the checkpoint's over the estimate when checkpointed (0 where it is
    /// past the estimate), 1 otherwise.
    pub fn share_left(&self) -> f64 {
        match self.standing {
            Standing::Done | Standing::Importable(_) => 0.0,
            Standing::Checkpoint(k) => (1.0 - k as f64 / self.steps_estimate).clamp(0.0, 1.0),
            Standing::ToRun => 1.0,
        }
    }
}

/// CPU time of a finished run [s]: its threads' own, or, in a run.json written
/// before that was recorded, its wall time × its threads (too much where other
/// work shared the cores).
fn cpu_seconds(s: &RunSummary) -> f64 {
    s.cpu_s.filter(|c| *c > 0.0).unwrap_or(s.wall_s * s.threads.max(1) as f64)
}

/// Particle-evaluations of a finished run (its relaxation included).
fn evaluations_done(s: &RunSummary) -> f64 {
    s.particle_steps_per_s * s.wall_s * evaluations_per_step(s.solver.integrator)
}

/// One run's estimate (builds its set-up and takes one step).
pub fn run_cost(plan: &RunPlan, study: &Study, profile: Profile, reuse_from: &[PathBuf]) -> Result<RunCost> {
    let case = &plan.case;
    let setup = crate::case::setup::build(case, &study.case_path.display().to_string())?;
    let (mut p, params) = (setup.particles, setup.params);
    let mut integ = Integrator::new(&p, &params);
    let dt0 = integ.advance(&mut p, &params, f64::INFINITY).dt;
    let relax_time = case.numerics.relax_time;
    let steps_estimate = if dt0 > 0.0 { ((case.time.end + relax_time) / dt0).ceil() } else { f64::NAN };
    let here = finished_run_here(plan, profile);
    let import = if here.is_some() { None } else { find_import(plan, study, profile, reuse_from) };
    let standing = match (&here, &import) {
        (Some(_), _) => Standing::Done,
        (None, Some((dir, _))) => Standing::Importable(dir.clone()),
        (None, None) => match checkpoint::list(&plan.dir).ok().and_then(|l| l.into_iter().map(|(s, _)| s).max()) {
            Some(step) => Standing::Checkpoint(step),
            None => Standing::ToRun,
        },
    };
    let finished = here.or_else(|| import.map(|(_, r)| r.summary));
    let done = finished.map(|s| (s.steps + s.relax.map_or(0, |x| x.steps), cpu_seconds(&s)));
    Ok(RunCost {
        study: study.name().to_string(),
        run: plan.name.clone(),
        n_fluid: p.n_fluid,
        t_end: case.time.end,
        relax_time,
        dt0,
        steps_estimate,
        evaluations_per_step: evaluations_per_step(params.integrator),
        standing,
        done,
    })
}

/// Particle-evaluations per CPU-second of the finished runs of `study` in the
/// report folders `dirs` (any profile): total work over total CPU time; None when
/// none is finished.
pub fn study_rate(study: &str, dirs: &[&Path]) -> Option<f64> {
    let (mut work, mut cpu) = (0.0, 0.0);
    for d in dirs {
        for pr in Profile::ALL {
            let runs = super::plan::runs_dir(d, study, pr);
            let Ok(entries) = std::fs::read_dir(&runs) else { continue };
            for e in entries.flatten() {
                let Ok(r) = RunResult::read(&e.path()) else { continue };
                // a run that records no throughput adds no work: its CPU time would only dilute the rate
                if r.summary.wall_s > 0.0 && r.summary.particle_steps_per_s > 0.0 {
                    work += evaluations_done(&r.summary);
                    cpu += cpu_seconds(&r.summary);
                }
            }
        }
    }
    (cpu > 0.0).then(|| work / cpu)
}

fn hours(s: f64) -> String {
    if s.is_finite() {
        format!("{:.2}", s / 3600.0)
    } else {
        "–".into()
    }
}

/// The plan as a markdown page: one row per run, then the totals.
pub fn render(profile: Profile, costs: &[RunCost], rates: &dyn Fn(&str) -> Option<f64>, global: Option<f64>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Plan of the `{}` profile\n", profile.name());
    let _ = writeln!(
        s,
        "Estimated steps: (t_end + relaxation) / Δt of the first step from the set-up (at rest, so a lower bound where the flow speeds up). \
         CPU time: particle-evaluations / the rate per thread of the same study's finished runs (all studies' rate where none is finished). \
         Left: the runs to run, whole, and a checkpointed run's steps after its checkpoint. \
         A finished run's row also shows its steps and CPU time (its threads' own where its run.json records it, else wall × threads).\n"
    );
    let _ = writeln!(s, "| study | run | fluid particles | t_end [s] | relaxation [s] | Δt(0) [s] | steps (est.) | evaluations/step | standing | CPU (est.) [h] | steps (done) | CPU (done) [h] |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut left, mut total) = (0.0, 0.0);
    let mut count = [0usize; 4];
    for c in costs {
        let rate = rates(&c.study).or(global).unwrap_or(f64::NAN);
        let cpu = c.work() / rate;
        total += cpu;
        left += cpu * c.share_left();
        let standing = match &c.standing {
            Standing::Done => {
                count[0] += 1;
                "done".to_string()
            }
            Standing::Importable(d) => {
                count[1] += 1;
                format!("import `{}`", d.display())
            }
            Standing::Checkpoint(k) => {
                count[2] += 1;
                format!("checkpoint at step {k}")
            }
            Standing::ToRun => {
                count[3] += 1;
                "to run".to_string()
            }
        };
        let (ds, dc) = c.done.map_or(("".to_string(), "".to_string()), |(st, cp)| (st.to_string(), hours(cp)));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.3e} | {:.0} | {} | {} | {} | {} | {} |",
            c.study, c.run, c.n_fluid, c.t_end, c.relax_time, c.dt0, c.steps_estimate, c.evaluations_per_step, standing, hours(cpu), ds, dc
        );
    }
    let _ = writeln!(
        s,
        "\n**{} runs**: {} done, {} importable, {} with a checkpoint, {} to run. CPU time (est.): {} h in all, **{} h left**; on 2 cores at most 2× faster.",
        costs.len(),
        count[0],
        count[1],
        count[2],
        count[3],
        hours(total),
        hours(left)
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cost(run: &str, standing: Standing) -> RunCost {
        RunCost {
            study: "s".into(),
            run: run.into(),
            n_fluid: 100,
            t_end: 1.0,
            relax_time: 0.0,
            dt0: 1e-3,
            steps_estimate: 1000.0,
            evaluations_per_step: 2.0,
            standing,
            done: None,
        }
    }

    #[test]
    fn a_checkpointed_run_leaves_only_its_steps_after_the_checkpoint() {
        assert_eq!(cost("t", Standing::ToRun).work(), 100.0 * 1000.0 * 2.0, "particles × steps × evaluations");
        assert_eq!(cost("c", Standing::Checkpoint(250)).share_left(), 0.75);
        assert_eq!(cost("c", Standing::Checkpoint(5000)).share_left(), 0.0, "past the estimate: nothing counted");
        assert_eq!(cost("d", Standing::Done).share_left(), 0.0);
        assert_eq!(cost("i", Standing::Importable(PathBuf::from("x"))).share_left(), 0.0);
        // 2e5 particle-evaluations a run; at 50 per CPU-second, 4000 s each
        let runs = [cost("a", Standing::ToRun), cost("b", Standing::Checkpoint(500)), cost("c", Standing::Done)];
        let page = render(Profile::Paper, &runs, &|_| Some(50.0), None);
        assert!(page.contains("| s | a | 100 | 1 | 0 | 1.000e-3 | 1000 | 2 | to run | 1.11 |"), "{page}");
        assert!(page.contains("| s | b | 100 | 1 | 0 | 1.000e-3 | 1000 | 2 | checkpoint at step 500 | 1.11 |"), "{page}");
        // in all 3 × 4000 s; left 4000 + 2000 s
        assert!(page.contains("**3 runs**: 1 done, 0 importable, 1 with a checkpoint, 1 to run. CPU time (est.): 3.33 h in all, **1.67 h left**"), "{page}");
    }
}
