//! Every case file in `verification/cases/` loads, validates and builds its
//! particles (a case a study does not sweep, such as `hysing_box_water_only.toml`,
//! is otherwise only read by hand).

mod common;

use twophase_sph::case::{build, parse_case};

#[test]
fn every_shipped_case_loads_and_builds() {
    let dir = common::repo_path("verification/cases");
    let mut names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect();
    names.sort();
    assert!(names.len() >= 15, "{names:?}");
    for path in names {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let case = parse_case(&text, &file, &[]).unwrap_or_else(|e| panic!("{file}: {e}"));
        let s = build(&case, &file).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(s.particles.n_fluid > 0, "{file}: no fluid particles");
    }
}
