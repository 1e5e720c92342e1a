//! Case files: schema, loading with `--set` overrides, validation, and the
//! construction of particles and solver parameters.

pub mod floor_gap;
pub mod hexagonal;
pub mod load;
pub mod overrides;
pub mod schema;
pub mod setup;
pub mod validate;

pub use load::{load_case, parse_case};
pub use schema::Case;
pub use setup::{build, Setup};

/// The shipped still-water tank at Δx = 0.05 m with `sets` (`section.key=value`)
/// and its set-up, for unit tests of the passes over it.
#[cfg(test)]
pub(crate) fn coarse_still_water(sets: &[&str]) -> (Case, Setup) {
    coarse_case("still_water.toml", 0.05, sets)
}

/// The shipped case `file` (in `verification/cases/`) at Δx = `dx` [m] with
/// `sets`, and its set-up, for unit tests.
#[cfg(test)]
pub(crate) fn coarse_case(file: &str, dx: f64, sets: &[&str]) -> (Case, Setup) {
    let path = format!("{}/verification/cases/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut all = vec![format!("numerics.dx={dx}")];
    all.extend(sets.iter().map(|s| s.to_string()));
    let case = parse_case(&std::fs::read_to_string(path).unwrap(), file, &all).unwrap();
    let setup = build(&case, file).unwrap();
    (case, setup)
}
