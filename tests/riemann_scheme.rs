//! The Riemann scheme (`numerics.scheme = "riemann"`, the schemes issue) on a small
//! two-phase tank at rest: the side walls hold the hydrostatic column without a
//! sideways push at t = 0 (the mirrored wall state continues the particle's
//! hydrostatic pressure both ways; with the one-sided increment max(0, z_i − z_k)
//! the deep water is pushed off the walls at 10 % of g, measured),
//! the run keeps every particle in the tank and each phase's mass, and the paper's
//! χ term (8), when set, acts between phases only.

mod common;

use common::SMALL_TANK_MODERN as TANK;
use twophase_sph::case::{build, parse_case};
use twophase_sph::integrator::Integrator;
use twophase_sph::particles::Phase;


#[test]
fn side_walls_hold_the_resting_column_without_a_sideways_push() {
    let case = parse_case(TANK, "tank.toml", &[]).unwrap();
    let s = build(&case, "tank.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    let g = params.gravity;
    // water more than 2h below the interface (z = 0.2 m), where the kernel sees no air
    let deep: Vec<usize> = (0..p.n_fluid).filter(|&i| p.phase[i] == Phase::Water && p.z[i] < 0.2 - 2.0 * params.h).collect();
    assert!(deep.len() > 50, "{}", deep.len());
    let ax_max = deep.iter().map(|&i| integ.rates[i].ax.abs()).fold(0.0, f64::max);
    eprintln!("largest |a_x| of the deep water at t = 0: {ax_max:.4} m/s² ({:.3} % of g)", 100.0 * ax_max / g);
    // measured 0.0073 m/s² (0.07 % of g); the one-sided increment gives 1.02 m/s²
    assert!(ax_max < 0.005 * g, "{ax_max}");
}

#[test]
fn the_tank_keeps_its_particles_and_each_phase_its_mass() {
    let case = parse_case(TANK, "tank.toml", &[]).unwrap();
    let s = build(&case, "tank.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    let mass = [p.total_mass(Phase::Water), p.total_mass(Phase::Air)];
    let mut integ = Integrator::new(&p, &params);
    while integ.t < case.time.end {
        integ.advance(&mut p, &params, case.time.end - integ.t);
    }
    assert_eq!([p.total_mass(Phase::Water), p.total_mass(Phase::Air)], mass);
    for i in 0..p.n_fluid {
        assert!(p.x[i] > 0.0 && p.x[i] < 0.4 && p.z[i] > 0.0 && p.z[i] < 0.4, "particle {i} at ({}, {})", p.x[i], p.z[i]);
        assert!(p.rho[i].is_finite() && p.vx[i].is_finite() && p.vz[i].is_finite());
    }
    let v = p.max_fluid_speed();
    eprintln!("largest speed at t = {} s: {v:.4} m/s", integ.t);
    // a tank at rest stays well below the free-fall speed of its depth, √(g·0.2 m) = 1.4 m/s
    assert!(v < 0.1, "{v}");
}

#[test]
fn the_chi_term_acts_between_phases_only() {
    // χ > 0 adds the paper's interface term (8) on the Riemann pressure part
    // between phases: particles whose kernel sees no other phase keep their rates
    // bit for bit, those at the interface change.
    let rates = |set: &[String]| {
        let case = parse_case(TANK, "tank.toml", set).unwrap();
        let s = build(&case, "tank.toml").unwrap();
        let (mut p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        integ.eval(&mut p, &params);
        (p, params, integ.rates)
    };
    let (p, params, off) = rates(&[]);
    let (_, _, on) = rates(&["numerics.chi=0.08".into()]);
    let r_max = params.h * 2.0;
    let (mut changed, mut far) = (0, 0);
    for i in 0..p.n_fluid {
        let sees_other = (0..p.n_fluid).any(|j| {
            p.phase[j] != p.phase[i] && ((p.x[i] - p.x[j]).powi(2) + (p.z[i] - p.z[j]).powi(2)).sqrt() < r_max
        });
        if sees_other {
            changed += usize::from(on[i].ax != off[i].ax || on[i].az != off[i].az);
        } else {
            far += 1;
            assert_eq!((on[i].ax, on[i].az, on[i].drho), (off[i].ax, off[i].az, off[i].drho), "particle {i}");
        }
    }
    assert!(far > 100 && changed > 20, "far {far}, changed {changed}");
}
