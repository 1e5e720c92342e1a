//! Where a closed tank's phase volumes Σ m/ρ change (issue 2: the still-water air
//! pressure drift). Steps the case as `sph run` does, applying the density filter
//! itself so that its own change is booked apart, and books every other step's
//! per-particle ΔV = Δ(m/ρ) to the particle's region at the step's start: within
//! 2h of the fluid's bounding box (the tank walls), within 2h of the other phase
//! (the interface), both, or interior; the step right after each filtering is
//! booked on its own.
//!
//! cargo run --release --example volume_bookkeeping -- CASE.toml [key=value ...]
//! e.g. verification/cases/still_water.toml numerics.dx=0.05 numerics.wall_model=adami
mod common;

use twophase_sph::integrator::Integrator;
use twophase_sph::particles::{Particles, Phase};
use twophase_sph::physics::shepard::density_filter;

const REGIONS: [&str; 6] = ["interior", "wall", "interface", "wall+interface", "after-filter step", "filter itself"];
/// Booking interval [s].
const REPORT_EVERY: f64 = 0.25;

fn main() {
    let (case, set_up) = common::case_from_args("volume_bookkeeping");
    let (mut p, params) = (set_up.particles, set_up.params);
    let mut stepping = params;
    stepping.shepard_period = 0; // the filter is applied here, at the integrator's cadence
    let mut integ = Integrator::new(&p, &stepping);
    let r = 2.0 * params.h;
    let half = 0.5 * params.dx;
    let n = p.n_fluid;
    let (x_lo, x_hi) = (p.x[..n].iter().cloned().fold(f64::INFINITY, f64::min) - half, p.x[..n].iter().cloned().fold(f64::NEG_INFINITY, f64::max) + half);
    let (z_lo, z_hi) = (p.z[..n].iter().cloned().fold(f64::INFINITY, f64::min) - half, p.z[..n].iter().cloned().fold(f64::NEG_INFINITY, f64::max) + half);
    let total = |p: &Particles, ph: Phase| -> f64 { (0..p.n_fluid).filter(|&i| p.phase[i] == ph).map(|i| p.mass[i] / p.rho[i]).sum() };
    let v0 = [total(&p, Phase::Water), total(&p, Phase::Air)];
    println!("t = 0: V_water = {:.6} m², V_air = {:.6} m²", v0[0], v0[1]);
    let period = params.shepard_period as u64;
    let mut book = [[0.0f64; 6]; 2];
    let (mut v_before, mut region, mut old_of_id) = (vec![0.0; n], vec![0usize; n], vec![0usize; n]);
    let mut scratch = Vec::new();
    let mut after_filter = false;
    let mut next = REPORT_EVERY;
    while integ.t < case.time.end - 1e-12 {
        if period > 0 && integ.step > 0 && integ.step % period == 0 {
            let before = [total(&p, Phase::Water), total(&p, Phase::Air)];
            integ.nl.update(&p);
            density_filter(params.shepard_form, &mut p, &integ.nl, params.h, &mut scratch);
            book[0][5] += total(&p, Phase::Water) - before[0];
            book[1][5] += total(&p, Phase::Air) - before[1];
            after_filter = true;
        }
        integ.nl.update(&p);
        for i in 0..n {
            v_before[i] = p.mass[i] / p.rho[i];
            old_of_id[p.id[i] as usize] = i;
            let near_wall = p.x[i] < x_lo + r || p.x[i] > x_hi - r || p.z[i] < z_lo + r || p.z[i] > z_hi - r;
            let near_interface = integ.nl.fluid(i).iter().any(|&j| p.phase[j as usize] != p.phase[i]);
            region[i] = if after_filter { 4 } else { near_wall as usize + 2 * near_interface as usize };
        }
        after_filter = false;
        integ.advance(&mut p, &stepping, f64::INFINITY);
        for j in 0..n {
            let i = old_of_id[p.id[j] as usize]; // a re-sort may have moved the particle
            let ph = if p.phase[j] == Phase::Water { 0 } else { 1 };
            book[ph][region[i]] += p.mass[j] / p.rho[j] - v_before[i];
        }
        if integ.t >= next - 1e-12 {
            for (k, name) in ["water", "air"].iter().enumerate() {
                let parts: Vec<String> = REGIONS.iter().zip(book[k].iter()).map(|(r, v)| format!("{r} {v:+.2e}")).collect();
                println!("t = {:.2} s {name}: ΔV [m²] {}; total {:+.2e}", integ.t, parts.join(", "), book[k].iter().sum::<f64>());
            }
            next += REPORT_EVERY;
        }
    }
}
