//! Tait equation of state per phase, Zamanipour et al. (2017) eq. (24):
//! `P = β[(ρ/ρ_0)^γ − 1]`, `β = ρ_0 c_0²/γ`, with its inverse and the local sound
//! speed `c = √(dP/dρ) = c_0 (ρ/ρ_0)^((γ−1)/2)`.

use crate::params::PhaseConstants;

/// β = ρ_0 c_0² / γ [Pa].
pub fn tait_beta(rho0: f64, c0: f64, gamma: f64) -> f64 {
    rho0 * c0 * c0 / gamma
}

/// c_0 = √(γβ/ρ_0) [m/s], the inverse of [`tait_beta`].
pub fn tait_c0(rho0: f64, beta: f64, gamma: f64) -> f64 {
    (gamma * beta / rho0).sqrt()
}

/// Pressure [Pa] from density [kg/m³].
#[inline(always)]
pub fn tait_pressure(rho: f64, k: &PhaseConstants) -> f64 {
    k.beta * ((rho / k.rho0).powf(k.gamma) - 1.0)
}

/// Density [kg/m³] from pressure [Pa]: the inverse of [`tait_pressure`].
/// Requires `p > −β` (otherwise there is no positive density).
pub fn tait_density(p: f64, k: &PhaseConstants) -> f64 {
    k.rho0 * (1.0 + p / k.beta).powf(1.0 / k.gamma)
}

/// Local sound speed [m/s].
#[inline(always)]
pub fn sound_speed(rho: f64, k: &PhaseConstants) -> f64 {
    k.c0 * (rho / k.rho0).powf(0.5 * (k.gamma - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    fn water() -> PhaseConstants {
        let c0 = 22.15;
        PhaseConstants { rho0: 1000.0, gamma: 7.0, beta: tait_beta(1000.0, c0, 7.0), c0, nu: 1e-6, diffusivity: 0.0 }
    }
    #[test]
    fn round_trip() {
        let k = water();
        for &rho in &[990.0, 1000.0, 1003.3, 1020.0] {
            let p = tait_pressure(rho, &k);
            let back = tait_density(p, &k);
            assert!((back - rho).abs() < 1e-9 * rho, "{rho} -> {p} -> {back}");
        }
        assert_eq!(tait_pressure(1000.0, &k), 0.0);
        assert!((tait_c0(1000.0, k.beta, 7.0) - k.c0).abs() < 1e-12);
    }
    #[test]
    fn sound_speed_is_dp_drho() {
        let k = water();
        let rho = 1005.0;
        let e = 1e-4;
        let dpdrho = (tait_pressure(rho + e, &k) - tait_pressure(rho - e, &k)) / (2.0 * e);
        assert!((dpdrho.sqrt() - sound_speed(rho, &k)).abs() < 1e-6);
    }
    #[test]
    fn equal_beta_gives_air_sound_speed_ratio() {
        // β_air = β_water makes c_air/c_water = √(γ_a ρ_w/(γ_w ρ_a)) ≈ 12.9.
        let k = water();
        let c_air = tait_c0(1.2, k.beta, 1.4);
        assert!((c_air / k.c0 - (1.4 * 1000.0 / (7.0 * 1.2) as f64).sqrt()).abs() < 1e-12);
        assert!((c_air / k.c0 - 12.91).abs() < 0.01);
    }
}
