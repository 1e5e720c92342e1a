//! Hostile input (proptest): the case and study parsers, `--set` overrides, the
//! set-up and the first time steps never panic or hang on arbitrary bytes, mangled
//! files, huge numbers, NaN and ±inf in any field, absurd particle counts or
//! paths that do not exist; every refusal is an input error (exit code 2) naming
//! the file and a field, and a non-finite number is refused naming its own field.
//!
//! Budget: `SPH_FUZZ_CASES` cases per property (default [`DEFAULT_CASES`], a few
//! seconds in all on 2 cores). A long fuzzing session:
//! `SPH_FUZZ_CASES=100000 cargo test --release --test fuzz_input`.

mod common;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};
use twophase_sph::case::{build, parse_case};
use twophase_sph::integrator::Integrator;
use twophase_sph::verify::study_load::parse_study;
use twophase_sph::SphError;

/// Cases per property unless `SPH_FUZZ_CASES` says otherwise.
const DEFAULT_CASES: u32 = 2000;
/// Fluid particles up to which a generated case is also set up and stepped.
const STEP_LIMIT: usize = 3_000;
/// Time steps taken on a case that sets up.
const STEPS: usize = 3;

fn cases(scale: u32) -> u32 {
    let n = std::env::var("SPH_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_CASES);
    (n / scale).max(1)
}

fn runner(scale: u32) -> TestRunner {
    TestRunner::new(Config {
        cases: cases(scale),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    })
}

const CASE: &str = r#"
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
[[fluid]]
phase = "air"
shape = "circle"
cx = 0.5
cz = 0.25
r = 0.1
replace = true
[[wall]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
[numerics]
dx = 0.05
h_factor = 1.3
cfl = 0.2
chi = 0.08
shepard_period = 30
gravity = 9.81
sigma = 0.0
background_pressure = 0.0
alpha = 0.0
xsph = 0.0
[time]
end = 0.1
output_interval = 0.05
[checkpoint]
steps = 10
seconds = 60.0
keep = 2
"#;

/// Every scalar of [`CASE`] by its `--set` path, and the field an error names.
const FIELDS: &[(&str, &str)] = &[
    ("domain.x_min", "domain.x_min"),
    ("domain.x_max", "domain.x_max"),
    ("domain.z_min", "domain.z_min"),
    ("domain.z_max", "domain.z_max"),
    ("phases.water.rho0", "phases.water.rho0"),
    ("phases.water.gamma", "phases.water.gamma"),
    ("phases.water.nu", "phases.water.nu"),
    ("phases.water.c0", "phases.water.c0"),
    ("phases.air.rho0", "phases.air.rho0"),
    ("phases.air.gamma", "phases.air.gamma"),
    ("phases.air.nu", "phases.air.nu"),
    ("phases.air.c0", "phases.air.c0"),
    ("fluid.0.x_min", "fluid[0].x_min"),
    ("fluid.0.x_max", "fluid[0].x_max"),
    ("fluid.0.z_min", "fluid[0].z_min"),
    ("fluid.0.z_max", "fluid[0].z_max"),
    ("fluid.1.cx", "fluid[1].cx"),
    ("fluid.1.cz", "fluid[1].cz"),
    ("fluid.1.r", "fluid[1].r"),
    ("wall.0.points.1.0", "wall[0].points[1]"),
    ("wall.0.points.2.1", "wall[0].points[2]"),
    ("numerics.dx", "numerics.dx"),
    ("numerics.h_factor", "numerics.h_factor"),
    ("numerics.cfl", "numerics.cfl"),
    ("numerics.chi", "numerics.chi"),
    ("numerics.shepard_period", "numerics.shepard_period"),
    ("numerics.gravity", "numerics.gravity"),
    ("numerics.sigma", "numerics.sigma"),
    ("numerics.background_pressure", "numerics.background_pressure"),
    ("numerics.alpha", "numerics.alpha"),
    ("numerics.xsph", "numerics.xsph"),
    ("numerics.artificial_stress", "numerics.artificial_stress"),
    ("numerics.riemann_diffusion", "numerics.riemann_diffusion"),
    ("numerics.wall_spacing", "numerics.wall_spacing"),
    ("numerics.still_water_level", "numerics.still_water_level"),
    ("numerics.still_water_depth", "numerics.still_water_depth"),
    ("time.end", "time.end"),
    ("time.output_interval", "time.output_interval"),
    ("checkpoint.steps", "checkpoint.steps"),
    ("checkpoint.seconds", "checkpoint.seconds"),
    ("checkpoint.keep", "checkpoint.keep"),
];

/// Values that are not finite.
const NON_FINITE: &[&str] = &["nan", "inf", "-inf", "+nan", "-nan"];

/// Hostile values: extremes, wrong types and plain numbers near the valid ones.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(NON_FINITE).prop_map(str::to_string),
        prop::sample::select(&[
            "0", "-0.0", "-1", "1e308", "-1e308", "1.7976931348623157e308", "5e-324", "1e-300", "1e-9", "1e9",
            "9223372036854775807", "-9223372036854775808", "18446744073709551615", "\"x\"", "true", "[1.0, 2.0]",
            "{ a = 1 }", "[]", "\"\"", "1e400",
        ][..])
        .prop_map(str::to_string),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-3.0f64..3.0).prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
    ]
}

/// Check one outcome: Ok, or an input/usage error (exit 2) naming the file and a field.
fn judge(r: Result<(), SphError>, file: &str) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        let msg = e.to_string();
        prop_assert_eq!(e.exit_code(), 2, "bad input exits 2: {}", msg);
        if let SphError::Input { file: f, field, .. } = &e {
            prop_assert!(f.starts_with(file), "names the file: {}", msg);
            prop_assert!(!field.is_empty(), "names a field: {}", msg);
        }
    }
    Ok(())
}

/// Parse, set up and (when small) take a few steps; returns the first error.
fn exercise(text: &str, sets: &[String]) -> Result<(), SphError> {
    let case = parse_case(text, "case.toml", sets)?;
    let setup = build(&case, "case.toml")?;
    if setup.particles.n_fluid <= STEP_LIMIT {
        let mut p = setup.particles;
        let mut integ = Integrator::new(&p, &setup.params);
        for _ in 0..STEPS {
            integ.advance(&mut p, &setup.params, case.time.end);
        }
    }
    Ok(())
}

#[test]
fn the_base_case_is_valid() {
    exercise(CASE, &[]).unwrap();
}

#[test]
fn arbitrary_bytes_never_panic() {
    runner(1)
        .run(&prop::collection::vec(any::<u8>(), 0..2000), |bytes| {
            let text = String::from_utf8_lossy(&bytes);
            judge(exercise(&text, &[]), "case.toml")?;
            judge(parse_study(&text, "study.toml").map(|_| ()), "study.toml")
        })
        .unwrap();
}

/// Byte-level damage to a valid file: a slice replaced by random bytes, a line
/// dropped or repeated, a number replaced by a hostile value.
fn mangled(base: &'static str) -> impl Strategy<Value = String> {
    let n = base.len();
    let lines = base.lines().count();
    prop_oneof![
        (0..n, 0usize..20, prop::collection::vec(any::<u8>(), 0..20)).prop_map(move |(at, cut, with)| {
            let mut b = base.as_bytes().to_vec();
            let end = (at + cut).min(n);
            b.splice(at..end, with);
            String::from_utf8_lossy(&b).into_owned()
        }),
        (0..lines, any::<bool>()).prop_map(move |(k, repeat)| {
            let mut v: Vec<&str> = base.lines().collect();
            if repeat {
                v.insert(k, v[k]);
            } else {
                v.remove(k);
            }
            v.join("\n")
        }),
        (0..lines, value()).prop_map(move |(k, val)| {
            base.lines()
                .enumerate()
                .map(|(i, l)| match l.split_once(" = ") {
                    Some((key, _)) if i == k => format!("{key} = {val}"),
                    _ => l.to_string(),
                })
                .collect::<Vec<_>>()
                .join("\n")
        }),
    ]
}

#[test]
fn mangled_case_files_never_panic() {
    runner(1).run(&mangled(CASE), |text| judge(exercise(&text, &[]), "case.toml")).unwrap();
}

#[test]
fn hostile_field_values_are_refused_naming_the_field() {
    let strategy = prop::collection::vec((prop::sample::select(FIELDS), value()), 1..4);
    runner(1)
        .run(&strategy, |muts| {
            let sets: Vec<String> = muts.iter().map(|((key, _), v)| format!("{key}={v}")).collect();
            let r = exercise(CASE, &sets);
            if let [((_, field), v)] = &muts[..] {
                if NON_FINITE.contains(&v.as_str()) {
                    let msg = r.as_ref().err().map(|e| e.to_string()).unwrap_or_default();
                    prop_assert!(msg.contains(field), "{} = {}: refused naming {}, got `{}`", field, v, field, msg);
                }
            }
            judge(r, "case.toml")
        })
        .unwrap();
}

#[test]
fn arbitrary_overrides_never_panic() {
    let strategy = prop::collection::vec(("[a-z_.0-9]{0,30}", "[ -~]{0,20}"), 0..4);
    runner(2)
        .run(&strategy, |kv| {
            let sets: Vec<String> = kv.iter().map(|(k, v)| format!("{k}={v}")).collect();
            judge(exercise(CASE, &sets), "case.toml")
        })
        .unwrap();
}

#[test]
fn particle_counts_are_checked_before_allocation() {
    // Δx from 1e-12 m to 1 m and a wall spacing from 1e-12 m: either a refusal
    // naming the spacing, or a set-up within the limit
    let strategy = (-12.0f64..0.0, prop::option::of(-12.0f64..0.0), any::<bool>());
    runner(4)
        .run(&strategy, |(log_dx, log_wall, adami)| {
            let mut sets = vec![format!("numerics.dx={:?}", 10f64.powf(log_dx))];
            if let Some(w) = log_wall {
                sets.push(format!("numerics.wall_spacing={:?}", 10f64.powf(w)));
            }
            if adami {
                sets.push("numerics.wall_model=\"adami\"".into());
            }
            match parse_case(CASE, "case.toml", &sets) {
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(msg.contains("numerics.dx") || msg.contains("numerics.wall_spacing"), "{}", msg);
                    judge(Err(e), "case.toml")?;
                }
                Ok(c) => {
                    // the water rectangle (0.5 m²) and the air circle carved from it
                    let est = 0.5 / (c.numerics.dx * c.numerics.dx);
                    prop_assert!(est < twophase_sph::case::validate::MAX_PARTICLES, "accepted {} particles", est);
                    if est <= STEP_LIMIT as f64 {
                        judge(build(&c, "case.toml").map(|_| ()), "case.toml")?;
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn study_files_never_panic() {
    let text = std::fs::read_to_string(common::repo_path("verification/studies/still_water.toml")).unwrap();
    let base: &'static str = Box::leak(text.into_boxed_str());
    runner(1).run(&mangled(base), |t| judge(parse_study(&t, "study.toml").map(|_| ()), "study.toml")).unwrap();
}

#[test]
fn absurd_sweeps_are_refused_before_planning() {
    let text = std::fs::read_to_string(common::repo_path("verification/studies/still_water.toml")).unwrap();
    let values: Vec<String> = (1..=200).map(|k| format!("{:?}", k as f64 * 1e-3)).collect();
    let axes: Vec<String> = ["numerics.dx", "numerics.cfl", "numerics.chi"]
        .iter()
        .map(|k| format!("{{ key = \"{k}\", values = [{}] }}", values.join(", ")))
        .collect();
    let mut lines: Vec<String> = Vec::new();
    let mut in_quick = false;
    for l in text.lines() {
        in_quick = if l.starts_with('[') { l.trim() == "[profile.quick]" } else { in_quick };
        if in_quick && l.starts_with("sweep") {
            lines.push(format!("sweep = [{}]", axes.join(", ")));
        } else {
            lines.push(l.to_string());
        }
    }
    let e = parse_study(&lines.join("\n"), "study.toml").unwrap_err().to_string();
    assert!(e.contains("profile.quick.sweep") && e.contains("runs"), "{e}");
}

#[test]
fn paths_that_do_not_exist_or_are_not_files() {
    use twophase_sph::case::load_case;
    use twophase_sph::verify::study_load::load_study;
    let dir = common::temp_dir("fuzz_paths");
    let invalid_utf8 = dir.join("latin1.toml");
    std::fs::write(&invalid_utf8, b"[case]\nname = \"caf\xe9\"\n").unwrap();
    let huge = dir.join("huge.toml");
    std::fs::File::create(&huge).unwrap().set_len(twophase_sph::case::load::MAX_CASE_BYTES + 1).unwrap();
    for p in [dir.join("missing.toml"), dir.clone(), invalid_utf8, huge] {
        for e in [load_case(&p, &[]).unwrap_err(), load_study(&p).unwrap_err()] {
            let msg = e.to_string();
            assert_eq!(e.exit_code(), 2, "{msg}");
            assert!(msg.starts_with(&p.display().to_string()) && msg.contains("(file)"), "{msg}");
        }
    }
}
