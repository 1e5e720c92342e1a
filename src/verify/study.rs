//! Study files (`verification/studies/*.toml`, issue 3): a study is data, not code.
//!
//! ```toml
//! [study]
//! name = "still_water"                 # report folder; letters, digits, _ and -
//! title = "Still water: mean error (26) vs Δx"
//! case = "../cases/still_water.toml"   # relative to this file
//! analysis = "hydrostatic"             # which metrics the runs yield
//! set = ["time.output_interval=0.1"]   # --set overrides for every run
//! metrics = ["finished", "mean_error_26", "max_speed_end"]
//! headline = "mean_error_26"           # front page: its value per scheme (default: convergence.metric)
//! # include = ["shared/tank.toml"]     # files of [[reference]], [[curve]], [[delay]], [[ripple]],
//! #                                   # [[bound]] and [[plot]] blocks only, relative to this
//! #                                   # file; theirs come first (numbered first in errors)
//!
//! [profile.quick]                      # quick, standard and paper are all required
//! set = ["time.end=0.5"]
//! sweep = [{ key = "numerics.dx", values = [0.05, 0.04] }]   # runs: the Cartesian product
//! # a named-variant axis: { name = "wall", variants = [{ name = "adami", set = ["numerics.wall_model=adami"] }] }
//! # companions that move with a key axis's values (one per value; the axis stays numeric):
//! # { key = "numerics.dx", values = [0.01, 0.005], with = { "numerics.h_factor" = [1.3, 1.838] } }
//! # skip = [{ "numerics.dx" = [0.04], wall = ["adami"] }]   # runs of the product left out:
//! #                                   # those with dx 0.04 and wall adami (every axis named)
//!
//! [[reference]]                        # a value per run, from reference_data/
//! metric = "mean_error_26"
//! file = "zamanipour_2017_table1.csv"
//! x = "dx"                             # column matched with the run's `parameter`
//! y = "mean_error_percent"
//! parameter = "numerics.dx"
//! at_time = 2.0                        # only for runs that reached this time [s]
//! label = "Zamanipour et al. (2017), Table 1"
//!
//! [[curve]]                            # a time series against a reference curve: L1, L2, L∞
//! name = "table2"                      # yields metrics table2_l1, table2_l2, table2_linf
//! metric = "relative_error"
//! file = "zamanipour_2017_table2.csv"
//! x = "t_s"
//! y = "grenier_et_al_percent"
//! label = "Table 2, interface term only"
//! # x_scale = "tau_per_s"              # reference x in a scale's units (here τ), not seconds
//! # x_max = 2.8                         # only reference points with x ≤ 2.8 (unshifted x)
//! # x_min = 0.0                         # only reference points with x > 0 (strictly; unshifted x)
//! # x_shift = 0.175                     # release delay in x's unit (default 0): point (x, y) is
//! #                                     # compared with the run at x − 0.175 (run time shifted +0.175)
//! # stride = 25                         # every 25th of the points left, from the first (default 1)
//!
//! [[delay]]                            # how late a curve's series reaches the reference's value
//! name = "table2_delay"                # the metric it yields [s]: t* − at
//! curve = "table2"                     # a [[curve]]'s name: its series and reference
//! at = 1.0                             # the reference's value at this time [s] ...
//! relative = true                      # ... each series divided by its first value (default false)
//!
//! [[ripple]]                           # a series' jitter: rms of each frame's departure
//! name = "error_ripple"                # from its neighbours' mean, in the series' unit
//! metric = "relative_error"            # a time series of the analysis
//! after = 0.3                          # only frames after this time [s] (default 0)
//!
//! [[bound]]                            # metric op value × times
//! metric = "max_speed_end"
//! op = "<"                             # <, <=, >, >=, ==
//! value = 0.05
//! times = "sqrt_g_a"                   # one (default), reference, or a scale of the analysis
//! profiles = ["standard", "paper"]     # default: every profile
//! variants = ["consistent"]            # only runs with these variant labels (default: all)
//!
//! [convergence]                        # observed order of a metric along a numeric axis
//! metric = "mean_error_26"
//! axis = "numerics.dx"
//! # of = "error"                      # of |metric − its [[reference]] value| (default "value":
//! #                                   # the metric itself, an error; "limit": a value, its
//! #                                   # Richardson extrapolation only); several: [[convergence]]
//!
//! [[plot]]
//! kind = "metric_vs_axis"              # profile | profile_overlay | metric_vs_time | metric_vs_axis | snapshots | scatter
//! metric = "mean_error_26"
//! axis = "numerics.dx"
//! log = true
//!
//! [[plot]]                             # particle pictures at chosen times (Fig. 11)
//! kind = "snapshots"
//! times = [1.60, 2.82, 5.29, 7.45]     # in time_scale units (τ) or seconds
//! time_scale = "tau_per_s"             # also for metric_vs_time: plot against τ
//! time_label = "τ = t√(2g/C) [-]"
//! field = "phase"                      # or p, rho, speed, vx, vz, C
//! zoom = "air"                         # also each run's panels cropped to its air
//!                                      # (from a `phase` snapshots plot at the same times)
//! ```
//!
//! Unknown fields are errors; every error names the file and the field.

use super::analysis::AnalysisKind;
use super::Profile;
use serde::Deserialize;
use std::path::PathBuf;

/// A whole study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    pub study: StudyInfo,
    pub profile: Profiles,
    #[serde(default)]
    pub reference: Vec<PointReference>,
    #[serde(default)]
    pub curve: Vec<CurveReference>,
    #[serde(default)]
    pub delay: Vec<DelayReference>,
    #[serde(default)]
    pub ripple: Vec<Ripple>,
    #[serde(default)]
    pub bound: Vec<Bound>,
    /// `[convergence]`, or several as `[[convergence]]`.
    #[serde(default, deserialize_with = "one_or_many")]
    pub convergence: Vec<Convergence>,
    #[serde(default)]
    pub plot: Vec<PlotSpec>,
}

/// A `[convergence]` table or an array of `[[convergence]]` tables, each read as
/// [`Convergence`] (its own field errors kept).
fn one_or_many<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Convergence>, D::Error> {
    use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
    struct OneOrMany;
    impl<'de> serde::de::Visitor<'de> for OneOrMany {
        type Value = Vec<Convergence>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a [convergence] table or [[convergence]] tables")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, a: A) -> Result<Self::Value, A::Error> {
            Convergence::deserialize(MapAccessDeserializer::new(a)).map(|c| vec![c])
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, a: A) -> Result<Self::Value, A::Error> {
            Vec::deserialize(SeqAccessDeserializer::new(a))
        }
    }
    d.deserialize_any(OneOrMany)
}

/// A file named in `study.include`: blocks several studies share, and nothing else.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SharedBlocks {
    #[serde(default)]
    pub reference: Vec<PointReference>,
    #[serde(default)]
    pub curve: Vec<CurveReference>,
    #[serde(default)]
    pub delay: Vec<DelayReference>,
    #[serde(default)]
    pub ripple: Vec<Ripple>,
    #[serde(default)]
    pub bound: Vec<Bound>,
    #[serde(default)]
    pub plot: Vec<PlotSpec>,
}

impl StudyFile {
    /// Put included blocks before this file's own, kind by kind.
    pub fn prepend(&mut self, shared: SharedBlocks) {
        fn front<T>(own: &mut Vec<T>, mut first: Vec<T>) {
            first.append(own);
            *own = first;
        }
        front(&mut self.reference, shared.reference);
        front(&mut self.curve, shared.curve);
        front(&mut self.delay, shared.delay);
        front(&mut self.ripple, shared.ripple);
        front(&mut self.bound, shared.bound);
        front(&mut self.plot, shared.plot);
    }
}

/// `[study]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyInfo {
    /// Report folder name.
    pub name: String,
    /// Heading in the report.
    pub title: String,
    #[serde(default)]
    pub description: String,
    /// Base case file, relative to the study file.
    pub case: PathBuf,
    pub analysis: AnalysisKind,
    /// Overrides applied to every run of every profile.
    #[serde(default)]
    pub set: Vec<String>,
    /// Metrics tabulated and checked (names the analysis defines).
    pub metrics: Vec<String>,
    /// The metric the front page's scoreboard shows, per scheme at the finest Δx
    /// (a metric or curve norm; default: the convergence metric, if any).
    #[serde(default)]
    pub headline: Option<String>,
    /// Files of shared blocks, relative to this file (`SharedBlocks`); their
    /// blocks come before this file's own, in the order listed.
    #[serde(default)]
    pub include: Vec<PathBuf>,
}

/// `[profile.*]`: all three are required.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profiles {
    pub quick: ProfileSpec,
    pub standard: ProfileSpec,
    pub paper: ProfileSpec,
}

impl Profiles {
    pub fn get(&self, p: Profile) -> &ProfileSpec {
        match p {
            Profile::Quick => &self.quick,
            Profile::Standard => &self.standard,
            Profile::Paper => &self.paper,
        }
    }
}

/// One profile's overrides and sweep axes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSpec {
    #[serde(default)]
    pub set: Vec<String>,
    #[serde(default)]
    pub sweep: Vec<Axis>,
    /// Runs of the product left out: each entry maps axes (key or variant-axis
    /// name) to values; a run is left out when, on every axis an entry names, its
    /// value is one of that entry's.
    #[serde(default)]
    pub skip: Vec<SkipEntry>,
}

/// One `skip` entry: axis → the values it leaves out (together with the other axes').
pub type SkipEntry = std::collections::BTreeMap<String, Vec<toml::Value>>;

impl ProfileSpec {
    /// Whether a run at `coords` is left out by `skip`.
    pub fn skips(&self, coords: &[Coord]) -> bool {
        self.skip.iter().any(|entry| {
            entry
                .iter()
                .all(|(axis, values)| coords.iter().any(|c| &c.axis == axis && values.iter().any(|v| c.matches(v))))
        })
    }
}

/// A sweep axis: either `key` + `values` (a case parameter) or `name` + `variants`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Dotted case parameter (`numerics.dx`).
    pub key: Option<String>,
    pub values: Option<Vec<toml::Value>>,
    /// Companion parameters of a key axis: dotted key → one value per entry of
    /// `values`, set together with it (`numerics.h_factor` growing as
    /// `numerics.dx` falls). The run's coordinate is the axis value alone.
    #[serde(default)]
    pub with: Option<std::collections::BTreeMap<String, Vec<toml::Value>>>,
    /// Name of a variant axis (`wall`).
    pub name: Option<String>,
    pub variants: Option<Vec<Variant>>,
}

impl Axis {
    /// The axis' points: (coordinate, overrides), in file order.
    pub fn points(&self) -> Vec<(Coord, Vec<String>)> {
        if let (Some(key), Some(values)) = (&self.key, &self.values) {
            return values
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    let mut sets = vec![format!("{key}={v}")];
                    for (ckey, cvals) in self.with.iter().flatten() {
                        if let Some(cv) = cvals.get(k) {
                            sets.push(format!("{ckey}={cv}"));
                        }
                    }
                    let (label, value) = match v {
                        toml::Value::String(s) => (s.clone(), None),
                        toml::Value::Float(f) => (v.to_string(), Some(*f)),
                        toml::Value::Integer(i) => (v.to_string(), Some(*i as f64)),
                        other => (other.to_string(), None),
                    };
                    (
                        Coord {
                            axis: key.clone(),
                            label,
                            value,
                        },
                        sets,
                    )
                })
                .collect();
        }
        let name = self.name.clone().unwrap_or_default();
        self.variants
            .iter()
            .flatten()
            .map(|v| {
                (
                    Coord {
                        axis: name.clone(),
                        label: v.name.clone(),
                        value: None,
                    },
                    v.set.clone(),
                )
            })
            .collect()
    }
}

/// A named set of overrides.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    pub name: String,
    #[serde(default)]
    pub set: Vec<String>,
}

/// A reference value per run: the row of `file` whose column `x` equals the run's
/// case parameter `parameter`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointReference {
    pub metric: String,
    /// CSV file in the reference folder.
    pub file: String,
    pub x: String,
    pub y: String,
    pub parameter: String,
    /// Applies only to runs that reached this time [s].
    pub at_time: Option<f64>,
    pub label: String,
}

/// A reference curve for a time series.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveReference {
    /// Prefix of the metrics it yields (`NAME_l1`, `NAME_l2`, `NAME_linf`).
    pub name: String,
    /// A time series of the analysis.
    pub metric: String,
    pub file: String,
    /// Column of times [s].
    pub x: String,
    pub y: String,
    pub label: String,
    /// Compare only the runs that have a sweep coordinate with this label (a
    /// variant's name, e.g. "both"); all runs when absent.
    #[serde(default)]
    pub variant: Option<String>,
    /// When the reference's x is not in seconds: the name of an analysis scale
    /// (in 1/s) the reference x is divided by to give seconds, e.g. `tau_per_s`
    /// = √(2g/C) for the dam break's τ = t√(2g/C).
    #[serde(default)]
    pub x_scale: Option<String>,
    /// Use only reference points with x ≤ this (in the reference's own unit,
    /// before `x_shift`).
    #[serde(default)]
    pub x_max: Option<f64>,
    /// Use only reference points with x > this, strictly (reference's own unit,
    /// before `x_shift`): `x_min = 0` leaves out a digitised initial state.
    #[serde(default)]
    pub x_min: Option<f64>,
    /// The experiment's release (gate-opening) delay, in the reference's own x
    /// unit (default 0). A reference point (x, y) is compared with the run at
    /// x − x_shift: the run's time axis is shifted by +x_shift, as Lethe's
    /// dam-break example does with `time_correction = 0.175` in T = t√(2g/L).
    /// Points whose shifted time is before 0 or past the run's end are skipped;
    /// plots draw the reference at x − x_shift and every label states the shift.
    #[serde(default)]
    pub x_shift: f64,
    /// Use every `stride`-th of the reference points left by `x_min`/`x_max`, from the
    /// first (default 1: all): a densely sampled reference series (the Hysing
    /// benchmark's 2102 times) then gives norms, plots and the paper-vs-code table
    /// on a few dozen times instead of thousands.
    #[serde(default)]
    pub stride: Option<usize>,
}

impl CurveReference {
    /// Whether this curve compares a run at `coords` (its `variant`, if set, is one of them).
    pub fn applies_to(&self, coords: &[Coord]) -> bool {
        self.variant.as_ref().is_none_or(|v| coords.iter().any(|k| &k.label == v))
    }
    /// The label as the report and plots show it: `label`, plus the shift when
    /// `x_shift` ≠ 0, e.g. "M&M (simulated time shifted by +0.175 in T_sqrt2g_over_a)".
    pub fn shown_label(&self) -> String {
        if self.x_shift == 0.0 {
            self.label.clone()
        } else {
            format!("{} (simulated time shifted by {:+} in {})", self.label, self.x_shift, self.x)
        }
    }
}

/// A series' frame-to-frame jitter (`metrics::ripple`): yields the metric `name`
/// in the series' unit.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ripple {
    pub name: String,
    /// The analysis' time series (`rise_velocity`).
    pub metric: String,
    /// Only frames after this time [s] (default 0: all).
    #[serde(default)]
    pub after: f64,
}

/// How late a curve's series reaches its reference's value at one time
/// (`metrics::delay`): yields the metric `name` [s], t* − `at`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DelayReference {
    pub name: String,
    /// The `[[curve]]` (by name) whose series and reference points it takes (all
    /// of them: not strided, not cut by `x_min`/`x_max`; shifted and scaled alike).
    pub curve: String,
    /// The reference time t_r [s, on the run's time axis].
    pub at: f64,
    /// Divide ours and the reference by their own first values first.
    #[serde(default)]
    pub relative: bool,
}

/// Comparison of a bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Op {
    #[serde(rename = "<")]
    Lt,
    #[serde(rename = "<=")]
    Le,
    #[serde(rename = ">")]
    Gt,
    #[serde(rename = ">=")]
    Ge,
    #[serde(rename = "==")]
    Eq,
}

impl Op {
    pub fn symbol(self) -> &'static str {
        match self {
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
            Op::Eq => "==",
        }
    }
    /// Whether `value op limit` holds (false for NaN).
    pub fn holds(self, value: f64, limit: f64) -> bool {
        match self {
            Op::Lt => value < limit,
            Op::Le => value <= limit,
            Op::Gt => value > limit,
            Op::Ge => value >= limit,
            Op::Eq => value == limit,
        }
    }
}

/// Scale word meaning "the metric's reference value".
pub const TIMES_REFERENCE: &str = "reference";
/// Scale word meaning 1.
pub const TIMES_ONE: &str = "one";

fn d_times() -> String {
    TIMES_ONE.to_string()
}

/// An acceptance bound: `metric op value × times`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    pub metric: String,
    pub op: Op,
    pub value: f64,
    #[serde(default = "d_times")]
    pub times: String,
    /// Profiles the bound applies to (default: all).
    pub profiles: Option<Vec<Profile>>,
    /// Only runs with a sweep coordinate of each of these labels (variant names,
    /// e.g. ["consistent", "lattice"]); every run when absent.
    #[serde(default)]
    pub variants: Option<Vec<String>>,
}

impl Bound {
    pub fn applies(&self, p: Profile) -> bool {
        self.profiles.as_ref().is_none_or(|v| v.contains(&p))
    }
    /// Whether the bound checks a run at `coords` (every one of `variants` is among them).
    pub fn applies_to(&self, coords: &[Coord]) -> bool {
        self.variants.as_ref().is_none_or(|vs| vs.iter().all(|v| coords.iter().any(|k| &k.label == v)))
    }
}

/// `[convergence]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Convergence {
    pub metric: String,
    /// A numeric sweep axis (`numerics.dx`).
    pub axis: String,
    /// What is fitted: the metric itself, its distance from its `[[reference]]`,
    /// or its limit.
    #[serde(default)]
    pub of: ConvergenceOf,
}

/// What a `[convergence]` fits along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvergenceOf {
    /// The metric itself, an error (the least-squares order, the ratio per level
    /// and, with three levels, Richardson extrapolation).
    #[default]
    Value,
    /// |value − reference|, the run's reference from the study's `[[reference]]` of
    /// the metric (runs without one are left out).
    Error,
    /// A value tending to a limit not known beforehand (a benchmark's rise
    /// velocity): the Richardson extrapolation, apparent order and GCI of its three
    /// finest levels only; no least-squares order, no ratio per level (both are of
    /// errors).
    Limit,
}

impl Convergence {
    /// The name of what is fitted: the metric, or `METRIC_abs_error` (its rows
    /// in the summary are `observed_order_` this).
    pub fn quantity(&self) -> String {
        match self.of {
            ConvergenceOf::Value | ConvergenceOf::Limit => self.metric.clone(),
            ConvergenceOf::Error => format!("{}_abs_error", self.metric),
        }
    }

    /// What is fitted, in words: `METRIC` or `|METRIC − reference|`.
    pub fn quantity_text(&self) -> String {
        match self.of {
            ConvergenceOf::Value | ConvergenceOf::Limit => self.metric.clone(),
            ConvergenceOf::Error => format!("|{} − reference|", self.metric),
        }
    }
}

/// Plot kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// The analysis' end-time profile (pressure vs height) against its reference, per run.
    Profile,
    /// Every run's end-time profile in one chart (fluid particles of all phases,
    /// one series per run) with the first run's reference: e.g. the three Table 2
    /// formulations beside the hydrostatic line.
    ProfileOverlay,
    /// A time series, one line per run, with its reference curve if any.
    MetricVsTime,
    /// A metric against a numeric axis, with its point reference if any.
    MetricVsAxis,
    /// Particle scatter plots at chosen `times`, coloured by `field` (default
    /// phase), one picture per run with a panel per time (Fig. 11).
    Snapshots,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    pub kind: PlotKind,
    pub metric: Option<String>,
    pub axis: Option<String>,
    /// Logarithmic axes (metric_vs_axis).
    #[serde(default)]
    pub log: bool,
    /// Times of the panels (snapshots), in seconds or in `time_scale` units.
    pub times: Option<Vec<f64>>,
    /// A scale of the analysis the time axis is multiplied by (metric_vs_time,
    /// snapshots): `tau_per_s` plots against τ = t·√(2g/C). Default: seconds.
    pub time_scale: Option<String>,
    /// Label with unit of the scaled time axis (default `t·SCALE [-]`).
    pub time_label: Option<String>,
    /// Field the snapshots are coloured by (`phase`, `p`, `rho`, `speed`, `vx`, `vz`, `C`).
    pub field: Option<String>,
    /// Also draw each run's panels cropped to a region (snapshots).
    pub zoom: Option<Zoom>,
}

/// The region a zoomed snapshots picture is cropped to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Zoom {
    /// The box round the run's air particles at the plot's times (taken from a
    /// `phase` snapshots plot of the study at the same times), padded.
    Air,
}

impl PlotSpec {
    /// Label of the time axis with its unit.
    pub fn time_axis_label(&self) -> String {
        match (&self.time_label, &self.time_scale) {
            (Some(l), _) => l.clone(),
            (None, Some(s)) => format!("t·{s} [-]"),
            (None, None) => "t [s]".into(),
        }
    }
}

/// A run's position along one sweep axis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Coord {
    /// The axis key (`numerics.dx`) or variant-axis name (`wall`).
    pub axis: String,
    /// The value as text (`0.05`, `adami`).
    pub label: String,
    /// The value as a number, for numeric axes.
    pub value: Option<f64>,
}

impl Coord {
    /// Whether a value as a study file writes it (a number, or a string naming a
    /// variant or string value) is this coordinate.
    pub fn matches(&self, v: &toml::Value) -> bool {
        match v {
            toml::Value::Float(f) => self.value == Some(*f),
            toml::Value::Integer(i) => self.value == Some(*i as f64),
            toml::Value::String(s) => self.value.is_none() && &self.label == s,
            other => self.value.is_none() && self.label == other.to_string(),
        }
    }
}

/// A loaded, validated study (`study_load` reads it).
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub spec: StudyFile,
    /// The study file (for messages).
    pub file: PathBuf,
    /// The base case file, resolved.
    pub case_path: PathBuf,
}

impl Study {
    pub fn name(&self) -> &str {
        &self.spec.study.name
    }
    /// The file name, as errors show it.
    pub fn file_label(&self) -> String {
        self.file.display().to_string()
    }
}
