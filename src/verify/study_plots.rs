//! A study's SVG plots, as its `[[plot]]` entries ask: the end-time profile of
//! each run against its reference (pressure vs height against hydrostatic: the
//! paper's Fig. 5), a time series per run with its reference curve, and a metric
//! against a sweep axis with the reference table beside it (Table 1), and particle
//! snapshots at chosen times (Fig. 11).

use super::evaluate::{curve_points, ref_columns, unit_of};
use super::study::{PlotKind, PlotSpec, Zoom};
use super::study_ctx::Ctx;
use crate::error::{Result, SphError};
use crate::report::format::sig_trim;
use crate::report::plot::{render_svg, Chart, Series, Style};
use crate::report::scatter::{phase_colouring, render_scatter, Colouring, Panel, Scatter};

/// Axis labels with units of the case parameters studies sweep.
const AXIS_LABELS: &[(&str, &str)] = &[
    ("numerics.dx", "Δx [m]"),
    ("numerics.chi", "χ [-]"),
    ("numerics.h_factor", "h/Δx [-]"),
    ("numerics.cfl", "Courant number [-]"),
    ("numerics.alpha", "α [-]"),
    ("numerics.xsph", "XSPH ε [-]"),
    ("time.end", "t_end [s]"),
];

/// The label of a sweep axis; unknown keys carry the case file's unit.
pub fn axis_label(axis: &str) -> String {
    AXIS_LABELS
        .iter()
        .find(|(k, _)| *k == axis)
        .map_or_else(|| format!("{axis} [unit of the case file]"), |(_, l)| l.to_string())
}

fn save(c: &Ctx, file: &str, chart: &Chart) -> Result<String> {
    let svg = render_svg(chart).map_err(|e| SphError::io(c.dir.join(file), std::io::Error::other(e)))?;
    c.write(file, &svg)
}

fn profiles(c: &Ctx) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for r in c.runs {
        let Some(p) = &r.measured.profile else { continue };
        let mut series = vec![Series {
            label: p.ref_label.clone(),
            points: p.ref_curve.iter().map(|q| (q[0], q[1])).collect(),
            style: Style::Reference,
        }];
        let mut groups: Vec<&str> = Vec::new();
        for q in &p.points {
            if !groups.contains(&q.group.as_str()) {
                groups.push(&q.group);
            }
        }
        for m in &p.more_refs {
            series.push(Series { label: m.label.clone(), points: m.points.iter().map(|q| (q[0], q[1])).collect(), style: Style::Line });
        }
        for g in groups {
            series.push(Series {
                label: format!("this code, {g}"),
                points: p.points.iter().filter(|q| q.group == g).map(|q| (q.x, q.y)).collect(),
                style: Style::Points,
            });
        }
        let chart = Chart {
            title: format!("{} vs {} at t = {} s, run {}", p.y_name, p.x_name, r.summary.t_end, r.run),
            x_label: p.x_name.clone(),
            y_label: p.y_name.clone(),
            log_x: false,
            log_y: false,
            series,
        };
        let caption = format!(
            "{} vs {} at t = {} s against {}, run {} ({})",
            p.y_name, p.x_name, r.summary.t_end, p.ref_label, r.run, p.selection
        );
        out.push((caption, save(c, &format!("profile_{}.svg", r.run), &chart)?));
    }
    Ok(out)
}

fn profile_overlay(c: &Ctx) -> Result<Vec<(String, String)>> {
    let with: Vec<_> = c.runs.iter().filter_map(|r| r.measured.profile.as_ref().map(|p| (r, p))).collect();
    let Some((first_run, first)) = with.first() else { return Ok(Vec::new()) };
    let mut series = vec![Series {
        label: first.ref_label.clone(),
        points: first.ref_curve.iter().map(|q| (q[0], q[1])).collect(),
        style: Style::Reference,
    }];
    for (r, p) in &with {
        series.push(Series { label: format!("this code, {}", r.run), points: p.points.iter().map(|q| (q.x, q.y)).collect(), style: Style::Points });
    }
    let chart = Chart {
        title: format!("{} vs {} at t = {} s, all runs", first.y_name, first.x_name, first_run.summary.t_end),
        x_label: first.x_name.clone(),
        y_label: first.y_name.clone(),
        log_x: false,
        log_y: false,
        series,
    };
    let caption = format!("{} vs {} at the end time, every run beside {} ({})", first.y_name, first.x_name, first.ref_label, first.selection);
    Ok(vec![(caption, save(c, "profiles_all_runs.svg", &chart)?)])
}

/// Factor from seconds to the plot's time unit (1, or the runs' scale).
fn time_factor(c: &Ctx, spec: &PlotSpec) -> f64 {
    spec.time_scale
        .as_ref()
        .and_then(|s| c.runs.iter().find_map(|r| r.measured.scales.get(s).copied()))
        .unwrap_or(1.0)
}

fn vs_time(c: &Ctx, spec: &PlotSpec, metric: &str) -> Result<Vec<(String, String)>> {
    let unit = unit_of(c.study, metric);
    let k = time_factor(c, spec);
    // a result without the column (e.g. measured before the series existed) is named in the caption, not the legend
    let (with, without): (Vec<_>, Vec<_>) = c.runs.iter().partition(|r| r.measured.series.columns.contains_key(metric));
    let mut series: Vec<Series> = with
        .iter()
        .map(|r| Series {
            label: format!("this code, {}", r.run),
            points: r.measured.series.t.iter().map(|t| t * k).zip(r.measured.series.columns[metric].iter().copied()).collect(),
            style: Style::LinePoints,
        })
        .collect();
    let no_scales = std::collections::BTreeMap::new();
    let scales = c.runs.first().map_or(&no_scales, |r| &r.measured.scales);
    for cr in c.study.spec.curve.iter().filter(|k| k.metric == metric) {
        let (xs, ys) = curve_points(cr, c.refs, scales);
        series.push(Series {
            label: cr.shown_label(),
            points: xs.into_iter().map(|t| t * k).zip(ys).collect(),
            style: Style::Reference,
        });
    }
    let x_label = spec.time_axis_label();
    let chart = Chart {
        title: format!("{metric} vs {}", x_label.split(" [").next().unwrap_or("time")),
        x_label,
        y_label: format!("{metric} [{unit}]"),
        log_x: false,
        log_y: false,
        series,
    };
    let mut caption = format!("{metric} [{unit}] vs time, every run, with its reference curve if the study names one");
    if !without.is_empty() {
        let names: Vec<&str> = without.iter().map(|r| r.run.as_str()).collect();
        caption.push_str(&format!(
            "; {} of {} runs have no {metric} series in their result and are not drawn: {}",
            without.len(),
            c.runs.len(),
            names.join(", ")
        ));
    }
    Ok(vec![(caption, save(c, &format!("{metric}_vs_time.svg"), &chart)?)])
}

fn vs_axis(c: &Ctx, metric: &str, axis: &str, log: bool) -> Result<Vec<(String, String)>> {
    let unit = unit_of(c.study, metric);
    let short = axis.rsplit('.').next().unwrap_or(axis);
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in c.runs {
        let Some(x) = r.coord(axis).and_then(|k| k.value) else { continue };
        let other: Vec<String> = r.coords.iter().filter(|k| k.axis != axis).map(|k| format!("{}={}", k.axis, k.label)).collect();
        let label = format!(
            "this code, t = {} s{}",
            r.summary.t_end,
            if other.is_empty() { String::new() } else { format!(", {}", other.join(", ")) }
        );
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push((x, r.metric(metric))),
            None => groups.push((label, vec![(x, r.metric(metric))])),
        }
    }
    let mut series: Vec<Series> = groups
        .into_iter()
        .map(|(label, mut pts)| {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                label,
                points: pts,
                style: Style::LinePoints,
            }
        })
        .collect();
    for pr in c.study.spec.reference.iter().filter(|r| r.metric == metric && r.parameter == axis) {
        let (xs, ys) = ref_columns(c.refs, &pr.file, &pr.x, &pr.y);
        let mut pts: Vec<(f64, f64)> = xs.into_iter().zip(ys).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at = pr.at_time.map_or(String::new(), |t| format!(", t = {t} s"));
        series.push(Series {
            label: format!("{}{at}", pr.label),
            points: pts,
            style: Style::Reference,
        });
    }
    let scale = if log { "log-log" } else { "linear" };
    let chart = Chart {
        title: format!("{metric} vs {short}"),
        x_label: axis_label(axis),
        y_label: format!("{metric} [{unit}]"),
        log_x: log,
        log_y: log,
        series,
    };
    Ok(vec![(
        format!("{metric} [{unit}] vs {axis} ({scale}), with the reference beside it if the study names one"),
        save(c, &format!("{metric}_vs_{short}.svg"), &chart)?,
    )])
}

/// One picture per run with a panel per requested time (Fig. 11).
fn snapshots(c: &Ctx, index: usize, spec: &PlotSpec) -> Result<Vec<(String, String)>> {
    let field = super::snapshots::field_of(spec);
    let unit_label = spec.time_axis_label();
    let symbol = if spec.time_scale.is_some() { unit_label.split(" [").next().unwrap_or("t").split(" =").next().unwrap_or("t").to_string() } else { "t".to_string() };
    let suffix = if spec.time_scale.is_some() { String::new() } else { " s".to_string() };
    let mut out = Vec::new();
    for r in c.runs {
        let snaps: Vec<_> = r.measured.snapshots.iter().filter(|s| s.plot == index).collect();
        if snaps.is_empty() {
            continue;
        }
        let colouring = if field == "phase" {
            phase_colouring()
        } else {
            let vals = snaps.iter().flat_map(|s| s.points.iter().map(|q| q[2] as f64)).filter(|v| v.is_finite());
            let (min, max) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            Colouring::Ramp { label: super::snapshots::field_label(field).to_string(), min, max }
        };
        let panels = snaps
            .iter()
            .map(|s| Panel {
                caption: format!("{symbol} = {}{suffix} (frame at t = {} s)", sig_trim(s.requested, 4), sig_trim(s.t, 4)),
                points: s.points.clone(),
            })
            .collect();
        let picture = Scatter {
            title: format!("{}: particles coloured by {}, run {}", c.study.name(), super::snapshots::field_label(field), r.run),
            x_label: "x [m]".into(),
            y_label: "z [m]".into(),
            colouring,
            panels,
        };
        let draw = |file: String, s: &Scatter| -> Result<String> {
            let svg = render_scatter(s).map_err(|e| SphError::io(c.dir.join(&file), std::io::Error::other(e)))?;
            c.write(&file, &svg)
        };
        let times = snaps.iter().map(|s| sig_trim(s.requested, 4)).collect::<Vec<_>>().join(", ");
        let caption = format!("Particles coloured by {} at {} = {}{suffix}, run {}", super::snapshots::field_label(field), symbol, times, r.run);
        out.push((caption.clone(), draw(format!("snapshots_{index}_{}.svg", r.run), &picture)?));
        if spec.zoom == Some(Zoom::Air) {
            let air = r.measured.snapshots.iter().filter(|s| s.field == "phase" && snaps.iter().any(|q| q.requested == s.requested));
            if let Some(b) = super::snapshots::air_box(air) {
                let region = format!("x {}–{} m, z {}–{} m", sig_trim(b[0], 3), sig_trim(b[1], 3), sig_trim(b[2], 3), sig_trim(b[3], 3));
                let zoomed = Scatter {
                    title: format!("{}, zoomed on the air ({region})", picture.title),
                    panels: picture.panels.iter().map(|p| Panel { caption: p.caption.clone(), points: super::snapshots::crop(&p.points, b) }).collect(),
                    ..picture
                };
                let file = format!("snapshots_{index}_{}_zoom.svg", r.run);
                out.push((format!("{caption}, zoomed on the air ({region}; the box round its particles at these times, padded by a quarter of its larger side)"), draw(file, &zoomed)?));
            }
        }
    }
    Ok(out)
}

fn one(c: &Ctx, index: usize, p: &PlotSpec) -> Result<Vec<(String, String)>> {
    let metric = p.metric.as_deref().unwrap_or_default();
    match p.kind {
        PlotKind::Profile => profiles(c),
        PlotKind::ProfileOverlay => profile_overlay(c),
        PlotKind::MetricVsTime => vs_time(c, p, metric),
        PlotKind::Snapshots => snapshots(c, index, p),
        PlotKind::MetricVsAxis => vs_axis(c, metric, p.axis.as_deref().unwrap_or_default(), p.log),
    }
}

/// Every plot of the study: (caption, file relative to OUT).
pub fn write_plots(c: &Ctx) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for (k, p) in c.study.spec.plot.iter().enumerate() {
        out.extend(one(c, k, p)?);
    }
    Ok(out)
}
