//! Build script: the commit the code is built from, for the checkpoint code
//! version (`output::checkpoint::code_version`, `SPH_GIT_HASH`, 12 digits) and the
//! provenance that runs, reports and benchmarks record (`report::meta::git_commit`:
//! `SPH_GIT_COMMIT`, the full hash, and `SPH_GIT_DIRTY` = "1" when the sources the
//! binary is built from — `src/`, `build.rs`, `Cargo.toml`, `Cargo.lock` — differ
//! from that commit). An `SPH_GIT_HASH` in the build environment wins (as both
//! hashes, clean); without git (a source copy) there is none. Reruns when HEAD,
//! the checked-out branch or a source moves.
//!
//! The checkpoint code version itself is a hash of those sources' contents
//! (`SPH_SOURCE_HASH`, FNV-1a 64 over each file's path and bytes, in path order),
//! so that a checkpoint resumes with any build of the same sources: a commit
//! that touches only docs or reports does not strand a long run, and an
//! uncommitted change to the sources does.

use std::process::Command;

/// The paths whose uncommitted changes mark a build as dirty.
const SOURCES: [&str; 4] = ["src", "build.rs", "Cargo.toml", "Cargo.lock"];

fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).output().ok()?;
    let s = String::from_utf8_lossy(&o.stdout).trim().to_string();
    (o.status.success() && !s.is_empty()).then_some(s)
}

/// FNV-1a 64, the checkpoints' own.
#[path = "src/output/fnv.rs"]
mod fnv;

/// Every file under `path`, or `path` itself when it is a file.
fn files_under(path: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    match std::fs::read_dir(path) {
        Ok(entries) => {
            for e in entries.flatten() {
                files_under(&e.path(), out);
            }
        }
        Err(_) if path.is_file() => out.push(path.to_path_buf()),
        Err(_) => {}
    }
}

/// FNV-1a 64 over the sources: per file its path, its length and its bytes, in
/// path order; None when a source cannot be read.
fn source_hash() -> Option<u64> {
    let mut files = Vec::new();
    for s in SOURCES {
        files_under(std::path::Path::new(s), &mut files);
    }
    let mut names: Vec<(String, std::path::PathBuf)> = files.into_iter().map(|f| (f.to_string_lossy().replace('\\', "/"), f)).collect();
    names.sort();
    let mut h = fnv::OFFSET;
    for (name, f) in names {
        let bytes = std::fs::read(&f).ok()?;
        h = fnv::continue_over(h, name.as_bytes());
        h = fnv::continue_over(h, &(bytes.len() as u64).to_le_bytes());
        h = fnv::continue_over(h, &bytes);
    }
    Some(h)
}

fn main() {
    if let Some(h) = source_hash() {
        println!("cargo:rustc-env=SPH_SOURCE_HASH={h:016x}");
    }
    println!("cargo:rerun-if-env-changed=SPH_GIT_HASH");
    let given = std::env::var("SPH_GIT_HASH").ok().filter(|h| !h.is_empty());
    let (short, full, dirty) = match given {
        Some(h) => (Some(h.clone()), Some(h), false),
        None => {
            // without optional locks: `git status` would otherwise refresh the index
            let mut status = vec!["--no-optional-locks", "status", "--porcelain", "--untracked-files=no", "--"];
            status.extend(SOURCES);
            (git(&["rev-parse", "--short=12", "HEAD"]), git(&["rev-parse", "HEAD"]), git(&status).is_some())
        }
    };
    if let Some(h) = short {
        println!("cargo:rustc-env=SPH_GIT_HASH={h}");
    }
    if let Some(h) = full {
        println!("cargo:rustc-env=SPH_GIT_COMMIT={h}");
        println!("cargo:rustc-env=SPH_GIT_DIRTY={}", if dirty { "1" } else { "0" });
    }
    let mut watched = vec![git(&["rev-parse", "--git-path", "HEAD"])];
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(git(&["rev-parse", "--git-path", &branch]));
    }
    for path in watched.into_iter().flatten() {
        if std::path::Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    for path in SOURCES {
        println!("cargo:rerun-if-changed={path}");
    }
}
