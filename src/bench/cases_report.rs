//! `sph bench --cases --report DIR`: `DIR/performance/cases.md` (the machine, how
//! the runs were timed, one row per case, code and thread count, and the speed
//! criteria of the speed issue) and `cases.csv` (every round, units in the
//! headers), beside the lattice bench's files. Written atomically.

use super::cases::{fastest, CaseRun};
use super::machine::Machine;
use super::report::verdict_text;
use crate::error::{Result, SphError};
use crate::output::write_atomic;
use crate::report::format::{csv_num, sig};
use crate::report::table::Table;
use crate::timestep::DtLimitCounts;
use std::path::Path;

/// Our 1-thread wall time over the peer's serial one must be at most this [-].
pub const PEER_RATIO_MAX: f64 = 1.0 / 3.0;
/// Speed-up from 1 to 2 threads on the peer's case, at least [-].
pub const TWO_THREAD_SPEEDUP_MIN: f64 = 1.8;
/// Voluntary context switches per step of a 1-thread run, at most [-].
pub const SWITCHES_PER_STEP_MAX: f64 = 1.0;
/// Above this share of the cores busy with other work before the rounds [-], a
/// speed-up over threads is not the code's: beside another busy process a
/// 2-thread run runs on about one core (docs/BENCHMARKS.md).
pub const BUSY_SHARE_MAX: f64 = 0.05;
/// The verdict of a speed-up measured on a busy machine.
const NOT_JUDGED: &str = "not judged (machine busy)";
const DIGITS: usize = 3;

/// What the cases report shows.
#[derive(Debug, Clone)]
pub struct CasesReport<'a> {
    pub machine: &'a Machine,
    /// Load averages after the last run [-].
    pub load_after: [f64; 3],
    /// The share of the cores other processes kept busy in the second before
    /// the first round [-] (`machine::busy_share`; None where unknown).
    pub busy_before: Option<f64>,
    pub rounds: usize,
    pub runs: &'a [CaseRun],
    /// The case the peer runs (its rows compare with ours on it).
    pub peer_case: Option<&'a str>,
}

fn opt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| sig(v, DIGITS))
}

fn switches_per_step(r: &CaseRun) -> Option<f64> {
    r.steps.filter(|&s| s > 0).map(|s| r.usage.voluntary as f64 / s as f64)
}

/// "CFL 97 %, output 3 %": the limits that set Δt, by share of steps.
fn limits_text(c: &DtLimitCounts) -> String {
    let all = [("CFL", c.cfl), ("force", c.force), ("viscous", c.viscous), ("capillary", c.capillary), ("diffusion", c.diffusion), ("output time", c.output)];
    let total: u64 = all.iter().map(|(_, n)| n).sum();
    if total == 0 {
        return "–".into();
    }
    all.iter().filter(|(_, n)| *n > 0).map(|(name, n)| format!("{name} {:.0} %", 100.0 * *n as f64 / total as f64)).collect::<Vec<_>>().join(", ")
}

fn table(runs: &[CaseRun]) -> String {
    let mut t = Table::new(
        [
            "case", "code", "threads", "fluid particles", "steps", "Δt min–max [s]", "Δt set by (share of steps)", "t_end [s]", "wall [s] (fastest)", "time loop [s]", "wall, every round [s]", "user [s]", "sys [s]",
            "voluntary switches per step", "particle-steps/s", "speed-up over 1 thread",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    );
    let best = fastest(runs);
    for (r, walls) in &best {
        let one = best.iter().find(|(o, _)| o.case == r.case && o.code == r.code && o.threads == 1).map(|(o, _)| o.usage.wall_s);
        let rate = match (r.particles, r.steps) {
            (Some(n), Some(s)) => Some(n as f64 * s as f64 / r.usage.wall_s),
            _ => None,
        };
        t.push(vec![
            r.case.clone(),
            r.code.clone(),
            r.threads.to_string(),
            r.particles.map_or("–".into(), |n| n.to_string()),
            r.steps.map_or("–".into(), |n| n.to_string()),
            match (r.dt_min, r.dt_max) {
                (Some(a), Some(b)) => format!("{}–{}", sig(a, DIGITS), sig(b, DIGITS)),
                _ => "–".into(),
            },
            r.dt_limited_by.map_or("–".into(), |c| limits_text(&c)),
            opt(r.t_end),
            sig(r.usage.wall_s, DIGITS),
            opt(r.run_s),
            walls.iter().map(|w| sig(*w, DIGITS)).collect::<Vec<_>>().join(", "),
            sig(r.usage.user_s, DIGITS),
            sig(r.usage.sys_s, DIGITS),
            opt(switches_per_step(r)),
            opt(rate),
            opt(one.map(|o| o / r.usage.wall_s)),
        ]);
    }
    t.to_markdown()
}

/// The speed criteria, each with its measured value (None: not measured), its
/// verdict and whether it is a speed-up over threads (not judged on a busy machine).
pub fn criteria(runs: &[CaseRun], peer_case: Option<&str>) -> Vec<(String, Option<f64>, Option<bool>, bool)> {
    let best: Vec<CaseRun> = fastest(runs).into_iter().map(|(r, _)| r).collect();
    let wall = |case: &str, ours: bool, t: usize| best.iter().find(|r| r.case == case && (r.code == "ours") == ours && r.threads == t).map(|r| r.usage.wall_s);
    let mut out = Vec::new();
    if let Some(peer) = peer_case {
        // the peer's case as we run it, and its variants ("case, variant")
        let ours = best.iter().filter(|r| r.code == "ours" && r.threads == 1 && (r.case == peer || r.case.starts_with(&format!("{peer}, "))));
        for case in ours.map(|r| r.case.as_str()) {
            let ratio = wall(case, true, 1).zip(wall(peer, false, 1)).map(|(o, p)| o / p);
            out.push((format!("{case}: our 1-thread wall time / the peer's serial ≤ {:.3}", PEER_RATIO_MAX), ratio, ratio.map(|r| r <= PEER_RATIO_MAX), false));
            let s = wall(case, true, 1).zip(wall(case, true, 2)).map(|(a, b)| a / b);
            out.push((format!("{case}: our speed-up 1 → 2 threads ≥ {TWO_THREAD_SPEEDUP_MIN}"), s, s.map(|s| s >= TWO_THREAD_SPEEDUP_MIN), true));
        }
    }
    for r in best.iter().filter(|r| r.code == "ours" && r.threads == 1) {
        let s = switches_per_step(r);
        out.push((format!("{}: voluntary context switches per step on 1 thread ≤ {SWITCHES_PER_STEP_MAX}", r.case), s, s.map(|s| s <= SWITCHES_PER_STEP_MAX), false));
    }
    out
}

fn markdown(r: &CasesReport) -> String {
    let m = r.machine;
    let mut s = format!(
        "# Whole runs of shipped cases\n\n{} ({} cores), commit {}, {}; load average before {:.2} {:.2} {:.2}, after {:.2} {:.2} {:.2}.\n\n",
        m.cpu_model, m.cores, m.commit, m.date, m.load_before[0], m.load_before[1], m.load_before[2], r.load_after[0], r.load_after[1], r.load_after[2]
    );
    s.push_str(&format!(
        "Each run is `sph run CASE --threads N` as a user runs it (set-up, every step, CSV and VTU frames, run.json), a child \
         process timed from spawn to exit (the time loop alone: our run.json's `wall_s`, PySPH's \"Run took\"); user and system time and context switches are the child's (`getrusage`). \
         {} rounds, each running every case on every thread count and then the peer, so that another job on the \
         machine slows each alike; the fastest round is shown, every round's wall time beside it. \
         Generated by `sph bench --cases --report DIR` (`src/bench/cases.rs`).\n\n",
        r.rounds
    ));
    match r.busy_before {
        Some(b) if b > BUSY_SHARE_MAX => s.push_str(&format!(
            "**The machine was not idle**: other processes kept {:.0} % of the cores busy in the second before the first round. \
             Beside another busy process a 2-thread run runs on about one core (`docs/BENCHMARKS.md`), so the speed-ups over threads \
             below are not the code's and their criteria are not judged.\n\n",
            100.0 * b
        )),
        Some(b) => s.push_str(&format!("Other processes kept {:.0} % of the cores busy in the second before the first round.\n\n", 100.0 * b)),
        None => {}
    }
    s.push_str(&table(r.runs));
    s.push_str("\n## Criteria (speed issue)\n\n| criterion | measured | verdict |\n|---|---|---|\n");
    let idle = r.busy_before.is_none_or(|b| b <= BUSY_SHARE_MAX);
    for (what, v, pass, over_threads) in criteria(r.runs, r.peer_case) {
        // a speed-up over threads measured beside other work is not judged
        let verdict = if over_threads && !idle { NOT_JUDGED } else { verdict_text(pass) };
        s.push_str(&format!("| {what} | {} | {verdict} |\n", opt(v)));
    }
    s
}

fn csv(r: &CasesReport) -> String {
    let mut t = Table::new(
        [
            "case", "code", "threads [-]", "round [-]", "wall [s]", "time_loop [s]", "user [s]", "sys [s]", "voluntary_switches [-]", "involuntary_switches [-]", "steps [-]", "dt_min [s]", "dt_max [s]",
            "fluid_particles [-]", "t_end [s]", "cpu_model", "cores [-]", "load_1min_before [-]", "commit", "date",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    );
    let m = r.machine;
    let o = |v: Option<f64>| v.map_or(String::new(), csv_num);
    for x in r.runs {
        t.push(vec![
            x.case.clone(),
            x.code.clone(),
            x.threads.to_string(),
            x.round.to_string(),
            csv_num(x.usage.wall_s),
            o(x.run_s),
            csv_num(x.usage.user_s),
            csv_num(x.usage.sys_s),
            x.usage.voluntary.to_string(),
            x.usage.involuntary.to_string(),
            x.steps.map_or(String::new(), |s| s.to_string()),
            o(x.dt_min),
            o(x.dt_max),
            x.particles.map_or(String::new(), |s| s.to_string()),
            o(x.t_end),
            m.cpu_model.clone(),
            m.cores.to_string(),
            csv_num(m.load_before[0]),
            m.commit.clone(),
            m.date.clone(),
        ]);
    }
    t.to_csv()
}

/// Write `dir/performance/cases.{md,csv}`.
pub fn write(dir: &Path, r: &CasesReport) -> Result<()> {
    let out = dir.join("performance");
    std::fs::create_dir_all(&out).map_err(|e| SphError::io(&out, e))?;
    write_atomic(&out.join("cases.md"), markdown(r).as_bytes())?;
    write_atomic(&out.join("cases.csv"), csv(r).as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::cases::Usage;
    use super::*;

    fn run(code: &str, threads: usize, wall: f64, steps: Option<u64>, switches: i64) -> CaseRun {
        let usage = Usage { wall_s: wall, voluntary: switches, ..Default::default() };
        CaseRun { case: "db".into(), code: code.into(), threads, round: 0, usage, run_s: Some(0.9 * wall), steps, dt_limited_by: None, dt_min: Some(1e-4), dt_max: Some(2e-4), particles: steps.map(|_| 100), t_end: Some(0.7) }
    }

    #[test]
    fn criteria_compare_with_the_peer_and_count_switches() {
        let variant = |threads, wall| CaseRun { case: "db, integrator = pec".into(), ..run("ours", threads, wall, Some(1000), 100) };
        let runs = [run("ours", 1, 3.0, Some(1000), 500), run("ours", 2, 1.6, Some(1000), 9000), variant(1, 4.0), variant(2, 3.0), run("PySPH", 1, 10.0, None, 0), run("PySPH", 2, 6.0, None, 0)];
        let c = criteria(&runs, Some("db"));
        assert_eq!(c.len(), 6, "{c:?}");
        assert_eq!((c[0].1, c[0].2), (Some(0.3), Some(true)));
        assert_eq!(c[1].2, Some(true));
        // the variant against the same peer run
        assert!(c[2].0.starts_with("db, integrator = pec: our 1-thread") && c[2].1 == Some(0.4) && c[2].2 == Some(false), "{c:?}");
        assert_eq!(c[3].2, Some(false));
        assert_eq!((c[4].1, c[4].2), (Some(0.5), Some(true)));
        let m = Machine { cpu_model: "cpu".into(), cores: 2, load_before: [0.1; 3], commit: "abc".into(), date: "today".into() };
        let dir = std::env::temp_dir().join(format!("sph_cases_report_{}", std::process::id()));
        write(&dir, &CasesReport { machine: &m, load_after: [0.2; 3], busy_before: Some(0.01), rounds: 1, runs: &runs, peer_case: Some("db") }).unwrap();
        let md = std::fs::read_to_string(dir.join("performance/cases.md")).unwrap();
        assert!(md.contains("| db | PySPH | 1 |") && md.contains("PASS"), "{md}");
        assert!(md.contains("kept 1 % of the cores busy") && !md.contains("not idle"), "{md}");
        // beside other work the speed-ups are shown and not judged; the rest is
        write(&dir, &CasesReport { machine: &m, load_after: [0.2; 3], busy_before: Some(0.5), rounds: 1, runs: &runs, peer_case: Some("db") }).unwrap();
        let md = std::fs::read_to_string(dir.join("performance/cases.md")).unwrap();
        assert!(md.contains("**The machine was not idle**: other processes kept 50 %"), "{md}");
        let verdict = |what: &str| md.lines().find(|l| l.starts_with(&format!("| db: {what}"))).map(|l| l.rsplit('|').nth(1).unwrap_or("").trim().to_string());
        assert_eq!(verdict("our speed-up").as_deref(), Some(NOT_JUDGED), "{md}");
        assert_eq!(verdict("our 1-thread").as_deref(), Some(verdict_text(Some(true))), "{md}");
        assert_eq!(std::fs::read_to_string(dir.join("performance/cases.csv")).unwrap().lines().count(), 7);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
