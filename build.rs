//! Build script: the commit the code is built from, as `SPH_GIT_HASH` for the
//! checkpoint code version (`output::checkpoint::code_version`). An
//! `SPH_GIT_HASH` in the build environment wins; without git (a source copy) there
//! is none. Reruns when HEAD or the checked-out branch moves.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).output().ok()?;
    let s = String::from_utf8_lossy(&o.stdout).trim().to_string();
    (o.status.success() && !s.is_empty()).then_some(s)
}

fn main() {
    println!("cargo:rerun-if-env-changed=SPH_GIT_HASH");
    let hash = std::env::var("SPH_GIT_HASH").ok().filter(|h| !h.is_empty()).or_else(|| git(&["rev-parse", "--short=12", "HEAD"]));
    if let Some(h) = hash {
        println!("cargo:rustc-env=SPH_GIT_HASH={h}");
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
}
