//! The vertical support of the water beside a side wall. Momentum (6)'s pressure
//! term holds a particle of a hydrostatic column up through the first moment of
//! the kernel gradient over its neighbours: with p_j − p_i = −ρ_0 g (z_j − z_i) it
//! gives dv_z/dt = g φ − g with
//!
//! `φ = −Σ_j V_j F(r_ij) (z_i − z_j)²`
//!
//! (F of `kernel::Wendland::grad_factor`; the p_i + p_j form adds 2p_i Σ_j V_j ∂W/∂z,
//! zero for a support symmetric in z). On a full square lattice φ is the kernel's
//! gradient moment (0.974 at h = 1.3 Δx); beside a vertical wall whose particles
//! carry no pressure the columns behind the wall are missing from the sum.
//! [`lattice_support`] evaluates φ on a square lattice cut off a given number of
//! columns to the left; [`LatticeColumns`] measures the means of dv_z/dt column by
//! column in a run, the columns being those of its initial lattice.

use crate::kernel::Wendland;
use crate::particles::{Particles, Phase};
use crate::rates::Rate;

/// φ on a square lattice of spacing 1 with h = `h_over_dx`, for a particle with
/// `columns_left` lattice columns to its left (`None`: an unbounded lattice).
pub fn lattice_support(h_over_dx: f64, columns_left: Option<usize>) -> f64 {
    let reach = (crate::kernel::SUPPORT * h_over_dx).ceil() as i64;
    let left = columns_left.map_or(reach, |c| (c as i64).min(reach));
    let mut phi = 0.0;
    for k in -left..=reach {
        for m in -reach..=reach {
            let r = ((k * k + m * m) as f64).sqrt();
            if r > 0.0 {
                phi -= Wendland::grad_factor(r, h_over_dx) * (m * m) as f64;
            }
        }
    }
    phi
}

/// The means of one column's rates and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnMeans {
    /// Mean dv_z/dt [m/s²].
    pub az: f64,
    /// Mean dv_x/dt [m/s²].
    pub ax: f64,
    /// Mean v_z [m/s].
    pub vz: f64,
}

/// Each water particle's column of the initial lattice, counted from the leftmost
/// fluid particle (0 = the first column), by particle id; only the rows more than
/// `edge_rows` spacings from the water's bottom and top belong to a column.
#[derive(Debug, Clone)]
pub struct LatticeColumns {
    column: Vec<Option<usize>>,
    /// The column at mid-width.
    pub mid: usize,
}

impl LatticeColumns {
    /// The columns of `p` as it is now (its initial state), lattice spacing `dx` [m].
    pub fn of(p: &Particles, dx: f64, edge_rows: f64) -> Self {
        let water: Vec<usize> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Water).collect();
        let extent = |f: fn(f64, f64) -> f64, start: f64, v: &[f64]| water.iter().map(|&i| v[i]).fold(start, f);
        let (x_first, x_last) = (extent(f64::min, f64::INFINITY, &p.x), extent(f64::max, f64::NEG_INFINITY, &p.x));
        let (z_bottom, z_top) = (extent(f64::min, f64::INFINITY, &p.z), extent(f64::max, f64::NEG_INFINITY, &p.z));
        let ids = (0..p.n_fluid).map(|i| p.id[i] as usize + 1).max().unwrap_or(0);
        let mut column = vec![None; ids];
        for &i in water.iter().filter(|&&i| p.z[i] > z_bottom + edge_rows * dx && p.z[i] < z_top - edge_rows * dx) {
            column[p.id[i] as usize] = Some(((p.x[i] - x_first) / dx).round() as usize);
        }
        let mid = if water.is_empty() { 0 } else { ((x_last - x_first) / dx / 2.0).round() as usize };
        Self { column, mid }
    }

    /// The means over column `c`'s particles, `None` when it has none.
    pub fn means(&self, p: &Particles, rates: &[Rate], c: usize) -> Option<ColumnMeans> {
        let members: Vec<usize> = (0..p.n_fluid).filter(|&i| self.column.get(p.id[i] as usize).copied().flatten() == Some(c)).collect();
        let n = members.len() as f64;
        let mean = |f: &dyn Fn(usize) -> f64| members.iter().map(|&i| f(i)).sum::<f64>() / n;
        (!members.is_empty()).then(|| ColumnMeans { az: mean(&|i| rates[i].az), ax: mean(&|i| rates[i].ax), vz: mean(&|i| p.vz[i]) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unbounded_lattice_gives_the_kernels_moment_and_a_wall_cuts_the_first_column() {
        let full = lattice_support(1.3, None);
        assert!((full - 0.974).abs() < 5e-4, "{full}");
        // the first column misses the columns behind the wall: about a fifth of g
        let first = lattice_support(1.3, Some(0));
        assert!((full - first - 0.212).abs() < 5e-4, "{first}");
        // the third column's support reaches no further than two columns to its left
        assert_eq!(lattice_support(1.3, Some(2)), full);
        // a wider support reaches further behind the wall: at h = 2 Δx the first
        // column lacks 0.31 g and the second 0.07 g
        let wide = lattice_support(2.0, None);
        assert!((wide - lattice_support(2.0, Some(0)) - 0.315).abs() < 5e-4);
        assert!((wide - lattice_support(2.0, Some(1)) - 0.072).abs() < 5e-4);
    }

    #[test]
    fn columns_follow_their_particles_by_id() {
        let mut p = Particles::default();
        for k in 0..3 {
            for m in 0..10 {
                p.push_fluid(0.5 + k as f64, 0.5 + m as f64, 1000.0, 1.0, Phase::Water);
            }
        }
        let cols = LatticeColumns::of(&p, 1.0, 2.0);
        assert_eq!(cols.mid, 1);
        let mut rates = vec![Rate::default(); p.n_fluid];
        (0..p.n_fluid).for_each(|i| rates[i].az = p.x[i]);
        let first = cols.means(&p, &rates, 0).expect("column 1 has interior rows");
        assert_eq!(first.az, 0.5);
        // a particle moved off its column still counts in the column it started in
        p.x[0] = 7.0;
        p.x[5] = 7.0;
        (0..p.n_fluid).for_each(|i| rates[i].az = p.x[i]);
        let moved = cols.means(&p, &rates, 0).unwrap();
        assert!(moved.az > 0.5, "the moved interior particle (row 5) counts: {}", moved.az);
        assert!(cols.means(&p, &rates, 3).is_none());
    }
}
