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
        self.push_raw(x, z, 0.0, 0.0, Phase::Wall, nx, nz);
    }
    #[allow(clippy::too_many_arguments)]
    fn push_raw(&mut self, x: f64, z: f64, rho: f64, mass: f64, phase: Phase, nx: f64, nz: f64) {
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
    /// Number of particles of each phase (water, air, wall).
    pub fn count(&self, phase: Phase) -> usize {
        self.phase.iter().filter(|&&p| p == phase).count()
    }
    /// Total mass of one phase [kg/m], summed in index order (deterministic).
    pub fn total_mass(&self, phase: Phase) -> f64 {
        self.phase
            .iter()
            .zip(&self.mass)
            .filter(|(p, _)| **p == phase)
            .map(|(_, m)| *m)
            .sum()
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
