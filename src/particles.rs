//! Particles as a structure of arrays (salva style), with a phase tag.
//!
//! Fluid particles (water, air) occupy indices `0..n_fluid`; boundary (wall)
//! particles follow at `n_fluid..len()`. Each particle's mass is
//! `ρ_0,phase · Δx²`, fixed for the run (Zamanipour et al. 2017, §2).

use serde::{Deserialize, Serialize};

/// Phase tag of a particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    Water = 0,
    Air = 1,
    Wall = 2,
}

impl Phase {
    /// Name used in output files and case files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Water => "water",
            Phase::Air => "air",
            Phase::Wall => "wall",
        }
    }
    /// Index into per-fluid-phase tables (water 0, air 1). Walls have none.
    #[inline(always)]
    pub fn fluid_index(self) -> usize {
        self as usize
    }
    pub const FLUIDS: [Phase; 2] = [Phase::Water, Phase::Air];
    pub const ALL: [Phase; 3] = [Phase::Water, Phase::Air, Phase::Wall];
}

/// Reusable buffers of [`Particles::reorder_fluid`].
#[derive(Debug, Clone, Default)]
pub struct ReorderScratch {
    f: Vec<f64>,
    phase: Vec<Phase>,
    id: Vec<u32>,
}

/// Put `v[..order.len()]` in the order `order` (position k takes the value now at
/// `order[k]`), through the reused storage `tmp`.
pub fn permute<T: Copy>(v: &mut [T], order: &[u32], tmp: &mut Vec<T>) {
    tmp.clear();
    tmp.extend(order.iter().map(|&o| v[o as usize]));
    v[..order.len()].copy_from_slice(tmp);
}

/// Structure of arrays. All vectors have length `len()`. Serialisable as a whole
/// (checkpoints store every field, so a field added here is saved and restored
/// without further code).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Position x [m].
    pub x: Vec<f64>,
    /// Position z [m] (vertical, gravity along −z).
    pub z: Vec<f64>,
    /// Velocity x [m/s].
    pub vx: Vec<f64>,
    /// Velocity z [m/s].
    pub vz: Vec<f64>,
    /// Density [kg/m³].
    pub rho: Vec<f64>,
    /// Pressure [Pa] (from the equation of state).
    pub p: Vec<f64>,
    /// Mass [kg/m] (per unit depth in 2D).
    pub mass: Vec<f64>,
    /// Concentration C [kg/m³] (eqs. 21–23); 0 unless the case sets a field.
    pub conc: Vec<f64>,
    /// Phase tag.
    pub phase: Vec<Phase>,
    /// Wall normal x (into the fluid); zero for fluid particles.
    pub nx: Vec<f64>,
    /// Wall normal z (into the fluid); zero for fluid particles.
    pub nz: Vec<f64>,
    /// Number of fluid particles; they come first.
    pub n_fluid: usize,
    /// Index of each particle in the order it was set up (the time loop
    /// re-sorts fluid particles by cell; frames are written in this order).
    #[serde(default)]
    pub id: Vec<u32>,
    /// Per wall particle (index k − n_fluid): free-slip (no viscous stress).
    /// Empty (all no-slip) in a checkpoint written before it existed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wall_slip: Vec<bool>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Append a fluid particle. Must be called before any wall particle is added.
    pub fn push_fluid(&mut self, x: f64, z: f64, rho: f64, mass: f64, phase: Phase) {
        assert_eq!(self.n_fluid, self.len(), "fluid particles must precede walls");
        debug_assert!(phase != Phase::Wall);
        self.push_raw(x, z, rho, mass, phase, 0.0, 0.0);
        self.n_fluid += 1;
    }
    /// Append a wall particle with its unit normal pointing into the fluid.
    pub fn push_wall(&mut self, x: f64, z: f64, nx: f64, nz: f64) {
        self.push_wall_slip(x, z, nx, nz, false);
    }
    /// Append a wall particle, free-slip when `slip` (see [`Particles::wall_slip`]).
    pub fn push_wall_slip(&mut self, x: f64, z: f64, nx: f64, nz: f64, slip: bool) {
        self.push_raw(x, z, 0.0, 0.0, Phase::Wall, nx, nz);
        if slip || !self.wall_slip.is_empty() {
            self.wall_slip.resize(self.len() - self.n_fluid - 1, false);
            self.wall_slip.push(slip);
        }
    }
    /// Whether wall particle k (an index into the arrays, ≥ n_fluid) is free-slip.
    #[inline(always)]
    pub fn is_slip(&self, k: usize) -> bool {
        self.wall_slip.get(k - self.n_fluid).copied().unwrap_or(false)
    }
    #[allow(clippy::too_many_arguments)]
    fn push_raw(&mut self, x: f64, z: f64, rho: f64, mass: f64, phase: Phase, nx: f64, nz: f64) {
        self.id.push(self.x.len() as u32);
        self.x.push(x);
        self.z.push(z);
        self.vx.push(0.0);
        self.vz.push(0.0);
        self.rho.push(rho);
        self.p.push(0.0);
        self.mass.push(mass);
        self.conc.push(0.0);
        self.phase.push(phase);
        self.nx.push(nx);
        self.nz.push(nz);
    }
    /// Put the fluid particles in the order `order` (new position k holds the
    /// particle now at `order[k]`, a permutation of 0..n_fluid); walls stay.
    /// `scratch` is reused storage (no allocation once sized).
    pub fn reorder_fluid(&mut self, order: &[u32], scratch: &mut ReorderScratch) {
        let n = self.n_fluid;
        assert_eq!(order.len(), n);
        for v in [&mut self.x, &mut self.z, &mut self.vx, &mut self.vz, &mut self.rho, &mut self.p, &mut self.mass, &mut self.conc, &mut self.nx, &mut self.nz] {
            permute(v, order, &mut scratch.f);
        }
        permute(&mut self.phase, order, &mut scratch.phase);
        permute(&mut self.id, order, &mut scratch.id);
    }

    /// Whether every particle is at its set-up index.
    pub fn in_setup_order(&self) -> bool {
        self.id.iter().enumerate().all(|(k, &i)| i as usize == k)
    }

    /// Position of each set-up index: `position()[id] = current index`.
    pub fn positions(&self) -> Vec<usize> {
        let mut pos = vec![0; self.id.len()];
        for (k, &i) in self.id.iter().enumerate() {
            pos[i as usize] = k;
        }
        pos
    }

    /// A copy in set-up order (allocating: for output, not for the time loop).
    pub fn to_setup_order(&self) -> Particles {
        let pos = self.positions();
        let take = |v: &Vec<f64>| pos.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        Particles {
            x: take(&self.x),
            z: take(&self.z),
            vx: take(&self.vx),
            vz: take(&self.vz),
            rho: take(&self.rho),
            p: take(&self.p),
            mass: take(&self.mass),
            conc: take(&self.conc),
            phase: pos.iter().map(|&k| self.phase[k]).collect(),
            nx: take(&self.nx),
            nz: take(&self.nz),
            n_fluid: self.n_fluid,
            id: (0..self.id.len() as u32).collect(),
            wall_slip: self.wall_slip.clone(),
        }
    }

    /// A per-fluid-particle field in set-up order.
    pub fn fluid_field_in_setup_order(&self, v: &[f64]) -> Vec<f64> {
        let pos = self.positions();
        pos[..self.n_fluid.min(v.len())].iter().map(|&k| v[k]).collect()
    }

    /// Number of particles of each phase (water, air, wall).
    pub fn count(&self, phase: Phase) -> usize {
        self.phase.iter().filter(|&&p| p == phase).count()
    }
    /// Total mass of one phase [kg/m], summed in set-up order (`id`), so that a
    /// re-sort of particles of unequal mass does not change the sum's rounding.
    pub fn total_mass(&self, phase: Phase) -> f64 {
        let mut m: Vec<(u32, f64)> = (0..self.len()).filter(|&i| self.phase[i] == phase).map(|i| (self.id.get(i).copied().unwrap_or(i as u32), self.mass[i])).collect();
        m.sort_unstable_by_key(|&(id, _)| id);
        m.iter().map(|&(_, m)| m).sum()
    }
    /// Total solute Σ_i C_i V_i, V_i = m_i/ρ_i [kg/m per unit depth], over the
    /// fluid particles in index order (deterministic).
    pub fn total_solute(&self) -> f64 {
        (0..self.n_fluid).map(|i| self.conc[i] * self.mass[i] / self.rho[i]).sum()
    }
    /// Largest fluid speed [m/s].
    pub fn max_fluid_speed(&self) -> f64 {
        (0..self.n_fluid)
            .map(|i| (self.vx[i] * self.vx[i] + self.vz[i] * self.vz[i]).sqrt())
            .fold(0.0, f64::max)
    }
}

/// The volume V_i = m_i/ρ_i of every fluid particle [m²] (one division per
/// particle, reused by every pair term of an evaluation).
pub fn fluid_volumes(p: &Particles, out: &mut Vec<f64>) {
    use rayon::prelude::*;
    out.resize(p.n_fluid, 0.0);
    let (m, rho) = (&p.mass, &p.rho);
    out.par_iter_mut().enumerate().for_each(|(i, v)| *v = m[i] / rho[i]);
}

impl crate::memory::HeapBytes for Particles {
    fn heap_bytes(&self) -> usize {
        use crate::memory::vec_bytes;
        [&self.x, &self.z, &self.vx, &self.vz, &self.rho, &self.p, &self.mass, &self.conc, &self.nx, &self.nz]
            .iter()
            .map(|v| vec_bytes(v))
            .sum::<usize>()
            + vec_bytes(&self.phase)
            + vec_bytes(&self.id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn fluid_then_walls() {
        let mut p = Particles::default();
        p.push_fluid(0.0, 0.0, 1000.0, 0.4, Phase::Water);
        p.push_fluid(0.1, 0.0, 1.2, 0.00048, Phase::Air);
        p.push_wall(0.0, -0.01, 0.0, 1.0);
        assert_eq!(p.n_fluid, 2);
        assert_eq!(p.len(), 3);
        assert_eq!(p.count(Phase::Wall), 1);
        assert_eq!(p.total_mass(Phase::Water), 0.4);
    }
    #[test]
    #[should_panic]
    fn fluid_after_wall_panics() {
        let mut p = Particles::default();
        p.push_wall(0.0, -0.01, 0.0, 1.0);
        p.push_fluid(0.0, 0.0, 1000.0, 0.4, Phase::Water);
    }
}
