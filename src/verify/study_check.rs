//! Validation of a parsed study file: names, overrides, sweep axes, and that every
//! metric, scale, axis and reference a field names exists. Each error names the
//! file and the field (`profile.quick.sweep[0].values`).

use super::analysis::AnalysisKind;
use super::study::{Axis, ConvergenceOf, CurveReference, ProfileSpec, StudyFile, TIMES_ONE, TIMES_REFERENCE};
use crate::case::overrides::parse_assignment;
use crate::error::{Result, SphError};

/// Profile names in file order.
const PROFILES: [&str; 3] = ["quick", "standard", "paper"];
/// Suffixes of the metrics a `[[curve]]` yields.
pub const CURVE_NORMS: [&str; 3] = ["l1", "l2", "linf"];

/// The metric names a curve yields, in `CURVE_NORMS` order (`NAME_l1`, `NAME_l2`, `NAME_linf`).
pub fn curve_norm_names(c: &CurveReference) -> [String; 3] {
    CURVE_NORMS.map(|n| format!("{}_{n}", c.name))
}

/// A name usable as a folder or file name part.
pub fn is_plain_name(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn err(file: &str, field: impl Into<String>, msg: impl Into<String>) -> SphError {
    SphError::input(file, field, msg)
}

fn check_sets(sets: &[String], file: &str, field: &str) -> Result<()> {
    for (k, s) in sets.iter().enumerate() {
        parse_assignment(s).map_err(|e| err(file, format!("{field}[{k}]"), e.to_string()))?;
    }
    Ok(())
}

/// Metric names a study can tabulate or bound: its `metrics`, each curve's norms,
/// each delay and each ripple.
pub fn known_metrics(spec: &StudyFile) -> Vec<String> {
    let mut v = metrics_but_ripples(spec);
    v.extend(spec.ripple.iter().map(|r| r.name.clone()));
    v
}

/// The `metrics`, curve norms and delays (the names a ripple must not take).
fn metrics_but_ripples(spec: &StudyFile) -> Vec<String> {
    let mut v = spec.study.metrics.clone();
    for c in &spec.curve {
        v.extend(curve_norm_names(c));
    }
    v.extend(spec.delay.iter().map(|d| d.name.clone()));
    v
}

/// One override value of an axis: a number, string or boolean, finite.
fn check_value(v: &toml::Value, file: &str, field: &str) -> Result<()> {
    if !matches!(
        v,
        toml::Value::Integer(_) | toml::Value::Float(_) | toml::Value::String(_) | toml::Value::Boolean(_)
    ) {
        return Err(err(file, field, "expected a number, string or boolean"));
    }
    if matches!(v, toml::Value::Float(f) if !f.is_finite()) {
        return Err(err(file, field, "must be finite"));
    }
    Ok(())
}

fn check_axis(a: &Axis, file: &str, field: &str) -> Result<()> {
    if a.with.is_some() && a.key.is_none() {
        return Err(err(file, format!("{field}.with"), "companions belong to a `key` + `values` axis"));
    }
    match (&a.key, &a.values, &a.name, &a.variants) {
        (Some(key), Some(values), None, None) => {
            parse_assignment(&format!("{key}=0")).map_err(|e| err(file, format!("{field}.key"), e.to_string()))?;
            if values.is_empty() {
                return Err(err(file, format!("{field}.values"), "needs at least one value"));
            }
            for (k, v) in values.iter().enumerate() {
                check_value(v, file, &format!("{field}.values[{k}]"))?;
                if values[..k].contains(v) {
                    return Err(err(file, format!("{field}.values[{k}]"), format!("{v} appears twice")));
                }
            }
            for (ckey, cvals) in a.with.iter().flatten() {
                let cfield = format!("{field}.with.\"{ckey}\"");
                parse_assignment(&format!("{ckey}=0")).map_err(|e| err(file, &cfield, e.to_string()))?;
                if ckey == key {
                    return Err(err(file, &cfield, "a companion cannot be the axis's own key"));
                }
                if cvals.len() != values.len() {
                    return Err(err(
                        file,
                        &cfield,
                        format!("needs one value per axis value ({}), has {}", values.len(), cvals.len()),
                    ));
                }
                for (k, v) in cvals.iter().enumerate() {
                    check_value(v, file, &format!("{cfield}[{k}]"))?;
                }
            }
            Ok(())
        }
        (None, None, Some(name), Some(variants)) => {
            if !is_plain_name(name) {
                return Err(err(file, format!("{field}.name"), "use letters, digits, _ and - only"));
            }
            if variants.is_empty() {
                return Err(err(file, format!("{field}.variants"), "needs at least one variant"));
            }
            for (k, v) in variants.iter().enumerate() {
                if !is_plain_name(&v.name) {
                    return Err(err(file, format!("{field}.variants[{k}].name"), "use letters, digits, _ and - only"));
                }
                if variants[..k].iter().any(|o| o.name == v.name) {
                    return Err(err(file, format!("{field}.variants[{k}].name"), format!("`{}` appears twice", v.name)));
                }
                check_sets(&v.set, file, &format!("{field}.variants[{k}].set"))?;
            }
            Ok(())
        }
        _ => Err(err(
            file,
            field,
            "an axis is either `key` + `values` (a case parameter) or `name` + `variants` (named override sets)",
        )),
    }
}

/// The identifier of an axis (its key or its name).
pub fn axis_id(a: &Axis) -> &str {
    a.key.as_deref().or(a.name.as_deref()).unwrap_or("")
}

/// Most runs one profile of a study may make (the product of its axes' lengths);
/// checked before any run is planned.
pub const MAX_RUNS_PER_PROFILE: usize = 10_000;

fn check_profiles(spec: &StudyFile, file: &str) -> Result<()> {
    for (pname, p) in PROFILES.iter().zip([&spec.profile.quick, &spec.profile.standard, &spec.profile.paper]) {
        let field = format!("profile.{pname}");
        check_sets(&p.set, file, &format!("{field}.set"))?;
        let mut runs = 1usize;
        for (k, a) in p.sweep.iter().enumerate() {
            check_axis(a, file, &format!("{field}.sweep[{k}]"))?;
            if p.sweep[..k].iter().any(|o| axis_id(o) == axis_id(a)) {
                return Err(err(file, format!("{field}.sweep[{k}]"), format!("axis `{}` appears twice", axis_id(a))));
            }
            // a companion moving with one axis must not be swept by another
            let keys = |o: &Axis| -> Vec<String> {
                o.key.iter().cloned().chain(o.with.iter().flat_map(|w| w.keys().cloned())).collect()
            };
            if let Some(c) = keys(a).iter().find(|c| p.sweep[..k].iter().any(|o| keys(o).contains(c))) {
                return Err(err(file, format!("{field}.sweep[{k}]"), format!("`{c}` is set by two axes")));
            }
            let points = a.values.as_ref().map(Vec::len).or(a.variants.as_ref().map(Vec::len)).unwrap_or(0);
            runs = runs.saturating_mul(points.max(1));
            if runs > MAX_RUNS_PER_PROFILE {
                return Err(err(file, format!("{field}.sweep"), format!("more than {MAX_RUNS_PER_PROFILE} runs (the product of the axes' lengths)")));
            }
        }
        check_skip(p, file, &format!("{field}.skip"))?;
    }
    Ok(())
}

/// Each `skip` entry names axes of its profile, and values on them.
fn check_skip(p: &ProfileSpec, file: &str, field: &str) -> Result<()> {
    for (k, entry) in p.skip.iter().enumerate() {
        let field = format!("{field}[{k}]");
        if entry.is_empty() {
            return Err(err(file, field, "names no axis"));
        }
        for (axis, values) in entry {
            let Some(a) = p.sweep.iter().find(|a| axis_id(a) == axis) else {
                let axes: Vec<&str> = p.sweep.iter().map(axis_id).collect();
                return Err(err(file, format!("{field}.{axis}"), format!("not an axis of this profile (axes: {})", axes.join(", "))));
            };
            if values.is_empty() {
                return Err(err(file, format!("{field}.{axis}"), "lists no value"));
            }
            let points = a.points();
            for (j, v) in values.iter().enumerate() {
                if !points.iter().any(|(c, _)| c.matches(v)) {
                    let on: Vec<&str> = points.iter().map(|(c, _)| c.label.as_str()).collect();
                    return Err(err(file, format!("{field}.{axis}[{j}]"), format!("`{v}` is not on the axis (values: {})", on.join(", "))));
                }
            }
        }
    }
    Ok(())
}

/// Whether `axis` is a key axis in every profile.
fn numeric_axis_everywhere(spec: &StudyFile, axis: &str) -> bool {
    [&spec.profile.quick, &spec.profile.standard, &spec.profile.paper]
        .iter()
        .all(|p| p.sweep.iter().any(|a| a.key.as_deref() == Some(axis)))
}

fn check_metric_names(spec: &StudyFile, kind: AnalysisKind, file: &str) -> Result<()> {
    let known: Vec<&str> = kind.metrics().iter().map(|m| m.name).collect();
    if spec.study.metrics.is_empty() {
        return Err(err(file, "study.metrics", "needs at least one metric"));
    }
    for (k, m) in spec.study.metrics.iter().enumerate() {
        if !known.contains(&m.as_str()) {
            return Err(err(
                file,
                format!("study.metrics[{k}]"),
                format!("unknown metric `{m}` for analysis {kind:?} (known: {})", known.join(", ")),
            ));
        }
        if spec.study.metrics[..k].contains(m) {
            return Err(err(file, format!("study.metrics[{k}]"), format!("`{m}` appears twice")));
        }
    }
    Ok(())
}

fn check_references(spec: &StudyFile, kind: AnalysisKind, file: &str) -> Result<()> {
    let plain_file = |f: &str| !f.is_empty() && !f.contains('/') && !f.contains('\\') && f != "..";
    for (k, r) in spec.reference.iter().enumerate() {
        let field = format!("reference[{k}]");
        if !spec.study.metrics.contains(&r.metric) {
            return Err(err(file, format!("{field}.metric"), format!("`{}` is not in study.metrics", r.metric)));
        }
        if spec.reference[..k].iter().any(|o| o.metric == r.metric) {
            return Err(err(file, format!("{field}.metric"), format!("`{}` already has a reference", r.metric)));
        }
        if !plain_file(&r.file) {
            return Err(err(file, format!("{field}.file"), "a file name in the reference folder (no path)"));
        }
        parse_assignment(&format!("{}=0", r.parameter)).map_err(|e| err(file, format!("{field}.parameter"), e.to_string()))?;
        if r.at_time.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
            return Err(err(file, format!("{field}.at_time"), "a time > 0 [s]"));
        }
    }
    for (k, c) in spec.curve.iter().enumerate() {
        let field = format!("curve[{k}]");
        check_series(&c.metric, kind, file, &format!("{field}.metric"))?;
        if !is_plain_name(&c.name) || spec.study.metrics.iter().any(|m| m.starts_with(&c.name)) || spec.curve[..k].iter().any(|o| o.name == c.name) {
            return Err(err(
                file,
                format!("{field}.name"),
                "a new name of letters, digits, _ and -, unique and not a metric's prefix",
            ));
        }
        if !plain_file(&c.file) {
            return Err(err(file, format!("{field}.file"), "a file name in the reference folder (no path)"));
        }
        for (name, v) in [("x_min", c.x_min), ("x_max", c.x_max)] {
            if v.is_some_and(|v| !v.is_finite()) {
                return Err(err(file, format!("{field}.{name}"), "must be finite (in the reference's x unit)"));
            }
        }
        if !c.x_shift.is_finite() {
            return Err(err(file, format!("{field}.x_shift"), "must be finite (a shift in the reference's x unit)"));
        }
        if c.stride == Some(0) {
            return Err(err(file, format!("{field}.stride"), "must be at least 1 (every stride-th reference point is used)"));
        }
        let scales: Vec<&str> = kind.scales().iter().map(|m| m.name).collect();
        if let Some(s) = &c.x_scale {
            if !scales.contains(&s.as_str()) {
                return Err(err(file, format!("{field}.x_scale"), format!("`{s}` is not a scale of analysis {kind:?} (known: {})", scales.join(", "))));
            }
        }
    }
    Ok(())
}

/// `metric` is a time series of the analysis (what a curve or a ripple reads).
fn check_series(metric: &str, kind: AnalysisKind, file: &str, field: &str) -> Result<()> {
    let series: Vec<&str> = kind.series().iter().map(|m| m.name).collect();
    if !series.contains(&metric) {
        return Err(err(file, field, format!("`{metric}` is not a time series of analysis {kind:?} (known: {})", series.join(", "))));
    }
    Ok(())
}

fn check_delays(spec: &StudyFile, file: &str) -> Result<()> {
    for (k, d) in spec.delay.iter().enumerate() {
        let field = format!("delay[{k}]");
        let taken = spec.study.metrics.contains(&d.name) || spec.curve.iter().any(|c| curve_norm_names(c).contains(&d.name)) || spec.delay[..k].iter().any(|o| o.name == d.name);
        if !is_plain_name(&d.name) || taken {
            return Err(err(file, format!("{field}.name"), "a new name of letters, digits, _ and -, not a metric's, a curve norm's or another delay's"));
        }
        if !spec.curve.iter().any(|c| c.name == d.curve) {
            let names: Vec<&str> = spec.curve.iter().map(|c| c.name.as_str()).collect();
            return Err(err(file, format!("{field}.curve"), format!("`{}` is not a [[curve]] of this study (known: {})", d.curve, names.join(", "))));
        }
        if !(d.at.is_finite() && d.at > 0.0) {
            return Err(err(file, format!("{field}.at"), "a time > 0 [s] on the run's time axis"));
        }
    }
    Ok(())
}

fn check_ripples(spec: &StudyFile, kind: AnalysisKind, file: &str) -> Result<()> {
    let others = metrics_but_ripples(spec);
    for (k, r) in spec.ripple.iter().enumerate() {
        let field = format!("ripple[{k}]");
        let taken = others.contains(&r.name) || spec.ripple[..k].iter().any(|o| o.name == r.name);
        if !is_plain_name(&r.name) || taken {
            return Err(err(file, format!("{field}.name"), "a new name of letters, digits, _ and -, not a metric's, a curve norm's, a delay's or another ripple's"));
        }
        check_series(&r.metric, kind, file, &format!("{field}.metric"))?;
        if !(r.after.is_finite() && r.after >= 0.0) {
            return Err(err(file, format!("{field}.after"), "a time ≥ 0 [s]"));
        }
    }
    Ok(())
}

fn check_bounds(spec: &StudyFile, kind: AnalysisKind, file: &str) -> Result<()> {
    let metrics = known_metrics(spec);
    for (k, b) in spec.bound.iter().enumerate() {
        let field = format!("bound[{k}]");
        if !metrics.contains(&b.metric) {
            return Err(err(
                file,
                format!("{field}.metric"),
                format!("`{}` is not in study.metrics nor a curve norm (known: {})", b.metric, metrics.join(", ")),
            ));
        }
        if !b.value.is_finite() {
            return Err(err(file, format!("{field}.value"), "must be finite"));
        }
        let scales: Vec<&str> = kind.scales().iter().map(|m| m.name).collect();
        if b.times == TIMES_REFERENCE {
            if !spec.reference.iter().any(|r| r.metric == b.metric) {
                return Err(err(
                    file,
                    format!("{field}.times"),
                    format!("`reference`, but `{}` has no [[reference]]", b.metric),
                ));
            }
        } else if b.times != TIMES_ONE && !scales.contains(&b.times.as_str()) {
            return Err(err(
                file,
                format!("{field}.times"),
                format!("unknown scale `{}` (known: {TIMES_ONE}, {TIMES_REFERENCE}, {})", b.times, scales.join(", ")),
            ));
        }
        if b.profiles.as_ref().is_some_and(|p| p.is_empty()) {
            return Err(err(file, format!("{field}.profiles"), "leave it out to apply to every profile"));
        }
    }
    Ok(())
}

/// Whether the study has a `phase` snapshots plot at every one of `times`.
fn phase_snapshots_at(spec: &StudyFile, times: &[f64]) -> bool {
    use super::study::PlotKind;
    let phase: Vec<&[f64]> =
        spec.plot.iter().filter(|q| q.kind == PlotKind::Snapshots && super::snapshots::field_of(q) == "phase").map(|q| q.times.as_deref().unwrap_or_default()).collect();
    times.iter().all(|t| phase.iter().any(|ts| ts.contains(t)))
}

/// Most panels a snapshots plot may ask for.
pub const MAX_SNAPSHOTS: usize = 12;

fn check_plots(spec: &StudyFile, kind: AnalysisKind, file: &str) -> Result<()> {
    use super::study::PlotKind;
    let metrics = known_metrics(spec);
    let series: Vec<&str> = kind.series().iter().map(|m| m.name).collect();
    for (k, c) in spec.convergence.iter().enumerate() {
        if !metrics.contains(&c.metric) {
            return Err(err(file, "convergence.metric", format!("`{}` is not in study.metrics nor a curve norm", c.metric)));
        }
        if !numeric_axis_everywhere(spec, &c.axis) {
            return Err(err(
                file,
                "convergence.axis",
                format!("`{}` is not a `key` sweep axis of every profile", c.axis),
            ));
        }
        if c.of == ConvergenceOf::Error && !spec.reference.iter().any(|r| r.metric == c.metric) {
            return Err(err(file, "convergence.of", format!("\"error\" of `{}` needs a [[reference]] of that metric", c.metric)));
        }
        if spec.convergence[..k].iter().any(|o| o.quantity() == c.quantity() && o.axis == c.axis) {
            return Err(err(file, "convergence", format!("{} along `{}` twice", c.quantity_text(), c.axis)));
        }
    }
    if let Some(h) = &spec.study.headline {
        if !metrics.contains(h) {
            return Err(err(file, "study.headline", format!("`{h}` is not in study.metrics nor a curve norm")));
        }
    }
    let scales: Vec<&str> = kind.scales().iter().map(|m| m.name).collect();
    for (k, p) in spec.plot.iter().enumerate() {
        let field = format!("plot[{k}]");
        let metric = p.metric.as_deref();
        let timed = matches!(p.kind, PlotKind::MetricVsTime | PlotKind::Snapshots);
        if !timed && (p.time_scale.is_some() || p.time_label.is_some()) {
            return Err(err(file, format!("{field}.time_scale"), "only metric_vs_time and snapshots plots take a time_scale or time_label"));
        }
        if let Some(s) = &p.time_scale {
            if !scales.contains(&s.as_str()) {
                return Err(err(file, format!("{field}.time_scale"), format!("`{s}`: a scale of analysis {kind:?} (known: {})", scales.join(", "))));
            }
        }
        if p.kind != PlotKind::Snapshots && (p.times.is_some() || p.field.is_some() || p.zoom.is_some()) {
            return Err(err(file, format!("{field}.times"), "only snapshots plots take times, a field or a zoom"));
        }
        if p.zoom.is_some() && !phase_snapshots_at(spec, p.times.as_deref().unwrap_or_default()) {
            return Err(err(file, format!("{field}.zoom"), "zoom = \"air\" takes the air from a `phase` snapshots plot of the same times: add one"));
        }
        match p.kind {
            PlotKind::Snapshots => {
                if p.metric.is_some() || p.axis.is_some() || p.log {
                    return Err(err(file, &field, "a snapshots plot takes no metric, axis or log"));
                }
                let times = p.times.as_deref().unwrap_or_default();
                if times.is_empty() || times.len() > MAX_SNAPSHOTS || times.iter().any(|t| !(t.is_finite() && *t >= 0.0)) {
                    return Err(err(
                        file,
                        format!("{field}.times"),
                        format!("1 to {MAX_SNAPSHOTS} finite times ≥ 0 (seconds, or time_scale units)"),
                    ));
                }
                let f = super::snapshots::field_of(p);
                if !super::snapshots::FIELDS.iter().any(|(n, _)| *n == f) {
                    let known: Vec<&str> = super::snapshots::FIELDS.iter().map(|(n, _)| *n).collect();
                    return Err(err(file, format!("{field}.field"), format!("`{f}`: one of {}", known.join(", "))));
                }
            }
            PlotKind::Profile | PlotKind::ProfileOverlay => {
                if p.metric.is_some() || p.axis.is_some() || p.log {
                    return Err(err(file, &field, "a profile plot takes no metric, axis or log"));
                }
            }
            PlotKind::MetricVsTime => {
                if !metric.is_some_and(|m| series.contains(&m)) {
                    return Err(err(
                        file,
                        format!("{field}.metric"),
                        format!("a time series of analysis {kind:?} (known: {})", series.join(", ")),
                    ));
                }
                if p.axis.is_some() {
                    return Err(err(file, format!("{field}.axis"), "metric_vs_time takes no axis"));
                }
            }
            PlotKind::MetricVsAxis => {
                if !metric.is_some_and(|m| metrics.iter().any(|n| n == m)) {
                    return Err(err(file, format!("{field}.metric"), format!("one of {}", metrics.join(", "))));
                }
                if !p.axis.as_deref().is_some_and(|a| numeric_axis_everywhere(spec, a)) {
                    return Err(err(file, format!("{field}.axis"), "a `key` sweep axis of every profile"));
                }
            }
        }
    }
    Ok(())
}

/// Validate a parsed study.
pub fn validate(spec: &StudyFile, file: &str) -> Result<()> {
    let s = &spec.study;
    if !is_plain_name(&s.name) {
        return Err(err(file, "study.name", format!("`{}`: use letters, digits, _ and - only", s.name)));
    }
    if s.case.as_os_str().is_empty() {
        return Err(err(file, "study.case", "the base case file, relative to the study file"));
    }
    check_sets(&s.set, file, "study.set")?;
    check_profiles(spec, file)?;
    check_metric_names(spec, s.analysis, file)?;
    check_references(spec, s.analysis, file)?;
    check_delays(spec, file)?;
    check_ripples(spec, s.analysis, file)?;
    check_bounds(spec, s.analysis, file)?;
    check_plots(spec, s.analysis, file)
}
