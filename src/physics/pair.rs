//! What every term of the fused force pass sees (`crate::rates`, the terms chosen
//! by `crate::scheme`): fluid particle i ([`Own`]), one fluid neighbour j with the
//! pair's geometry computed once ([`Pair`]), the fields computed in the passes
//! before ([`Fields`]), and the sums the terms add to ([`Sums`]). A term joins a
//! scheme by implementing one of three traits: [`PairCore`] (density rate and
//! momentum bracket, eqs. 5–8 or their Riemann form), [`PairTerm`] (an optional
//! pair sum: δ-SPH, the solute flux (23), XSPH) or [`WallTerm`] (a wall model).

use crate::kernel::GradFactor;
use crate::params::PhaseConstants;
use crate::particles::Particles;
use crate::physics::eos::sound_speed;
use crate::physics::surface_tension::InterfaceFields;

/// The fields of one evaluation that the terms read.
#[derive(Debug, Clone, Copy)]
pub struct Fields<'a> {
    pub p: &'a Particles,
    /// Fluid volumes V_j = m_j/ρ_j [m²].
    pub volume: &'a [f64],
    /// Sound speeds c_j [m/s] (`rates::particle_fields`); empty: computed where needed.
    pub sound: &'a [f64],
    /// Concentration normalisation N_j [-]; empty: N̄_ij = 1.
    pub conc_norm: &'a [f64],
    /// Colour, normal and curvature fields (read by the CSF term only, when σ > 0).
    pub interface: Option<&'a InterfaceFields>,
    /// Renormalised density gradients ⟨∇ρ⟩^L_j [kg/m⁴] (`physics::density_gradient`;
    /// read by δ-SPH's consistent form only, empty otherwise).
    pub density_gradient: &'a [[f64; 2]],
}

impl Fields<'_> {
    /// The state of fluid particle i, with c_i from [`Fields::sound`].
    #[inline(always)]
    pub fn own(&self, i: usize, phases: &[PhaseConstants; 2]) -> Own {
        let p = self.p;
        let phase = p.phase[i].fluid_index();
        let c = self.sound(i, p.rho[i], &phases[phase]);
        Own { i, x: p.x[i], z: p.z[i], vx: p.vx[i], vz: p.vz[i], rho: p.rho[i], p: p.p[i], m: p.mass[i], c, phase }
    }

    /// Neighbour j of `i`, with F from `grad` (the values `neighbours::PairKernel`
    /// holds). Outside the support (|r_ij|² ≥ `r_max2` or F = 0: the Verlet
    /// skin's entries) F is set to 0, so [`Pair::inside`] is false, instead of a
    /// branch per pair that the processor mispredicts (a skin entry falls at a
    /// random place in a list): every term is proportional to F or W, so such a
    /// pair adds exact zeros, and the terms not so (the CFL's viscous speed,
    /// XSPH's W) select on `inside()`.
    #[inline(always)]
    pub fn pair(&self, i: &Own, j: usize, grad: &GradFactor, r_max2: f64) -> Pair {
        let p = self.p;
        let rx = i.x - p.x[j];
        let rz = i.z - p.z[j];
        let r2 = rx * rx + rz * rz;
        let f = grad.at(r2.sqrt());
        let f = if r2 < r_max2 { f } else { 0.0 };
        let (gx, gz) = (f * rx, f * rz);
        let (vx, vz) = (i.vx - p.vx[j], i.vz - p.vz[j]);
        let phase = p.phase[j].fluid_index();
        Pair {
            j,
            rx,
            rz,
            r2,
            f,
            gx,
            gz,
            vx,
            vz,
            v_dot_grad: vx * gx + vz * gz,
            v_dot_r: vx * rx + vz * rz,
            rho: p.rho[j],
            p: p.p[j],
            m: p.mass[j],
            phase,
            same: phase == i.phase,
        }
    }

    /// c_j [m/s] of fluid particle j at density `rho` [kg/m³], phase constants `k`.
    #[inline(always)]
    pub fn sound(&self, j: usize, rho: f64, k: &PhaseConstants) -> f64 {
        if self.sound.is_empty() {
            sound_speed(rho, k)
        } else {
            self.sound[j]
        }
    }
}

/// Fluid particle i: its state, read once per particle.
#[derive(Debug, Clone, Copy)]
pub struct Own {
    /// Index into the particle arrays.
    pub i: usize,
    /// Position [m].
    pub x: f64,
    pub z: f64,
    /// Velocity [m/s].
    pub vx: f64,
    pub vz: f64,
    /// Density [kg/m³] and pressure [Pa].
    pub rho: f64,
    pub p: f64,
    /// Mass m_i [kg/m].
    pub m: f64,
    /// Sound speed c_i [m/s].
    pub c: f64,
    /// Fluid phase index (0 water, 1 air).
    pub phase: usize,
}

/// One fluid neighbour j of i, with the pair's geometry.
#[derive(Debug, Clone, Copy)]
pub struct Pair {
    /// Index into the particle arrays.
    pub j: usize,
    /// r_ij = r_i − r_j [m] and |r_ij|² [m²].
    pub rx: f64,
    pub rz: f64,
    pub r2: f64,
    /// Kernel gradient factor F [1/m⁴] (∇_iW_ij = F r_ij) and ∇_iW_ij [1/m³].
    pub f: f64,
    pub gx: f64,
    pub gz: f64,
    /// v_ij = v_i − v_j [m/s].
    pub vx: f64,
    pub vz: f64,
    /// v_ij·∇_iW_ij [1/(m² s)] and v_ij·r_ij [m²/s].
    pub v_dot_grad: f64,
    pub v_dot_r: f64,
    /// ρ_j [kg/m³], p_j [Pa], m_j [kg/m].
    pub rho: f64,
    pub p: f64,
    pub m: f64,
    /// Fluid phase index of j, and whether it is i's.
    pub phase: usize,
    pub same: bool,
}

impl Pair {
    /// Whether j lies within the support ([`Fields::pair`] sets F = 0 when not).
    #[inline(always)]
    pub fn inside(&self) -> bool {
        self.f != 0.0
    }

    /// The pair's term h|v_ij·r_ij|/(r²+η²) [m/s] of the CFL limit within the
    /// support, 0 outside (`h` [m], `eta2` = η² [m²]).
    #[inline(always)]
    pub fn cfl_speed(&self, h: f64, eta2: f64) -> f64 {
        let speed = h * self.v_dot_r.abs() / (self.r2 + eta2);
        if self.inside() {
            speed
        } else {
            0.0
        }
    }
}

/// What a fluid particle's terms add up before its rates are formed.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sums {
    /// Acceleration [m/s²], gravity not included.
    pub ax: f64,
    pub az: f64,
    /// dρ/dt of the flow [kg/(m³ s)] (the solute's −C∇·v reads it).
    pub drho: f64,
    /// dρ/dt of the density diffusion [kg/(m³ s)], kept apart from `drho`.
    pub ddiff: f64,
    /// dC/dt [kg/(m³ s)].
    pub dconc: f64,
    /// max h|v_ij·r_ij|/(r²+η²) [m/s] over fluid and wall neighbours (the CFL limit).
    pub visc_speed: f64,
    /// Σ_j (m_j/ρ̄_ij) W_ij (v_j − v_i) [m/s], before ε (XSPH).
    pub xsph_vx: f64,
    pub xsph_vz: f64,
}

/// How a scheme turns a pair into a density rate and a momentum bracket.
pub trait PairCore: Sync {
    /// Adds the pair's density rate to `s.drho` and returns the bracket B_ij
    /// [Pa/(kg/m³)²] of dv_i/dt = −Σ_j m_j B_ij ∇_iW_ij.
    fn bracket(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) -> f64;
    /// What the core is, with its equations and coefficients.
    fn describe(&self) -> String;
}

/// An optional pair sum of a scheme's pass list.
pub trait PairTerm: Sync {
    fn add(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums);
    /// Appends what the term is, with its equation and coefficients, to `out`.
    fn describe(&self, out: &mut Vec<String>);
}

/// A wall model: adds the walls' terms of i over its wall neighbours `walls`
/// (indices into the particle arrays).
pub trait WallTerm: Sync {
    fn add(&self, i: &Own, walls: &[u32], f: &Fields, s: &mut Sums);
}

impl<T: PairTerm> PairTerm for Option<T> {
    #[inline(always)]
    fn add(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) {
        if let Some(t) = self {
            t.add(i, j, f, s);
        }
    }
    fn describe(&self, out: &mut Vec<String>) {
        if let Some(t) = self {
            t.describe(out);
        }
    }
}

macro_rules! pair_term_tuple {
    ($($t:ident . $n:tt),+) => {
        impl<$($t: PairTerm),+> PairTerm for ($($t,)+) {
            #[inline(always)]
            fn add(&self, i: &Own, j: &Pair, f: &Fields, s: &mut Sums) {
                $(self.$n.add(i, j, f, s);)+
            }
            fn describe(&self, out: &mut Vec<String>) {
                $(self.$n.describe(out);)+
            }
        }
    };
}
pair_term_tuple!(A.0);
pair_term_tuple!(A.0, B.1);
pair_term_tuple!(A.0, B.1, C.2);
pair_term_tuple!(A.0, B.1, C.2, D.3);
pair_term_tuple!(A.0, B.1, C.2, D.3, E.4);
