//! The rising-bubble benchmark of Hysing et al. (2009), IJNMF 60:1259, §4: the
//! bubble's (light phase's) centroid z_c = ∫z dV/∫dV, rise velocity ∫v_z dV/∫dV and
//! circularity (perimeter of the circle of the bubble's area over the bubble's
//! perimeter), per frame, with V_i = m_i/ρ_i. The perimeter is the SPH estimate
//! P = Σ_i V_i |∇c_i| of ∫|∇c| dA, c = 1 on light particles, 0 on heavy ones,
//! ∇c_i = Σ_j V_j (c_j − c_i) ∇_iW_ij over fluid neighbours (walls left out; the
//! bubble stays away from them); a second estimate takes P as the length of
//! the ½ contour of the smoothed colour (`metrics::colour_contour`). Each
//! estimator's value on the initial lattice circle (1 for an exact estimate) is
//! reported beside it as its error. Frames
//! carry no mass: the set-up's masses are used (frames are written in set-up order).

use super::{Measured, MetricInfo, Series};
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::kernel::{Wendland, SUPPORT};
use crate::metrics::colour_contour;
use crate::neighbours::NeighbourList;
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "centroid_z_end", unit: "m", about: "the bubble's centroid height at the last frame (Hysing: at t = 3 s)" },
    MetricInfo { name: "rise_velocity_max", unit: "m/s", about: "largest rise velocity ∫v_z dV/∫dV of the bubble over the frames" },
    MetricInfo { name: "t_rise_velocity_max", unit: "s", about: "time of that largest rise velocity" },
    MetricInfo { name: "circularity_min", unit: "-", about: "smallest circularity over the frames" },
    MetricInfo { name: "t_circularity_min", unit: "s", about: "time of that smallest circularity" },
    MetricInfo { name: "circularity_t0_raw", unit: "-", about: "the circularity estimator on the initial lattice circle (1 for an exact estimate)" },
    MetricInfo { name: "circularity_contour_min", unit: "-", about: "smallest circularity over the frames with the perimeter of the colour's ½ contour" },
    MetricInfo { name: "t_circularity_contour_min", unit: "s", about: "time of that smallest contour circularity" },
    MetricInfo { name: "circularity_contour_t0", unit: "-", about: "the contour circularity on the initial lattice circle (1 for an exact estimate)" },
    MetricInfo { name: "bubble_volume_change", unit: "-", about: "bubble volume Σ m/ρ at the last frame over the first, minus 1" },
    MetricInfo { name: "mass_change_water", unit: "kg/m", about: "heavy-phase mass at the end minus at the start" },
    MetricInfo { name: "mass_change_air", unit: "kg/m", about: "light-phase mass at the end minus at the start" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "centroid_z", unit: "m", about: "the bubble's centroid height per frame" },
    MetricInfo { name: "rise_velocity", unit: "m/s", about: "the bubble's rise velocity per frame" },
    MetricInfo { name: "circularity", unit: "-", about: "the bubble's circularity per frame" },
    MetricInfo { name: "circularity_contour", unit: "-", about: "the bubble's circularity per frame, perimeter of the colour's ½ contour" },
];

pub const SCALES: &[MetricInfo] = &[];

pub const METHOD: &str = "Bubble = the light-phase particles, V_i = m_i/ρ_i. Centroid z_c = Σ V_i z_i/Σ V_i and rise velocity Σ V_i v_z,i/Σ V_i per frame (Hysing et al. 2009, eqs. 5–6). Circularity = 2√(π A)/P with A = Σ V_i over the bubble and P = Σ_i V_i |∇c_i| over all fluid particles, ∇c_i = Σ_j V_j (c_j − c_i) ∇_iW_ij (c = 1 light, 0 heavy), and its value on the initial lattice circle (`circularity_t0_raw`: 1 for an exact estimate) as the estimator's error. A second estimate (`circularity_contour`) takes P as the length of the ½ level of the colour smoothed over 2.5 Δx (c̄ = Σ c_j W_j/Σ W_j), traced by marching squares on a Δx/2 grid (0.4 % long on a lattice circle, 0.03 % on a 2:1 lattice ellipse), with the same A. Extrema over the frames, with their frame times (output interval: the run's). Reference: Hysing et al. (2009) Table IV finest level (`reference_data/`).";

/// Centroid height, rise velocity and bubble volume of one frame.
fn moments(p: &Particles) -> (f64, f64, f64) {
    let (mut v, mut vz, mut vw) = (0.0, 0.0, 0.0);
    for i in (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Air) {
        let vol = p.mass[i] / p.rho[i];
        v += vol;
        vz += vol * p.z[i];
        vw += vol * p.vz[i];
    }
    (vz / v, vw / v, v)
}

/// The raw circularity 2√(πA)/P of one frame (module doc), with smoothing length h.
fn circularity(p: &Particles, h: f64, area: f64) -> f64 {
    let mut nl = NeighbourList::new(SUPPORT * h, 0.0);
    nl.build(p);
    let colour = |i: usize| if p.phase[i] == Phase::Air { 1.0 } else { 0.0 };
    let mut perimeter = 0.0;
    for i in 0..p.n_fluid {
        let (mut gx, mut gz) = (0.0, 0.0);
        for &j in nl.fluid(i) {
            let j = j as usize;
            let dc = colour(j) - colour(i);
            if dc == 0.0 {
                continue;
            }
            let (rx, rz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
            let f = Wendland::grad_factor((rx * rx + rz * rz).sqrt(), h) * p.mass[j] / p.rho[j] * dc;
            gx += f * rx;
            gz += f * rz;
        }
        perimeter += p.mass[i] / p.rho[i] * (gx * gx + gz * gz).sqrt();
    }
    2.0 * (PI * area).sqrt() / perimeter
}

/// The value and frame time of the extremum of `v` picked by `better`.
fn extremum(t: &[f64], v: &[f64], better: impl Fn(f64, f64) -> bool) -> (f64, f64) {
    let mut best = (f64::NAN, f64::NAN);
    for (&tk, &x) in t.iter().zip(v) {
        if best.0.is_nan() || better(x, best.0) {
            best = (x, tk);
        }
    }
    best
}

/// Measure one benchmark run.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let h = summary.solver.h;
    let (mut t, mut cz, mut w, mut circ, mut circ_contour) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut vol0, mut vol_end, mut raw0) = (f64::NAN, f64::NAN, f64::NAN);
    for frame in super::frames_with_masses(dir, case, summary)? {
        let (tk, p) = frame?;
        if p.count(Phase::Air) == 0 {
            return Err(SphError::input(&file, "fluid", "the bubble benchmark needs light-phase (air) particles"));
        }
        let (z, vz, vol) = moments(&p);
        let c = circularity(&p, h, vol);
        circ_contour.push(2.0 * (PI * vol).sqrt() / colour_contour::perimeter(&p, summary.solver.dx));
        if t.is_empty() {
            (vol0, raw0) = (vol, c);
        }
        vol_end = vol;
        t.push(tk);
        cz.push(z);
        w.push(vz);
        circ.push(c);
    }
    if t.is_empty() {
        return Err(SphError::input(&file, "frames", "the run wrote no frame"));
    }
    let (w_max, t_w) = extremum(&t, &w, |a, b| a > b);
    let (c_min, t_c) = extremum(&t, &circ, |a, b| a < b);
    let (cc_min, t_cc) = extremum(&t, &circ_contour, |a, b| a < b);
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("centroid_z_end", *cz.last().unwrap_or(&f64::NAN)),
        ("rise_velocity_max", w_max),
        ("t_rise_velocity_max", t_w),
        ("circularity_min", c_min),
        ("t_circularity_min", t_c),
        ("circularity_t0_raw", raw0),
        ("circularity_contour_min", cc_min),
        ("t_circularity_contour_min", t_cc),
        ("circularity_contour_t0", circ_contour[0]),
        ("bubble_volume_change", vol_end / vol0 - 1.0),
        ("mass_change_water", super::mass_change(summary, "water")),
        ("mass_change_air", super::mass_change(summary, "air")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    series.columns.insert("centroid_z".into(), cz);
    series.columns.insert("rise_velocity".into(), w);
    series.columns.insert("circularity".into(), circ);
    series.columns.insert("circularity_contour".into(), circ_contour);
    Ok(Measured { metrics, scales: BTreeMap::new(), series, profile: None, snapshots: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice disc of light particles in a heavy lattice: the estimated
    /// perimeter is within a few per cent of 2πr, and a 2:1 ellipse of the same
    /// area is less circular by about the exact ratio (0.93).
    #[test]
    fn circularity_of_a_lattice_circle_and_ellipse() {
        let (dx, r) = (0.01, 0.2);
        let h = 1.3 * dx;
        let build = |a: f64, b: f64| {
            let mut p = Particles::default();
            let n = (0.8 / dx) as i64;
            for ix in 0..n {
                for iz in 0..n {
                    let (x, z) = ((ix as f64 + 0.5) * dx - 0.4, (iz as f64 + 0.5) * dx - 0.4);
                    let light = (x / a).powi(2) + (z / b).powi(2) < 1.0;
                    let (rho, ph) = if light { (100.0, Phase::Air) } else { (1000.0, Phase::Water) };
                    p.push_fluid(x, z, rho, rho * dx * dx, ph);
                }
            }
            p
        };
        let disc = build(r, r);
        let area = moments(&disc).2;
        let c = circularity(&disc, h, area);
        assert!((c - 1.0).abs() < 0.05, "disc: {c}");
        let (a, b) = (r * 2f64.sqrt(), r / 2f64.sqrt());
        let ell = build(a, b);
        let ce = circularity(&ell, h, moments(&ell).2) / c;
        // Ramanujan's perimeter of the 2:1 ellipse against the circle of its area
        let hh = ((a - b) / (a + b)).powi(2);
        let perim = PI * (a + b) * (1.0 + 3.0 * hh / (10.0 + (4.0 - 3.0 * hh).sqrt()));
        let exact = 2.0 * PI * (a * b).sqrt() / perim;
        assert!((ce - exact).abs() < 0.02, "ellipse: {ce} vs {exact}");
    }
}
