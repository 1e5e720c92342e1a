//! The sweep runner and report on a tiny still-water study (Δx = 0.1 and 0.125 m,
//! two variants, 0.1 s: 4 runs of ~0.2 s): identical tables with `--jobs 1`,
//! `--jobs 2` and from two shards merged; finished runs are reused; exit codes
//! 0 (bounds hold), 1 (a bound fails) and 2 (bad usage, bad study file).

mod common;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use twophase_sph::verify::app::{merge, plan, run, Options};
use twophase_sph::verify::Profile;

fn tiny(bound: &str) -> String {
    tiny_for(&common::repo_path("verification/cases/still_water.toml"), bound)
}

fn tiny_for(case: &Path, bound: &str) -> String {
    format!(
        r#"
[study]
name = "tiny"
title = "Tiny still water"
case = "{}"
analysis = "hydrostatic"
set = ["time.end=0.1", "time.output_interval=0.05"]
metrics = ["finished", "mean_error_26", "max_speed_end", "mass_change_water"]
[profile.quick]
sweep = [{{ key = "numerics.dx", values = [0.1, 0.125] }}, {{ name = "cfl", variants = [{{ name = "default" }}, {{ name = "low", set = ["numerics.cfl=0.1"] }}] }}]
[profile.standard]
sweep = [{{ key = "numerics.dx", values = [0.1] }}]
[profile.paper]
sweep = [{{ key = "numerics.dx", values = [0.1] }}]
[[reference]]
metric = "mean_error_26"
file = "zamanipour_2017_table1.csv"
x = "dx"
y = "mean_error_percent"
parameter = "numerics.dx"
at_time = 2.0
label = "Table 1"
[[curve]]
name = "rel_vs_t2"
metric = "relative_error"
file = "zamanipour_2017_table2.csv"
x = "t_s"
y = "grenier_et_al_percent"
label = "Table 2"
[[bound]]
metric = "mass_change_water"
op = "=="
value = 0.0
{bound}
[convergence]
metric = "mean_error_26"
axis = "numerics.dx"
[[plot]]
kind = "profile"
[[plot]]
kind = "metric_vs_time"
metric = "mean_error_26"
[[plot]]
kind = "metric_vs_axis"
metric = "mean_error_26"
axis = "numerics.dx"
log = true
"#,
        case.display()
    )
}

const FAILING: &str = "[[bound]]\nmetric = \"mean_error_26\"\nop = \"<\"\nvalue = 0.0\n";

fn study_dir(name: &str, bound: &str) -> PathBuf {
    let d = common::temp_dir(name);
    std::fs::create_dir_all(d.join("studies")).unwrap();
    std::fs::write(d.join("studies/tiny.toml"), tiny(bound)).unwrap();
    d
}

fn options(root: &Path, out: &str) -> Options {
    Options {
        profile: Profile::Quick,
        only: vec![],
        runs: vec![],
        out: root.join(out),
        jobs: 1,
        threads: Some(1),
        shard: None,
        progress: false,
        rerun: false,
        drop_frames: false,
        reuse_from: vec![],
        finished_only: false,
        studies: root.join("studies"),
        reference: common::repo_path("reference_data"),
        command: "test".into(),
    }
}

/// Every report file that must not depend on how the runs were scheduled.
fn deterministic_files(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = vec![("summary.json".to_string(), std::fs::read(out.join("summary.json")).unwrap())];
    let mut names: Vec<String> = std::fs::read_dir(out.join("tiny"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        // timings.csv holds wall times; the study's index.html, like the front page, its date and command
        .filter(|n| n.contains('.') && n != "timings.csv" && n != "index.html")
        .collect();
    names.sort();
    for n in names {
        v.push((n.clone(), std::fs::read(out.join("tiny").join(&n)).unwrap()));
    }
    v
}

/// Compare two reports file by file, naming the first file that differs.
fn assert_same(a: &[(String, Vec<u8>)], b: &[(String, Vec<u8>)], what: &str) {
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(a), names(b), "{what}: same files");
    for (x, y) in a.iter().zip(b) {
        assert!(
            x.1 == y.1,
            "{what}: {} differs:\n{}\n---\n{}",
            x.0,
            String::from_utf8_lossy(&x.1),
            String::from_utf8_lossy(&y.1)
        );
    }
}

#[test]
fn jobs_shards_and_merge_give_identical_reports_and_runs_are_reused() {
    let root = study_dir("verify_harness_det", "");
    let one = run(&options(&root, "one")).unwrap();
    assert_eq!((one.ran, one.reused), (4, 0));
    assert!(one.failed().is_empty(), "{:?}", one.failed());
    let files = deterministic_files(&root.join("one"));
    let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    for n in [
        "results.csv",
        "results.md",
        "paper_vs_code.csv",
        "paper_vs_code.md",
        "convergence.csv",
        "series.csv",
        "profile_dx_0.1__cfl_low.csv",
        "profile_dx_0.1__cfl_low.svg",
        "mean_error_26_vs_time.svg",
        "mean_error_26_vs_dx.svg",
    ] {
        assert!(names.contains(&n), "{n} written (have {names:?})");
    }
    let csv = String::from_utf8(files.iter().find(|f| f.0 == "results.csv").unwrap().1.clone()).unwrap();
    assert!(csv.starts_with("run,status,sweep cfl,scheme,dx [m],h/dx [-],c0_water [m/s]"), "{csv}");
    assert_eq!(csv.lines().count(), 5);

    let mut two = options(&root, "two");
    two.jobs = 2;
    two.threads = Some(2);
    assert_eq!(run(&two).unwrap().ran, 4);
    assert_same(&files, &deterministic_files(&root.join("two")), "--jobs 2 changes nothing");

    for i in 0..2 {
        let mut s = options(&root, if i == 0 { "shard_a" } else { "shard_b" });
        s.shard = Some((i, 2));
        let o = run(&s).unwrap();
        assert_eq!(o.ran, 2);
        assert!(o.rows.is_empty() && o.report.is_none(), "a shard writes no report");
    }
    let mut empty = options(&root, "shard_empty");
    empty.shard = Some((7, 8));
    assert_eq!(run(&empty).unwrap().ran, 0, "a shard past the last run has nothing to do");
    assert!(root.join("shard_empty/shard_7_of_8.json").is_file());
    let merged = merge(&[root.join("shard_a"), root.join("shard_b")], &options(&root, "merged")).unwrap();
    assert_eq!(merged.rows.len(), one.rows.len());
    assert_same(&files, &deterministic_files(&root.join("merged")), "shards merged give the same report");
    assert!(merge(&[root.join("shard_a")], &options(&root, "partial"))
        .unwrap_err()
        .to_string()
        .contains("shard(s) 1/2 missing"));

    let again = run(&options(&root, "one")).unwrap();
    assert_eq!((again.ran, again.reused), (0, 4), "finished runs are not run again");
    assert_same(&files, &deterministic_files(&root.join("one")), "a resumed sweep");
    let mut forced = options(&root, "one");
    forced.rerun = true;
    assert_eq!(run(&forced).unwrap().ran, 4);

    let mut slim = options(&root, "slim");
    slim.drop_frames = true;
    assert_eq!(run(&slim).unwrap().ran, 4);
    assert!(
        !root.join("slim/tiny/runs/quick/dx_0.1__cfl_low/frames").exists(),
        "--drop-frames leaves no frames"
    );
    let again = run(&slim).unwrap();
    assert_eq!((again.ran, again.reused), (0, 4), "result.json alone lets a run be reused");
    assert_same(&files, &deterministic_files(&root.join("slim")), "a report from result.json alone");
}

#[test]
fn a_profile_takes_over_another_reports_identical_runs_and_plans_its_cost() {
    // the standard and paper profiles of `tiny` sweep the same Δx = 0.1 m run
    let root = study_dir("verify_harness_reuse", "");
    let mut standard = options(&root, "std");
    standard.profile = Profile::Standard;
    standard.drop_frames = true;
    assert_eq!(run(&standard).unwrap().ran, 1);
    let mut paper = options(&root, "paper");
    paper.profile = Profile::Paper;
    paper.reuse_from = vec![root.join("std")];
    let page = plan(&paper).unwrap();
    assert!(page.contains("| tiny | dx_0.1 |") && page.contains("import `"), "{page}");
    assert!(page.contains("1 importable, 0 with a checkpoint, 0 to run"), "{page}");
    assert!(root.join("paper/plan_paper.md").is_file());
    // a stale run.json of another case in the run's own folder does not stop it
    let own = root.join("paper/tiny/runs/paper/dx_0.1");
    std::fs::create_dir_all(&own).unwrap();
    std::fs::write(own.join("run.json"), "{}").unwrap();
    let o = run(&paper).unwrap();
    assert_eq!((o.ran, o.reused), (0, 1), "the identical run is taken over, not run");
    let results = |d: &str| std::fs::read_to_string(root.join(d).join("tiny/results.csv")).unwrap();
    assert_eq!(results("paper"), results("std"), "the same results table");
    assert!(plan(&paper).unwrap().contains("1 done, 0 importable"));
    // without the other report the run is planned to run, with its cost
    let alone = plan(&options(&root, "alone")).unwrap();
    assert!(alone.contains("0 done, 0 importable, 0 with a checkpoint, 4 to run"), "{alone}");
    assert!(alone.contains("| tiny | dx_0.125__cfl_low | 64 | 0.1 |"), "{alone}");
    // `--runs`: those runs only, with the same estimate, printed and not written
    let mut one = options(&root, "one");
    one.runs = vec!["tiny/dx_0.125__cfl_low".into()];
    let page = plan(&one).unwrap();
    assert!(page.contains("**1 runs**: 0 done, 0 importable, 0 with a checkpoint, 1 to run"), "{page}");
    let row = |p: &str| p.lines().find(|l| l.starts_with("| tiny | dx_0.125__cfl_low |")).map(str::to_string);
    assert_eq!(row(&page), row(&alone), "the run's row as in the whole plan");
    assert!(!root.join("one/plan_quick.md").exists(), "a plan of some runs is not written");
    one.runs = vec!["tiny/nothing".into()];
    assert!(plan(&one).unwrap_err().to_string().contains("--runs: no run `tiny/nothing`"));

    // a report of the finished runs only: one run of four removed, nothing run
    let full = options(&root, "quick");
    assert_eq!(run(&full).unwrap().ran, 4);
    std::fs::remove_dir_all(root.join("quick/tiny/runs/quick/dx_0.125__cfl_low")).unwrap();
    let mut partial = options(&root, "quick");
    partial.finished_only = true;
    let o = run(&partial).unwrap();
    assert_eq!((o.ran, o.reused), (0, 3));
    let index = std::fs::read_to_string(root.join("quick/index.html")).unwrap();
    assert!(index.contains("Only the finished runs: 3 of the 4 runs of the `quick` profile"), "{index}");
    assert!(!std::fs::read_to_string(root.join("quick/tiny/results.csv")).unwrap().contains("dx_0.125__cfl_low"));
    let mut none = options(&root, "empty");
    none.finished_only = true;
    assert!(run(&none).unwrap_err().to_string().contains("no run of the `quick` profile"));
}

#[test]
fn runs_names_the_runs_to_run_and_report() {
    let root = study_dir("verify_harness_runs", "");
    let mut o = options(&root, "out");
    o.runs = vec!["dx_0.1__cfl_low".into(), "tiny/dx_0.125__cfl_default".into()];
    let done = run(&o).unwrap();
    assert_eq!((done.ran, done.reused), (2, 0), "only the two runs named ran");
    assert!(!root.join("out/tiny/runs/quick/dx_0.1__cfl_default").exists(), "an unnamed run is not even planned");
    let results = std::fs::read_to_string(root.join("out/tiny/results.csv")).unwrap();
    assert!(results.contains("dx_0.1__cfl_low") && results.contains("dx_0.125__cfl_default"), "{results}");
    assert!(!results.contains("dx_0.1__cfl_default") && !results.contains("dx_0.125__cfl_low"), "{results}");
    let index = std::fs::read_to_string(root.join("out/index.html")).unwrap();
    assert!(index.contains("Only the runs asked for (`--runs`): 2 of the 4 runs of the `quick` profile"), "{index}");
    // the two named again are reused, with --finished-only too
    o.finished_only = true;
    assert_eq!(run(&o).map(|d| (d.ran, d.reused)).unwrap(), (0, 2));
    let index = std::fs::read_to_string(root.join("out/index.html")).unwrap();
    assert!(index.contains("2 of the 4 runs of the `quick` profile in the studies asked for. Of those, only the finished ones: 2 of 2."), "{index}");
    // a name that is no run of the profile is refused before anything runs, naming it
    o.runs = vec!["tiny/dx_0.3".into()];
    let err = run(&o).unwrap_err().to_string();
    assert!(err.contains("--runs: no run `tiny/dx_0.3` in the `quick` profile") && err.contains("tiny/dx_0.1__cfl_default"), "{err}");
    o.runs = vec!["other/dx_0.1__cfl_low".into()];
    assert!(run(&o).unwrap_err().to_string().contains("no run `other/dx_0.1__cfl_low`"));
    o.shard = Some((0, 2));
    assert!(run(&o).unwrap_err().to_string().contains("--runs and --shard do not combine"));
}

#[test]
fn a_run_killed_halfway_is_run_again() {
    let root = study_dir("verify_harness_resume", "");
    let mut o = options(&root, "out");
    o.only = vec!["tiny".into()];
    run(&o).unwrap();
    let dir = root.join("out/tiny/runs/quick/dx_0.125__cfl_default");
    // a half-finished run: frames from an earlier attempt, run.json not yet written
    std::fs::remove_file(dir.join("run.json")).unwrap();
    std::fs::remove_file(dir.join("result.json")).unwrap();
    let again = run(&o).unwrap();
    assert_eq!((again.ran, again.reused), (1, 3));
    assert!(dir.join("run.json").is_file());
}

/// A sweep killed (SIGKILL) while a run is partway, with one run finished and a
/// checkpoint of the next written, resumes: the finished run is reused, the
/// interrupted one continues from its checkpoint, and the report is byte for
/// byte an uninterrupted sweep's.
#[test]
fn a_sweep_killed_midway_resumes_to_the_same_report() {
    let root = common::temp_dir("verify_harness_killed");
    let case = root.join("still_water_checkpointed.toml");
    let text = std::fs::read_to_string(common::repo_path("verification/cases/still_water.toml")).unwrap();
    std::fs::write(&case, format!("{text}\n[checkpoint]\nsteps = 100\n")).unwrap();
    std::fs::create_dir_all(root.join("studies")).unwrap();
    std::fs::write(root.join("studies/tiny.toml"), tiny_for(&case, "")).unwrap();
    let whole = run(&options(&root, "whole")).unwrap();
    assert_eq!(whole.ran, 4);
    let expected = deterministic_files(&root.join("whole"));

    let out = root.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_verify"))
        .args(["--profile", "quick", "--threads", "1", "--jobs", "1", "--quiet", "--studies"])
        .arg(root.join("studies"))
        .arg("--reference")
        .arg(common::repo_path("reference_data"))
        .arg("--out")
        .arg(&out)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let runs = out.join("tiny/runs/quick");
    let t0 = Instant::now();
    let interrupted = loop {
        let dirs: Vec<PathBuf> = std::fs::read_dir(&runs).map(|rd| rd.map(|e| e.unwrap().path()).collect()).unwrap_or_default();
        let finished = dirs.iter().filter(|d| d.join("result.json").is_file()).count();
        let partway = dirs.iter().find(|d| !d.join("result.json").exists() && d.join("checkpoints").read_dir().is_ok_and(|mut r| r.next().is_some()));
        if let (true, Some(d)) = (finished >= 1, partway) {
            break d.clone();
        }
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before it could be killed");
        assert!(t0.elapsed() < Duration::from_secs(60), "no run reached a checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!interrupted.join("run.json").exists(), "killed partway");
    let again = run(&options(&root, "killed")).unwrap();
    assert_eq!(again.ran + again.reused, 4);
    assert!(again.reused >= 1 && again.ran >= 1, "finished runs reused, the rest run: {} ran, {} reused", again.ran, again.reused);
    assert!(interrupted.join("run.json").is_file() && !interrupted.join("checkpoints").exists());
    assert_same(&expected, &deterministic_files(&out), "a sweep killed midway and resumed");
}

fn verify(args: &[&str], root: &Path) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_verify"))
        .args(args)
        .args([
            "--studies",
            root.join("studies").to_str().unwrap(),
            "--reference",
            common::repo_path("reference_data").to_str().unwrap(),
            "--out",
            root.join("out").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn exit_codes() {
    let pass = study_dir("verify_exit_pass", "");
    let (code, err) = verify(&["--profile", "quick", "--threads", "1"], &pass);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("0 failed"), "{err}");
    assert!(pass.join("out/index.html").is_file() && pass.join("out/summary.json").is_file());

    let fail = study_dir("verify_exit_fail", FAILING);
    let (code, err) = verify(&["--profile", "quick", "--threads", "1"], &fail);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("FAIL tiny mean_error_26"), "{err}");
    let index = std::fs::read_to_string(fail.join("out/index.html")).unwrap();
    assert!(
        index.contains("class=\"fail\"") && index.contains("checks fail"),
        "the report marks the failure"
    );

    for args in [
        &["--shard", "2/2"][..],
        &["--only", "nothing"],
        &["--jobs", "0"],
        &["--profile", "huge"],
        &["merge"],
    ] {
        let (code, err) = verify(args, &pass);
        assert_eq!(code, Some(2), "{args:?}: {err}");
    }
    let broken = study_dir("verify_exit_bad_study", "[[bound]]\nmetric = \"mean_error_26\"\nop = \"<\"\nvalu = 1.0\n");
    let (code, err) = verify(&["--profile", "quick"], &broken);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("tiny.toml") && err.contains("bound[1]") && err.contains("valu"), "{err}");
}
