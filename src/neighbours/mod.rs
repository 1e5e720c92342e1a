//! Neighbour search: a cell-linked list (cell size ≥ search radius, 2h plus a
//! skin) tested against a brute-force oracle (RustFFT style).
//!
//! Lists are kept per fluid particle, sorted by neighbour index, so every sum over
//! neighbours runs in a fixed order whatever the thread count. Fluid neighbours
//! come first (indices < n_fluid), wall neighbours after. A Verlet skin lets one
//! list serve many evaluations: it is rebuilt once any fluid particle has moved
//! more than half the skin, so no pair within 2h is ever missed, and the extra
//! pairs contribute exact zeros (the kernel vanishes beyond 2h). The lists are
//! stored contiguously (one index array with offsets, no allocation per
//! particle) and built in parallel in fixed chunks of particles.

pub mod brute_force;
pub mod cell_list;
pub mod mirrors;
pub mod pair_kernel;
pub mod reorder;

pub use cell_list::CellList;
pub use mirrors::{Mirrors, NO_MIRROR};
pub use pair_kernel::PairKernel;

use crate::memory::{vec_bytes, HeapBytes};
use crate::particles::Particles;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};

/// Source of [`NeighbourList::build_id`]s, unique within the process.
static BUILD_IDS: AtomicU64 = AtomicU64::new(1);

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

/// Fluid particles per task of the parallel build (each task fills its own
/// buffer, concatenated in particle order, so the lists depend neither on the
/// thread count nor on this size). Small enough that a case of a few thousand
/// particles gives every thread a share (at 2048 the 2211-particle dam break
/// built its lists in two tasks of 2048 and 163 particles).
pub const BUILD_CHUNK: usize = 256;

/// Per-fluid-particle neighbour lists, stored contiguously (compressed rows):
/// the list of fluid particle i is `items[start[i]..start[i+1]]`, its fluid part
/// ending at `fluid_end[i]`.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    start: Vec<u32>,
    fluid_end: Vec<u32>,
    items: Vec<u32>,
    /// Which build made the present lists ([`Self::build_id`]).
    build_id: u64,
    /// Search radius used [m].
    pub radius: f64,
    /// Skin [m] = radius − interaction range.
    pub skin: f64,
    /// Fluid positions at the last build.
    x_ref: Vec<f64>,
    z_ref: Vec<f64>,
    /// Number of builds so far (diagnostics).
    pub builds: u64,
    /// The skin test's answer for the present positions, found by the stage that
    /// moved them ([`Self::set_moved`]); None: test the positions.
    moved: Option<bool>,
    cells: CellList,
    /// Per build task: its neighbour indices and, per particle, (list length, fluid part).
    chunks: Vec<(Vec<u32>, Vec<(u32, u32)>)>,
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
        let n_chunks = n.div_ceil(BUILD_CHUNK);
        self.chunks.resize_with(n_chunks, Default::default);
        let cells = &self.cells;
        let r2 = self.radius * self.radius;
        self.chunks.par_iter_mut().enumerate().for_each(|(c, (items, lens))| {
            items.clear();
            lens.clear();
            for i in c * BUILD_CHUNK..((c + 1) * BUILD_CHUNK).min(n) {
                let first = items.len();
                cells.append_neighbours(p.x[i], p.z[i], r2, i as u32, items);
                let list = &mut items[first..];
                list.sort_unstable();
                let nf = list.partition_point(|&j| (j as usize) < n);
                lens.push((list.len() as u32, nf as u32));
            }
        });
        self.start.clear();
        self.fluid_end.clear();
        self.items.clear();
        self.start.push(0);
        for (items, lens) in &self.chunks[..n_chunks] {
            for &(len, nf) in lens {
                let s = *self.start.last().unwrap_or(&0);
                self.fluid_end.push(s + nf);
                self.start.push(s + len);
            }
            self.items.extend_from_slice(items);
        }
        self.build_id = BUILD_IDS.fetch_add(1, Ordering::Relaxed);
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&p.x[..n]);
        self.z_ref.clear();
        self.z_ref.extend_from_slice(&p.z[..n]);
        self.builds += 1;
        self.moved = None;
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
        if self.needs_rebuild(p) {
            self.build(p);
            true
        } else {
            false
        }
    }

    /// Whether some fluid particle moved more than skin/2 since the last build
    /// (or the particle count changed); the answer of [`Self::set_moved`] when one
    /// is held.
    pub fn needs_rebuild(&self, p: &Particles) -> bool {
        if self.x_ref.len() != p.n_fluid {
            return true;
        }
        if let Some(moved) = self.moved {
            return moved;
        }
        let skin = self.skin_test();
        (0..p.n_fluid).into_par_iter().any(|i| skin.moved(i, p.x[i], p.z[i]))
    }

    /// The test of [`Self::needs_rebuild`] per particle, for a pass that moves the
    /// particles and tests them on its way (then [`Self::set_moved`]).
    pub fn skin_test(&self) -> SkinTest<'_> {
        SkinTest { x_ref: &self.x_ref, z_ref: &self.z_ref, lim2: 0.25 * self.skin * self.skin }
    }

    /// Record whether some fluid particle, at the positions just written, moved
    /// more than skin/2 since the last build (every particle tested with
    /// [`Self::skin_test`]): the next [`Self::needs_rebuild`] answers it without a
    /// pass of its own. A build drops it; so must whoever moves the particles
    /// otherwise ([`Self::forget_moved`]).
    pub fn set_moved(&mut self, moved: bool) {
        self.moved = Some(moved);
    }

    /// Drop the answer of [`Self::set_moved`] (the positions changed since).
    pub fn forget_moved(&mut self) {
        self.moved = None;
    }

    /// All neighbours of fluid particle i (fluid first, then walls), each part ascending.
    #[inline(always)]
    pub fn list(&self, i: usize) -> &[u32] {
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }
    /// Fluid neighbours of i.
    #[inline(always)]
    pub fn fluid(&self, i: usize) -> &[u32] {
        &self.items[self.start[i] as usize..self.fluid_end[i] as usize]
    }
    /// Wall neighbours of i.
    #[inline(always)]
    pub fn walls(&self, i: usize) -> &[u32] {
        &self.items[self.fluid_end[i] as usize..self.start[i + 1] as usize]
    }
    /// Offset of fluid particle i's list in [`Self::items`].
    #[inline(always)]
    pub fn offset(&self, i: usize) -> usize {
        self.start[i] as usize
    }
    /// Every list entry, particle by particle.
    pub fn items(&self) -> &[u32] {
        &self.items
    }
    /// Which build made the present lists: unique within the process (0 before
    /// the first build), so that what is derived from them ([`Mirrors`]) can tell
    /// whether it is current.
    pub fn build_id(&self) -> u64 {
        self.build_id
    }
    /// Per-entry buffers `a` and `b` (each empty or one slot per entry of
    /// [`Self::items`]) cut into the runs of consecutive tasks of `rows` fluid
    /// particles: (the task's first particle, its rows' slots of `a`, of `b`),
    /// disjoint, so that parallel tasks fill them.
    pub fn row_tasks<'a, A, B>(&self, rows: usize, mut a: &'a mut [A], mut b: &'a mut [B]) -> Vec<(usize, &'a mut [A], &'a mut [B])> {
        let n = self.len();
        let mut tasks = Vec::with_capacity(n.div_ceil(rows));
        let mut at = 0;
        for first in (0..n).step_by(rows) {
            let end = self.offset((first + rows).min(n));
            let run = |len: usize| if len == 0 { 0 } else { end - at };
            let (ka, kb) = (run(a.len()), run(b.len()));
            let (ta, rest_a) = std::mem::take(&mut a).split_at_mut(ka);
            let (tb, rest_b) = std::mem::take(&mut b).split_at_mut(kb);
            tasks.push((first, ta, tb));
            (a, b, at) = (rest_a, rest_b, end);
        }
        tasks
    }
    /// Number of fluid particles the lists are for.
    pub fn len(&self) -> usize {
        self.fluid_end.len()
    }
    pub fn is_empty(&self) -> bool {
        self.fluid_end.is_empty()
    }
    /// Mean number of neighbours per fluid particle within the search radius.
    pub fn mean_neighbours(&self) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        self.items.len() as f64 / self.len() as f64
    }
}

/// The skin test of one particle against the positions of the last build.
#[derive(Debug, Clone, Copy)]
pub struct SkinTest<'a> {
    x_ref: &'a [f64],
    z_ref: &'a [f64],
    lim2: f64,
}

impl SkinTest<'_> {
    /// Whether fluid particle i at (x, z) [m] lies more than skin/2 from its
    /// position at the last build (true for a particle the build did not hold).
    #[inline(always)]
    pub fn moved(&self, i: usize, x: f64, z: f64) -> bool {
        match (self.x_ref.get(i), self.z_ref.get(i)) {
            (Some(&x0), Some(&z0)) => {
                let (dx, dz) = (x - x0, z - z0);
                dx * dx + dz * dz > self.lim2
            }
            _ => true,
        }
    }
}

impl HeapBytes for NeighbourList {
    fn heap_bytes(&self) -> usize {
        let chunks: usize = self.chunks.iter().map(|(a, b)| vec_bytes(a) + vec_bytes(b)).sum();
        vec_bytes(&self.start) + vec_bytes(&self.fluid_end) + vec_bytes(&self.items) + vec_bytes(&self.x_ref) + vec_bytes(&self.z_ref) + self.cells.heap_bytes() + chunks + vec_bytes(&self.chunks)
    }
}
