//! `DIR/run.json`: what ran, with what, how fast, and how it ended.

use super::atomic::write_atomic;
use crate::error::{Result, SphError};
use crate::params::SolverParams;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunSummary {
    /// Case name.
    pub case: String,
    /// The whole case as used (after `--set`).
    pub params: serde_json::Value,
    /// Resolved solver parameters (h, c_0 and β per phase, wall constants).
    pub solver: SolverParams,
    /// Particle counts per phase (water, air, wall).
    pub particles: BTreeMap<String, usize>,
    /// Time steps taken.
    pub steps: u64,
    /// Simulated end time reached [s].
    pub t_end: f64,
    /// Smallest and largest Δt [s].
    pub dt_min: f64,
    pub dt_max: f64,
    /// Wall-clock time of the time loop [s].
    pub wall_s: f64,
    /// Worker threads used.
    pub threads: usize,
    /// CPU time of those threads in the time loop [s] (`cpu_time::pool_cpu_s`;
    /// the frame writer's thread not counted). Absent in a run.json written
    /// before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_s: Option<f64>,
    /// Fluid particle-steps per second of wall time.
    pub particle_steps_per_s: f64,
    /// Mass per fluid phase [kg/m] at start and end.
    pub mass_start: BTreeMap<String, f64>,
    pub mass_end: BTreeMap<String, f64>,
    /// "ok" or the error message.
    pub status: String,
    /// Frames written.
    pub frames: usize,
    /// Neighbour-list builds and mean neighbours per fluid particle (within 2h + skin).
    pub neighbour_builds: u64,
    pub neighbours_mean: f64,
    /// Largest fluid speed at the end [m/s].
    pub max_speed_end: f64,
    /// The relaxation before t = 0 (`numerics.relax_time`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relax: Option<crate::relax::RelaxSummary>,
    /// Steps per limit that set Δt: CFL, force, viscous, capillary, diffusion, or
    /// an output time (absent, zero, in a run.json written before it existed;
    /// not written when zero, so that such a run's result measured again stays
    /// without it).
    #[serde(default, skip_serializing_if = "crate::timestep::DtLimitCounts::is_empty")]
    pub dt_limited_by: crate::timestep::DtLimitCounts,
}

impl RunSummary {
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join("run.json");
        let text = serde_json::to_string_pretty(self).map_err(|e| SphError::io(&path, std::io::Error::other(e)))?;
        write_atomic(&path, text.as_bytes())
    }
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("run.json");
        let text = std::fs::read_to_string(&path).map_err(|e| SphError::io(&path, e))?;
        serde_json::from_str(&text).map_err(|e| SphError::input(path.display().to_string(), "(json)", e.to_string()))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::timestep::DtLimitCounts;

    /// A summary of a short run (case "c", no parameters), for tests.
    pub(crate) fn summary(dt_limited_by: DtLimitCounts) -> RunSummary {
        RunSummary {
            case: "c".into(),
            params: serde_json::Value::Null,
            solver: crate::physics::generalized_wall::tests::params(),
            particles: BTreeMap::new(),
            steps: 3,
            t_end: 0.1,
            dt_min: 0.01,
            dt_max: 0.05,
            wall_s: 1.0,
            threads: 1,
            cpu_s: Some(1.0),
            particle_steps_per_s: 1.0,
            mass_start: BTreeMap::new(),
            mass_end: BTreeMap::new(),
            status: "ok".into(),
            frames: 2,
            neighbour_builds: 1,
            neighbours_mean: 20.0,
            max_speed_end: 0.0,
            relax: None,
            dt_limited_by,
        }
    }

    #[test]
    fn step_limits_are_written_only_when_counted() {
        let counted = summary(DtLimitCounts { cfl: 2, output: 1, ..Default::default() });
        let v = serde_json::to_value(&counted).unwrap();
        assert_eq!(v["dt_limited_by"]["cfl"], 2);
        assert_eq!(serde_json::from_value::<RunSummary>(v).unwrap(), counted);
        // a run.json written before the counts existed has none; measured again it stays so
        let old = summary(DtLimitCounts::default());
        let v = serde_json::to_value(&old).unwrap();
        assert!(v.get("dt_limited_by").is_none(), "{v}");
        assert_eq!(serde_json::from_value::<RunSummary>(v).unwrap(), old);
    }
}
