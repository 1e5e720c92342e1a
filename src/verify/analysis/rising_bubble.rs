//! The rising bubble with concentration (Zamanipour et al. 2017 §3, Figs. 13–16;
//! FORMULATION §5): an air bubble of radius r rises through a tank of water; the
//! solute starts as eq. (30), C = exp(−|r − r_0|²/(4D t_0)), t_0 = 1 s. Measured
//! along the vertical centreline x = x_0 at the frames nearest t = 0, 0.2, 0.5 s
//! and at the last frame: C against the paper's analytical (31),
//! C = c_0/√(t + t_0)·exp(−((x − x_0)² + (z − z_0 − Vt)²)/(4D(t + t_0))), and
//! against the exact 2D decay t_0/(t + t_0) of the same Gaussian (same moving
//! centre), with V the rise velocity (32) V = ½√(g r (ρ_l − ρ_g)/ρ_l); the peak
//! and its height; the bubble's centroid rise velocity against (32), with r and
//! with the radius of curvature of the bubble's front (`metrics::bubble_front`)
//! for the cap's radius the formula is written in; the total
//! solute Σ C_i V_i over time; the solute's centroid and spreads against the rigid
//! translation (31) assumes (its centroid above the air's, σ_x, σ_z against
//! √(2D(t + t_0))) and both forms re-centred on that centroid, which parts the
//! error of the centre from that of the shape; the field C at those times is drawn by the study's
//! `snapshots` plot
//! (Fig. 13).

use super::{Measured, MetricInfo, ProfileData, ProfilePoint, RefCurve, Series};
use crate::case::schema::{FluidPhase, Shape};
use crate::case::setup::initial_field;
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::metrics::bubble_front;
use crate::metrics::gaussian::{errors, extrema, rise_velocity_32, solute_moments, DiffusingGaussian};
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::path::Path;

/// Times of the centreline profiles [s] (Figs. 14–16); the study's `snapshots` plot draws C at the same times (Fig. 13).
pub const PROFILE_TIMES: [f64; 3] = [0.0, 0.2, 0.5];
/// Points of a drawn analytical curve.
const REF_POINTS: usize = 200;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "d_input", unit: "m^2/s", about: "D (phases.water.diffusivity)" },
    MetricInfo { name: "r_bubble", unit: "m", about: "bubble radius r" },
    MetricInfo { name: "peak_end", unit: "kg/m^3", about: "largest C on the centreline at the last frame" },
    MetricInfo { name: "peak_z_end", unit: "m", about: "height of that peak" },
    MetricInfo { name: "peak_31_end", unit: "kg/m^3", about: "peak of (31), c_0/√(t+t_0)" },
    MetricInfo { name: "peak_exact_end", unit: "kg/m^3", about: "peak of the exact 2D decay, t_0/(t+t_0)" },
    MetricInfo { name: "peak_z_31_end", unit: "m", about: "z_0 + V t, where (31) puts the peak" },
    MetricInfo { name: "l2_31", unit: "-", about: "relative L2 error of the centreline C against (31) at the last frame" },
    MetricInfo { name: "max_31", unit: "-", about: "largest |C − C_31| on the centreline at the last frame, over the initial peak" },
    MetricInfo { name: "l2_exact", unit: "-", about: "relative L2 error of the centreline C against the exact 2D decay at the last frame" },
    MetricInfo { name: "max_exact", unit: "-", about: "largest |C − C_exact| on the centreline at the last frame, over the initial peak" },
    MetricInfo { name: "rise_velocity", unit: "m/s", about: "rise of the air's centroid over the last output interval, divided by it" },
    MetricInfo { name: "rise_velocity_mean", unit: "m/s", about: "rise of the air's centroid from t = 0 to the end, divided by the end time" },
    MetricInfo { name: "rise_velocity_32", unit: "m/s", about: "V = ½√(g r (ρ_l − ρ_g)/ρ_l), eq. (32)" },
    MetricInfo { name: "rise_ratio", unit: "-", about: "rise_velocity / rise_velocity_32" },
    MetricInfo { name: "nose_radius", unit: "m", about: "radius of curvature R of the bubble's front at the last frame (circle fitted to the nose)" },
    MetricInfo { name: "nose_radius_ratio", unit: "-", about: "R / r" },
    MetricInfo { name: "nose_radius_t0_ratio", unit: "-", about: "the nose's R on the initial lattice circle over r (1 for an exact estimate)" },
    MetricInfo { name: "nose_points", unit: "-", about: "front points the nose's circle was fitted through" },
    MetricInfo { name: "rise_velocity_32_nose", unit: "m/s", about: "(32) with the measured R for r, ½√(g R (ρ_l − ρ_g)/ρ_l)" },
    MetricInfo { name: "rise_ratio_nose", unit: "-", about: "rise_velocity / rise_velocity_32_nose" },
    MetricInfo { name: "solute_change", unit: "-", about: "largest |Σ C V − Σ C V(0)|/Σ C V(0) over the frames (walls carry no flux)" },
    MetricInfo { name: "solute_z_end", unit: "m", about: "height of the solute's centroid Σ C V z/Σ C V at the last frame" },
    MetricInfo { name: "solute_lead_end", unit: "m", about: "the solute's centroid above the air's at the last frame (0 for the rigid translation (31) assumes)" },
    MetricInfo { name: "solute_spread_x_end", unit: "m", about: "the solute's horizontal spread σ_x (C V-weighted standard deviation) at the last frame" },
    MetricInfo { name: "solute_spread_z_end", unit: "m", about: "the solute's vertical spread σ_z at the last frame" },
    MetricInfo { name: "spread_ref_end", unit: "m", about: "σ of a Gaussian diffusing as (31) or the exact 2D decay, √(2D(t + t_0)), at the last frame" },
    MetricInfo { name: "l2_31_recentred", unit: "-", about: "l2_31 with (31)'s centre moved to the solute's measured centroid (the error of the shape and decay alone)" },
    MetricInfo { name: "l2_exact_recentred", unit: "-", about: "l2_exact with the centre moved to the solute's measured centroid" },
    MetricInfo { name: "new_max", unit: "kg/m^3", about: "largest C over the frames minus the initial largest, if positive" },
    MetricInfo { name: "new_min", unit: "kg/m^3", about: "initial smallest C minus the smallest over the frames, if positive" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "solute_change", unit: "-", about: "(Σ C V − Σ C V(0))/Σ C V(0) per frame" },
    MetricInfo { name: "centroid_z", unit: "m", about: "height of the air's centroid per frame" },
    MetricInfo { name: "peak", unit: "kg/m^3", about: "largest C anywhere per frame" },
    MetricInfo { name: "nose_radius", unit: "m", about: "radius of curvature of the bubble's front per frame" },
    MetricInfo { name: "solute_z", unit: "m", about: "height of the solute's centroid per frame" },
    MetricInfo { name: "solute_spread_x", unit: "m", about: "the solute's horizontal spread σ_x per frame" },
    MetricInfo { name: "solute_spread_z", unit: "m", about: "the solute's vertical spread σ_z per frame" },
];

pub const SCALES: &[MetricInfo] = &[MetricInfo { name: "rise_velocity_32", unit: "m/s", about: "V of eq. (32)" }];

pub const METHOD: &str = "Centreline: fluid particles within Δx of the vertical line x = x_0 through the bubble's starting centre. The analytical forms use the water's D, t_0 = 1 s, c_0 = A√t_0 and a centre rising at V of (32): (31) decays as 1/√(t+t_0) (the 1D rate, as printed), the exact 2D solution of pure diffusion as t_0/(t+t_0); both are shown. Errors are relative L2 (Σ (C − C_ref)²/Σ C_ref² over the centreline particles) and the largest |C − C_ref| over the initial peak, at the last frame. Rise velocity: the air particles' mean height, differenced over the last output interval (and over the whole run). Σ C V with V = m/ρ (the set-up's masses) over every frame. The solute's centroid (x̄, z̄) = Σ C V (x, z)/Σ C V and spreads σ_x, σ_z (C V-weighted standard deviations about it) over all fluid particles; (31) carries the Gaussian rigidly, so its centroid rises with the bubble's and σ_x = σ_z = √(2D(t+t_0)); the re-centred errors evaluate both forms about the measured (x̄, z̄) instead of (x_0, z_0 + Vt), which leaves the error of the shape and decay. Nose radius R: the front is the ½ level of the kernel-smoothed colour function (1 air, 0 water) on vertical lines every Δx/2, scanned down from above the highest air particle; a least-squares circle is fitted to the front within 0.8 of the bubble's half-width of its axis (its mean x; within 53° of the top of a circle), and its value on the initial lattice circle over r is the estimator's error, and (32) is evaluated with R for r (the cap-bubble form V = ½√(g R Δρ/ρ_l) is written in the radius of curvature of the front, which need not be the initial r). Profiles and particle snapshots of C at the frames nearest t = 0, 0.2, 0.5 s.";

/// The bubble: the first air circle of the case (centre, radius [m]).
fn bubble_of(case: &Case, file: &str) -> Result<(f64, f64, f64)> {
    case.fluid
        .iter()
        .find(|b| b.phase == FluidPhase::Air && b.shape == Shape::Circle)
        .map(|b| (b.cx.unwrap_or(0.0), b.cz.unwrap_or(0.0), b.r.unwrap_or(0.0)))
        .ok_or_else(|| SphError::input(file, "fluid", "the rising-bubble analysis needs an air circle"))
}

fn centroid_z(p: &Particles) -> f64 {
    let air: Vec<f64> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Air).map(|i| p.z[i]).collect();
    air.iter().sum::<f64>() / air.len() as f64
}

/// Centreline particles (index), sorted by height.
fn centreline(p: &Particles, x0: f64, dx: f64) -> Vec<usize> {
    let mut v: Vec<usize> = (0..p.n_fluid).filter(|&i| (p.x[i] - x0).abs() <= dx).collect();
    v.sort_by(|&a, &b| p.z[a].total_cmp(&p.z[b]));
    v
}

/// What one frame contributes: profile points at the profile times.
struct Samples {
    points: Vec<ProfilePoint>,
    times: Vec<f64>,
}

/// Measure one rising-bubble run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let (x0, _, r) = bubble_of(case, &file)?;
    let g0 = initial_field(case).ok_or_else(|| SphError::input(&file, "concentration.initial", "the rising-bubble analysis needs an initial Gaussian"))?;
    let sp = &summary.solver.phases;
    let dx = summary.solver.dx;
    let v32 = rise_velocity_32(summary.solver.gravity, r, sp[0].rho0, sp[1].rho0);
    let d = case.phases.water.diffusivity;
    let g = DiffusingGaussian { amplitude: g0.amplitude, t0: g0.width2 / (4.0 * d), d, cx: g0.cx, cz: g0.cz, rise: v32 };
    let half = 0.5 * case.time.output_interval;
    let (mut t, mut change, mut cz, mut peak, mut nose_r) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut moments = Vec::new();
    let mut s = Samples { points: Vec::new(), times: Vec::new() };
    let (mut s0, mut ext0, mut lo, mut hi) = (f64::NAN, (f64::NAN, f64::NAN), f64::INFINITY, f64::NEG_INFINITY);
    let mut last = None;
    for frame in super::frames_with_masses(dir, case, summary)? {
        let (tk, p) = frame?;
        let m = solute_moments(&p);
        let sol = m.total;
        let (a, b) = extrema(&p);
        if t.is_empty() {
            (s0, ext0) = (sol, (a, b));
        }
        (lo, hi) = (lo.min(a), hi.max(b));
        t.push(tk);
        change.push((sol - s0) / s0);
        cz.push(centroid_z(&p));
        peak.push(b);
        moments.push(m);
        let nose = bubble_front::nose(&p, dx);
        nose_r.push(nose.map_or(f64::NAN, |n| n.circle.r));
        if PROFILE_TIMES.iter().any(|&pt| (tk - pt).abs() < half) {
            for i in centreline(&p, x0, dx) {
                s.points.push(ProfilePoint { x: p.z[i], y: p.conc[i], y_ref: g.paper_31(tk, x0, p.z[i]), group: format!("t = {tk:.3} s") });
            }
            s.times.push(tk);
        }
        last = Some((tk, p, nose, m));
    }
    let (te, p, nose, m_end) = last.ok_or_else(|| SphError::input(&file, "frames", "the run wrote no frame"))?;
    let line = centreline(&p, x0, dx);
    let sample = |f: &dyn Fn(usize) -> f64| errors(line.iter().map(|&i| (1.0, p.conc[i], f(i))));
    let (l2_31, max_31) = sample(&|i| g.paper_31(te, p.x[i], p.z[i]));
    let (l2_ex, max_ex) = sample(&|i| g.exact_2d(te, p.x[i], p.z[i]));
    let g_here = DiffusingGaussian { cx: m_end.x, cz: m_end.z, rise: 0.0, ..g };
    let (l2_31_rc, _) = sample(&|i| g_here.paper_31(te, p.x[i], p.z[i]));
    let (l2_ex_rc, _) = sample(&|i| g_here.exact_2d(te, p.x[i], p.z[i]));
    let top = line.iter().copied().max_by(|&a, &b| p.conc[a].total_cmp(&p.conc[b]));
    let n = cz.len();
    let rise = if n >= 2 { (cz[n - 1] - cz[n - 2]) / (t[n - 1] - t[n - 2]) } else { f64::NAN };
    let rise_mean = if n >= 2 { (cz[n - 1] - cz[0]) / (t[n - 1] - t[0]) } else { f64::NAN };
    let radius = nose.map_or(f64::NAN, |n| n.circle.r);
    let v32_nose = rise_velocity_32(summary.solver.gravity, radius, sp[0].rho0, sp[1].rho0);
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("d_input", d),
        ("r_bubble", r),
        ("peak_end", top.map_or(f64::NAN, |i| p.conc[i])),
        ("peak_z_end", top.map_or(f64::NAN, |i| p.z[i])),
        ("peak_31_end", g.paper_31(te, g.cx, g.cz + v32 * te)),
        ("peak_exact_end", g.exact_2d(te, g.cx, g.cz + v32 * te)),
        ("peak_z_31_end", g.cz + v32 * te),
        ("l2_31", l2_31),
        ("max_31", max_31 / g.amplitude),
        ("l2_exact", l2_ex),
        ("max_exact", max_ex / g.amplitude),
        ("rise_velocity", rise),
        ("rise_velocity_mean", rise_mean),
        ("rise_velocity_32", v32),
        ("rise_ratio", rise / v32),
        ("nose_radius", radius),
        ("nose_radius_ratio", radius / r),
        ("nose_radius_t0_ratio", nose_r.first().map_or(f64::NAN, |r0| r0 / r)),
        ("nose_points", nose.map_or(0.0, |n| n.points as f64)),
        ("rise_velocity_32_nose", v32_nose),
        ("rise_ratio_nose", rise / v32_nose),
        ("solute_change", change.iter().fold(0.0f64, |a, c| a.max(c.abs()))),
        ("solute_z_end", m_end.z),
        ("solute_lead_end", m_end.z - cz[n - 1]),
        ("solute_spread_x_end", m_end.spread_x),
        ("solute_spread_z_end", m_end.spread_z),
        ("spread_ref_end", (2.0 * d * (te + g.t0)).sqrt()),
        ("l2_31_recentred", l2_31_rc),
        ("l2_exact_recentred", l2_ex_rc),
        ("new_max", (hi - ext0.1).max(0.0)),
        ("new_min", (ext0.0 - lo).max(0.0)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("rise_velocity_32".to_string(), v32)].into_iter().collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    series.columns.insert("solute_change".into(), change);
    series.columns.insert("centroid_z".into(), cz);
    series.columns.insert("peak".into(), peak);
    series.columns.insert("nose_radius".into(), nose_r);
    series.columns.insert("solute_z".into(), moments.iter().map(|m| m.z).collect());
    series.columns.insert("solute_spread_x".into(), moments.iter().map(|m| m.spread_x).collect());
    series.columns.insert("solute_spread_z".into(), moments.iter().map(|m| m.spread_z).collect());
    let (za, zb) = (case.domain.z_min.max(0.0), case.domain.z_max);
    let curve = |f: &dyn Fn(f64) -> f64| (0..=REF_POINTS).map(|k| za + (zb - za) * k as f64 / REF_POINTS as f64).map(|z| [z, f(z)]).collect::<Vec<_>>();
    let mut more_refs = Vec::new();
    for &tk in &s.times {
        if tk != te {
            more_refs.push(RefCurve { label: format!("(31), t = {tk:.3} s"), points: curve(&|z| g.paper_31(tk, x0, z)) });
        }
        more_refs.push(RefCurve { label: format!("exact 2D decay, t = {tk:.3} s"), points: curve(&|z| g.exact_2d(tk, x0, z)) });
    }
    let profile = ProfileData {
        x_name: "z [m]".into(),
        y_name: "C [kg/m^3]".into(),
        ref_name: "C_31 [kg/m^3]".into(),
        ref_label: format!("(31), t = {te:.3} s"),
        selection: format!("fluid particles within Δx = {dx} m of the vertical line x = {x0} m, at the frames nearest t = 0, 0.2, 0.5 s"),
        points: s.points,
        ref_curve: curve(&|z| g.paper_31(te, x0, z)),
        more_refs,
    };
    Ok(Measured { metrics, scales, series, profile: Some(profile), snapshots: Vec::new() })
}
