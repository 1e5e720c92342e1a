//! Particle snapshots for a study's `snapshots` plots: the particle state at chosen
//! times, e.g. the dam break on a walled bed at τ = 1.60, 2.82, 5.29, 7.45
//! (Zamanipour et al. 2017, Fig. 11) or the rising bubble's C at t = 0, 0.2, 0.5 s
//! (Fig. 13). They are taken from the frames when a run is
//! measured and kept in its `result.json` (positions and the coloured value as
//! f32, enough for a picture), so the report can draw them after the frames are
//! dropped.
//!
//! A requested time is in seconds, or in the unit of one of the analysis' scales
//! (`time_scale = "tau_per_s"`: τ, so t = τ / √(2g/C)); the frame nearest to it
//! is used and its own time is recorded. A time past the end of the run (a run
//! that stopped early) yields no snapshot.

use super::analysis::measured::Snapshot;
use super::analysis::Measured;
use super::study::{PlotKind, PlotSpec, StudyFile};
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::path::Path;

/// Fields a snapshot may be coloured by: (name, label with unit).
pub const FIELDS: &[(&str, &str)] = &[
    ("phase", "phase"),
    ("p", "p [Pa]"),
    ("rho", "ρ [kg/m³]"),
    ("speed", "|v| [m/s]"),
    ("vx", "v_x [m/s]"),
    ("vz", "v_z [m/s]"),
    ("C", "C [kg/m³]"),
];

/// The field a snapshot plot colours by (default `phase`).
pub fn field_of(p: &PlotSpec) -> &str {
    p.field.as_deref().unwrap_or("phase")
}

/// Label with unit of a field name.
pub fn field_label(name: &str) -> &'static str {
    FIELDS.iter().find(|(n, _)| *n == name).map_or("value", |(_, l)| l)
}

/// Value of `field` for particle `i`; None when the particle is not drawn.
fn value(p: &Particles, i: usize, field: &str) -> Option<f64> {
    let wall = p.phase[i] == Phase::Wall;
    match field {
        "phase" => Some(p.phase[i] as usize as f64),
        _ if wall => None,
        "p" => Some(p.p[i]),
        "rho" => Some(p.rho[i]),
        "speed" => Some(p.vx[i].hypot(p.vz[i])),
        "vx" => Some(p.vx[i]),
        "vz" => Some(p.vz[i]),
        "C" => Some(p.conc[i]),
        _ => None,
    }
}

/// Seconds per unit of the plot's time axis (1 for seconds).
fn seconds_per_unit(spec: &PlotSpec, m: &Measured, file: &str) -> Result<f64> {
    match &spec.time_scale {
        None => Ok(1.0),
        Some(s) => match m.scales.get(s) {
            Some(&v) if v.is_finite() && v > 0.0 => Ok(1.0 / v),
            _ => Err(SphError::input(file, "time_scale", format!("the run has no positive scale `{s}`"))),
        },
    }
}

/// The snapshots every `snapshots` plot of `study` asks for, from the frames in `dir`.
pub fn extract(study: &StudyFile, dir: &Path, case: &Case, summary: &RunSummary, measured: &Measured) -> Result<Vec<Snapshot>> {
    let file = dir.join("run.json").display().to_string();
    let dt_out = case.time.output_interval;
    let mut out = Vec::new();
    for (k, spec) in study.plot.iter().enumerate() {
        if spec.kind != PlotKind::Snapshots || summary.frames == 0 {
            continue;
        }
        let per_unit = seconds_per_unit(spec, measured, &file)?;
        let field = field_of(spec);
        for &req in spec.times.as_deref().unwrap_or_default() {
            let t = req * per_unit;
            if t > summary.t_end + 0.5 * dt_out {
                continue;
            }
            let frame = ((t / dt_out).round().max(0.0) as usize).min(summary.frames - 1);
            let p = crate::output::frames::read_frame_csv(&dir.join(format!("frames/frame_{frame:05}.csv")))?;
            let points = (0..p.len())
                .filter_map(|i| value(&p, i, field).map(|v| [p.x[i] as f32, p.z[i] as f32, v as f32]))
                .collect();
            out.push(Snapshot {
                plot: k,
                requested: req,
                t: (frame as f64 * dt_out).min(summary.t_end),
                field: field.to_string(),
                points,
            });
        }
    }
    Ok(out)
}

/// Padding of a zoom box on each side, as a fraction of its larger side.
pub const ZOOM_PAD: f64 = 0.25;

/// The box (x_min, x_max, z_min, z_max) [m] round the air particles of `snaps`
/// (`phase` snapshots: value 1), padded by [`ZOOM_PAD`] of its larger side on each
/// side; None without any air.
pub fn air_box<'a>(snaps: impl IntoIterator<Item = &'a Snapshot>) -> Option<[f64; 4]> {
    let air = Phase::Air as usize as f32;
    let b = crate::report::scatter::bounds(snaps.into_iter().filter(|s| s.field == "phase").flat_map(|s| &s.points).filter(|q| q[2] == air))?;
    let pad = ZOOM_PAD * (b[1] - b[0]).max(b[3] - b[2]);
    Some([b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad])
}

/// The points of `points` inside the box `b` (x_min, x_max, z_min, z_max) [m].
pub fn crop(points: &[[f32; 3]], b: [f64; 4]) -> Vec<[f32; 3]> {
    points.iter().filter(|q| (b[0]..=b[1]).contains(&(q[0] as f64)) && (b[2]..=b[3]).contains(&(q[1] as f64))).copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    fn snap(field: &str, points: Vec<[f32; 3]>) -> Snapshot {
        Snapshot { plot: 0, requested: 0.0, t: 0.0, field: field.into(), points }
    }
    #[test]
    fn air_box_is_padded_round_the_air_only() {
        let water_and_air = snap("phase", vec![[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [1.2, 1.4, 1.0], [2.4, 2.4, 2.0]]);
        let later = snap("phase", vec![[1.1, 1.6, 1.0]]);
        // a C snapshot's values are not phases: its 1.0 is no air
        let c = snap("C", vec![[0.0, 2.0, 1.0]]);
        let b = air_box([&water_and_air, &later, &c]).unwrap();
        // air spans x 1.0–1.2, z 1.0–1.6: padded by 0.25 × 0.6 = 0.15
        for (got, want) in b.iter().zip([0.85, 1.35, 0.85, 1.75]) {
            assert!((got - want).abs() < 1e-6, "{b:?}");
        }
        assert_eq!(crop(&water_and_air.points, b), vec![[1.0, 1.0, 1.0], [1.2, 1.4, 1.0]]);
        assert_eq!(air_box([&snap("phase", vec![[0.0, 0.0, 0.0]])]), None, "no air, no box");
        assert_eq!(air_box([&c]), None);
    }
    #[test]
    fn values_by_field_and_walls_only_by_phase() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.2, 1000.0, 1.0, Phase::Water);
        p.vx[0] = 3.0;
        p.vz[0] = 4.0;
        p.p[0] = 5.0;
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        assert_eq!(value(&p, 0, "phase"), Some(0.0));
        assert_eq!(value(&p, 1, "phase"), Some(2.0));
        assert_eq!(value(&p, 0, "speed"), Some(5.0));
        assert_eq!(value(&p, 0, "p"), Some(5.0));
        assert_eq!(value(&p, 1, "p"), None);
        assert_eq!(value(&p, 0, "unknown"), None);
        assert_eq!(field_label("p"), "p [Pa]");
    }
}
