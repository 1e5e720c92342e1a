//! Cell-linked list: particles binned into square cells of side ≥ the search
//! radius by a stable counting sort; a query scans the 3×3 block of cells.
//!
//! The grid never has more than [`CELLS_PER_POINT`]·n + [`MIN_CELLS`] cells:
//! when the points spread wider (a particle flung far away in the step before
//! the run stops it, non-finite positions), the cells beyond the last row or
//! column merge into it. Queries stay exact (cell coordinates are clamped
//! monotonically, so points within one cell size stay within one cell of each
//! other); only their cost grows.

/// Cells allowed per point, and in any case, before far cells merge.
pub const CELLS_PER_POINT: usize = 4;
pub const MIN_CELLS: usize = 1024;

/// Cells along one axis to cover `span` with cells of side `size`: at least 1,
/// and +∞ for a non-finite span.
fn axis_cells(span: f64, size: f64) -> f64 {
    let c = (span / size).floor() + 1.0;
    if c.is_nan() || c < 1.0 {
        1.0
    } else {
        c
    }
}

/// Grid dimensions (nx, nz) for the wanted ones within `max_cells` cells.
fn grid(want_x: f64, want_z: f64, max_cells: f64) -> (usize, usize) {
    if want_x * want_z <= max_cells {
        return (want_x as usize, want_z as usize);
    }
    let nz = want_z.min(max_cells.sqrt().max(max_cells / want_x)).floor().max(1.0);
    let nx = (max_cells / nz).floor().min(want_x).max(1.0);
    (nx as usize, nz as usize)
}

/// Cell-linked list over a set of points.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    x0: f64,
    z0: f64,
    size: f64,
    nx: usize,
    nz: usize,
    /// `start[c]..start[c+1]` indexes `items` for cell c.
    start: Vec<u32>,
    items: Vec<u32>,
    /// The points' coordinates in `items` order (a query streams through them).
    item_x: Vec<f64>,
    item_z: Vec<f64>,
    cell_of: Vec<u32>,
    fill: Vec<u32>,
}

impl crate::memory::HeapBytes for CellList {
    fn heap_bytes(&self) -> usize {
        use crate::memory::vec_bytes;
        vec_bytes(&self.start) + vec_bytes(&self.items) + vec_bytes(&self.item_x) + vec_bytes(&self.item_z) + vec_bytes(&self.cell_of) + vec_bytes(&self.fill)
    }
}

impl CellList {
    /// Bin the points (x, z) into cells of side `size`.
    pub fn build(&mut self, x: &[f64], z: &[f64], size: f64) {
        assert!(size > 0.0 && size.is_finite());
        let n = x.len();
        let (mut xmin, mut xmax, mut zmin, mut zmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for i in 0..n {
            xmin = xmin.min(x[i]);
            xmax = xmax.max(x[i]);
            zmin = zmin.min(z[i]);
            zmax = zmax.max(z[i]);
        }
        if !(xmin <= xmax && zmin <= zmax) {
            // no point, or none with finite coordinates
            (xmin, xmax, zmin, zmax) = (0.0, 0.0, 0.0, 0.0);
        }
        self.x0 = xmin;
        self.z0 = zmin;
        self.size = size;
        let max_cells = (CELLS_PER_POINT * n + MIN_CELLS) as f64;
        (self.nx, self.nz) = grid(axis_cells(xmax - xmin, size), axis_cells(zmax - zmin, size), max_cells);
        let ncell = self.nx * self.nz;
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.cell_of.clear();
        for i in 0..n {
            let c = self.cell_index(x[i], z[i]);
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..ncell]);
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            self.items[self.fill[c] as usize] = i as u32;
            self.fill[c] += 1;
        }
        self.item_x.clear();
        self.item_x.extend(self.items.iter().map(|&i| x[i as usize]));
        self.item_z.clear();
        self.item_z.extend(self.items.iter().map(|&i| z[i as usize]));
    }

    #[inline(always)]
    fn cell_coords(&self, x: f64, z: f64) -> (usize, usize) {
        let cx = (((x - self.x0) / self.size).floor().max(0.0) as usize).min(self.nx - 1);
        let cz = (((z - self.z0) / self.size).floor().max(0.0) as usize).min(self.nz - 1);
        (cx, cz)
    }

    #[inline(always)]
    fn cell_index(&self, x: f64, z: f64) -> usize {
        let (cx, cz) = self.cell_coords(x, z);
        cz * self.nx + cx
    }

    /// Append to `out` every point j ≠ `skip` with |r − r_j|² < r2, cell by cell
    /// of the 3×3 block, each cell's points in `items` order (the query point
    /// itself is included unless it is `skip`). `r2` must not exceed size². The
    /// points are those of the last [`Self::build`].
    ///
    /// Each row's candidates are copied into `out` unconditionally and kept by
    /// advancing its length by the test's outcome, so the loop has no branch on
    /// the distance (about a third of the candidates pass, at random places,
    /// which a branch mispredicts).
    #[inline]
    pub fn append_neighbours(&self, xq: f64, zq: f64, r2: f64, skip: u32, out: &mut Vec<u32>) {
        debug_assert!(r2 <= self.size * self.size * (1.0 + 1e-12));
        let (cx, cz) = self.cell_coords(xq, zq);
        let (x_lo, x_hi) = (cx.saturating_sub(1), (cx + 1).min(self.nx - 1));
        let (z_lo, z_hi) = (cz.saturating_sub(1), (cz + 1).min(self.nz - 1));
        for kz in z_lo..=z_hi {
            // the row's cells x_lo..=x_hi are adjacent in `items`
            let from = self.start[kz * self.nx + x_lo] as usize;
            let to = self.start[kz * self.nx + x_hi + 1] as usize;
            let kept = out.len();
            out.resize(kept + (to - from), 0);
            let room = &mut out[kept..];
            let mut n = 0;
            for (k, &j) in (from..to).zip(&self.items[from..to]) {
                let dx = xq - self.item_x[k];
                let dz = zq - self.item_z[k];
                room[n] = j;
                n += usize::from((dx * dx + dz * dz < r2) & (j != skip));
            }
            out.truncate(kept + n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Neighbours of every point by the cell list and by brute force.
    fn agree(x: &[f64], z: &[f64], r: f64) {
        let mut c = CellList::default();
        c.build(x, z, r);
        assert!(c.nx * c.nz <= CELLS_PER_POINT * x.len() + MIN_CELLS);
        for i in 0..x.len() {
            let mut got = Vec::new();
            c.append_neighbours(x[i], z[i], r * r, u32::MAX, &mut got);
            got.sort_unstable();
            let want: Vec<u32> = (0..x.len() as u32)
                .filter(|&j| (x[i] - x[j as usize]).powi(2) + (z[i] - z[j as usize]).powi(2) < r * r)
                .collect();
            assert_eq!(got, want, "point {i}");
            // appended after what `out` holds, the point itself left out when skipped
            let mut kept = vec![7, 7];
            c.append_neighbours(x[i], z[i], r * r, i as u32, &mut kept);
            kept[2..].sort_unstable();
            let others: Vec<u32> = want.iter().copied().filter(|&j| j as usize != i).collect();
            assert_eq!(kept[..2], [7, 7], "point {i}");
            assert_eq!(kept[2..], others[..], "point {i}");
        }
    }

    #[test]
    fn far_and_non_finite_points_merge_cells_but_queries_stay_exact() {
        let (mut x, mut z): (Vec<f64>, Vec<f64>) = (0..400).map(|k| ((k % 20) as f64 * 0.05, (k / 20) as f64 * 0.05)).unzip();
        agree(&x, &z, 0.12);
        x.push(1.0e9);
        z.push(-3.0e9);
        x.push(1.0e9 + 0.01);
        z.push(-3.0e9);
        agree(&x, &z, 0.12);
        x.push(f64::INFINITY);
        z.push(f64::NAN);
        let mut c = CellList::default();
        c.build(&x, &z, 0.12);
        assert!(c.nx * c.nz <= CELLS_PER_POINT * x.len() + MIN_CELLS);
    }
}
