//! The colour function of the light phase smoothed by the kernel,
//! c̄(x, z) = Σ_j c_j W(|x − x_j|, h) / Σ_j W(|x − x_j|, h) over fluid particles,
//! c = 1 on light (air) particles and 0 on heavy ones (Shepard-normalised, so
//! equal particle volumes are assumed and the level c̄ = ½ lies half-way between
//! the phases' particles). Where the interface analyses find the bubble's surface.

use crate::kernel::{Wendland, SUPPORT};
use crate::particles::{Particles, Phase};
use std::collections::HashMap;

/// The smoothing length over Δx the interface analyses use: wider than the
/// flow's kernel (h/Δx 1.3), because the ½ level of a colour smoothed over
/// 1.3 Δx still follows the particles' staircase (a lattice circle's contour is
/// then 2.3 % too long, against 0.4 % at 2.5 Δx).
pub const SMOOTHING_PER_DX: f64 = 2.5;

/// The smoothed colour of one particle state, with its particles binned in
/// square cells of the kernel's support.
pub struct ColourField<'a> {
    p: &'a Particles,
    h: f64,
    cell: f64,
    bins: HashMap<(i64, i64), Vec<usize>>,
}

impl<'a> ColourField<'a> {
    /// The field of the fluid particles of `p`, smoothing length `h` [m].
    pub fn new(p: &'a Particles, h: f64) -> Self {
        let cell = SUPPORT * h;
        let mut bins: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for i in 0..p.n_fluid {
            bins.entry(((p.x[i] / cell).floor() as i64, (p.z[i] / cell).floor() as i64)).or_default().push(i);
        }
        ColourField { p, h, cell, bins }
    }

    /// c̄ at (x, z) [-]; 0 where no particle is within the kernel's support.
    pub fn at(&self, x: f64, z: f64) -> f64 {
        let (cx, cz) = ((x / self.cell).floor() as i64, (z / self.cell).floor() as i64);
        let (mut num, mut den) = (0.0, 0.0);
        for a in cx - 1..=cx + 1 {
            for b in cz - 1..=cz + 1 {
                for &j in self.bins.get(&(a, b)).map_or(&[][..], |v| v.as_slice()) {
                    let w = Wendland::w((self.p.x[j] - x).hypot(self.p.z[j] - z), self.h);
                    den += w;
                    if self.p.phase[j] == Phase::Air {
                        num += w;
                    }
                }
            }
        }
        if den > 0.0 { num / den } else { 0.0 }
    }
}

/// For the interface analyses' tests: an n × n square lattice of spacing Δx
/// from the origin (unit density and mass), light where `light(x, z)` holds.
#[cfg(test)]
pub(crate) fn test_lattice(dx: f64, n: usize, light: impl Fn(f64, f64) -> bool) -> Particles {
    let mut p = Particles::default();
    for i in 0..n {
        for k in 0..n {
            let (x, z) = ((i as f64 + 0.5) * dx, (k as f64 + 0.5) * dx);
            p.push_fluid(x, z, 1.0, 1.0, if light(x, z) { Phase::Air } else { Phase::Water });
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_is_one_in_the_light_phase_zero_in_the_heavy_and_half_between() {
        let dx = 0.1;
        let p = test_lattice(dx, 20, |x, _| x < 1.0);
        let c = ColourField::new(&p, 1.3 * dx);
        assert_eq!(c.at(0.5, 1.0), 1.0);
        assert_eq!(c.at(1.5, 1.0), 0.0);
        assert!((c.at(1.0, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(c.at(5.0, 5.0), 0.0);
    }
}
