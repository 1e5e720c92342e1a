//! Range checks on a parsed case, each naming the field and the expected form.

use super::schema::{Case, FluidBlock, Shape, MAX_CHECKPOINTS_KEPT};
use crate::error::{Result, SphError};

/// Most particles (fluid plus wall, estimated from the block areas / Δx², the
/// wall lengths / spacing and, for the Adami model, its layers) a case may ask
/// for; refused before any allocation. About 350 bytes each: 50 million need
/// some 18 GB.
pub const MAX_PARTICLES: f64 = 50.0e6;
/// Range of h/Δx accepted (the kernel support 2h spans 1–10 Δx).
pub const H_FACTOR_RANGE: (f64, f64) = (0.5, 5.0);
/// Most `[[fluid]]` blocks (the set-up tests each particle against the earlier
/// blocks: its cost grows with particles × blocks).
pub const MAX_FLUID_BLOCKS: usize = 256;
/// Most output frames a case may ask for (time.end / time.output_interval).
pub const MAX_FRAMES: f64 = 1.0e6;

fn check(ok: bool, file: &str, field: &str, msg: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(SphError::input(file, field, msg()))
    }
}

fn positive(v: f64, file: &str, field: &str, unit: &str) -> Result<()> {
    check(v.is_finite() && v > 0.0, file, field, || format!("{v} must be a positive finite number [{unit}]"))
}

fn non_negative(v: f64, file: &str, field: &str, unit: &str) -> Result<()> {
    check(v.is_finite() && v >= 0.0, file, field, || format!("{v} must be a finite number ≥ 0 [{unit}]"))
}

fn finite(v: f64, file: &str, field: &str, unit: &str) -> Result<()> {
    check(v.is_finite(), file, field, || format!("{v} must be a finite number [{unit}]"))
}

/// Largest lattice jitter, as a fraction of Δx (particles must not swap sites).
pub const MAX_JITTER: f64 = 0.5;

/// The `[concentration]` table: the initial Gaussian's centre, peak and width
/// (exactly one of `t0` and `width`), and a diffusivity for fixed particles.
fn validate_concentration(c: &Case, file: &str) -> Result<()> {
    let Some(cs) = &c.concentration else { return Ok(()) };
    let d_max = c.phases.water.diffusivity.max(c.phases.air.diffusivity);
    check(!cs.fixed_particles || d_max > 0.0, file, "concentration.fixed_particles", || {
        "true needs phases.water.diffusivity or phases.air.diffusivity > 0 [m^2/s] (the diffusive limit sets Δt)".into()
    })?;
    let Some(g) = &cs.initial else { return Ok(()) };
    finite(g.cx, file, "concentration.initial.cx", "m")?;
    finite(g.cz, file, "concentration.initial.cz", "m")?;
    finite(g.amplitude, file, "concentration.initial.amplitude", "kg/m^3")?;
    match (g.t0, g.width) {
        (Some(_), Some(_)) => {
            return Err(SphError::input(file, "concentration.initial.width", "give either t0 (w² = 4·D·t0) or width, not both"));
        }
        (None, None) => {
            return Err(SphError::input(file, "concentration.initial.t0", "missing: give t0 [s] (w² = 4·D·t0, eq. 30 has t0 = 1) or width [m]"));
        }
        (Some(t0), None) => {
            positive(t0, file, "concentration.initial.t0", "s")?;
            match g.diffusivity {
                Some(d) => positive(d, file, "concentration.initial.diffusivity", "m^2/s")?,
                None => check(c.phases.water.diffusivity > 0.0, file, "concentration.initial.diffusivity", || {
                    "missing, and phases.water.diffusivity is 0: the width 4·D·t0 needs a D > 0 [m^2/s]".into()
                })?,
            }
        }
        (None, Some(w)) => {
            positive(w, file, "concentration.initial.width", "m")?;
            check(g.diffusivity.is_none(), file, "concentration.initial.diffusivity", || "only used with t0 (remove it or give t0 instead of width)".into())?;
        }
    }
    Ok(())
}

/// Axis-aligned bounding box (x_min, x_max, z_min, z_max) of a fluid block.
pub fn block_bbox(b: &FluidBlock) -> (f64, f64, f64, f64) {
    match b.shape {
        Shape::Rectangle => (b.x_min.unwrap_or(0.0), b.x_max.unwrap_or(0.0), b.z_min.unwrap_or(0.0), b.z_max.unwrap_or(0.0)),
        Shape::Circle => {
            let (cx, cz, r) = (b.cx.unwrap_or(0.0), b.cz.unwrap_or(0.0), b.r.unwrap_or(0.0));
            (cx - r, cx + r, cz - r, cz + r)
        }
    }
}

/// Whether (x, z) lies inside block `b`, its outline drawn in by `tol` [m]
/// (outwards for a negative `tol`).
pub fn inside(b: &FluidBlock, x: f64, z: f64, tol: f64) -> bool {
    match b.shape {
        Shape::Rectangle => {
            let (x0, x1, z0, z1) = block_bbox(b);
            x > x0 + tol && x < x1 - tol && z > z0 + tol && z < z1 - tol
        }
        Shape::Circle => {
            let (cx, cz, r) = (b.cx.unwrap_or(0.0), b.cz.unwrap_or(0.0), b.r.unwrap_or(0.0));
            (x - cx).powi(2) + (z - cz).powi(2) < (r - tol).powi(2)
        }
    }
}

/// Validate all ranges.
pub fn validate(c: &Case, file: &str) -> Result<()> {
    let n = &c.numerics;
    positive(n.dx, file, "numerics.dx", "m")?;
    let (h_lo, h_hi) = H_FACTOR_RANGE;
    check(n.h_factor.is_finite() && (h_lo..=h_hi).contains(&n.h_factor), file, "numerics.h_factor", || {
        format!("{} must be in [{h_lo}, {h_hi}] (h/Δx)", n.h_factor)
    })?;
    check(n.cfl.is_finite() && n.cfl > 0.0 && n.cfl <= 1.0, file, "numerics.cfl", || format!("{} must be in (0, 1]", n.cfl))?;
    non_negative(n.chi, file, "numerics.chi", "-")?;
    non_negative(n.gravity, file, "numerics.gravity", "m/s^2")?;
    non_negative(n.alpha, file, "numerics.alpha", "-")?;
    non_negative(n.delta, file, "numerics.delta", "-")?;
    non_negative(n.background_pressure, file, "numerics.background_pressure", "Pa")?;
    non_negative(n.sigma, file, "numerics.sigma", "N/m")?;
    check(n.xsph.is_finite() && (0.0..=1.0).contains(&n.xsph), file, "numerics.xsph", || format!("{} must be in [0, 1]", n.xsph))?;
    check(n.riemann_diffusion.is_finite() && (0.0..=1.0).contains(&n.riemann_diffusion), file, "numerics.riemann_diffusion", || {
        format!("{} must be in [0, 1] (1: the Riemann scheme's density diffusion as Zhang et al. 2017, 0: off)", n.riemann_diffusion)
    })?;
    // the options of the Riemann scheme's density diffusion and walls, set away from their defaults
    let riemann_only = |set: bool, field: &str| {
        check(!set || n.scheme == crate::params::SchemeKind::Riemann, file, field, || {
            "applies to scheme = \"riemann\" only (an option of its interface state: the paper's scheme has no u*, p*)".to_string()
        })
    };
    riemann_only(n.riemann_diffusion != 1.0, "numerics.riemann_diffusion")?;
    riemann_only(n.riemann_diffusion_csf, "numerics.riemann_diffusion_csf")?;
    riemann_only(!n.riemann_wall_jump.is_pair(), "numerics.riemann_wall_jump")?;
    check(n.riemann_wall_jump.is_pair() || n.wall_model == crate::params::WallModel::Adami, file, "numerics.riemann_wall_jump", || {
        "acts on the Riemann scheme's mirrored walls only: needs numerics.wall_model = \"adami\"".to_string()
    })?;
    // the options that act on the CSF force's interface fields, set away from their defaults
    let sigma_only = |set: bool, field: &str| {
        check(!set || n.sigma > 0.0, file, field, || "applies with numerics.sigma > 0 only (it acts on the CSF force's colour function and band)".to_string())
    };
    sigma_only(n.csf_colour_normalised, "numerics.csf_colour_normalised")?;
    if let Some(kb) = n.riemann_diffusion_band {
        check(kb.is_finite() && (0.0..=1.0).contains(&kb), file, "numerics.riemann_diffusion_band", || format!("{kb} must be in [0, 1] (κ_d of the pairs in the CSF band: 1 Zhang et al.'s, 0 none)"))?;
    }
    riemann_only(n.riemann_diffusion_band.is_some(), "numerics.riemann_diffusion_band")?;
    sigma_only(n.riemann_diffusion_band.is_some(), "numerics.riemann_diffusion_band")?;
    check(n.artificial_stress.is_finite() && (0.0..=1.0).contains(&n.artificial_stress), file, "numerics.artificial_stress", || {
        format!("{} must be in [0, 1] (Monaghan's ε; 0.2 is his value)", n.artificial_stress)
    })?;
    if let Some(s) = n.wall_spacing {
        positive(s, file, "numerics.wall_spacing", "m")?;
        check(n.wall_model == crate::params::WallModel::Repulsive || s == n.dx, file, "numerics.wall_spacing", || {
            format!("{s} m: the spacing applies to wall_model = \"repulsive\" only; the \"adami\" dummy particles sit on the Δx = {} m lattice (remove it)", n.dx)
        })?;
    }
    check(n.lattice != crate::params::Lattice::Staggered || n.wall_model == crate::params::WallModel::Repulsive, file, "numerics.lattice", || {
        "\"staggered\" applies to wall_model = \"repulsive\" only (the \"adami\" dummy particles continue the square Δx lattice)".to_string()
    })?;
    check(n.lattice != crate::params::Lattice::Hexagonal || n.wall_model == crate::params::WallModel::Adami, file, "numerics.lattice", || {
        "\"hexagonal\" applies to wall_model = \"adami\" only (the repulsive walls' strength is calibrated on the square and staggered lattices)".to_string()
    })?;
    non_negative(n.relax_time, file, "numerics.relax_time", "s")?;
    match n.relax_damping {
        Some(tau) => positive(tau, file, "numerics.relax_damping", "s")?,
        None => check(n.relax_time == 0.0, file, "numerics.relax_damping", || {
            format!("missing: relax_time = {} s needs the damping time τ of the relaxation (e.g. relax_damping = 0.1, in s)", n.relax_time)
        })?,
    }
    if n.scheme == crate::params::SchemeKind::Riemann {
        check(n.continuity == crate::params::ContinuityForm::Volume, file, "numerics.continuity", || {
            "\"mass\": the \"riemann\" scheme's continuity is its own volume form (set numerics.continuity = \"volume\")".to_string()
        })?;
    }
    if let Some(s) = n.still_water_level {
        finite(s, file, "numerics.still_water_level", "m")?;
    }
    if let Some(s) = n.still_water_depth {
        positive(s, file, "numerics.still_water_depth", "m")?;
    }
    if let Some(k) = &c.checkpoint {
        if let Some(steps) = k.steps {
            check(steps >= 1, file, "checkpoint.steps", || format!("{steps} must be at least 1 [steps]"))?;
        }
        if let Some(s) = k.seconds {
            positive(s, file, "checkpoint.seconds", "s")?;
        }
        check((1..=MAX_CHECKPOINTS_KEPT).contains(&k.keep), file, "checkpoint.keep", || {
            format!("{} must be in 1 ..= {MAX_CHECKPOINTS_KEPT}", k.keep)
        })?;
    }
    positive(c.time.end, file, "time.end", "s")?;
    positive(c.time.output_interval, file, "time.output_interval", "s")?;
    let frames = c.time.end / c.time.output_interval;
    check(frames <= MAX_FRAMES, file, "time.output_interval", || {
        format!("{} s would make {frames:.3e} frames up to time.end = {} s, more than the {MAX_FRAMES:.0e} allowed", c.time.output_interval, c.time.end)
    })?;
    let d = &c.domain;
    for (v, f) in [(d.x_min, "domain.x_min"), (d.x_max, "domain.x_max"), (d.z_min, "domain.z_min"), (d.z_max, "domain.z_max")] {
        finite(v, file, f, "m")?;
    }
    check(d.x_min < d.x_max, file, "domain.x_max", || format!("{} must exceed domain.x_min = {}", d.x_max, d.x_min))?;
    check(d.z_min < d.z_max, file, "domain.z_max", || format!("{} must exceed domain.z_min = {}", d.z_max, d.z_min))?;
    for (name, ph) in [("water", &c.phases.water), ("air", &c.phases.air)] {
        positive(ph.rho0, file, &format!("phases.{name}.rho0"), "kg/m^3")?;
        check(ph.gamma.is_finite() && ph.gamma >= 1.0, file, &format!("phases.{name}.gamma"), || format!("{} must be a finite number ≥ 1", ph.gamma))?;
        non_negative(ph.nu, file, &format!("phases.{name}.nu"), "m^2/s")?;
        if let Some(c0) = ph.c0 {
            positive(c0, file, &format!("phases.{name}.c0"), "m/s")?;
        }
        non_negative(ph.diffusivity, file, &format!("phases.{name}.diffusivity"), "m^2/s")?;
    }
    check(n.lattice_jitter.is_finite() && (0.0..MAX_JITTER).contains(&n.lattice_jitter), file, "numerics.lattice_jitter", || {
        format!("{} must be in [0, {MAX_JITTER}) (a fraction of Δx)", n.lattice_jitter)
    })?;
    validate_concentration(c, file)?;
    check(c.phases.water.rho0 >= c.phases.air.rho0, file, "phases.air.rho0", || {
        format!("{} must not exceed phases.water.rho0 = {} (the liquid is not the lighter phase; equal densities are allowed)", c.phases.air.rho0, c.phases.water.rho0)
    })?;
    check(!c.fluid.is_empty(), file, "fluid", || "at least one [[fluid]] block is required".into())?;
    check(c.fluid.len() <= MAX_FLUID_BLOCKS, file, "fluid", || format!("{} blocks, more than the {MAX_FLUID_BLOCKS} allowed", c.fluid.len()))?;
    let mut area = 0.0;
    for (k, b) in c.fluid.iter().enumerate() {
        let f = |x: &str| format!("fluid[{k}].{x}");
        let need = |v: Option<f64>, name: &str, unit: &str| -> Result<f64> {
            let v = v.ok_or_else(|| {
                SphError::input(file, f(name), format!("missing; a {:?} block needs it [{unit}]", b.shape).to_lowercase())
            })?;
            finite(v, file, &f(name), unit)?;
            Ok(v)
        };
        let forbid = |v: Option<f64>, name: &str| -> Result<()> {
            check(v.is_none(), file, &f(name), || format!("not a field of a {:?} block", b.shape).to_lowercase())
        };
        match b.shape {
            Shape::Rectangle => {
                let (x0, x1) = (need(b.x_min, "x_min", "m")?, need(b.x_max, "x_max", "m")?);
                let (z0, z1) = (need(b.z_min, "z_min", "m")?, need(b.z_max, "z_max", "m")?);
                check(x1 > x0, file, &f("x_max"), || format!("{x1} must exceed x_min = {x0}"))?;
                check(z1 > z0, file, &f("z_max"), || format!("{z1} must exceed z_min = {z0}"))?;
                forbid(b.cx, "cx")?;
                forbid(b.cz, "cz")?;
                forbid(b.r, "r")?;
                area += (x1 - x0) * (z1 - z0);
            }
            Shape::Circle => {
                need(b.cx, "cx", "m")?;
                need(b.cz, "cz", "m")?;
                let r = need(b.r, "r", "m")?;
                positive(r, file, &f("r"), "m")?;
                forbid(b.x_min, "x_min")?;
                forbid(b.x_max, "x_max")?;
                forbid(b.z_min, "z_min")?;
                forbid(b.z_max, "z_max")?;
                area += std::f64::consts::PI * r * r;
            }
        }
        let (x0, x1, z0, z1) = block_bbox(b);
        check(x0 >= d.x_min && x1 <= d.x_max && z0 >= d.z_min && z1 <= d.z_max, file, &format!("fluid[{k}]"), || {
            format!("block [{x0}, {x1}] × [{z0}, {z1}] m lies outside the domain [{}, {}] × [{}, {}] m", d.x_min, d.x_max, d.z_min, d.z_max)
        })?;
    }
    let fluid_estimate = area / (n.dx * n.dx);
    check(fluid_estimate <= MAX_PARTICLES, file, "numerics.dx", || {
        format!("{} m would make about {fluid_estimate:.3e} fluid particles, more than the {MAX_PARTICLES:.0e} allowed", n.dx)
    })?;
    let (mut wx0, mut wx1, mut wz0, mut wz1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut wall_len = 0.0;
    for (k, w) in c.wall.iter().enumerate() {
        check(w.points.len() >= 2, file, &format!("wall[{k}].points"), || {
            format!("{} vertices given; a wall needs at least 2 [[x, z], ...] in m", w.points.len())
        })?;
        if let Some(&s) = w.free_slip.iter().find(|&&s| s + 1 >= w.points.len()) {
            return Err(SphError::input(file, format!("wall[{k}].free_slip"), format!("segment {s} does not exist: the wall has {} segments, numbered from 0", w.points.len() - 1)));
        }
        check(w.free_slip.is_empty() || n.wall_model == crate::params::WallModel::Adami, file, &format!("wall[{k}].free_slip"), || {
            "free-slip segments need numerics.wall_model = \"adami\" (the repulsive walls exert no viscous stress)".to_string()
        })?;
        for (m, pt) in w.points.iter().enumerate() {
            let field = format!("wall[{k}].points[{m}]");
            check(pt[0].is_finite() && pt[1].is_finite(), file, &field, || format!("{pt:?} must be finite [m]"))?;
            check(pt[0] >= d.x_min && pt[0] <= d.x_max && pt[1] >= d.z_min && pt[1] <= d.z_max, file, &field, || {
                format!("{pt:?} lies outside the domain [{}, {}] × [{}, {}] m", d.x_min, d.x_max, d.z_min, d.z_max)
            })?;
            wx0 = wx0.min(pt[0]);
            wx1 = wx1.max(pt[0]);
            wz0 = wz0.min(pt[1]);
            wz1 = wz1.max(pt[1]);
            if m > 0 {
                let q = w.points[m - 1];
                let len = ((pt[0] - q[0]).powi(2) + (pt[1] - q[1]).powi(2)).sqrt();
                check(len > 0.0, file, &field, || "repeats the previous vertex (zero-length segment)".into())?;
                wall_len += len;
            }
        }
    }
    let (spacing, layers, field) = match n.wall_model {
        crate::params::WallModel::Repulsive => (n.wall_spacing.unwrap_or(n.dx), 1.0, "numerics.wall_spacing"),
        crate::params::WallModel::Adami => {
            (n.dx, crate::physics::generalized_wall::dummy_layers(n.h_factor * n.dx, n.dx) as f64, "numerics.dx")
        }
    };
    let wall_estimate = layers * (wall_len / spacing + c.wall.len() as f64);
    check(fluid_estimate + wall_estimate <= MAX_PARTICLES, file, field, || {
        format!(
            "{spacing} m would make about {wall_estimate:.3e} wall particles, with {fluid_estimate:.3e} fluid ones more than the {MAX_PARTICLES:.0e} allowed"
        )
    })?;
    if !c.wall.is_empty() {
        let tol = 1e-9 * (wx1 - wx0).abs().max(wz1 - wz0).max(1.0);
        for (k, b) in c.fluid.iter().enumerate() {
            let (x0, x1, z0, z1) = block_bbox(b);
            check(x0 >= wx0 - tol && x1 <= wx1 + tol && z0 >= wz0 - tol && z1 <= wz1 + tol, file, &format!("fluid[{k}]"), || {
                format!("block [{x0}, {x1}] × [{z0}, {z1}] m lies outside the walls' extent [{wx0}, {wx1}] × [{wz0}, {wz1}] m")
            })?;
        }
    }
    Ok(())
}
