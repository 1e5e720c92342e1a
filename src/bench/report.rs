//! `sph bench --report DIR`: `DIR/performance/` with `performance.md` (machine,
//! what is counted, the tables, the criteria of issue 7, the PySPH comparison),
//! `performance.csv` (every row with its units and the machine), and the plots
//! `throughput_vs_n.svg` (particle-steps/s and pair interactions/s vs N, log x)
//! and `speedup_vs_threads.svg`. Every file is written atomically.

use super::criteria;
use super::machine::Machine;
use super::timing::{MIN_SECONDS, MIN_STEPS, WARMUP_STEPS, WINDOWS};
use super::BenchRow;
use crate::error::{Result, SphError};
use crate::output::write_atomic;
use crate::report::format::{csv_num, sig};
use crate::report::plot::{render_svg, Chart, Series, Style};
use crate::report::table::Table;
use std::path::Path;

/// Published serial throughput of PySPH 1.0b2's `dam_break_2d` on a 2-core
/// machine of this kind [particle-steps/s] (issue 7).
pub const PYSPH_SERIAL: f64 = 0.94e6;
/// The same on 2 threads [particle-steps/s].
pub const PYSPH_TWO_THREADS: f64 = 1.28e6;
/// SPHysics2D v2.2 on the same machine [particle-steps/s].
pub const SPHYSICS_SERIAL: f64 = 0.43e6;
/// Significant digits in the Markdown tables.
const DIGITS: usize = 3;

/// Everything a report shows.
#[derive(Debug, Clone)]
pub struct Report<'a> {
    pub machine: &'a Machine,
    /// Rows of the standard two-phase case.
    pub rows: &'a [BenchRow],
    /// Rows of the PySPH-comparable dam break.
    pub pysph: &'a [BenchRow],
}

const COLUMNS: [&str; 17] = [
    "case",
    "dx [m]",
    "particles [-]",
    "threads [-]",
    "neighbours_mean [-]",
    "particle_steps_per_s [1/s]",
    "particle_evaluations_per_s [1/s]",
    "pair_interactions_per_s [1/s]",
    "pair_interactions_per_s_per_thread [1/s]",
    "bytes_per_particle [B]",
    "steps [-]",
    "seconds [s]",
    "cpu_model",
    "cores [-]",
    "load_1min_before [-]",
    "commit",
    "date",
];

fn csv(r: &Report) -> String {
    let mut t = Table::new(COLUMNS.iter().map(|c| c.to_string()).collect());
    let m = r.machine;
    for row in r.rows.iter().chain(r.pysph) {
        t.push(vec![
            row.case.clone(),
            csv_num(row.dx),
            row.particles.to_string(),
            row.threads.to_string(),
            csv_num(row.neighbours_mean),
            csv_num(row.particle_steps_per_s),
            csv_num(row.particle_evaluations_per_s),
            csv_num(row.pair_interactions_per_s),
            csv_num(row.pair_interactions_per_s_per_thread),
            csv_num(row.bytes_per_particle),
            row.steps.to_string(),
            csv_num(row.seconds),
            m.cpu_model.clone(),
            m.cores.to_string(),
            csv_num(m.load_before[0]),
            m.commit.clone(),
            m.date.clone(),
        ]);
    }
    t.to_csv()
}

fn md_table(rows: &[BenchRow]) -> String {
    let cols = ["N", "threads", "neighbours", "particle-steps/s", "particle-evaluations/s", "pair interactions/s", "per thread", "B/particle"];
    let mut t = Table::new(cols.iter().map(|c| c.to_string()).collect());
    for r in rows {
        t.push(vec![
            r.particles.to_string(),
            r.threads.to_string(),
            sig(r.neighbours_mean, DIGITS),
            sig(r.particle_steps_per_s, DIGITS),
            sig(r.particle_evaluations_per_s, DIGITS),
            sig(r.pair_interactions_per_s, DIGITS),
            sig(r.pair_interactions_per_s_per_thread, DIGITS),
            sig(r.bytes_per_particle, DIGITS),
        ]);
    }
    t.to_markdown()
}

/// PASS, FAIL or "not measured" for a criterion's verdict.
pub(super) fn verdict_text(pass: Option<bool>) -> &'static str {
    match pass {
        Some(true) => "PASS",
        Some(false) => "FAIL",
        None => "not measured",
    }
}

fn pysph_text(rows: &[BenchRow]) -> String {
    let mut s = String::from(
        "Single-phase dam break as PySPH's `examples/dam_break_2d.py` (a 1 m × 2 m water column in a 4 m × 4 m \
         tank, Δx = 0.03 m, h = 1.3Δx; `verification/cases/dam_break_pysph.toml`). PySPH's example integrates with \
         its `EPECIntegrator` (evaluate–predict–evaluate–correct), two rate evaluations per step like this code's \
         predictor–corrector, so particle-steps/s compare one-to-one and particle-evaluations/s are twice that in \
         both codes. Differences: PySPH's example stacks two staggered lattices (≈ 4.4k fluid particles of half \
         the mass, ≈ 40 neighbours in its quintic Wendland support) and two wall layers of particles that carry \
         density; this case has one lattice (≈ 2.2k fluid particles, ≈ 20 neighbours, the peers' \"some 20\") and \
         one line of repulsive wall particles. The peers' figures are the published ones (issue 7), not measured here.\n\n",
    );
    s.push_str(&md_table(rows));
    s.push_str("\n| code | threads | particle-steps/s | this code / peer |\n|---|---|---|---|\n");
    let ours = |t: usize| rows.iter().find(|r| r.threads == t).map(|r| r.particle_steps_per_s);
    for (name, t, v) in [("PySPH 1.0b2", 1, PYSPH_SERIAL), ("PySPH 1.0b2", 2, PYSPH_TWO_THREADS), ("SPHysics2D v2.2", 1, SPHYSICS_SERIAL)] {
        let ratio = ours(t).map_or("–".to_string(), |o| format!("{:.2}", o / v));
        s.push_str(&format!("| {name} | {t} | {} | {ratio} |\n", sig(v, DIGITS)));
    }
    s
}

/// How the rows were timed (`super::timing`).
fn timing_text() -> String {
    format!(
        "Timing: per thread count {WARMUP_STEPS} untimed steps, then {WINDOWS} windows of at least {MIN_STEPS} steps and \
         {MIN_SECONDS} s each, the thread counts' windows interleaved (1, 2, 1, 2, …) so that a disturbance of the \
         machine falls on both alike; the fastest window of each thread count is reported (set-up not timed).\n\n"
    )
}

fn markdown(r: &Report) -> String {
    let m = r.machine;
    let mut s = format!(
        "# Performance\n\nCommit `{}`, {}. Machine: {} × \"{}\"; load average before measuring {:.2} / {:.2} / {:.2} \
         (1 / 5 / 15 min). Regenerate: `cargo run --release --bin sph -- bench --report reports` \
         (options in the README).\n\n",
        m.commit, m.date, m.cores, m.cpu_model, m.load_before[0], m.load_before[1], m.load_before[2]
    );
    s.push_str(
        "Standard case: `verification/cases/bench_bubble.toml` (still water with an air bubble, all physics on: \
         continuity, momentum, Cleary viscosity, interface term χ = 0.08, surface tension σ = 0.072 N/m, δ-SPH \
         δ = 0.1, repulsive walls, Shepard filter, concentration with D = 1e-3 m²/s). A pair interaction is one \
         particle visiting one neighbour within 2h in one neighbour pass; per rate evaluation the passes are colour, \
         normal, curvature (interface pairs only), the concentration normalisation and the fused force pass (fluid \
         and wall pairs); two evaluations per step, plus the Shepard filter every 30 steps (`src/bench/count.rs`). \
         Memory: heap held per particle (fluid and wall). ",
    );
    s.push_str(&timing_text());
    s.push_str(&md_table(r.rows));
    s.push_str("\n## Criteria (issue 7)\n\n| criterion | measured | verdict |\n|---|---|---|\n");
    for v in criteria::all(r.rows) {
        s.push_str(&format!("| {} | {} | {} |\n", v.name, v.measured, verdict_text(v.pass)));
    }
    s.push_str("\n![throughput vs N](throughput_vs_n.svg)\n\n![speed-up vs threads](speedup_vs_threads.svg)\n");
    if !r.pysph.is_empty() {
        s.push_str("\n## Comparison with PySPH and SPHysics\n\n");
        s.push_str(&pysph_text(r.pysph));
    }
    s
}

fn thread_counts(rows: &[BenchRow]) -> Vec<usize> {
    let mut t: Vec<usize> = rows.iter().map(|r| r.threads).collect();
    t.sort_unstable();
    t.dedup();
    t
}

fn throughput_chart(rows: &[BenchRow]) -> Chart {
    let mut series = Vec::new();
    for t in thread_counts(rows) {
        let pts = |f: fn(&BenchRow) -> f64| rows.iter().filter(|r| r.threads == t).map(|r| (r.particles as f64, f(r))).collect();
        series.push(Series { label: format!("particle-steps/s, {t} thread(s)"), points: pts(|r| r.particle_steps_per_s), style: Style::LinePoints });
        series.push(Series { label: format!("pair interactions/s, {t} thread(s)"), points: pts(|r| r.pair_interactions_per_s), style: Style::LinePoints });
    }
    Chart {
        title: "Throughput vs N (flat: cost per step O(N))".into(),
        x_label: "fluid particles N [-]".into(),
        y_label: "rate [1/s]".into(),
        log_x: true,
        log_y: true,
        series,
    }
}

fn speedup_chart(rows: &[BenchRow]) -> Chart {
    let mut ns: Vec<usize> = rows.iter().map(|r| r.particles).collect();
    ns.sort_unstable();
    ns.dedup();
    let mut series = Vec::new();
    for n in ns {
        let at: Vec<&BenchRow> = rows.iter().filter(|r| r.particles == n).collect();
        let Some(base) = at.iter().find(|r| r.threads == 1) else { continue };
        let pts = at.iter().map(|r| (r.threads as f64, r.particle_steps_per_s / base.particle_steps_per_s)).collect();
        series.push(Series { label: format!("N = {n}"), points: pts, style: Style::LinePoints });
    }
    let max_t = thread_counts(rows).last().copied().unwrap_or(1) as f64;
    series.push(Series { label: "ideal".into(), points: vec![(1.0, 1.0), (max_t, max_t)], style: Style::Reference });
    Chart { title: "Speed-up vs threads".into(), x_label: "threads [-]".into(), y_label: "speed-up over 1 thread [-]".into(), log_x: false, log_y: false, series }
}

/// Write `dir/performance/`.
pub fn write(dir: &Path, r: &Report) -> Result<()> {
    let out = dir.join("performance");
    std::fs::create_dir_all(&out).map_err(|e| SphError::io(&out, e))?;
    let svg = |c: &Chart| render_svg(c).map_err(|e| SphError::Usage(format!("plot {}: {e}", c.title)));
    write_atomic(&out.join("performance.md"), markdown(r).as_bytes())?;
    write_atomic(&out.join("performance.csv"), csv(r).as_bytes())?;
    write_atomic(&out.join("throughput_vs_n.svg"), svg(&throughput_chart(r.rows))?.as_bytes())?;
    write_atomic(&out.join("speedup_vs_threads.svg"), svg(&speedup_chart(r.rows))?.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn writes_the_four_files() {
        let m = Machine { cpu_model: "cpu".into(), cores: 2, load_before: [0.1, 0.2, 0.3], commit: "abc".into(), date: "today".into() };
        let row = |n: usize, t: usize| BenchRow {
            case: "bench_bubble".into(),
            dx: 0.01,
            particles: n,
            threads: t,
            neighbours_mean: 20.0,
            particle_steps_per_s: 1e6 * t as f64,
            particle_evaluations_per_s: 2e6 * t as f64,
            pair_interactions_per_s: 1e8 * t as f64,
            pair_interactions_per_s_per_thread: 1e8,
            bytes_per_particle: 500.0,
            steps: 10,
            seconds: 1.0,
        };
        let rows = vec![row(10_000, 1), row(10_000, 2), row(40_000, 1), row(40_000, 2)];
        let pysph = vec![BenchRow { case: "dam_break_pysph".into(), ..row(2_200, 1) }];
        let dir = std::env::temp_dir().join(format!("sph_perf_report_{}", std::process::id()));
        write(&dir, &Report { machine: &m, rows: &rows, pysph: &pysph }).unwrap();
        let md = std::fs::read_to_string(dir.join("performance/performance.md")).unwrap();
        assert!(md.contains("PySPH 1.0b2") && md.contains("cpu") && md.contains("| 40000 | 2 |"));
        assert!(md.contains(&format!("then {WINDOWS} windows")) && md.contains("interleaved"));
        let csv = std::fs::read_to_string(dir.join("performance/performance.csv")).unwrap();
        assert_eq!(csv.lines().count(), 6);
        assert!(csv.starts_with("case,dx [m],particles [-]"));
        for f in ["throughput_vs_n.svg", "speedup_vs_threads.svg"] {
            assert!(std::fs::read_to_string(dir.join("performance").join(f)).unwrap().contains("<svg"));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
