//! `verify`: run the verification studies in `verification/studies/` and write the
//! report (issue 3).
//!
//! ```text
//! verify [--profile quick|standard|paper] [--only STUDY,...] [--out DIR] [--jobs N]
//!        [--shard I/N] [--threads N] [--rerun] [--drop-frames] [--reuse-from DIR]
//!        [--runs [STUDY/]RUN,...] [--finished-only] [--quiet]
//! verify merge DIR... --out DIR
//! verify plan [--profile P] [--only STUDY,...] [--runs [STUDY/]RUN,...] [--out DIR] [--reuse-from DIR]
//! verify quotes [DOC...] [--out DIR]
//! ```
//!
//! Exit 0 when every bound holds, 1 when one fails (the report marks which) or a
//! file cannot be written, 2 on bad usage or a bad study file.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use twophase_sph::verify::app::{self, Options, Outcome};
use twophase_sph::verify::plan::parse_shard;
use twophase_sph::verify::Profile;
use twophase_sph::SphError;

#[derive(Parser)]
#[command(
    name = "verify",
    version,
    about = "Verification studies of twophase-sph against Zamanipour et al. (2017)",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    cmd: Option<Cmd>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build the report from the folders of `--shard I/N` runs.
    Merge(MergeArgs),
    /// Check the numbers the docs quote (`<!-- summary STUDY METRIC RUN -->`)
    /// against the report's summary.json: exit 1 when one is stale.
    Quotes(QuotesArgs),
    /// Each run of a profile with its estimated cost (particles, Δt, steps, CPU
    /// hours) and standing (done, importable, checkpointed, to run); printed and
    /// written to OUT/plan_PROFILE.md.
    Plan(PlanArgs),
}

#[derive(Args)]
struct PlanArgs {
    /// Profile to plan.
    #[arg(long, value_enum, default_value = "standard")]
    profile: Profile,
    /// Plan only these studies (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Plan only these runs (`RUN` or `STUDY/RUN`); the page is printed, not
    /// written, so that the profile's plan file keeps every run.
    #[arg(long, value_delimiter = ',', value_name = "[STUDY/]RUN")]
    runs: Vec<String>,
    /// Report folders whose finished runs of the same case would be taken over.
    #[arg(long)]
    reuse_from: Vec<PathBuf>,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct QuotesArgs {
    /// Documents to check.
    #[arg(default_values = ["docs/FINDINGS.md", "docs/SCHEMES.md"])]
    docs: Vec<PathBuf>,
    /// Report folder (summary.json; `paper/summary.json` for `paper/STUDY`).
    #[arg(long, default_value = "reports")]
    out: PathBuf,
}

#[derive(Args)]
struct Common {
    /// Report folder.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Folder of study files.
    #[arg(long, default_value = "verification/studies")]
    studies: PathBuf,
    /// Folder of reference data.
    #[arg(long, default_value = "reference_data")]
    reference: PathBuf,
    /// No progress bar or per-run lines.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
struct RunArgs {
    /// How thoroughly: quick (CI), standard (default), paper (the paper's resolutions).
    #[arg(long, value_enum, default_value = "standard")]
    profile: Profile,
    /// Run only these studies (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Run (or reuse) only these runs of the studies selected and report them alone
    /// (comma-separated, `RUN` or `STUDY/RUN`, as `verify plan` names them).
    #[arg(long, value_delimiter = ',', value_name = "[STUDY/]RUN")]
    runs: Vec<String>,
    /// Runs in parallel (each gets threads/jobs threads).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Run every N-th run only, starting at I (0 <= I < N), and write raw results.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Total worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run again even where a matching finished run exists (after a physics change).
    #[arg(long)]
    rerun: bool,
    /// Delete each run's frames once measured (result.json is kept and still lets the
    /// run be reused): a report small enough to commit.
    #[arg(long)]
    drop_frames: bool,
    /// Report folders (e.g. `reports` for `--out reports/paper`) whose finished
    /// runs of the identical case, overrides and coordinates are taken over
    /// instead of running again (repeatable).
    #[arg(long)]
    reuse_from: Vec<PathBuf>,
    /// Run nothing: build the report from the runs already finished (here or in
    /// `--reuse-from`), leaving out the studies with none; the report says how
    /// many it shows.
    #[arg(long)]
    finished_only: bool,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct MergeArgs {
    /// Folders written by `verify --shard I/N` (several shards may share one).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    #[command(flatten)]
    common: Common,
}

fn options(c: &Common, command: String) -> Options {
    Options {
        profile: Profile::Standard,
        only: vec![],
        runs: vec![],
        out: c.out.clone(),
        jobs: 1,
        threads: None,
        shard: None,
        progress: !c.quiet,
        rerun: false,
        drop_frames: false,
        reuse_from: vec![],
        finished_only: false,
        studies: c.studies.clone(),
        reference: c.reference.clone(),
        command,
    }
}

fn report(o: &Outcome, shard: Option<(usize, usize)>, out: &std::path::Path) -> bool {
    if let Some((i, n)) = shard {
        eprintln!(
            "verify: shard {i}/{n}: {} runs ({} ran, {} reused) in {}; build the report with `verify merge DIR... --out DIR`",
            o.ran + o.reused,
            o.ran,
            o.reused,
            out.display()
        );
        return true;
    }
    for r in o.failed() {
        eprintln!(
            "FAIL {} {} = {} {} (bound {}) [{}]",
            r.study,
            r.metric,
            r.value,
            r.unit,
            r.bound.as_deref().unwrap_or(""),
            r.params
        );
    }
    let failed = o.failed().len();
    eprintln!(
        "verify: {} checks, {failed} failed; {} runs ({} ran, {} reused); report in {}",
        o.rows.len(),
        o.ran + o.reused,
        o.ran,
        o.reused,
        o.report.as_ref().map_or_else(|| out.display().to_string(), |p| p.display().to_string())
    );
    failed == 0
}

fn main_inner(cli: Cli) -> Result<bool, SphError> {
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    match cli.cmd {
        Some(Cmd::Quotes(q)) => {
            let mut ok = true;
            for doc in &q.docs {
                let (n, stale) = twophase_sph::verify::quotes::check_document(doc, &q.out)?;
                for s in &stale {
                    eprintln!("{}:{}: {}", doc.display(), s.line, s.message);
                }
                eprintln!("verify quotes: {}: {n} quoted numbers, {} stale", doc.display(), stale.len());
                ok &= stale.is_empty();
            }
            Ok(ok)
        }
        Some(Cmd::Plan(pa)) => {
            let opts = Options {
                profile: pa.profile,
                only: pa.only,
                runs: pa.runs,
                reuse_from: pa.reuse_from,
                ..options(&pa.common, command)
            };
            print!("{}", app::plan(&opts)?);
            Ok(true)
        }
        Some(Cmd::Merge(m)) => {
            let opts = options(&m.common, command);
            let o = app::merge(&m.dirs, &opts)?;
            Ok(report(&o, None, &opts.out))
        }
        None => {
            let a = cli.run;
            let shard = a.shard.as_deref().map(parse_shard).transpose()?;
            let opts = Options {
                profile: a.profile,
                only: a.only,
                runs: a.runs,
                jobs: a.jobs,
                threads: a.threads,
                shard,
                rerun: a.rerun,
                drop_frames: a.drop_frames,
                reuse_from: a.reuse_from,
                finished_only: a.finished_only,
                ..options(&a.common, command)
            };
            let o = app::run(&opts)?;
            Ok(report(&o, shard, &opts.out))
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match main_inner(cli) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("verify: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
