//! Criterion benchmarks of one predictor–corrector step of the standard
//! benchmark case (`bench_bubble.toml`: still water with an air bubble, all
//! physics on) at ~10k and ~40k fluid particles, and of the neighbour search
//! (cell list and Verlet lists) at ~40k, and of the concentration's lattice
//! normalisation N_i on the paper's bubble (d/Δx = 20, 14 400 fluid particles),
//! a pass before each of its force passes. Throughput is reported in
//! particle-steps per second (criterion "elements"); `sph bench` gives the full table.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use twophase_sph::case::{build, load_case};
use twophase_sph::integrator::{Integrator, SKIN_FRACTION};
use twophase_sph::physics::surface_tension::Pairs;
use twophase_sph::rates::concentration_norms as concentration_norms_pass;

/// The standard benchmark case, relative to the crate root.
const CASE: &str = "verification/cases/bench_bubble.toml";

fn step(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE);
    let mut group = c.benchmark_group("bench_bubble_step");
    for (label, dx) in [("10k", 0.01), ("40k", 0.005)] {
        let case = load_case(&path, &[format!("numerics.dx={dx}")]).expect("case");
        let s = build(&case, CASE).expect("setup");
        let (mut p, params) = (s.particles, s.params);
        let mut integ = Integrator::new(&p, &params);
        group.throughput(Throughput::Elements(p.n_fluid as u64));
        group.bench_function(label, |b| b.iter(|| integ.advance(&mut p, &params, f64::INFINITY)));
    }
    group.finish();
}

fn neighbours(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(CASE);
    let case = load_case(&path, &["numerics.dx=0.005".to_string()]).expect("case");
    let s = build(&case, CASE).expect("setup");
    let mut nl = twophase_sph::neighbours::NeighbourList::new(2.0 * s.params.h, SKIN_FRACTION * s.params.h);
    let mut group = c.benchmark_group("neighbour_search");
    group.throughput(Throughput::Elements(s.particles.n_fluid as u64));
    group.bench_function("cell_list_40k", |b| b.iter(|| nl.build(&s.particles)));
    group.finish();
}

/// The paper's bubble (`rising_bubble.toml`, r = 0.2 m at Δx = 0.02 m).
const BUBBLE: &str = "verification/cases/rising_bubble.toml";

fn concentration_norms(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(BUBBLE);
    let sets = ["fluid.1.r=0.2", "numerics.dx=0.02"].map(String::from);
    let case = load_case(&path, &sets).expect("case");
    let s = build(&case, BUBBLE).expect("setup");
    let (p, params) = (s.particles, s.params);
    let integ = Integrator::new(&p, &params);
    let volume: Vec<f64> = (0..p.n_fluid).map(|i| p.mass[i] / p.rho[i]).collect();
    let pairs = Pairs { p: &p, nl: &integ.nl, kernel: &integ.kernel, volume: &volume };
    let mut out = Vec::new();
    let mut group = c.benchmark_group("concentration_norms");
    group.throughput(Throughput::Elements(p.n_fluid as u64));
    group.bench_function("bubble_14k", |b| b.iter(|| concentration_norms_pass(&pairs, &params, &mut out)));
    group.finish();
}

criterion_group!(benches, step, neighbours, concentration_norms);
criterion_main!(benches);
