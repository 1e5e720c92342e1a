//! The Laplace test (FORMULATION §3; the surface-tension issue): a static
//! circular water drop of radius R in air, no gravity. After the initial
//! transient the pressure jump between the drop's centre and the far air must
//! approach σ/R (2D). Also measured: the spurious currents (largest and RMS
//! fluid speed), which vanish for an exact scheme.

use super::hydrostatic::max_speed_of;
use super::{Measured, MetricInfo, ProfileData, ProfilePoint, Series};
use crate::case::schema::{FluidPhase, Shape};
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::path::Path;

/// Water particles closer than this fraction of R to the centre are "inside".
pub const INSIDE_FRACTION: f64 = 0.5;
/// Air particles farther than R + this many h from the centre are "far air".
pub const OUTSIDE_H: f64 = 3.0;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "dp", unit: "Pa", about: "mean pressure of the water within R/2 of the centre minus that of the air beyond R + 3h, averaged over the frames of the second half of the run" },
    MetricInfo { name: "dp_exact", unit: "Pa", about: "σ/R, the 2D Laplace jump" },
    MetricInfo { name: "dp_error", unit: "-", about: "|Δp − σ/R| / (σ/R)" },
    MetricInfo { name: "max_speed_end", unit: "m/s", about: "largest fluid speed at the end (spurious currents)" },
    MetricInfo { name: "rms_speed_end", unit: "m/s", about: "RMS fluid speed at the end (spurious currents)" },
    MetricInfo { name: "max_speed_water_end", unit: "m/s", about: "largest water speed at the end" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "dp", unit: "Pa", about: "pressure jump per frame" },
    MetricInfo { name: "max_speed", unit: "m/s", about: "largest fluid speed per frame" },
];

pub const SCALES: &[MetricInfo] = &[
    MetricInfo { name: "sigma_over_r", unit: "Pa", about: "σ/R" },
    MetricInfo { name: "h", unit: "m", about: "smoothing length h" },
];

pub const METHOD: &str = "Δp = mean p of the water particles within R/2 of the drop's centre minus mean p of the air particles farther than R + 3h; compared with σ/R (2D Laplace law). Spurious currents: the largest and the RMS speed over all fluid particles. Δp is averaged over the frames with t ≥ t_end/2 (the jump rings acoustically after the start); speeds at the last frame; the series gives Δp per frame.";

/// The drop: the first water circle of the case.
fn drop_of(case: &Case, file: &str) -> Result<(f64, f64, f64)> {
    case.fluid
        .iter()
        .find(|b| b.phase == FluidPhase::Water && b.shape == Shape::Circle)
        .map(|b| (b.cx.unwrap_or(0.0), b.cz.unwrap_or(0.0), b.r.unwrap_or(0.0)))
        .ok_or_else(|| SphError::input(file, "fluid", "the Laplace analysis needs a water circle"))
}

/// (Δp [Pa], number inside, number far) of one state.
pub fn pressure_jump(p: &Particles, centre: (f64, f64), r: f64, h: f64) -> (f64, usize, usize) {
    let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0usize, 0.0, 0usize);
    for i in 0..p.n_fluid {
        let d = (p.x[i] - centre.0).hypot(p.z[i] - centre.1);
        match p.phase[i] {
            Phase::Water if d < INSIDE_FRACTION * r => {
                pin += p.p[i];
                nin += 1;
            }
            Phase::Air if d > r + OUTSIDE_H * h => {
                pout += p.p[i];
                nout += 1;
            }
            _ => {}
        }
    }
    (pin / nin as f64 - pout / nout as f64, nin, nout)
}

/// Measure one Laplace run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let (cx, cz, r) = drop_of(case, &file)?;
    let sigma = summary.solver.surface_tension.sigma;
    let h = summary.solver.h;
    let exact = sigma / r;
    let (mut t, mut dps, mut vmax) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    for frame in super::frames(dir, case, summary) {
        let (tk, p) = frame?;
        t.push(tk);
        dps.push(pressure_jump(&p, (cx, cz), r, h).0);
        vmax.push(p.max_fluid_speed());
        last = Some(p);
    }
    let p = last.ok_or_else(|| SphError::input(&file, "frames", "the run wrote no frame"))?;
    // Δp averaged over the frames of the run's second half (the jump rings
    // acoustically after the start; the average is the settled value)
    let half = 0.5 * summary.t_end;
    let late: Vec<f64> = t.iter().zip(&dps).filter(|(tk, _)| **tk >= half).map(|(_, d)| *d).collect();
    let dp = if late.is_empty() { f64::NAN } else { late.iter().sum::<f64>() / late.len() as f64 };
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("dp", dp),
        ("dp_exact", exact),
        ("dp_error", (dp - exact).abs() / exact),
        ("max_speed_end", p.max_fluid_speed()),
        ("rms_speed_end", super::rms_speed(&p, |_| true)),
        ("max_speed_water_end", max_speed_of(&p, Phase::Water)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("sigma_over_r", exact), ("h", h)].into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    series.columns.insert("dp".into(), dps);
    series.columns.insert("max_speed".into(), vmax);
    let dx = summary.solver.dx;
    let far = (0..p.n_fluid).map(|i| (p.x[i] - cx).hypot(p.z[i] - cz)).fold(0.0, f64::max);
    let points = (0..p.n_fluid)
        .filter(|&i| (p.z[i] - cz).abs() <= dx)
        .map(|i| {
            let d = (p.x[i] - cx).hypot(p.z[i] - cz);
            ProfilePoint { x: d, y: p.p[i], y_ref: if d < r { exact } else { 0.0 }, group: p.phase[i].name().to_string() }
        })
        .collect();
    let profile = ProfileData {
        x_name: "r [m]".into(),
        y_name: "p [Pa]".into(),
        ref_name: "p_laplace [Pa]".into(),
        ref_label: "σ/R inside, 0 outside".into(),
        selection: format!("fluid particles within Δx = {dx} m of the horizontal line through the drop's centre, by distance from the centre"),
        points,
        ref_curve: vec![[0.0, exact], [r, exact], [r, 0.0], [far, 0.0]],
        more_refs: Vec::new(),
    };
    Ok(Measured { metrics, scales, series, profile: Some(profile), snapshots: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn jump_of_a_hand_made_state() {
        let mut p = Particles::default();
        p.push_fluid(0.0, 0.0, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.01, 0.0, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.049, 0.0, 1000.0, 1.0, Phase::Water); // interface band: ignored
        p.push_fluid(0.2, 0.0, 1.2, 1.0, Phase::Air);
        p.p = vec![2.0, 3.0, 100.0, 0.5];
        let (dp, nin, nout) = pressure_jump(&p, (0.0, 0.0), 0.05, 0.003);
        assert_eq!((nin, nout), (2, 1));
        assert!((dp - 2.0).abs() < 1e-12);
        p.vx = vec![0.0, 0.0, 0.0, 2.0];
        assert!((crate::verify::analysis::rms_speed(&p, |_| true) - 1.0).abs() < 1e-12);
    }
}
