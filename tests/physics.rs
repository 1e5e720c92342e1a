//! Whole-solver properties: Newton's third law, determinism across thread counts,
//! the printed continuity form's blow-up, and a coarse still-water run.

mod common;
use twophase_sph::case::{build, parse_case};
use twophase_sph::integrator::Integrator;
use twophase_sph::particles::{Particles, Phase};
use twophase_sph::run::{run_case, RunOptions};
use twophase_sph::SphError;

/// A free water disc inside an air square, no walls, no gravity.
const BLOB: &str = r#"
[case]
name = "blob"
[domain]
x_min = -1.0
x_max = 2.0
z_min = -1.0
z_max = 2.0
[phases.water]
rho0 = 1000.0
gamma = 7.0
nu = 1e-6
c0 = 20.0
[phases.air]
rho0 = 1.2
gamma = 1.4
nu = 1.5e-5
[[fluid]]
phase = "air"
shape = "rectangle"
x_min = 0.0
x_max = 0.6
z_min = 0.0
z_max = 0.6
[[fluid]]
phase = "water"
shape = "circle"
cx = 0.3
cz = 0.3
r = 0.15
replace = true
[numerics]
dx = 0.02
gravity = 0.0
chi = 0.08
alpha = 0.05
[time]
end = 0.01
output_interval = 0.01
"#;

fn momentum(p: &Particles) -> (f64, f64) {
    let (mut px, mut pz) = (0.0, 0.0);
    for i in 0..p.n_fluid {
        px += p.mass[i] * p.vx[i];
        pz += p.mass[i] * p.vz[i];
    }
    (px, pz)
}

/// Deterministic pseudo-random velocities.
fn stir(p: &mut Particles, amp: f64) {
    let mut s = 12345u64;
    for i in 0..p.n_fluid {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let a = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * amp;
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let b = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * amp;
        p.vx[i] = a;
        p.vz[i] = b;
    }
    // remove the mean so the total starts near zero, then give it a known drift
    let (px, pz) = momentum(p);
    let m: f64 = p.mass[..p.n_fluid].iter().sum();
    for i in 0..p.n_fluid {
        p.vx[i] += 0.01 - px / m;
        p.vz[i] += -0.02 - pz / m;
    }
}

#[test]
fn newtons_third_law_two_phase_blob() {
    let c = parse_case(BLOB, "blob.toml", &[]).unwrap();
    let s = build(&c, "blob.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    assert!(p.count(Phase::Water) > 100 && p.count(Phase::Air) > 100);
    stir(&mut p, 0.2);
    let m: f64 = p.mass[..p.n_fluid].iter().sum();
    let (px0, pz0) = momentum(&p);
    let mut integ = Integrator::new(&p, &params);
    let mut max_force = 0.0f64;
    for _ in 0..200 {
        integ.advance(&mut p, &params, f64::INFINITY);
        for (i, r) in integ.rates.iter().enumerate() {
            max_force = max_force.max(p.mass[i] * r.ax.hypot(r.az));
        }
    }
    let (px, pz) = momentum(&p);
    // round-off scale: steps × largest particle force × Δt, relative to total momentum scale
    let scale = m * 0.02 + max_force * integ.t;
    assert!((px - px0).abs() < 1e-13 * scale, "Δp_x = {} (scale {scale})", px - px0);
    assert!((pz - pz0).abs() < 1e-13 * scale, "Δp_z = {} (scale {scale})", pz - pz0);
    assert!(max_force > 0.0);
    eprintln!("momentum drift ({:e}, {:e}), scale {scale:e}, max force {max_force:e}", px - px0, pz - pz0);
}

fn run_steps(threads: usize, steps: usize) -> Particles {
    run_steps_with(threads, steps, &[])
}

fn run_steps_with(threads: usize, steps: usize, sets: &[&str]) -> Particles {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let c = common::still_water(&[&["numerics.dx=0.05"], sets].concat());
        let s = build(&c, "still_water.toml").unwrap();
        let (mut p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        integ.reorder_builds = 1; // re-sort at every rebuild due at a step's start
        for k in 0..steps {
            if k == steps / 2 {
                integ.sort_by_cell(&mut p); // this coarse tank rebuilds its lists rarely
            }
            integ.advance(&mut p, &params, f64::INFINITY);
        }
        p
    })
}

#[test]
fn bit_identical_on_one_and_two_threads() {
    // 70 steps: crosses two Shepard-filter steps and a cell-order re-sort of the
    // particles with its neighbour-list rebuild.
    let a = run_steps(1, 70);
    let b = run_steps(2, 70);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.x), bits(&b.x));
    assert_eq!(bits(&a.z), bits(&b.z));
    assert_eq!(bits(&a.vx), bits(&b.vx));
    assert_eq!(bits(&a.vz), bits(&b.vz));
    assert_eq!(bits(&a.rho), bits(&b.rho));
    assert_eq!(a.id, b.id);
    assert!(a.max_fluid_speed() > 0.0, "something moved");
    assert!(!a.in_setup_order(), "the particles were re-sorted by cell at least once");
}

#[test]
fn pec_integrator_is_bit_identical_on_one_and_two_threads() {
    // as above, with the rates carried from step to step (and permuted with the
    // particles at the re-sort)
    let a = run_steps_with(1, 70, &["numerics.integrator=\"pec\""]);
    let b = run_steps_with(2, 70, &["numerics.integrator=\"pec\""]);
    let bits = |p: &Particles| [&p.x, &p.z, &p.vx, &p.vz, &p.rho].map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    assert_eq!(bits(&a), bits(&b));
    assert!(!a.in_setup_order(), "the particles were re-sorted by cell at least once");
}

/// A coarse dam break (the PySPH-comparable case at Δx = 0.1 m) stepped `steps`
/// times; `sort_at`: re-sort the particles by cell before that step.
fn dam_break_steps(integrator: &str, steps: usize, sort_at: Option<usize>) -> (Particles, Integrator) {
    let path = common::repo_path("verification/cases/dam_break_pysph.toml");
    let sets = vec!["numerics.dx=0.1".to_string(), format!("numerics.integrator=\"{integrator}\"")];
    let c = parse_case(&std::fs::read_to_string(&path).unwrap(), "dam_break_pysph.toml", &sets).unwrap();
    let s = build(&c, "dam_break_pysph.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    let mut integ = Integrator::new(&p, &params);
    integ.reorder_builds = 0;
    for k in 0..steps {
        if Some(k) == sort_at {
            integ.sort_by_cell(&mut p);
        }
        integ.advance(&mut p, &params, f64::INFINITY);
    }
    (p.to_setup_order(), integ)
}

#[test]
fn pec_integrator_evaluates_once_per_step_and_follows_the_two_evaluation_one() {
    let steps = 400;
    let (epec, e) = dam_break_steps("epec", steps, None);
    let (pec, q) = dam_break_steps("pec", steps, None);
    assert_eq!(e.evaluations, 2 * steps as u64);
    assert_eq!(q.evaluations, steps as u64 + 1, "one evaluation per step, and one to start");
    // both second order in Δt: after 400 steps the particles agree to a small
    // fraction of the largest distance one moved (measured: 9.2e-5 m of 0.50 m)
    let n = epec.n_fluid;
    let (mut worst, mut travel) = (0.0f64, 0.0f64);
    let (start, _) = dam_break_steps("epec", 0, None);
    for i in 0..n {
        worst = worst.max((epec.x[i] - pec.x[i]).hypot(epec.z[i] - pec.z[i]));
        travel = travel.max((epec.x[i] - start.x[i]).hypot(epec.z[i] - start.z[i]));
    }
    assert!(travel > 0.1, "the column collapsed: largest travel {travel} m");
    assert!(worst < 1e-3 * travel, "PEC vs EPEC: {worst:e} m apart, largest travel {travel} m");
    assert!(worst > 0.0, "PEC takes other predictor rates than EPEC");
}

#[test]
fn pec_carried_rates_follow_the_particles_when_they_are_re_sorted() {
    // a re-sort changes only the order of the neighbour sums (round-off), unless
    // the carried rates were left at the old indices
    let (a, _) = dam_break_steps("pec", 200, None);
    let (b, _) = dam_break_steps("pec", 200, Some(100));
    let worst = (0..a.n_fluid).map(|i| (a.x[i] - b.x[i]).hypot(a.z[i] - b.z[i])).fold(0.0, f64::max);
    assert!(worst < 1e-12, "re-sorted run {worst:e} m from the unsorted one");
}

#[test]
fn printed_continuity_blows_up_at_density_ratio_833() {
    // The printed form (5) weights an air particle's density rate by the water
    // neighbour's mass; the run must stop with an error naming step and particle,
    // after writing the last good state and run.json.
    let c = common::still_water(&["numerics.dx=0.05", "numerics.continuity=\"mass\"", "time.end=0.05"]);
    let dir = common::temp_dir("printed_continuity");
    let opts = RunOptions { vtu: false, ..RunOptions::new(dir.clone()) };
    let e = run_case(&c, "still_water.toml", &opts).unwrap_err();
    match &e {
        SphError::Blowup { step, particle, .. } => {
            assert!(*step < 100, "blew up at step {step}");
            assert!(*particle < 1000);
        }
        other => panic!("expected a blow-up, got {other}"),
    }
    assert_eq!(e.exit_code(), 1);
    let summary = twophase_sph::output::RunSummary::read(&dir).unwrap();
    assert!(summary.status.starts_with("run failed at step"), "{}", summary.status);
    let last = dir.join(format!("frames/frame_{:05}.csv", summary.frames - 1));
    let text = std::fs::read_to_string(last).unwrap();
    assert!(!text.contains("NaN"), "the last frame is the last good state");
}

/// The coarse still-water tank (Δx = 0.05 m, 0.5 s, the paper's settings with the
/// repulsive walls): finishes, conserves mass per phase exactly, keeps every fluid
/// particle inside the walls and both phases on their side of the interface band,
/// and its mean hydrostatic error (26) stays at the level measured when this test
/// was written (6.85 % at t = 0.5 s; the paper reaches 1.2–1.6 % at Δx ≤ 0.03 m and
/// t = 2 s, and the verify report compares those). The error bound is a regression
/// guard, not a claim of accuracy.
#[test]
fn coarse_still_water_stays_in_its_tank() {
    use twophase_sph::metrics::hydrostatic::{hydrostatic_errors, HydrostaticColumn};
    let c = common::still_water(&["numerics.dx=0.05", "time.end=0.5", "time.output_interval=0.25"]);
    let dir = common::temp_dir("coarse_still_water");
    let o = run_case(&c, "still_water.toml", &RunOptions::new(dir)).unwrap();
    let s = &o.summary;
    assert_eq!(s.status, "ok");
    assert_eq!(s.frames, 3);
    assert!((s.t_end - 0.5).abs() < 1e-12);
    for ph in ["water", "air"] {
        assert_eq!(s.mass_start[ph], s.mass_end[ph], "mass of {ph}");
    }
    let p = &o.particles;
    let h = s.solver.h;
    for i in 0..p.n_fluid {
        assert!(p.x[i] > 0.0 && p.x[i] < 1.0 && p.z[i] > 0.0 && p.z[i] < 1.0, "particle {i} ({}) crossed a wall at ({}, {})", p.phase[i].name(), p.x[i], p.z[i]);
        match p.phase[i] {
            Phase::Air => assert!(p.z[i] > 0.5 - 2.0 * h, "air particle {i} below the interface band: z = {}", p.z[i]),
            Phase::Water => assert!(p.z[i] < 0.5 + 2.0 * h, "water particle {i} above the interface band: z = {}", p.z[i]),
            Phase::Wall => unreachable!(),
        }
    }
    let col = HydrostaticColumn { level: 0.5, top: 1.0, length: 1.0, rho_water: 1000.0, rho_air: 1.2, g: 9.81 };
    let e = hydrostatic_errors(p, &col);
    assert_eq!(e.n_water, 200);
    assert!(e.mean_error_percent < 8.5, "mean error (26) {}%", e.mean_error_percent);
}

/// A very viscous water square at rest (no gravity, no walls): the viscous limit
/// sets Δt.
const VISCOUS_SQUARE: &str = r#"
[case]
name = "viscous_square"
[domain]
x_min = -1.0
x_max = 1.2
z_min = -1.0
z_max = 1.2
[phases.water]
rho0 = 1000.0
gamma = 7.0
nu = 1.0
c0 = 1.0
[phases.air]
rho0 = 1.2
gamma = 1.4
nu = 1.0
[[fluid]]
phase = "water"
shape = "rectangle"
x_min = 0.0
x_max = 0.2
z_min = 0.0
z_max = 0.2
[numerics]
dx = 0.01
gravity = 0.0
chi = 0.0
shepard_period = 0
[time]
end = 1.0
output_interval = 1.0
"#;

#[test]
fn viscous_time_step_limit_damps_the_odd_even_mode() {
    let c = parse_case(VISCOUS_SQUARE, "viscous_square.toml", &[]).unwrap();
    let s = build(&c, "viscous_square.toml").unwrap();
    let (mut p, params) = (s.particles, s.params);
    // the stiffest mode of the viscous operator: a checkerboard of ±u, 1 mm/s
    let amp = 1e-3;
    for i in 0..p.n_fluid {
        let (ix, iz) = ((p.x[i] / params.dx).floor() as i64, (p.z[i] / params.dx).floor() as i64);
        let sign = if (ix + iz) % 2 == 0 { 1.0 } else { -1.0 };
        p.vx[i] = sign * amp;
    }
    let energy = |p: &Particles| (0..p.n_fluid).map(|i| p.mass[i] * (p.vx[i] * p.vx[i] + p.vz[i] * p.vz[i])).sum::<f64>();
    let e0 = energy(&p);
    let mut integ = Integrator::new(&p, &params);
    let mut viscous_limited = 0;
    for _ in 0..200 {
        let ts = integ.advance(&mut p, &params, f64::INFINITY);
        if ts.dt == ts.dt_visc {
            viscous_limited += 1;
        }
    }
    assert_eq!(viscous_limited, 200, "every step at the viscous limit");
    // explicit viscous diffusion damps every mode when Δt is below 2/|λ_min|; at
    // FORMULATION's 0.125 h²/ν the checkerboard grows ~15 % a step (×1e12 here)
    let e = energy(&p);
    assert!(e < 1e-3 * e0, "kinetic energy {e:e} from {e0:e}: the viscous step is unstable");
}

/// An inviscid case (ν = 0 in both phases: artificial viscosity or none) runs: the
/// Cleary term of a pair with ν_i = ν_j = 0 is zero, not 0/0 (it made every particle
/// NaN at step 1), with either scheme.
#[test]
fn inviscid_phases_run() {
    for scheme in ["paper", "riemann"] {
        let scheme_set = format!("numerics.scheme=\"{scheme}\"");
        let c = common::still_water(&["numerics.dx=0.05", "phases.water.nu=0", "phases.air.nu=0", "numerics.alpha=0.01", "time.end=0.02", &scheme_set]);
        let dir = common::temp_dir(&format!("inviscid_{scheme}"));
        let opts = RunOptions { vtu: false, ..RunOptions::new(dir.clone()) };
        run_case(&c, "still_water.toml", &opts).unwrap_or_else(|e| panic!("{scheme}: {e}"));
        let summary = twophase_sph::output::RunSummary::read(&dir).unwrap();
        assert_eq!(summary.status, "ok", "{scheme}");
        assert!(summary.steps > 10, "{scheme}: {} steps", summary.steps);
    }
}
