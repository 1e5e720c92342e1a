//! XSPH velocity correction (Monaghan 1989), an option beyond Zamanipour et al.
//! (2017) (`numerics.xsph` = ε, 0 by default): particles move with
//! `v_i + ε Σ_j (m_j/ρ̄_ij)(v_j − v_i) W_ij`, ρ̄_ij = ½(ρ_i + ρ_j), summed over
//! neighbours of the same phase. The pass sums Σ_j (m_j/ρ̄_ij)(v_j − v_i)W_ij; the
//! scheme multiplies it by ε once per particle.

use crate::kernel::Wendland;
use crate::params::SolverParams;
use crate::physics::pair::{Fields, Own, Pair, PairTerm, Sums};

/// The XSPH term of a scheme's pass list.
#[derive(Debug, Clone, Copy)]
pub struct Xsph {
    /// ε [-].
    pub epsilon: f64,
    /// h [m].
    pub h: f64,
}

impl Xsph {
    /// The term, or None when ε = 0.
    pub fn from_params(params: &SolverParams) -> Option<Self> {
        (params.xsph != 0.0).then_some(Self { epsilon: params.xsph, h: params.h })
    }
}

impl PairTerm for Xsph {
    #[inline(always)]
    fn add(&self, i: &Own, j: &Pair, _: &Fields, s: &mut Sums) {
        if j.same {
            let w = Wendland::w(j.r2.sqrt(), self.h) * j.m / (0.5 * (i.rho + j.rho));
            let w = if j.inside() { w } else { 0.0 };
            s.xsph_vx -= w * j.vx;
            s.xsph_vz -= w * j.vz;
        }
    }

    fn describe(&self, out: &mut Vec<String>) {
        out.push(format!("XSPH (Monaghan 1989), same phase, ε = {}", self.epsilon));
    }
}
