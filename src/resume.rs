//! What a checkpoint saves and how a run continues from one.
//!
//! Saved: every field of the particles, the integrator's carried state
//! (`integrator::IntegratorState`: time, step, neighbour-list reference) and the
//! run loop's ([`LoopState`]: Δt range and the first Δt that the Δt-collapse
//! check compares with, next frame, frames written, mass at the start, wall time
//! so far). With the case and the code, that determines every later step, so a
//! resumed run is bit-identical to an uninterrupted one (`tests/checkpoint.rs`
//! kills one with SIGKILL to show it).
//!
//! Refused, each with an error naming the checkpoint: a checkpoint written by
//! another code version, one written for another case (the first differing field
//! is named; the `[checkpoint]` table does not count), one whose particles do not
//! match the case's set-up, and a folder without any valid checkpoint. A damaged
//! newer checkpoint is skipped (with a warning) for the next older valid one.

use crate::case::Case;
use crate::error::{Result, SphError};
use crate::integrator::IntegratorState;
use crate::output::checkpoint::{self, fnv1a};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// The run loop's state between steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    /// Smallest and largest Δt so far [s].
    pub dt_min: f64,
    pub dt_max: f64,
    /// Δt of the first step [s] (the Δt-collapse check's reference).
    pub dt_first: Option<f64>,
    /// Number of the next output frame (its time is `next_frame · output_interval`).
    pub next_frame: u64,
    /// Frames written: (time [s], `.vtu` name or empty).
    pub frames: Vec<(f64, String)>,
    /// Mass per fluid phase at the start [kg/m].
    pub mass_start: BTreeMap<String, f64>,
    /// Wall time of the time loop so far [s].
    pub wall_s: f64,
    /// CPU time of the run's threads in the time loop so far [s] (`cpu_time`).
    #[serde(default)]
    pub cpu_s: f64,
    /// The relaxation before t = 0, if the case asks for one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relax: Option<crate::relax::RelaxSummary>,
    /// Steps per limit that set Δt (absent, zero, in a checkpoint written before it existed).
    #[serde(default)]
    pub dt_limited_by: crate::timestep::DtLimitCounts,
}

/// A checkpoint's state, as written (borrowing the run's).
#[derive(Debug, Serialize)]
pub struct SavedRef<'a> {
    pub particles: &'a Particles,
    pub integrator: IntegratorState,
    pub run: &'a LoopState,
}

/// A checkpoint's state, as read back (same fields as [`SavedRef`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Saved {
    pub particles: Particles,
    pub integrator: IntegratorState,
    pub run: LoopState,
}

/// The case as it identifies a run: the whole case as used, without its
/// `[checkpoint]` table (checkpoint settings do not change the results).
pub fn case_identity(case: &Case) -> Value {
    let mut v = serde_json::to_value(case).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut v {
        m.remove("checkpoint");
    }
    v
}

/// FNV-1a 64 (16 hex digits) of a case identity's JSON text.
pub fn fingerprint(identity: &Value) -> String {
    format!("{:016x}", fnv1a(identity.to_string().as_bytes()))
}

/// The first dotted path where two JSON values differ, with both values.
pub fn first_difference(a: &Value, b: &Value, at: &str) -> Option<(String, String, String)> {
    let join = |k: &str| if at.is_empty() { k.to_string() } else { format!("{at}.{k}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(u), Some(v)) => first_difference(u, v, &join(k)),
                (u, v) => Some((join(k), show(u), show(v))),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().find_map(|(i, (u, v))| first_difference(u, v, &join(&i.to_string())))
        }
        _ if a == b => None,
        _ => Some((if at.is_empty() { "(case)".into() } else { at.to_string() }, a.to_string(), b.to_string())),
    }
}

fn show(v: Option<&Value>) -> String {
    v.map_or_else(|| "absent".to_string(), |v| v.to_string())
}

/// Particles from a checkpoint are consistent with the case's set-up: the same
/// count, phases, masses, wall particles and normals (constant through a run),
/// and every per-particle array of the right length; its ids a permutation of
/// the set-up order (the particles are compared in that order).
fn check_particles(saved: &Particles, initial: &Particles, n_ref: usize) -> std::result::Result<(), String> {
    let n = initial.len();
    if saved.len() != n || saved.n_fluid != initial.n_fluid {
        return Err(format!("{} particles ({} fluid); the case sets up {n} ({} fluid)", saved.len(), saved.n_fluid, initial.n_fluid));
    }
    let lengths = [saved.z.len(), saved.vx.len(), saved.vz.len(), saved.rho.len(), saved.p.len()];
    if lengths.iter().any(|&l| l != n) || n_ref != saved.n_fluid {
        return Err("per-particle arrays of unequal length".into());
    }
    // the time loop re-sorts fluid particles by cell: compare in set-up order
    let mut seen = vec![false; n];
    let permutation = saved.id.len() == n && saved.id.iter().all(|&i| (i as usize) < n && !std::mem::replace(&mut seen[i as usize], true));
    if !permutation {
        return Err("particle ids are not a permutation of the set-up order".into());
    }
    let saved = &saved.to_setup_order();
    let nf = initial.n_fluid;
    let constant = saved.phase == initial.phase
        && saved.mass == initial.mass
        && saved.nx == initial.nx
        && saved.nz == initial.nz
        && saved.x[nf..] == initial.x[nf..]
        && saved.z[nf..] == initial.z[nf..];
    if !constant {
        return Err("phases, masses or wall particles differ from the case's set-up".into());
    }
    Ok(())
}

/// Load the newest valid checkpoint of the output folder `out` for `case`
/// (whose set-up gave `initial`), refusing an incompatible one.
pub fn load(case: &Case, initial: &Particles, out: &Path) -> Result<Saved> {
    let dir = out.join(checkpoint::DIR_NAME);
    let label = dir.display().to_string();
    let (found, skipped) = checkpoint::newest_valid::<Saved>(out)?;
    for s in &skipped {
        eprintln!("sph: skipping damaged checkpoint {}: {}", s.path.display(), s.reason);
    }
    let Some((path, c)) = found else {
        let why = if skipped.is_empty() { "none there".to_string() } else { format!("{} damaged, none valid", skipped.len()) };
        return Err(SphError::input(label, "(checkpoint)", format!("no checkpoint to resume from ({why}); run without --resume to start afresh")));
    };
    let file = path.display().to_string();
    let ours = checkpoint::code_version();
    if c.code_version != ours {
        return Err(SphError::input(
            file,
            "code_version",
            format!("written by twophase-sph {}, this is {ours}: a run resumes only with the code that started it (run without --resume to start afresh)", c.code_version),
        ));
    }
    let identity = case_identity(case);
    if c.case_fingerprint != fingerprint(&identity) || c.case != identity {
        let what = match first_difference(&c.case, &identity, "") {
            Some((field, there, here)) => format!("`{field}` is {there} there and {here} here"),
            None => "the case fingerprint differs".to_string(),
        };
        return Err(SphError::input(
            file,
            "case",
            format!("written for another case: {what}; resume with the case (and --set overrides) it was made from, or run without --resume"),
        ));
    }
    let s = c.state;
    if s.integrator.step != c.step {
        return Err(SphError::input(file, "step", format!("header says step {}, the state step {}", c.step, s.integrator.step)));
    }
    let nb = &s.integrator.neighbours;
    let n_ref = if nb.x_ref.len() == nb.z_ref.len() { nb.x_ref.len() } else { usize::MAX };
    check_particles(&s.particles, initial, n_ref).map_err(|m| SphError::input(&file, "particles", m))?;
    Ok(s)
}

/// The case a run in `out` was started with, read from its newest valid
/// checkpoint (the case as used, overrides applied), with `sets` applied on top:
/// `sph run --resume DIR` without the case file. The checkpoint holds no
/// `[checkpoint]` table (checkpoint settings do not change results), so the
/// resumed run writes checkpoints only as its command line asks. Returns the case
/// and the label that names it in errors.
pub fn case_from_checkpoint(out: &Path, sets: &[String]) -> Result<(Case, String)> {
    let label = out.join(checkpoint::DIR_NAME).display().to_string();
    let (found, _) = checkpoint::newest_valid::<serde::de::IgnoredAny>(out)?;
    let Some((path, c)) = found else {
        return Err(SphError::input(label, "(checkpoint)", "no checkpoint to take the case from; give the case file: sph run CASE --resume DIR"));
    };
    let file = format!("{} (the case it holds)", path.display());
    let table = toml::Table::try_from(without_nulls(c.case)).map_err(|e| SphError::input(&file, "case", format!("cannot be read back as a case: {e}")))?;
    let text = toml::to_string(&table).map_err(|e| SphError::input(&file, "case", format!("cannot be read back as a case: {e}")))?;
    Ok((crate::case::parse_case(&text, &file, sets)?, file))
}

/// A JSON value without its null members (absent options; TOML has no null).
fn without_nulls(v: Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(m.into_iter().filter(|(_, x)| !x.is_null()).map(|(k, x)| (k, without_nulls(x))).collect()),
        Value::Array(a) => Value::Array(a.into_iter().map(without_nulls).collect()),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn names_the_first_differing_field() {
        let a = json!({"numerics": {"dx": 0.05, "cfl": 0.2}, "fluid": [{"r": 1.0}]});
        let b = json!({"numerics": {"dx": 0.02, "cfl": 0.2}, "fluid": [{"r": 1.0}]});
        assert_eq!(first_difference(&a, &b, ""), Some(("numerics.dx".into(), "0.05".into(), "0.02".into())));
        let c = json!({"numerics": {"dx": 0.05, "cfl": 0.2}, "fluid": [{"r": 2.0}]});
        assert_eq!(first_difference(&a, &c, "").unwrap().0, "fluid.0.r");
        let d = json!({"numerics": {"dx": 0.05}, "fluid": [{"r": 1.0}]});
        assert_eq!(first_difference(&a, &d, "").unwrap(), ("numerics.cfl".into(), "0.2".into(), "absent".into()));
        assert_eq!(first_difference(&a, &a, ""), None);
    }
}
