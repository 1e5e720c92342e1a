//! Surface tension by the continuum surface force with a colour function
//! (Morris 2000), Zamanipour et al. (2017) eqs. (9)–(20), as corrected in
//! FORMULATION §3:
//!
//! - colour c = 1 on water, 0 on air, fixed;
//! - smoothed colour (12), with the c_j the printed form drops:
//!   `c̃_i = Σ_j (m_j/ρ_j) c_j W_ij` (j over all fluid particles, i included); with
//!   `numerics.csf_colour_normalised` divided by `Σ_j (m_j/ρ_j) W_ij`, so that c̃ = 1
//!   throughout the water, beside a wall too, where the truncated sum of (12) falls
//!   below 1 and puts a normal (and at a corner a curvature and a force) on the water;
//! - normal (15): `n_i = Σ_j (m_j/ρ_j)(c̃_j − c̃_i) ∇_iW_ij` — the colour gradient,
//!   so **n points from the air into the water** (its sign convention here);
//! - filter (17)–(18), ε = 0.01/h: `N_i = 1, n̂_i = n_i/|n_i|` where |n_i| > ε, else 0;
//! - curvature (19): `κ_i = Σ_j min(N_i,N_j)(m_j/ρ_j)(n̂_j − n̂_i)·∇_iW_ij` (= ∇·n̂,
//!   negative for a water drop, whose n̂ points inward), optionally divided by
//!   Morris's `Σ_j min(N_i,N_j)(m_j/ρ_j)W_ij` (i included) for missing neighbours;
//! - acceleration (20), consistent form: `a_s,i = −(σ/ρ_i) κ_i n_i`, σ = 0.072 N/m.
//!   For a drop (κ < 0, n inward) it points inward: the drop's pressure rises by σ/R.
//!
//! The capillary time-step limit is `0.25 √(ρ_g h³/(2πσ))`.

use crate::kernel::Wendland;
use crate::neighbours::{NeighbourList, PairKernel};
use crate::particles::{Particles, Phase};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Normal filter threshold ε·h = 0.01 (FORMULATION §3, eqs. 17–18).
pub const NORMAL_FILTER: f64 = 0.01;
/// Coefficient of the capillary time-step limit.
pub const CAPILLARY_LIMIT: f64 = 0.25;

pub use crate::params::SurfaceTensionParams;

/// What a neighbour pass reads: the particles, their lists, the lists' kernel
/// values and the fluid volumes V_j = m_j/ρ_j [m²].
#[derive(Debug, Clone, Copy)]
pub struct Pairs<'a> {
    pub p: &'a Particles,
    pub nl: &'a NeighbourList,
    pub kernel: &'a PairKernel,
    pub volume: &'a [f64],
}

/// How the interface fields are computed (`SurfaceTensionParams`' choices).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct InterfaceOptions {
    /// Divide the curvature by Morris's neighbour-count correction.
    pub curvature_correction: bool,
    /// Divide the smoothed colour by its kernel sum Σ_j V_j W_ij.
    pub colour_normalised: bool,
}

impl InterfaceOptions {
    pub fn of(st: &SurfaceTensionParams) -> Self {
        Self { curvature_correction: st.curvature_correction, colour_normalised: st.colour_normalised }
    }
}

/// Per-particle interface fields, sized once and reused.
#[derive(Debug, Clone, Default)]
pub struct InterfaceFields {
    /// Smoothed colour c̃ [-].
    pub colour: Vec<f64>,
    /// Normal n = ∇c̃ [1/m], pointing into the water.
    pub nx: Vec<f64>,
    pub nz: Vec<f64>,
    /// Filtered unit normal n̂ and flag N.
    pub nhx: Vec<f64>,
    pub nhz: Vec<f64>,
    pub flag: Vec<bool>,
    /// Curvature κ = ∇·n̂ [1/m].
    pub kappa: Vec<f64>,
}

#[inline(always)]
fn colour_of(ph: Phase) -> f64 {
    if ph == Phase::Water {
        1.0
    } else {
        0.0
    }
}

impl InterfaceFields {
    fn resize(&mut self, n: usize) {
        for v in [&mut self.colour, &mut self.nx, &mut self.nz, &mut self.nhx, &mut self.nhz, &mut self.kappa] {
            v.resize(n, 0.0);
        }
        self.flag.resize(n, false);
    }

    /// Compute colour, normals, filter and curvature for all fluid particles
    /// (three gather passes over the fluid neighbours), with the particle volumes
    /// and pair kernel values computed here (allocating; the time loop calls
    /// [`Self::compute_with`]).
    pub fn compute(&mut self, p: &Particles, nl: &NeighbourList, h: f64, opts: InterfaceOptions) {
        let mut volume = Vec::new();
        crate::particles::fluid_volumes(p, &mut volume);
        let mut kernel = PairKernel::default();
        kernel.compute(p, nl, h, true);
        self.compute_with(&Pairs { p, nl, kernel: &kernel, volume: &volume }, h, opts);
    }

    /// [`Self::compute`] given the pair kernel values (computed with W) and volumes.
    pub fn compute_with(&mut self, pairs: &Pairs, h: f64, opts: InterfaceOptions) {
        let Pairs { p, nl, kernel, volume } = *pairs;
        let n = p.n_fluid;
        self.resize(n);
        let w0 = Wendland::w0(h);
        let vol = |j: usize| volume[j];
        self.colour.par_iter_mut().enumerate().for_each(|(i, c)| {
            let mut s = vol(i) * colour_of(p.phase[i]) * w0;
            let mut norm = vol(i) * w0;
            for (&j, &w) in nl.fluid(i).iter().zip(kernel.w(nl, i)) {
                if w == 0.0 {
                    continue; // in the list's skin
                }
                let j = j as usize;
                s += vol(j) * colour_of(p.phase[j]) * w;
                norm += vol(j) * w;
            }
            *c = if opts.colour_normalised { s / norm } else { s };
        });
        let colour = &self.colour;
        let eps = NORMAL_FILTER / h;
        (&mut self.nx, &mut self.nz, &mut self.nhx, &mut self.nhz, &mut self.flag)
            .into_par_iter()
            .enumerate()
            .for_each(|(i, (nx, nz, nhx, nhz, flag))| {
                let (mut gx, mut gz) = (0.0, 0.0);
                for (&j, &fk) in nl.fluid(i).iter().zip(kernel.f(nl, i)) {
                    if fk == 0.0 {
                        continue;
                    }
                    let j = j as usize;
                    let (rx, rz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
                    let f = fk * vol(j) * (colour[j] - colour[i]);
                    gx += f * rx;
                    gz += f * rz;
                }
                let m = (gx * gx + gz * gz).sqrt();
                *nx = gx;
                *nz = gz;
                *flag = m > eps;
                (*nhx, *nhz) = if *flag { (gx / m, gz / m) } else { (0.0, 0.0) };
            });
        let (nhx, nhz, flag) = (&self.nhx, &self.nhz, &self.flag);
        self.kappa.par_iter_mut().enumerate().for_each(|(i, k)| {
            if !flag[i] {
                *k = 0.0;
                return;
            }
            let (mut div, mut shep) = (0.0, vol(i) * w0);
            for ((&j, &fk), &w) in nl.fluid(i).iter().zip(kernel.f(nl, i)).zip(kernel.w(nl, i)) {
                let j = j as usize;
                if !flag[j] || fk == 0.0 {
                    continue;
                }
                let (rx, rz) = (p.x[i] - p.x[j], p.z[i] - p.z[j]);
                let f = fk * vol(j);
                div += f * ((nhx[j] - nhx[i]) * rx + (nhz[j] - nhz[i]) * rz);
                shep += vol(j) * w;
            }
            *k = if opts.curvature_correction { div / shep } else { div };
        });
    }

    /// CSF acceleration (x, z) [m/s²] of fluid particle i: −(σ/ρ_i) κ_i n_i, or
    /// with the density scaling −σκ_i n_i/ρ_scale where the caller passes
    /// `rho_i` = ½(ρ_0,l + ρ_0,g) for every particle.
    #[inline(always)]
    pub fn acceleration(&self, i: usize, rho_i: f64, sigma: f64) -> (f64, f64) {
        let f = -sigma / rho_i * self.kappa[i];
        (f * self.nx[i], f * self.nz[i])
    }
}

/// The CSF body force of a scheme (eq. 20): σ and, when density-scaled, the
/// density ½(ρ_0,l + ρ_0,g) that replaces ρ_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Csf {
    /// σ [N/m].
    pub sigma: f64,
    /// ½(ρ_0,l + ρ_0,g) [kg/m³] with the density scaling; None: ρ_i.
    pub rho_scaled: Option<f64>,
}

impl Csf {
    /// The term, or None when σ = 0.
    pub fn from_params(params: &crate::params::SolverParams) -> Option<Self> {
        let st = &params.surface_tension;
        (st.sigma > 0.0).then(|| Self { sigma: st.sigma, rho_scaled: st.density_scaled.then(|| 0.5 * (params.phases[0].rho0 + params.phases[1].rho0)) })
    }

    /// The acceleration (x, z) [m/s²] of fluid particle i of density `rho_i`.
    #[inline(always)]
    pub fn acceleration(&self, f: &InterfaceFields, i: usize, rho_i: f64) -> (f64, f64) {
        f.acceleration(i, self.rho_scaled.unwrap_or(rho_i), self.sigma)
    }

    /// What the force is, for a scheme's description.
    pub fn describe(&self) -> String {
        let rho = match self.rho_scaled {
            Some(r) => format!("density-scaled, ρ = {r} kg/m³"),
            None => "per particle ρ_i".to_string(),
        };
        format!("CSF surface tension (Morris 2000; eqs. 9–20), σ = {} N/m, {rho}", self.sigma)
    }
}

impl crate::memory::HeapBytes for InterfaceFields {
    fn heap_bytes(&self) -> usize {
        use crate::memory::vec_bytes;
        [&self.colour, &self.nx, &self.nz, &self.nhx, &self.nhz, &self.kappa].iter().map(|v| vec_bytes(v)).sum::<usize>() + vec_bytes(&self.flag)
    }
}

/// The CSF force per unit depth [N/m] on the fluid above the horizontal line
/// z = `z_line` (x, z components): `Σ_{z_i > z_line} V_i σ (−κ_i) n_i`, the
/// force density σκ∇c̃ of eq. (20) times the particle volume V_i = m_i/ρ_i (the
/// paper's form; the density-scaled form reweights it by ρ_i/ρ̄).
///
/// For a drop of any radius centred on the line, its continuum value is
/// (0, −2σ) whatever the colour profile: σ∫ κ |∂c/∂r| sinθ r dr dθ with κ = 1/r
/// over the upper half is 2σ∫|∂c/∂r| dr = 2σ, pulling the upper half down. The
/// ratio of the discrete z component to −2σ isolates the CSF discretisation
/// error from the pressure's response in the Laplace test (at rest the jump
/// σ/R·2R balances exactly this force).
pub fn half_plane_force(p: &Particles, f: &InterfaceFields, sigma: f64, z_line: f64) -> (f64, f64) {
    let (mut fx, mut fz) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        if p.z[i] > z_line {
            let v = p.mass[i] / p.rho[i];
            let s = -sigma * f.kappa[i] * v;
            fx += s * f.nx[i];
            fz += s * f.nz[i];
        }
    }
    (fx, fz)
}

/// Capillary time-step limit 0.25·√(ρ_g h³/(2πσ)) [s] (∞ when σ = 0).
pub fn capillary_time_step(rho_gas: f64, h: f64, sigma: f64) -> f64 {
    if sigma > 0.0 {
        CAPILLARY_LIMIT * (rho_gas * h * h * h / (2.0 * PI * sigma)).sqrt()
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Water drop of radius `r` centred at the origin in a square of air, on a
    /// lattice of spacing dx symmetric about the origin.
    fn drop(r: f64, dx: f64, half: f64) -> Particles {
        let mut p = Particles::default();
        let n = (half / dx).round() as i64;
        for j in -n..n {
            for i in -n..n {
                let (x, z) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                let water = x * x + z * z < r * r;
                let (ph, rho0) = if water { (Phase::Water, 1000.0) } else { (Phase::Air, 1.2) };
                p.push_fluid(x, z, rho0, rho0 * dx * dx, ph);
            }
        }
        p
    }

    fn fields(p: &Particles, h: f64, corr: bool) -> InterfaceFields {
        fields_with(p, h, InterfaceOptions { curvature_correction: corr, ..Default::default() })
    }

    fn fields_with(p: &Particles, h: f64, opts: InterfaceOptions) -> InterfaceFields {
        let mut nl = NeighbourList::new(2.0 * h, 0.0);
        nl.build(p);
        let mut f = InterfaceFields::default();
        f.compute(p, &nl, h, opts);
        f
    }

    /// Water below z = 0.1 m, air above, on a 40 × 20 lattice of spacing `dx` = 0.01 m.
    fn flat_interface(dx: f64) -> Particles {
        let mut p = Particles::default();
        for j in 0..20 {
            for i in 0..40 {
                let z = (j as f64 + 0.5) * dx;
                let (ph, rho0) = if z < 0.1 { (Phase::Water, 1000.0) } else { (Phase::Air, 1.2) };
                p.push_fluid((i as f64 + 0.5) * dx, z, rho0, rho0 * dx * dx, ph);
            }
        }
        p
    }

    #[test]
    fn flat_interface_normal_points_into_water_with_unit_length() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let p = flat_interface(dx);
        let f = fields(&p, h, false);
        for i in 0..p.n_fluid {
            // lateral edges (no periodicity) tilt n̂ within 2h of them, and κ within 4h
            let interior_x = p.x[i] > 5.0 * h && p.x[i] < 0.4 - 5.0 * h;
            if interior_x && (p.z[i] - 0.1).abs() < dx {
                assert!(f.flag[i]);
                assert!(f.nhz[i] < -0.999_999 && f.nhx[i].abs() < 1e-9, "n̂ = ({}, {})", f.nhx[i], f.nhz[i]);
                assert!((f.nhx[i].hypot(f.nhz[i]) - 1.0).abs() < 1e-12);
                assert!(f.kappa[i].abs() < 1e-6, "flat κ = {}", f.kappa[i]);
            }
            if interior_x && (p.z[i] - 0.1).abs() > 2.0 * h + dx && p.z[i] > 2.0 * h + dx && p.z[i] < 0.2 - 2.0 * h - dx {
                assert!(!f.flag[i], "far from the interface the filter is off at z = {}", p.z[i]);
            }
        }
    }

    /// A block of water alone, as beside walls (which add nothing to the colour):
    /// as printed its edges carry a normal and its corners a curvature; the
    /// normalised colour is 1 throughout, and no particle is flagged. At a flat
    /// interface the normalised colour keeps the normal and κ = 0.
    #[test]
    fn normalised_colour_puts_no_interface_on_a_waters_edge() {
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut water = Particles::default();
        for j in 0..20 {
            for i in 0..20 {
                water.push_fluid((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx, 1000.0, 1000.0 * dx * dx, Phase::Water);
            }
        }
        let normalised_opts = InterfaceOptions { curvature_correction: false, colour_normalised: true };
        let printed = fields(&water, h, false);
        let corner = 0; // the particle at (Δx/2, Δx/2)
        let kappa_max = printed.kappa.iter().fold(0.0f64, |m, k| m.max(k.abs()));
        assert!(printed.flag[corner] && printed.colour[corner] < 0.7 && kappa_max > 10.0, "c = {}, largest |κ| = {kappa_max} 1/m", printed.colour[corner]);
        let normalised = fields_with(&water, h, normalised_opts);
        assert!(normalised.colour.iter().all(|&c| (c - 1.0).abs() < 1e-12));
        assert!(normalised.flag.iter().all(|&f| !f) && normalised.kappa.iter().all(|&k| k == 0.0));
        let p = flat_interface(dx);
        let f = fields_with(&p, h, normalised_opts);
        for i in 0..p.n_fluid {
            if p.x[i] > 5.0 * h && p.x[i] < 0.4 - 5.0 * h && (p.z[i] - 0.1).abs() < dx {
                assert!(f.flag[i] && f.nhz[i] < -0.999_999 && f.kappa[i].abs() < 1e-6, "n̂ = ({}, {}), κ = {}", f.nhx[i], f.nhz[i], f.kappa[i]);
            }
        }
    }

    /// Mean curvature of the flagged particles within Δx of the circle.
    fn mean_curvature(p: &Particles, f: &InterfaceFields, r: f64, dx: f64) -> f64 {
        let (mut s, mut n) = (0.0, 0);
        for i in 0..p.n_fluid {
            if f.flag[i] && ((p.x[i].hypot(p.z[i])) - r).abs() < dx {
                s += f.kappa[i];
                n += 1;
            }
        }
        s / n as f64
    }

    #[test]
    fn circle_curvature_within_ten_percent() {
        let dx = 0.001;
        let h = 1.3 * dx;
        let r = 20.0 * dx;
        let p = drop(r, dx, r + 6.0 * h);
        for corr in [false, true] {
            let f = fields(&p, h, corr);
            let k = mean_curvature(&p, &f, r, dx);
            assert!((k * r + 1.0).abs() < 0.1, "correction {corr}: κR = {}", k * r);
        }
    }

    /// A drop R = 0.03 m on a Δx = 0.002 m lattice (R/Δx = 15), h = 1.3Δx, with
    /// its interface fields (no curvature correction).
    fn drop_with_fields() -> (Particles, InterfaceFields) {
        let dx = 0.002;
        let h = 1.3 * dx;
        let r = 0.03;
        let p = drop(r, dx, r + 6.0 * h);
        let f = fields(&p, h, false);
        (p, f)
    }

    #[test]
    fn symmetric_drop_feels_no_net_force() {
        let (p, f) = drop_with_fields();
        let sigma = 0.072;
        let (mut fx, mut fz, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.n_fluid {
            let (ax, az) = f.acceleration(i, p.rho[i], sigma);
            fx += p.mass[i] * ax;
            fz += p.mass[i] * az;
            scale += p.mass[i] * ax.hypot(az);
        }
        assert!(scale > 0.0);
        assert!(fx.abs() < 1e-13 * scale && fz.abs() < 1e-13 * scale, "net ({fx}, {fz}) of {scale}");
        // and it pulls inward: the force on the drop's right half points left
        let right: f64 = (0..p.n_fluid).filter(|&i| p.x[i] > 0.0).map(|i| p.mass[i] * f.acceleration(i, p.rho[i], sigma).0).sum();
        assert!(right < 0.0);
    }

    #[test]
    fn density_scaled_csf_moves_the_pull_onto_the_water_and_strengthens_it_by_a_fifth() {
        let (p, f) = drop_with_fields();
        let sigma = 0.072;
        let rho_mean = 0.5 * (1000.0 + 1.2);
        // inward pull on the right half [N/m], plain and scaled; and the air's share
        let pull = |scaled: bool, air_only: bool| -> f64 {
            (0..p.n_fluid)
                .filter(|&i| p.x[i] > 0.0 && (!air_only || p.phase[i] == Phase::Air))
                .map(|i| p.mass[i] * f.acceleration(i, if scaled { rho_mean } else { p.rho[i] }, sigma).0)
                .sum()
        };
        let (plain, scaled) = (pull(false, false), pull(true, false));
        assert!(plain < 0.0 && scaled < 0.0);
        // In the continuum the two totals are equal. Discretely the water side of the
        // band carries more of |∇c̃| than the air side (the smoothed colour with c_j is
        // not symmetric about the interface), so the scaled pull is larger: measured
        // 1.21× here. This pins that finding (it shows in the Laplace Δp).
        let ratio = scaled / plain;
        assert!(ratio > 1.1 && ratio < 1.3, "plain {plain}, scaled {scaled}");
        // air carries about half the pull in the paper's form, ≈ ρ_g/ρ̄ of it scaled
        assert!(pull(false, true) / plain > 0.3);
        assert!(pull(true, true) / scaled < 0.01);
    }

    /// The CSF force on a lattice drop's upper half over its continuum value −2σ
    /// (R = 0.05 m, centre between lattice rows).
    fn half_drop_force_ratio(dx: f64, h_over_dx: f64, corr: bool) -> f64 {
        let (r, sigma) = (0.05, 1.0);
        let h = h_over_dx * dx;
        let p = drop(r, dx, r + 6.0 * h);
        let f = fields(&p, h, corr);
        let (fx, fz) = half_plane_force(&p, &f, sigma, 0.0);
        assert!(fx.abs() < 1e-12, "a drop symmetric about x = 0 has no net x pull: {fx}");
        fz / (-2.0 * sigma)
    }

    #[test]
    fn half_drop_force_converges_only_as_neighbours_grow_and_with_morris_correction() {
        // h/Δx = 1.3·(0.01/Δx)^½: h falls as Δx^½ while the neighbour count grows
        let path = [(0.01, 1.3), (0.005, 1.838), (0.0025, 2.6)];
        let err = |(dx, k): (f64, f64), corr: bool| (half_drop_force_ratio(dx, k, corr) - 1.0).abs();
        let corrected: Vec<f64> = path.iter().map(|&s| err(s, true)).collect();
        // measured 4.5 %, 0.61 %, 0.13 %
        assert!(corrected[0] > corrected[1] && corrected[1] > corrected[2], "{corrected:?}");
        assert!(corrected[2] < 0.005, "{corrected:?}");
        // without the correction the truncated divergence at the band's filtered
        // edges leaves ≈ 2 % (measured 5.2, 2.1, 1.9 %)
        let plain = err(path[2], false);
        assert!(plain > 0.01 && plain < 0.03, "{plain}");
        // and at fixed h/Δx = 1.3 the error does not fall (measured 4.5, 5.4, 5.5 %):
        // the lattice sums depend on h/Δx alone, and h/R → 0 only adds the drop's
        // lattice staircase — the Laplace test's plateau
        let fixed: Vec<f64> = [0.01, 0.005, 0.0025].iter().map(|&dx| err((dx, 1.3), true)).collect();
        assert!(fixed.iter().all(|&e| e > 0.04), "{fixed:?}");
        assert!(fixed[2] >= fixed[0], "{fixed:?}");
    }

    #[test]
    fn capillary_limit() {
        let dt = capillary_time_step(1.2, 0.013, 0.072);
        assert!((dt - 0.25 * (1.2f64 * 0.013f64.powi(3) / (2.0 * PI * 0.072)).sqrt()).abs() < 1e-15);
        assert_eq!(capillary_time_step(1.2, 0.013, 0.0), f64::INFINITY);
    }
}
