//! What an analysis measures in one run, as stored in the run's `result.json`.
//! Non-finite numbers are written as JSON `null` and read back as NaN.

use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;

/// Metrics, scales, time series and end-time profile of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Measured {
    /// Scalar metrics by name (units in the analysis' `MetricInfo`).
    #[serde(deserialize_with = "map_nan")]
    pub metrics: BTreeMap<String, f64>,
    /// Scales a bound can be expressed in (√(g a), h, Δx, ...).
    #[serde(deserialize_with = "map_nan")]
    pub scales: BTreeMap<String, f64>,
    pub series: Series,
    pub profile: Option<ProfileData>,
    /// Particle snapshots the study's `snapshots` plots asked for.
    #[serde(default)]
    pub snapshots: Vec<Snapshot>,
}

/// One particle snapshot (taken by `verify::snapshots`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Index of the `[[plot]]` entry that asked for it.
    pub plot: usize,
    /// The requested time, in the plot's time unit (s, or the scale's: τ).
    pub requested: f64,
    /// Time of the frame used [s].
    pub t: f64,
    /// The coloured field (`phase`: 0 water, 1 air, 2 wall).
    pub field: String,
    /// [x [m], z [m], value] per particle (walls only when coloured by phase).
    pub points: Vec<[f32; 3]>,
}

/// A further reference curve of a profile, drawn beside the first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefCurve {
    pub label: String,
    pub points: Vec<[f64; 2]>,
}

/// One value per frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Series {
    /// Frame times [s].
    #[serde(deserialize_with = "vec_nan")]
    pub t: Vec<f64>,
    /// Named columns, each as long as `t`.
    #[serde(deserialize_with = "map_vec_nan")]
    pub columns: BTreeMap<String, Vec<f64>>,
}

/// An end-time profile (e.g. pressure vs height) against a reference curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileData {
    /// Axis and column names with units ("z [m]", "p [Pa]").
    pub x_name: String,
    pub y_name: String,
    /// Column name of the reference at each point ("p_hydrostatic [Pa]").
    pub ref_name: String,
    /// Legend label of the reference curve.
    pub ref_label: String,
    /// Which particles were sampled (for the report).
    pub selection: String,
    pub points: Vec<ProfilePoint>,
    /// The reference as a polyline [(x, y)].
    pub ref_curve: Vec<[f64; 2]>,
    /// Further references (e.g. a second analytical form, other times).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub more_refs: Vec<RefCurve>,
}

/// One sampled particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfilePoint {
    #[serde(deserialize_with = "nan")]
    pub x: f64,
    #[serde(deserialize_with = "nan")]
    pub y: f64,
    #[serde(deserialize_with = "nan")]
    pub y_ref: f64,
    /// Group (phase) for the legend.
    pub group: String,
}

/// A number written as `null` (non-finite) read back as NaN.
pub fn nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn vec_nan<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

fn map_nan<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, f64>, D::Error> {
    Ok(BTreeMap::<String, Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
        .collect())
}

fn map_vec_nan<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, Vec<f64>>, D::Error> {
    Ok(BTreeMap::<String, Vec<Option<f64>>>::deserialize(d)?
        .into_iter()
        .map(|(k, v)| (k, v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn nan_survives_a_json_round_trip() {
        let mut m = Measured::default();
        m.metrics.insert("a".into(), f64::NAN);
        m.metrics.insert("b".into(), 1.5);
        m.series.t = vec![0.0, 0.1];
        m.series.columns.insert("e".into(), vec![f64::NAN, 2.0]);
        let s = serde_json::to_string(&m).unwrap();
        let back: Measured = serde_json::from_str(&s).unwrap();
        assert!(back.metrics["a"].is_nan());
        assert_eq!(back.metrics["b"], 1.5);
        assert!(back.series.columns["e"][0].is_nan());
        assert_eq!(back.series.columns["e"][1], 2.0);
    }
}
