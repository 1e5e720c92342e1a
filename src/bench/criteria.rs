//! The acceptance criteria of issue 7, evaluated on a set of benchmark rows of
//! the standard case: linear cost (particle-steps/s at the largest N within
//! [`LINEAR_TOLERANCE`] of that at [`LINEAR_REF_N`]), thread scaling (two threads
//! at least [`MIN_SPEEDUP`] × one thread at [`SPEEDUP_N`]) and throughput (at
//! least [`MIN_PAIRS_PER_CORE`] pair interactions per second per core at
//! [`SPEEDUP_N`]). A target N matches the row whose N is within
//! [`N_MATCH`] of it (the lattice rounds the count).

use super::BenchRow;

/// Reference N of the linearity criterion.
pub const LINEAR_REF_N: usize = 40_000;
/// Largest N of the linearity criterion.
pub const LINEAR_TOP_N: usize = 640_000;
/// Allowed relative drop of particle-steps/s from 40k to 640k [-].
pub const LINEAR_TOLERANCE: f64 = 0.30;
/// N of the speed-up and throughput criteria.
pub const SPEEDUP_N: usize = 160_000;
/// Required speed-up of 2 threads over 1 [-].
pub const MIN_SPEEDUP: f64 = 1.8;
/// Required pair interactions per second per core [1/s].
pub const MIN_PAIRS_PER_CORE: f64 = 40e6;
/// Relative tolerance when matching a target particle count [-].
pub const N_MATCH: f64 = 0.1;

/// One criterion's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    pub name: String,
    /// What was measured, in words with numbers.
    pub measured: String,
    /// None: not measured (a row is missing).
    pub pass: Option<bool>,
}

fn row(rows: &[BenchRow], n: usize, threads: usize) -> Option<&BenchRow> {
    rows.iter().find(|r| r.threads == threads && (r.particles as f64 - n as f64).abs() <= N_MATCH * n as f64)
}

fn missing(name: &str, what: &str) -> Verdict {
    Verdict { name: name.into(), measured: format!("not measured ({what})"), pass: None }
}

/// Particle-steps/s at 640k vs 40k, for each thread count measured at both.
pub fn linear_cost(rows: &[BenchRow], threads: usize) -> Verdict {
    let name = format!("cost per step linear in N ({threads} thread{})", if threads == 1 { "" } else { "s" });
    match (row(rows, LINEAR_REF_N, threads), row(rows, LINEAR_TOP_N, threads)) {
        (Some(a), Some(b)) => {
            let ratio = b.particle_steps_per_s / a.particle_steps_per_s;
            Verdict {
                name,
                measured: format!(
                    "{:.3e} particle-steps/s at N = {} vs {:.3e} at N = {}: ratio {:.2} (≥ {:.2} required)",
                    b.particle_steps_per_s,
                    b.particles,
                    a.particle_steps_per_s,
                    a.particles,
                    ratio,
                    1.0 - LINEAR_TOLERANCE
                ),
                pass: Some(ratio >= 1.0 - LINEAR_TOLERANCE),
            }
        }
        _ => missing(&name, "needs N ≈ 40k and 640k"),
    }
}

/// Two threads over one at 160k.
pub fn speedup(rows: &[BenchRow]) -> Verdict {
    let name = "two threads ≥ 1.8 × one thread at N = 160k";
    match (row(rows, SPEEDUP_N, 1), row(rows, SPEEDUP_N, 2)) {
        (Some(a), Some(b)) => {
            let s = b.particle_steps_per_s / a.particle_steps_per_s;
            Verdict { name: name.into(), measured: format!("speed-up {s:.2} at N = {}", a.particles), pass: Some(s >= MIN_SPEEDUP) }
        }
        _ => missing(name, "needs N ≈ 160k on 1 and 2 threads"),
    }
}

/// Pair interactions per second per core at 160k, on every thread count measured.
pub fn throughput(rows: &[BenchRow]) -> Verdict {
    let name = "≥ 40 M pair interactions/s per core at N = 160k";
    let at: Vec<&BenchRow> = rows.iter().filter(|r| (r.particles as f64 - SPEEDUP_N as f64).abs() <= N_MATCH * SPEEDUP_N as f64).collect();
    if at.is_empty() {
        return missing(name, "needs N ≈ 160k");
    }
    let text: Vec<String> = at.iter().map(|r| format!("{:.1} M/s per core on {} thread(s)", r.pair_interactions_per_s_per_thread / 1e6, r.threads)).collect();
    let pass = at.iter().all(|r| r.pair_interactions_per_s_per_thread >= MIN_PAIRS_PER_CORE);
    Verdict { name: name.into(), measured: text.join(", "), pass: Some(pass) }
}

/// Every criterion, for the thread counts present.
pub fn all(rows: &[BenchRow]) -> Vec<Verdict> {
    let mut threads: Vec<usize> = rows.iter().map(|r| r.threads).collect();
    threads.sort_unstable();
    threads.dedup();
    let mut v: Vec<Verdict> = threads.iter().map(|&t| linear_cost(rows, t)).collect();
    v.push(speedup(rows));
    v.push(throughput(rows));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    fn r(n: usize, t: usize, steps_per_s: f64, pairs_per_s: f64) -> BenchRow {
        BenchRow {
            case: "b".into(),
            dx: 0.01,
            particles: n,
            threads: t,
            neighbours_mean: 20.0,
            particle_steps_per_s: steps_per_s,
            particle_evaluations_per_s: 2.0 * steps_per_s,
            pair_interactions_per_s: pairs_per_s,
            pair_interactions_per_s_per_thread: pairs_per_s / t as f64,
            bytes_per_particle: 500.0,
            steps: 10,
            seconds: 1.0,
        }
    }
    #[test]
    fn verdicts() {
        let rows = vec![r(40_100, 1, 1.0e6, 1e8), r(641_000, 1, 0.75e6, 1e8), r(160_400, 1, 1.0e6, 50e6), r(160_400, 2, 1.85e6, 90e6)];
        let v = all(&rows);
        assert_eq!(v[0].pass, Some(true));
        assert_eq!(v[1].pass, None, "2 threads: no 40k row");
        assert_eq!(v[2].pass, Some(true));
        assert_eq!(v[3].pass, Some(true));
        let slow = vec![r(40_000, 1, 1.0e6, 1e8), r(640_000, 1, 0.6e6, 1e8)];
        assert_eq!(linear_cost(&slow, 1).pass, Some(false));
    }
}
