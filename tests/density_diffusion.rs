//! δ-SPH's consistent form (`numerics.delta_form = "consistent"`, Antuono et al.
//! 2010): on a linear density field it diffuses nothing, at walls and at the
//! interface too, where the hydrostatic form (Fourtakas et al. 2019) diffuses a
//! field that is linear but not hydrostatic.

mod common;

use common::SMALL_TANK_MODERN as TANK;
use twophase_sph::case::{build, parse_case};
use twophase_sph::integrator::Integrator;
use twophase_sph::rates::update_pressure;

/// dρ/dt of every fluid particle with the density set to a linear field within
/// each phase, ρ = ρ_0 (1 + a (x − 0.2) + b z).
fn drho_on_linear_field(sets: &[&str]) -> Vec<f64> {
    let mut all: Vec<String> = vec!["numerics.riemann_diffusion=0".into()];
    all.extend(sets.iter().map(|s| s.to_string()));
    let case = parse_case(TANK, "tank.toml", &all).unwrap();
    let s = build(&case, "tank.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    for i in 0..p.n_fluid {
        let rho0 = params.phases[p.phase[i].fluid_index()].rho0;
        p.rho[i] = rho0 * (1.0 + 0.01 * (p.x[i] - 0.2) + 0.02 * p.z[i]);
    }
    update_pressure(&mut p, &params);
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    integ.rates.iter().map(|r| r.drho).collect()
}

#[test]
fn the_consistent_form_diffuses_no_linear_field_the_hydrostatic_one_does() {
    let none = drho_on_linear_field(&[]);
    let consistent = drho_on_linear_field(&["numerics.delta=0.1", "numerics.delta_form=consistent"]);
    let hydrostatic = drho_on_linear_field(&["numerics.delta=0.1"]);
    let largest = |d: &[f64]| d.iter().zip(&none).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let (c, h) = (largest(&consistent), largest(&hydrostatic));
    eprintln!("largest diffusion dρ/dt on the linear field: consistent {c:.3e}, hydrostatic {h:.3e} kg/(m³ s)");
    assert!(h > 1.0, "{h}");
    assert!(c < 1e-9 * h, "{c} against {h}");
}
