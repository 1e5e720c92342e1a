//! Build the initial particles and the solver parameters from a validated case
//! (FORMULATION §1 "Initial state"): square lattices of spacing Δx, cell-centred
//! in each fluid block (or the hexagonal lattice of [`super::hexagonal`]); mass
//! ρ_0,phase·Δx² (with `scheme = "riemann"` ρ·cell, the particle's initial
//! density: its volume is its cell exactly); hydrostatic densities from the weight
//! of the fluid above each particle (P = 0 at the top of each column, pressure
//! continuous across the interface), inverted through the Tait EOS (24); walls as
//! boundary particles along polylines with inward normals: one line on the wall
//! for the repulsive model, a band of dummy particles behind it for the Adami
//! model (`physics::generalized_wall`).

use super::floor_gap::floor_gap;
use super::hexagonal;
use super::schema::{segment_frame, Case, FluidBlock, FluidPhase, Shape, Side, WallLine};
use super::validate::{block_bbox, inside};
use crate::error::{Result, SphError};
use crate::params::{Lattice, PhaseConstants, SchemeKind, SolverParams, WallModel, WallParams, WallStrength};
use crate::particles::{Particles, Phase};
use crate::physics::concentration::{ConcentrationParams, Gaussian};
use crate::physics::eos::{tait_beta, tait_c0, tait_density};
use crate::physics::generalized_wall::dummy_layers;
use crate::physics::repulsive_wall;
use std::collections::{BTreeMap, HashMap};

/// Mach-number factor of the default water sound speed c_0 = 10·√(g·H).
pub const SOUND_SPEED_FACTOR: f64 = 10.0;

/// Height of the square lattice's first row above the wall line it starts at [Δx]:
/// the balanced wall's gap where no floor is found (`floor_gap`).
const LATTICE_GAP: f64 = 0.5;

/// Largest first-row height above a floor [Δx] at which the fluid rests on it at
/// t = 0: a fluid higher up (a drop above a floor) is not carried by the floor,
/// and its balanced wall takes the lattice's gap (a measured gap near 2h would
/// make κ = 1/B unbounded).
const MAX_RESTING_GAP: f64 = 1.0;

/// Everything a run starts from.
#[derive(Debug, Clone)]
pub struct Setup {
    pub particles: Particles,
    pub params: SolverParams,
    /// Top of the water lattice [m] (highest water particle + Δx/2: the still-water level), if there is water.
    pub water_top: Option<f64>,
    /// Bottom of the water blocks [m].
    pub water_bottom: Option<f64>,
    /// Top of the fluid lattice (highest particle + Δx/2) [m].
    pub fluid_top: f64,
}

fn phase_of(p: FluidPhase) -> Phase {
    match p {
        FluidPhase::Water => Phase::Water,
        FluidPhase::Air => Phase::Air,
    }
}

/// Slack for "inside" tests, relative to Δx.
const INSIDE_TOL: f64 = 1e-9;

/// The earlier block whose particles occupy (x, z), if any: inside block m and not
/// carved out by a later `replace` block.
fn covering_block(earlier: &[FluidBlock], x: f64, z: f64, tol: f64) -> Option<usize> {
    (0..earlier.len()).rev().find(|&m| {
        inside(&earlier[m], x, z, tol) && !earlier[m + 1..].iter().any(|b| b.replace && inside(b, x, z, -tol))
    })
}

/// Points of the global lattice (origin `o`, spacing dx, cell-centred) inside a
/// block. All blocks sample one lattice, so adjacent blocks meet without a gap or
/// an overlap and a carved circle lines up with the block it replaces. A
/// rectangle takes the points with x_min ≤ x < x_max and z_min ≤ z < z_max.
fn lattice(b: &FluidBlock, dx: f64, o: (f64, f64)) -> Vec<(f64, f64)> {
    let (x0, x1, z0, z1) = block_bbox(b);
    let first = |lo: f64, org: f64| ((lo - org) / dx - 0.5).ceil().max(0.0) as usize;
    let (i0, j0) = (first(x0, o.0), first(z0, o.1));
    let mut pts = Vec::new();
    let mut j = j0;
    loop {
        let z = o.1 + (j as f64 + 0.5) * dx;
        if z >= z1 {
            break;
        }
        let mut i = i0;
        loop {
            let x = o.0 + (i as f64 + 0.5) * dx;
            if x >= x1 {
                break;
            }
            let keep = match b.shape {
                Shape::Rectangle => x >= x0 && z >= z0,
                Shape::Circle => inside(b, x, z, 0.0),
            };
            if keep {
                pts.push((x, z));
            }
            i += 1;
        }
        j += 1;
    }
    pts
}

/// Origins of the square sub-lattices of spacing Δx that make up the lattice:
/// one, or two offset by (Δx/2, Δx/2) for the staggered lattice.
fn sublattices(kind: Lattice, dx: f64, o: (f64, f64)) -> Vec<(f64, f64)> {
    match kind {
        Lattice::Square => vec![o],
        Lattice::Staggered => vec![o, (o.0 + 0.5 * dx, o.1 + 0.5 * dx)],
        // fitted per block instead (`super::hexagonal`)
        Lattice::Hexagonal => Vec::new(),
    }
}

/// Mass of a particle as a fraction of ρ_0Δx²: each of the staggered lattice's
/// two sub-lattices carries half the fluid.
fn mass_fraction(kind: Lattice) -> f64 {
    match kind {
        Lattice::Square | Lattice::Hexagonal => 1.0,
        Lattice::Staggered => 0.5,
    }
}

/// A lattice site: (x, z, phase, sub-lattice).
type Site = (f64, f64, FluidPhase, usize);

/// The square (or staggered) lattices' sites of every block, block by block; a
/// `replace` block carves out the earlier blocks' sites inside it.
fn square_sites(case: &Case, subs: &[(f64, f64)], dx: f64, file: &str) -> Result<Vec<Site>> {
    let mut pts: Vec<Site> = Vec::new();
    for (k, b) in case.fluid.iter().enumerate() {
        let tol = INSIDE_TOL * dx;
        if b.replace {
            pts.retain(|&(x, z, _, _)| !inside(b, x, z, -tol));
        }
        for (sub, &o) in subs.iter().enumerate() {
            for (x, z) in lattice(b, dx, o) {
                if !b.replace {
                    if let Some(m) = covering_block(&case.fluid[..k], x, z, tol) {
                        return Err(overlap_error(file, k, m));
                    }
                }
                pts.push((x, z, b.phase, sub));
            }
        }
    }
    Ok(pts)
}

/// Hydrostatic pressure of the square lattices' sites: the weight of the column
/// above each (per sub-lattice: each is a square lattice of spacing Δx).
fn column_pressure(pts: &[Site], subs: &[(f64, f64)], phases: &[PhaseConstants; 2], g: f64, dx: f64) -> Vec<f64> {
    let mut columns: BTreeMap<(usize, i64), Vec<usize>> = BTreeMap::new();
    for (i, &(x, _, _, sub)) in pts.iter().enumerate() {
        columns.entry((sub, ((x - subs[sub].0) / dx).floor() as i64)).or_default().push(i);
    }
    let mut pressure = vec![0.0; pts.len()];
    for col in columns.values_mut() {
        col.sort_by(|&a, &b| pts[b].1.total_cmp(&pts[a].1));
        let mut above = 0.0;
        for &i in col.iter() {
            let rho0 = phases[phase_of(pts[i].2).fluid_index()].rho0;
            pressure[i] = g * (above + 0.5 * rho0 * dx);
            above += rho0 * dx;
        }
    }
    pressure
}

/// The input error for block k overlapping the earlier block m without `replace`.
fn overlap_error(file: &str, k: usize, m: usize) -> SphError {
    SphError::input(file, format!("fluid[{k}]"), format!("overlaps fluid[{m}] (set replace = true on fluid[{k}] to carve it out)"))
}

/// The input error for a block the hexagonal lattice cannot fill.
fn hex_error(e: hexagonal::LatticeError, file: &str) -> SphError {
    match e {
        hexagonal::LatticeError::Overlap { k, m } => overlap_error(file, k, m),
        hexagonal::LatticeError::Uncovered { k } => SphError::input(
            file,
            format!("fluid[{k}]"),
            "with lattice = \"hexagonal\" a replace block takes over the sites of the blocks before it, but this one reaches outside them (place it inside them, or use the square lattice)",
        ),
    }
}

/// Set every fluid particle's C to the case's initial field at its position (no
/// field: C is left as it is).
pub fn fill_initial_field(case: &Case, p: &mut Particles) {
    if let Some(g) = initial_field(case) {
        for i in 0..p.n_fluid {
            p.conc[i] = g.at(p.x[i], p.z[i]);
        }
    }
}

/// Build particles and parameters. `file` names the case in errors.
pub fn build(case: &Case, file: &str) -> Result<Setup> {
    let n = &case.numerics;
    let dx = n.dx;
    // one lattice for all blocks, anchored at the lower-left corner of their extent
    let origin = case.fluid.iter().map(block_bbox).fold((f64::INFINITY, f64::INFINITY), |o, b| (o.0.min(b.0), o.1.min(b.2)));
    let subs = sublattices(n.lattice, dx, origin);
    // each site (x, z, phase, sub-lattice) and its cell: width and height [m]
    let hex = (n.lattice == Lattice::Hexagonal).then(|| hexagonal::fit(&case.fluid, dx));
    let (pts, cells): (Vec<Site>, Vec<(f64, f64)>) = match &hex {
        Some(fitted) => hexagonal::sites(&case.fluid, fitted).map_err(|e| hex_error(e, file))?.into_iter().map(|s| ((s.x, s.z, s.phase, 0), s.cell)).unzip(),
        None => {
            let pts = square_sites(case, &subs, dx, file)?;
            let cells = vec![(dx, dx); pts.len()];
            (pts, cells)
        }
    };
    if pts.is_empty() {
        return Err(SphError::input(file, "fluid", format!("the blocks hold no particle at Δx = {dx} m")));
    }
    // water extent → still-water level, depth and default c_0
    // the still-water level and depth are those of the lattice (the water's
    // particles fill z_bottom..z_top exactly), not of the block outlines, which
    // need not be multiples of Δx
    let half_row = |i: usize| 0.5 * cells[i].1;
    let water = || (0..pts.len()).filter(|&i| pts[i].2 == FluidPhase::Water);
    let water_top = water().map(|i| pts[i].1 + half_row(i)).reduce(f64::max);
    let water_bottom = water().map(|i| pts[i].1 - half_row(i)).reduce(f64::min);
    let fluid_top = (0..pts.len()).map(|i| pts[i].1 + half_row(i)).fold(f64::NEG_INFINITY, f64::max);
    let depth = match (water_top, water_bottom) {
        (Some(t), Some(b)) => t - b,
        _ => 0.0,
    };
    let g = n.gravity;
    let c0_w = match case.phases.water.c0 {
        Some(c) => c,
        None => {
            let c = SOUND_SPEED_FACTOR * (g * depth).sqrt();
            if !(c > 0.0) {
                return Err(SphError::input(file, "phases.water.c0", "required when gravity is 0 or there is no water (expected a sound speed in m/s)"));
            }
            c
        }
    };
    let (w, a) = (&case.phases.water, &case.phases.air);
    let beta_w = tait_beta(w.rho0, c0_w, w.gamma);
    let (c0_a, beta_a) = match a.c0 {
        Some(c) => (c, tait_beta(a.rho0, c, a.gamma)),
        None => (tait_c0(a.rho0, beta_w, a.gamma), beta_w),
    };
    let phases = [
        PhaseConstants { rho0: w.rho0, gamma: w.gamma, beta: beta_w, c0: c0_w, nu: w.nu, diffusivity: w.diffusivity },
        PhaseConstants { rho0: a.rho0, gamma: a.gamma, beta: beta_a, c0: c0_a, nu: a.nu, diffusivity: a.diffusivity },
    ];
    let wall_depth = n.still_water_depth.unwrap_or(if depth > 0.0 { depth } else { 1.0 });
    // the balanced repulsive wall's first row: above the floor as placed where the
    // fluid rests on it, else the lattice's Δx/2 (Adami walls read no κ: theirs
    // stays the lattice's figure, as their runs have recorded it)
    let first_row_gap = match n.wall_model {
        WallModel::Repulsive => {
            let sites: Vec<(f64, f64)> = pts.iter().map(|q| (q.0, q.1)).collect();
            floor_gap(&sites, &case.wall, dx).filter(|&g| g <= MAX_RESTING_GAP * dx).unwrap_or(LATTICE_GAP * dx)
        }
        WallModel::Adami => LATTICE_GAP * dx,
    };
    let params = SolverParams {
        dx,
        h: n.h_factor * dx,
        cfl: n.cfl,
        chi: n.chi,
        shepard_period: n.shepard_period,
        shepard_form: n.shepard_form,
        gravity: g,
        viscosity: n.viscosity,
        alpha: n.alpha,
        delta: n.delta,
        delta_form: n.delta_form,
        background_pressure: n.background_pressure,
        surface_tension: crate::physics::surface_tension::SurfaceTensionParams { sigma: n.sigma, curvature_correction: n.curvature_correction, density_scaled: n.csf_density_scaled, colour_normalised: n.csf_colour_normalised },
        xsph: n.xsph,
        artificial_stress: n.artificial_stress,
        continuity: n.continuity,
        scheme: n.scheme,
        riemann_diffusion: n.riemann_diffusion,
        riemann_diffusion_csf: n.riemann_diffusion_csf,
        riemann_diffusion_band: n.riemann_diffusion_band,
        riemann_wall_jump: n.riemann_wall_jump,
        integrator: n.integrator,
        wall_model: n.wall_model,
        wall: WallParams {
            spacing: n.wall_spacing.unwrap_or(dx),
            still_water_level: n.still_water_level.or(water_top).unwrap_or(0.0),
            still_water_depth: wall_depth,
            tangential: n.wall_tangential,
            speed_scale: repulsive_wall::speed_scale(g, wall_depth, c0_w),
            calibration: match n.wall_strength {
                WallStrength::Balanced => repulsive_wall::balanced_calibration(n.lattice, dx, n.h_factor * dx, first_row_gap),
                WallStrength::Sphysics => 1.0,
            },
        },
        concentration: concentration_params(case),
        phases,
    };
    // hydrostatic pressure: weight of the fluid above each particle
    let pressure = match &hex {
        Some(_) => {
            let rho0: Vec<f64> = case.fluid.iter().map(|b| phases[phase_of(b.phase).fluid_index()].rho0).collect();
            pts.iter().map(|q| hexagonal::hydrostatic_pressure(&case.fluid, &rho0, g, q.0, q.1)).collect()
        }
        None => column_pressure(&pts, &subs, &phases, g, dx),
    };
    let mut particles = Particles::default();
    for (i, &(x, z, ph, _)) in pts.iter().enumerate() {
        let phase = phase_of(ph);
        let k = &phases[phase.fluid_index()];
        let (jx, jz) = jitter(n.jitter_seed, i as u64);
        let (x, z) = (x + n.lattice_jitter * dx * jx, z + n.lattice_jitter * dx * jz);
        let rho = tait_density(pressure[i], k);
        // the Riemann scheme: every particle's volume m/ρ is its lattice cell's
        let rho_mass = if n.scheme == SchemeKind::Riemann { rho } else { k.rho0 };
        particles.push_fluid(x, z, rho, mass_fraction(n.lattice) * rho_mass * cells[i].0 * cells[i].1, phase);
    }
    fill_initial_field(case, &mut particles);
    match params.wall_model {
        WallModel::Repulsive => {
            for (k, wl) in case.wall.iter().enumerate() {
                add_wall(&mut particles, &wl.points, wl.fluid_side, params.wall.spacing, file, k)?;
            }
        }
        WallModel::Adami => {
            let band = DummyBand { dx, layers: dummy_layers(params.h, dx) };
            let mut dummies = Vec::new();
            for (k, wl) in case.wall.iter().enumerate() {
                add_dummy_band(&mut dummies, wl, band, file, k)?;
            }
            push_dummies(&mut particles, &dummies, dx);
        }
    }
    // The Adami dummy band lies behind the wall lines (which are inside the
    // domain) and may reach beyond the domain: it does not move, so only the
    // fluid is checked then.
    let n_checked = match params.wall_model {
        WallModel::Repulsive => particles.len(),
        WallModel::Adami => particles.n_fluid,
    };
    let d = &case.domain;
    for i in 0..n_checked {
        let (x, z) = (particles.x[i], particles.z[i]);
        if !(x >= d.x_min && x <= d.x_max && z >= d.z_min && z <= d.z_max) {
            return Err(SphError::input(file, "domain", format!("particle {i} ({}) at ({x}, {z}) m lies outside the domain", particles.phase[i].name())));
        }
    }
    Ok(Setup { particles, params, water_top, water_bottom, fluid_top })
}

/// The resolved concentration options: active when some phase diffuses or an
/// initial field is given.
fn concentration_params(case: &Case) -> ConcentrationParams {
    let d_max = case.phases.water.diffusivity.max(case.phases.air.diffusivity);
    match &case.concentration {
        Some(c) => ConcentrationParams {
            form: c.form,
            fixed_particles: c.fixed_particles,
            active: d_max > 0.0 || c.initial.is_some(),
            normalise: c.normalise,
        },
        None => ConcentrationParams { active: d_max > 0.0, ..Default::default() },
    }
}

/// The initial Gaussian of a validated case: w² = 4·D·t0 (D from the field or
/// the water) or the explicit width squared.
pub fn initial_field(case: &Case) -> Option<Gaussian> {
    let g = case.concentration.as_ref()?.initial?;
    let width2 = match (g.t0, g.width) {
        (Some(t0), _) => 4.0 * g.diffusivity.unwrap_or(case.phases.water.diffusivity) * t0,
        (None, Some(w)) => w * w,
        (None, None) => return None,
    };
    Some(Gaussian { cx: g.cx, cz: g.cz, amplitude: g.amplitude, width2 })
}

/// Deterministic pseudo-random pair in [−1, 1)² for particle `i` (splitmix64 of
/// the seed and the index): the lattice jitter.
fn jitter(seed: u64, i: u64) -> (f64, f64) {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let unit = |z: u64| (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    let a = mix(seed.wrapping_mul(0x1_0000_0001).wrapping_add(2 * i));
    let b = mix(a ^ (2 * i + 1));
    (unit(a), unit(b))
}

/// Two Adami dummy candidates closer than this fraction of Δx are one particle
/// (the bands of two walls overlap behind a concave vertex).
const DUPLICATE_FRACTION: f64 = 0.5;

/// t_prev × t_next (unit tangents) below this counts as a straight continuation.
const STRAIGHT_TOL: f64 = 1e-9;

/// |n_prev + n_next| below this at a vertex: the wall folds back on itself.
const FOLD_TOL: f64 = 1e-12;

/// The dummy band of the Adami wall model: `layers` rows at spacing Δx.
#[derive(Debug, Clone, Copy)]
struct DummyBand {
    dx: f64,
    layers: usize,
}

/// A dummy-particle candidate: position and unit normal into the fluid [m, -].
#[derive(Debug, Clone, Copy)]
struct Dummy {
    x: f64,
    z: f64,
    nx: f64,
    nz: f64,
    /// Free-slip (its segment's, or both segments' at a corner).
    slip: bool,
}

/// Dummy particles of one polyline for the Adami model (Adami et al. 2012):
/// behind each segment (away from the fluid), `layers` rows at distances
/// (k + ½)Δx from the wall line, each row at the positions (q + ½)Δs along the
/// segment, Δs = len/round(len/Δx); so for an axis-aligned wall whose length is a
/// multiple of Δx the fluid lattice (cell-centred, Δx/2 in front of the wall)
/// continues through the wall. At a vertex where the fluid side is convex the
/// wedge behind both segments is filled with the points
/// v − (k + ½)Δx n_prev − (l + ½)Δx n_next (exact lattice corners for right
/// angles; an approximation for other angles). Behind a concave vertex the two
/// bands overlap and [`push_dummies`] drops the duplicates. An open polyline's
/// band is continued `layers` positions past each end, so a fluid particle at the
/// end still sees a full band.
fn add_dummy_band(out: &mut Vec<Dummy>, wl: &WallLine, band: DummyBand, file: &str, k: usize) -> Result<()> {
    let (pts, side) = (&wl.points[..], wl.fluid_side);
    let slip = |s: usize| wl.free_slip.contains(&s);
    let closed = pts.len() > 2 && pts[0] == pts[pts.len() - 1];
    let sign = side.sign();
    let (dx, layers) = (band.dx, band.layers as i64);
    let depth = |row: i64| (row as f64 + 0.5) * dx;
    let nseg = pts.len() - 1;
    for s in 0..nseg {
        let (a, b) = (pts[s], pts[s + 1]);
        let ((tx, tz), (nx, nz)) = segment_frame(pts, s, sign);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let m = ((len / dx).round() as i64).max(1);
        let ds = len / m as f64;
        let q_lo = if !closed && s == 0 { -layers } else { 0 };
        let q_hi = if !closed && s + 1 == nseg { m + layers } else { m };
        for row in 0..layers {
            let d = depth(row);
            for q in q_lo..q_hi {
                let u = (q as f64 + 0.5) * ds;
                out.push(Dummy { x: a[0] + u * tx - d * nx, z: a[1] + u * tz - d * nz, nx, nz, slip: slip(s) });
            }
        }
    }
    let vertices = if closed { 0..nseg } else { 1..nseg };
    for s in vertices {
        let prev = if s > 0 { s - 1 } else { nseg - 1 };
        let ((px, pz), (pnx, pnz)) = segment_frame(pts, prev, sign);
        let ((qx, qz), (qnx, qnz)) = segment_frame(pts, s, sign);
        let (ux, uz) = (pnx + qnx, pnz + qnz);
        let l = (ux * ux + uz * uz).sqrt();
        if !(l > FOLD_TOL) {
            return Err(SphError::input(file, format!("wall[{k}].points[{s}]"), "the wall folds back on itself (opposite normals at a vertex)"));
        }
        // fluid side convex at the vertex: a left turn for fluid on the left
        let cross = sign * (px * qz - pz * qx);
        if cross <= STRAIGHT_TOL {
            continue;
        }
        let v = pts[s];
        for r1 in 0..layers {
            for r2 in 0..layers {
                let (d1, d2) = (depth(r1), depth(r2));
                out.push(Dummy { x: v[0] - d1 * pnx - d2 * qnx, z: v[1] - d1 * pnz - d2 * qnz, nx: ux / l, nz: uz / l, slip: slip(prev) && slip(s) });
            }
        }
    }
    Ok(())
}

/// Append the dummy candidates as wall particles, in order, skipping any closer
/// than `DUPLICATE_FRACTION`·Δx to one already added.
fn push_dummies(p: &mut Particles, dummies: &[Dummy], dx: f64) {
    let tol2 = (DUPLICATE_FRACTION * dx).powi(2);
    let cell = |x: f64| (x / dx).floor() as i64;
    let mut grid: HashMap<(i64, i64), Vec<(f64, f64)>> = HashMap::new();
    for d in dummies {
        let (cx, cz) = (cell(d.x), cell(d.z));
        let taken = (cx - 1..=cx + 1).any(|i| {
            (cz - 1..=cz + 1).any(|j| {
                grid.get(&(i, j))
                    .is_some_and(|v| v.iter().any(|&(x, z)| (x - d.x).powi(2) + (z - d.z).powi(2) < tol2))
            })
        });
        if !taken {
            grid.entry((cx, cz)).or_default().push((d.x, d.z));
            p.push_wall_slip(d.x, d.z, d.nx, d.nz, d.slip);
        }
    }
}

/// Boundary particles along a polyline at spacing ≈ Δb (each segment divided into
/// a whole number of intervals), with the segment's normal on the fluid side. Each
/// segment carries particles at both its ends, so a vertex shared by two segments
/// holds one particle per segment, each with its own segment's normal: every wall
/// line then has the full tangential partition P(ξ) up to its ends (an averaged
/// diagonal normal at a corner leaves a weak spot there through which air leaks).
fn add_wall(p: &mut Particles, pts: &[[f64; 2]], side: Side, db: f64, file: &str, k: usize) -> Result<()> {
    for s in 0..pts.len() - 1 {
        let (a, b) = (pts[s], pts[s + 1]);
        let (tx, tz) = (b[0] - a[0], b[1] - a[1]);
        let len = (tx * tx + tz * tz).sqrt();
        if !(len > 0.0) {
            return Err(SphError::input(file, format!("wall[{k}].points[{}]", s + 1), "repeats the previous vertex (zero-length segment)"));
        }
        let (_, (nx, nz)) = segment_frame(pts, s, side.sign());
        let m = ((len / db).round() as usize).max(1);
        for q in 0..=m {
            let f = q as f64 / m as f64;
            p.push_wall(a[0] + f * tx, a[1] + f * tz, nx, nz);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse_case;

    const CASE: &str = include_str!("../../verification/cases/still_water.toml");

    fn setup(sets: &[&str]) -> Setup {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        build(&parse_case(CASE, "still_water.toml", &sets).unwrap(), "still_water.toml").unwrap()
    }

    /// The Adami band of the closed tank: 3 layers (h = 1.3Δx) on the Δx lattice
    /// behind each of the four walls, the four corner blocks filled, no duplicates,
    /// and together with the fluid one regular lattice.
    #[test]
    fn adami_band_continues_the_fluid_lattice() {
        let dx = 0.05;
        let s = setup(&["numerics.dx=0.05", "numerics.wall_model=adami"]);
        let p = &s.particles;
        let (n, layers) = (20usize, 3usize);
        assert_eq!(p.len() - p.n_fluid, 4 * n * layers + 4 * layers * layers);
        let on_lattice = |v: f64| ((v / dx - 0.5).round() - (v / dx - 0.5)).abs() < 1e-9;
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..p.len() {
            assert!(on_lattice(p.x[i]) && on_lattice(p.z[i]), "particle {i} at ({}, {})", p.x[i], p.z[i]);
            assert!(seen.insert(((p.x[i] / dx).floor() as i64, (p.z[i] / dx).floor() as i64)), "duplicate at ({}, {})", p.x[i], p.z[i]);
        }
        for w in p.n_fluid..p.len() {
            let (x, z) = (p.x[w], p.z[w]);
            let outside = x < 0.0 || x > 1.0 || z < 0.0 || z > 1.0;
            let depth = (-x).max(x - 1.0).max(-z).max(z - 1.0);
            assert!(outside && depth < layers as f64 * dx, "dummy at ({x}, {z})");
        }
        // the full (layers + n + layers)² square is filled
        assert_eq!(p.len(), (n + 2 * layers).pow(2));
    }

    /// The repulsive model keeps its single line of boundary particles on the wall:
    /// 21 per side (both ends), so each corner holds two, one per side with that
    /// side's normal.
    #[test]
    fn repulsive_walls_stay_on_the_line() {
        let s = setup(&["numerics.dx=0.05"]);
        let p = &s.particles;
        assert_eq!(p.len() - p.n_fluid, 4 * 21);
        for w in p.n_fluid..p.len() {
            let n = (p.nx[w], p.nz[w]);
            assert!([(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)].iter().any(|m| (n.0 - m.0).abs() < 1e-12 && (n.1 - m.1).abs() < 1e-12), "normal {n:?}");
        }
        let corner = (p.n_fluid..p.len()).filter(|&w| p.x[w].abs() < 1e-12 && p.z[w].abs() < 1e-12).count();
        assert_eq!(corner, 2);
        for w in p.n_fluid..p.len() {
            let (x, z) = (p.x[w], p.z[w]);
            assert!(x.abs() < 1e-12 || (x - 1.0).abs() < 1e-12 || z.abs() < 1e-12 || (z - 1.0).abs() < 1e-12);
        }
    }

    /// The balanced repulsive wall's κ: for the first row as placed where the
    /// water rests on the floor (Δx/2 in the shipped tank, Δx raised by half a
    /// spacing), the lattice's Δx/2 figure, finite, where it starts far above it.
    #[test]
    fn balanced_wall_takes_the_first_row_as_placed_where_it_rests_on_the_floor() {
        let dx = 0.05;
        let kappa = |sets: &[&str]| setup(&[&["numerics.dx=0.05"], sets].concat()).params.wall.calibration;
        let lattice = |first: f64| repulsive_wall::balanced_calibration(Lattice::Square, dx, 1.3 * dx, first * dx);
        assert_eq!(kappa(&[]), lattice(0.5));
        assert_eq!(kappa(&["fluid.0.z_min=0.025"]), lattice(1.0));
        // water 0.3 m above the floor: beyond the wall's reach (2h = 0.13 m)
        let high = kappa(&["fluid.0.z_min=0.3"]);
        assert!(high.is_finite());
        assert_eq!(high, lattice(0.5));
    }

    /// An open polyline with a concave vertex: bands continue past the ends, the
    /// overlap behind the vertex is removed.
    #[test]
    fn open_polyline_with_concave_vertex() {
        let dx = 0.1;
        let mut out = Vec::new();
        // fluid on the left of (0,0)→(1,0)→(1,-1): above the bed and right of the step
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, -1.0]];
        let wl = WallLine { points: pts.to_vec(), fluid_side: Side::Left, free_slip: Vec::new() };
        add_dummy_band(&mut out, &wl, DummyBand { dx, layers: 2 }, "f", 0).unwrap();
        let mut p = Particles::default();
        push_dummies(&mut p, &out, dx);
        // two rows of (10 + 2) along the bed, two columns of (10 + 2) down the step,
        // overlapping in the 2 × 2 block behind the vertex
        assert_eq!(out.len(), 2 * 12 * 2);
        assert_eq!(p.len(), 2 * 12 * 2 - 4);
        assert!(p.x.iter().zip(&p.z).all(|(&x, &z)| z < 0.0 && x < 1.0));
    }
}
