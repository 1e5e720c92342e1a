//! A predictor–corrector stage's per-particle work beside φ ← φ^n + s·rate(φ)
//! (FORMULATION §1; `crate::integrator`): the pressures (24), the next
//! evaluation's volumes and sound speeds, the Δt limits, the state check and
//! the skin test, and the final stage fused into the force pass before it
//! ([`FinalStage`], a `rates::RateSink`), which writes into [`NextState`]
//! while the pass still reads the present state.

use crate::case::schema::Domain;
use crate::neighbours::SkinTest;
use crate::params::{PhaseConstants, SolverParams};
use crate::particles::Particles;
use crate::physics::eos::{sound_speed, tait_pressure};
use crate::rates::{Rate, RateSink};
use crate::state_check::state_passes;
use crate::timestep::ParticleLimits;
use rayon::prelude::*;

/// What a stage computes on its way besides φ and the pressures, for what
/// follows it: with `fields` the volumes m_i/ρ_i and, with `sound`, the sound
/// speeds c_i of the next evaluation (`rates::particle_fields`'s values); with
/// `limits` the next step's per-particle Δt limits ("pec": from the rates it
/// stepped with, as `timestep::time_step` computes them); with `domain` the state
/// check of `state_check`. Each saves a pass over the particles, and the wait
/// that ends it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StageOutputs {
    pub(crate) fields: bool,
    pub(crate) sound: bool,
    pub(crate) limits: bool,
    pub(crate) domain: Option<Domain>,
    /// Kernel length h [m] (of the Δt limits).
    pub(crate) h: f64,
}

/// One particle as a stage left it: mass m [kg/m], (x, z, vx, vz, ρ, C), whether
/// it moved beyond half the skin, and the sound speed of the evaluation whose
/// rates moved it (None: that evaluation computed none).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Staged {
    pub(crate) m: f64,
    pub(crate) vals: [f64; 6],
    pub(crate) moved: bool,
    pub(crate) c_eval: Option<f64>,
}

/// φ^n + s·rate for (x, z, vx, vz, ρ, C): `saved` is φ^n, the positions
/// advance with the velocity `v` plus XSPH, and C only with `conc` (else
/// `saved`'s C is kept). The one update both stages make.
#[inline(always)]
pub(crate) fn advance(saved: [f64; 6], v: [f64; 2], r: &Rate, s: f64, conc: bool) -> [f64; 6] {
    let [x, z, vx, vz, rho, c] = saved;
    [x + s * (v[0] + r.xsph_vx), z + s * (v[1] + r.xsph_vz), vx + s * r.ax, vz + s * r.az, rho + s * r.drho, if conc { c + s * r.dconc } else { c }]
}

impl StageOutputs {
    /// One particle's pressure (24) and, as asked, volume and sound speed from
    /// its new density into (p, V, c), and its report: its state check and,
    /// with `limits`, its Δt limits from its rates `r` (the sound speed its
    /// evaluation's, or computed from ρ, as `timestep::time_step` takes it).
    #[inline(always)]
    pub(crate) fn particle(&self, out: (&mut f64, &mut f64, &mut f64), k: &PhaseConstants, st: Staged, r: &Rate) -> StageReport {
        let (p, v, c) = out;
        let Staged { m, vals, moved, c_eval } = st;
        let [x, z, vx, vz, rho, conc] = vals;
        *p = tait_pressure(rho, k);
        if self.fields {
            *v = m / rho;
            if self.sound {
                *c = sound_speed(rho, k);
            }
        }
        let passed = self.domain.as_ref().is_some_and(|d| state_passes([x, z, vx, vz, rho, *p, conc], d));
        let limits = if self.limits { ParticleLimits::of(self.h, c_eval.unwrap_or_else(|| sound_speed(rho, k)), r) } else { ParticleLimits::NONE };
        StageReport { moved, passed, limits }
    }
}

/// What a stage found over all particles (combined exactly: independent of how
/// a parallel reduction groups the particles).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StageReport {
    /// Some particle moved beyond half the skin since the last list build.
    pub(crate) moved: bool,
    /// Every particle passed the state check (false when none was made).
    pub(crate) passed: bool,
    /// The minima of the per-particle Δt limits (when asked).
    pub(crate) limits: ParticleLimits,
}

impl StageReport {
    pub(crate) const EMPTY: Self = Self { moved: false, passed: true, limits: ParticleLimits::NONE };

    pub(crate) fn join(self, o: Self) -> Self {
        Self { moved: self.moved | o.moved, passed: self.passed & o.passed, limits: self.limits.min(o.limits) }
    }
}

/// The state a fused final stage writes while its force pass still reads the
/// present one: x, z, v, ρ, C and p [SI] of every particle (the wall particles'
/// copied in before the swap) and the fluid volumes and sound speeds.
#[derive(Debug, Clone, Default)]
pub(crate) struct NextState {
    pub(crate) x: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) vx: Vec<f64>,
    pub(crate) vz: Vec<f64>,
    pub(crate) rho: Vec<f64>,
    pub(crate) conc: Vec<f64>,
    pub(crate) p: Vec<f64>,
    pub(crate) volume: Vec<f64>,
    pub(crate) sound: Vec<f64>,
}

impl NextState {
    /// Size the buffers for `p` (once: a step does not allocate).
    pub(crate) fn size(&mut self, p: &Particles) {
        let (all, n) = (p.x.len(), p.n_fluid);
        for v in [&mut self.x, &mut self.z, &mut self.vx, &mut self.vz, &mut self.rho, &mut self.conc, &mut self.p] {
            v.resize(all, 0.0);
        }
        self.volume.resize(n, 0.0);
        self.sound.resize(n, 0.0);
    }

    /// Make the written state the particles' (and, as `outs` wrote them, the
    /// volumes and sound speeds the integrator's); the wall particles' values
    /// carry over.
    pub(crate) fn swap_into(&mut self, p: &mut Particles, volume: &mut Vec<f64>, sound: &mut Vec<f64>, outs: &StageOutputs) {
        let n = p.n_fluid;
        let pairs = [(&mut p.x, &mut self.x), (&mut p.z, &mut self.z), (&mut p.vx, &mut self.vx), (&mut p.vz, &mut self.vz), (&mut p.rho, &mut self.rho), (&mut p.conc, &mut self.conc), (&mut p.p, &mut self.p)];
        for (now, next) in pairs {
            next[n..].copy_from_slice(&now[n..]);
            std::mem::swap(now, next);
        }
        if outs.fields {
            std::mem::swap(volume, &mut self.volume);
        }
        if outs.sound {
            std::mem::swap(sound, &mut self.sound);
        } else if outs.fields {
            // the evaluation that follows computes none
            sound.clear();
        }
    }

    pub(crate) fn heap_bytes(&self) -> usize {
        use crate::memory::vec_bytes;
        [&self.x, &self.z, &self.vx, &self.vz, &self.rho, &self.conc, &self.p, &self.volume, &self.sound].iter().map(|v| vec_bytes(v)).sum()
    }
}

/// The final stage as the force pass's sink (`rates::RateSink`): φ ← φ^n +
/// s·rate(φ) for r, v, ρ (the positions with the present velocity plus XSPH)
/// and, with `conc`, C; then the pressures p(ρ) and what `outs` asks — each
/// particle's as soon as its rates are formed, into [`NextState`].
pub(crate) struct FinalStage<'a> {
    /// The state the rates are evaluated at (φ^{n+½}).
    pub(crate) now: &'a Particles,
    /// φ^n: x, z, vx, vz, ρ, C.
    pub(crate) saved: [&'a [f64]; 6],
    pub(crate) next: &'a mut NextState,
    /// Where the sound speeds go when `outs.sound` is off (None: into `next`).
    pub(crate) snd_sink: Option<&'a mut [f64]>,
    /// The evaluation's sound speeds (read for the Δt limits when `outs.sound` is off).
    pub(crate) c_eval: &'a [f64],
    pub(crate) skin: SkinTest<'a>,
    /// The stage's time step [s].
    pub(crate) s: f64,
    pub(crate) conc: bool,
    pub(crate) params: &'a SolverParams,
    pub(crate) outs: StageOutputs,
}

impl RateSink for FinalStage<'_> {
    type Report = StageReport;

    fn drain<F: Fn(usize) -> Rate + Sync + Send>(self, out: &mut [Rate], rate_of: F) -> StageReport {
        let Self { now: p, saved: [x0, z0, vx0, vz0, rho0, conc0], next, snd_sink, c_eval, skin, s, conc, params, outs } = self;
        let n = p.n_fluid;
        let NextState { x, z, vx, vz, rho, conc: c, p: pr, volume, sound } = next;
        let snd = snd_sink.unwrap_or(&mut sound[..n]);
        let state = (&mut x[..n], &mut z[..n], &mut vx[..n], &mut vz[..n], &mut rho[..n]);
        let fields = (&mut c[..n], &mut pr[..n], &mut volume[..n], &mut snd[..n]);
        let report = (out, state, fields).into_par_iter().enumerate().map(|(i, (rate, (x, z, vx, vz, rho), (c, pr, v, snd)))| {
            let r = rate_of(i);
            *rate = r;
            let c_n = if conc { conc0[i] } else { p.conc[i] };
            let vals = advance([x0[i], z0[i], vx0[i], vz0[i], rho0[i], c_n], [p.vx[i], p.vz[i]], &r, s, conc);
            [*x, *z, *vx, *vz, *rho, *c] = vals;
            let k = &params.phases[p.phase[i].fluid_index()];
            let st = Staged { m: p.mass[i], vals, moved: skin.moved(i, vals[0], vals[1]), c_eval: c_eval.get(i).copied() };
            outs.particle((pr, v, snd), k, st, &r)
        });
        report.reduce(|| StageReport::EMPTY, StageReport::join)
    }
}
