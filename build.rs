//! Build script: the commit the code is built from, for the checkpoint code
//! version (`output::checkpoint::code_version`, `SPH_GIT_HASH`, 12 digits) and the
//! provenance that runs, reports and benchmarks record (`report::meta::git_commit`:
//! `SPH_GIT_COMMIT`, the full hash, and `SPH_GIT_DIRTY` = "1" when the sources the
//! binary is built from — `src/`, `build.rs`, `Cargo.toml`, `Cargo.lock` — differ
//! from that commit). An `SPH_GIT_HASH` in the build environment wins (as both
//! hashes, clean); without git (a source copy) there is none. Reruns when HEAD,
//! the checked-out branch or a source moves.

use std::process::Command;

/// The paths whose uncommitted changes mark a build as dirty.
const SOURCES: [&str; 4] = ["src", "build.rs", "Cargo.toml", "Cargo.lock"];

fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).output().ok()?;
    let s = String::from_utf8_lossy(&o.stdout).trim().to_string();
    (o.status.success() && !s.is_empty()).then_some(s)
}

fn main() {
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
