//! Every bad input gets an error naming the file, the field and the expected form.

mod common;
use twophase_sph::case::{build, parse_case};
use twophase_sph::SphError;

const BASE: &str = r#"
[case]
name = "t"
[domain]
x_min = -0.1
x_max = 1.1
z_min = -0.1
z_max = 1.1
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
x_max = 1.0
z_min = 0.0
z_max = 0.5
[[wall]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
[numerics]
dx = 0.05
[time]
end = 0.1
output_interval = 0.05
"#;

fn err(text: &str, sets: &[&str]) -> SphError {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match parse_case(text, "case.toml", &sets) {
        Err(e) => e,
        Ok(c) => build(&c, "case.toml").err().expect("expected an error"),
    }
}

fn assert_names(e: &SphError, field: &str, words: &[&str]) {
    let msg = e.to_string();
    assert!(msg.starts_with("case.toml: "), "names the file: {msg}");
    assert!(msg.contains(field), "names the field `{field}`: {msg}");
    for w in words {
        assert!(msg.contains(w), "mentions `{w}`: {msg}");
    }
    assert_eq!(e.exit_code(), 2, "bad input exits 2");
}

#[test]
fn base_case_is_valid() {
    let c = parse_case(BASE, "case.toml", &[]).unwrap();
    let s = build(&c, "case.toml").unwrap();
    assert_eq!(s.particles.n_fluid, 20 * 10);
}

#[test]
fn unknown_field() {
    let e = err(&BASE.replace("dx = 0.05", "dx = 0.05\ndxx = 1"), &[]);
    assert_names(&e, "numerics", &["unknown field `dxx`", "expected one of"]);
}

#[test]
fn missing_field() {
    let e = err(&BASE.replace("dx = 0.05", ""), &[]);
    assert_names(&e, "numerics", &["missing field `dx`"]);
}

#[test]
fn wrong_type() {
    let e = err(&BASE.replace("dx = 0.05", "dx = \"small\""), &[]);
    assert_names(&e, "numerics.dx", &["f64"]);
}

#[test]
fn negative_dx() {
    assert_names(&err(BASE, &["numerics.dx=-0.1"]), "numerics.dx", &["positive", "[m]"]);
    assert_names(&err(BASE, &["numerics.dx=0"]), "numerics.dx", &["positive"]);
    assert_names(&err(BASE, &["numerics.dx=nan"]), "numerics.dx", &["positive finite"]);
}

#[test]
fn negative_options() {
    assert_names(&err(BASE, &["numerics.delta=-0.1"]), "numerics.delta", &["[-]"]);
    assert_names(&err(BASE, &["numerics.alpha=-1"]), "numerics.alpha", &["[-]"]);
}

#[test]
fn non_positive_end_time() {
    assert_names(&err(BASE, &["time.end=0"]), "time.end", &["positive", "[s]"]);
    assert_names(&err(BASE, &["time.output_interval=-1"]), "time.output_interval", &["positive"]);
}

#[test]
fn overlapping_blocks() {
    let extra = "[[fluid]]\nphase = \"air\"\nshape = \"rectangle\"\nx_min = 0.0\nx_max = 1.0\nz_min = 0.4\nz_max = 1.0\n";
    let e = err(&BASE.replace("[[wall]]", &format!("{extra}[[wall]]")), &[]);
    assert_names(&e, "fluid[1]", &["overlaps fluid[0]", "replace = true"]);
    // touching blocks do not overlap; carving with replace is allowed
    let ok = extra.replace("z_min = 0.4", "z_min = 0.5");
    assert!(parse_case(&BASE.replace("[[wall]]", &format!("{ok}[[wall]]")), "c", &[]).map(|c| build(&c, "c")).is_ok());
    let carve = "[[fluid]]\nphase = \"air\"\nshape = \"circle\"\ncx = 0.5\ncz = 0.25\nr = 0.1\nreplace = true\n";
    let c = parse_case(&BASE.replace("[[wall]]", &format!("{carve}[[wall]]")), "c", &[]).unwrap();
    let s = build(&c, "c").unwrap();
    assert!(s.particles.count(twophase_sph::particles::Phase::Air) > 0);
}

#[test]
fn block_outside_walls_and_domain() {
    let e = err(BASE, &["fluid.0.x_max=1.05"]);
    assert_names(&e, "fluid[0]", &["outside the walls"]);
    let e = err(BASE, &["fluid.0.x_max=1.2"]);
    assert_names(&e, "fluid[0]", &["outside the domain"]);
}

#[test]
fn shape_fields() {
    let e = err(BASE, &["fluid.0.shape=\"circle\""]);
    assert_names(&e, "fluid[0].cx", &["missing", "circle"]);
    let e = err(BASE, &["fluid.0.r=0.1"]);
    assert_names(&e, "fluid[0].r", &["not a field of a rectangle"]);
    let e = err(BASE, &["fluid.0.phase=\"oil\""]);
    assert_names(&e, "fluid[0].phase", &["unknown variant `oil`"]);
}

#[test]
fn absurd_particle_count_is_refused_before_allocation() {
    let e = err(BASE, &["numerics.dx=1e-6"]);
    assert_names(&e, "numerics.dx", &["particles", "more than"]);
}

#[test]
fn syntax_error_names_line() {
    let e = err(&BASE.replace("dx = 0.05", "dx = = 0.05"), &[]);
    assert_names(&e, "(syntax)", &["line"]);
}

#[test]
fn bad_set_paths() {
    assert_names(&err(BASE, &["numerics.nothing=1"]), "numerics", &["unknown field `nothing`"]);
    assert_names(&err(BASE, &["nosuch.dx=1"]), "--set nosuch.dx", &["no table `nosuch`"]);
    assert_names(&err(BASE, &["fluid.7.r=1"]), "--set fluid.7.r", &["out of range"]);
    let e = err(BASE, &["numerics.dx"]);
    assert!(matches!(e, SphError::Usage(_)), "{e}");
}

#[test]
fn gravity_off_needs_sound_speed() {
    let e = err(BASE, &["numerics.gravity=0"]);
    assert_names(&e, "phases.water.c0", &["required"]);
}

#[test]
fn wall_checks() {
    assert_names(&err(BASE, &["wall.0.points=[[0.0, 0.0]]"]), "wall[0].points", &["at least 2"]);
    assert_names(&err(BASE, &["wall.0.points=[[0.0, 0.0], [0.0, 0.0]]"]), "wall[0].points[1]", &["zero-length"]);
    assert_names(&err(BASE, &["wall.0.points=[[0.0, 0.0], [5.0, 0.0]]"]), "wall[0].points[1]", &["outside the domain"]);
}

#[test]
fn sph_binary_exit_codes() {
    let exe = env!("CARGO_BIN_EXE_sph");
    let dir = common::temp_dir("exit_codes");
    let case = dir.join("case.toml");
    std::fs::write(&case, BASE).unwrap();
    let out = std::process::Command::new(exe)
        .args(["run", case.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap(), "--set", "numerics.dx=-1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("numerics.dx"), "{stderr}");
    let out = std::process::Command::new(exe).args(["run", dir.join("missing.toml").to_str().unwrap(), "--out", "x"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.toml: (file): cannot read"));
    let out = std::process::Command::new(exe).args(["frobnicate"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    // sph bench --cases refuses the lattice bench's options, --pysph-cmd needs --cases
    for args in [&["bench", "--cases", "--particles", "1000"][..], &["bench", "--cases", "--steps", "3"], &["bench", "--pysph-cmd", "true"]] {
        let out = std::process::Command::new(exe).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--"), "{args:?}");
    }
}

#[test]
fn air_denser_than_water_and_unknown_filter_form() {
    assert_names(&err(BASE, &["phases.air.rho0=1500"]), "phases.air.rho0", &["must not exceed", "1000"]);
    // equal densities are allowed (the Laplace test at density ratio 1)
    let c = parse_case(BASE, "case.toml", &["phases.air.rho0=1000".to_string()]).unwrap();
    assert!(build(&c, "case.toml").is_ok());
    let e = err(&BASE.replace("dx = 0.05", "dx = 0.05\nshepard_form = \"mls\""), &[]);
    assert_names(&e, "numerics.shepard_form", &["unknown variant `mls`", "shepard", "conservative"]);
}

#[test]
fn unknown_wall_strength_and_lattice_and_staggered_adami() {
    let e = err(&BASE.replace("dx = 0.05", "dx = 0.05\nwall_strength = \"strong\""), &[]);
    assert_names(&e, "numerics.wall_strength", &["unknown variant `strong`", "balanced", "sphysics"]);
    let e = err(&BASE.replace("dx = 0.05", "dx = 0.05\nlattice = \"cubic\""), &[]);
    assert_names(&e, "numerics.lattice", &["unknown variant `cubic`", "square", "staggered", "hexagonal"]);
    // the hexagonal lattice is for the Adami walls (BASE has repulsive ones)
    let e = err(&BASE.replace("dx = 0.05", "dx = 0.05\nlattice = \"hexagonal\""), &[]);
    assert_names(&e, "numerics.lattice", &["hexagonal", "adami"]);
    let e = err(BASE, &["numerics.lattice=staggered", "numerics.wall_model=adami"]);
    assert_names(&e, "numerics.lattice", &["staggered", "repulsive"]);
    // the staggered lattice: the square lattice plus its copy shifted by (Δx/2, Δx/2)
    // inside the block (one column and one row fewer on a 20 × 10 block), half the mass
    let c = parse_case(BASE, "case.toml", &[]).unwrap();
    let s = parse_case(BASE, "case.toml", &["numerics.lattice=staggered".to_string()]).unwrap();
    let (sq, st) = (build(&c, "case.toml").unwrap().particles, build(&s, "case.toml").unwrap().particles);
    assert_eq!((sq.n_fluid, st.n_fluid), (200, 200 + 19 * 9));
    assert_eq!(st.mass[0], 0.5 * sq.mass[0]);
}

#[test]
fn free_slip_segments_exist_and_need_adami_walls() {
    let slip = |list: &str| BASE.replace("[[wall]]\npoints = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]", &format!("[[wall]]\npoints = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]\nfree_slip = {list}"));
    assert_names(&err(&slip("[0, 3]"), &["numerics.wall_model=adami"]), "wall[0].free_slip", &["segment 3 does not exist", "3 segments"]);
    assert_names(&err(&slip("[0, 2]"), &[]), "wall[0].free_slip", &["wall_model", "adami"]);
    let c = parse_case(&slip("[0, 2]"), "case.toml", &["numerics.wall_model=adami".to_string()]).unwrap();
    let s = build(&c, "case.toml").unwrap();
    let p = &s.particles;
    // the dummies behind the side walls (x < 0, x > 1) are free-slip, those under the floor and in its corners not
    for k in p.n_fluid..p.len() {
        let side = (p.x[k] < 0.0 || p.x[k] > 1.0) && p.z[k] > 0.0;
        assert_eq!(p.is_slip(k), side, "dummy {k} at ({}, {})", p.x[k], p.z[k]);
    }
    assert!((p.n_fluid..p.len()).any(|k| p.is_slip(k)));
}

#[test]
fn new_numerics_options_are_checked() {
    assert_names(&err(BASE, &["numerics.artificial_stress=-0.1"]), "numerics.artificial_stress", &["[0, 1]"]);
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.riemann_diffusion=2"]), "numerics.riemann_diffusion", &["[0, 1]"]);
    // κ_d has no meaning for the paper's scheme
    assert_names(&err(BASE, &["numerics.riemann_diffusion=0"]), "numerics.riemann_diffusion", &["riemann"]);
    // so has the CSF share of the Riemann diffusion, and it is a boolean
    assert_names(&err(BASE, &["numerics.riemann_diffusion_csf=true"]), "numerics.riemann_diffusion_csf", &["riemann"]);
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.riemann_diffusion_csf=1.5"]), "numerics.riemann_diffusion_csf", &[]);
    // κ_b of the CSF band: a share in [0, 1], the Riemann scheme's, and only with a band (σ > 0)
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.sigma=1", "numerics.riemann_diffusion_band=-1"]), "numerics.riemann_diffusion_band", &["[0, 1]"]);
    assert_names(&err(BASE, &["numerics.sigma=1", "numerics.riemann_diffusion_band=0"]), "numerics.riemann_diffusion_band", &["riemann"]);
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.riemann_diffusion_band=0"]), "numerics.riemann_diffusion_band", &["sigma"]);
    assert_names(&err(BASE, &["numerics.csf_colour_normalised=true"]), "numerics.csf_colour_normalised", &["sigma"]);
    assert_names(&err(BASE, &["numerics.integrator=rk4"]), "numerics.integrator", &["epec", "pec"]);
    // the Riemann walls' velocity jump: one of two forms, the Riemann scheme's only
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.riemann_wall_jump=tangent"]), "numerics.riemann_wall_jump", &["pair", "normal"]);
    assert_names(&err(BASE, &["numerics.riemann_wall_jump=normal"]), "numerics.riemann_wall_jump", &["riemann"]);
    assert_names(&err(BASE, &["numerics.scheme=riemann", "numerics.chi=0", "numerics.wall_model=repulsive", "numerics.riemann_wall_jump=normal"]), "numerics.riemann_wall_jump", &["adami"]);
}

#[test]
fn hexagonal_lattice_carves_circles_inside_the_water_only() {
    let bubble = |cz: f64| {
        BASE.replace("[[wall]]", &format!("[[fluid]]\nphase = \"air\"\nshape = \"circle\"\ncx = 0.5\ncz = {cz}\nr = 0.1\nreplace = true\n[[wall]]"))
    };
    let hex = ["numerics.lattice=hexagonal", "numerics.wall_model=adami"];
    // a bubble poking out of the water's top is refused, naming the block
    assert_names(&err(&bubble(0.45), &hex), "fluid[1]", &["hexagonal", "replace", "outside"]);
    // inside, it takes over the water's sites: as many particles as the water alone
    let sets: Vec<String> = hex.iter().map(|s| s.to_string()).collect();
    let with = build(&parse_case(&bubble(0.25), "case.toml", &sets).unwrap(), "case.toml").unwrap().particles;
    let without = build(&parse_case(BASE, "case.toml", &sets).unwrap(), "case.toml").unwrap().particles;
    assert_eq!(with.n_fluid, without.n_fluid);
    let air = (0..with.n_fluid).filter(|&i| with.phase[i] == twophase_sph::particles::Phase::Air).count();
    // π·0.1²/0.05² = 12.6 cells
    assert!((10..=16).contains(&air), "{air} air particles");
}
