//! A scheme: the options of a case resolved once into the terms of one rate
//! evaluation's fused pair loop (`crate::rates`) and their coefficients, in the
//! manner of PySPH's `WCSPHScheme.get_equations`. A scheme is
//!
//! - a pair core ([`Core`]): the density rate and momentum bracket of each fluid
//!   pair — the paper's continuity (5) and momentum (6)–(8)
//!   (`physics::paper_pair`), or the two-phase Riemann pair (`physics::riemann`);
//! - its optional pair terms ([`PairTerms`]): δ-SPH, the solute flux (23), XSPH,
//!   Monaghan's artificial stress;
//! - a wall model ([`Walls`]): repulsive, Adami dummy layers, or their mirrored
//!   Riemann form (the wall term wraps the fluid's pair function);
//! - body terms: the CSF force (20), the solute's compression term, gravity.
//!
//! A new pair term is one file implementing `physics::pair::PairTerm` and one
//! entry in [`PairTerms`] and [`Scheme::resolve`].

use crate::kernel::{GradFactor, SUPPORT};
use crate::params::{SchemeKind, SolverParams, WallModel};
use crate::physics::artificial_stress::ArtificialStress;
use crate::physics::concentration::{compression, SoluteFlux};
use crate::physics::density_diffusion::DeltaSph;
use crate::physics::generalized_wall::AdamiWalls;
use crate::physics::paper_pair::PaperPair;
use crate::physics::pair::{PairCore, PairTerm};
use crate::physics::repulsive_wall::RepulsiveWalls;
use crate::physics::riemann::RiemannPair;
use crate::physics::riemann_wall::MirrorWalls;
use crate::physics::surface_tension::Csf;
use crate::physics::xsph::Xsph;

/// The pair core of a scheme.
#[derive(Debug, Clone, Copy)]
pub enum Core {
    Paper(PaperPair),
    Riemann(RiemannPair),
}

/// The optional pair terms, in the order the pass adds them (each `None` when off).
pub type PairTerms = (Option<DeltaSph>, Option<SoluteFlux>, Option<Xsph>, Option<ArtificialStress>);

/// The wall model of a scheme (the Adami forms take this evaluation's dummy
/// states and the solver parameters when the pass runs).
#[derive(Debug, Clone, Copy)]
pub enum Walls {
    Repulsive(RepulsiveWalls),
    /// Adami dummy particles with extrapolated states, through the paper's bracket.
    Adami,
    /// Adami dummy particles seen as the fluid particle's mirror image, through the
    /// Riemann problem.
    Mirror,
}

/// The resolved terms of one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Scheme {
    pub core: Core,
    pub terms: PairTerms,
    pub walls: Walls,
    /// The CSF force (20), None when σ = 0.
    pub csf: Option<Csf>,
    /// η² [m²] of the CFL viscous-speed term.
    pub eta2: f64,
    /// The kernel gradient factor F and the support radius² (2h)² [m²].
    pub grad: GradFactor,
    pub r_max2: f64,
    /// The parameters resolved (the Adami wall forms read them; so do g, XSPH's
    /// ε and the CFL term's h).
    pub params: SolverParams,
}

impl Scheme {
    /// The scheme of `params`.
    pub fn resolve(params: &SolverParams) -> Self {
        let core = match params.scheme {
            SchemeKind::Paper => Core::Paper(PaperPair::new(params)),
            SchemeKind::Riemann => Core::Riemann(RiemannPair::new(params)),
        };
        let walls = match (params.wall_model, params.scheme) {
            (WallModel::Repulsive, _) => Walls::Repulsive(RepulsiveWalls::new(params)),
            (WallModel::Adami, SchemeKind::Paper) => Walls::Adami,
            (WallModel::Adami, SchemeKind::Riemann) => Walls::Mirror,
        };
        Self {
            core,
            terms: (DeltaSph::from_params(params), SoluteFlux::from_params(params), Xsph::from_params(params), ArtificialStress::from_params(params)),
            walls,
            csf: Csf::from_params(params),
            eta2: params.eta2(),
            grad: GradFactor::new(params.h),
            r_max2: (SUPPORT * params.h) * (SUPPORT * params.h),
            params: *params,
        }
    }

    /// The solute's compression term −C_i∇·v_i [kg/(m³ s)] of a particle (None
    /// when C is not evolved, as the solute flux of `terms`).
    #[inline(always)]
    pub fn solute_compression(&self, c_i: f64, rho_i: f64, drho_i: f64) -> Option<f64> {
        self.terms.1.map(|flux| compression(flux.form, c_i, rho_i, drho_i))
    }

    /// The pass list, one line per term with its equation and coefficients.
    pub fn describe(&self) -> Vec<String> {
        let mut out = vec![match &self.core {
            Core::Paper(c) => c.describe(),
            Core::Riemann(c) => c.describe(),
        }];
        self.terms.describe(&mut out);
        out.push(match &self.walls {
            Walls::Repulsive(w) => w.describe(),
            Walls::Adami => AdamiWalls::describe(&self.params),
            Walls::Mirror => MirrorWalls::describe(self.params.riemann_wall_jump),
        });
        if let Some(c) = &self.csf {
            out.push(c.describe());
        }
        out.push(format!("gravity g = {} m/s²", self.params.gravity));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::generalized_wall::tests::params;

    #[test]
    fn options_resolve_into_the_pass_list() {
        let mut p = params();
        let paper = Scheme::resolve(&p);
        assert!(matches!(paper.core, Core::Paper(_)) && matches!(paper.walls, Walls::Adami));
        assert!(paper.terms.0.is_none() && paper.terms.1.is_none() && paper.terms.2.is_none() && paper.terms.3.is_none() && paper.csf.is_none());
        assert_eq!(paper.describe().len(), 3, "{:?}", paper.describe());
        p.delta = 0.1;
        p.xsph = 0.5;
        p.scheme = SchemeKind::Riemann;
        let modern = Scheme::resolve(&p);
        assert!(matches!(modern.core, Core::Riemann(_)) && matches!(modern.walls, Walls::Mirror));
        let d = modern.describe();
        assert_eq!(d.len(), 5, "{d:?}");
        assert!(d[1].contains("δ = 0.1") && d[2].contains("ε = 0.5"), "{d:?}");
        p.wall_model = WallModel::Repulsive;
        assert!(matches!(Scheme::resolve(&p).walls, Walls::Repulsive(_)));
    }
}
