//! Pure diffusion on fixed particles (issue 6; Zamanipour et al. 2017 eqs.
//! (21)–(23), FORMULATION §4): a Gaussian of solute, w² = 4D·t_0, on a lattice, a
//! perturbed lattice or across a flat air–water interface. Measured: the
//! effective diffusivity from the growth of the second moment, M2(t) − M2(0) =
//! 4D·t in 2D; the relative L2 and the largest error against the exact 2D
//! solution C = A·t_0/(t + t_0)·exp(−r²/(4D(t + t_0))); the change of the total
//! solute Σ C_i V_i (V_i = m_i/ρ_i) over the frames; new maxima or minima.

use super::{Measured, MetricInfo, ProfileData, ProfilePoint, Series};
use crate::case::setup::initial_field;
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::metrics::gaussian::{errors, extrema, solute_and_moment, volume, DiffusingGaussian};
use crate::output::RunSummary;
use std::collections::BTreeMap;
use std::path::Path;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "d_input", unit: "m^2/s", about: "D of the water (phases.water.diffusivity), the D of the exact solution" },
    MetricInfo { name: "d_effective", unit: "m^2/s", about: "(M2(t_end) − M2(0))/(4 t_end), M2 = Σ C V r²/Σ C V about the initial centre" },
    MetricInfo { name: "d_ratio", unit: "-", about: "d_effective / d_input" },
    MetricInfo { name: "l2_error", unit: "-", about: "relative L2 error sqrt(Σ V (C − C_exact)²/Σ V C_exact²) at the last frame, against the exact 2D solution" },
    MetricInfo { name: "max_error", unit: "-", about: "largest |C − C_exact| at the last frame, divided by the initial peak A" },
    MetricInfo { name: "peak_end", unit: "kg/m^3", about: "largest C at the last frame" },
    MetricInfo { name: "peak_exact_end", unit: "kg/m^3", about: "A·t_0/(t_end + t_0), the exact 2D peak" },
    MetricInfo { name: "solute_change", unit: "-", about: "largest |Σ C V (frame) − Σ C V (t = 0)| over the frames, relative to Σ C V (t = 0)" },
    MetricInfo { name: "new_max", unit: "kg/m^3", about: "largest C over the frames minus the initial largest C, if positive (0: no new maximum)" },
    MetricInfo { name: "new_min", unit: "kg/m^3", about: "initial smallest C minus the smallest C over the frames, if positive (0: no new minimum)" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "solute_change", unit: "-", about: "(Σ C V − Σ C V at t = 0)/Σ C V at t = 0 per frame" },
    MetricInfo { name: "peak", unit: "kg/m^3", about: "largest C per frame" },
];

pub const SCALES: &[MetricInfo] = &[MetricInfo { name: "d_input", unit: "m^2/s", about: "D of the water" }];

pub const METHOD: &str = "Fixed particles (concentration.fixed_particles = true): only C is advanced. The solute's second moment M2 = Σ C_i V_i r_i²/Σ C_i V_i about the initial centre (V_i = m_i/ρ_i, m_i = ρ_0,phase Δx²) grows as 4D·t for exact 2D diffusion; d_effective = (M2(t_end) − M2(0))/(4 t_end). Errors at the last frame against C = A t_0/(t+t_0) exp(−r²/(4D(t+t_0))) with the water's D, over every fluid particle; the profile is C along the vertical line through the centre (particles within Δx/2 of it, plus the lattice jitter). Conservation and extrema over every frame. No particle is excluded.";

/// The exact solution of a case's initial field, with the water's D.
fn gaussian(case: &Case, file: &str) -> Result<DiffusingGaussian> {
    let g = initial_field(case).ok_or_else(|| SphError::input(file, "concentration.initial", "the diffusion analysis needs an initial Gaussian"))?;
    let d = case.phases.water.diffusivity;
    Ok(DiffusingGaussian { amplitude: g.amplitude, t0: g.width2 / (4.0 * d), d, cx: g.cx, cz: g.cz, rise: 0.0 })
}

/// Measure one pure-diffusion run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let g = gaussian(case, &file)?;
    let (mut t, mut change, mut peak) = (Vec::new(), Vec::new(), Vec::new());
    let (mut s0, mut m0, mut ext0) = (f64::NAN, f64::NAN, (f64::NAN, f64::NAN));
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut last = None;
    for frame in super::frames_with_masses(dir, case, summary)? {
        let (tk, p) = frame?;
        let (s, m2) = solute_and_moment(&p, (g.cx, g.cz));
        let (a, b) = extrema(&p);
        if t.is_empty() {
            (s0, m0, ext0) = (s, m2, (a, b));
        }
        lo = lo.min(a);
        hi = hi.max(b);
        t.push(tk);
        change.push((s - s0) / s0);
        peak.push(b);
        last = Some((tk, p, m2));
    }
    let (te, p, m2) = last.ok_or_else(|| SphError::input(&file, "frames", "the run wrote no frame"))?;
    let exact = |i: usize| g.exact_2d(te, p.x[i], p.z[i]);
    let (l2, emax) = errors((0..p.n_fluid).map(|i| (volume(&p, i), p.conc[i], exact(i))));
    let d_eff = (m2 - m0) / (4.0 * te);
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("d_input", g.d),
        ("d_effective", d_eff),
        ("d_ratio", d_eff / g.d),
        ("l2_error", l2),
        ("max_error", emax / g.amplitude),
        ("peak_end", extrema(&p).1),
        ("peak_exact_end", g.exact_2d(te, g.cx, g.cz)),
        ("solute_change", change.iter().fold(0.0f64, |a, c| a.max(c.abs()))),
        ("new_max", (hi - ext0.1).max(0.0)),
        ("new_min", (ext0.0 - lo).max(0.0)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("d_input".to_string(), g.d)].into_iter().collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    series.columns.insert("solute_change".into(), change);
    series.columns.insert("peak".into(), peak);
    let half_band = summary.solver.dx * (0.5 + case.numerics.lattice_jitter);
    let mut points: Vec<ProfilePoint> = (0..p.n_fluid)
        .filter(|&i| (p.x[i] - g.cx).abs() <= half_band)
        .map(|i| ProfilePoint { x: p.z[i], y: p.conc[i], y_ref: exact(i), group: p.phase[i].name().to_string() })
        .collect();
    points.sort_by(|a, b| a.x.total_cmp(&b.x));
    let (z0, z1) = (case.domain.z_min, case.domain.z_max);
    let n = REF_POINTS;
    let ref_curve = (0..=n).map(|k| z0 + (z1 - z0) * k as f64 / n as f64).map(|z| [z, g.exact_2d(te, g.cx, z)]).collect();
    let profile = ProfileData {
        x_name: "z [m]".into(),
        y_name: "C [kg/m^3]".into(),
        ref_name: "C_exact [kg/m^3]".into(),
        ref_label: format!("exact 2D, t = {te} s"),
        selection: format!("fluid particles within {half_band} m of the vertical line x = {} m through the centre", g.cx),
        points,
        ref_curve,
        more_refs: Vec::new(),
    };
    Ok(Measured { metrics, scales, series, profile: Some(profile), snapshots: Vec::new() })
}

/// Points of a drawn reference curve.
pub const REF_POINTS: usize = 200;
