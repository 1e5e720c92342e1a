//! The physical models, one file each, named after the model and citing the
//! equation of Zamanipour, Omidvar & Tayebi (2017) they implement. Pair terms are
//! small inline functions; `crate::rates` fuses them into one gather pass.

pub mod artificial_stress;
pub mod concentration;
pub mod conservative_shepard;
pub mod continuity;
pub mod density_diffusion;
pub mod density_gradient;
pub mod eos;
pub mod generalized_wall;
pub mod interface_pressure;
pub mod momentum;
pub mod pair;
pub mod paper_pair;
pub mod repulsive_wall;
pub mod riemann;
pub mod riemann_wall;
pub mod shepard;
pub mod surface_tension;
pub mod viscosity;
pub mod xsph;
