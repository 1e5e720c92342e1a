//! The fused force pass of `crate::rates` with each fluid pair's symmetric part
//! evaluated once instead of twice: the kernel gradient factor F, ∇_iW_ij,
//! v_ij·∇_iW_ij, the pair core's share ([`SharedCore`]: the bracket B_ij of
//! momentum (6) for the paper's pair, `PaperPair::symmetric_bracket`; both
//! sides' density-rate terms and brackets for the Riemann pair,
//! `RiemannPair::sides`) and the CFL term h|v_ij·r_ij|/(r²+η²) are computed for
//! the entry (i, j) with i < j and read back, ∇W negated, at (j, i). Each is bit
//! for bit what the pair loop computes from j's side (the swap negates r_ij and
//! v_ij exactly and leaves every sum and product unchanged), and each particle
//! then gathers its sums in its neighbour order with the same operations, so the
//! rates are bit-identical to the pair loop's on any thread count. Used for
//! either core with no optional pair term but the solute flux (23), whose
//! F_ij = r_ij·∇_iW_ij/(r²+η²) is shared the same way and its rate formed in the
//! gather (δ-SPH, XSPH and the artificial stress run the pair loop).

use crate::neighbours::{Mirrors, NeighbourList};
use crate::physics::concentration::SoluteFlux;
use crate::physics::pair::{Fields, Own, Pair, Sums, WallTerm};
use crate::physics::paper_pair::PaperPair;
use crate::physics::riemann::{RiemannPair, Sides};
use crate::rates::{finish, Rate, RateSink};
use crate::scheme::Scheme;
use rayon::prelude::*;

/// What one fluid pair (i, j), i < j, shares with (j, i): the core's share `C`
/// and the geometry every core and the solute flux read.
#[derive(Debug, Clone, Copy, Default)]
pub struct SharedPair<C> {
    core: C,
    /// ∇_iW_ij [1/m³] (−∇_jW_ji).
    gx: f64,
    gz: f64,
    /// v_ij·∇_iW_ij [1/(m² s)] (= v_ji·∇_jW_ji).
    v_dot_grad: f64,
    /// h|v_ij·r_ij|/(r²+η²) within the support, 0 outside [m/s].
    visc_speed: f64,
}

/// One core's slots: one per neighbour-list entry.
#[derive(Debug, Clone, Default)]
pub struct Slots<C> {
    shared: Vec<SharedPair<C>>,
    /// The solute flux's F_ij [1/m²] per slot (empty when C is not evolved).
    flux: Vec<f64>,
}

impl<C> Slots<C> {
    fn heap_bytes(&self) -> usize {
        crate::memory::vec_bytes(&self.shared) + crate::memory::vec_bytes(&self.flux)
    }
}

/// The pass's pair buffers (kept between evaluations so that a step does not
/// allocate; only the scheme's core's is filled) and the mirror index of the
/// list it last ran on.
#[derive(Debug, Clone, Default)]
pub struct PairBuffer {
    paper: Slots<f64>,
    riemann: Slots<Sides>,
    mirrors: Mirrors,
}

impl PairBuffer {
    pub fn heap_bytes(&self) -> usize {
        self.paper.heap_bytes() + self.riemann.heap_bytes() + self.mirrors.heap_bytes()
    }

    /// The mirror index the pass last read.
    pub fn mirrors(&self) -> &Mirrors {
        &self.mirrors
    }
}

/// A pair core whose pairs the pass computes once for both sides.
pub trait SharedCore: Sync {
    /// What a pair (i, j), i < j, stores for its two sides.
    type Share: Copy + Default + Send + Sync;
    /// The share of `pair` seen from `own` (its i).
    fn share(&self, own: &Own, pair: &Pair, f: &Fields) -> Self::Share;
    /// The density-rate term [kg/(m³ s)] and the bracket [Pa/(kg/m³)²] of the
    /// entry (`own`, fluid neighbour `j`); `mirror`: `own` is the pair's j.
    fn side(&self, own: &Own, j: usize, share: &Self::Share, v_dot_grad: f64, mirror: bool, f: &Fields) -> (f64, f64);
    /// This core's slots in `buf`, and its mirror index.
    fn parts(buf: &mut PairBuffer) -> (&mut Slots<Self::Share>, &mut Mirrors);
}

/// The paper's pair: the bracket shared, continuity (5) formed per side.
impl SharedCore for PaperPair {
    type Share = f64;
    #[inline(always)]
    fn share(&self, own: &Own, pair: &Pair, f: &Fields) -> f64 {
        self.symmetric_bracket(own, pair, f)
    }
    #[inline(always)]
    fn side(&self, own: &Own, j: usize, bracket: &f64, v_dot_grad: f64, _: bool, f: &Fields) -> (f64, f64) {
        let p = f.p;
        (crate::physics::continuity::continuity_term(self.continuity, p.mass[j], own.rho, p.rho[j], v_dot_grad), *bracket)
    }
    fn parts(buf: &mut PairBuffer) -> (&mut Slots<f64>, &mut Mirrors) {
        (&mut buf.paper, &mut buf.mirrors)
    }
}

/// The Riemann pair: both sides' terms formed at once.
impl SharedCore for RiemannPair {
    type Share = Sides;
    #[inline(always)]
    fn share(&self, own: &Own, pair: &Pair, f: &Fields) -> Sides {
        self.sides(own, pair, f)
    }
    #[inline(always)]
    fn side(&self, _: &Own, _: usize, sides: &Sides, _: f64, mirror: bool, _: &Fields) -> (f64, f64) {
        let k = usize::from(mirror);
        (sides.drho[k], sides.bracket[k])
    }
    fn parts(buf: &mut PairBuffer) -> (&mut Slots<Sides>, &mut Mirrors) {
        (&mut buf.riemann, &mut buf.mirrors)
    }
}

/// Whether `scheme` can run this pass (no optional pair term but the solute flux).
pub fn applies(scheme: &Scheme) -> bool {
    let (delta, _, xsph, stress) = &scheme.terms;
    delta.is_none() && xsph.is_none() && stress.is_none()
}

/// Fluid particles whose pairs one task of the pair pass computes (small enough
/// that a case of a few thousand particles splits into dozens of tasks).
const TASK_ROWS: usize = 64;

/// What both halves of the pass read.
pub(crate) struct Pass<'a, C> {
    pub nl: &'a NeighbourList,
    pub fields: &'a Fields<'a>,
    pub scheme: &'a Scheme,
    pub core: &'a C,
}

impl<C: SharedCore> Pass<'_, C> {
    /// The rates of every fluid particle, as `rates::Pass::run` computes them,
    /// into `out` and on through `sink`.
    pub fn run<W: WallTerm, K: RateSink>(&self, walls: &W, buf: &mut PairBuffer, out: &mut [Rate], sink: K) -> K::Report {
        let (slots, mirrors) = C::parts(buf);
        match self.scheme.terms.1.as_ref() {
            None => self.with_solute(NoSolute, walls, (slots, mirrors), out, sink),
            Some(solute) => self.with_solute(solute, walls, (slots, mirrors), out, sink),
        }
    }
}

/// The solute flux's part of the pass: nothing ([`NoSolute`]) or (23), its
/// F_ij shared per pair and its rate formed in the gather.
trait SoluteGather: Copy + Sync {
    /// Whether there is a flux (a slot of F_ij per entry).
    const ON: bool;
    /// F_ij of the pair (unused when not [`Self::ON`]).
    fn flux_factor(self, pair: &Pair) -> f64;
    /// Add the pair at slot `entry.1` (its v_ij·∇_iW_ij `v_dot_grad`), fluid
    /// neighbour `entry.0`, to dC_i/dt.
    fn add(self, own: &Own, entry: (usize, usize), v_dot_grad: f64, flux: &[f64], f: &Fields, s: &mut Sums);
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
    fn add(self, _: &Own, _: (usize, usize), _: f64, _: &[f64], _: &Fields, _: &mut Sums) {}
}

impl SoluteGather for &SoluteFlux {
    const ON: bool = true;
    #[inline(always)]
    fn flux_factor(self, pair: &Pair) -> f64 {
        SoluteFlux::flux_factor(self, pair)
    }
    #[inline(always)]
    fn add(self, own: &Own, (j, at): (usize, usize), v_dot_grad: f64, flux: &[f64], f: &Fields, s: &mut Sums) {
        s.dconc += self.rate(own, j, flux[at], v_dot_grad, f);
    }
}

/// What the gather adds per entry.
struct Entry<'a, C, S> {
    fields: &'a Fields<'a>,
    core: &'a C,
    flux: &'a [f64],
    solute: S,
}

impl<C: SharedCore, S: SoluteGather> Entry<'_, C, S> {
    /// Fluid neighbour j of `own`, its pair `sh` at slot `slot`; `mirror`: the
    /// pair's j is `own` (∇W negated).
    #[inline(always)]
    fn add(&self, own: &Own, (j, slot): (usize, usize), sh: &SharedPair<C::Share>, mirror: bool, s: &mut Sums) {
        let (gx, gz) = if mirror { (-sh.gx, -sh.gz) } else { (sh.gx, sh.gz) };
        let (drho, bracket) = self.core.side(own, j, &sh.core, sh.v_dot_grad, mirror, self.fields);
        let m = self.fields.p.mass[j];
        s.drho += drho;
        self.solute.add(own, (j, slot), sh.v_dot_grad, self.flux, self.fields, s);
        s.ax -= m * bracket * gx;
        s.az -= m * bracket * gz;
        s.visc_speed = s.visc_speed.max(sh.visc_speed);
    }
}

impl<C: SharedCore> Pass<'_, C> {
    /// The pairs, then the gather. After a list build the mirror index (which
    /// only the gather reads) is made on one thread while the others start on
    /// the pairs.
    fn with_solute<W: WallTerm, S: SoluteGather, K: RateSink>(&self, solute: S, walls: &W, (slots, mirrors): (&mut Slots<C::Share>, &mut Mirrors), out: &mut [Rate], sink: K) -> K::Report {
        let len = self.nl.items().len();
        slots.shared.resize(len, SharedPair::default());
        slots.flux.resize(if S::ON { len } else { 0 }, 0.0);
        if mirrors.is_current(self.nl) {
            self.pairs(solute, slots);
        } else {
            rayon::join(|| mirrors.update(self.nl), || self.pairs(solute, slots));
        }
        self.gather(solute, walls, slots, mirrors.index(), out, sink)
    }

    /// Each pair once, at its entry (i, j) with i < j: the tail of i's fluid row
    /// (ascending); the tasks' rows own disjoint runs of slots.
    fn pairs<S: SoluteGather>(&self, solute: S, buf: &mut Slots<C::Share>) {
        let Self { nl, fields, scheme, core } = *self;
        let (phases, n) = (&scheme.params.phases, fields.p.n_fluid);
        let (h, eta2) = (scheme.params.h, scheme.eta2);
        // the flux's slots are empty unless S::ON (`with_solute`)
        let tasks = nl.row_tasks(TASK_ROWS, &mut buf.shared[..], &mut buf.flux[..]);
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
                        core: core.share(&own, &pair, fields),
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
    fn gather<W: WallTerm, S: SoluteGather, K: RateSink>(&self, solute: S, walls: &W, buf: &Slots<C::Share>, mirrors: &[u32], out: &mut [Rate], sink: K) -> K::Report {
        let Self { nl, fields, scheme, core } = *self;
        let (phases, shared) = (&scheme.params.phases, &buf.shared[..]);
        let entry = Entry { fields, core, flux: &buf.flux, solute };
        sink.drain(out, |i| {
            let own = fields.own(i, phases);
            let mut s = Sums::default();
            let (row, from) = (nl.fluid(i), nl.offset(i));
            let mid = row.partition_point(|&j| (j as usize) < i);
            for (&j, &k) in row[..mid].iter().zip(&mirrors[from..from + mid]) {
                entry.add(&own, (j as usize, k as usize), &shared[k as usize], true, &mut s);
            }
            for (k, (&j, sh)) in row[mid..].iter().zip(&shared[from + mid..from + row.len()]).enumerate() {
                entry.add(&own, (j as usize, from + mid + k), sh, false, &mut s);
            }
            walls.add(&own, nl.walls(i), fields, &mut s);
            finish(scheme, fields, &own, s)
        })
    }
}
