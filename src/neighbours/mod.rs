//! Neighbour search: a cell-linked list (cell size ≥ search radius, 2h plus a
//! skin) tested against a brute-force oracle (RustFFT style).
//!
//! Lists are kept per fluid particle, sorted by neighbour index, so every sum over
//! neighbours runs in a fixed order whatever the thread count. Fluid neighbours
//! come first (indices < n_fluid), wall neighbours after. A Verlet skin lets one
//! list serve many evaluations: it is rebuilt once any fluid particle has moved
//! more than half the skin, so no pair within 2h is ever missed, and the extra
//! pairs contribute exact zeros (the kernel vanishes beyond 2h).

pub mod brute_force;
pub mod cell_list;

pub use cell_list::CellList;

use crate::particles::Particles;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What a neighbour list carries from one step to the next: the fluid positions
/// at its last build (the list is a function of them and of the fixed wall
/// particles) and the build count. Enough to rebuild the identical list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NeighbourState {
    /// Fluid positions x, z at the last build [m].
    pub x_ref: Vec<f64>,
    pub z_ref: Vec<f64>,
    /// Builds so far.
    pub builds: u64,
}

/// Per-fluid-particle neighbour lists.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// For fluid particle i: neighbour indices j ≠ i with |r_ij| < radius, ascending.
    pub lists: Vec<Vec<u32>>,
    /// How many of `lists[i]` are fluid particles (they come first).
    pub n_fluid_neighbours: Vec<u32>,
    /// Search radius used [m].
    pub radius: f64,
    /// Skin [m] = radius − interaction range.
    pub skin: f64,
    /// Fluid positions at the last build.
    x_ref: Vec<f64>,
    z_ref: Vec<f64>,
    /// Number of builds so far (diagnostics).
    pub builds: u64,
    cells: CellList,
}

impl NeighbourList {
    /// A list for interaction range `range` (2h) with `skin` added.
    pub fn new(range: f64, skin: f64) -> Self {
        Self { radius: range + skin, skin, ..Default::default() }
    }

    /// Rebuild unconditionally.
    pub fn build(&mut self, p: &Particles) {
        let n = p.n_fluid;
        self.cells.build(&p.x, &p.z, self.radius);
        self.lists.resize_with(n, Vec::new);
        self.n_fluid_neighbours.resize(n, 0);
        let cells = &self.cells;
        let r2 = self.radius * self.radius;
        self.lists
            .par_iter_mut()
            .zip(self.n_fluid_neighbours.par_iter_mut())
            .enumerate()
            .for_each(|(i, (list, nf))| {
                list.clear();
                cells.neighbours_of(p.x[i], p.z[i], &p.x, &p.z, r2, |j| {
                    if j as usize != i {
                        list.push(j);
                    }
                });
                list.sort_unstable();
                *nf = list.partition_point(|&j| (j as usize) < n) as u32;
            });
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&p.x[..n]);
        self.z_ref.clear();
        self.z_ref.extend_from_slice(&p.z[..n]);
        self.builds += 1;
    }

    /// The state to save (see [`NeighbourState`]).
    pub fn state(&self) -> NeighbourState {
        NeighbourState { x_ref: self.x_ref.clone(), z_ref: self.z_ref.clone(), builds: self.builds }
    }

    /// Rebuild the list exactly as it was when `s` was taken: built at the saved
    /// reference positions (with `p`'s wall particles), the build count restored.
    /// `s` must hold `p.n_fluid` positions.
    pub fn restore(&mut self, p: &Particles, s: &NeighbourState) {
        let n = p.n_fluid;
        assert!(s.x_ref.len() == n && s.z_ref.len() == n, "neighbour state for {} particles, have {n}", s.x_ref.len());
        let mut at_ref = p.clone();
        at_ref.x[..n].copy_from_slice(&s.x_ref);
        at_ref.z[..n].copy_from_slice(&s.z_ref);
        self.build(&at_ref);
        self.builds = s.builds;
    }

    /// Rebuild only if some fluid particle moved more than skin/2 since the last build.
    /// Returns whether it rebuilt.
    pub fn update(&mut self, p: &Particles) -> bool {
        if self.x_ref.len() != p.n_fluid || self.needs_rebuild(p) {
            self.build(p);
            true
        } else {
            false
        }
    }

    fn needs_rebuild(&self, p: &Particles) -> bool {
        let lim2 = 0.25 * self.skin * self.skin;
        (0..p.n_fluid).any(|i| {
            let dx = p.x[i] - self.x_ref[i];
            let dz = p.z[i] - self.z_ref[i];
            dx * dx + dz * dz > lim2
        })
    }

    /// Fluid neighbours of i.
    #[inline(always)]
    pub fn fluid(&self, i: usize) -> &[u32] {
        &self.lists[i][..self.n_fluid_neighbours[i] as usize]
    }
    /// Wall neighbours of i.
    #[inline(always)]
    pub fn walls(&self, i: usize) -> &[u32] {
        &self.lists[i][self.n_fluid_neighbours[i] as usize..]
    }
    /// Mean number of neighbours per fluid particle within the search radius.
    pub fn mean_neighbours(&self) -> f64 {
        if self.lists.is_empty() {
            return 0.0;
        }
        self.lists.iter().map(|l| l.len()).sum::<usize>() as f64 / self.lists.len() as f64
    }
}
