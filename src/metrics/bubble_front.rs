//! The radius of curvature of a rising bubble's front, R, which the cap-bubble
//! rise velocity V = ½√(g R (ρ_l − ρ_g)/ρ_l) (Zamanipour et al. 2017, eq. 32,
//! with the bubble's radius r in place of R) is written in. The front is read per
//! column of width Δx: the highest light-phase particle and the lowest heavy one
//! above it, the interface half-way between them. A circle is fitted by least
//! squares (the algebraic fit x² + z² + D x + E z + F = 0, nalgebra's SVD) to the
//! front points within a fraction of the bubble's half-width of its axis (the
//! nose, where the cap's shape is a circle's).

use crate::particles::{Particles, Phase};
use nalgebra::{DMatrix, DVector};
use super::colour::{ColourField, SMOOTHING_PER_DX};

/// The nose: front points within this fraction of the bubble's half-width of
/// its axis (0.8: within 53° of the top of a circle). Over a narrower span the
/// front's sag is too small against the particles' staircase below d/Δx ≈ 20
/// (on lattice circles at 0.5: R 8–14 % low at d/Δx = 10 and 20; at 0.8: within
/// 3 %).
pub const NOSE_FRACTION: f64 = 0.8;
/// Front stations per Δx.
pub const STATIONS_PER_DX: f64 = 2.0;
/// Scan steps per Δx when locating the colour's ½ level.
pub const SCAN_PER_DX: f64 = 8.0;
/// How far below its start a station's scan goes, in h.
pub const SCAN_DEPTH: f64 = 6.0;
/// Fewest front points a circle is fitted through.
pub const MIN_NOSE_POINTS: usize = 4;
/// Singular values below this (relative to the largest) are treated as zero.
const SVD_EPS: f64 = 1e-12;

/// A fitted circle [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    pub cx: f64,
    pub cz: f64,
    pub r: f64,
    /// Root-mean-square distance of the points from the circle [m].
    pub rms: f64,
}

/// The least-squares circle through `points` (x, z) [m]; `None` with fewer than
/// three points or points on a line.
pub fn fit_circle(points: &[(f64, f64)]) -> Option<Circle> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    // about the points' mean, for conditioning
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n as f64;
    let mz = points.iter().map(|p| p.1).sum::<f64>() / n as f64;
    let a = DMatrix::from_fn(n, 3, |i, j| match j {
        0 => points[i].0 - mx,
        1 => points[i].1 - mz,
        _ => 1.0,
    });
    let b = DVector::from_iterator(n, points.iter().map(|p| -((p.0 - mx).powi(2) + (p.1 - mz).powi(2))));
    let svd = a.svd(true, true);
    let eps = SVD_EPS * svd.singular_values.max();
    if svd.singular_values.min() <= eps {
        return None;
    }
    let c = svd.solve(&b, eps).ok()?;
    let (ux, uz) = (-0.5 * c[0], -0.5 * c[1]);
    let r2 = ux * ux + uz * uz - c[2];
    if !(r2 > 0.0) {
        return None;
    }
    let r = r2.sqrt();
    let (cx, cz) = (ux + mx, uz + mz);
    let rms = (points.iter().map(|p| ((p.0 - cx).hypot(p.1 - cz) - r).powi(2)).sum::<f64>() / n as f64).sqrt();
    Some(Circle { cx, cz, r, rms })
}

/// The bubble's upper interface: at stations x every Δx/[`STATIONS_PER_DX`]
/// within `half_span` of `axis`, the highest height where the smoothed colour
/// ([`ColourField`], smoothing length h = [`SMOOTHING_PER_DX`]·Δx) crosses ½, scanning down from 2h above the highest light
/// particle within h of the station (Δx/[`SCAN_PER_DX`] steps, linear
/// interpolation); stations with no light particle within h, or no crossing
/// within [`SCAN_DEPTH`]·h, give no point.
pub fn front(p: &Particles, dx: f64, axis: f64, half_span: f64) -> Vec<(f64, f64)> {
    let h = SMOOTHING_PER_DX * dx;
    let colour = ColourField::new(p, h);
    let light: Vec<usize> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Air && (p.x[i] - axis).abs() <= half_span + h).collect();
    let step = dx / STATIONS_PER_DX;
    let n = (half_span / step).floor() as i64;
    let mut pts = Vec::new();
    for k in -n..=n {
        let x = axis + k as f64 * step;
        let top = light.iter().filter(|&&j| (p.x[j] - x).abs() <= h).map(|&j| p.z[j]).fold(f64::NEG_INFINITY, f64::max);
        if !top.is_finite() {
            continue;
        }
        let (start, dz) = (top + 2.0 * h, dx / SCAN_PER_DX);
        let (mut z, mut c) = (start, colour.at(x, start));
        while z > start - SCAN_DEPTH * h {
            let (z1, c1) = (z - dz, colour.at(x, z - dz));
            if c < 0.5 && c1 >= 0.5 {
                pts.push((x, z - dz * (0.5 - c) / (c1 - c)));
                break;
            }
            (z, c) = (z1, c1);
        }
    }
    pts
}

/// The circle fitted to the nose of the bubble (the light phase) and the number
/// of front points it went through.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nose {
    pub circle: Circle,
    pub points: usize,
}

/// The nose's circle: the [`front`] within [`NOSE_FRACTION`] of the bubble's
/// half-width (the light particles' largest |x − x̄|, x̄ their mean x) of its
/// axis x̄; `None` below [`MIN_NOSE_POINTS`] points or when no circle fits.
pub fn nose(p: &Particles, dx: f64) -> Option<Nose> {
    let xs: Vec<f64> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Air).map(|i| p.x[i]).collect();
    if xs.is_empty() {
        return None;
    }
    let xm = xs.iter().sum::<f64>() / xs.len() as f64;
    let half_width = xs.iter().fold(0.0f64, |a, x| a.max((x - xm).abs()));
    let pts = front(p, dx, xm, NOSE_FRACTION * half_width);
    if pts.len() < MIN_NOSE_POINTS {
        return None;
    }
    fit_circle(&pts).map(|circle| Nose { circle, points: pts.len() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::colour::test_lattice;

    #[test]
    fn a_circle_through_exact_points_is_recovered() {
        let pts: Vec<(f64, f64)> = (0..7).map(|k| 0.3 + 0.1 * k as f64).map(|a: f64| (1.0 + 0.4 * a.cos(), 2.0 + 0.4 * a.sin())).collect();
        let c = fit_circle(&pts).unwrap();
        assert!((c.cx - 1.0).abs() < 1e-12 && (c.cz - 2.0).abs() < 1e-12 && (c.r - 0.4).abs() < 1e-12, "{c:?}");
        assert!(c.rms < 1e-12);
    }

    #[test]
    fn collinear_or_too_few_points_fit_no_circle() {
        assert!(fit_circle(&[(0.0, 0.0), (1.0, 1.0)]).is_none());
        assert!(fit_circle(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]).is_none());
    }

    /// A lattice of water with a disc of air of radius R, or the disc's upper
    /// half (a cap with a flat base): the nose's circle has the disc's radius
    /// within a quarter of the lattice spacing, and its axis.
    #[test]
    fn the_nose_of_a_lattice_disc_has_the_disc_radius() {
        let (dx, rad) = (0.02, 0.3);
        for half in [false, true] {
            let p = test_lattice(dx, 100, |x, z| (x - 1.0).hypot(z - 1.0) < rad && (!half || z - 1.0 >= 0.0));
            let n = nose(&p, dx).unwrap();
            assert!(n.points >= MIN_NOSE_POINTS, "{n:?}");
            assert!((n.circle.r - rad).abs() < 0.25 * dx, "half disc {half}: {n:?}");
            assert!((n.circle.cx - 1.0).abs() < dx, "{n:?}");
        }
    }

    /// A flattened bubble, the ellipse x²/a² + z²/b² = 1 with a = 2b: its radius
    /// of curvature is a²/b = 2a at the top and falls to 0.73·a²/b at |x| = a/2
    /// (0.38·a²/b at 0.8 a); the nose's circle, fitted over |x| ≤ 0.8 a, lies
    /// between the values at the top and at a/2.
    #[test]
    fn the_nose_of_a_flat_ellipse_is_blunter_than_its_width() {
        let (dx, a, b) = (0.01, 0.4, 0.2);
        let p = test_lattice(dx, 200, |x, z| ((x - 1.0) / a).powi(2) + ((z - 1.0) / b).powi(2) < 1.0);
        let n = nose(&p, dx).unwrap();
        // curvature radius at x = a cos t: (a² sin²t + b² cos²t)^{3/2}/(ab)
        let at_half = (a * a * 0.75 + b * b * 0.25).powf(1.5) / (a * b);
        assert!(n.circle.r > at_half && n.circle.r < a * a / b, "{n:?} (between {at_half} and {})", a * a / b);
    }
}
