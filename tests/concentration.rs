//! The concentration equation (21)–(23) on fixed particles (FORMULATION §4,
//! issue 6): the consistent form recovers D on a lattice, the printed form's
//! effective D is measured, total solute is conserved to round-off across a flat
//! interface at the density ratio 833 with no new extrema, the printed form there
//! diverges, results are bit-identical on 1 and 2 threads, and bad
//! `[concentration]` input is a clear error.

mod common;
use twophase_sph::case::{build, parse_case, Case};
use twophase_sph::integrator::Integrator;
use twophase_sph::particles::Particles;

/// D of the shipped cases [m²/s] and the run length [s].
const D: f64 = 1.0e-3;
const T_END: f64 = 0.5;
/// Coarse spacing of these tests [m] (900 particles).
const DX: &str = "numerics.dx=0.02";

fn case(file: &str, sets: &[&str]) -> Case {
    let path = common::repo_path(&format!("verification/cases/{file}"));
    let text = std::fs::read_to_string(&path).unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_case(&text, file, &sets).unwrap()
}

/// Run to `t_end`, returning the start and end states.
fn run(c: &Case, t_end: f64) -> (Particles, Particles) {
    let s = build(c, "case").unwrap();
    let (mut p, params) = (s.particles, s.params);
    let start = p.clone();
    let mut integ = Integrator::new(&p, &params);
    while integ.t < t_end - 1e-12 {
        integ.advance(&mut p, &params, t_end - integ.t);
    }
    (start, p)
}

/// Second moment Σ C V r² / Σ C V about the origin [m²].
fn second_moment(p: &Particles) -> f64 {
    let (mut s, mut m) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        let cv = p.conc[i] * p.mass[i] / p.rho[i];
        s += cv;
        m += cv * (p.x[i] * p.x[i] + p.z[i] * p.z[i]);
    }
    m / s
}

/// Effective diffusivity (M2(t) − M2(0))/(4t) [m²/s] of a run on the lattice case.
fn effective_d(sets: &[&str]) -> f64 {
    let (a, b) = run(&case("diffusion_lattice.toml", sets), T_END);
    (second_moment(&b) - second_moment(&a)) / (4.0 * T_END)
}

#[test]
fn consistent_form_recovers_d_on_a_lattice() {
    let d = effective_d(&[DX]);
    assert!((d / D - 1.0).abs() < 0.005, "D_eff/D = {}", d / D);
    // without the lattice normalisation Brookshaw's sum falls 3.7 % short at h = 1.3Δx
    let raw = effective_d(&[DX, "concentration.normalise=false"]);
    assert!((raw / D - 0.963).abs() < 0.002, "unnormalised D_eff/D = {}", raw / D);
    // the printed (23) is twice the unnormalised Brookshaw Laplacian in one phase
    let printed = effective_d(&[DX, "concentration.form=printed"]);
    assert!((printed / raw - 2.0).abs() < 0.005, "printed/unnormalised = {}", printed / raw);
    eprintln!("D_eff/D: consistent {:.5}, unnormalised {:.5}, printed {:.5}", d / D, raw / D, printed / D);
}

#[test]
fn perturbed_lattice_stays_close_to_d() {
    let d = effective_d(&[DX, "numerics.lattice_jitter=0.2"]);
    assert!((d / D - 1.0).abs() < 0.03, "D_eff/D = {}", d / D);
}

/// (relative change of Σ C V, new maximum above the initial, new minimum below it).
fn conservation(sets: &[&str]) -> (f64, f64, f64) {
    let (a, b) = run(&case("diffusion_interface.toml", sets), T_END);
    let max = |p: &Particles| p.conc[..p.n_fluid].iter().copied().fold(f64::MIN, f64::max);
    let min = |p: &Particles| p.conc[..p.n_fluid].iter().copied().fold(f64::MAX, f64::min);
    let s0 = a.total_solute();
    ((b.total_solute() - s0) / s0, max(&b) - max(&a), min(&a) - min(&b))
}

#[test]
fn solute_conserved_across_the_interface_without_new_extrema() {
    for sets in [vec![DX], vec![DX, "phases.air.diffusivity=1e-2"], vec![DX, "concentration.normalise=false"]] {
        let (ds, up, down) = conservation(&sets);
        assert!(ds.abs() < 1e-13, "{sets:?}: Σ C V changed by {ds:e}");
        assert!(up <= 0.0 && down <= 0.0, "{sets:?}: new extrema (+{up:e}, −{down:e})");
    }
}

#[test]
fn printed_form_diverges_across_the_interface() {
    // an air particle sees a water neighbour with weight (1 + ρ_w/ρ_a) V_j ≈ 834 V_j
    let (_, up, _) = conservation(&[DX, "concentration.form=printed"]);
    assert!(up > 1.0e3, "printed form's new maximum {up:e}");
}

#[test]
fn concentration_bit_identical_on_one_and_two_threads() {
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| run(&case("diffusion_interface.toml", &[DX, "phases.air.diffusivity=1e-2"]), 0.1).1)
    };
    let bits = |p: &Particles| p.conc.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&go(1)), bits(&go(2)));
}

#[test]
fn bad_concentration_input_names_the_field() {
    let text = std::fs::read_to_string(common::repo_path("verification/cases/diffusion_lattice.toml")).unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["concentration.initial.width=0.1"], "concentration.initial.width"),
        (&["phases.water.diffusivity=-1.0"], "phases.water.diffusivity"),
        (&["phases.water.diffusivity=0.0", "phases.air.diffusivity=0.0"], "concentration.fixed_particles"),
        (&["numerics.lattice_jitter=0.5"], "numerics.lattice_jitter"),
        (&["concentration.initial.t0=-1.0"], "concentration.initial.t0"),
        (&["concentration.form=twice"], "concentration.form"),
    ];
    for (sets, field) in cases {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let e = parse_case(&text, "diffusion_lattice.toml", &sets).expect_err(field);
        let msg = e.to_string();
        assert!(msg.starts_with("diffusion_lattice.toml: ") && msg.contains(field), "{msg}");
        assert_eq!(e.exit_code(), 2);
    }
}
