//! `sph bench --cases`: whole runs of shipped cases as a user runs them (`sph run
//! CASE --threads N`: set-up, every step, frames and run.json), each a child
//! process timed from spawn to exit, and optionally a peer code's command beside
//! them (PySPH's `dam_break_2d`). Rounds interleave every (case, threads) and the
//! peer (1, 2, peer, 1, 2, peer, …) so that another job on the machine slows each
//! alike; the fastest round is reported and every round kept. Per run: wall time,
//! the child's user and system time and context switches (`getrusage`,
//! `RUSAGE_CHILDREN`, taken before and after each child), and from its run.json
//! the steps, Δt range and fluid particles.

use crate::error::{Result, SphError};
use crate::timestep::DtLimitCounts;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// A shipped case with the end time and frame interval it is timed to.
#[derive(Debug, Clone, Copy)]
pub struct TimedCase {
    pub file: &'static str,
    /// `--set` overrides (end time, frame interval).
    pub sets: &'static [&'static str],
    /// Appended to the case's name in the report when not empty: what the
    /// overrides change besides time and frames.
    pub variant: &'static str,
}

/// The cases `--cases` times by default: the dam break of the PySPH comparison to
/// t = 0.7 s with frames every 0.01 s (as PySPH's `dam_break_2d --tf 0.7`), with
/// our default integrator (two evaluations per step) and with PySPH's (`"pec"`,
/// one), the paper's still-water tank, Hysing's bubble and the paper's bubble,
/// each to an end time that takes 10–15 s on one core.
pub const DEFAULT_CASES: [TimedCase; 5] = [
    TimedCase { file: "verification/cases/dam_break_pysph.toml", sets: &["time.end=0.7", "time.output_interval=0.01"], variant: "" },
    TimedCase { file: "verification/cases/dam_break_pysph.toml", sets: &["time.end=0.7", "time.output_interval=0.01", "numerics.integrator=pec"], variant: "integrator = pec" },
    TimedCase { file: "verification/cases/still_water.toml", sets: &["time.end=0.1", "time.output_interval=0.01"], variant: "" },
    TimedCase { file: "verification/cases/hysing_bubble.toml", sets: &["time.end=1.0", "time.output_interval=0.05"], variant: "" },
    TimedCase { file: "verification/cases/rising_bubble.toml", sets: &["time.end=0.05", "time.output_interval=0.01"], variant: "" },
];

impl TimedCase {
    /// The case's name in the report: the file's stem, and the variant after a comma.
    pub fn name(&self) -> String {
        let stem = Path::new(self.file).file_stem().map_or_else(|| self.file.to_string(), |s| s.to_string_lossy().into_owned());
        if self.variant.is_empty() {
            stem
        } else {
            format!("{stem}, {}", self.variant)
        }
    }
}

/// Rounds by default.
pub const DEFAULT_ROUNDS: usize = 3;

/// One child process's resource use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Usage {
    /// Wall time [s].
    pub wall_s: f64,
    /// User and system CPU time [s].
    pub user_s: f64,
    pub sys_s: f64,
    /// Voluntary and involuntary context switches.
    pub voluntary: i64,
    pub involuntary: i64,
}

/// One timed whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRun {
    /// Case name (ours) or the peer's label.
    pub case: String,
    /// "ours" or the peer's name.
    pub code: String,
    pub threads: usize,
    pub round: usize,
    pub usage: Usage,
    /// The code's own time for its time loop [s] (our run.json `wall_s`, PySPH's
    /// "Run took"), set-up and start-up excluded.
    pub run_s: Option<f64>,
    /// Steps (ours: run.json; PySPH: the last iteration in its log).
    pub steps: Option<u64>,
    /// Steps per Δt limit (ours: run.json's `dt_limited_by`).
    pub dt_limited_by: Option<DtLimitCounts>,
    /// From our run.json (None for the peer): Δt range [s], fluid particles, t_end [s].
    pub dt_min: Option<f64>,
    pub dt_max: Option<f64>,
    pub particles: Option<u64>,
    pub t_end: Option<f64>,
}

/// A peer code's command, run with `threads` set by `OMP_NUM_THREADS` and, for
/// more than one thread, `parallel_flag` appended.
#[derive(Debug, Clone)]
pub struct Peer {
    pub name: String,
    pub case: String,
    /// The command line, split on whitespace.
    pub command: Vec<String>,
    /// Appended for more than one thread (PySPH: `--openmp`).
    pub parallel_flag: String,
}

/// What to time.
#[derive(Debug, Clone)]
pub struct CasesSpec {
    pub cases: Vec<TimedCase>,
    pub threads: Vec<usize>,
    pub rounds: usize,
    /// Our `sph` binary.
    pub exe: PathBuf,
    pub peer: Option<Peer>,
    /// Scratch folder for the runs' output (removed after each run).
    pub scratch: PathBuf,
}

#[cfg(unix)]
fn children_usage() -> Usage {
    // SAFETY: getrusage writes one rusage struct into the zeroed value we own.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let ok = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) } == 0;
    if !ok {
        return Usage::default();
    }
    let t = |tv: libc::timeval| tv.tv_sec as f64 + 1e-6 * tv.tv_usec as f64;
    Usage { wall_s: 0.0, user_s: t(ru.ru_utime), sys_s: t(ru.ru_stime), voluntary: ru.ru_nvcsw as i64, involuntary: ru.ru_nivcsw as i64 }
}

#[cfg(not(unix))]
fn children_usage() -> Usage {
    Usage::default()
}

/// Run `cmd` to completion and measure it, with its standard output; an exit
/// status other than 0 is an error naming the command.
pub fn time_child(mut cmd: Command) -> Result<(Usage, String)> {
    let before = children_usage();
    let start = Instant::now();
    let out = cmd.output().map_err(|e| SphError::Usage(format!("cannot start {cmd:?}: {e}")))?;
    let wall_s = start.elapsed().as_secs_f64();
    let after = children_usage();
    if !out.status.success() {
        let tail: String = String::from_utf8_lossy(&out.stderr).lines().rev().take(3).collect::<Vec<_>>().join(" | ");
        return Err(SphError::Usage(format!("{cmd:?} failed ({}): {tail}", out.status)));
    }
    let usage = Usage {
        wall_s,
        user_s: after.user_s - before.user_s,
        sys_s: after.sys_s - before.sys_s,
        voluntary: after.voluntary - before.voluntary,
        involuntary: after.involuntary - before.involuntary,
    };
    Ok((usage, String::from_utf8_lossy(&out.stdout).into_owned()))
}

/// What a run.json says of a run.
struct RunFacts {
    steps: u64,
    dt_min: f64,
    dt_max: f64,
    particles: u64,
    t_end: f64,
    wall_s: f64,
    dt_limited_by: Option<DtLimitCounts>,
}

/// Steps, Δt range and limits, fluid particles, t_end and the loop's wall time from a run.json.
fn run_facts(dir: &Path) -> Result<RunFacts> {
    let path = dir.join("run.json");
    let text = std::fs::read_to_string(&path).map_err(|e| SphError::Usage(format!("{}: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| SphError::Usage(format!("{}: {e}", path.display())))?;
    let num = |k: &str| v[k].as_f64().ok_or_else(|| SphError::Usage(format!("{}: no number `{k}`", path.display())));
    let fluid = v["particles"]["water"].as_u64().unwrap_or(0) + v["particles"]["air"].as_u64().unwrap_or(0);
    Ok(RunFacts {
        steps: num("steps")? as u64,
        dt_min: num("dt_min")?,
        dt_max: num("dt_max")?,
        particles: fluid,
        t_end: num("t_end")?,
        wall_s: num("wall_s")?,
        dt_limited_by: serde_json::from_value(v["dt_limited_by"].clone()).ok(),
    })
}

/// One whole run of ours.
fn time_ours(spec: &CasesSpec, case: &TimedCase, threads: usize, round: usize) -> Result<CaseRun> {
    let out = spec.scratch.join(format!("run_{threads}"));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = Command::new(&spec.exe);
    cmd.arg("run").arg(case.file).arg("--threads").arg(threads.to_string()).arg("--quiet").arg("--out").arg(&out);
    for s in case.sets {
        cmd.arg("--set").arg(s);
    }
    let (usage, _) = time_child(cmd)?;
    let f = run_facts(&out)?;
    let _ = std::fs::remove_dir_all(&out);
    Ok(CaseRun {
        case: case.name(),
        code: "ours".into(),
        threads,
        round,
        usage,
        run_s: Some(f.wall_s),
        steps: Some(f.steps),
        dt_limited_by: f.dt_limited_by,
        dt_min: Some(f.dt_min),
        dt_max: Some(f.dt_max),
        particles: Some(f.particles),
        t_end: Some(f.t_end),
    })
}

/// One run of the peer.
fn time_peer(spec: &CasesSpec, peer: &Peer, threads: usize, round: usize) -> Result<CaseRun> {
    let out = spec.scratch.join("peer");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).map_err(|e| SphError::Usage(format!("{}: {e}", out.display())))?;
    let (prog, args) = peer.command.split_first().ok_or_else(|| SphError::Usage("--peer-cmd is empty".into()))?;
    let mut cmd = Command::new(prog);
    cmd.args(args).current_dir(&out).env("OMP_NUM_THREADS", threads.to_string());
    if threads > 1 {
        cmd.arg(&peer.parallel_flag);
    }
    let (usage, stdout) = time_child(cmd)?;
    let (steps, run_s) = pysph_log(&out);
    // PySPH prints "No of particles:" then "  fluid: N"
    let particles = stdout.lines().find_map(|l| l.trim().strip_prefix("fluid:").and_then(|n| n.trim().parse().ok()));
    let _ = std::fs::remove_dir_all(&out);
    Ok(CaseRun { case: peer.case.clone(), code: peer.name.clone(), threads, round, usage, run_s, steps, dt_limited_by: None, dt_min: None, dt_max: None, particles, t_end: None })
}

/// The last iteration and the "Run took: S secs" of the PySPH log that a run in
/// `dir` wrote (`*_output/*.log`); None where absent.
fn pysph_log(dir: &Path) -> (Option<u64>, Option<f64>) {
    let logs = std::fs::read_dir(dir).into_iter().flatten().flatten().filter(|e| e.path().is_dir()).flat_map(|d| std::fs::read_dir(d.path()).into_iter().flatten().flatten());
    let Some(text) = logs.filter(|e| e.path().extension().is_some_and(|x| x == "log")).find_map(|e| std::fs::read_to_string(e.path()).ok()) else {
        return (None, None);
    };
    parse_pysph_log(&text)
}

/// (last iteration, run time [s]) of a PySPH log's text.
pub fn parse_pysph_log(text: &str) -> (Option<u64>, Option<f64>) {
    let after = |line: &str, key: &str| line.split_once(key).map(|(_, r)| r.trim_start().to_string());
    let steps = text.lines().rev().find_map(|l| after(l, "iteration ")).and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next().and_then(|n| n.parse().ok()));
    let run = text.lines().rev().find_map(|l| after(l, "Run took:")).and_then(|r| r.split_whitespace().next().and_then(|n| n.parse().ok()));
    (steps, run)
}

/// Every round of every (case, threads) and of the peer, interleaved; `progress`
/// sees each run as it ends.
pub fn time_cases(spec: &CasesSpec, mut progress: impl FnMut(&CaseRun)) -> Result<Vec<CaseRun>> {
    if spec.threads.is_empty() || spec.threads.contains(&0) || spec.rounds == 0 {
        return Err(SphError::Usage("--threads and --rounds must be positive".into()));
    }
    std::fs::create_dir_all(&spec.scratch).map_err(|e| SphError::Usage(format!("{}: {e}", spec.scratch.display())))?;
    let mut runs = Vec::new();
    for round in 0..spec.rounds {
        for case in &spec.cases {
            for &t in &spec.threads {
                let r = time_ours(spec, case, t, round)?;
                progress(&r);
                runs.push(r);
            }
        }
        if let Some(peer) = &spec.peer {
            for &t in &spec.threads {
                let r = time_peer(spec, peer, t, round)?;
                progress(&r);
                runs.push(r);
            }
        }
    }
    Ok(runs)
}

/// The fastest round of each (case, code, threads), in first-seen order, with the
/// wall times of all its rounds [s].
pub fn fastest(runs: &[CaseRun]) -> Vec<(CaseRun, Vec<f64>)> {
    let mut out: Vec<(CaseRun, Vec<f64>)> = Vec::new();
    for r in runs {
        match out.iter_mut().find(|(f, _)| f.case == r.case && f.code == r.code && f.threads == r.threads) {
            Some((f, walls)) => {
                walls.push(r.usage.wall_s);
                if r.usage.wall_s < f.usage.wall_s {
                    *f = r.clone();
                }
            }
            None => out.push((r.clone(), vec![r.usage.wall_s])),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(case: &str, threads: usize, wall: f64) -> CaseRun {
        CaseRun { case: case.into(), code: "ours".into(), threads, round: 0, usage: Usage { wall_s: wall, ..Default::default() }, run_s: None, steps: None, dt_limited_by: None, dt_min: None, dt_max: None, particles: None, t_end: None }
    }

    #[test]
    fn fastest_keeps_the_quickest_round_and_every_wall_time() {
        let runs = [run("a", 1, 3.0), run("a", 2, 2.0), run("a", 1, 2.5), run("a", 2, 2.2)];
        let f = fastest(&runs);
        assert_eq!(f.len(), 2);
        assert_eq!((f[0].0.usage.wall_s, f[0].1.clone()), (2.5, vec![3.0, 2.5]));
        assert_eq!((f[1].0.usage.wall_s, f[1].1.clone()), (2.0, vec![2.0, 2.2]));
    }

    #[test]
    fn reads_steps_and_run_time_from_a_pysph_log() {
        let log = "INFO|2026|pysph.solver.solver|Writing output at time 0.699374, iteration 3900, dt = 0.000142979\n\
                   INFO|2026|pysph.solver.solver|Writing output at time 0.7, iteration 3905, dt = 2.98179e-05\n\
                   INFO|2026|pysph.solver.application|Run took: 10.27303 secs\n";
        assert_eq!(parse_pysph_log(log), (Some(3905), Some(10.27303)));
        assert_eq!(parse_pysph_log(""), (None, None));
    }

    #[test]
    fn a_failing_child_is_an_error_naming_it() {
        let e = time_child(Command::new("false")).unwrap_err().to_string();
        assert!(e.contains("false"), "{e}");
        let (ok, _) = time_child(Command::new("true")).unwrap();
        assert!(ok.wall_s >= 0.0 && ok.voluntary >= 0);
    }
}
