//! Still-water analysis (Zamanipour et al. 2017 §3.1, Tables 1–2, Fig. 5;
//! FORMULATION §5): per frame the mean error (26) and Table 2's relative error of
//! the water's pressure head (`metrics::hydrostatic`); at the end the stability
//! checks (largest speed, each phase on its side of the still-water level, mass per
//! phase) and the centreline pressure profile against the hydrostatic column.

use super::{Measured, MetricInfo, ProfileData, ProfilePoint};
use crate::case::{build, Case};
use crate::error::{Result, SphError};
use crate::metrics::hydrostatic::{air_referenced_mean_error, centreline_profile, hydrostatic_errors, specific_volume_sum, HydrostaticColumn};
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::path::Path;

/// Scalar metrics.
pub const METRICS: &[MetricInfo] = &[
    MetricInfo {
        name: "finished",
        unit: "-",
        about: "1 when the run reached its end time, 0 when it stopped (NaN, particle lost, Δt collapse)",
    },
    MetricInfo {
        name: "t_reached",
        unit: "s",
        about: "simulated time reached",
    },
    MetricInfo {
        name: "mean_error_26",
        unit: "%",
        about: "mean error (26) of the water's pressure head, in % of the tank height, at the last frame",
    },
    MetricInfo {
        name: "relative_error",
        unit: "%",
        about: "Table 2's relative error: |Z* − Z|/Z* averaged over water particles below the still-water level, at the last frame",
    },
    MetricInfo {
        name: "relative_error_excluded",
        unit: "-",
        about: "water particles at or above the still-water level, left out of the relative error (Z* → 0 there)",
    },
    MetricInfo {
        name: "n_water",
        unit: "-",
        about: "water particles in the mean error (26); none is excluded",
    },
    MetricInfo {
        name: "air_pressure_mean",
        unit: "Pa",
        about: "mean pressure of the air particles at the last frame (hydrostatic: ρ_air g × half the air's height, a few Pa)",
    },
    MetricInfo {
        name: "mean_error_26_air_referenced",
        unit: "%",
        about: "mean error (26) against the hydrostatic column shifted by the air's mean excess pressure (the closed tank's pressure level taken from the air, not from P = 0 at the lid), at the last frame",
    },
    MetricInfo {
        name: "air_volume_change",
        unit: "-",
        about: "the air's Σ m/ρ at the last frame over that at the first, minus 1 (with the Tait EOS this fixes the air's mean pressure: −0.1 % ≈ +100 Pa)",
    },
    MetricInfo {
        name: "max_speed_end",
        unit: "m/s",
        about: "largest fluid speed at the last frame",
    },
    MetricInfo {
        name: "max_speed_water_end",
        unit: "m/s",
        about: "largest water particle speed at the last frame",
    },
    MetricInfo {
        name: "max_speed_air_end",
        unit: "m/s",
        about: "largest air particle speed at the last frame",
    },
    MetricInfo {
        name: "outside_tank",
        unit: "-",
        about: "fluid particles outside the bounding box of the initial fluid blocks (the tank's walls) at the last frame",
    },
    MetricInfo {
        name: "air_below_level",
        unit: "m",
        about: "still-water level minus the lowest air particle's height (> 0: air below the level)",
    },
    MetricInfo {
        name: "water_above_level",
        unit: "m",
        about: "highest water particle's height minus the still-water level (> 0: water above the level)",
    },
    MetricInfo {
        name: "mass_change_water",
        unit: "kg/m",
        about: "water mass at the end minus at the start",
    },
    MetricInfo {
        name: "mass_change_air",
        unit: "kg/m",
        about: "air mass at the end minus at the start",
    },
];

/// Time series.
pub const SERIES: &[MetricInfo] = &[
    MetricInfo {
        name: "mean_error_26",
        unit: "%",
        about: "mean error (26) per frame",
    },
    MetricInfo {
        name: "relative_error",
        unit: "%",
        about: "Table 2's relative error per frame",
    },
    MetricInfo {
        name: "air_pressure_mean",
        unit: "Pa",
        about: "mean pressure of the air particles per frame (hydrostatic: a few Pa; a rise offsets the whole water column)",
    },
    MetricInfo {
        name: "mean_error_26_air_referenced",
        unit: "%",
        about: "mean error (26) per frame against the column shifted by the air's mean excess pressure",
    },
    MetricInfo {
        name: "air_volume_change",
        unit: "-",
        about: "the air's Σ m/ρ per frame over that at the first frame, minus 1",
    },
];

/// Scales for bounds.
pub const SCALES: &[MetricInfo] = &[
    MetricInfo {
        name: "sqrt_g_a",
        unit: "m/s",
        about: "√(g·a), a the tank height (bottom of the water to the top of the air)",
    },
    MetricInfo {
        name: "h",
        unit: "m",
        about: "smoothing length h",
    },
    MetricInfo {
        name: "dx",
        unit: "m",
        about: "particle spacing Δx",
    },
];

/// Definitions, for the report.
pub const METHOD: &str = "For each water particle i, Z_i = p_i/(ρ_0,w g a) is its pressure head and Z*_i the hydrostatic head at its height (the air column above the still-water level included, P = 0 at the top of the air), both divided by the tank height a. Mean error (26): (1/n) Σ|Z*_i − Z_i| · 100 % over all n water particles, none excluded. Air-referenced mean error (beyond the paper): the same against Z*_i + (p̄_air − p̄*_air)/(ρ_0,w g a), p̄_air the air particles' mean pressure and p̄*_air the mean hydrostatic pressure at their heights (a closed tank's pressure level is set by its air's volume, which the discrete continuity equation does not conserve). Air volume change: Σ m/ρ of the air at a frame over that at the first frame, minus 1. Relative error (Table 2): (1/n') Σ|Z*_i − Z_i|/Z*_i · 100 % over the n' water particles below the still-water level (those at or above it are counted in `relative_error_excluded`). Values at the last frame written; a run that stopped early is measured at its last good state. The pressure profile samples fluid particles within Δx of the tank's vertical centreline.";

/// The hydrostatic column of a still-water case: level = top of the water lattice,
/// top = top of the fluid lattice, a = top − bottom of the water lattice (the
/// nominal block outlines differ where they are not multiples of Δx).
pub fn column_of(case: &Case, file: &str) -> Result<HydrostaticColumn> {
    let s = build(case, file)?;
    let level = s
        .water_top
        .ok_or_else(|| SphError::input(file, "fluid", "the hydrostatic analysis needs water"))?;
    let bottom = s.water_bottom.unwrap_or(0.0);
    let top = s.fluid_top.max(level);
    Ok(HydrostaticColumn {
        level,
        top,
        length: top - bottom,
        rho_water: s.params.phases[0].rho0,
        rho_air: s.params.phases[1].rho0,
        g: s.params.gravity,
    })
}

/// Middle of the fluid's x-extent [m].
fn centre_x(p: &Particles) -> f64 {
    let (lo, hi) = (0..p.n_fluid).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| (lo.min(p.x[i]), hi.max(p.x[i])));
    0.5 * (lo + hi)
}

/// Fluid particles outside the bounding box (x_min, x_max, z_min, z_max) [m].
fn outside_box(p: &Particles, b: (f64, f64, f64, f64)) -> usize {
    (0..p.n_fluid)
        .filter(|&i| !(p.x[i] > b.0 && p.x[i] < b.1 && p.z[i] > b.2 && p.z[i] < b.3))
        .count()
}

/// Bounding box of all fluid blocks [m].
fn fluid_box(case: &Case) -> (f64, f64, f64, f64) {
    case.fluid
        .iter()
        .map(crate::case::validate::block_bbox)
        .fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |a, b| {
            (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3))
        })
}

/// Largest speed of the fluid particles of one phase [m/s] (NaN without any).
pub fn max_speed_of(p: &Particles, phase: Phase) -> f64 {
    (0..p.n_fluid)
        .filter(|&i| p.phase[i] == phase)
        .map(|i| (p.vx[i] * p.vx[i] + p.vz[i] * p.vz[i]).sqrt())
        .fold(f64::NAN, f64::max)
}

/// Lowest air and highest water particle heights [m].
fn phase_extremes(p: &Particles) -> (f64, f64) {
    let (mut lowest_air, mut highest_water) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..p.n_fluid {
        match p.phase[i] {
            Phase::Air => lowest_air = lowest_air.min(p.z[i]),
            Phase::Water => highest_water = highest_water.max(p.z[i]),
            Phase::Wall => {}
        }
    }
    (lowest_air, highest_water)
}

fn profile(p: &Particles, col: &HydrostaticColumn, dx: f64) -> ProfileData {
    let points = centreline_profile(p, col, centre_x(p), dx)
        .into_iter()
        .map(|q| ProfilePoint {
            x: q.z,
            y: q.p,
            y_ref: q.p_hydrostatic,
            group: q.phase.name().to_string(),
        })
        .collect();
    let bottom = col.top - col.length;
    ProfileData {
        x_name: "z [m]".into(),
        y_name: "p [Pa]".into(),
        ref_name: "p_hydrostatic [Pa]".into(),
        ref_label: "hydrostatic".into(),
        selection: format!("fluid particles with |x − x_c| ≤ Δx = {dx} m, x_c the middle of the fluid"),
        points,
        ref_curve: [bottom, col.level, col.top].iter().map(|&z| [z, col.pressure(z)]).collect(),
        more_refs: Vec::new(),
    }
}

/// Mean pressure [Pa] of the particles of one phase (NaN when there are none).
pub fn mean_pressure_of(p: &Particles, ph: Phase) -> f64 {
    let (sum, n) = (0..p.n_fluid).filter(|&i| p.phase[i] == ph).fold((0.0, 0usize), |(s, n), i| (s + p.p[i], n + 1));
    if n == 0 {
        f64::NAN
    } else {
        sum / n as f64
    }
}

/// Measure one still-water run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let col = column_of(case, &dir.join("run.json").display().to_string())?;
    let mut t = Vec::with_capacity(summary.frames);
    let (mut mean, mut rel, mut p_air) = (Vec::new(), Vec::new(), Vec::new());
    let (mut mean_air_ref, mut dv_air) = (Vec::new(), Vec::new());
    let mut v_air_first = None;
    let mut last = None;
    for frame in super::frames(dir, case, summary) {
        let (tk, p) = frame?;
        let e = hydrostatic_errors(&p, &col);
        t.push(tk);
        mean.push(e.mean_error_percent);
        rel.push(e.relative_error_percent);
        p_air.push(mean_pressure_of(&p, Phase::Air));
        mean_air_ref.push(air_referenced_mean_error(&p, &col));
        let v_air = specific_volume_sum(&p, Phase::Air);
        let v0 = *v_air_first.get_or_insert(v_air);
        dv_air.push(v_air / v0 - 1.0);
        last = Some((p, e));
    }
    let (p, e) = last.ok_or_else(|| SphError::input(dir.display().to_string(), "frames", "the run wrote no frame"))?;
    let (lowest_air, highest_water) = phase_extremes(&p);
    let mass = |ph: &str| super::mass_change(summary, ph);
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("t_reached", summary.t_end),
        ("mean_error_26", e.mean_error_percent),
        ("relative_error", e.relative_error_percent),
        ("relative_error_excluded", e.excluded_above_level as f64),
        ("n_water", e.n_water as f64),
        ("air_pressure_mean", p_air.last().copied().unwrap_or(f64::NAN)),
        ("mean_error_26_air_referenced", mean_air_ref.last().copied().unwrap_or(f64::NAN)),
        ("air_volume_change", dv_air.last().copied().unwrap_or(f64::NAN)),
        ("max_speed_end", p.max_fluid_speed()),
        ("max_speed_water_end", max_speed_of(&p, Phase::Water)),
        ("max_speed_air_end", max_speed_of(&p, Phase::Air)),
        ("outside_tank", outside_box(&p, fluid_box(case)) as f64),
        ("air_below_level", col.level - lowest_air),
        ("water_above_level", highest_water - col.level),
        ("mass_change_water", mass("water")),
        ("mass_change_air", mass("air")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("sqrt_g_a", (col.g * col.length).sqrt()), ("h", summary.solver.h), ("dx", summary.solver.dx)]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    let mut series = super::Series { t, columns: BTreeMap::new() };
    series.columns.insert("mean_error_26".into(), mean);
    series.columns.insert("relative_error".into(), rel);
    series.columns.insert("air_pressure_mean".into(), p_air);
    series.columns.insert("mean_error_26_air_referenced".into(), mean_air_ref);
    series.columns.insert("air_volume_change".into(), dv_air);
    Ok(Measured {
        metrics,
        scales,
        series,
        profile: Some(profile(&p, &col, summary.solver.dx)),
        snapshots: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn metric_tables_are_consistent() {
        for m in SERIES {
            assert!(METRICS.iter().any(|n| n.name == m.name), "series {} is also an end-time metric", m.name);
        }
        let mut names: Vec<&str> = METRICS.iter().chain(SCALES).map(|m| m.name).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n, "metric and scale names are unique");
    }
    #[test]
    fn extremes_and_centre() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.45, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.9, 0.2, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.5, 0.55, 1.2, 1.0, Phase::Air);
        p.push_fluid(0.4, 0.9, 1.2, 1.0, Phase::Air);
        assert_eq!(phase_extremes(&p), (0.55, 0.45));
        p.vx[1] = 3.0;
        p.vz[1] = 4.0;
        p.vz[2] = -1.0;
        assert_eq!(max_speed_of(&p, Phase::Water), 5.0);
        assert_eq!(max_speed_of(&p, Phase::Air), 1.0);
        assert!(max_speed_of(&p, Phase::Wall).is_nan());
        assert_eq!(outside_box(&p, (0.0, 1.0, 0.0, 1.0)), 0);
        assert_eq!(outside_box(&p, (0.0, 0.5, 0.0, 1.0)), 2);
        assert!((centre_x(&p) - 0.5).abs() < 1e-12);
    }
}
