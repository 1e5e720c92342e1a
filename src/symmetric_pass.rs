//! The fused force pass of `crate::rates` with each fluid pair's symmetric part
//! evaluated once instead of twice: the kernel gradient factor F, ∇_iW_ij,
//! v_ij·∇_iW_ij, the bracket B_ij of momentum (6) (the paper's pair core,
//! `PaperPair::symmetric_bracket`) and the CFL term h|v_ij·r_ij|/(r²+η²) are
//! computed for the entry (i, j) with i < j and read back, ∇W negated, at (j, i).
//! Each is bit for bit what the pair loop computes from j's side (the swap negates
//! r_ij and v_ij exactly and leaves every sum and product unchanged), and each
//! particle then gathers its sums in its neighbour order with the same
//! operations, so the rates are bit-identical to the pair loop's on any thread
//! count. Used for the paper's pair core without optional pair terms (every
//! other scheme runs the pair loop).

use crate::neighbours::NeighbourList;
use crate::physics::pair::{Fields, Sums, WallTerm};
use crate::physics::paper_pair::PaperPair;
use crate::rates::{finish, Rate};
use crate::scheme::Scheme;
use rayon::prelude::*;

/// What one fluid pair (i, j), i < j, shares with (j, i).
#[derive(Debug, Clone, Copy, Default)]
pub struct SharedPair {
    /// B_ij [Pa/(kg/m³)²].
    bracket: f64,
    /// ∇_iW_ij [1/m³] (−∇_jW_ji).
    gx: f64,
    gz: f64,
    /// v_ij·∇_iW_ij [1/(m² s)] (= v_ji·∇_jW_ji).
    v_dot_grad: f64,
    /// h|v_ij·r_ij|/(r²+η²) within the support, 0 outside [m/s].
    visc_speed: f64,
}

/// The pass's pair buffer, one slot per neighbour-list entry (kept between
/// evaluations so that a step does not allocate).
#[derive(Debug, Clone, Default)]
pub struct PairBuffer {
    shared: Vec<SharedPair>,
}

impl PairBuffer {
    pub fn heap_bytes(&self) -> usize {
        crate::memory::vec_bytes(&self.shared)
    }
}

/// The paper's pair core of `scheme` when the scheme can run this pass (no
/// optional pair term); None otherwise.
pub fn core(scheme: &Scheme) -> Option<&PaperPair> {
    let (delta, solute, xsph, stress) = &scheme.terms;
    match &scheme.core {
        crate::scheme::Core::Paper(c) if delta.is_none() && solute.is_none() && xsph.is_none() && stress.is_none() => Some(c),
        _ => None,
    }
}

/// Whether `scheme` can run this pass.
pub fn applies(scheme: &Scheme) -> bool {
    core(scheme).is_some()
}

/// Fluid particles whose pairs one task of the pair pass computes (small enough
/// that a case of a few thousand particles splits into dozens of tasks).
const TASK_ROWS: usize = 64;

/// The rates of every fluid particle, as `rates::Pass::run` computes them.
pub fn run<W: WallTerm>(nl: &NeighbourList, fields: &Fields, scheme: &Scheme, core: &PaperPair, walls: &W, buf: &mut PairBuffer, out: &mut [Rate]) {
    let phases = &scheme.params.phases;
    let (items, mirrors) = (nl.items(), nl.mirrors());
    let n = fields.p.n_fluid;
    let (h, eta2) = (scheme.params.h, scheme.eta2);
    buf.shared.resize(items.len(), SharedPair::default());
    // each pair once, at its entry (i, j) with i < j: the tail of i's fluid row
    // (ascending); the tasks' rows own disjoint runs of slots
    let mut tasks = Vec::with_capacity(n.div_ceil(TASK_ROWS));
    let (mut rest, mut at) = (&mut buf.shared[..], 0);
    for first in (0..n).step_by(TASK_ROWS) {
        let end = nl.offset((first + TASK_ROWS).min(n));
        let (slots, tail) = std::mem::take(&mut rest).split_at_mut(end - at);
        tasks.push((first, slots));
        (rest, at) = (tail, end);
    }
    tasks.into_par_iter().for_each(|(first, slots)| {
        let base = nl.offset(first);
        for i in first..(first + TASK_ROWS).min(n) {
            let own = fields.own(i, phases);
            let row = nl.fluid(i);
            let from = row.partition_point(|&j| (j as usize) <= i);
            let off = nl.offset(i) - base;
            for (sh, &j) in slots[off + from..off + row.len()].iter_mut().zip(&row[from..]) {
                let pair = fields.pair(&own, j as usize, &scheme.grad, scheme.r_max2);
                *sh = SharedPair {
                    bracket: core.symmetric_bracket(&own, &pair, fields),
                    gx: pair.gx,
                    gz: pair.gz,
                    v_dot_grad: pair.v_dot_grad,
                    visc_speed: pair.cfl_speed(h, eta2),
                };
            }
        }
    });
    let (shared, p) = (&buf.shared, fields.p);
    out.par_iter_mut().enumerate().for_each(|(i, rate)| {
        let own = fields.own(i, phases);
        let mut s = Sums::default();
        let (row, from) = (nl.fluid(i), nl.offset(i));
        let mut add = |j: u32, sh: &SharedPair, gx: f64, gz: f64| {
            let (m, rho) = (p.mass[j as usize], p.rho[j as usize]);
            s.drho += crate::physics::continuity::continuity_term(core.continuity, m, own.rho, rho, sh.v_dot_grad);
            s.ax -= m * sh.bracket * gx;
            s.az -= m * sh.bracket * gz;
            s.visc_speed = s.visc_speed.max(sh.visc_speed);
        };
        // in row order: the neighbours below i (their pair at the mirror entry,
        // ∇W negated), then those above (at the entry itself)
        let mid = row.partition_point(|&j| (j as usize) < i);
        for (&j, &k) in row[..mid].iter().zip(&mirrors[from..from + mid]) {
            let sh = &shared[k as usize];
            add(j, sh, -sh.gx, -sh.gz);
        }
        for (&j, sh) in row[mid..].iter().zip(&shared[from + mid..from + row.len()]) {
            add(j, sh, sh.gx, sh.gz);
        }
        walls.add(&own, nl.walls(i), fields, &mut s);
        *rate = finish(scheme, fields, &own, s);
    });
}
