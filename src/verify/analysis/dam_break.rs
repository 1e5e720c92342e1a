//! Dam break (FORMULATION §5; Zamanipour et al. 2017 eqs. 27–29): the surge front
//! X = x_front/C along the floor and the residual column height Z = z/D at the
//! back wall, against τ = t·√(2g/C), from the particle state of every frame.
//!
//! - x_front: the largest x of the water particles within `BAND_DX`·Δx above the
//!   floor, plus Δx/2 (a particle's half extent), measured from the back wall;
//! - z (height): the largest z of the water particles within `BAND_DX`·Δx of the
//!   back wall, plus Δx/2, measured from the floor;
//! - C, D, the floor and the back wall are the first water rectangle's width,
//!   height, bottom and left side;
//! - the wall pressure (walled bed): the pressure at a probe `PROBE_HEIGHT_C`·C
//!   above the floor and `PROBE_INSET_DX`·Δx in front of the downstream wall (the
//!   nearest vertical wall segment beyond the column), interpolated from the fluid
//!   particles (both phases) with the kernel's Shepard-normalised weights
//!   p = Σ_j p_j W_j / Σ_j W_j (particle volumes taken equal);
//! - particles through a wall: water particles outside the box spanned by the
//!   wall vertices (or behind the back wall / below the floor when there is none).

use super::hydrostatic::max_speed_of;
use crate::metrics::wall_load::lowest_water_height;
use super::{Measured, MetricInfo, Series};
use crate::case::schema::{FluidPhase, Shape};
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::output::RunSummary;
use crate::kernel::Wendland;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::path::Path;

/// Width of the band above the floor (front) and beside the back wall (height), in Δx.
pub const BAND_DX: f64 = 3.0;
/// Height of the wall-pressure probe above the floor, in C (the dam-break issue: 0.2C).
pub const PROBE_HEIGHT_C: f64 = 0.2;
/// Distance of the probe in front of the downstream wall, in Δx (the first row of
/// fluid particles a repulsive wall holds off).
pub const PROBE_INSET_DX: f64 = 1.0;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "tau_reached", unit: "-", about: "τ = t√(2g/C) at the end of the run" },
    MetricInfo { name: "front_end", unit: "-", about: "X = x_front/C at the end" },
    MetricInfo { name: "height_end", unit: "-", about: "Z = z/D at the end" },
    MetricInfo { name: "water_behind_walls", unit: "-", about: "water particles outside the walls' box (behind a wall, below the floor, above the lid) at the end" },
    MetricInfo { name: "tau_impact", unit: "-", about: "first τ at which the front reaches the downstream wall's probe column (NaN: never, or no wall)" },
    MetricInfo { name: "wall_pressure_max", unit: "Pa", about: "largest pressure at the downstream-wall probe over the run (NaN: no wall)" },
    MetricInfo { name: "wall_pressure_max_nd", unit: "-", about: "wall_pressure_max / (ρ_0,w g D)" },
    MetricInfo { name: "tau_wall_pressure_max", unit: "-", about: "τ of the largest probe pressure" },
    MetricInfo { name: "floor_gap_rise_max", unit: "Δx", about: "largest rise of the lowest water particle above its initial height over the run (series floor_gap), in Δx: the walls' lift-off" },
    MetricInfo { name: "max_speed_water_end", unit: "m/s", about: "largest water speed at the end" },
    MetricInfo { name: "mass_change_water", unit: "kg/m", about: "water mass at the end minus at the start" },
    MetricInfo { name: "mass_change_air", unit: "kg/m", about: "air mass at the end minus at the start" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "front", unit: "-", about: "surge front X = x_front/C per frame" },
    MetricInfo { name: "front_xmax", unit: "-", about: "X = (x_max − x_wall)/C per frame, x_max the furthest water particle at any height, no half extent (how the peers' fronts in reference_data/ are measured)" },
    MetricInfo { name: "height", unit: "-", about: "residual column height Z = z/D per frame" },
    MetricInfo { name: "floor_gap", unit: "Δx", about: "height of the lowest water particle above the floor per frame, in Δx" },
    MetricInfo { name: "wall_pressure", unit: "Pa", about: "pressure at the downstream-wall probe per frame (NaN: no wall)" },
    MetricInfo { name: "wall_pressure_nd", unit: "-", about: "wall_pressure / (ρ_0,w g D) per frame" },
];

pub const SCALES: &[MetricInfo] = &[
    MetricInfo { name: "tau_per_s", unit: "1/s", about: "√(2g/C): τ = t·√(2g/C)" },
    MetricInfo { name: "h", unit: "m", about: "smoothing length h" },
    MetricInfo { name: "rho_g_d", unit: "Pa", about: "ρ_0,w g D: the wall-pressure scale" },
];

pub const METHOD: &str = "Surge front X = (x_front − x_wall)/C, x_front the largest x of the water particles within 3Δx above the floor plus Δx/2 (`front_xmax`: the largest x of any water particle, no half extent, as the peers' fronts are measured); x_wall the back wall (a vertical wall at most Δx behind the column, else the column's left side); residual height Z = (z_top − z_floor)/D, z_top the largest z of the water particles within 3Δx of the back wall plus Δx/2; C and D the initial column's width and height; τ = t√(2g/C) (eqs. 27–29). Wall pressure (walled bed): at a probe 0.2C above the floor and Δx in front of the downstream wall, p = Σ_j p_j W(r_j, h) / Σ_j W(r_j, h) over the fluid particles of both phases; made dimensionless by ρ_0,w g D. Particles through a wall: water outside the box of the wall vertices. Lift-off: the largest rise over the run of the lowest water particle's height above the floor, in Δx. Errors against the experiments are the mean absolute (L1) and RMS (L2) differences of X at the experiment's τ points inside the run's span (our curve linearly interpolated between frames); a reference curve with a time shift (`x_shift`, the experiment's release delay) is compared with the run at the shifted time and its label states the shift, the others with none.";

/// The water column: (x_wall, z_floor, C, D). The back wall is a vertical wall
/// segment at most Δx behind the rectangle's left side (the nearest one; the
/// rectangle's left side when there is none), so that a lattice set back from the
/// wall (SPHysics2D's Case 1) is measured from the wall: C = right side − x_wall.
fn column_of(case: &Case, file: &str) -> Result<(f64, f64, f64, f64)> {
    let dx = case.numerics.dx;
    case.fluid
        .iter()
        .find(|b| b.phase == FluidPhase::Water && b.shape == Shape::Rectangle)
        .map(|b| {
            let (x0, x1, z0, z1) = crate::case::validate::block_bbox(b);
            let xw = case
                .wall
                .iter()
                .flat_map(|w| w.points.windows(2))
                .filter(|s| s[0][0] == s[1][0] && s[0][0] <= x0 && s[0][0] >= x0 - dx)
                .map(|s| s[0][0])
                .max_by(f64::total_cmp)
                .unwrap_or(x0);
            (xw, z0, x1 - xw, z1 - z0)
        })
        .ok_or_else(|| SphError::input(file, "fluid", "the dam-break analysis needs a water rectangle"))
}

/// The downstream wall: the smallest x of a vertical wall segment (both ends at
/// the same x) lying beyond the column's face by more than Δx; None without one.
fn downstream_wall(case: &Case, col: (f64, f64, f64, f64), dx: f64) -> Option<f64> {
    let face = col.0 + col.2;
    case.wall
        .iter()
        .flat_map(|w| w.points.windows(2))
        .filter(|s| s[0][0] == s[1][0] && s[0][0] > face + dx)
        .map(|s| s[0][0])
        .min_by(f64::total_cmp)
}

/// (x_min, x_max, z_min, z_max) of the wall vertices; the column's back wall and
/// floor (open above and beyond) without walls.
fn tank_box(case: &Case, col: (f64, f64, f64, f64)) -> (f64, f64, f64, f64) {
    let pts: Vec<[f64; 2]> = case.wall.iter().flat_map(|w| w.points.iter().copied()).collect();
    if pts.is_empty() {
        return (col.0, f64::INFINITY, col.1, f64::INFINITY);
    }
    pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |b, q| {
        (b.0.min(q[0]), b.1.max(q[0]), b.2.min(q[1]), b.3.max(q[1]))
    })
}

/// Shepard-normalised kernel interpolation of the pressure at (x, z) from the
/// fluid particles; NaN when none is within the kernel's support.
pub fn probe_pressure(p: &Particles, x: f64, z: f64, h: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        let w = Wendland::w((p.x[i] - x).hypot(p.z[i] - z), h);
        num += w * p.p[i];
        den += w;
    }
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}

/// X = (x_max − x_wall)/C of the furthest water particle, at any height, without a
/// half extent: the peers' measure (reference_data/'s SPHysics2D and PySPH fronts).
pub fn furthest_water(p: &Particles, col: (f64, f64, f64, f64)) -> f64 {
    let x = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Water).map(|i| p.x[i]).fold(f64::NEG_INFINITY, f64::max);
    (x - col.0) / col.2
}

/// (X, Z) of one state.
pub fn front_and_height(p: &Particles, col: (f64, f64, f64, f64), dx: f64) -> (f64, f64) {
    let (xw, zf, c, d) = col;
    let band = BAND_DX * dx;
    let (mut xf, mut zt) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..p.n_fluid {
        if p.phase[i] != Phase::Water {
            continue;
        }
        if p.z[i] < zf + band {
            xf = xf.max(p.x[i]);
        }
        if p.x[i] < xw + band {
            zt = zt.max(p.z[i]);
        }
    }
    ((xf + 0.5 * dx - xw) / c, (zt + 0.5 * dx - zf) / d)
}

/// Measure one dam-break run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let col = column_of(case, &file)?;
    let dx = summary.solver.dx;
    let h = summary.solver.h;
    let tau_per_s = (2.0 * summary.solver.gravity / col.2).sqrt();
    let p_scale = summary.solver.phases[Phase::Water.fluid_index()].rho0 * summary.solver.gravity * col.3;
    let wall = downstream_wall(case, col, dx);
    let probe = wall.map(|xw| (xw - PROBE_INSET_DX * dx, col.1 + PROBE_HEIGHT_C * col.2));
    let (mut t, mut xs, mut zs, mut pw) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut xmax, mut gap) = (Vec::new(), Vec::new());
    let mut last = None;
    for frame in super::frames(dir, case, summary) {
        let (tk, p) = frame?;
        t.push(tk);
        let (x, z) = front_and_height(&p, col, dx);
        xs.push(x);
        zs.push(z);
        xmax.push(furthest_water(&p, col));
        gap.push(lowest_water_height(&p, col.1) / dx);
        pw.push(probe.map_or(f64::NAN, |(px, pz)| probe_pressure(&p, px, pz, h)));
        last = Some(p);
    }
    let p = last.ok_or_else(|| SphError::input(&file, "frames", "the run wrote no frame"))?;
    let bx = tank_box(case, col);
    let behind = (0..p.n_fluid)
        .filter(|&i| p.phase[i] == Phase::Water && (p.x[i] < bx.0 || p.x[i] > bx.1 || p.z[i] < bx.2 || p.z[i] > bx.3))
        .count();
    let impact = probe.and_then(|(px, _)| {
        let reach = (px - col.0) / col.2;
        t.iter().zip(&xs).find(|(_, &x)| x >= reach).map(|(tk, _)| tk * tau_per_s)
    });
    let peak = pw.iter().enumerate().filter(|(_, v)| v.is_finite()).max_by(|a, b| a.1.total_cmp(b.1));
    let mass = |ph: &str| super::mass_change(summary, ph);
    let rise_max = gap.first().map_or(f64::NAN, |g0| gap.iter().fold(f64::NEG_INFINITY, |m, g| m.max(g - g0)));
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("tau_reached", summary.t_end * tau_per_s),
        ("front_end", *xs.last().unwrap_or(&f64::NAN)),
        ("height_end", *zs.last().unwrap_or(&f64::NAN)),
        ("water_behind_walls", behind as f64),
        ("tau_impact", impact.unwrap_or(f64::NAN)),
        ("wall_pressure_max", peak.map_or(f64::NAN, |(_, v)| *v)),
        ("wall_pressure_max_nd", peak.map_or(f64::NAN, |(_, v)| v / p_scale)),
        ("tau_wall_pressure_max", peak.map_or(f64::NAN, |(k, _)| t[k] * tau_per_s)),
        ("floor_gap_rise_max", rise_max),
        ("max_speed_water_end", max_speed_of(&p, Phase::Water)),
        ("mass_change_water", mass("water")),
        ("mass_change_air", mass("air")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("tau_per_s", tau_per_s), ("h", summary.solver.h), ("rho_g_d", p_scale)]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    series.columns.insert("front".into(), xs);
    series.columns.insert("front_xmax".into(), xmax);
    series.columns.insert("floor_gap".into(), gap);
    series.columns.insert("height".into(), zs);
    series.columns.insert("wall_pressure_nd".into(), pw.iter().map(|v| v / p_scale).collect());
    series.columns.insert("wall_pressure".into(), pw);
    Ok(Measured { metrics, scales, series, profile: None, snapshots: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn front_and_height_of_a_hand_made_state() {
        let dx = 0.01;
        let mut p = Particles::default();
        p.push_fluid(0.005, 0.285, 1000.0, 0.1, Phase::Water); // top of the column at the wall
        p.push_fluid(0.300, 0.015, 1000.0, 0.1, Phase::Water); // front on the floor
        p.push_fluid(0.500, 0.200, 1000.0, 0.1, Phase::Water); // a splash: not on the floor
        p.push_fluid(0.700, 0.005, 1.2, 0.1, Phase::Air); // air: ignored
        let (x, z) = front_and_height(&p, (0.0, 0.0, 0.146, 0.292), dx);
        assert!((x - 0.305 / 0.146).abs() < 1e-12);
        assert!((z - 0.29 / 0.292).abs() < 1e-12);
    }
    #[test]
    fn probe_interpolates_a_uniform_pressure_exactly_and_is_nan_far_away() {
        let mut p = Particles::default();
        for k in 0..25 {
            p.push_fluid((k % 5) as f64 * 0.01, (k / 5) as f64 * 0.01, 1000.0, 0.1, Phase::Water);
            p.p[k] = 1234.5;
        }
        assert!((probe_pressure(&p, 0.02, 0.02, 0.013) - 1234.5).abs() < 1e-9);
        assert!(probe_pressure(&p, 1.0, 1.0, 0.013).is_nan());
    }
}
