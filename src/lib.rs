//! twophase-sph: a two-phase (air–water) weakly-compressible SPH testbed that
//! reproduces and verifies H. Zamanipour, P. Omidvar, A. Tayebi (2017),
//! *Investigation of convection-diffusion process in a two-phase air-water flow
//! using Smoothed Particle Hydrodynamics*, Modares Mech. Eng. 17(2):115–125.
//!
//! Layout (PySPH / salva style): `kernel` (Wendland C2, eq. 25), `physics` (one
//! file per model: EOS (24), continuity (5), momentum (6), viscosity (7), interface
//! term (8), repulsive walls, Shepard filter), `rates` (the fused pair pass),
//! `integrator` (predictor–corrector) and `timestep`, separate from `case`
//! (files, overrides, set-up), `output` (frames, run.json) and `metrics`.
//!
//! ```
//! use twophase_sph::kernel::Wendland;
//! let h = 0.013;
//! assert!(Wendland::w(2.0 * h, h) == 0.0 && Wendland::w(0.0, h) > 0.0);
//! ```

pub mod bench;
pub mod case;
pub mod cpu_time;
pub mod error;
pub mod integrator;
pub mod kernel;
pub mod memory;
pub mod metrics;
pub mod neighbours;
pub mod output;
pub mod params;
pub mod particles;
pub mod physics;
pub mod rates;
pub mod relax;
pub mod report;
pub mod resume;
pub mod run;
pub mod scheme;
pub mod stability;
pub mod stage;
pub mod symmetric_pass;
pub mod state_check;
pub mod timestep;
pub mod verify;

pub use error::{Result, SphError};
