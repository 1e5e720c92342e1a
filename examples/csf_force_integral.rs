//! The CSF force on the upper half of the Laplace drop at t = 0, over its
//! continuum value −2σ (`physics::surface_tension::half_plane_force`): the
//! surface-tension discretisation error apart from the pressure's response.
//! Lattice drop of `verification/cases/laplace_drop.toml` (at density ratio 1:
//! the colour does not depend on the densities), R = 0.05 and 0.1 m, Δx = 0.01,
//! 0.005, 0.0025 m, h/Δx fixed at 1.3 or growing as 1.3·(0.01/Δx)^½, with and
//! without Morris's curvature correction.
//!
//! `cargo run --release --example csf_force_integral` (a few seconds); CSV on stdout.
use twophase_sph::case::{build, load_case};
use twophase_sph::neighbours::NeighbourList;
use twophase_sph::physics::surface_tension::{half_plane_force, InterfaceFields, InterfaceOptions};

const CASE: &str = "verification/cases/laplace_drop.toml";
const SIGMA: f64 = 1.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("R [m],dx [m],h/dx [-],path,curvature_correction,n_water,F_z/(-2 sigma) [-],error [%]");
    for r in [0.05, 0.1] {
        for dx in [0.01, 0.005, 0.0025] {
            let growing = 1.3 * (0.01f64 / dx).sqrt();
            // the two paths start together at Δx = 0.01 m
            let paths = if dx == 0.01 { vec![("both", 1.3)] } else { vec![("fixed", 1.3), ("growing", growing)] };
            for (path, k) in paths {
                let sets: Vec<String> = vec![
                    format!("fluid.1.r={r}"),
                    format!("numerics.dx={dx}"),
                    format!("numerics.h_factor={k}"),
                    format!("numerics.sigma={SIGMA}"),
                ];
                let case = load_case(std::path::Path::new(CASE), &sets)?;
                let setup = build(&case, CASE)?;
                let p = setup.particles;
                let h = setup.params.h;
                let mut nl = NeighbourList::new(2.0 * h, 0.0);
                nl.build(&p);
                let n_water = (0..p.n_fluid).filter(|&i| p.phase[i] == twophase_sph::particles::Phase::Water).count();
                for corr in [false, true] {
                    let mut f = InterfaceFields::default();
                    f.compute(&p, &nl, h, InterfaceOptions { curvature_correction: corr, ..Default::default() });
                    let (_, fz) = half_plane_force(&p, &f, SIGMA, 0.0);
                    let ratio = fz / (-2.0 * SIGMA);
                    println!("{r},{dx},{k:.4},{path},{corr},{n_water},{ratio:.5},{:.3}", 100.0 * (ratio - 1.0));
                }
            }
        }
    }
    Ok(())
}
