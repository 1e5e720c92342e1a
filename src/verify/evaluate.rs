//! Comparing runs with references and bounds: the reference value of a metric for
//! a run (the row of a reference table matching the run's parameter, at the stated
//! time), the L1/L2/L∞ norms of a time series against a reference curve and its
//! delays behind it, a series' ripple, each bound's verdict, the observed order
//! along a resolution axis (ours and the reference table's own), and the
//! `summary.json` rows.

use super::reference::{read_table, RefTable};
use super::result::RunResult;
use super::study::{Bound, Convergence, ConvergenceOf, CurveReference, DelayReference, PointReference, Ripple, Study, TIMES_ONE, TIMES_REFERENCE};
use super::study_check::{curve_norm_names, known_metrics};
use super::summary::{solver_text, SummaryRow};
use super::Profile;
use crate::error::{Result, SphError};
use crate::metrics::convergence::{observed_order, ObservedOrder};
use crate::metrics::grid_convergence::{grid_convergence, levels, GridConvergence, Level};
use crate::metrics::curve::curve_norms;
use crate::metrics::delay::{delay, DelayInput};
use crate::metrics::ripple::ripple;
use crate::report::format::sig_trim;
use std::collections::BTreeMap;
use std::path::Path;

/// Relative tolerance when matching a run's parameter or end time with a reference.
pub const MATCH_RTOL: f64 = 1e-9;
/// Significant digits of limits in bound texts.
const BOUND_DIGITS: usize = 4;

/// Reference tables by file name.
pub type RefData = BTreeMap<String, RefTable>;

/// Whether two parameter values or times match (`MATCH_RTOL`).
pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= MATCH_RTOL * a.abs().max(b.abs()).max(1.0)
}

/// Load every reference file the studies name, checking the columns exist.
pub fn load_references(studies: &[&Study], dir: &Path) -> Result<RefData> {
    let mut data = RefData::new();
    for s in studies {
        let wants = s
            .spec
            .reference
            .iter()
            .enumerate()
            .map(|(k, r)| (format!("reference[{k}]"), &r.file, [&r.x, &r.y]));
        let curves = s.spec.curve.iter().enumerate().map(|(k, c)| (format!("curve[{k}]"), &c.file, [&c.x, &c.y]));
        for (field, file, cols) in wants.chain(curves) {
            if !data.contains_key(file) {
                let t = read_table(&dir.join(file)).map_err(|e| SphError::input(s.file_label(), format!("{field}.file"), e.to_string()))?;
                data.insert(file.clone(), t);
            }
            for c in cols {
                if data[file].column(c).is_none() {
                    return Err(SphError::input(
                        s.file_label(),
                        &field,
                        format!("{file} has no column `{c}` (it has: {})", data[file].header.join(", ")),
                    ));
                }
            }
        }
    }
    Ok(data)
}

/// (x, y) columns of a reference.
pub fn ref_columns(refs: &RefData, file: &str, x: &str, y: &str) -> (Vec<f64>, Vec<f64>) {
    refs.get(file)
        .map_or((vec![], vec![]), |t| (t.column(x).unwrap_or_default(), t.column(y).unwrap_or_default()))
}

/// A curve reference's points on the run's time axis, in seconds: the points with
/// x in (`x_min`, `x_max`] (the reference's own, unshifted x), every `stride`-th of
/// them from the first, at x − `x_shift`, divided by the run's `x_scale` (when given).
/// A point whose shifted time is below 0 keeps it and so falls outside every run's
/// time span (skipped by the norms).
pub fn curve_points(c: &CurveReference, refs: &RefData, scales: &std::collections::BTreeMap<String, f64>) -> (Vec<f64>, Vec<f64>) {
    let (xs, ys) = ref_columns(refs, &c.file, &c.x, &c.y);
    let div = c.x_scale.as_ref().map_or(1.0, |s| scales.get(s).copied().unwrap_or(f64::NAN));
    let stride = c.stride.unwrap_or(1).max(1);
    xs.into_iter()
        .zip(ys)
        .filter(|(x, _)| c.x_max.is_none_or(|m| *x <= m) && c.x_min.is_none_or(|m| *x > m))
        .step_by(stride)
        .map(|(x, y)| ((x - c.x_shift) / div, y))
        .unzip()
}

/// Norms of a time series (`t`, `ys`) against a curve reference at its points
/// (`curve_points`); reference points before t = 0 or outside `t`'s span are skipped.
pub fn curve_norms_of(
    c: &CurveReference,
    refs: &RefData,
    scales: &std::collections::BTreeMap<String, f64>,
    t: &[f64],
    ys: &[f64],
) -> Option<crate::metrics::curve::CurveNorms> {
    let (rx, ry) = curve_points(c, refs, scales);
    let (rx, ry): (Vec<f64>, Vec<f64>) = rx.into_iter().zip(ry).map(|(x, y)| (if x < 0.0 { f64::NAN } else { x }, y)).unzip();
    curve_norms(t, ys, &rx, &ry)
}

/// Whether a run is measured where the point reference applies (its end time).
pub fn at_reference_time(r: &PointReference, run: &RunResult) -> bool {
    r.at_time.is_none_or(|t| close(run.summary.t_end, t))
}

/// The reference value of a point reference for a run.
pub fn point_value(r: &PointReference, refs: &RefData, run: &RunResult) -> Option<f64> {
    if !at_reference_time(r, run) {
        return None;
    }
    let p = run.parameter(&r.parameter)?;
    let (xs, ys) = ref_columns(refs, &r.file, &r.x, &r.y);
    xs.iter().position(|&x| close(x, p)).map(|k| ys[k])
}

/// The reference value of `metric` for a run, if the study gives one.
pub fn reference_of(study: &Study, refs: &RefData, run: &RunResult, metric: &str) -> Option<f64> {
    study.spec.reference.iter().find(|r| r.metric == metric).and_then(|r| point_value(r, refs, run))
}

/// Norms of a run's time series against a reference curve, as metrics
/// `NAME_l1`, `NAME_l2`, `NAME_linf` (NaN when no reference point is in range).
pub fn curve_metrics(c: &CurveReference, refs: &RefData, run: &RunResult) -> [(String, f64); 3] {
    let ys = run.measured.series.columns.get(&c.metric).cloned().unwrap_or_default();
    let n = curve_norms_of(c, refs, &run.measured.scales, &run.measured.series.t, &ys);
    let v = n.map_or([f64::NAN; 3], |n| [n.l1, n.l2, n.linf]);
    let [a, b, n] = curve_norm_names(c);
    [(a, v[0]), (b, v[1]), (n, v[2])]
}

/// A delay's value for a run [s], on its curve `c` (NaN when the series never
/// reaches the reference's value, see `metrics::delay`).
pub fn delay_metric(d: &DelayReference, c: &CurveReference, refs: &RefData, run: &RunResult) -> f64 {
    let all = CurveReference { stride: None, x_min: None, x_max: None, ..c.clone() };
    let (rt, ry) = curve_points(&all, refs, &run.measured.scales);
    let ys = run.measured.series.columns.get(&c.metric).cloned().unwrap_or_default();
    let input = DelayInput { ours_t: &run.measured.series.t, ours_y: &ys, ref_t: &rt, ref_y: &ry };
    delay(input, d.at, d.relative).unwrap_or(f64::NAN)
}

/// A ripple's value for a run, in its series' unit (NaN without enough frames).
pub fn ripple_metric(r: &Ripple, run: &RunResult) -> f64 {
    let ys = run.measured.series.columns.get(&r.metric).map_or(&[][..], Vec::as_slice);
    ripple(&run.measured.series.t, ys, r.after).unwrap_or(f64::NAN)
}

/// Add the curve norms, delays and ripples to each run's metrics.
pub fn add_curve_metrics(study: &Study, refs: &RefData, runs: &mut [RunResult]) {
    for run in runs.iter_mut() {
        for c in &study.spec.curve {
            if !c.applies_to(&run.coords) {
                continue;
            }
            for (k, v) in curve_metrics(c, refs, run) {
                run.measured.metrics.insert(k, v);
            }
        }
        for d in &study.spec.delay {
            if let Some(c) = study.spec.curve.iter().find(|c| c.name == d.curve && c.applies_to(&run.coords)) {
                let v = delay_metric(d, c, refs, run);
                run.measured.metrics.insert(d.name.clone(), v);
            }
        }
        for r in &study.spec.ripple {
            let v = ripple_metric(r, run);
            run.measured.metrics.insert(r.name.clone(), v);
        }
    }
}

/// Unit of any metric a study knows (curve norms carry their series' unit).
pub fn unit_of(study: &Study, metric: &str) -> String {
    let kind = study.spec.study.analysis;
    if let Some(u) = kind.unit_of(metric) {
        return u.to_string();
    }
    if study.spec.delay.iter().any(|d| d.name == metric) {
        return "s".into();
    }
    if let Some(r) = study.spec.ripple.iter().find(|r| r.name == metric) {
        return kind.unit_of(&r.metric).unwrap_or("-").to_string();
    }
    study
        .spec
        .curve
        .iter()
        .find(|c| metric.starts_with(&format!("{}_", c.name)))
        .and_then(|c| kind.unit_of(&c.metric))
        .unwrap_or("-")
        .to_string()
}

/// A checked metric of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    pub value: f64,
    pub reference: Option<f64>,
    /// Bound texts joined with " and "; None without an applicable bound.
    pub bound: Option<String>,
    pub pass: bool,
}

/// The limit of a bound for a run (None: needs a reference the run lacks).
fn limit(b: &Bound, run: &RunResult, reference: Option<f64>) -> Option<f64> {
    match b.times.as_str() {
        TIMES_ONE => Some(b.value),
        TIMES_REFERENCE => reference.map(|r| b.value * r),
        scale => run.measured.scales.get(scale).map(|s| b.value * s),
    }
}

/// Value, reference and verdict of `metric` for a run.
pub fn check(study: &Study, profile: Profile, refs: &RefData, run: &RunResult, metric: &str) -> Checked {
    let value = run.metric(metric);
    let reference = reference_of(study, refs, run, metric);
    let (mut texts, mut pass) = (Vec::new(), true);
    for b in study.spec.bound.iter().filter(|b| b.metric == metric && b.applies(profile) && b.applies_to(&run.coords)) {
        let scale = if b.times == TIMES_ONE {
            String::new()
        } else {
            format!(" ({} × {})", sig_trim(b.value, BOUND_DIGITS), b.times)
        };
        match limit(b, run, reference) {
            Some(l) => {
                texts.push(format!("{} {}{scale}", b.op.symbol(), sig_trim(l, BOUND_DIGITS)));
                pass &= b.op.holds(value, l);
            }
            None => texts.push(format!("{} {}{scale}: not applicable (no reference for this run)", b.op.symbol(), b.times)),
        }
    }
    Checked {
        value,
        reference,
        bound: (!texts.is_empty()).then(|| texts.join(" and ")),
        pass,
    }
}

/// One fit of the observed order: runs that differ only along the axis.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderFit {
    /// The fitted quantity's name (`Convergence::quantity`).
    pub metric: String,
    /// It in words (`Convergence::quantity_text`).
    pub quantity: String,
    /// The block's `of`.
    pub of: ConvergenceOf,
    pub axis: String,
    /// The other coordinates of the group ("" when the axis is the only one).
    pub group: String,
    /// (axis value, metric value) of our runs.
    pub points: Vec<(f64, f64)>,
    pub ours: Option<ObservedOrder>,
    /// The reference table's own order (all its rows), with its label.
    pub reference: Option<(String, ObservedOrder)>,
    /// Per level, finest first: value, ratio and order to the next coarser (deal.II).
    pub levels: Vec<Level>,
    /// Richardson extrapolation and GCI of the three finest levels (≥ 3 levels).
    pub grid: Option<GridConvergence>,
}

/// Observed orders of the study's `[convergence]` blocks, one per block and
/// group of other coordinates.
pub fn convergence(study: &Study, refs: &RefData, runs: &[RunResult]) -> Vec<OrderFit> {
    study.spec.convergence.iter().flat_map(|c| convergence_of(study, c, refs, runs)).collect()
}

/// One `[convergence]`: the fitted quantity per run (the metric, or its distance
/// from the run's reference: NaN, left out, where the run has none).
fn convergence_of(study: &Study, c: &Convergence, refs: &RefData, runs: &[RunResult]) -> Vec<OrderFit> {
    let of_run = |r: &RunResult| match c.of {
        ConvergenceOf::Value | ConvergenceOf::Limit => r.metric(&c.metric),
        ConvergenceOf::Error => reference_of(study, refs, r, &c.metric).map_or(f64::NAN, |v| (r.metric(&c.metric) - v).abs()),
    };
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in runs {
        let Some(x) = r.coord(&c.axis).and_then(|k| k.value) else { continue };
        let g = r
            .coords
            .iter()
            .filter(|k| k.axis != c.axis)
            .map(|k| format!("{}={}", k.axis, k.label))
            .collect::<Vec<_>>()
            .join(", ");
        match groups.iter_mut().find(|(n, _)| *n == g) {
            Some((_, v)) => v.push((x, of_run(r))),
            None => groups.push((g, vec![(x, of_run(r))])),
        }
    }
    // the reference table's own order, of a metric it tabulates against the axis
    let reference = study
        .spec
        .reference
        .iter()
        .find(|r| c.of == ConvergenceOf::Value && r.metric == c.metric && r.parameter == c.axis)
        .and_then(|r| {
            let (xs, ys) = ref_columns(refs, &r.file, &r.x, &r.y);
            observed_order(&xs, &ys).map(|o| (r.label.clone(), o))
        });
    groups
        .into_iter()
        .map(|(group, points)| {
            let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
            let limit = c.of == ConvergenceOf::Limit;
            let mut per_level = levels(&points);
            if limit {
                // a value's ratio between levels is not an error's: no order
                per_level.iter_mut().for_each(|l| (l.ratio, l.order) = (None, None));
            }
            OrderFit {
                metric: c.quantity(),
                quantity: c.quantity_text(),
                of: c.of,
                axis: c.axis.clone(),
                group,
                ours: (!limit).then(|| observed_order(&xs, &ys)).flatten(),
                levels: per_level,
                // an error extrapolates to zero: Richardson is of values
                grid: (c.of != ConvergenceOf::Error).then(|| grid_convergence(&points)).flatten(),
                points,
                reference: reference.clone(),
            }
        })
        .collect()
}

/// How the parameters of a summary row of run `name` begin: `run NAME:`.
pub fn run_prefix(name: &str) -> String {
    format!("run {name}:")
}

/// Parameters of a run, for summary rows.
pub fn run_params(run: &RunResult) -> String {
    format!("{} {}", run_prefix(&run.run), solver_text(&run.summary))
}

impl OrderFit {
    /// ` at GROUP`, or "" when the axis is the group's only coordinate: how the
    /// fit's rows and lines name its group.
    pub fn at_group(&self) -> String {
        if self.group.is_empty() {
            String::new()
        } else {
            format!(" at {}", self.group)
        }
    }
}

/// How the parameters of a fit's row for one level begin, and what a quote names
/// it by: `level AXIS=SPACING[ at GROUP]`.
fn level_prefix(o: &OrderFit, spacing: f64) -> String {
    format!("level {}={spacing}{}", o.axis, o.at_group())
}

/// A fit's order per level (deal.II's table: ln of the ratio to the next coarser
/// level over ln of their spacings' ratio), one row `level_order_QUANTITY` per
/// level that has one; none for a limit, whose levels carry no order.
fn level_rows(study: &Study, o: &OrderFit) -> Vec<SummaryRow> {
    o.levels
        .iter()
        .zip(o.levels.iter().skip(1))
        .filter_map(|(fine, coarse)| {
            let order = fine.order?;
            let params = format!(
                "{}; order of {} from {}={} to {}: ln({}/{})/ln({}/{})",
                level_prefix(o, fine.h),
                o.quantity,
                o.axis,
                coarse.h,
                fine.h,
                sig_trim(coarse.value.abs(), 4),
                sig_trim(fine.value.abs(), 4),
                coarse.h,
                fine.h
            );
            Some(SummaryRow { study: study.name().into(), metric: format!("level_order_{}", o.metric), params, value: order, unit: "-".into(), reference: None, bound: None, pass: true, ci95: None })
        })
        .collect()
}

/// Every summary row of a study: each metric of each run, then per fit its
/// orders per level and its observed order.
pub fn summary_rows(study: &Study, profile: Profile, refs: &RefData, runs: &[RunResult], orders: &[OrderFit]) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for run in runs {
        for m in known_metrics(&study.spec) {
            let c = check(study, profile, refs, run, &m);
            rows.push(SummaryRow {
                study: study.name().into(),
                metric: m.clone(),
                params: run_params(run),
                value: c.value,
                unit: unit_of(study, &m),
                reference: c.reference,
                bound: c.bound,
                pass: c.pass,
                ci95: None,
            });
        }
    }
    for o in orders {
        rows.extend(level_rows(study, o));
        let xs: Vec<String> = o.points.iter().map(|p| format!("{}", p.0)).collect();
        let sweep = format!("{} = [{}]{}", o.axis, xs.join(", "), o.at_group());
        // a limit's rows name only its sweep; an error's its least-squares fit as well
        let params = match o.ours {
            Some(fit) => format!("{sweep}; least-squares slope of log {} vs log {} over {} runs", o.quantity, o.axis, fit.points),
            None if o.of == ConvergenceOf::Limit => sweep,
            None => continue,
        };
        let row = |metric: String, value: f64, reference: Option<f64>| SummaryRow {
            study: study.name().into(),
            metric,
            params: params.clone(),
            value,
            unit: "-".into(),
            reference,
            bound: None,
            pass: true,
            ci95: None,
        };
        if let Some(fit) = o.ours {
            rows.push(SummaryRow { ci95: fit.ci95, ..row(format!("observed_order_{}", o.metric), fit.order, o.reference.as_ref().map(|r| r.1.order)) });
            rows.push(row(
                format!("observed_order_{}_std_error", o.metric),
                fit.std_error,
                o.reference.as_ref().map(|r| r.1.std_error),
            ));
        }
        if let Some(g) = o.grid {
            let three = |what: &str| format!("{params}; {what} of the three finest levels (Celik et al. 2008){}", if g.oscillatory { ", oscillatory: not reliable" } else { "" });
            let unit = unit_of(study, &o.metric);
            rows.push(SummaryRow { params: three("Richardson extrapolation"), unit, ..row(format!("richardson_{}", o.metric), g.extrapolated, None) });
            rows.push(SummaryRow { params: three("Roache's GCI (fine level, Fs = 1.25, fraction of its value)"), ..row(format!("gci_fine_{}", o.metric), g.gci_fine, None) });
            rows.push(SummaryRow { params: three("apparent order"), ..row(format!("gci_order_{}", o.metric), g.order, None) });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reference on T = 2t (scale `s` = 2 /s) whose points are the run's y(t) = t
    /// delayed by 0.4 in T: y_ref(T) = (T − 0.4)/2. Two decoy points (y = 99) must
    /// never be compared: one is before t = 0 once shifted, one is past `x_max`
    /// (unshifted x) though inside the run's span once shifted.
    fn shifted_case(shift: f64) -> (CurveReference, RefData, BTreeMap<String, f64>) {
        let c: CurveReference = toml::from_str(&format!(
            "name = \"front\"\nmetric = \"y\"\nfile = \"r.csv\"\nx = \"T\"\ny = \"Y\"\nlabel = \"R\"\nx_scale = \"s\"\nx_max = 2.2\nx_shift = {shift}\n"
        ))
        .unwrap();
        let rows = [[0.2, 99.0], [0.6, 0.1], [1.0, 0.3], [1.8, 0.7], [2.2, 0.9], [2.3, 99.0]];
        let table = RefTable { header: vec!["T".into(), "Y".into()], rows: rows.iter().map(|r| r.to_vec()).collect() };
        let refs = RefData::from([("r.csv".to_string(), table)]);
        (c, refs, BTreeMap::from([("s".to_string(), 2.0)]))
    }

    #[test]
    fn x_shift_moves_the_reference_onto_the_runs_time_axis() {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 / 100.0).collect();
        let ys = t.clone();
        let (c, refs, scales) = shifted_case(0.4);
        let (xs, _) = curve_points(&c, &refs, &scales);
        let want = [-0.1, 0.1, 0.3, 0.7, 0.9];
        assert_eq!(xs.len(), want.len(), "x_max cuts the unshifted x: {xs:?}");
        for (x, w) in xs.iter().zip(want) {
            assert!((x - w).abs() < 1e-12, "point at (x − x_shift)/scale: {xs:?}");
        }
        let n = curve_norms_of(&c, &refs, &scales, &t, &ys).unwrap();
        assert_eq!((n.points, n.skipped), (4, 1), "the point before t = 0 is skipped");
        assert!(n.linf < 1e-12 && n.l1 < 1e-12 && n.l2 < 1e-12, "shifted comparison is exact: {n:?}");
        assert_eq!(c.shown_label(), "R (simulated time shifted by +0.4 in T)");

        let (c0, refs0, scales0) = shifted_case(0.0);
        let n0 = curve_norms_of(&c0, &refs0, &scales0, &t, &ys).unwrap();
        assert_eq!((n0.points, n0.skipped), (4, 1), "unshifted, 2.2 is t = 1.1 s, past the end");
        assert!(n0.l1 > 0.1 && n0.linf > 90.0, "unshifted comparison is not: {n0:?}");
        assert_eq!(c0.shown_label(), "R", "no shift, the label as written");
    }

    #[test]
    fn x_min_leaves_out_points_at_and_below_it() {
        let (mut c, refs, scales) = shifted_case(0.0);
        c.x_min = Some(0.6);
        let (xs, _) = curve_points(&c, &refs, &scales);
        // (0.6, 0.1) is at x_min itself: out; 1.0, 1.8, 2.2 stay (x_max = 2.2 inclusive)
        assert_eq!(xs, vec![0.5, 0.9, 1.1]);
    }

    #[test]
    fn stride_keeps_every_kth_point_in_range_from_the_first() {
        let (mut c, refs, scales) = shifted_case(0.0);
        c.stride = Some(2);
        // in range (x ≤ 2.2): 0.2, 0.6, 1.0, 1.8, 2.2; every second from the first
        let (xs, ys) = curve_points(&c, &refs, &scales);
        assert_eq!(xs, vec![0.1, 0.5, 1.1]);
        assert_eq!(ys, vec![99.0, 0.3, 0.9]);
        c.stride = Some(1);
        assert_eq!(curve_points(&c, &refs, &scales).0.len(), 5);
    }

    /// A run of the rise velocity `v` at Δx = `dx` (σ = `sigma`: the reference's
    /// parameter; None: a run the reference does not cover).
    fn bubble_run(dx: f64, sigma: Option<f64>, v: f64) -> RunResult {
        let numerics = match sigma {
            Some(s) => serde_json::json!({ "dx": dx, "sigma": s }),
            None => serde_json::json!({ "dx": dx }),
        };
        let mut summary = crate::output::run_summary::tests::summary(Default::default());
        summary.params = serde_json::json!({ "numerics": numerics });
        summary.t_end = 3.0;
        let measured = super::super::analysis::measured::Measured { metrics: BTreeMap::from([("rise_velocity_max".to_string(), v)]), ..Default::default() };
        let coords = vec![super::super::study::Coord { axis: "numerics.dx".into(), label: format!("{dx}"), value: Some(dx) }];
        RunResult { study: "b".into(), run: format!("dx_{dx}"), profile: Profile::Quick, sets: vec![], coords, summary, measured, code: String::new() }
    }

    /// `of = "error"` fits |value − reference| (0.04, 0.01, 0.0025 about 0.25:
    /// order 2), leaves out the run the reference does not cover and extrapolates
    /// nothing; `of = "limit"` beside it only extrapolates the four values.
    #[test]
    fn an_error_convergence_fits_the_distance_from_the_reference() {
        let text = r#"
[study]
name = "b"
title = "B"
case = "../cases/hysing_bubble.toml"
analysis = "bubble_benchmark"
metrics = ["finished", "rise_velocity_max"]
[profile.quick]
sweep = [{ key = "numerics.dx", values = [0.1, 0.05, 0.025, 0.0125] }]
[profile.standard]
sweep = [{ key = "numerics.dx", values = [0.1] }]
[profile.paper]
sweep = [{ key = "numerics.dx", values = [0.1] }]
[[reference]]
metric = "rise_velocity_max"
file = "r.csv"
x = "sigma"
y = "v"
parameter = "numerics.sigma"
label = "R"
[[convergence]]
metric = "rise_velocity_max"
axis = "numerics.dx"
of = "limit"
[[convergence]]
metric = "rise_velocity_max"
axis = "numerics.dx"
of = "error"
"#;
        let spec = super::super::study_load::parse_study(text, "b.toml").unwrap();
        let study = Study { spec, file: "b.toml".into(), case_path: "b.toml".into() };
        let refs = RefData::from([("r.csv".to_string(), RefTable { header: vec!["sigma".into(), "v".into()], rows: vec![vec![24.5, 0.25]] })]);
        let runs = [bubble_run(0.1, Some(24.5), 0.29), bubble_run(0.05, Some(24.5), 0.24), bubble_run(0.025, Some(24.5), 0.2525), bubble_run(0.0125, None, 0.25)];
        let fits = convergence(&study, &refs, &runs);
        assert_eq!(fits.len(), 2, "one group per block: {fits:?}");
        let (value, error) = (&fits[0], &fits[1]);
        assert_eq!((value.metric.as_str(), error.metric.as_str()), ("rise_velocity_max", "rise_velocity_max_abs_error"));
        assert_eq!(error.quantity, "|rise_velocity_max − reference|");
        assert!(value.ours.is_none(), "a limit has no least-squares order");
        assert!(value.levels.len() == 4 && value.levels.iter().all(|l| l.ratio.is_none() && l.order.is_none()), "nor ratios per level");
        let g = value.grid.expect("a limit is extrapolated");
        // the three finest levels 0.25, 0.2525, 0.24 oscillate
        assert!(g.oscillatory, "{g:?}");
        let rows = summary_rows(&study, Profile::Quick, &refs, &runs, &fits);
        let names: Vec<&str> = rows.iter().map(|r| r.metric.as_str()).filter(|m| m.contains("order") || m.contains("richardson")).collect();
        assert_eq!(names, [
            "richardson_rise_velocity_max",
            "gci_order_rise_velocity_max",
            "level_order_rise_velocity_max_abs_error",
            "level_order_rise_velocity_max_abs_error",
            "observed_order_rise_velocity_max_abs_error",
            "observed_order_rise_velocity_max_abs_error_std_error"
        ]);
        // one row per level with a coarser one, named by its spacing (a quote's selector)
        let level: Vec<(&str, f64)> = rows.iter().filter(|r| r.metric.starts_with("level_order_")).map(|r| (r.params.as_str(), r.value)).collect();
        assert!(level[0].0.starts_with("level numerics.dx=0.025; order of |rise_velocity_max − reference| from numerics.dx=0.05 to 0.025"), "{}", level[0].0);
        assert!(level[1].0.starts_with("level numerics.dx=0.05;"), "{}", level[1].0);
        assert!(level.iter().all(|(_, p)| (p - 2.0).abs() < 1e-9), "{level:?}");
        let fit = error.ours.expect("three errors fit");
        assert_eq!(fit.points, 3, "the run without a reference is left out");
        assert!((fit.order - 2.0).abs() < 1e-9, "order {}", fit.order);
        assert!(error.grid.is_none(), "an error is not extrapolated");
        let per_level: Vec<f64> = error.levels.iter().map(|l| l.value).collect();
        assert_eq!(per_level.len(), 3);
        for (got, want) in per_level.iter().zip([0.0025, 0.01, 0.04]) {
            assert!((got - want).abs() < 1e-12, "finest first, the distance not the signed error: {per_level:?}");
        }
        assert!(error.levels[0].order.is_some_and(|p| (p - 2.0).abs() < 1e-9));
    }
}
