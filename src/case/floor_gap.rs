//! The height of the initial lattice's first row above the floor [m]: what the
//! balanced repulsive wall is calibrated for (`physics::repulsive_wall::balanced_calibration`,
//! FORMULATION §2). A floor is a wall segment whose fluid-side normal points up
//! (n_z ≥ 1/√2); the gap is the smallest distance along that normal of a fluid
//! site whose foot lies on the segment.

use super::schema::{segment_frame, WallLine};

/// The gap is rounded to 1/`STEPS_PER_DX` of Δx (an exact power of ten, divided
/// by, not multiplied with its inverse), so that a lattice placed at (k + ½)Δx
/// gives exactly Δx/2 whatever the rounding of its sites.
const STEPS_PER_DX: f64 = 1e6;

/// A floor segment's least cos of the angle between its normal and the vertical.
const FLOOR_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The first row's height above the floors of `walls` [m], rounded to
/// Δx/`STEPS_PER_DX`; `None` without a floor or a site above one.
pub fn floor_gap(sites: &[(f64, f64)], walls: &[WallLine], dx: f64) -> Option<f64> {
    let mut gap = f64::INFINITY;
    for wl in walls {
        let pts = &wl.points[..];
        for s in 0..pts.len().saturating_sub(1) {
            let (a, b) = (pts[s], pts[s + 1]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if !(len > 0.0) {
                continue;
            }
            let ((tx, tz), (nx, nz)) = segment_frame(pts, s, wl.fluid_side.sign());
            if nz < FLOOR_COS {
                continue;
            }
            for &(x, z) in sites {
                let (rx, rz) = (x - a[0], z - a[1]);
                let along = rx * tx + rz * tz;
                let height = rx * nx + rz * nz;
                if (0.0..=len).contains(&along) && height > 0.0 {
                    gap = gap.min(height);
                }
            }
        }
    }
    gap.is_finite().then(|| (gap / dx * STEPS_PER_DX).round() / STEPS_PER_DX * dx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::schema::Side;

    fn wall(points: &[[f64; 2]], side: Side) -> WallLine {
        WallLine { points: points.to_vec(), fluid_side: side, free_slip: Vec::new() }
    }

    #[test]
    fn the_first_row_above_a_floor_and_nothing_without_one() {
        let dx = 0.02;
        let sites: Vec<(f64, f64)> = (0..5).flat_map(|i| (0..3).map(move |k| ((i as f64 + 0.5) * dx, (k as f64 + 0.5) * dx))).collect();
        // a counter-clockwise box: its floor is the segment (0, 0) → (0.1, 0)
        let tank = wall(&[[0.0, 0.1], [0.0, 0.0], [0.1, 0.0], [0.1, 0.1]], Side::Left);
        assert_eq!(floor_gap(&sites, &[tank], dx), Some(0.5 * dx));
        // the same floor walked the other way with the fluid on its right
        let reversed = wall(&[[0.1, 0.0], [0.0, 0.0]], Side::Right);
        assert_eq!(floor_gap(&sites, &[reversed], dx), Some(0.5 * dx));
        // a lid (normal down) and side walls are no floor
        let lid = wall(&[[0.1, 0.1], [0.0, 0.1]], Side::Left);
        let side = wall(&[[0.0, 0.1], [0.0, 0.0]], Side::Left);
        assert_eq!(floor_gap(&sites, &[lid, side], dx), None);
        // SPHysics2D's generator puts the first row 1.0 Δx above the floor
        let raised: Vec<(f64, f64)> = sites.iter().map(|&(x, z)| (x, z + 0.5 * dx)).collect();
        let floor = wall(&[[0.0, 0.0], [0.1, 0.0]], Side::Left);
        assert_eq!(floor_gap(&raised, &[floor.clone()], dx), Some(dx));
        // a site whose foot lies beyond the segment does not count
        assert_eq!(floor_gap(&[(0.15, 0.001)], &[floor], dx), None);
    }
}
