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

/// The rates of every fluid particle, as `rates::Pass::run` computes them.
pub fn run<W: WallTerm>(nl: &NeighbourList, fields: &Fields, scheme: &Scheme, core: &PaperPair, walls: &W, buf: &mut PairBuffer, out: &mut [Rate]) {
    let phases = &scheme.params.phases;
    let (items, owners, mirrors) = (nl.items(), nl.owners(), nl.mirrors());
    let n = fields.p.n_fluid;
    let (h, eta2) = (scheme.params.h, scheme.eta2);
    buf.shared.resize(items.len(), SharedPair::default());
    // each pair once, at its entry (i, j) with i < j (fluid j only)
    buf.shared.par_iter_mut().enumerate().for_each(|(k, sh)| {
        let (i, j) = (owners[k] as usize, items[k] as usize);
        if j >= n || j < i {
            return;
        }
        let own = fields.own(i, phases);
        let pair = fields.pair(&own, j, &scheme.grad, scheme.r_max2);
        *sh = SharedPair {
            bracket: core.symmetric_bracket(&own, &pair, fields),
            gx: pair.gx,
            gz: pair.gz,
            v_dot_grad: pair.v_dot_grad,
            visc_speed: pair.cfl_speed(h, eta2),
        };
    });
    let (shared, p) = (&buf.shared, fields.p);
    out.par_iter_mut().enumerate().for_each(|(i, rate)| {
        let own = fields.own(i, phases);
        let mut s = Sums::default();
        let (from, to) = (nl.offset(i), nl.offset(i) + nl.fluid(i).len());
        for k in from..to {
            let j = items[k] as usize;
            let (sh, gx, gz) = if j > i {
                let sh = &shared[k];
                (sh, sh.gx, sh.gz)
            } else {
                let sh = &shared[mirrors[k] as usize];
                (sh, -sh.gx, -sh.gz)
            };
            let (m, rho) = (p.mass[j], p.rho[j]);
            s.drho += crate::physics::continuity::continuity_term(core.continuity, m, own.rho, rho, sh.v_dot_grad);
            s.ax -= m * sh.bracket * gx;
            s.az -= m * sh.bracket * gz;
            s.visc_speed = s.visc_speed.max(sh.visc_speed);
        }
        walls.add(&own, nl.walls(i), fields, &mut s);
        *rate = finish(scheme, fields, &own, s);
    });
}
