//! Running a sweep: each run is independent. A run folder whose `run.json` was made
//! from the identical case (as today's schema reads it: an option added since, at
//! its default, does not make a case different) (status ok or a recorded failure, all frames present) is
//! not run again, so a sweep killed halfway resumes; a folder holding only a
//! matching `result.json` (a merged report) is reused as it stands. Up to `jobs`
//! runs go in parallel, each in its own rayon pool of `threads / jobs` threads (so
//! the total stays at `threads`; results do not depend on the thread count), with
//! one overall progress bar (hidden when stderr is not a terminal).
//!
//! A run writes checkpoints (every [`DEFAULT_CHECKPOINT_SECONDS`] of wall time
//! unless its case's `[checkpoint]` table says otherwise), and a run folder left
//! with a checkpoint by a killed sweep continues from it rather than from the
//! start (bit-identically: the report is the same as an uninterrupted sweep's).
//! A checkpoint that does not fit (another case or code version) is dropped and
//! the run starts afresh.

use super::analysis::AnalysisKind;
use super::plan::RunPlan;
use super::result::{RunResult, RESULT_FILE};
use super::study::Study;
use super::Profile;
use crate::error::{Result, SphError};
use crate::output::{checkpoint, RunSummary};
use crate::report::meta::git_commit;
use crate::run::{run_case, CheckpointPolicy, RunOptions};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Wall time between a run's checkpoints [s] when its case sets none.
pub const DEFAULT_CHECKPOINT_SECONDS: f64 = 600.0;

/// The code of a reused run whose earlier result did not record it.
pub const UNKNOWN_CODE: &str = "unknown (reused run)";

/// How to execute a list of runs.
#[derive(Debug, Clone, Copy)]
pub struct ExecOptions<'a> {
    /// Runs in parallel.
    pub jobs: usize,
    /// Total worker threads.
    pub threads: usize,
    /// Progress bar (terminal) or one line per run (otherwise).
    pub progress: bool,
    /// Run again even when a matching finished run exists.
    pub rerun: bool,
    /// Delete each run's frames once measured (its `result.json` still lets the
    /// run be reused), so the report folder is small enough to commit.
    pub drop_frames: bool,
    /// Other report folders whose finished runs of the identical case, overrides
    /// and coordinates (under any profile) are taken instead of running again.
    pub reuse_from: &'a [PathBuf],
}

/// What happened to one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    Ran,
    /// Frames and run.json reused, measured again.
    Reused,
    /// Only result.json reused.
    ResultReused,
    /// result.json taken from another report folder (`--reuse-from`).
    Imported,
}

fn last_frame_exists(dir: &Path, s: &RunSummary) -> bool {
    s.frames > 0 && dir.join(format!("frames/frame_{:05}.csv", s.frames - 1)).is_file()
}

/// A recorded case as today's schema reads it: fields added since (with their
/// defaults) filled in, so a run made before an option existed is recognised as
/// the same case; a case today's schema refuses is left as it is (and differs).
fn normalised(params: &serde_json::Value) -> serde_json::Value {
    serde_json::from_value::<crate::case::Case>(params.clone())
        .ok()
        .and_then(|c| serde_json::to_value(c).ok())
        .unwrap_or_else(|| params.clone())
}

/// The finished run in `dir`, if it was made from `case_json`.
fn finished_run(dir: &Path, case_json: &serde_json::Value) -> Option<RunSummary> {
    RunSummary::read(dir).ok().filter(|s| normalised(&s.params) == *case_json && last_frame_exists(dir, s))
}

fn remove_stale(dir: &Path) -> Result<()> {
    for f in ["run.json", RESULT_FILE] {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| SphError::io(&p, e))?;
        }
    }
    let frames = dir.join("frames");
    if frames.exists() {
        std::fs::remove_dir_all(&frames).map_err(|e| SphError::io(&frames, e))?;
    }
    Ok(())
}

/// Run (or reuse) and measure one run, then drop its frames if asked.
fn one(plan: &RunPlan, study: &Study, profile: Profile, opts: ExecOptions) -> Result<(RunResult, Fate)> {
    if !opts.rerun {
        if let Some(r) = imported(plan, study, profile, opts.reuse_from)? {
            return Ok((r, Fate::Imported));
        }
    }
    let r = measure(plan, study, profile, opts.rerun)?;
    let frames = plan.dir.join("frames");
    if opts.drop_frames && frames.exists() {
        std::fs::remove_dir_all(&frames).map_err(|e| SphError::io(&frames, e))?;
    }
    Ok(r)
}

/// Whether `r` is a finished measurement of `plan`'s run (the same case as
/// today's schema reads it, the same overrides and coordinates).
fn same_run(r: &RunResult, plan: &RunPlan, case_json: &serde_json::Value) -> bool {
    normalised(&r.summary.params) == *case_json && r.sets == plan.sets && r.coords == plan.coords
}

/// A finished run of `plan` in another report folder: the folder
/// `DIR/STUDY/runs/PROFILE/NAME` (this profile's first, then the others') and its result.
pub fn find_import(plan: &RunPlan, study: &Study, profile: Profile, from: &[PathBuf]) -> Option<(PathBuf, RunResult)> {
    if from.is_empty() {
        return None;
    }
    let case_json = serde_json::to_value(&plan.case).unwrap_or_default();
    let order = std::iter::once(profile).chain(Profile::ALL.into_iter().filter(move |p| *p != profile));
    order.flat_map(|pr| from.iter().map(move |dir| super::plan::runs_dir(dir, study.name(), pr).join(&plan.name))).find_map(|src| {
        let r = RunResult::read(&src).ok()?;
        (src != plan.dir && same_run(&r, plan, &case_json)).then_some((src, r))
    })
}

/// The summary of `plan`'s run when its own folder holds it finished (frames and
/// run.json, or a result.json of this profile).
pub fn finished_run_here(plan: &RunPlan, profile: Profile) -> Option<RunSummary> {
    let case_json = serde_json::to_value(&plan.case).unwrap_or_default();
    finished_run(&plan.dir, &case_json).or_else(|| {
        RunResult::read(&plan.dir)
            .ok()
            .filter(|r| same_run(r, plan, &case_json) && r.profile == profile)
            .map(|r| r.summary)
    })
}

/// The run's result taken from another report folder (see [`find_import`]) and
/// written into its own folder under this profile (over a stale one); None when
/// its own folder already holds it finished (reused as usual) or no other
/// folder has it.
fn imported(plan: &RunPlan, study: &Study, profile: Profile, from: &[PathBuf]) -> Result<Option<RunResult>> {
    if from.is_empty() || finished_run_here(plan, profile).is_some() {
        return Ok(None);
    }
    let Some((_, mut r)) = find_import(plan, study, profile, from) else { return Ok(None) };
    r.profile = profile;
    r.write(&plan.dir)?;
    Ok(Some(r))
}

fn measure(plan: &RunPlan, study: &Study, profile: Profile, rerun: bool) -> Result<(RunResult, Fate)> {
    let case_json = serde_json::to_value(&plan.case).unwrap_or_default();
    let kind: AnalysisKind = study.spec.study.analysis;
    let make = |summary: RunSummary, fate| -> Result<(RunResult, Fate)> {
        let mut measured = kind.analyse(&plan.dir, &plan.case, &summary)?;
        measured.snapshots = super::snapshots::extract(&study.spec, &plan.dir, &plan.case, &summary, &measured)?;
        let code = match fate {
            Fate::Ran => git_commit(),
            _ => RunResult::read(&plan.dir)
                .ok()
                .map(|r| r.code)
                .filter(|c| !c.is_empty())
                .unwrap_or_else(|| UNKNOWN_CODE.into()),
        };
        let r = RunResult {
            study: study.name().to_string(),
            run: plan.name.clone(),
            profile,
            sets: plan.sets.clone(),
            coords: plan.coords.clone(),
            summary,
            measured,
            code,
        };
        r.write(&plan.dir)?;
        Ok((r, fate))
    };
    if !rerun {
        if let Some(s) = finished_run(&plan.dir, &case_json) {
            return make(s, Fate::Reused);
        }
        if let Ok(r) = RunResult::read(&plan.dir) {
            if same_run(&r, plan, &case_json) && r.profile == profile {
                return Ok((r, Fate::ResultReused));
            }
        }
    }
    let mut checkpoints = CheckpointPolicy::from_case(&plan.case);
    if !checkpoints.enabled() {
        checkpoints.every_seconds = Some(DEFAULT_CHECKPOINT_SECONDS);
    }
    let opts = RunOptions {
        vtu: false,
        checkpoint: checkpoints,
        ..RunOptions::new(plan.dir.clone())
    };
    let file = study.case_path.display().to_string();
    if !rerun && !checkpoint::list(&plan.dir)?.is_empty() {
        let resumed = RunOptions { resume: true, ..opts.clone() };
        match finish(run_case(&plan.case, &file, &resumed), &plan.dir) {
            Err(SphError::Input { .. }) => {} // no checkpoint that fits: start afresh
            r => return make(r?, Fate::Ran),
        }
    }
    remove_stale(&plan.dir)?;
    make(finish(run_case(&plan.case, &file, &opts), &plan.dir)?, Fate::Ran)
}

/// The summary of a run that finished or stopped (a stopped run's `run.json`
/// records why); other errors pass through.
fn finish(r: Result<crate::run::RunOutcome>, dir: &Path) -> Result<RunSummary> {
    match r {
        Ok(o) => Ok(o.summary),
        Err(SphError::Blowup { .. }) => RunSummary::read(dir),
        Err(e) => Err(e),
    }
}

fn bar(n: usize, show: bool) -> ProgressBar {
    if !(show && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(n as u64);
    b.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs [{elapsed_precise} < {eta_precise}] {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b
}

/// Execute `plans` (in any order, `jobs` at a time); results come back in plan order.
pub fn execute(plans: &[&RunPlan], studies: &[Study], profile: Profile, opts: ExecOptions) -> Result<Vec<(RunResult, Fate)>> {
    let n = plans.len();
    let jobs = opts.jobs.clamp(1, n.max(1));
    let inner = (opts.threads / jobs).max(1);
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let slots: Mutex<Vec<Option<(RunResult, Fate)>>> = Mutex::new((0..n).map(|_| None).collect());
    let first_error: Mutex<Option<(usize, SphError)>> = Mutex::new(None);
    let fail = |k: usize, e: SphError| {
        stop.store(true, Ordering::SeqCst);
        if let Ok(mut f) = first_error.lock() {
            if f.as_ref().is_none_or(|(j, _)| k < *j) {
                *f = Some((k, e));
            }
        }
    };
    let pb = bar(n, opts.progress);
    let lines = opts.progress && pb.is_hidden();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                let pool = match rayon::ThreadPoolBuilder::new().num_threads(inner).build() {
                    Ok(p) => p,
                    Err(e) => return fail(0, SphError::Usage(format!("cannot start {inner} worker threads: {e}"))),
                };
                while !stop.load(Ordering::SeqCst) {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    if k >= n {
                        break;
                    }
                    let p = plans[k];
                    let label = format!("{}/{}", studies[p.study].name(), p.name);
                    pb.set_message(label.clone());
                    let start = Instant::now();
                    let r = pool.install(|| one(p, &studies[p.study], profile, opts));
                    let what = match &r {
                        Ok((res, fate)) => format!(
                            "{} ({:?}, {:.1} s)",
                            if res.summary.status == "ok" { "ok" } else { "STOPPED" },
                            fate,
                            start.elapsed().as_secs_f64()
                        ),
                        Err(e) => format!("error: {e}"),
                    };
                    pb.inc(1);
                    if lines {
                        eprintln!("verify: run {}/{n} {label}: {what}", k + 1);
                    } else if !pb.is_hidden() {
                        pb.println(format!("{label}: {what}"));
                    }
                    match r {
                        Ok(v) => {
                            if let Ok(mut s) = slots.lock() {
                                s[k] = Some(v);
                            }
                        }
                        Err(e) => fail(k, e),
                    }
                }
            });
        }
    });
    pb.finish_and_clear();
    if let Some((_, e)) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let slots = slots.into_inner().map_err(|_| SphError::Usage("a worker thread panicked".into()))?;
    slots
        .into_iter()
        .map(|s| s.ok_or_else(|| SphError::Usage("a run was not executed".into())))
        .collect()
}
