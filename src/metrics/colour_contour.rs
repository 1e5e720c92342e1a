//! The length of the interface as a contour: the level c̄ = ½ of the smoothed
//! colour function ([`ColourField`], smoothed over 2.5 Δx) traced by marching squares on a grid of
//! spacing Δx/[`NODES_PER_DX`] over the light particles' bounding box widened by
//! the kernel's support, each cell's crossings on its edges found by linear
//! interpolation (a cell with four crossings is split by the value at its centre).
//! A second estimate of a bubble's perimeter beside Σ V|∇c| (Hysing et al. 2009
//! define circularity with the perimeter of the interface).

use super::colour::{ColourField, SMOOTHING_PER_DX};
use crate::kernel::SUPPORT;
use crate::particles::{Particles, Phase};

/// Grid nodes per Δx.
pub const NODES_PER_DX: f64 = 2.0;
/// The contour's level.
const LEVEL: f64 = 0.5;

/// Where the level crosses the edge from node value `a` at `pa` to `b` at `pb`.
fn crossing(pa: (f64, f64), a: f64, pb: (f64, f64), b: f64) -> (f64, f64) {
    let s = (LEVEL - a) / (b - a);
    (pa.0 + s * (pb.0 - pa.0), pa.1 + s * (pb.1 - pa.1))
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// The length [m] of the c̄ = ½ contour around the light phase of `p`
/// (particle spacing `dx`, smoothing length [`SMOOTHING_PER_DX`]·Δx); 0 with no
/// light particle.
pub fn perimeter(p: &Particles, dx: f64) -> f64 {
    let h = SMOOTHING_PER_DX * dx;
    let light: Vec<usize> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Air).collect();
    if light.is_empty() {
        return 0.0;
    }
    let pad = SUPPORT * h + dx;
    let fold = |f: fn(f64, f64) -> f64, init: f64, v: &dyn Fn(usize) -> f64| light.iter().fold(init, |a, &i| f(a, v(i)));
    let (x0, x1) = (fold(f64::min, f64::INFINITY, &|i| p.x[i]) - pad, fold(f64::max, f64::NEG_INFINITY, &|i| p.x[i]) + pad);
    let (z0, z1) = (fold(f64::min, f64::INFINITY, &|i| p.z[i]) - pad, fold(f64::max, f64::NEG_INFINITY, &|i| p.z[i]) + pad);
    let s = dx / NODES_PER_DX;
    let (nx, nz) = (((x1 - x0) / s).ceil() as usize + 1, ((z1 - z0) / s).ceil() as usize + 1);
    let colour = ColourField::new(p, h);
    let node = |i: usize, k: usize| (x0 + i as f64 * s, z0 + k as f64 * s);
    let values: Vec<f64> = (0..nz).flat_map(|k| (0..nx).map(move |i| (i, k))).map(|(i, k)| {
        let (x, z) = node(i, k);
        colour.at(x, z)
    }).collect();
    let v = |i: usize, k: usize| values[k * nx + i];
    let mut length = 0.0;
    for k in 0..nz - 1 {
        for i in 0..nx - 1 {
            // corners counter-clockwise from bottom-left; edge e runs from corner e to e + 1
            let corners = [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)];
            let val: [f64; 4] = corners.map(|(a, b)| v(a, b));
            let pos: [(f64, f64); 4] = corners.map(|(a, b)| node(a, b));
            let inside = val.map(|c| c >= LEVEL);
            let cut: Vec<usize> = (0..4).filter(|&e| inside[e] != inside[(e + 1) % 4]).collect();
            let at = |e: usize| crossing(pos[e], val[e], pos[(e + 1) % 4], val[(e + 1) % 4]);
            match cut.len() {
                2 => length += dist(at(cut[0]), at(cut[1])),
                4 => {
                    // cut off the corners on the other side from the centre:
                    // corner c sits between edges c − 1 and c
                    let centre_inside = val.iter().sum::<f64>() / 4.0 >= LEVEL;
                    for c in (0..4).filter(|&c| inside[c] != centre_inside) {
                        length += dist(at((c + 3) % 4), at(c));
                    }
                }
                _ => {}
            }
        }
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    use crate::metrics::colour::test_lattice as lattice;

    /// A lattice disc of radius 0.3 m at Δx = R/15: the contour's length is the
    /// circle's 2πR within 0.5 %.
    #[test]
    fn the_contour_of_a_lattice_disc_is_its_circumference() {
        let (dx, r) = (0.02, 0.3);
        let p = lattice(dx, 100, |x, z| (x - 1.0).hypot(z - 1.0) < r);
        let l = perimeter(&p, dx);
        assert!((l / (2.0 * PI * r) - 1.0).abs() < 0.005, "{l} against {}", 2.0 * PI * r);
    }

    /// An ellipse with semi-axes 0.4 and 0.2 m: the contour's length is the
    /// ellipse's (Ramanujan's approximation, exact to 1e-5 here) within 0.5 %, so
    /// a circularity below 1 is read as such.
    #[test]
    fn the_contour_of_a_lattice_ellipse_is_its_perimeter() {
        let (dx, a, b) = (0.01, 0.4, 0.2);
        let p = lattice(dx, 200, |x, z| ((x - 1.0) / a).powi(2) + ((z - 1.0) / b).powi(2) < 1.0);
        let l = perimeter(&p, dx);
        let hh = ((a - b) / (a + b)).powi(2);
        let exact = PI * (a + b) * (1.0 + 3.0 * hh / (10.0 + (4.0 - 3.0 * hh).sqrt()));
        assert!((l / exact - 1.0).abs() < 0.005, "{l} against {exact}");
    }

    #[test]
    fn no_light_phase_has_no_contour() {
        let p = lattice(0.1, 5, |_, _| false);
        assert_eq!(perimeter(&p, 0.1), 0.0);
    }
}
