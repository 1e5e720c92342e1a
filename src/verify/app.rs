//! The `verify` job: load and select the studies, plan their runs, load the
//! reference data (all before anything runs, so a bad file fails fast), run the
//! runs (or this shard's share), then build the report: each study's folder,
//! `summary.json` and `index.html`. `merge` builds the same report from shards.

use super::evaluate::{add_curve_metrics, load_references, RefData};
use super::index::{index_html, study_html, Provenance};
use super::plan::{in_shard, plan_study, RunPlan};
use super::result::RunResult;
use super::runner::{execute, find_import, finished_run_here, ExecOptions, Fate};
use super::shard::{find_result, read_manifests, Manifest};
use super::study::Study;
use super::study_load::load_studies;
use super::study_report::{write_study, StudyOutput};
use super::summary::SummaryRow;
use super::Profile;
use crate::error::{Result, SphError};
use crate::output::write_atomic;
use crate::report::meta::{git_commit, report_date};
use std::path::{Path, PathBuf};

/// Everything `verify` was asked.
#[derive(Debug, Clone)]
pub struct Options {
    pub profile: Profile,
    /// Study names to run (empty: all).
    pub only: Vec<String>,
    /// Run names (`RUN` or `STUDY/RUN`) to run or report, of the studies selected
    /// (empty: all their runs).
    pub runs: Vec<String>,
    pub out: PathBuf,
    pub jobs: usize,
    /// Total threads (None: all cores).
    pub threads: Option<usize>,
    pub shard: Option<(usize, usize)>,
    pub progress: bool,
    pub rerun: bool,
    /// Delete frames once measured (a committable report).
    pub drop_frames: bool,
    /// Folder of study files.
    pub studies: PathBuf,
    /// Folder of reference data.
    pub reference: PathBuf,
    /// The command line, for the report.
    pub command: String,
    /// Report folders whose finished runs of the same case are taken over.
    pub reuse_from: Vec<PathBuf>,
    /// Run nothing: report the runs already finished (here or in `reuse_from`).
    pub finished_only: bool,
}

/// What a verify call did.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// All summary rows (empty for a shard).
    pub rows: Vec<SummaryRow>,
    pub ran: usize,
    pub reused: usize,
    /// `index.html`, when a report was written.
    pub report: Option<PathBuf>,
}

impl Outcome {
    pub fn failed(&self) -> Vec<&SummaryRow> {
        self.rows.iter().filter(|r| !r.pass).collect()
    }
}

/// The studies `only` names (all when empty), in file order.
pub fn select(all: Vec<Study>, only: &[String]) -> Result<Vec<Study>> {
    for o in only {
        if !all.iter().any(|s| s.name() == o) {
            let known: Vec<&str> = all.iter().map(|s| s.name()).collect();
            return Err(SphError::Usage(format!("--only: unknown study `{o}` (known: {})", known.join(", "))));
        }
    }
    Ok(all.into_iter().filter(|s| only.is_empty() || only.iter().any(|o| o == s.name())).collect())
}

fn plan_all(studies: &[Study], profile: Profile, out: &Path) -> Result<Vec<RunPlan>> {
    let mut plans = Vec::new();
    for (k, s) in studies.iter().enumerate() {
        plans.extend(plan_study(s, k, profile, out)?);
    }
    Ok(plans)
}

fn threads(opts: &Options) -> Result<usize> {
    match opts.threads {
        Some(0) => Err(SphError::Usage("--threads must be at least 1".into())),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

fn prepare(opts: &Options) -> Result<(Vec<Study>, RefData, Vec<RunPlan>)> {
    if opts.jobs == 0 {
        return Err(SphError::Usage("--jobs must be at least 1".into()));
    }
    let studies = select(load_studies(&opts.studies)?, &opts.only)?;
    let refs = load_references(&studies.iter().collect::<Vec<_>>(), &opts.reference)?;
    let plans = plan_all(&studies, opts.profile, &opts.out)?;
    Ok((studies, refs, plans))
}

/// Run the studies (or this shard's runs) and, unless sharded, write the report.
pub fn run(opts: &Options) -> Result<Outcome> {
    if opts.shard.is_some() && !opts.runs.is_empty() {
        return Err(SphError::Usage("--runs and --shard do not combine: `verify merge` rebuilds every run of the shards' studies".into()));
    }
    let (studies, refs, plans) = prepare(opts)?;
    let (studies, plans, asked) = if opts.runs.is_empty() { (studies, plans, None) } else { runs_subset(studies, plans, opts)? };
    let (studies, plans, finished) = if opts.finished_only { finished_subset(studies, plans, opts)? } else { (studies, plans, None) };
    let partial = match (asked, finished) {
        (Some(a), Some(f)) => Some(format!("{a} {f}")),
        (a, f) => a.or(f),
    };
    let threads = threads(opts)?;
    let mine: Vec<&RunPlan> = plans.iter().enumerate().filter(|(k, _)| in_shard(*k, opts.shard)).map(|(_, p)| p).collect();
    for p in &mine {
        std::fs::create_dir_all(&p.dir).map_err(|e| SphError::io(&p.dir, e))?;
    }
    let exec = ExecOptions {
        jobs: opts.jobs,
        threads,
        progress: opts.progress,
        rerun: opts.rerun,
        drop_frames: opts.drop_frames,
        reuse_from: &opts.reuse_from,
    };
    let done = execute(&mine, &studies, opts.profile, exec)?;
    let ran = done.iter().filter(|(_, f)| *f == Fate::Ran).count();
    let reused = done.len() - ran;
    if let Some((i, n)) = opts.shard {
        let m = Manifest {
            profile: opts.profile,
            studies: studies.iter().map(|s| s.name().to_string()).collect(),
            shard: i,
            of: n,
            runs: mine.iter().map(|p| format!("{}/{}", studies[p.study].name(), p.name)).collect(),
        };
        std::fs::create_dir_all(&opts.out).map_err(|e| SphError::io(&opts.out, e))?;
        m.write(&opts.out)?;
        return Ok(Outcome {
            rows: vec![],
            ran,
            reused,
            report: None,
        });
    }
    let results: Vec<RunResult> = done.into_iter().map(|(r, _)| r).collect();
    let mut out = report(&studies, &refs, &plans, results, opts, partial)?;
    out.ran = ran;
    out.reused = reused;
    Ok(out)
}

/// The profile's plan (`verify plan`): each run's estimated cost and standing,
/// written to `OUT/plan_PROFILE.md` (with `--runs`, those runs only, not
/// written); returns the page.
pub fn plan(opts: &Options) -> Result<String> {
    let (studies, _refs, plans) = prepare(opts)?;
    // rates from every study selected, so that `--runs` estimates as the whole plan does
    let dirs: Vec<&Path> = std::iter::once(opts.out.as_path()).chain(opts.reuse_from.iter().map(|d| d.as_path())).collect();
    let rates: std::collections::HashMap<String, Option<f64>> =
        studies.iter().map(|s| (s.name().to_string(), super::cost::study_rate(s.name(), &dirs))).collect();
    let known: Vec<f64> = rates.values().flatten().copied().collect();
    let global = (!known.is_empty()).then(|| known.iter().sum::<f64>() / known.len() as f64);
    let (studies, plans) = if opts.runs.is_empty() {
        (studies, plans)
    } else {
        let (s, p, _) = runs_subset(studies, plans, opts)?;
        (s, p)
    };
    let mut costs = Vec::with_capacity(plans.len());
    for p in &plans {
        costs.push(super::cost::run_cost(p, &studies[p.study], opts.profile, &opts.reuse_from)?);
    }
    let page = super::cost::render(opts.profile, &costs, &|s: &str| rates.get(s).copied().flatten(), global);
    if opts.runs.is_empty() {
        std::fs::create_dir_all(&opts.out).map_err(|e| SphError::io(&opts.out, e))?;
        write_atomic(&opts.out.join(format!("plan_{}.md", opts.profile.name())), page.as_bytes())?;
    }
    Ok(page)
}

/// The studies with at least one run that `keep` accepts and those runs only,
/// re-planned so that the indices match.
fn subset(studies: Vec<Study>, plans: &[RunPlan], opts: &Options, keep: impl Fn(&RunPlan, &Study) -> bool) -> Result<(Vec<Study>, Vec<RunPlan>)> {
    let kept_runs: Vec<(String, String)> = plans.iter().filter(|p| keep(p, &studies[p.study])).map(|p| (studies[p.study].name().to_string(), p.name.clone())).collect();
    let kept: Vec<Study> = studies.into_iter().filter(|s| kept_runs.iter().any(|(n, _)| n == s.name())).collect();
    let plans: Vec<RunPlan> = plan_all(&kept, opts.profile, &opts.out)?
        .into_iter()
        .filter(|p| kept_runs.iter().any(|(n, r)| n == kept[p.study].name() && *r == p.name))
        .collect();
    Ok((kept, plans))
}

/// Whether `--runs` entry `want` (`RUN` or `STUDY/RUN`) names run `run` of study `study`.
fn names_run(want: &str, study: &str, run: &str) -> bool {
    match want.split_once('/') {
        Some((s, r)) => s == study && r == run,
        None => want == run,
    }
}

/// The runs `--runs` names (each must name at least one run of the studies
/// selected, in this profile), with the sentence the report states.
fn runs_subset(studies: Vec<Study>, plans: Vec<RunPlan>, opts: &Options) -> Result<(Vec<Study>, Vec<RunPlan>, Option<String>)> {
    for want in &opts.runs {
        if !plans.iter().any(|p| names_run(want, studies[p.study].name(), &p.name)) {
            let known: Vec<String> = plans.iter().take(KNOWN_RUNS_LISTED).map(|p| format!("{}/{}", studies[p.study].name(), p.name)).collect();
            let more = if plans.len() > KNOWN_RUNS_LISTED { format!(", … ({} in all; `verify plan` lists them)", plans.len()) } else { String::new() };
            return Err(SphError::Usage(format!(
                "--runs: no run `{want}` in the `{}` profile of the studies asked for (known: {}{more})",
                opts.profile.name(),
                known.join(", ")
            )));
        }
    }
    let total = plans.len();
    let (kept, plans) = subset(studies, &plans, opts, |p, st| opts.runs.iter().any(|w| names_run(w, st.name(), &p.name)))?;
    let note = format!("Only the runs asked for (`--runs`): {} of the {total} runs of the `{}` profile in the studies asked for.", plans.len(), opts.profile.name());
    Ok((kept, plans, Some(note)))
}

/// How many run names a `--runs` error lists.
const KNOWN_RUNS_LISTED: usize = 12;

/// The studies with at least one finished run (here, or importable from
/// `reuse_from`) and those runs only, re-planned so that the indices match, with
/// the sentence the report states about what it leaves out.
fn finished_subset(studies: Vec<Study>, plans: Vec<RunPlan>, opts: &Options) -> Result<(Vec<Study>, Vec<RunPlan>, Option<String>)> {
    let finished = |p: &RunPlan, st: &Study| finished_run_here(p, opts.profile).is_some() || find_import(p, st, opts.profile, &opts.reuse_from).is_some();
    let total = plans.len();
    let (kept, plans) = subset(studies, &plans, opts, finished)?;
    if plans.is_empty() {
        return Err(SphError::Usage(format!("--finished-only: no run of the `{}` profile in the studies asked for is finished", opts.profile.name())));
    }
    let note = if opts.runs.is_empty() {
        format!(
            "Only the finished runs: {} of the {total} runs of the `{}` profile in the studies asked for; `verify plan --profile {}` lists the others and what they cost.",
            plans.len(),
            opts.profile.name(),
            opts.profile.name()
        )
    } else {
        format!("Of those, only the finished ones: {} of {total}.", plans.len())
    };
    Ok((kept, plans, Some(note)))
}

/// Build the report from shard folders.
pub fn merge(dirs: &[PathBuf], opts: &Options) -> Result<Outcome> {
    if dirs.is_empty() {
        return Err(SphError::Usage("merge needs at least one shard folder".into()));
    }
    let (profile, names) = read_manifests(dirs)?;
    let opts = Options {
        profile,
        only: names,
        ..opts.clone()
    };
    let (studies, refs, plans) = prepare(&opts)?;
    let mut results = Vec::with_capacity(plans.len());
    for p in &plans {
        let r = find_result(p, studies[p.study].name(), profile, dirs)?;
        std::fs::create_dir_all(&p.dir).map_err(|e| SphError::io(&p.dir, e))?;
        r.write(&p.dir)?;
        results.push(r);
    }
    let mut out = report(&studies, &refs, &plans, results, &opts, None)?;
    out.reused = plans.len();
    Ok(out)
}

/// Each study's folder, `summary.json` and `index.html`.
fn report(studies: &[Study], refs: &RefData, plans: &[RunPlan], results: Vec<RunResult>, opts: &Options, partial: Option<String>) -> Result<Outcome> {
    let mut per_study: Vec<Vec<RunResult>> = studies.iter().map(|_| Vec::new()).collect();
    for (p, r) in plans.iter().zip(results) {
        per_study[p.study].push(r);
    }
    let mut outputs: Vec<StudyOutput> = Vec::new();
    for (s, mut runs) in studies.iter().zip(per_study) {
        add_curve_metrics(s, refs, &mut runs);
        outputs.push(write_study(s, opts.profile, refs, &runs, &opts.out)?);
    }
    let rows: Vec<SummaryRow> = outputs.iter().flat_map(|o| o.rows.iter().cloned()).collect();
    let json_path = opts.out.join("summary.json");
    let json = serde_json::to_string_pretty(&rows).map_err(|e| SphError::io(&json_path, std::io::Error::other(e)))?;
    write_atomic(&json_path, format!("{json}\n").as_bytes())?;
    let prov = Provenance {
        commit: git_commit(),
        date: report_date(),
        profile: opts.profile,
        command: opts.command.clone(),
        performance: opts.out.join("performance/performance.md").is_file(),
        performance_cases: opts.out.join("performance/cases.md").is_file(),
        partial,
    };
    for st in &outputs {
        write_atomic(&opts.out.join(&st.name).join("index.html"), study_html(&prov, st).as_bytes())?;
    }
    let index = opts.out.join("index.html");
    write_atomic(&index, index_html(&prov, &outputs).as_bytes())?;
    Ok(Outcome {
        rows,
        ran: 0,
        reused: 0,
        report: Some(index),
    })
}
