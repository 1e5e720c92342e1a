//! The vertical force balance of the water beside a side wall: whether the columns
//! next to a vertical wall are held up against gravity as the interior is. A
//! repulsive wall pushes along its normal only, so beside a vertical wall nothing
//! but the fluid's own pressure term holds a particle up (`metrics::side_support`).
//! Prints, at t = 0 and every `EVERY` seconds up to `time.end`, for the first
//! `WALL_COLUMNS` columns counted from the left wall and for the column at
//! mid-width, the means over the column's water particles of dv_z/dt and dv_x/dt
//! in g (dv_z/dt = 0: held; −1: free fall; dv_x/dt < 0: towards the left wall) and
//! of v_z [m/s], and at t = 0 the first column's deficit against the mid column
//! beside what the kernel's truncation alone gives on the square lattice
//! (`side_support::lattice_support`). The columns are those of the initial
//! lattice, followed by particle id; only their rows more than `EDGE_ROWS`
//! spacings from the water's bottom and top at t = 0 count.
//!
//! cargo run --release --example side_wall_balance -- CASE.toml [key=value ...]
//! e.g. verification/cases/rising_bubble_tank.toml time.end=0.2
mod common;

use twophase_sph::integrator::Integrator;
use twophase_sph::metrics::side_support::{lattice_support, ColumnMeans, LatticeColumns};
use twophase_sph::particles::Particles;

/// Print interval [s].
const EVERY: f64 = 0.02;
/// Columns beside the wall that are printed.
const WALL_COLUMNS: usize = 4;
/// Rows next to the water's bottom and top left out [Δx] (the floor's and the
/// lid's own forces would swamp a column's mean).
const EDGE_ROWS: f64 = 3.0;

fn main() {
    let (case, set_up) = common::case_from_args("side_wall_balance");
    let (mut p, params) = (set_up.particles, set_up.params);
    let (dx, g) = (params.dx, params.gravity);
    let cols = LatticeColumns::of(&p, dx, EDGE_ROWS);
    let shown: Vec<usize> = (0..WALL_COLUMNS).chain(std::iter::once(cols.mid)).collect();
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    println!("{} ({} fluid particles, Δx = {dx} m, h = {} Δx, wall model {:?}); per column from the left wall, rows {EDGE_ROWS} Δx or more from the water's bottom and top: mean dv_z/dt [g] / mean dv_x/dt [g] / mean v_z [m/s]", case.case.name, p.n_fluid, params.h / dx, params.wall_model);
    let labels: Vec<String> = shown.iter().map(|&c| if c == cols.mid { format!("mid ({})", c + 1) } else { format!("column {}", c + 1) }).collect();
    println!("{:>7} {}", "t [s]", labels.iter().map(|l| format!("{l:>30}")).collect::<String>());
    // prints the shown columns' means and returns them (the mid column last)
    let row = |p: &Particles, integ: &Integrator| -> Vec<Option<ColumnMeans>> {
        let means: Vec<Option<ColumnMeans>> = shown.iter().map(|&c| cols.means(p, &integ.rates, c)).collect();
        let cells: String = means
            .iter()
            .map(|m| match m {
                Some(m) => format!("{:>30}", format!("{:+.3} / {:+.3} / {:+.4}", m.az / g, m.ax / g, m.vz)),
                None => format!("{:>30}", "–"),
            })
            .collect();
        println!("{:>7.3} {cells}", integ.t);
        means
    };
    let means = row(&p, &integ);
    if let (Some(first), Some(mid)) = (means[0], means[WALL_COLUMNS]) {
        let h = params.h / dx;
        println!("first column − mid at t = 0: {:+.3} g; the kernel's truncation on the square lattice: {:+.3} g", (first.az - mid.az) / g, lattice_support(h, Some(0)) - lattice_support(h, None));
    }
    let mut next = EVERY;
    while integ.t < case.time.end - 1e-12 {
        integ.advance(&mut p, &params, f64::INFINITY);
        if integ.t >= next - 1e-12 {
            row(&p, &integ);
            next += EVERY;
        }
    }
}
