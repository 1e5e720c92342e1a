//! The triangular ("hexagonal") initial lattice, `numerics.lattice = "hexagonal"`:
//! each rectangular block filled with rows about Δz_h = Δx·(√3/2)^½ apart and
//! columns Δx_h = Δx/(√3/2)^½ apart (Δx_h·Δz_h = Δx², the square lattice's particle
//! density), the counts rounded so that they fill the block exactly; even rows sit
//! at ¼ of a column spacing from the block's left edge, odd rows at ¾. A block
//! resting on an earlier one continues its row parity, so that the packing runs
//! on across the interface. A `replace` block (a bubble in the water) takes over
//! the earlier blocks' sites inside it, so that the packing runs on through its
//! outline. Each particle carries its cell, Δx_h·Δz_h.

use super::schema::{FluidBlock, FluidPhase, Shape};
use super::validate::{block_bbox, inside};

/// Row spacing over Δx of the ideal triangular lattice of particle density 1/Δx²:
/// (√3/2)^½ (the column spacing is Δx over it).
pub fn row_factor() -> f64 {
    (0.75f64).sqrt().sqrt()
}

/// One block's fitted lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HexBlock {
    /// Columns and rows.
    pub nx: usize,
    pub nz: usize,
    /// Column and row spacings [m].
    pub dx: f64,
    pub dz: f64,
    /// Parity of the first (lowest) row: 0 puts it at ¼ of a column spacing from the left edge.
    pub parity: usize,
}

/// One lattice site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    pub x: f64,
    pub z: f64,
    pub phase: FluidPhase,
    /// The cell of the lattice the site belongs to: width and height [m].
    pub cell: (f64, f64),
}

/// A case's blocks that the hexagonal lattice cannot fill as given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LatticeError {
    /// Block `k` (not `replace`) overlaps the earlier block `m`.
    Overlap { k: usize, m: usize },
    /// The `replace` block `k` reaches outside the blocks before it, whose sites it takes over.
    Uncovered { k: usize },
}

/// Slack of "this block rests on that one", relative to Δx.
const TOUCH_TOL: f64 = 1e-9;

/// Points on a `replace` block's outline checked to lie in the earlier blocks.
const OUTLINE_SAMPLES: usize = 64;

/// Fraction of the size by which the outline samples are drawn inwards.
const OUTLINE_INSET: f64 = 1e-9;

/// The fitted lattices of the blocks, in order; `None` for a `replace` block, which
/// takes over the sites of the earlier blocks inside it (so that a carved circle
/// continues the lattice around it). A rectangle whose bottom is an earlier
/// rectangle's top, over a common x-range, starts with the parity after that
/// block's top row; a circle (not `replace`) is filled from its bounding square.
pub fn fit(blocks: &[FluidBlock], dx: f64) -> Vec<Option<HexBlock>> {
    let k = row_factor();
    let mut out: Vec<Option<HexBlock>> = Vec::with_capacity(blocks.len());
    for b in blocks {
        if b.replace {
            out.push(None);
            continue;
        }
        let (x0, x1, z0, z1) = block_bbox(b);
        let nx = (((x1 - x0) * k / dx).round() as usize).max(1);
        let nz = (((z1 - z0) / (k * dx)).round() as usize).max(1);
        let beneath = blocks[..out.len()].iter().zip(&out).find_map(|(e, h)| {
            let (ex0, ex1, _, ez1) = block_bbox(e);
            let rests = b.shape == Shape::Rectangle && e.shape == Shape::Rectangle && (ez1 - z0).abs() <= TOUCH_TOL * dx && ex0 < x1 && ex1 > x0;
            h.filter(|_| rests)
        });
        let parity = beneath.map_or(0, |h| (h.parity + h.nz) % 2);
        out.push(Some(HexBlock { nx, nz, dx: (x1 - x0) / nx as f64, dz: (z1 - z0) / nz as f64, parity }));
    }
    out
}

/// Whether block `b` claims the site (x, z): a rectangle x_min ≤ x < x_max,
/// z_min ≤ z < z_max (as the square lattice's), a circle its interior.
fn claims(b: &FluidBlock, x: f64, z: f64) -> bool {
    match b.shape {
        Shape::Rectangle => {
            let (x0, x1, z0, z1) = block_bbox(b);
            x >= x0 && x < x1 && z >= z0 && z < z1
        }
        Shape::Circle => inside(b, x, z, 0.0),
    }
}

/// Points just inside a block's outline.
fn outline(b: &FluidBlock) -> Vec<(f64, f64)> {
    let (x0, x1, z0, z1) = block_bbox(b);
    let (ex, ez) = (OUTLINE_INSET * (x1 - x0), OUTLINE_INSET * (z1 - z0));
    match b.shape {
        Shape::Rectangle => vec![(x0 + ex, z0 + ez), (x1 - ex, z0 + ez), (x1 - ex, z1 - ez), (x0 + ex, z1 - ez)],
        Shape::Circle => {
            let (cx, cz, r) = (0.5 * (x0 + x1), 0.5 * (z0 + z1), 0.5 * (x1 - x0) * (1.0 - OUTLINE_INSET));
            (0..OUTLINE_SAMPLES)
                .map(|s| {
                    let a = std::f64::consts::TAU * s as f64 / OUTLINE_SAMPLES as f64;
                    (cx + r * a.cos(), cz + r * a.sin())
                })
                .collect()
        }
    }
}

/// The lattice sites of every block, block by block, row by row from the bottom;
/// a `replace` block gives its phase to the earlier sites inside it.
pub fn sites(blocks: &[FluidBlock], fitted: &[Option<HexBlock>]) -> Result<Vec<Site>, LatticeError> {
    let mut out: Vec<Site> = Vec::new();
    for (k, (b, h)) in blocks.iter().zip(fitted).enumerate() {
        let Some(h) = h else {
            let lattice_blocks = || (0..k).filter(|&m| fitted[m].is_some());
            if !outline(b).iter().all(|&(x, z)| lattice_blocks().any(|m| claims(&blocks[m], x, z))) {
                return Err(LatticeError::Uncovered { k });
            }
            for s in out.iter_mut().filter(|s| claims(b, s.x, s.z)) {
                s.phase = b.phase;
            }
            continue;
        };
        let (x0, _, z0, _) = block_bbox(b);
        for j in 0..h.nz {
            let shift = if (h.parity + j) % 2 == 0 { 0.25 } else { 0.75 };
            let z = z0 + (j as f64 + 0.5) * h.dz;
            for i in 0..h.nx {
                let x = x0 + (i as f64 + shift) * h.dx;
                if b.shape == Shape::Circle && !claims(b, x, z) {
                    continue;
                }
                if let Some(m) = (0..k).find(|&m| fitted[m].is_some() && claims(&blocks[m], x, z)) {
                    return Err(LatticeError::Overlap { k, m });
                }
                out.push(Site { x, z, phase: b.phase, cell: (h.dx, h.dz) });
            }
        }
    }
    Ok(out)
}

/// The interval [lo, hi) of the vertical line at x that block `b` covers, if any.
fn chord(b: &FluidBlock, x: f64) -> Option<(f64, f64)> {
    match b.shape {
        Shape::Rectangle => {
            let (x0, x1, z0, z1) = block_bbox(b);
            (x >= x0 && x < x1).then_some((z0, z1))
        }
        Shape::Circle => {
            let (cx, cz, r) = (b.cx.unwrap_or(0.0), b.cz.unwrap_or(0.0), b.r.unwrap_or(0.0));
            let s2 = r * r - (x - cx).powi(2);
            (s2 > 0.0).then(|| (cz - s2.sqrt(), cz + s2.sqrt()))
        }
    }
}

/// Total length of the union of intervals, each clipped to [lo, hi].
fn union_length(mut iv: Vec<(f64, f64)>, lo: f64, hi: f64) -> f64 {
    iv.retain(|&(a, b)| b > lo && a < hi);
    iv.sort_by(|p, q| p.0.total_cmp(&q.0));
    let (mut total, mut reach) = (0.0, lo);
    for (a, b) in iv {
        let (a, b) = (a.max(reach), b.min(hi));
        if b > a {
            total += b - a;
            reach = b;
        }
    }
    total
}

/// Hydrostatic pressure at (x, z) [Pa]: g times the weight per unit area of the
/// blocks above z on the vertical line through x (`rho0[k]` is block k's reference
/// density), each less the parts that later `replace` blocks carve out of it.
/// On the fitted rows of rectangles this is the discrete column sum: rows are
/// cell-centred.
pub fn hydrostatic_pressure(blocks: &[FluidBlock], rho0: &[f64], g: f64, x: f64, z: f64) -> f64 {
    let load: f64 = blocks
        .iter()
        .zip(rho0)
        .enumerate()
        .filter_map(|(k, (b, &r))| {
            let (z0, z1) = chord(b, x).filter(|&(_, z1)| z1 > z)?;
            let lo = z.max(z0);
            let carved: Vec<(f64, f64)> = blocks[k + 1..].iter().filter(|c| c.replace).filter_map(|c| chord(c, x)).collect();
            let cut = if carved.is_empty() { 0.0 } else { union_length(carved, lo, z1) };
            Some(r * (z1 - lo - cut))
        })
        .sum();
    g * load
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(phase: FluidPhase, c: (f64, f64), r: f64, replace: bool) -> FluidBlock {
        FluidBlock { phase, shape: Shape::Circle, x_min: None, x_max: None, z_min: None, z_max: None, cx: Some(c.0), cz: Some(c.1), r: Some(r), replace }
    }

    fn rect(phase: FluidPhase, x: (f64, f64), z: (f64, f64)) -> FluidBlock {
        FluidBlock { phase, shape: Shape::Rectangle, x_min: Some(x.0), x_max: Some(x.1), z_min: Some(z.0), z_max: Some(z.1), cx: None, cz: None, r: None, replace: false }
    }

    #[test]
    fn fitted_rows_fill_the_block_at_the_square_lattice_density() {
        let dx = 0.02;
        let b = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 0.5))];
        let h = fit(&b, dx)[0].unwrap();
        // 1 m·0.9306/0.02 = 46.5 → 47 columns; 0.5 m/(0.9306·0.02) = 26.9 → 27 rows
        assert_eq!((h.nx, h.nz), (47, 27));
        assert!((h.dx * h.nx as f64 - 1.0).abs() < 1e-12 && (h.dz * h.nz as f64 - 0.5).abs() < 1e-12);
        // within the rounding of the counts, one particle per Δx²
        assert!((h.dx * h.dz / (dx * dx) - 1.0).abs() < 0.03, "cell {} m² against Δx² {}", h.dx * h.dz, dx * dx);
        // the aspect is the triangular lattice's √3/2 within the rounding
        assert!((h.dz / h.dx - 0.75f64.sqrt()).abs() < 0.01);
        let s = sites(&b, &[Some(h)]).unwrap();
        assert_eq!(s.len(), 47 * 27);
        // every other row shifted by half a column spacing, inside the block
        assert!((s[0].x - 0.25 * h.dx).abs() < 1e-12 && (s[47].x - 0.75 * h.dx).abs() < 1e-12);
        assert!(s.iter().all(|q| q.x > 0.0 && q.x < 1.0 && q.z > 0.0 && q.z < 0.5));
    }

    #[test]
    fn a_block_resting_on_another_continues_its_rows() {
        let b = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 0.5)), rect(FluidPhase::Air, (0.0, 1.0), (0.5, 1.0))];
        let h: Vec<HexBlock> = fit(&b, 0.04).into_iter().flatten().collect();
        // 0.5/(0.9306·0.04) = 13.4 → 13 rows: the top water row has parity 0, the first air row 1
        assert_eq!(h[0].nz, 13);
        assert_eq!(h[1].parity, 1);
        // a block beside (not on) the first starts afresh
        let side = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 0.5)), rect(FluidPhase::Air, (1.0, 2.0), (0.0, 0.5))];
        assert_eq!(fit(&side, 0.04)[1].unwrap().parity, 0);
    }

    #[test]
    fn hydrostatic_pressure_is_the_weight_above() {
        let b = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 0.5)), rect(FluidPhase::Air, (0.0, 1.0), (0.5, 1.0))];
        let rho = [1000.0, 1.2];
        let p = hydrostatic_pressure(&b, &rho, 9.81, 0.3, 0.2);
        assert!((p - 9.81 * (1000.0 * 0.3 + 1.2 * 0.5)).abs() < 1e-9);
        assert!((hydrostatic_pressure(&b, &rho, 9.81, 0.3, 0.9) - 9.81 * 1.2 * 0.1).abs() < 1e-12);
        // outside every block's x-range nothing is above
        assert_eq!(hydrostatic_pressure(&b, &rho, 9.81, 1.5, 0.2), 0.0);
    }

    #[test]
    fn a_carved_bubble_takes_over_the_sites_inside_it() {
        let dx = 0.025;
        let water = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 2.0))];
        let b = [water[0].clone(), circle(FluidPhase::Air, (0.5, 0.5), 0.25, true)];
        let fitted = fit(&b, dx);
        assert!(fitted[1].is_none());
        let s = sites(&b, &fitted).unwrap();
        let plain = sites(&water, &fit(&water, dx)).unwrap();
        // the same sites as the water block alone, the packing unbroken
        assert_eq!(s.len(), plain.len());
        assert!(s.iter().zip(&plain).all(|(a, p)| a.x == p.x && a.z == p.z && a.cell == p.cell));
        // air exactly inside the circle
        for q in &s {
            let inner = (q.x - 0.5).powi(2) + (q.z - 0.5).powi(2) < 0.25 * 0.25;
            assert_eq!(q.phase == FluidPhase::Air, inner, "site ({}, {})", q.x, q.z);
        }
        // about πr²/Δx² of them: 314.2 at d/Δx = 20
        let n_air = s.iter().filter(|q| q.phase == FluidPhase::Air).count() as f64;
        let cell = s[0].cell.0 * s[0].cell.1;
        let area = std::f64::consts::PI * 0.25 * 0.25;
        assert!((n_air * cell / area - 1.0).abs() < 0.02, "{n_air} air sites of {cell} m² against {area} m²");
    }

    #[test]
    fn a_lone_circle_is_filled_from_its_bounding_square() {
        let b = [circle(FluidPhase::Water, (0.0, 0.0), 0.5, false)];
        let s = sites(&b, &fit(&b, 0.02)).unwrap();
        assert!(s.iter().all(|q| q.x * q.x + q.z * q.z < 0.25));
        let cell = s[0].cell.0 * s[0].cell.1;
        assert!((s.len() as f64 * cell / (std::f64::consts::PI * 0.25) - 1.0).abs() < 0.02, "{} sites", s.len());
    }

    #[test]
    fn blocks_the_lattice_cannot_fill_are_named() {
        let w = rect(FluidPhase::Water, (0.0, 1.0), (0.0, 1.0));
        // a bubble poking out of the water's top
        let out = [w.clone(), circle(FluidPhase::Air, (0.5, 0.9), 0.2, true)];
        assert_eq!(sites(&out, &fit(&out, 0.04)), Err(LatticeError::Uncovered { k: 1 }));
        // two rectangles overlapping without replace
        let both = [w.clone(), rect(FluidPhase::Air, (0.5, 1.5), (0.5, 1.5))];
        assert_eq!(sites(&both, &fit(&both, 0.04)), Err(LatticeError::Overlap { k: 1, m: 0 }));
    }

    #[test]
    fn hydrostatic_pressure_counts_the_carved_bubble_with_its_own_density() {
        let b = [rect(FluidPhase::Water, (0.0, 1.0), (0.0, 2.0)), circle(FluidPhase::Air, (0.5, 0.5), 0.25, true)];
        let rho = [1000.0, 100.0];
        let g = 0.98;
        // at the bubble's centre: 1.25 m of water, 0.25 m of air
        let centre = hydrostatic_pressure(&b, &rho, g, 0.5, 0.5);
        assert!((centre - g * (1000.0 * 1.25 + 100.0 * 0.25)).abs() < 1e-9, "{centre}");
        // beneath it: the whole chord of 0.5 m is air
        let below = hydrostatic_pressure(&b, &rho, g, 0.5, 0.1);
        assert!((below - g * (1000.0 * 1.4 + 100.0 * 0.5)).abs() < 1e-9, "{below}");
        // beside it, water only
        assert!((hydrostatic_pressure(&b, &rho, g, 0.1, 0.5) - g * 1000.0 * 1.5).abs() < 1e-9);
    }
}
