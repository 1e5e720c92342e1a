//! Grid convergence of a resolution sweep beyond the least-squares order
//! (`convergence`): the per-level table of deal.II's convergence tables (value,
//! ratio to the next coarser level, order log(ratio)/log(Δx ratio)), and for the
//! three finest levels Richardson extrapolation with Roache's grid convergence
//! index, by the procedure of Celik et al. (2008), "Procedure for estimation and
//! reporting of uncertainty due to discretization in CFD applications", J. Fluids
//! Eng. 130:078001, eqs. (1)–(7): with h_1 < h_2 < h_3, r_21 = h_2/h_1,
//! r_32 = h_3/h_2, ε_21 = φ_2 − φ_1, ε_32 = φ_3 − φ_2, s = sign(ε_32/ε_21), the
//! apparent order p solves p = |ln|ε_32/ε_21| + q(p)|/ln r_21,
//! q(p) = ln((r_21^p − s)/(r_32^p − s)) (fixed-point iteration); then
//! φ_ext = (r_21^p φ_1 − φ_2)/(r_21^p − 1), e_a = |(φ_1 − φ_2)/φ_1| and
//! GCI_fine = 1.25 e_a/(r_21^p − 1) (safety factor 1.25 for three grids).
//! Oscillatory convergence (s < 0) is flagged: Celik et al. then report p but
//! warn that the index is not reliable.

/// One level of a sweep, finest first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Spacing h [m] (or the axis's unit).
    pub h: f64,
    pub value: f64,
    /// |value of the next coarser level| / |value| (None at the coarsest).
    pub ratio: Option<f64>,
    /// ln(ratio)/ln(h_coarser/h) (None at the coarsest).
    pub order: Option<f64>,
}

/// Richardson extrapolation and GCI of the three finest levels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridConvergence {
    /// Apparent order p [-].
    pub order: f64,
    /// φ_ext, the extrapolated value.
    pub extrapolated: f64,
    /// e_a = |(φ_1 − φ_2)/φ_1| [-].
    pub relative_change: f64,
    /// GCI_fine = 1.25 e_a/(r_21^p − 1) [-] (a fraction of φ_1).
    pub gci_fine: f64,
    /// s < 0: the three values oscillate.
    pub oscillatory: bool,
}

/// Safety factor of the three-grid GCI (Celik et al. 2008).
pub const SAFETY_FACTOR: f64 = 1.25;
/// Fixed-point iterations for p and the change below which they stop.
const ITERATIONS: usize = 200;
const TOLERANCE: f64 = 1e-12;

/// The per-level table of `(h, value)` points, finest first (sorted by h; points
/// with a non-finite value are left out).
pub fn levels(points: &[(f64, f64)]) -> Vec<Level> {
    let mut pts: Vec<(f64, f64)> = points.iter().copied().filter(|(h, v)| h.is_finite() && *h > 0.0 && v.is_finite()).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    (0..pts.len())
        .map(|k| {
            let (h, v) = pts[k];
            let coarser = pts.get(k + 1);
            let ratio = coarser.filter(|_| v != 0.0).map(|c| c.1.abs() / v.abs());
            let order = coarser.zip(ratio).filter(|(c, r)| *r > 0.0 && c.0 > h).map(|(c, r)| r.ln() / (c.0 / h).ln());
            Level { h, value: v, ratio, order }
        })
        .collect()
}

/// Richardson extrapolation and GCI from the three finest levels of `points`
/// (None with fewer than three distinct spacings, equal values or a zero finest value).
pub fn grid_convergence(points: &[(f64, f64)]) -> Option<GridConvergence> {
    let lv = levels(points);
    if lv.len() < 3 {
        return None;
    }
    let (h1, h2, h3) = (lv[0].h, lv[1].h, lv[2].h);
    let (f1, f2, f3) = (lv[0].value, lv[1].value, lv[2].value);
    if !(h2 > h1 && h3 > h2) || f1 == 0.0 {
        return None;
    }
    let (r21, r32) = (h2 / h1, h3 / h2);
    let (e21, e32) = (f2 - f1, f3 - f2);
    if e21 == 0.0 || e32 == 0.0 {
        return None;
    }
    let s = (e32 / e21).signum();
    let ln_ratio = (e32 / e21).abs().ln();
    let mut p = (ln_ratio / r21.ln()).abs();
    for _ in 0..ITERATIONS {
        let q = ((r21.powf(p) - s) / (r32.powf(p) - s)).ln();
        let next = ((ln_ratio + q) / r21.ln()).abs();
        if !next.is_finite() {
            return None;
        }
        let done = (next - p).abs() < TOLERANCE;
        p = next;
        if done {
            break;
        }
    }
    let rp = r21.powf(p);
    let relative_change = ((f1 - f2) / f1).abs();
    Some(GridConvergence { order: p, extrapolated: (rp * f1 - f2) / (rp - 1.0), relative_change, gci_fine: SAFETY_FACTOR * relative_change / (rp - 1.0), oscillatory: s < 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ = 1 + 0.5 h² on h = 0.01, 0.02, 0.04: p = 2, φ_ext = 1, GCI = 1.25·e_a/3.
    #[test]
    fn exact_second_order_sweep_extrapolates_to_its_limit() {
        let pts: Vec<(f64, f64)> = [0.04, 0.01, 0.02].iter().map(|&h: &f64| (h, 1.0 + 0.5 * h * h)).collect();
        let g = grid_convergence(&pts).unwrap();
        assert!((g.order - 2.0).abs() < 1e-9, "{g:?}");
        assert!((g.extrapolated - 1.0).abs() < 1e-12, "{g:?}");
        let ea: f64 = 0.5 * (0.0004 - 0.0001) / (1.0 + 0.5 * 0.0001);
        assert!((g.gci_fine - 1.25 * ea / 3.0).abs() < 1e-12 && !g.oscillatory);
        let lv = levels(&pts);
        assert_eq!(lv.iter().map(|l| l.h).collect::<Vec<_>>(), vec![0.01, 0.02, 0.04]);
        assert!(lv[2].ratio.is_none() && lv[2].order.is_none());
    }

    /// Non-uniform refinement (r_21 = 2, r_32 = 1.5) on φ = h^1.5: the iteration finds p.
    #[test]
    fn unequal_ratios_need_the_iteration() {
        let pts: Vec<(f64, f64)> = [0.01, 0.02, 0.03].iter().map(|&h: &f64| (h, h.powf(1.5))).collect();
        let g = grid_convergence(&pts).unwrap();
        assert!((g.order - 1.5).abs() < 1e-8, "{g:?}");
        assert!(g.extrapolated.abs() < 1e-12, "{g:?}");
        // the per-level order of an error e = h^1.5 is 1.5 on each pair
        for l in &levels(&pts)[..2] {
            assert!((l.order.unwrap() - 1.5).abs() < 1e-12);
        }
    }

    #[test]
    fn oscillation_is_flagged_and_degenerate_sweeps_give_none() {
        let g = grid_convergence(&[(0.01, 1.0), (0.02, 1.1), (0.04, 0.8)]).unwrap();
        assert!(g.oscillatory, "{g:?}");
        assert!(grid_convergence(&[(0.01, 1.0), (0.02, 1.1)]).is_none());
        assert!(grid_convergence(&[(0.01, 1.0), (0.02, 1.0), (0.04, 1.0)]).is_none());
        assert!(grid_convergence(&[(0.01, 0.0), (0.02, 1.0), (0.04, 2.0)]).is_none());
    }
}
