//! The motion of a tank that should stay at rest: the control of a flow run in
//! it (the rising bubble's 2.4 m box without its bubble; FORMULATION §5). Per
//! frame the water's RMS and largest speed, the mean v_z of the water in the
//! bubble's path (the central third of the tank's width, from mid-height up), the
//! mean v_z of the water beside the side walls, and the gap opened under the lid.

use super::hydrostatic::max_speed_of;
use super::{Measured, MetricInfo, Series};
use crate::case::Case;
use crate::error::{Result, SphError};
use crate::output::RunSummary;
use crate::particles::{Particles, Phase};
use std::collections::BTreeMap;
use std::path::Path;

/// The path is the central 1/PATH_WIDTH_DIVISOR of the water's initial width.
pub const PATH_WIDTH_DIVISOR: f64 = 3.0;
/// Half-width of the lid gap's windows [Δx]: wider than half the spacing of any
/// lattice row (a hexagonal row's is 1.07 Δx), narrower than a column and its
/// neighbour (the first column beside a wall is seen on its own).
pub const GAP_HALF_WINDOW_DX: f64 = 0.75;

pub const METRICS: &[MetricInfo] = &[
    MetricInfo { name: "finished", unit: "-", about: "1 when the run reached its end time" },
    MetricInfo { name: "max_speed_water_end", unit: "m/s", about: "largest water speed at the last frame" },
    MetricInfo { name: "rms_speed_water_end", unit: "m/s", about: "RMS water speed at the last frame (over particles)" },
    MetricInfo { name: "path_vz_end", unit: "m/s", about: "mean v_z of the water in the bubble's path (the central third of the tank's width, above its mid-height) at the last frame: > 0 carries a bubble up" },
    MetricInfo { name: "path_vz_abs_max", unit: "m/s", about: "largest |mean v_z| of the water in the bubble's path over the frames" },
    MetricInfo { name: "path_speed_max_end", unit: "m/s", about: "largest water speed in the bubble's path at the last frame" },
    MetricInfo { name: "wall_vz_end", unit: "m/s", about: "mean v_z of the water within Δx of either side wall at the last frame (< 0: sliding down the walls)" },
    MetricInfo { name: "lid_gap_end", unit: "m", about: "largest drop of the water's top below its height at t = 0, over windows 1.5 Δx wide centred Δx apart (the first beside each wall included), at the last frame (> 0: a gap under the lid)" },
    MetricInfo { name: "lid_gap_max", unit: "m", about: "largest lid gap over the frames" },
];

pub const SERIES: &[MetricInfo] = &[
    MetricInfo { name: "max_speed_water", unit: "m/s", about: "largest water speed per frame" },
    MetricInfo { name: "rms_speed_water", unit: "m/s", about: "RMS water speed per frame" },
    MetricInfo { name: "path_vz", unit: "m/s", about: "mean v_z of the water in the bubble's path per frame" },
    MetricInfo { name: "wall_vz", unit: "m/s", about: "mean v_z of the water within Δx of either side wall per frame" },
    MetricInfo { name: "lid_gap", unit: "m", about: "largest drop of the water's top below its height at t = 0 per frame" },
];

pub const SCALES: &[MetricInfo] = &[
    MetricInfo { name: "dx", unit: "m", about: "particle spacing Δx" },
    MetricInfo { name: "h", unit: "m", about: "smoothing length h" },
];

pub const METHOD: &str = "The tank's extent is that of its water particles at t = 0 (x_lo…x_hi, z_lo…z_hi, particle centres). Bubble's path: water with |x − (x_lo + x_hi)/2| < (x_hi − x_lo)/6 and z > (z_lo + z_hi)/2; its mean v_z (over particles) is the background flow a bubble rising there is carried by. Beside the walls: water with x < x_lo + Δx/2 or x > x_hi − Δx/2 (the first column). Lid gap: windows |x − x_k| < 0.75 Δx about x_k = x_lo + kΔx across the width; per window the highest water particle at t = 0 minus the highest now; the largest over the windows. RMS and largest speed over every water particle. No particle is excluded.";

/// The water's initial extent (x_lo, x_hi, z_lo, z_hi) [m], particle centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankExtent {
    pub x_lo: f64,
    pub x_hi: f64,
    pub z_lo: f64,
    pub z_hi: f64,
}

impl TankExtent {
    /// Of the water particles in `p`; None without water.
    pub fn of(p: &Particles) -> Option<TankExtent> {
        let mut e = TankExtent { x_lo: f64::INFINITY, x_hi: f64::NEG_INFINITY, z_lo: f64::INFINITY, z_hi: f64::NEG_INFINITY };
        for i in water(p) {
            e.x_lo = e.x_lo.min(p.x[i]);
            e.x_hi = e.x_hi.max(p.x[i]);
            e.z_lo = e.z_lo.min(p.z[i]);
            e.z_hi = e.z_hi.max(p.z[i]);
        }
        e.x_lo.is_finite().then_some(e)
    }
    fn in_path(&self, x: f64, z: f64) -> bool {
        let half = (self.x_hi - self.x_lo) / (2.0 * PATH_WIDTH_DIVISOR);
        (x - 0.5 * (self.x_lo + self.x_hi)).abs() < half && z > 0.5 * (self.z_lo + self.z_hi)
    }
    fn beside_wall(&self, x: f64, dx: f64) -> bool {
        x < self.x_lo + 0.5 * dx || x > self.x_hi - 0.5 * dx
    }
    /// Number of lid-gap windows, Δx apart from x_lo to x_hi.
    fn windows(&self, dx: f64) -> usize {
        ((self.x_hi - self.x_lo) / dx).round().max(0.0) as usize + 1
    }
    /// The windows (first, last) that x lies in; water beyond the end windows
    /// counts in them.
    fn windows_of(&self, x: f64, dx: f64, n: usize) -> (usize, usize) {
        let k = |y: f64| ((y - self.x_lo) / dx).clamp(0.0, (n - 1) as f64);
        let r = GAP_HALF_WINDOW_DX;
        (k(x - r * dx).ceil() as usize, k(x + r * dx).floor() as usize)
    }
}

fn water(p: &Particles) -> impl Iterator<Item = usize> + '_ {
    (0..p.n_fluid).filter(move |&i| p.phase[i] == Phase::Water)
}

/// Mean v_z [m/s] of the water particles that `keep` selects (NaN without any).
fn mean_vz(p: &Particles, keep: impl Fn(usize) -> bool) -> f64 {
    let (s, n) = water(p).filter(|&i| keep(i)).fold((0.0, 0usize), |(s, n), i| (s + p.vz[i], n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// RMS water speed [m/s] (NaN without water).
pub fn rms_speed_water(p: &Particles) -> f64 {
    super::rms_speed(p, |i| p.phase[i] == Phase::Water)
}

/// Highest water particle per lid-gap window [m] (NaN where a window has none).
fn window_tops(p: &Particles, e: &TankExtent, dx: f64, n: usize) -> Vec<f64> {
    let mut tops = vec![f64::NAN; n];
    for i in water(p) {
        let (a, b) = e.windows_of(p.x[i], dx, n);
        for t in &mut tops[a..=b.max(a)] {
            *t = if t.is_nan() { p.z[i] } else { t.max(p.z[i]) };
        }
    }
    tops
}

/// Largest drop [m] of `now`'s window tops below `start`'s (windows empty in
/// either are skipped; NaN when none is in both).
fn largest_drop(start: &[f64], now: &[f64]) -> f64 {
    start.iter().zip(now).map(|(a, b)| a - b).filter(|d| !d.is_nan()).fold(f64::NAN, f64::max)
}

/// One frame's values, in SERIES order.
fn frame_values(p: &Particles, e: &TankExtent, dx: f64, tops0: &[f64]) -> [f64; 5] {
    let tops = window_tops(p, e, dx, tops0.len());
    [
        max_speed_of(p, Phase::Water),
        rms_speed_water(p),
        mean_vz(p, |i| e.in_path(p.x[i], p.z[i])),
        mean_vz(p, |i| e.beside_wall(p.x[i], dx)),
        largest_drop(tops0, &tops),
    ]
}

/// Measure one run of a tank at rest.
pub fn analyse(dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
    let file = dir.join("run.json").display().to_string();
    let dx = summary.solver.dx;
    if !(dx.is_finite() && dx > 0.0) {
        return Err(SphError::input(&file, "solver.dx", format!("the particle spacing is {dx} m (expected a positive spacing)")));
    }
    let mut t = Vec::with_capacity(summary.frames);
    let mut cols: [Vec<f64>; 5] = Default::default();
    let mut start: Option<(TankExtent, Vec<f64>)> = None;
    let mut last = None;
    for frame in super::frames(dir, case, summary) {
        let (tk, p) = frame?;
        if start.is_none() {
            let e = TankExtent::of(&p).ok_or_else(|| SphError::input(&file, "fluid", "the tank-flow analysis needs water"))?;
            start = Some((e, window_tops(&p, &e, dx, e.windows(dx))));
        }
        let (e, tops0) = start.as_ref().expect("set above");
        for (c, v) in cols.iter_mut().zip(frame_values(&p, e, dx, tops0)) {
            c.push(v);
        }
        t.push(tk);
        last = Some(p);
    }
    let (p, (e, _)) = last.zip(start).ok_or_else(|| SphError::input(&file, "frames", "the run wrote no frame"))?;
    let end = |k: usize| cols[k].last().copied().unwrap_or(f64::NAN);
    let path_abs_max = cols[2].iter().map(|v| v.abs()).fold(f64::NAN, f64::max);
    let gap_max = cols[4].iter().copied().fold(f64::NAN, f64::max);
    let path_speed = water(&p).filter(|&i| e.in_path(p.x[i], p.z[i])).map(|i| p.vx[i].hypot(p.vz[i])).fold(f64::NAN, f64::max);
    let metrics: BTreeMap<String, f64> = [
        ("finished", super::finished(summary)),
        ("max_speed_water_end", end(0)),
        ("rms_speed_water_end", end(1)),
        ("path_vz_end", end(2)),
        ("path_vz_abs_max", path_abs_max),
        ("path_speed_max_end", path_speed),
        ("wall_vz_end", end(3)),
        ("lid_gap_end", end(4)),
        ("lid_gap_max", gap_max),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scales = [("dx", dx), ("h", summary.solver.h)].into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    let mut series = Series { t, columns: BTreeMap::new() };
    for (info, c) in SERIES.iter().zip(cols) {
        series.columns.insert(info.name.to_string(), c);
    }
    Ok(Measured { metrics, scales, series, profile: None, snapshots: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6 × 6 water lattice of spacing 1 (centres 0.5 … 5.5).
    fn tank() -> Particles {
        let mut p = Particles::default();
        for j in 0..6 {
            for i in 0..6 {
                p.push_fluid(0.5 + i as f64, 0.5 + j as f64, 1000.0, 1.0, Phase::Water);
            }
        }
        p
    }

    #[test]
    fn metric_tables_are_consistent() {
        let mut names: Vec<&str> = METRICS.iter().chain(SERIES).chain(SCALES).map(|m| m.name).collect();
        let n = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "metric, series and scale names are unique");
    }

    #[test]
    fn regions_of_the_tank() {
        let mut p = tank();
        let e = TankExtent::of(&p).unwrap();
        assert_eq!(e, TankExtent { x_lo: 0.5, x_hi: 5.5, z_lo: 0.5, z_hi: 5.5 });
        // path: |x − 3| < 5/6 and z > 3: columns x = 2.5, 3.5, rows z = 3.5, 4.5, 5.5
        let path: Vec<usize> = (0..p.n_fluid).filter(|&i| e.in_path(p.x[i], p.z[i])).collect();
        assert_eq!(path.len(), 6);
        let wall: Vec<usize> = (0..p.n_fluid).filter(|&i| e.beside_wall(p.x[i], 1.0)).collect();
        assert_eq!(wall.len(), 12, "the first column on either side");
        for &i in &path {
            p.vz[i] = 0.3;
        }
        for &i in &wall {
            p.vz[i] = -0.6;
        }
        let tops0 = window_tops(&p, &e, 1.0, 6);
        assert_eq!(tops0, vec![5.5; 6]);
        // the top particle of the left column (x = 0.5) sinks by 0.25; the right
        // column's moves beyond the last window, and still counts in it
        p.z[30] -= 0.25;
        p.x[35] += 0.4;
        let v = frame_values(&p, &e, 1.0, &tops0);
        assert_eq!(v[0], 0.6);
        assert!((v[1] - ((6.0 * 0.09 + 12.0 * 0.36) / 36.0_f64).sqrt()).abs() < 1e-12);
        assert!((v[2] - 0.3).abs() < 1e-12);
        assert!((v[3] + 0.6).abs() < 1e-12);
        assert!((v[4] - 0.25).abs() < 1e-12);
        assert_eq!(window_tops(&p, &e, 1.0, 6)[5], 5.5);
    }

    #[test]
    fn a_hexagonal_row_shifted_sideways_opens_no_gap() {
        // rows of spacing a = 1.0746 Δx (the hexagonal lattice of cell Δx², Δx = 1),
        // alternate rows offset by a/2, 0.93 Δx apart
        let a = (2.0 / 3.0_f64.sqrt()).sqrt();
        let lattice = |shift: f64| {
            let mut p = Particles::default();
            for j in 0..4 {
                for i in 0..9 {
                    let x = 0.5 + shift + a * (i as f64 + 0.5 * (j % 2) as f64);
                    p.push_fluid(x, 0.5 + j as f64 * a * 3.0_f64.sqrt() / 2.0, 1000.0, 1.0, Phase::Water);
                }
            }
            p
        };
        let p0 = lattice(0.0);
        let e = TankExtent::of(&p0).unwrap();
        let n = e.windows(1.0);
        let tops0 = window_tops(&p0, &e, 1.0, n);
        assert!(tops0.iter().all(|t| !t.is_nan()), "every window sees water: {tops0:?}");
        // a window at a wall keeps the top row's end particle within 0.2 Δx of sideways motion
        for shift in [-0.2, -0.1, 0.1, 0.2] {
            let gap = largest_drop(&tops0, &window_tops(&lattice(shift), &e, 1.0, n));
            assert!(gap.abs() < 1e-12, "shift {shift}: gap {gap}");
        }
    }

    #[test]
    fn no_water_no_extent() {
        let mut p = Particles::default();
        p.push_fluid(0.5, 0.5, 1.2, 1.0, Phase::Air);
        assert!(TankExtent::of(&p).is_none());
        assert!(largest_drop(&[f64::NAN], &[1.0]).is_nan());
    }
}
