//! Cell order of the fluid particles: a stable counting sort by the index of the
//! square cell (side = the neighbour search radius, rows along x, stacked in z)
//! that holds each particle, so that particles near in space are near in memory
//! and a particle's neighbours lie in a few contiguous runs. Deterministic: ties
//! keep their current order.

use crate::particles::Particles;

/// Most cells per particle of the sort's grid (far-flung particles coarsen it).
pub const MAX_CELLS_PER_PARTICLE: f64 = 4.0;

/// Cells along x and z and their side [m] for a bounding box of `span` [m]:
/// side `size`, coarsened so that there are at most
/// [`MAX_CELLS_PER_PARTICLE`]·n + 1 cells; one cell for a non-finite box.
fn grid(span: (f64, f64), size: f64, n: usize) -> (usize, usize, f64) {
    let cells = |s: f64| ((span.0 / s).floor() + 1.0, (span.1 / s).floor() + 1.0);
    let (wx, wz) = cells(size);
    let cap = MAX_CELLS_PER_PARTICLE * n as f64 + 1.0;
    if !(wx.is_finite() && wz.is_finite() && size > 0.0) {
        return (1, 1, 1.0);
    }
    if wx * wz <= cap {
        return (wx as usize, wz as usize, size);
    }
    let coarse = size * (wx * wz / cap).sqrt() * 2.0;
    let (wx, wz) = cells(coarse);
    (wx as usize, wz as usize, coarse)
}

/// Buffers of the sort, reused.
#[derive(Debug, Clone, Default)]
pub struct CellOrder {
    cell: Vec<u32>,
    count: Vec<u32>,
    /// The permutation: new position k holds the particle now at `order[k]`.
    pub order: Vec<u32>,
}

impl CellOrder {
    /// Compute [`Self::order`] for the fluid particles of `p` with cells of side `size` [m].
    pub fn compute(&mut self, p: &Particles, size: f64) {
        let n = p.n_fluid;
        let (x, z) = (&p.x[..n], &p.z[..n]);
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (x0, z0) = (lo(x), lo(z));
        let (nx, nz, size) = grid((hi(x) - x0, hi(z) - z0), size, n);
        self.cell.clear();
        self.cell.extend((0..n).map(|i| {
            let cx = (((x[i] - x0) / size) as usize).min(nx - 1);
            let cz = (((z[i] - z0) / size) as usize).min(nz - 1);
            (cz * nx + cx) as u32
        }));
        self.count.clear();
        self.count.resize(nx * nz + 1, 0);
        for &c in &self.cell {
            self.count[c as usize + 1] += 1;
        }
        for c in 0..nx * nz {
            self.count[c + 1] += self.count[c];
        }
        self.order.clear();
        self.order.resize(n, 0);
        for (i, &c) in self.cell.iter().enumerate() {
            let slot = &mut self.count[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    #[test]
    fn sorts_by_cell_stably_and_is_a_permutation() {
        let mut p = Particles::default();
        for &(x, z) in &[(0.9, 0.9), (0.1, 0.1), (0.15, 0.12), (0.9, 0.1), (0.1, 0.9)] {
            p.push_fluid(x, z, 1000.0, 1.0, Phase::Water);
        }
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        let mut c = CellOrder::default();
        c.compute(&p, 0.5);
        assert_eq!(c.order, vec![1, 2, 3, 4, 0]);
        let mut q = p.clone();
        q.reorder_fluid(&c.order, &mut Default::default());
        assert_eq!(q.x[..5], [0.1, 0.15, 0.9, 0.1, 0.9]);
        assert_eq!(q.id, vec![1, 2, 3, 4, 0, 5]);
        assert!(!q.in_setup_order());
        assert_eq!(q.to_setup_order(), p);
    }
}
