//! Snapshot of the `quick` profile's tables (issue 3): the shipped studies run at
//! the quick profile into a fresh temporary folder, and `results.csv`,
//! `paper_vs_code.csv`, `convergence.csv` and `convergence_levels.csv` of each study are compared with the
//! committed snapshots in `tests/snapshots/` (every study in
//! `verification/studies/`: a new study needs its snapshots committed), every number rounded to
//! `DIGITS` significant digits (`report::format::round_csv`). Wall times
//! (`timings.csv`) are not snapshot. With `CI=true` and `INSTA_UPDATE=no`
//! (`.ci/run`) a changed table fails; accept a deliberate change locally with
//! `INSTA_UPDATE=always cargo test --release --test verify_snapshot`.

mod common;
use twophase_sph::report::format::round_csv;
use twophase_sph::verify::app::{run, Options};
use twophase_sph::verify::study_load::load_studies;
use twophase_sph::verify::Profile;

/// Significant digits kept in the snapshots.
const DIGITS: usize = 3;

#[test]
fn quick_profile_tables() {
    let out = common::temp_dir("verify_snapshot");
    let opts = Options {
        profile: Profile::Quick,
        only: vec![],
        runs: vec![],
        out: out.clone(),
        jobs: 2,
        threads: Some(2),
        shard: None,
        progress: false,
        rerun: false,
        drop_frames: false,
        reuse_from: vec![],
        finished_only: false,
        studies: common::repo_path("verification/studies"),
        reference: common::repo_path("reference_data"),
        command: "verify_snapshot test".into(),
    };
    let o = run(&opts).unwrap();
    let studies: Vec<String> = load_studies(&opts.studies).unwrap().iter().map(|s| s.name().to_string()).collect();
    assert!(o.ran > 0 && o.reused == 0, "every quick run ran fresh in the test's own folder");
    let mut settings = insta::Settings::clone_current();
    settings.set_description(format!("verify --profile quick; every number rounded to {DIGITS} significant digits"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for study in &studies {
            for table in ["results", "paper_vs_code", "convergence", "convergence_levels"] {
                let path = out.join(study).join(format!("{table}.csv"));
                if table.starts_with("convergence") && !path.exists() {
                    continue;
                }
                let text = std::fs::read_to_string(&path).unwrap();
                insta::assert_snapshot!(format!("quick_{study}_{table}"), round_csv(&text, DIGITS));
            }
        }
    });
    let _ = std::fs::remove_dir_all(&out);
}
