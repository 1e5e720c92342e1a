//! The repulsive walls' start-up (the walls issue): a single-phase water column at
//! rest in a closed box with a repulsive floor and side walls, hydrostatic start.
//! The total wall force F_z = Σ m_i(a_i + g) (`metrics::wall_load`) against the
//! column's weight at t = 0 and over the first 0.1 s, and the rise of the particles
//! that started in the lowest row, for the balanced strength (default) and
//! SPHysics2D's calibration; and the vertical support of the column beside the
//! left wall at t = 0 (`metrics::side_support`), repulsive and Adami walls; and
//! SPHysics2D's own box at rest against its run of it (`reference_data/`): the
//! first column's slide down the side walls, column by column.

mod common;

use twophase_sph::case::{build, parse_case, Case, Setup};
use twophase_sph::integrator::Integrator;
use twophase_sph::metrics::side_support::{lattice_support, LatticeColumns};
use twophase_sph::metrics::wall_load::{lowest_water, wall_force, weight};
use twophase_sph::verify::reference::read_table;

/// A 0.3 m × 0.6 m water column filling a box, Δx = 0.02 m (h = 1.3Δx), no air.
const COLUMN: &str = r#"
[case]
name = "column_at_rest"
[domain]
x_min = -0.1
x_max = 0.4
z_min = -0.1
z_max = 0.8
[phases.water]
rho0 = 1000.0
gamma = 7.0
nu = 1e-6
[phases.air]
rho0 = 1.2
gamma = 1.4
nu = 1.5e-5
[[fluid]]
phase = "water"
shape = "rectangle"
x_min = 0.0
x_max = 0.3
z_min = 0.0
z_max = 0.6
[[wall]]
points = [[0.0, 0.7], [0.0, 0.0], [0.3, 0.0], [0.3, 0.7]]
[numerics]
dx = 0.02
chi = 0.0
[time]
end = 0.1
output_interval = 0.1
"#;

/// What the start-up does: (F_z/Mg at t = 0, its least and largest value over the
/// run, the lowest row's largest mean rise [Δx]).
struct StartUp {
    load_t0: f64,
    load_min: f64,
    load_max: f64,
    rise_max: f64,
}

/// The case `text` (named `name` in errors) with `sets` (`section.key=value`), and
/// its set-up.
fn case_with(text: &str, name: &str, sets: &[&str]) -> (Case, Setup) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = parse_case(text, name, &sets).unwrap();
    let set_up = build(&case, name).unwrap();
    (case, set_up)
}

/// The column with `sets`, and its set-up.
fn column(sets: &[&str]) -> (Case, Setup) {
    case_with(COLUMN, "column.toml", sets)
}

/// SPHysics2D's box at rest (`verification/cases/sphysics_box.toml`: first row
/// 1.0 Δx above the floor) with `sets`, and its set-up.
fn sphysics_box(sets: &[&str]) -> (Case, Setup) {
    let file = common::repo_path("verification/cases/sphysics_box.toml");
    case_with(&std::fs::read_to_string(&file).unwrap(), &file.display().to_string(), sets)
}

fn start_up(sets: &[&str]) -> StartUp {
    start_up_of(column(sets))
}

fn start_up_of((case, s): (Case, Setup)) -> StartUp {
    let (mut p, params) = (s.particles, s.params);
    let g = params.gravity;
    let w = weight(&p, g);
    let z_low = (0..p.n_fluid).map(|i| p.z[i]).fold(f64::INFINITY, f64::min);
    let row: Vec<u32> = (0..p.n_fluid).filter(|&i| p.z[i] < z_low + 0.25 * params.dx).map(|i| p.id[i]).collect();
    let start = lowest_water(&p, 0.0, &row).1;
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    let load_t0 = wall_force(&p, &integ.rates, g).1 / w;
    let (mut load_min, mut load_max, mut rise_max) = (load_t0, load_t0, 0.0f64);
    while integ.t < case.time.end {
        integ.advance(&mut p, &params, f64::INFINITY);
        let load = wall_force(&p, &integ.rates, g).1 / w;
        load_min = load_min.min(load);
        load_max = load_max.max(load);
        rise_max = rise_max.max((lowest_water(&p, 0.0, &row).1 - start) / params.dx);
    }
    StartUp { load_t0, load_min, load_max, rise_max }
}

#[test]
fn balanced_repulsive_floor_carries_the_weight_at_the_start() {
    let bal = start_up(&[]);
    let sph = start_up(&["numerics.wall_strength=sphysics"]);
    eprintln!(
        "balanced: F_z/Mg {:.3} at t = 0, {:.3}..{:.3} over 0.1 s, row 1 rise {:.3} Δx; sphysics: {:.3}, {:.3}..{:.3}, {:.3} Δx",
        bal.load_t0, bal.load_min, bal.load_max, bal.rise_max, sph.load_t0, sph.load_min, sph.load_max, sph.rise_max
    );
    // at t = 0 the balanced floor carries the weight within 10 % (the issue's bound);
    // SPHysics2D's calibration pushes with 1.9× it on this square lattice
    assert!((bal.load_t0 - 1.0).abs() < 0.10, "balanced F_z/Mg at t = 0: {}", bal.load_t0);
    assert!(sph.load_t0 > 1.8, "sphysics F_z/Mg at t = 0: {}", sph.load_t0);
    // the issue's bounds over the first 0.1 s: the floor's load within 10 % of the
    // weight, the lowest row's height changed by less than 0.1 Δx
    assert!(bal.load_min > 0.90 && bal.load_max < 1.10, "balanced F_z/Mg over 0.1 s: {}..{}", bal.load_min, bal.load_max);
    assert!(bal.rise_max < 0.1, "balanced row 1 rise: {} Δx", bal.rise_max);
    // SPHysics2D's calibration lifts the row by 0.3 Δx
    assert!(sph.rise_max > 0.2, "sphysics row 1 rise: {} Δx", sph.rise_max);
}

#[test]
fn the_balanced_floor_carries_the_weight_with_the_first_row_a_whole_spacing_up() {
    // SPHysics2D's generator puts the first row 1.0 Δx above the floor, not Δx/2:
    // the balanced strength is calibrated for the row as placed (`case::floor_gap`)
    let raised = start_up_of(sphysics_box(&["numerics.wall_strength=balanced", "time.end=0.1"]));
    eprintln!("first row 1.0 Δx up, balanced: F_z/Mg {:.3} at t = 0, {:.3}..{:.3} over 0.1 s, row 1 rise {:.3} Δx", raised.load_t0, raised.load_min, raised.load_max, raised.rise_max);
    // the same bounds as for the column whose first row is Δx/2 up
    assert!((raised.load_t0 - 1.0).abs() < 0.10, "F_z/Mg at t = 0: {}", raised.load_t0);
    assert!(raised.load_min > 0.90 && raised.load_max < 1.10, "F_z/Mg over 0.1 s: {}..{}", raised.load_min, raised.load_max);
    assert!(raised.rise_max < 0.1, "row 1 rise: {} Δx", raised.rise_max);
}

/// The first column's mean dv_z/dt minus the mid column's at t = 0 [g] (rows 3 Δx
/// or more from the bottom and the surface), and that difference as the kernel's
/// truncation alone gives it on the square lattice.
fn side_support_deficit(sets: &[&str]) -> (f64, f64) {
    let (mut p, params) = {
        let s = column(sets).1;
        (s.particles, s.params)
    };
    let cols = LatticeColumns::of(&p, params.dx, 3.0);
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    let az = |c| cols.means(&p, &integ.rates, c).expect("the column has interior rows").az;
    let h = params.h / params.dx;
    ((az(0) - az(cols.mid)) / params.gravity, lattice_support(h, Some(0)) - lattice_support(h, None))
}

#[test]
fn a_repulsive_side_wall_holds_the_first_column_up_by_less_than_the_interior_and_an_adami_wall_does_not() {
    let (repulsive, truncation) = side_support_deficit(&[]);
    let (adami, _) = side_support_deficit(&["numerics.wall_model=adami"]);
    eprintln!("first column − mid, dv_z/dt at t = 0: repulsive {repulsive:+.4} g, Adami {adami:+.4} g; kernel truncation {truncation:+.4} g");
    // a repulsive wall pushes along its normal only: beside a vertical one the
    // first column lacks the support the columns behind the wall would give, a
    // fifth of g at h = 1.3 Δx, which is what the run measures
    assert!(truncation < -0.2, "{truncation}");
    assert!((repulsive - truncation).abs() < 0.01, "repulsive {repulsive} against the truncation's {truncation}");
    // Adami's dummy particles carry the extrapolated pressure behind the wall
    assert!(adami.abs() < 0.01, "Adami {adami}");
}

/// SPHysics2D's run of its box at rest: per-column mean v_z [m/s] at its frame times.
const SPHYSICS_COLUMNS: &str = "reference_data/sphysics2d_v2.2_box_repulsive_columns.csv";
/// The columns compared: (ours, by index from the left wall; SPHysics2D's header).
const COMPARED: [(usize, &str); 4] = [(0, "vz_col1 [m/s]"), (1, "vz_col2 [m/s]"), (2, "vz_col3 [m/s]"), (25, "vz_mid_col26 [m/s]")];
/// Rows left out next to the water's bottom and top [Δx], as in the reference file
/// (strictly more than 3 rows from the bottom and top rows).
const BOX_EDGE_ROWS: f64 = 3.5;

#[test]
fn the_first_column_slides_down_the_side_walls_as_in_sphysics2d() {
    let s = sphysics_box(&[]).1;
    let (mut p, params) = (s.particles, s.params);
    let cols = LatticeColumns::of(&p, params.dx, BOX_EDGE_ROWS);
    assert_eq!(cols.mid, 25);
    let refs = read_table(&common::repo_path(SPHYSICS_COLUMNS)).unwrap();
    let column = |h: &str| refs.column(h).unwrap_or_else(|| panic!("{SPHYSICS_COLUMNS}: no column {h}"));
    let times = column("t [s]");
    let theirs: Vec<Vec<f64>> = COMPARED.iter().map(|(_, h)| column(h)).collect();
    let mut integ = Integrator::new(&p, &params);
    integ.eval(&mut p, &params);
    let w = weight(&p, params.gravity);
    let load_t0 = wall_force(&p, &integ.rates, params.gravity).1 / w;
    // largest |ours − theirs| per compared column, and the first column's fastest descent
    let mut diff = [0.0f64; COMPARED.len()];
    let (mut ours_fastest, mut theirs_fastest) = (0.0f64, 0.0f64);
    for (k, &t) in times.iter().enumerate().skip(1) {
        while integ.t < t - 1e-12 {
            integ.advance(&mut p, &params, t - integ.t);
        }
        for (c, &(col, _)) in COMPARED.iter().enumerate() {
            let vz = cols.means(&p, &integ.rates, col).expect("the column has interior rows").vz;
            diff[c] = diff[c].max((vz - theirs[c][k]).abs());
            if c == 0 {
                ours_fastest = ours_fastest.min(vz);
                theirs_fastest = theirs_fastest.min(theirs[c][k]);
            }
        }
    }
    eprintln!("F_z/Mg at t = 0: {load_t0:.3}; first column's fastest descent: ours {ours_fastest:+.4}, SPHysics2D {theirs_fastest:+.4} m/s; largest |ours − SPHysics2D| of mean v_z to t = {:.2} s, columns 1 / 2 / 3 / mid: {diff:.4?} m/s", times[times.len() - 1]);
    // SPHysics2D's own first column slides: a third of a metre per second at t ≈ 0.16 s
    assert!(theirs_fastest < -0.3, "SPHysics2D's first column: {theirs_fastest}");
    // ours follows it column by column, within 2 % of the slide's speed
    let bound = 0.02 * theirs_fastest.abs();
    assert!(diff.iter().all(|&d| d < bound), "{diff:?} against {bound}");
    assert!((ours_fastest / theirs_fastest - 1.0).abs() < 0.02, "ours {ours_fastest}, SPHysics2D {theirs_fastest}");
}
