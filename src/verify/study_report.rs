//! One study's report folder `OUT/STUDY/`: `results.{md,csv}` (the parameters and
//! every metric of every run, with reference, difference and verdict),
//! `paper_vs_code.{md,csv}` (each reference value beside ours and the difference,
//! the reference curves at their points, the observed orders), `convergence.csv`,
//! `series.csv` (time series), `profile_RUN.csv` (end-time profiles) and
//! `timings.csv` (wall time: the only file that differs between identical runs),
//! plus the SVG plots (`study_plots`). Every table states its parameters.

use super::evaluate::{check, close, convergence, curve_metrics, curve_norms_of, curve_points, point_value, ref_columns, summary_rows, unit_of, OrderFit, RefData};
use super::result::RunResult;
use super::scoreboard::{headline, Headline, RunKey};
use super::study::{ConvergenceOf, Study};
use super::study_check::known_metrics;
use super::summary::{param_pairs, SummaryRow};
use super::Profile;
pub use super::study_ctx::Ctx;
use crate::error::{Result, SphError};
use crate::metrics::grid_convergence::Level;
use crate::metrics::curve::interpolate;
use crate::report::format::{csv_num, csv_opt, md_num, md_opt, sig};
use crate::report::table::Table;
use std::fmt::Write;
use std::path::Path;

/// Significant digits in Markdown tables.
pub const MD_DIGITS: usize = 4;

/// What a study's report holds, for the index.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutput {
    pub name: String,
    pub title: String,
    pub description: String,
    pub method: String,
    /// (label, file relative to OUT).
    pub tables: Vec<(String, String)>,
    /// (caption, SVG file relative to OUT).
    pub plots: Vec<(String, String)>,
    pub rows: Vec<SummaryRow>,
    /// (code that ran the simulations, number of runs), in order of first use.
    pub codes: Vec<(String, usize)>,
    /// The scoreboard's headline (`study.headline`, else the convergence metric).
    pub headline: Option<Headline>,
}

fn status_word(r: &RunResult) -> &'static str {
    if r.summary.status == "ok" {
        "ok"
    } else {
        "stopped"
    }
}

/// Sweep coordinates that no parameter column already shows.
fn extra_coords(r: &RunResult) -> Vec<(String, String)> {
    const SHOWN: [&str; 11] = [
        "numerics.dx",
        "numerics.sigma",
        "numerics.curvature_correction",
        "numerics.background_pressure",
        "numerics.chi",
        "numerics.cfl",
        "numerics.alpha",
        "numerics.xsph",
        "numerics.shepard_period",
        "numerics.shepard_form",
        "numerics.h_factor",
    ];
    r.coords
        .iter()
        .filter(|c| !SHOWN.contains(&c.axis.as_str()))
        .map(|c| (format!("sweep {}", c.axis), c.label.clone()))
        .collect()
}

/// What a delay metric measures, for the results page's metric list.
fn delay_about(spec: &super::study::StudyFile, d: &super::study::DelayReference) -> String {
    let Some(k) = spec.curve.iter().find(|k| k.name == d.curve) else { return String::new() };
    let how = if d.relative { ", each divided by its own first value" } else { "" };
    format!(
        "how late `{}` first reaches {}'s value at t = {} s (`{}`, column `{}`{how}): the time it does, linear between frames, minus {} s; NaN when it never does",
        k.metric,
        k.shown_label(),
        d.at,
        k.file,
        k.y,
        d.at
    )
}

/// What a ripple metric measures, for the results page's metric list.
fn ripple_about(r: &super::study::Ripple) -> String {
    format!(
        "frame-to-frame jitter of `{}`: the rms over the frames after t = {} s of each frame's departure from the mean of its two neighbours (half the second difference), in the series' unit; it depends on the frame interval (`time.output_interval`)",
        r.metric, r.after
    )
}

fn results_csv(c: &Ctx) -> Table {
    let metrics = known_metrics(&c.study.spec);
    let first = c.runs.first();
    let mut cols = vec!["run".to_string(), "status".into()];
    cols.extend(first.map(extra_coords).unwrap_or_default().into_iter().map(|p| p.0));
    cols.extend(first.map(|r| param_pairs(&r.summary)).unwrap_or_default().into_iter().map(|p| p.0));
    cols.push("t_end_set [s]".into());
    for m in &metrics {
        let u = unit_of(c.study, m);
        cols.push(format!("{m} [{u}]"));
        if c.study.spec.reference.iter().any(|r| r.metric == *m) {
            cols.push(format!("{m}_reference [{u}]"));
            cols.push(format!("{m}_minus_reference [{u}]"));
        }
    }
    cols.push("bounds_pass".into());
    let mut t = Table::new(cols);
    for r in c.runs {
        let mut row = vec![r.run.clone(), status_word(r).into()];
        row.extend(extra_coords(r).into_iter().map(|p| p.1));
        row.extend(param_pairs(&r.summary).into_iter().map(|p| p.1));
        row.push(csv_opt(r.parameter("time.end")));
        let mut pass = true;
        for m in &metrics {
            let k = check(c.study, c.profile, c.refs, r, m);
            pass &= k.pass;
            row.push(csv_num(k.value));
            if c.study.spec.reference.iter().any(|x| x.metric == *m) {
                row.push(csv_opt(k.reference));
                row.push(csv_opt(k.reference.map(|x| k.value - x)));
            }
        }
        row.push(if pass { "yes" } else { "NO" }.into());
        t.push(row);
    }
    t
}

fn params_md(c: &Ctx) -> Table {
    let first = c.runs.first();
    let mut cols = vec!["run".to_string(), "status".into()];
    cols.extend(first.map(extra_coords).unwrap_or_default().into_iter().map(|p| p.0));
    cols.extend(first.map(|r| param_pairs(&r.summary)).unwrap_or_default().into_iter().map(|p| p.0));
    let mut t = Table::new(cols);
    for r in c.runs {
        let mut row = vec![r.run.clone(), status_word(r).into()];
        row.extend(extra_coords(r).into_iter().map(|p| p.1));
        row.extend(param_pairs(&r.summary).into_iter().map(|p| p.1));
        t.push(row);
    }
    t
}

fn results_md_table(c: &Ctx) -> Table {
    let metrics = known_metrics(&c.study.spec);
    let mut cols = vec!["run".to_string()];
    for m in &metrics {
        let u = unit_of(c.study, m);
        cols.push(format!("{m} [{u}]"));
        if c.study.spec.reference.iter().any(|r| r.metric == *m) {
            cols.push(format!("reference [{u}]"));
            cols.push(format!("ours − reference [{u}]"));
        }
    }
    cols.push("bounds".into());
    let mut t = Table::new(cols);
    for r in c.runs {
        let mut row = vec![r.run.clone()];
        let mut failed = Vec::new();
        for m in &metrics {
            let k = check(c.study, c.profile, c.refs, r, m);
            if !k.pass {
                failed.push(m.clone());
            }
            row.push(md_num(k.value, MD_DIGITS));
            if c.study.spec.reference.iter().any(|x| x.metric == *m) {
                row.push(md_opt(k.reference, MD_DIGITS));
                row.push(md_opt(k.reference.map(|x| k.value - x), MD_DIGITS));
            }
        }
        row.push(if failed.is_empty() {
            "all hold".into()
        } else {
            format!("**FAIL**: {}", failed.join(", "))
        });
        t.push(row);
    }
    t
}

fn bounds_text(c: &Ctx) -> String {
    let mut s = String::new();
    for b in &c.study.spec.bound {
        let profiles = b
            .profiles
            .as_ref()
            .map_or("every profile".to_string(), |v| v.iter().map(|p| p.name()).collect::<Vec<_>>().join(", "));
        let applies = if b.applies(c.profile) { "" } else { " — not applied in this profile" };
        let only = b.variants.as_ref().map_or(String::new(), |v| format!(", runs {} only", v.join(" + ")));
        let _ = writeln!(s, "- `{}` {} {} × {} ({profiles}{only}){applies}", b.metric, b.op.symbol(), b.value, b.times);
    }
    s
}

fn orders_md(orders: &[OrderFit]) -> String {
    let mut s = String::new();
    // fits with at most one usable run and nothing else to state, counted per quantity
    let empty = |o: &OrderFit| o.levels.len() < 2 && o.reference.is_none();
    let mut counted: Vec<(&str, &str, usize)> = Vec::new();
    for o in orders.iter().filter(|o| empty(o)) {
        match counted.iter_mut().find(|(q, a, _)| *q == o.quantity && *a == o.axis) {
            Some((_, _, n)) => *n += 1,
            None => counted.push((&o.quantity, &o.axis, 1)),
        }
    }
    for (q, a, n) in counted {
        let _ = writeln!(s, "- `{q}` along `{a}`: nothing to fit in {n} group{} (one usable run or none in each).", if n == 1 { "" } else { "s" });
    }
    for o in orders.iter().filter(|o| !empty(o)) {
        let group = o.at_group();
        if o.of == ConvergenceOf::Limit {
            let ext = o.grid.map_or("not computable (fewer than three levels, or equal values)".to_string(), |g| {
                let osc = if g.oscillatory { "; the values oscillate, so it is not reliable" } else { "" };
                format!("{} (apparent order {}, GCI of the finest level {}{osc})", sig(g.extrapolated, 4), sig(g.order, 3), sig(g.gci_fine, 2))
            });
            let _ = writeln!(s, "- Richardson extrapolation of `{}` along `{}`{group} from its three finest levels (Celik et al. 2008): {ext}.", o.quantity, o.axis);
        } else {
            let ours = o.ours.map_or("not computable (fewer than two usable runs)".to_string(), |f| {
                let se = match (f.std_error.is_finite(), f.ci95) {
                    (true, Some([lo, hi])) => format!(" ± {} (95 % CI [{}, {}], Student t, {} dof)", sig(f.std_error, 3), sig(lo, 3), sig(hi, 3), f.points - 2),
                    (true, None) => format!(" ± {}", sig(f.std_error, 3)),
                    _ => " (standard error and 95 % CI not determined from two points)".into(),
                };
                format!("{}{se} over {} runs", sig(f.order, 3), f.points)
            });
            let _ = writeln!(s, "- Observed order of `{}` along `{}`{group}: {ours}.", o.quantity, o.axis);
        }
        if o.levels.len() >= 2 {
            let _ = writeln!(s, "  {}", levels_md(&o.axis, &o.levels));
        }
        if let Some((label, f)) = &o.reference {
            let _ = writeln!(
                s,
                "  The reference ({label}), fitted the same way over its {} rows: {} ± {}{}.",
                f.points,
                sig(f.order, 3),
                sig(f.std_error, 3),
                f.ci95.map_or(String::new(), |[lo, hi]| format!(" (95 % CI [{}, {}])", sig(lo, 3), sig(hi, 3)))
            );
        }
    }
    s
}

/// A sweep's levels in one line, finest first (deal.II's table: value, then the
/// ratio to the next coarser level and the order it gives, where the fit has them).
fn levels_md(axis: &str, levels: &[Level]) -> String {
    let join = |f: &dyn Fn(&Level) -> Option<String>| levels.iter().filter_map(f).collect::<Vec<_>>().join(" / ");
    let mut line = format!("Per level, finest first (`{axis}` = {}): {}", join(&|l| Some(sig(l.h, 3))), join(&|l| Some(sig(l.value, 3))));
    if levels.iter().any(|l| l.ratio.is_some()) {
        let order = join(&|l| l.ratio.map(|_| l.order.map_or("–".into(), |p| sig(p, 3))));
        line += &format!("; ratio to the next coarser {}; order {order}", join(&|l| l.ratio.map(|r| sig(r, 3))));
    }
    line + "."
}

fn write_results(c: &Ctx, orders: &[OrderFit]) -> Result<Vec<(String, String)>> {
    let spec = &c.study.spec;
    let kind = spec.study.analysis;
    let mut md = String::new();
    let _ = writeln!(md, "# {} — results\n", spec.study.title);
    if !spec.study.description.is_empty() {
        let _ = writeln!(md, "{}\n", spec.study.description);
    }
    let _ = writeln!(md, "{}\n\nMethod: {}\n", c.params_line(), kind.method());
    let _ = writeln!(md, "## Parameters of each run\n\n{}", params_md(c).to_markdown());
    let _ = writeln!(
        md,
        "## Results ({MD_DIGITS} significant digits; full precision in `results.csv`)\n\n{}",
        results_md_table(c).to_markdown()
    );
    for r in c.runs.iter().filter(|r| r.summary.status != "ok") {
        let _ = writeln!(md, "- Run `{}` stopped at t = {} s: {}", r.run, r.summary.t_end, r.summary.status);
    }
    let _ = writeln!(
        md,
        "\n## Bounds\n\n{}",
        if spec.bound.is_empty() {
            "None: this study reports, it does not check.\n".into()
        } else {
            bounds_text(c)
        }
    );
    if !orders.is_empty() {
        let _ = writeln!(md, "## Observed order\n\n{}", orders_md(orders));
    }
    let _ = writeln!(md, "## Metrics\n");
    for m in known_metrics(spec) {
        let derived = spec.delay.iter().find(|d| d.name == m).map(|d| delay_about(spec, d)).or_else(|| spec.ripple.iter().find(|r| r.name == m).map(ripple_about));
        let about = kind.metrics().iter().find(|x| x.name == m).map(|x| x.about.to_string()).or(derived).unwrap_or_else(
            || {
                spec.curve.iter().find(|k| m.starts_with(&format!("{}_", k.name))).map_or(String::new(), |k| {
                    format!(
                        "{} norm of `{}` against {} (`{}`, column `{}`), at the reference's points inside the run's time span",
                        m.rsplit('_').next().unwrap_or(""),
                        k.metric,
                        k.shown_label(),
                        k.file,
                        k.y
                    )
                })
            },
        );
        let _ = writeln!(md, "- `{m}` [{}]: {about}", unit_of(c.study, &m));
    }
    Ok(vec![
        ("results (Markdown)".into(), c.write("results.md", &md)?),
        ("results (CSV)".into(), c.write("results.csv", &results_csv(c).to_csv())?),
    ])
}

/// Columns of `paper_vs_code` holding numbers (reference, ours, difference).
const VALUE_COLUMNS: std::ops::Range<usize> = 5..8;

fn paper_vs_code_table(c: &Ctx, orders: &[OrderFit]) -> Table {
    let mut t = Table::new(
        [
            "quantity",
            "reference",
            "where",
            "run",
            "unit",
            "reference value",
            "this code",
            "this code − reference",
            "note",
        ]
        .map(String::from)
        .to_vec(),
    );
    for pr in &c.study.spec.reference {
        let unit = unit_of(c.study, &pr.metric);
        let (xs, ys) = ref_columns(c.refs, &pr.file, &pr.x, &pr.y);
        let at = pr.at_time.map_or(String::new(), |t| format!(", t = {t} s"));
        for (x, y) in xs.iter().zip(&ys) {
            let place = format!("{} = {x}{at}", pr.parameter);
            let matching: Vec<&RunResult> = c
                .runs
                .iter()
                .filter(|r| point_value(pr, c.refs, r).is_some() && r.parameter(&pr.parameter).is_some_and(|p| close(p, *x)))
                .collect();
            if matching.is_empty() {
                t.push(vec![
                    pr.metric.clone(),
                    pr.label.clone(),
                    place.clone(),
                    String::new(),
                    unit.clone(),
                    csv_num(*y),
                    String::new(),
                    String::new(),
                    format!("no run of the `{}` profile at this point", c.profile.name()),
                ]);
            }
            for r in matching {
                let v = r.metric(&pr.metric);
                t.push(vec![
                    pr.metric.clone(),
                    pr.label.clone(),
                    place.clone(),
                    r.run.clone(),
                    unit.clone(),
                    csv_num(*y),
                    csv_num(v),
                    csv_num(v - y),
                    String::new(),
                ]);
            }
        }
    }
    for cr in &c.study.spec.curve {
        let unit = unit_of(c.study, &cr.metric);
        for r in c.runs.iter().filter(|r| cr.applies_to(&r.coords)) {
            let (xs, ys) = curve_points(cr, c.refs, &r.measured.scales);
            let col = r.measured.series.columns.get(&cr.metric).cloned().unwrap_or_default();
            for (x, y) in xs.iter().zip(&ys) {
                let ours = if *x < 0.0 { None } else { interpolate(&r.measured.series.t, &col, *x) };
                let note = if *x < 0.0 {
                    format!("before t = 0 once shifted by {:+} in {}", cr.x_shift, cr.x)
                } else if ours.is_none() {
                    format!("outside the run's time span (0–{} s)", r.summary.t_end)
                } else {
                    String::new()
                };
                t.push(vec![
                    cr.metric.clone(),
                    cr.shown_label(),
                    format!("t = {x} s"),
                    r.run.clone(),
                    unit.clone(),
                    csv_num(*y),
                    csv_opt(ours),
                    csv_opt(ours.map(|o| o - y)),
                    note,
                ]);
            }
            let n = curve_norms_of(cr, c.refs, &r.measured.scales, &r.measured.series.t, &col);
            for (name, v) in curve_metrics(cr, c.refs, r) {
                let note = n.map_or("no reference point in the run's time span".to_string(), |n| {
                    format!(
                        "norm of (this code − reference) over {} reference point(s) in the run's time span, {} outside",
                        n.points, n.skipped
                    )
                });
                t.push(vec![
                    name,
                    cr.shown_label(),
                    "reference curve".into(),
                    r.run.clone(),
                    unit.clone(),
                    String::new(),
                    csv_num(v),
                    String::new(),
                    note,
                ]);
            }
        }
    }
    for o in orders.iter().filter(|o| o.of != ConvergenceOf::Limit) {
        let (label, reference) = o.reference.as_ref().map_or((String::new(), None), |(l, f)| (l.clone(), Some(f.order)));
        let ours = o.ours.map(|f| f.order);
        let where_ = format!(
            "{} sweep{}",
            o.axis,
            o.at_group()
        );
        t.push(vec![
            format!("observed order of {}", o.quantity),
            label,
            where_,
            "all".into(),
            "-".into(),
            csv_opt(reference),
            csv_opt(ours),
            csv_opt(ours.zip(reference).map(|(a, b)| a - b)),
            "least-squares slope of log error vs log Δx; standard errors in convergence.csv".into(),
        ]);
    }
    t
}

fn write_paper_vs_code(c: &Ctx, orders: &[OrderFit]) -> Result<Vec<(String, String)>> {
    let t = paper_vs_code_table(c, orders);
    let mut md = String::new();
    let _ = writeln!(md, "# {} — paper vs this code\n\n{}\n", c.study.spec.study.title, c.params_line());
    if t.rows.is_empty() {
        md.push_str("This study names no reference.\n");
    } else {
        let _ = writeln!(
            md,
            "Differences are this code minus the reference. Reference values are read from `reference_data/`.\n"
        );
        let mut shown = t.clone();
        for row in &mut shown.rows {
            for cell in &mut row[VALUE_COLUMNS] {
                if let Ok(v) = cell.parse::<f64>() {
                    *cell = sig(v, MD_DIGITS);
                } else if cell.is_empty() {
                    *cell = "–".into();
                }
            }
        }
        md.push_str(&shown.to_markdown());
    }
    let mut csv = t;
    for col in &mut csv.columns[VALUE_COLUMNS] {
        *col = format!("{col} [unit column]");
    }
    Ok(vec![
        ("paper vs this code (Markdown)".into(), c.write("paper_vs_code.md", &md)?),
        ("paper vs this code (CSV)".into(), c.write("paper_vs_code.csv", &csv.to_csv())?),
    ])
}

fn write_convergence(c: &Ctx, orders: &[OrderFit]) -> Result<Vec<(String, String)>> {
    if orders.is_empty() {
        return Ok(vec![]);
    }
    let mut t = Table::new(
        ["source", "metric", "axis", "group", "points", "order [-]", "std_error [-]", "ci95_low [-]", "ci95_high [-]", "log_constant [-]"]
            .map(String::from)
            .to_vec(),
    );
    // a limit has no least-squares order: its Richardson extrapolation is in the levels' table
    for o in orders.iter().filter(|o| o.of != ConvergenceOf::Limit) {
        let mut push = |source: String, f: Option<crate::metrics::convergence::ObservedOrder>| {
            t.push(vec![
                source,
                o.metric.clone(),
                o.axis.clone(),
                o.group.clone(),
                f.map_or("0".into(), |f| f.points.to_string()),
                csv_opt(f.map(|f| f.order)),
                csv_opt(f.map(|f| f.std_error)),
                csv_opt(f.and_then(|f| f.ci95).map(|c| c[0])),
                csv_opt(f.and_then(|f| f.ci95).map(|c| c[1])),
                csv_opt(f.map(|f| f.log_constant)),
            ]);
        };
        push("this code".into(), o.ours);
        if let Some((label, f)) = &o.reference {
            push(label.clone(), Some(*f));
        }
    }
    let mut files = vec![("observed order (CSV)".into(), c.write("convergence.csv", &t.to_csv())?)];
    if orders.iter().any(|o| o.levels.len() >= 2) {
        files.push(("convergence table per level, Richardson extrapolation and GCI (CSV)".into(), c.write("convergence_levels.csv", &levels_table(orders).to_csv())?));
    }
    Ok(files)
}

/// deal.II-style rows (value, ratio and order per level, finest first) and, for
/// ≥ 3 levels, the three finest levels' Richardson extrapolation and GCI.
fn levels_table(orders: &[OrderFit]) -> Table {
    let mut t = Table::new(
        ["metric", "axis", "group", "level", "h", "value", "ratio [-]", "order [-]", "gci_order [-]", "richardson", "gci_fine [-]", "oscillatory"].map(String::from).to_vec(),
    );
    for o in orders {
        for (k, l) in o.levels.iter().enumerate() {
            let g = o.grid.filter(|_| k == 0);
            t.push(vec![
                o.metric.clone(),
                o.axis.clone(),
                o.group.clone(),
                k.to_string(),
                csv_num(l.h),
                csv_num(l.value),
                csv_opt(l.ratio),
                csv_opt(l.order),
                csv_opt(g.map(|g| g.order)),
                csv_opt(g.map(|g| g.extrapolated)),
                csv_opt(g.map(|g| g.gci_fine)),
                g.map_or(String::new(), |g| g.oscillatory.to_string()),
            ]);
        }
    }
    t
}

fn write_series(c: &Ctx) -> Result<Vec<(String, String)>> {
    let kind = c.study.spec.study.analysis;
    let mut cols = vec!["run".to_string(), "dx [m]".into(), "chi [-]".into(), "t [s]".into()];
    cols.extend(kind.series().iter().map(|m| format!("{} [{}]", m.name, m.unit)));
    let mut t = Table::new(cols);
    for r in c.runs {
        for (k, time) in r.measured.series.t.iter().enumerate() {
            let mut row = vec![
                r.run.clone(),
                format!("{}", r.summary.solver.dx),
                format!("{}", r.summary.solver.chi),
                csv_num(*time),
            ];
            row.extend(kind.series().iter().map(|m| {
                r.measured
                    .series
                    .columns
                    .get(m.name)
                    .and_then(|v| v.get(k))
                    .map_or(String::new(), |v| csv_num(*v))
            }));
            t.push(row);
        }
    }
    Ok(vec![("time series (CSV)".into(), c.write("series.csv", &t.to_csv())?)])
}

fn write_profiles(c: &Ctx) -> Result<Vec<(String, String)>> {
    let mut files = Vec::new();
    for r in c.runs {
        let Some(p) = &r.measured.profile else { continue };
        let mut t = Table::new(vec![p.x_name.clone(), p.y_name.clone(), p.ref_name.clone(), "group".into()]);
        for q in &p.points {
            t.push(vec![csv_num(q.x), csv_num(q.y), csv_num(q.y_ref), q.group.clone()]);
        }
        files.push((
            format!("end-time profile, run {} (CSV)", r.run),
            c.write(&format!("profile_{}.csv", r.run), &t.to_csv())?,
        ));
    }
    Ok(files)
}

fn write_timings(c: &Ctx) -> Result<Vec<(String, String)>> {
    let mut t = Table::new(
        [
            "run",
            "status",
            "steps",
            "dt_min [s]",
            "dt_max [s]",
            "wall_s [s]",
            "threads",
            "cpu_s [s]",
            "particle_steps_per_s [1/s]",
            "particles_water",
            "particles_air",
            "particles_wall",
            "neighbours_mean [-]",
            "code",
            "message",
        ]
        .map(String::from)
        .to_vec(),
    );
    for r in c.runs {
        let s = &r.summary;
        let count = |k: &str| s.particles.get(k).map_or(String::new(), |v| v.to_string());
        t.push(vec![
            r.run.clone(),
            status_word(r).into(),
            s.steps.to_string(),
            csv_num(s.dt_min),
            csv_num(s.dt_max),
            csv_num(s.wall_s),
            s.threads.to_string(),
            s.cpu_s.map_or(String::new(), csv_num),
            csv_num(s.particle_steps_per_s),
            count("water"),
            count("air"),
            count("wall"),
            csv_num(s.neighbours_mean),
            r.code.clone(),
            s.status.clone(),
        ]);
    }
    Ok(vec![(
        "run statistics, wall and CPU time (CSV; the times vary between machines; CPU time: the run's threads' own, absent for runs made before it was recorded)".into(),
        c.write("timings.csv", &t.to_csv())?,
    )])
}

fn codes(runs: &[RunResult]) -> Vec<(String, usize)> {
    let mut v: Vec<(String, usize)> = Vec::new();
    for r in runs {
        match v.iter_mut().find(|(c, _)| *c == r.code) {
            Some((_, n)) => *n += 1,
            None => v.push((r.code.clone(), 1)),
        }
    }
    v
}

/// Write a study's folder; returns what the index links and the summary rows.
pub fn write_study(study: &Study, profile: Profile, refs: &RefData, runs: &[RunResult], out: &Path) -> Result<StudyOutput> {
    let dir = out.join(study.name());
    std::fs::create_dir_all(&dir).map_err(|e| SphError::io(&dir, e))?;
    let c = Ctx {
        study,
        profile,
        refs,
        runs,
        dir: &dir,
    };
    let orders = convergence(study, refs, runs);
    let mut tables = write_results(&c, &orders)?;
    tables.extend(write_paper_vs_code(&c, &orders)?);
    tables.extend(write_convergence(&c, &orders)?);
    tables.extend(write_series(&c)?);
    tables.extend(write_profiles(&c)?);
    tables.extend(write_timings(&c)?);
    let plots = super::study_plots::write_plots(&c)?;
    let rows = summary_rows(study, profile, refs, runs, &orders);
    let metric = study.spec.study.headline.as_deref().or(study.spec.convergence.first().map(|c| c.metric.as_str()));
    let keys: Vec<RunKey> = runs.iter().map(RunKey::of).collect();
    Ok(StudyOutput {
        name: study.name().into(),
        title: study.spec.study.title.clone(),
        description: study.spec.study.description.clone(),
        method: study.spec.study.analysis.method().into(),
        tables,
        plots,
        headline: metric.and_then(|m| headline(m, &keys, &rows)),
        rows,
        codes: codes(runs),
    })
}
