//! Still-water metrics (FORMULATION §5; Zamanipour et al. 2017 eq. 26, Tables 1–2).
//!
//! For each water particle i, Z_i = p_i/(ρ_0,w g)/L is its pressure head and Z*_i
//! the hydrostatic head at its height, (ρ_0,a g (z_top − z_s) + ρ_0,w g (z_s − z_i))
//! /(ρ_0,w g)/L, with z_s the still-water level, z_top the top of the air and L the
//! tank height (a = 1 m in the paper). Then
//!
//! - mean error (26): `err = (1/n) Σ |Z*_i − Z_i| · 100 %` (Table 1);
//! - relative error: `(1/n') Σ |Z*_i − Z_i| / Z*_i · 100 %` (Table 2), over the n'
//!   water particles with Z*_i > 0 (those above the still-water level are counted
//!   in `excluded_above_level` and left out; nothing else is excluded);
//! - air-referenced mean error (not in the paper): (26) against the hydrostatic
//!   column shifted by the air's mean excess pressure, `Z*_i + (p̄_air − p̄*_air)
//!   /(ρ_0,w g L)`, p̄*_air the mean hydrostatic pressure at the air particles. A
//!   closed tank has no pressure datum of its own: a small change of the air's
//!   volume Σ m/ρ (the discrete continuity equation does not conserve it) moves
//!   the pressure level of the whole tank, and this error is what remains of (26)
//!   once that level is taken from the air rather than from P = 0 at the lid.

use crate::particles::{Particles, Phase};

/// The hydrostatic column the errors are measured against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticColumn {
    /// Still-water level z_s [m].
    pub level: f64,
    /// Top of the air z_top [m] (P = 0 there).
    pub top: f64,
    /// Length L the heads are divided by [m] (tank height).
    pub length: f64,
    /// ρ_0 of water and air [kg/m³].
    pub rho_water: f64,
    pub rho_air: f64,
    /// Gravity [m/s²].
    pub g: f64,
}

impl HydrostaticColumn {
    /// Hydrostatic pressure [Pa] at height z.
    pub fn pressure(&self, z: f64) -> f64 {
        if z <= self.level {
            self.g * (self.rho_air * (self.top - self.level) + self.rho_water * (self.level - z))
        } else {
            self.g * self.rho_air * (self.top - z)
        }
    }
    /// Normalised hydrostatic head Z* at height z [-].
    pub fn head(&self, z: f64) -> f64 {
        self.head_of_pressure(self.pressure(z))
    }
    /// Normalised pressure head p/(ρ_0,w g L) of a pressure p [Pa] [-].
    pub fn head_of_pressure(&self, p: f64) -> f64 {
        p / (self.rho_water * self.g) / self.length
    }
}

/// Errors of one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticErrors {
    /// Mean error (26) [%].
    pub mean_error_percent: f64,
    /// Relative error (Table 2) [%].
    pub relative_error_percent: f64,
    /// Water particles measured.
    pub n_water: usize,
    /// Water particles above the still-water level, left out of the relative error.
    pub excluded_above_level: usize,
}

/// Compute both errors over the water particles of `p`.
pub fn hydrostatic_errors(p: &Particles, col: &HydrostaticColumn) -> HydrostaticErrors {
    let (mut sum_abs, mut n) = (0.0, 0usize);
    let (mut sum_rel, mut n_rel, mut excluded) = (0.0, 0usize, 0usize);
    for i in 0..p.n_fluid {
        if p.phase[i] != Phase::Water {
            continue;
        }
        let z_star = col.head(p.z[i]);
        let z_sph = col.head_of_pressure(p.p[i]);
        let d = (z_star - z_sph).abs();
        sum_abs += d;
        n += 1;
        if p.z[i] < col.level && z_star > 0.0 {
            sum_rel += d / z_star;
            n_rel += 1;
        } else {
            excluded += 1;
        }
    }
    HydrostaticErrors {
        mean_error_percent: if n > 0 { 100.0 * sum_abs / n as f64 } else { f64::NAN },
        relative_error_percent: if n_rel > 0 { 100.0 * sum_rel / n_rel as f64 } else { f64::NAN },
        n_water: n,
        excluded_above_level: excluded,
    }
}

/// Mean error (26) [%] against the hydrostatic column shifted by the air's mean
/// excess pressure p̄_air − p̄*_air (see the module doc); NaN without water or air.
pub fn air_referenced_mean_error(p: &Particles, col: &HydrostaticColumn) -> f64 {
    let (mut excess, mut n_air) = (0.0, 0usize);
    for i in 0..p.n_fluid {
        if p.phase[i] == Phase::Air {
            excess += p.p[i] - col.pressure(p.z[i]);
            n_air += 1;
        }
    }
    if n_air == 0 {
        return f64::NAN;
    }
    let shift = col.head_of_pressure(excess / n_air as f64);
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..p.n_fluid {
        if p.phase[i] == Phase::Water {
            sum += (col.head(p.z[i]) + shift - col.head_of_pressure(p.p[i])).abs();
            n += 1;
        }
    }
    if n == 0 {
        f64::NAN
    } else {
        100.0 * sum / n as f64
    }
}

/// Σ 1/ρ_i [m³/kg] over the fluid particles of one phase. Every particle of a
/// phase has the same mass ρ_0Δx² (set-up), so the ratio of this sum at two times
/// is that of the phase's volume Σ m/ρ (and frames, which carry no mass, give it).
pub fn specific_volume_sum(p: &Particles, ph: Phase) -> f64 {
    (0..p.n_fluid).filter(|&i| p.phase[i] == ph).map(|i| 1.0 / p.rho[i]).sum()
}

/// One sample of the centreline profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Height [m].
    pub z: f64,
    /// Particle pressure [Pa].
    pub p: f64,
    /// Hydrostatic pressure at z [Pa].
    pub p_hydrostatic: f64,
    pub phase: Phase,
}

/// Fluid particles within `half_width` of the vertical line x = `xc`, by height.
pub fn centreline_profile(p: &Particles, col: &HydrostaticColumn, xc: f64, half_width: f64) -> Vec<ProfilePoint> {
    let mut v: Vec<ProfilePoint> = (0..p.n_fluid)
        .filter(|&i| (p.x[i] - xc).abs() <= half_width)
        .map(|i| ProfilePoint { z: p.z[i], p: p.p[i], p_hydrostatic: col.pressure(p.z[i]), phase: p.phase[i] })
        .collect();
    v.sort_by(|a, b| a.z.total_cmp(&b.z));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column() -> HydrostaticColumn {
        HydrostaticColumn { level: 0.5, top: 1.0, length: 1.0, rho_water: 1000.0, rho_air: 1.2, g: 9.81 }
    }

    #[test]
    fn exact_hydrostatic_state_has_zero_error() {
        let col = column();
        let mut p = Particles::default();
        for k in 0..10 {
            let z = 0.025 + 0.05 * k as f64;
            p.push_fluid(0.5, z, 1000.0, 1.0, Phase::Water);
        }
        p.push_fluid(0.5, 0.8, 1.2, 1.0, Phase::Air);
        for i in 0..p.n_fluid {
            p.p[i] = col.pressure(p.z[i]);
        }
        let e = hydrostatic_errors(&p, &col);
        assert_eq!(e.n_water, 10);
        assert!(e.mean_error_percent < 1e-12 && e.relative_error_percent < 1e-12);
        assert!((col.pressure(0.0) - 9.81 * (1.2 * 0.5 + 500.0)).abs() < 1e-9);
    }

    #[test]
    fn known_offsets_give_known_errors() {
        let col = column();
        let mut p = Particles::default();
        // two particles with head errors 0.01 and 0.03 (in units of L)
        p.push_fluid(0.5, 0.25, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.5, 0.45, 1000.0, 1.0, Phase::Water);
        p.p[0] = col.pressure(0.25) + 0.01 * 1000.0 * 9.81;
        p.p[1] = col.pressure(0.45) - 0.03 * 1000.0 * 9.81;
        let e = hydrostatic_errors(&p, &col);
        assert!((e.mean_error_percent - 2.0).abs() < 1e-9);
        let expect_rel = 100.0 * 0.5 * (0.01 / col.head(0.25) + 0.03 / col.head(0.45));
        assert!((e.relative_error_percent - expect_rel).abs() < 1e-9);
    }

    #[test]
    fn air_referenced_error_removes_a_uniform_offset_only() {
        let col = column();
        let mut p = Particles::default();
        p.push_fluid(0.5, 0.25, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.5, 0.45, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.5, 0.7, 1.2, 1.0, Phase::Air);
        p.push_fluid(0.5, 0.9, 1.2, 1.0, Phase::Air);
        // the whole tank 300 Pa above hydrostatic: (26) sees it, the air-referenced error does not
        for i in 0..p.n_fluid {
            p.p[i] = col.pressure(p.z[i]) + 300.0;
        }
        let e = hydrostatic_errors(&p, &col);
        assert!((e.mean_error_percent - 100.0 * 300.0 / 9810.0).abs() < 1e-9);
        assert!(air_referenced_mean_error(&p, &col) < 1e-12);
        // a water-only error of 0.01 head on top of it is still measured
        p.p[0] += 0.01 * 1000.0 * 9.81;
        assert!((air_referenced_mean_error(&p, &col) - 0.5).abs() < 1e-9);
        assert!((specific_volume_sum(&p, Phase::Air) - 2.0 / 1.2).abs() < 1e-12);
    }

    #[test]
    fn profile_is_sorted_and_banded() {
        let col = column();
        let mut p = Particles::default();
        p.push_fluid(0.5, 0.3, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.51, 0.1, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.7, 0.2, 1000.0, 1.0, Phase::Water);
        let v = centreline_profile(&p, &col, 0.5, 0.02);
        assert_eq!(v.len(), 2);
        assert!(v[0].z < v[1].z);
    }
}
