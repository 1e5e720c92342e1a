//! Checkpoints and resume, through the `sph` binary: a run killed with SIGKILL
//! partway and resumed ends bit for bit where an uninterrupted run ends (every
//! frame file, the pvd collection and run.json but its timings, whose CPU time is
//! recorded), on 1 and 2
//! threads, with checkpoints by step count and by wall time, and with the
//! Adami walls and surface tension on, and with a diffusing solute; a damaged newest
//! checkpoint is skipped; a checkpoint of another case or code version is
//! refused; an output folder that becomes unwritable or a disk that fills up
//! (a 128 kB tmpfs, where it can be mounted) stops the run with exit code 1
//! naming the path and leaves the last checkpoint usable.
//!
//! The case: the still-water tank at Δx = 0.1 m (≈ 240 particles, ~11 000
//! steps per simulated second), 0.6 s: about 1 s of wall time per run.

mod common;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};
use twophase_sph::output::checkpoint::{self, Checkpoint};
use twophase_sph::output::RunSummary;
use twophase_sph::resume::Saved;

/// Overrides that make the test case.
const TINY: [&str; 6] = ["--set", "numerics.dx=0.1", "--set", "time.end=0.6", "--set", "time.output_interval=0.1"];
/// Steps between checkpoints (about 20 ms of wall time).
const EVERY: &str = "150";
/// Frame that must exist before the kill (so frames after a checkpoint are redone).
const KILL_AFTER_FRAME: &str = "frames/frame_00003.csv";
/// Longest wait for a run to reach the kill point.
const WAIT: Duration = Duration::from_secs(60);

fn still_water() -> PathBuf {
    common::repo_path("verification/cases/still_water.toml")
}

/// The still water with a solute: a Gaussian C in the water, diffusing.
fn still_water_with_solute(root: &Path) -> PathBuf {
    let text = std::fs::read_to_string(still_water()).unwrap().replace("nu = ", "diffusivity = 1.0e-3\nnu = ");
    let path = root.join("still_water_solute.toml");
    let solute = "[concentration]\n[concentration.initial]\ncx = 0.5\ncz = 0.3\nwidth = 0.2\n";
    std::fs::write(&path, format!("{text}\n{solute}")).unwrap();
    path
}

fn sph(case: &Path, out_flag: &str, out: &Path, threads: usize, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.arg("run").arg(case).arg(out_flag).arg(out).args(TINY).args(extra);
    c.args(["--threads", &threads.to_string(), "--quiet"]);
    if !extra.contains(&"--checkpoint-seconds") {
        c.args(["--checkpoint-steps", EVERY]);
    }
    c
}

fn finish(mut c: Command) -> Output {
    c.stdout(Stdio::null()).output().unwrap()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "sph failed: {}", String::from_utf8_lossy(&o.stderr));
}

/// Start a run and SIGKILL it once it has a checkpoint and frame 3.
fn start_and_kill(case: &Path, out: &Path, threads: usize, extra: &[&str]) {
    let mut child: Child = sph(case, "--out", out, threads, extra).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let t0 = Instant::now();
    loop {
        let has_checkpoint = checkpoint::list(out).map(|l| !l.is_empty()).unwrap_or(false);
        if has_checkpoint && out.join(KILL_AFTER_FRAME).is_file() {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be killed");
        assert!(t0.elapsed() < WAIT, "no checkpoint after {WAIT:?}");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    assert!(!out.join("run.json").exists(), "killed before the end");
}

/// Every output file but run.json, by name, plus run.json without its timings.
fn outputs(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    let mut names: Vec<PathBuf> = std::fs::read_dir(out.join("frames")).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    for p in names {
        v.push((p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()));
    }
    if let Ok(pvd) = std::fs::read(out.join("frames.pvd")) {
        v.push(("frames.pvd".into(), pvd));
    }
    let mut s = RunSummary::read(out).unwrap();
    (s.wall_s, s.particle_steps_per_s, s.threads, s.cpu_s) = (0.0, 0.0, 0, None);
    v.push(("run.json (no timings)".into(), serde_json::to_vec_pretty(&s).unwrap()));
    v
}

fn assert_same(a: &[(String, Vec<u8>)], b: &[(String, Vec<u8>)], what: &str) {
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(a), names(b), "{what}: the same files");
    for (x, y) in a.iter().zip(b) {
        assert!(x.1 == y.1, "{what}: {} differs", x.0);
    }
}

/// run.json's CPU time: recorded, and no more than its threads' wall time (with
/// the clocks' granularity).
fn assert_cpu_time(out: &Path, threads: usize) {
    let s = RunSummary::read(out).unwrap();
    let most = s.wall_s * threads as f64 * 1.02 + 0.01;
    assert!(s.cpu_s.is_some_and(|c| c > 0.0 && c <= most), "{}: cpu_s {:?} on {threads} threads, wall {} s", out.display(), s.cpu_s, s.wall_s);
}

/// The outputs of an uninterrupted run in `root/reference`.
fn reference(case: &Path, root: &Path, threads: usize, extra: &[&str]) -> Vec<(String, Vec<u8>)> {
    let reference = root.join("reference");
    ok(&finish(sph(case, "--out", &reference, threads, extra)));
    assert_cpu_time(&reference, threads);
    assert!(!reference.join(checkpoint::DIR_NAME).exists(), "a finished run deletes its checkpoints");
    outputs(&reference)
}

/// Uninterrupted run vs killed-and-resumed run.
fn kill_and_resume(name: &str, threads: usize, extra: &[&str]) {
    let root = common::temp_dir(name);
    kill_and_resume_case(&still_water(), &root, threads, extra);
}

fn kill_and_resume_case(case: &Path, root: &Path, threads: usize, extra: &[&str]) {
    let name = root.display().to_string();
    let expected = reference(case, root, threads, extra);
    let killed = root.join("killed");
    start_and_kill(case, &killed, threads, extra);
    let (_, newest) = checkpoint::list(&killed).unwrap().last().unwrap().clone();
    let saved: Checkpoint<serde_json::Value> = checkpoint::decode(&std::fs::read(&newest).unwrap()).unwrap();
    let cpu_saved = saved.state["run"]["cpu_s"].as_f64().unwrap();
    ok(&finish(sph(case, "--resume", &killed, threads, extra)));
    let got = outputs(&killed);
    assert_same(&expected, &got, &format!("{name}: resumed after SIGKILL"));
    let s = RunSummary::read(&killed).unwrap();
    assert_eq!((s.status.as_str(), s.frames), ("ok", 7));
    // the CPU time before the checkpoint is carried over, as the wall time is
    assert_cpu_time(&killed, threads);
    assert!(cpu_saved > 0.0 && s.cpu_s.unwrap() > cpu_saved, "{name}: cpu_s {:?} after a checkpoint at {cpu_saved} s", s.cpu_s);
}

#[test]
fn killed_run_resumes_bit_identically_on_1_thread() {
    kill_and_resume("ckpt_kill_1", 1, &[]);
}

#[test]
fn killed_run_resumes_bit_identically_on_2_threads() {
    kill_and_resume("ckpt_kill_2", 2, &[]);
}

#[test]
fn killed_run_resumes_bit_identically_with_adami_walls_and_surface_tension() {
    kill_and_resume(
        "ckpt_kill_adami",
        2,
        &["--set", "numerics.wall_model=adami", "--set", "numerics.sigma=0.072", "--set", "numerics.curvature_correction=true"],
    );
}

#[test]
fn killed_run_resumes_bit_identically_with_checkpoints_by_wall_time() {
    kill_and_resume("ckpt_kill_seconds", 1, &["--checkpoint-seconds", "0.05"]);
}

#[test]
fn killed_run_resumes_bit_identically_with_a_diffusing_solute() {
    let root = common::temp_dir("ckpt_kill_solute");
    kill_and_resume_case(&still_water_with_solute(&root), &root, 2, &[]);
}

#[test]
fn damaged_newest_checkpoint_is_skipped_and_incompatible_ones_are_refused() {
    let root = common::temp_dir("ckpt_refuse");
    let case = &still_water();
    let expected = reference(case, &root, 1, &[]);
    let out = root.join("again");
    start_and_kill(case, &out, 1, &[]);
    // the kill leaves ≥ 1 checkpoint; make sure there are two to choose from
    let mut list = checkpoint::list(&out).unwrap();
    if list.len() < 2 {
        let (step, path) = list[0].clone();
        std::fs::copy(&path, checkpoint::path_for(&out, step + 1)).unwrap();
        list = checkpoint::list(&out).unwrap();
    }
    // another case: refused, naming the field, exit 2, nothing touched
    let o = finish(sph(case, "--resume", &out, 1, &["--set", "numerics.cfl=0.1"]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("another case") && err.contains("numerics.cfl") && err.contains("0.1"), "{err}");
    // another code version: refused
    let (_, newest) = list.last().unwrap().clone();
    let original = std::fs::read(&newest).unwrap();
    let mut c: Checkpoint<serde_json::Value> = checkpoint::decode(&original).unwrap();
    c.code_version = "0.0.0-other".into();
    std::fs::write(&newest, checkpoint::encode(&c).unwrap()).unwrap();
    let o = finish(sph(case, "--resume", &out, 1, &[]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("code_version") && err.contains("0.0.0-other"), "{err}");
    // a truncated newest checkpoint (as a crash mid-write without the rename
    // would leave, were it not for the rename): skipped for the older one
    std::fs::write(&newest, &original[..original.len() / 2]).unwrap();
    let o = finish(sph(case, "--resume", &out, 1, &[]));
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("skipping damaged checkpoint"));
    assert_same(&expected, &outputs(&out), "resumed from the older checkpoint");
    // no checkpoint at all: refused, and no folder is created
    let o = finish(sph(case, "--resume", &root.join("empty"), 1, &[]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("no checkpoint to resume from"), "{err}");
    assert!(!root.join("empty").exists());
}

fn is_root() -> bool {
    Command::new("id").arg("-u").output().map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0").unwrap_or(false)
}

#[test]
fn unwritable_output_stops_the_run_and_leaves_the_last_checkpoint_usable() {
    let root = common::temp_dir("ckpt_unwritable");
    let case = &still_water();
    let expected = reference(case, &root, 1, &[]);
    let out = root.join("run");
    let child = sph(case, "--out", &out, 1, &[]).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let t0 = Instant::now();
    while !out.join(KILL_AFTER_FRAME).is_file() || checkpoint::list(&out).unwrap().is_empty() {
        assert!(t0.elapsed() < WAIT, "no checkpoint");
        std::thread::sleep(Duration::from_millis(5));
    }
    // the frames folder becomes unwritable: read-only, or (as root, where
    // permissions do not bite) a regular file in its place
    let frames = out.join("frames");
    let moved = out.join("frames_moved");
    let root_user = is_root();
    if root_user {
        std::fs::rename(&frames, &moved).unwrap();
        std::fs::write(&frames, b"not a folder").unwrap();
    } else {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&frames, std::fs::Permissions::from_mode(0o555)).unwrap();
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&frames.display().to_string()) && err.contains("frame_"), "names the path: {err}");
    let (found, skipped) = checkpoint::newest_valid::<Saved>(&out).unwrap();
    assert!(found.is_some() && skipped.is_empty(), "the last checkpoint is intact");
    if root_user {
        std::fs::remove_file(&frames).unwrap();
        std::fs::rename(&moved, &frames).unwrap();
    } else {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&frames, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    ok(&finish(sph(case, "--resume", &out, 1, &[])));
    assert_same(&expected, &outputs(&out), "resumed after the write failure");
    // an output folder that cannot be created: exit 1, naming it
    let blocked = root.join("file");
    std::fs::write(&blocked, b"x").unwrap();
    let o = finish(sph(case, "--out", &blocked.join("sub"), 1, &[]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&blocked.join("sub").display().to_string()), "{err}");
}

/// A tmpfs of a given size mounted for one test (root with CAP_SYS_ADMIN only),
/// unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(dir: &Path, size: &str) -> Option<Self> {
        std::fs::create_dir_all(dir).ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir)
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then(|| Self(dir.to_path_buf()))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Size of the small disk: room for frame 0, the checkpoints and a frame or two
/// (a frame is ~25 kB, a checkpoint ~22 kB at this resolution), not for all 7.
const SMALL_DISK: &str = "128k";

#[test]
fn full_disk_stops_the_run_and_leaves_the_last_checkpoint_usable() {
    let root = common::temp_dir("ckpt_full_disk");
    let Some(disk) = Tmpfs::mount(&root.join("disk"), SMALL_DISK) else {
        eprintln!("skipped: cannot mount a small tmpfs here (needs root with CAP_SYS_ADMIN)");
        return;
    };
    let case = &still_water();
    let no_vtu = ["--no-vtu"];
    let expected = reference(case, &root, 1, &no_vtu);
    let out = disk.0.join("run");
    let o = finish(sph(case, "--out", &out, 1, &no_vtu));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("No space left on device") && err.contains(&out.display().to_string()), "names the path: {err}");
    let (found, skipped) = checkpoint::newest_valid::<Saved>(&out).unwrap();
    assert!(found.is_some() && skipped.is_empty(), "the last checkpoint is intact");
    let tmp_left = std::fs::read_dir(out.join(checkpoint::DIR_NAME)).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp"));
    assert!(!tmp_left, "no temporary file is left behind");
    // space found elsewhere: move the run and resume it there
    let moved = root.join("moved");
    copy_tree(&out, &moved);
    drop(disk);
    ok(&finish(sph(case, "--resume", &moved, 1, &no_vtu)));
    assert_same(&expected, &outputs(&moved), "resumed after the disk filled up");
}

#[test]
fn killed_run_resumes_bit_identically_from_the_folder_alone() {
    // `sph run --resume DIR` without the case file and the --set overrides: the
    // checkpoint holds the case as used
    let root = common::temp_dir("ckpt_kill_folder_alone");
    let case = still_water();
    let expected = reference(&case, &root, 1, &[]);
    let killed = root.join("killed");
    start_and_kill(&case, &killed, 1, &[]);
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.arg("run").arg("--resume").arg(&killed).args(["--threads", "1", "--quiet", "--checkpoint-steps", EVERY]);
    ok(&finish(c));
    assert_same(&expected, &outputs(&killed), "resumed from the folder alone");
    // with a changed override it is refused, naming the field
    let fresh = root.join("killed_again");
    start_and_kill(&case, &fresh, 1, &[]);
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.arg("run").arg("--resume").arg(&fresh).args(["--threads", "1", "--quiet", "--set", "numerics.cfl=0.1"]);
    let o = finish(c);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("numerics.cfl"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn killed_run_resumes_bit_identically_with_the_pec_integrator() {
    // the rates carried to the next predictor travel in the checkpoint
    kill_and_resume("ckpt_kill_pec", 1, &["--set", "numerics.integrator=\"pec\""]);
}
