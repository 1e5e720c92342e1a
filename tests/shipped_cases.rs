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

/// `rising_bubble_tank.toml` is kept by hand as the control of
/// `rising_bubble.toml`: the same file but for its `[case]` and the air blocks.
/// An edit to one that the other lacks fails here.
#[test]
fn the_tank_control_is_the_bubble_case_without_its_air() {
    let table = |name: &str| -> toml::Table {
        let path = common::repo_path(&format!("verification/cases/{name}"));
        let mut t: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap_or_else(|e| panic!("{name}: {e}"));
        t.remove("case").unwrap_or_else(|| panic!("{name}: no [case]"));
        t
    };
    let tank = table("rising_bubble_tank.toml");
    let mut bubble = table("rising_bubble.toml");
    let blocks = bubble.get_mut("fluid").and_then(|f| f.as_array_mut()).expect("rising_bubble.toml: no [[fluid]]");
    let before = blocks.len();
    blocks.retain(|b| b.get("phase").and_then(|p| p.as_str()) != Some("air"));
    assert_eq!(blocks.len(), before - 1, "rising_bubble.toml: expected one air block");
    assert_eq!(tank, bubble, "rising_bubble_tank.toml is no longer rising_bubble.toml without its air block");
}
