//! Expanding a study into runs: the base case with the study's, the profile's and
//! one value of each sweep axis's overrides (the Cartesian product of the axes, the
//! first axis outermost, less the runs the profile's `skip` leaves out). Each run's
//! folder is named from its sweep overrides (`dx_0.05`, `dx_0.03__chi_0.01`,
//! `wall_adami`) under `OUT/STUDY/runs/PROFILE/`. Every run's case is loaded and
//! validated here, so a bad override fails before anything runs.

use super::study::{Axis, Coord, Study};
use super::study_check::axis_id;
use super::Profile;
use crate::case::{load_case, Case};
use crate::error::{Result, SphError};
use std::path::{Path, PathBuf};

/// Separator between axis parts of a run name.
pub const NAME_SEP: &str = "__";
/// Name of a run when the profile sweeps nothing.
pub const BASE_NAME: &str = "base";

/// One run of a study.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Index of the study in the list being run.
    pub study: usize,
    pub name: String,
    /// All overrides, in the order applied.
    pub sets: Vec<String>,
    pub coords: Vec<Coord>,
    pub case: Case,
    /// Run folder.
    pub dir: PathBuf,
}

/// Folder of a study's runs for a profile.
pub fn runs_dir(out: &Path, study: &str, profile: Profile) -> PathBuf {
    out.join(study).join("runs").join(profile.name())
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') { c } else { '_' })
        .collect()
}

/// The short name of each axis: its key's last component, or the whole key
/// (dots as '-') when two axes share a last component.
fn short_names(axes: &[Axis]) -> Vec<String> {
    let last = |a: &Axis| axis_id(a).rsplit('.').next().unwrap_or("").to_string();
    axes.iter()
        .map(|a| {
            let l = last(a);
            if a.key.is_some() && axes.iter().filter(|o| last(o) == l).count() > 1 {
                axis_id(a).replace('.', "-")
            } else {
                l
            }
        })
        .collect()
}

/// The Cartesian product of the axes: (coords, overrides) per run.
fn product(axes: &[Axis]) -> Vec<(Vec<Coord>, Vec<String>)> {
    let mut acc: Vec<(Vec<Coord>, Vec<String>)> = vec![(Vec::new(), Vec::new())];
    for a in axes {
        let pts = a.points();
        acc = acc
            .into_iter()
            .flat_map(|(c, s)| {
                pts.iter().map(move |(pc, ps)| {
                    let mut c2 = c.clone();
                    c2.push(pc.clone());
                    let mut s2 = s.clone();
                    s2.extend(ps.iter().cloned());
                    (c2, s2)
                })
            })
            .collect();
    }
    acc
}

/// Runs of one study at one profile.
pub fn plan_study(study: &Study, index: usize, profile: Profile, out: &Path) -> Result<Vec<RunPlan>> {
    let spec = study.spec.profile.get(profile);
    let short = short_names(&spec.sweep);
    let root = runs_dir(out, study.name(), profile);
    let mut runs: Vec<RunPlan> = Vec::new();
    for (coords, axis_sets) in product(&spec.sweep).into_iter().filter(|(c, _)| !spec.skips(c)) {
        let name = if coords.is_empty() {
            BASE_NAME.to_string()
        } else {
            coords
                .iter()
                .zip(&short)
                .map(|(c, s)| format!("{}_{}", sanitize(s), sanitize(&c.label)))
                .collect::<Vec<_>>()
                .join(NAME_SEP)
        };
        if runs.iter().any(|r| r.name == name) {
            return Err(SphError::input(
                study.file_label(),
                format!("profile.{}.sweep", profile.name()),
                format!("two runs would share the folder name `{name}`"),
            ));
        }
        let mut sets = study.spec.study.set.clone();
        sets.extend(spec.set.iter().cloned());
        sets.extend(axis_sets);
        let case = load_case(&study.case_path, &sets).map_err(|e| {
            SphError::input(
                study.file_label(),
                format!("profile.{} run {name}", profile.name()),
                format!("the case does not load with these overrides: {e}"),
            )
        })?;
        runs.push(RunPlan {
            study: index,
            dir: root.join(&name),
            name,
            sets,
            coords,
            case,
        });
    }
    if runs.is_empty() && !spec.skip.is_empty() {
        return Err(SphError::input(
            study.file_label(),
            format!("profile.{}.skip", profile.name()),
            "leaves out every run of the sweep",
        ));
    }
    Ok(runs)
}

/// Whether run number `k` (in plan order over all studies) belongs to shard `i` of `n`.
pub fn in_shard(k: usize, shard: Option<(usize, usize)>) -> bool {
    shard.is_none_or(|(i, n)| k % n == i)
}

/// Parse `I/N` with 0 ≤ I < N.
pub fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let bad = || SphError::Usage(format!("--shard expects I/N with 0 <= I < N (e.g. 0/4), got `{s}`"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::study::Variant;

    fn key_axis(key: &str, vals: &[f64]) -> Axis {
        Axis {
            key: Some(key.into()),
            values: Some(vals.iter().map(|&v| toml::Value::Float(v)).collect()),
            with: None,
            name: None,
            variants: None,
        }
    }

    #[test]
    fn product_order_and_names() {
        let axes = vec![
            key_axis("numerics.dx", &[0.05, 0.04]),
            Axis {
                key: None,
                values: None,
                with: None,
                name: Some("wall".into()),
                variants: Some(vec![
                    Variant {
                        name: "rep".into(),
                        set: vec![],
                    },
                    Variant {
                        name: "adami".into(),
                        set: vec!["numerics.wall_model=adami".into()],
                    },
                ]),
            },
        ];
        let p = product(&axes);
        assert_eq!(p.len(), 4);
        assert_eq!(p[0].1, vec!["numerics.dx=0.05".to_string()]);
        assert_eq!(p[1].1, vec!["numerics.dx=0.05".to_string(), "numerics.wall_model=adami".to_string()]);
        assert_eq!(p[2].0[0].value, Some(0.04));
        assert_eq!(p[3].0[1].label, "adami");
        assert_eq!(short_names(&axes), vec!["dx".to_string(), "wall".to_string()]);
        let clash = vec![key_axis("fluid.0.r", &[0.1]), key_axis("fluid.1.r", &[0.2])];
        assert_eq!(short_names(&clash), vec!["fluid-0-r".to_string(), "fluid-1-r".to_string()]);
        assert_eq!(product(&[]).len(), 1);
    }

    #[test]
    fn companions_move_with_their_axis() {
        let mut a = key_axis("numerics.dx", &[0.01, 0.005]);
        let mut with = std::collections::BTreeMap::new();
        with.insert(
            "numerics.h_factor".to_string(),
            vec![toml::Value::Float(1.3), toml::Value::Float(1.838)],
        );
        a.with = Some(with);
        let p = product(&[a]);
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].1, vec!["numerics.dx=0.005".to_string(), "numerics.h_factor=1.838".to_string()]);
        assert_eq!(p[1].0.len(), 1, "the companion is no coordinate of its own");
        assert_eq!(p[1].0[0].value, Some(0.005));
    }

    #[test]
    fn shards_partition_the_runs() {
        assert_eq!(parse_shard("1/3").unwrap(), (1, 3));
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        let n = 3;
        for k in 0..10 {
            assert_eq!((0..n).filter(|&i| in_shard(k, Some((i, n)))).count(), 1);
        }
        assert!(in_shard(7, None));
        assert_eq!(sanitize("a b/c"), "a_b_c");
    }
}
