//! `sph`: run one case file. `sph run CASE.toml --out DIR [--set k=v ...]
//! [--checkpoint-steps K] [--checkpoint-seconds S]`; continue a killed run with
//! `sph run [CASE.toml] --resume DIR [--set k=v ...]` (the same case and overrides;
//! without CASE the case is the checkpoint's).
//! Measure throughput: `sph bench [--particles N,...] [--threads T,...] [--case FILE]
//! [--pysph] [--report DIR] [--json] [--steps N]`; whole runs of the shipped cases:
//! `sph bench --cases [--threads T,...] [--rounds R] [--pysph-cmd CMD] [--report DIR]`
//! (`twophase_sph::bench`).

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use twophase_sph::bench::machine::Machine;
use twophase_sph::bench::report::Report;
use twophase_sph::bench::{measure, BenchRow, BenchSpec};
use twophase_sph::case::load_case;
use twophase_sph::run::{run_case, CheckpointPolicy, RunOptions};
use twophase_sph::SphError;

#[derive(Parser)]
#[command(name = "sph", version, about = "Two-phase weakly-compressible SPH (Zamanipour et al. 2017)")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one case and write frames and run.json into --out.
    Run {
        /// Case file (TOML); optional with --resume, whose checkpoint holds the case
        /// as used (its --set overrides included).
        case: Option<PathBuf>,
        /// Output folder (optional with --resume, which names it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue the run in this output folder from its newest valid checkpoint
        /// (same case and --set overrides as the run that wrote it).
        #[arg(long, value_name = "DIR")]
        resume: Option<PathBuf>,
        /// Write a checkpoint every K steps (overrides the case's checkpoint.steps).
        #[arg(long, value_name = "K")]
        checkpoint_steps: Option<u64>,
        /// Write a checkpoint every S seconds of wall time (overrides checkpoint.seconds).
        #[arg(long, value_name = "S")]
        checkpoint_seconds: Option<f64>,
        /// Override a case field: --set numerics.dx=0.01 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Write CSV frames only (no .vtu/.pvd).
        #[arg(long)]
        no_vtu: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Measure throughput on the standard two-phase benchmark case.
    Bench {
        /// Fluid particle counts (approximate; Δx = √(1 m²/N)), comma-separated.
        /// Default 10000,40000,160000,640000 on the standard case, the case's own Δx with --case.
        #[arg(long, value_delimiter = ',')]
        particles: Vec<usize>,
        /// Thread counts, comma-separated (default: 1 and all cores).
        #[arg(long, value_delimiter = ',')]
        threads: Vec<usize>,
        /// Benchmark case file.
        #[arg(long, default_value = DEFAULT_CASE)]
        case: PathBuf,
        /// Also measure the PySPH-comparable single-phase dam break (at its own Δx).
        #[arg(long)]
        pysph: bool,
        /// The PySPH-comparable case file.
        #[arg(long, default_value = PYSPH_CASE)]
        pysph_case: PathBuf,
        /// Write DIR/performance/ (Markdown, CSV, plots; implies --pysph).
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// Print JSON objects (one per line) instead of a table.
        #[arg(long)]
        json: bool,
        /// Time exactly this many steps per measurement (for profiling; default:
        /// per thread count 5 windows of at least 5 steps and 2 s, interleaved
        /// across the thread counts, the fastest reported).
        #[arg(long)]
        steps: Option<usize>,
        /// Time whole runs of the shipped cases instead (`sph run` as a child
        /// process, rounds interleaved; with --report: DIR/performance/cases.*).
        #[arg(long)]
        cases: bool,
        /// Rounds of --cases (the fastest is reported).
        #[arg(long, default_value_t = twophase_sph::bench::cases::DEFAULT_ROUNDS)]
        rounds: usize,
        /// With --cases: PySPH's command to time beside the dam break, e.g.
        /// "pysph run dam_break_2d --tf 0.7" (run with OMP_NUM_THREADS = threads
        /// and, above 1 thread, --openmp).
        #[arg(long, value_name = "CMD")]
        pysph_cmd: Option<String>,
    },
}

/// The standard two-phase benchmark case.
const DEFAULT_CASE: &str = "verification/cases/bench_bubble.toml";
/// The single-phase dam break set up as PySPH's `dam_break_2d` example.
const PYSPH_CASE: &str = "verification/cases/dam_break_pysph.toml";
/// Particle counts measured by default on the standard case.
const DEFAULT_PARTICLES: [usize; 4] = [10_000, 40_000, 160_000, 640_000];

/// What `sph bench` was asked for.
struct BenchArgs {
    particles: Vec<Option<usize>>,
    threads: Vec<usize>,
    case: PathBuf,
    pysph_case: Option<PathBuf>,
    report: Option<PathBuf>,
    json: bool,
    steps: Option<usize>,
}

fn print_row(r: &BenchRow, json: bool) {
    if json {
        println!("{}", serde_json::to_string(r).unwrap_or_default());
    } else {
        println!(
            "{:>16} {:>9} {:>8} {:>11.1} {:>17.4e} {:>21.4e} {:>21.4e} {:>15.0}",
            r.case, r.particles, r.threads, r.neighbours_mean, r.particle_steps_per_s, r.pair_interactions_per_s, r.pair_interactions_per_s_per_thread, r.bytes_per_particle
        );
    }
}

fn bench(a: &BenchArgs) -> Result<(), SphError> {
    let machine = Machine::now();
    if !a.json {
        println!("# {} cores, {}, load average {:.2} {:.2} {:.2}", machine.cores, machine.cpu_model, machine.load_before[0], machine.load_before[1], machine.load_before[2]);
        println!(
            "{:>16} {:>9} {:>8} {:>11} {:>17} {:>21} {:>21} {:>15}",
            "case", "particles", "threads", "neighbours", "particle-steps/s", "pair interactions/s", "pairs/s per thread", "bytes/particle"
        );
    }
    let mut rows = Vec::new();
    for &n in &a.particles {
        // `measure` refuses a particle count that would not fit in memory
        for r in measure(&BenchSpec { case: &a.case, particles: n, threads: &a.threads, steps: a.steps })? {
            print_row(&r, a.json);
            rows.push(r);
        }
    }
    let mut pysph = Vec::new();
    if let Some(case) = &a.pysph_case {
        for r in measure(&BenchSpec { case, particles: None, threads: &a.threads, steps: a.steps })? {
            print_row(&r, a.json);
            pysph.push(r);
        }
    }
    if let Some(dir) = &a.report {
        twophase_sph::bench::report::write(dir, &Report { machine: &machine, rows: &rows, pysph: &pysph })?;
        eprintln!("wrote {}", dir.join("performance").display());
    }
    Ok(())
}

/// `sph bench --cases`: whole runs of the shipped cases (and PySPH's command).
fn bench_cases(a: &BenchArgs, rounds: usize, pysph_cmd: Option<String>) -> Result<(), SphError> {
    use twophase_sph::bench::cases::{time_cases, CasesSpec, Peer, DEFAULT_CASES};
    use twophase_sph::bench::cases_report::{write, CasesReport};
    let machine = Machine::now();
    // other processes' share of the cores, before anything of ours runs
    let busy_before = twophase_sph::bench::machine::busy_share(std::time::Duration::from_secs(1));
    let peer_case = "dam_break_pysph";
    let peer = pysph_cmd.map(|c| Peer { name: "PySPH 1.0b2".into(), case: peer_case.into(), command: c.split_whitespace().map(String::from).collect(), parallel_flag: "--openmp".into() });
    let exe = std::env::current_exe().map_err(|e| SphError::Usage(format!("cannot find the sph binary: {e}")))?;
    let scratch = std::env::temp_dir().join(format!("sph_bench_cases_{}", std::process::id()));
    let has_peer = peer.is_some();
    let spec = CasesSpec { cases: DEFAULT_CASES.to_vec(), threads: a.threads.clone(), rounds, exe, peer, scratch: scratch.clone() };
    println!(
        "# {} cores, {}, load average {:.2} {:.2} {:.2}, other processes' share of the cores {}",
        machine.cores,
        machine.cpu_model,
        machine.load_before[0],
        machine.load_before[1],
        machine.load_before[2],
        busy_before.map_or("unknown".into(), |b| format!("{:.0} %", 100.0 * b))
    );
    println!("{:>20} {:>12} {:>7} {:>5} {:>9} {:>8} {:>8} {:>8} {:>10}", "case", "code", "threads", "round", "wall [s]", "user [s]", "sys [s]", "steps", "vol. csw");
    let runs = time_cases(&spec, |r| {
        println!(
            "{:>20} {:>12} {:>7} {:>5} {:>9.2} {:>8.2} {:>8.2} {:>8} {:>10}",
            r.case,
            r.code,
            r.threads,
            r.round,
            r.usage.wall_s,
            r.usage.user_s,
            r.usage.sys_s,
            r.steps.map_or("–".into(), |s| s.to_string()),
            r.usage.voluntary
        )
    });
    let _ = std::fs::remove_dir_all(&scratch);
    let runs = runs?;
    if let Some(dir) = &a.report {
        let load_after = twophase_sph::bench::machine::load_average();
        write(dir, &CasesReport { machine: &machine, load_after, busy_before, rounds, runs: &runs, peer_case: has_peer.then_some(peer_case) })?;
        eprintln!("wrote {}", dir.join("performance/cases.md").display());
    }
    Ok(())
}

/// The bench subcommand's options as parsed.
struct BenchCli {
    particles: Vec<usize>,
    threads: Vec<usize>,
    case: PathBuf,
    pysph: Option<PathBuf>,
    report: Option<PathBuf>,
    json: bool,
    steps: Option<usize>,
}

fn bench_args(c: BenchCli) -> BenchArgs {
    let BenchCli { particles, threads, case, pysph, report, json, steps } = c;
    let threads = if threads.is_empty() {
        let all = twophase_sph::bench::machine::cores();
        if all > 1 { vec![1, all] } else { vec![1] }
    } else {
        threads
    };
    let particles = if !particles.is_empty() {
        particles.into_iter().map(Some).collect()
    } else if case == std::path::Path::new(DEFAULT_CASE) {
        DEFAULT_PARTICLES.iter().map(|&n| Some(n)).collect()
    } else {
        vec![None]
    };
    let pysph_case = pysph.or_else(|| report.as_ref().map(|_| PathBuf::from(PYSPH_CASE)));
    BenchArgs { particles, threads, case, pysph_case, report, json, steps }
}

/// The global thread pool: `--threads N` threads (rayon's default without it), the
/// calling thread one of them, so that a parallel loop started by the time loop
/// runs on it rather than being handed to a worker and back (with 1 thread: no
/// hand-off at all; the walls issue measured 31 context switches per step).
fn set_threads(n: Option<usize>) -> Result<(), SphError> {
    if n == Some(0) {
        return Err(SphError::Usage("--threads must be at least 1".into()));
    }
    let mut pool = rayon::ThreadPoolBuilder::new().use_current_thread();
    if let Some(n) = n {
        pool = pool.num_threads(n);
    }
    pool.build_global().map_err(|e| SphError::Usage(format!("--threads {}: {e}", n.map_or("default".into(), |n| n.to_string()))))
}

/// The output folder and whether to resume, from --out and --resume.
fn out_folder(out: Option<PathBuf>, resume: Option<PathBuf>) -> Result<(PathBuf, bool), SphError> {
    match (out, resume) {
        (Some(o), None) => Ok((o, false)),
        (None, Some(r)) => Ok((r, true)),
        (Some(o), Some(r)) if o == r => Ok((r, true)),
        (Some(o), Some(r)) => Err(SphError::Usage(format!("--out {} and --resume {} name different folders (give one)", o.display(), r.display()))),
        (None, None) => Err(SphError::Usage("sph run needs --out DIR (or --resume DIR)".into())),
    }
}

/// The case's checkpoint settings with the command line's on top.
fn checkpoint_policy(case: &twophase_sph::case::Case, steps: Option<u64>, seconds: Option<f64>) -> Result<CheckpointPolicy, SphError> {
    let mut p = CheckpointPolicy::from_case(case);
    if let Some(k) = steps {
        if k == 0 {
            return Err(SphError::Usage("--checkpoint-steps must be at least 1".into()));
        }
        p.every_steps = Some(k);
    }
    if let Some(s) = seconds {
        if !(s.is_finite() && s > 0.0) {
            return Err(SphError::Usage(format!("--checkpoint-seconds {s}: expected a positive number of seconds")));
        }
        p.every_seconds = Some(s);
    }
    Ok(p)
}

/// Arguments of `sph run` (beyond the thread count).
struct RunArgs {
    case: Option<PathBuf>,
    out: Option<PathBuf>,
    resume: Option<PathBuf>,
    sets: Vec<String>,
    checkpoint_steps: Option<u64>,
    checkpoint_seconds: Option<f64>,
    no_vtu: bool,
    quiet: bool,
}

fn run(a: RunArgs) -> Result<(), SphError> {
    let (out, resume) = out_folder(a.out, a.resume)?;
    let (c, file) = match (&a.case, resume) {
        (Some(path), _) => (load_case(path, &a.sets)?, path.display().to_string()),
        (None, true) => twophase_sph::resume::case_from_checkpoint(&out, &a.sets)?,
        (None, false) => return Err(SphError::Usage("sph run needs a case file (or --resume DIR to continue a run from its checkpoint)".into())),
    };
    let opts = RunOptions {
        out: out.clone(),
        progress: !a.quiet,
        vtu: !a.no_vtu,
        checkpoint: checkpoint_policy(&c, a.checkpoint_steps, a.checkpoint_seconds)?,
        resume,
    };
    let o = run_case(&c, &file, &opts)?;
    let s = &o.summary;
    eprintln!(
        "{}: {} steps to t = {:.4} s, dt {:.3e}..{:.3e} s, {:.3e} particle-steps/s on {} threads; wrote {}",
        s.case,
        s.steps,
        s.t_end,
        s.dt_min,
        s.dt_max,
        s.particle_steps_per_s,
        s.threads,
        out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let res = match cli.cmd {
        Cmd::Run { case, out, resume, checkpoint_steps, checkpoint_seconds, sets, threads, no_vtu, quiet } => {
            set_threads(threads).and_then(|_| run(RunArgs { case, out, resume, sets, checkpoint_steps, checkpoint_seconds, no_vtu, quiet }))
        }
        Cmd::Bench { particles, threads, case, pysph, pysph_case, report, json, steps, cases, rounds, pysph_cmd } => {
            if cases && (!particles.is_empty() || steps.is_some() || json || pysph) {
                Err(SphError::Usage("--cases times whole runs of the shipped cases: --particles, --steps, --json and --pysph do not apply (give --threads, --rounds, --pysph-cmd, --report)".into()))
            } else if !cases && pysph_cmd.is_some() {
                Err(SphError::Usage("--pysph-cmd needs --cases".into()))
            } else {
                let pysph = pysph.then_some(pysph_case);
                let a = bench_args(BenchCli { particles, threads, case, pysph, report, json, steps });
                if cases {
                    bench_cases(&a, rounds, pysph_cmd)
                } else {
                    bench(&a)
                }
            }
        }
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sph: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
