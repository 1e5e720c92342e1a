//! What a study's table and plot writers read (`study_report`, `study_plots`):
//! the study, its profile, the reference data, its runs and its folder.

use super::evaluate::RefData;
use super::result::RunResult;
use super::study::Study;
use super::summary::common_params;
use super::Profile;
use crate::error::Result;
use crate::output::write_atomic;
use std::path::Path;

/// Everything the table writers need.
pub struct Ctx<'a> {
    pub study: &'a Study,
    pub profile: Profile,
    pub refs: &'a RefData,
    pub runs: &'a [RunResult],
    pub dir: &'a Path,
}

impl Ctx<'_> {
    /// Write a file in the study folder; returns its path relative to OUT.
    pub fn write(&self, file: &str, text: &str) -> Result<String> {
        write_atomic(&self.dir.join(file), text.as_bytes())?;
        Ok(format!("{}/{file}", self.study.name()))
    }
    /// "Parameters common to every run: ...; varying: ...".
    pub fn params_line(&self) -> String {
        let (same, varies) = common_params(&self.runs.iter().map(|r| &r.summary).collect::<Vec<_>>());
        let varies = if varies.is_empty() {
            String::new()
        } else {
            format!(" Varying between runs (see the run's row in `results.md`): {}.", varies.join(", "))
        };
        format!(
            "Profile `{}`. Parameters common to every run: {same}.{varies} Run overrides of the base case `{}`: see `results.csv`.",
            self.profile.name(),
            self.study.spec.study.case.display()
        )
    }
}
