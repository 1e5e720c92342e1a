//! A run's raw result, `RUN/result.json`: the study, the overrides, the sweep
//! coordinates, `run.json`'s summary and what the analysis measured. Reports are
//! built from these alone, so `verify merge` needs no frames.

use super::analysis::Measured;
use super::study::Coord;
use super::Profile;
use crate::error::{Result, SphError};
use crate::output::{write_atomic, RunSummary};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File name of a run's result.
pub const RESULT_FILE: &str = "result.json";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub study: String,
    pub run: String,
    pub profile: Profile,
    /// All overrides applied to the base case.
    pub sets: Vec<String>,
    pub coords: Vec<Coord>,
    pub summary: RunSummary,
    pub measured: Measured,
    /// The code (git commit) that ran the simulation; a reused run keeps its own.
    #[serde(default)]
    pub code: String,
}

impl RunResult {
    /// Scalar metric by name (NaN when absent).
    pub fn metric(&self, name: &str) -> f64 {
        self.measured.metrics.get(name).copied().unwrap_or(f64::NAN)
    }
    /// A case parameter by dotted path (`numerics.dx`), as a number.
    pub fn parameter(&self, path: &str) -> Option<f64> {
        let mut v = &self.summary.params;
        for part in path.split('.') {
            v = match v {
                serde_json::Value::Array(a) => a.get(part.parse::<usize>().ok()?)?,
                other => other.get(part)?,
            };
        }
        v.as_f64()
    }
    /// Coordinate value along an axis.
    pub fn coord(&self, axis: &str) -> Option<&Coord> {
        self.coords.iter().find(|c| c.axis == axis)
    }
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join(RESULT_FILE);
        let text = serde_json::to_string_pretty(self).map_err(|e| SphError::io(&path, std::io::Error::other(e)))?;
        write_atomic(&path, text.as_bytes())
    }
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(RESULT_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| SphError::io(&path, e))?;
        serde_json::from_str(&text).map_err(|e| SphError::input(path.display().to_string(), "(json)", e.to_string()))
    }
}
