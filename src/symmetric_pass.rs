//! The fused force pass of `crate::rates` with each fluid pair's symmetric part
//! evaluated once instead of twice: the kernel gradient factor F, ∇_iW_ij,
//! v_ij·∇_iW_ij, the bracket B_ij of momentum (6) (the paper's pair core,
//! `PaperPair::symmetric_bracket`) and the CFL term h|v_ij·r_ij|/(r²+η²) are
//! computed for the entry (i, j) with i < j and read back, ∇W negated, at (j, i).
//! Each is bit for bit what the pair loop computes from j's side (the swap negates
//! r_ij and v_ij exactly and leaves every sum and product unchanged), and each
//! particle then gathers its sums in its neighbour order with the same
//! operations, so the rates are bit-identical to the pair loop's on any thread
//! count. Used for the paper's pair core with no optional pair term but the
//! solute flux (23), whose F_ij = r_ij·∇_iW_ij/(r²+η²) is shared the same way
//! and its rate formed in the gather (every other scheme runs the pair loop).

use crate::neighbours::NeighbourList;
use crate::physics::concentration::SoluteFlux;
use crate::physics::pair::{Fields, Own, Pair, Sums, WallTerm};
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
    /// The solute flux's F_ij [1/m²] per slot (empty when C is not evolved).
    flux: Vec<f64>,
}

impl PairBuffer {
    pub fn heap_bytes(&self) -> usize {
        crate::memory::vec_bytes(&self.shared) + crate::memory::vec_bytes(&self.flux)
    }
}

/// The paper's pair core of `scheme` when the scheme can run this pass (no
/// optional pair term but the solute flux); None otherwise.
pub fn core(scheme: &Scheme) -> Option<&PaperPair> {
    let (delta, _, xsph, stress) = &scheme.terms;
    match &scheme.core {
        crate::scheme::Core::Paper(c) if delta.is_none() && xsph.is_none() && stress.is_none() => Some(c),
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
    let pass = Pass { nl, fields, scheme, core };
    match scheme.terms.1.as_ref() {
        None => pass.run(NoSolute, walls, buf, out),
        Some(solute) => pass.run(solute, walls, buf, out),
    }
}

/// What both halves of the pass read.
struct Pass<'a> {
    nl: &'a NeighbourList,
    fields: &'a Fields<'a>,
    scheme: &'a Scheme,
    core: &'a PaperPair,
}

/// The solute flux's part of the pass: nothing ([`NoSolute`]) or (23), its
/// F_ij shared per pair and its rate formed in the gather.
trait SoluteGather: Copy + Sync {
    /// Whether there is a flux (a slot of F_ij per entry).
    const ON: bool;
    /// F_ij of the pair (unused when not [`Self::ON`]).
    fn flux_factor(self, pair: &Pair) -> f64;
    /// Add the pair `sh`, slot `entry.1`, of fluid neighbour `entry.0` to dC_i/dt.
    fn add(self, own: &Own, entry: (usize, usize), sh: &SharedPair, flux: &[f64], f: &Fields, s: &mut Sums);
}

#[derive(Clone, Copy)]
struct NoSolute;

impl SoluteGather for NoSolute {
    const ON: bool = false;
    #[inline(always)]
    fn flux_factor(self, _: &Pair) -> f64 {
        0.0
    }
    #[inline(always)]
    fn add(self, _: &Own, _: (usize, usize), _: &SharedPair, _: &[f64], _: &Fields, _: &mut Sums) {}
}

impl SoluteGather for &SoluteFlux {
    const ON: bool = true;
    #[inline(always)]
    fn flux_factor(self, pair: &Pair) -> f64 {
        SoluteFlux::flux_factor(self, pair)
    }
    #[inline(always)]
    fn add(self, own: &Own, (j, at): (usize, usize), sh: &SharedPair, flux: &[f64], f: &Fields, s: &mut Sums) {
        s.dconc += self.rate(own, j, flux[at], sh.v_dot_grad, f);
    }
}

/// What the gather adds per entry.
struct Entry<'a, S> {
    fields: &'a Fields<'a>,
    core: &'a PaperPair,
    flux: &'a [f64],
    solute: S,
}

impl<S: SoluteGather> Entry<'_, S> {
    /// Fluid neighbour j of `own`, its pair `sh` at slot `slot`, with ∇W
    /// (gx, gz) as i sees it.
    #[inline(always)]
    fn add(&self, own: &Own, (j, slot): (usize, usize), sh: &SharedPair, (gx, gz): (f64, f64), s: &mut Sums) {
        let p = self.fields.p;
        let (m, rho) = (p.mass[j], p.rho[j]);
        s.drho += crate::physics::continuity::continuity_term(self.core.continuity, m, own.rho, rho, sh.v_dot_grad);
        self.solute.add(own, (j, slot), sh, self.flux, self.fields, s);
        s.ax -= m * sh.bracket * gx;
        s.az -= m * sh.bracket * gz;
        s.visc_speed = s.visc_speed.max(sh.visc_speed);
    }
}

impl Pass<'_> {
    fn run<W: WallTerm, S: SoluteGather>(&self, solute: S, walls: &W, buf: &mut PairBuffer, out: &mut [Rate]) {
        let len = self.nl.items().len();
        buf.shared.resize(len, SharedPair::default());
        buf.flux.resize(if S::ON { len } else { 0 }, 0.0);
        self.pairs(solute, buf);
        self.gather(solute, walls, buf, out);
    }

    /// Each pair once, at its entry (i, j) with i < j: the tail of i's fluid row
    /// (ascending); the tasks' rows own disjoint runs of slots.
    fn pairs<S: SoluteGather>(&self, solute: S, buf: &mut PairBuffer) {
        let Self { nl, fields, scheme, core } = *self;
        let (phases, n) = (&scheme.params.phases, fields.p.n_fluid);
        let (h, eta2) = (scheme.params.h, scheme.eta2);
        let mut tasks = Vec::with_capacity(n.div_ceil(TASK_ROWS));
        let (mut rest, mut rest_flux, mut at) = (&mut buf.shared[..], &mut buf.flux[..], 0);
        for first in (0..n).step_by(TASK_ROWS) {
            let end = nl.offset((first + TASK_ROWS).min(n));
            let (slots, tail) = std::mem::take(&mut rest).split_at_mut(end - at);
            let (flux, flux_tail) = std::mem::take(&mut rest_flux).split_at_mut(if S::ON { end - at } else { 0 });
            tasks.push((first, slots, flux));
            (rest, rest_flux, at) = (tail, flux_tail, end);
        }
        tasks.into_par_iter().for_each(|(first, slots, flux)| {
            let base = nl.offset(first);
            for i in first..(first + TASK_ROWS).min(n) {
                let own = fields.own(i, phases);
                let row = nl.fluid(i);
                let from = row.partition_point(|&j| (j as usize) <= i);
                let off = nl.offset(i) - base;
                for (t, (sh, &j)) in slots[off + from..off + row.len()].iter_mut().zip(&row[from..]).enumerate() {
                    let pair = fields.pair(&own, j as usize, &scheme.grad, scheme.r_max2);
                    *sh = SharedPair {
                        bracket: core.symmetric_bracket(&own, &pair, fields),
                        gx: pair.gx,
                        gz: pair.gz,
                        v_dot_grad: pair.v_dot_grad,
                        visc_speed: pair.cfl_speed(h, eta2),
                    };
                    if S::ON {
                        flux[off + from + t] = solute.flux_factor(&pair);
                    }
                }
            }
        });
    }

    /// Each particle's sums over its row, in row order: the neighbours below i
    /// (their pair at the mirror entry, ∇W negated), then those above (at the
    /// entry itself); then its walls and body terms.
    fn gather<W: WallTerm, S: SoluteGather>(&self, solute: S, walls: &W, buf: &PairBuffer, out: &mut [Rate]) {
        let Self { nl, fields, scheme, core } = *self;
        let (phases, mirrors, shared) = (&scheme.params.phases, nl.mirrors(), &buf.shared[..]);
        let entry = Entry { fields, core, flux: &buf.flux, solute };
        out.par_iter_mut().enumerate().for_each(|(i, rate)| {
            let own = fields.own(i, phases);
            let mut s = Sums::default();
            let (row, from) = (nl.fluid(i), nl.offset(i));
            let mid = row.partition_point(|&j| (j as usize) < i);
            for (&j, &k) in row[..mid].iter().zip(&mirrors[from..from + mid]) {
                let sh = &shared[k as usize];
                entry.add(&own, (j as usize, k as usize), sh, (-sh.gx, -sh.gz), &mut s);
            }
            for (k, (&j, sh)) in row[mid..].iter().zip(&shared[from + mid..from + row.len()]).enumerate() {
                entry.add(&own, (j as usize, from + mid + k), sh, (sh.gx, sh.gz), &mut s);
            }
            walls.add(&own, nl.walls(i), fields, &mut s);
            *rate = finish(scheme, fields, &own, s);
        });
    }
}
