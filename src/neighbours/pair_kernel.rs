//! Kernel values of every neighbour pair, computed once per rate evaluation and
//! shared by the passes that read it (the surface tension's colour, normal and
//! curvature, δ-SPH's density gradients; the concentration normalisation and the
//! force pass compute their own): F(|r_ij|) (∇_iW_ij = F r_ij) and, when a pass needs it, W(|r_ij|), one
//! entry per neighbour-list entry. Skin entries (|r_ij| ≥ 2h) and wall entries
//! hold 0. The values are exactly those each pass computed for itself before
//! (same functions, same arguments), so results do not change.

use super::NeighbourList;
use crate::kernel::{GradFactor, Wendland, SUPPORT};
use crate::memory::{vec_bytes, HeapBytes};
use crate::particles::Particles;
use rayon::prelude::*;

/// Fluid particles whose rows one task of [`PairKernel::compute`] fills.
const TASK_ROWS: usize = 64;

/// F and W per neighbour-list entry.
#[derive(Debug, Clone, Default)]
pub struct PairKernel {
    /// F(|r_ij|) [1/m⁴].
    f: Vec<f64>,
    /// W(|r_ij|) [1/m²] (empty unless asked for).
    w: Vec<f64>,
}

impl PairKernel {
    /// Compute F (and W when `with_w`) for every fluid–fluid entry of `nl` at the
    /// current positions, in tasks of [`TASK_ROWS`] rows, each owning its rows'
    /// run of entries.
    pub fn compute(&mut self, p: &Particles, nl: &NeighbourList, h: f64, with_w: bool) {
        let (len, n) = (nl.items().len(), p.n_fluid);
        let r_max2 = (SUPPORT * h) * (SUPPORT * h);
        let r_of = |i: usize, j: usize| {
            if j >= n {
                return None;
            }
            let (rx, rz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
            let r2 = rx * rx + rz * rz;
            (r2 < r_max2).then(|| r2.sqrt())
        };
        let grad = GradFactor::new(h);
        self.f.resize(len, 0.0);
        if with_w {
            self.w.resize(len, 0.0);
        } else {
            self.w.clear();
        }
        // W's slots are empty unless `with_w`
        let tasks = nl.row_tasks(TASK_ROWS, &mut self.f[..], &mut self.w[..]);
        tasks.into_par_iter().for_each(|(first, f, w)| {
            let base = nl.offset(first);
            for i in first..(first + TASK_ROWS).min(n) {
                let off = nl.offset(i) - base;
                for (t, &j) in nl.list(i).iter().enumerate() {
                    let r = r_of(i, j as usize);
                    f[off + t] = r.map_or(0.0, |r| grad.at(r));
                    if with_w {
                        w[off + t] = r.map_or(0.0, |r| Wendland::w(r, h));
                    }
                }
            }
        });
    }

    /// F of fluid particle i's fluid neighbours, aligned with `nl.fluid(i)`.
    #[inline(always)]
    pub fn f(&self, nl: &NeighbourList, i: usize) -> &[f64] {
        let k = nl.offset(i);
        &self.f[k..k + nl.fluid(i).len()]
    }

    /// W of fluid particle i's fluid neighbours (computed `with_w`).
    #[inline(always)]
    pub fn w(&self, nl: &NeighbourList, i: usize) -> &[f64] {
        let k = nl.offset(i);
        &self.w[k..k + nl.fluid(i).len()]
    }
}

impl HeapBytes for PairKernel {
    fn heap_bytes(&self) -> usize {
        vec_bytes(&self.f) + vec_bytes(&self.w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    #[test]
    fn matches_the_kernel_and_is_zero_in_the_skin() {
        let h = 0.013;
        let mut p = Particles::default();
        for k in 0..40 {
            p.push_fluid(0.004 * k as f64, 0.001 * (k % 3) as f64, 1000.0, 0.1, Phase::Water);
        }
        p.push_wall(0.0, -0.01, 0.0, 1.0);
        let mut nl = NeighbourList::new(2.0 * h, 0.3 * h);
        nl.build(&p);
        let mut pk = PairKernel::default();
        pk.compute(&p, &nl, h, true);
        for i in 0..p.n_fluid {
            for ((&j, &f), &w) in nl.fluid(i).iter().zip(pk.f(&nl, i)).zip(pk.w(&nl, i)) {
                let (rx, rz) = (p.x[i] - p.x[j as usize], p.z[i] - p.z[j as usize]);
                let r = (rx * rx + rz * rz).sqrt();
                if r < 2.0 * h {
                    assert_eq!(f.to_bits(), Wendland::grad_factor(r, h).to_bits());
                    assert_eq!(w.to_bits(), Wendland::w(r, h).to_bits());
                } else {
                    assert_eq!((f, w), (0.0, 0.0));
                }
            }
        }
    }
}
