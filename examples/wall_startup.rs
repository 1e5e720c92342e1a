//! The walls' start-up: how hard the walls push a column at rest in its first
//! instants (the walls issue: our repulsive floor pushed 3.8× the column's weight
//! and lifted the water by 3.7Δx). Prints, every `--every` seconds of the run's
//! first `time.end` seconds, the total wall force against the weight (F_z/Mg; the
//! centre of mass accelerates at (F_z/Mg − 1) g), the horizontal wall force against
//! the hydrostatic thrust ½ρ_0gh_0² of the still-water depth h_0, the lowest water
//! particle's height and the mean height of the particles that started in the
//! lowest row, both in Δx above the floor (the lowest wall vertex).
//!
//! cargo run --release --example wall_startup -- CASE.toml [key=value ...]
//! e.g. verification/cases/dam_break_sphysics.toml time.end=0.15
mod common;

use twophase_sph::integrator::Integrator;
use twophase_sph::metrics::wall_load::{lowest_water, wall_force, weight};

/// Print interval [s].
const EVERY: f64 = 0.01;

fn main() {
    let (case, set_up) = common::case_from_args("wall_startup");
    let (mut p, params) = (set_up.particles, set_up.params);
    let floor = case.wall.iter().flat_map(|w| w.points.iter().map(|q| q[1])).fold(f64::INFINITY, f64::min);
    let z_low = (0..p.n_fluid).map(|i| p.z[i]).fold(f64::INFINITY, f64::min);
    let first_row: Vec<u32> = (0..p.n_fluid).filter(|&i| p.z[i] < z_low + 0.25 * params.dx).map(|i| p.id[i]).collect();
    let g = params.gravity;
    let w = weight(&p, g);
    let h0 = params.wall.still_water_depth;
    let thrust = 0.5 * params.phases[0].rho0 * g * h0 * h0;
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    println!("{} ({} fluid particles, Δx = {} m, wall model {:?}); weight {w:.1} N/m, thrust ½ρgh_0² {thrust:.1} N/m", case.case.name, p.n_fluid, params.dx, params.wall_model);
    println!("{:>8} {:>10} {:>10} {:>12} {:>14}", "t [s]", "F_z/Mg", "F_x/thrust", "z_min [Δx]", "row 1 [Δx]");
    let row = |p: &twophase_sph::particles::Particles, integ: &Integrator| {
        let (fx, fz) = wall_force(p, &integ.rates, g);
        let (low, mean) = lowest_water(p, floor, &first_row);
        println!("{:>8.4} {:>10.3} {:>10.3} {:>12.3} {:>14.3}", integ.t, fz / w, fx / thrust, low / params.dx, mean / params.dx);
    };
    row(&p, &integ);
    let mut next = EVERY;
    while integ.t < case.time.end - 1e-12 {
        integ.advance(&mut p, &params, f64::INFINITY);
        if integ.t >= next - 1e-12 {
            row(&p, &integ);
            next += EVERY;
        }
    }
}
