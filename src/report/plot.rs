//! Line and point charts as SVG text, with plotters' SVG backend (no fonts needed,
//! byte-identical output for identical input): axis labels with units, a legend
//! below the chart (one row per series, so it never hides a curve),
//! linear or logarithmic axes. Non-finite points (and non-positive ones on a log
//! axis) are left out.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Picture size [px].
pub const WIDTH: u32 = 760;
pub const HEIGHT: u32 = 520;
/// Margin around the plot and label areas [px].
const MARGIN: u32 = 12;
const X_LABEL_AREA: u32 = 48;
const Y_LABEL_AREA: u32 = 72;
const TITLE_FONT: u32 = 18;
const LABEL_FONT: u32 = 15;
/// Tick labels on a log axis (more overlap).
const LOG_TICKS: usize = 12;
const LIN_TICKS: usize = 8;
/// Minor grid lines between two labelled ones.
const LIGHT_LINES: usize = 4;
/// Marker radius [px] and legend swatch length [px].
const MARKER: u32 = 3;
const SWATCH: i32 = 18;
/// The legend sits below the chart (it never hides a curve): one row per
/// series [px], and the gap between swatch and text [px].
const LEGEND_ROW: u32 = 20;
const LEGEND_GAP: i32 = 8;
/// Fraction of the data range added on each side of a linear axis.
const PAD: f64 = 0.05;
/// Factor applied on each side of a log axis.
const LOG_PAD: f64 = 1.25;
/// A log axis spanning fewer decades than this labels 1-2-5 ticks, not only the
/// powers of ten (a convergence sweep over Δx = 0.01…0.0025 m spans 0.6 decade).
const DENSE_DECADES: f64 = 2.0;
const DENSE_MANTISSAS: [u32; 3] = [1, 2, 5];
/// Light grid lines at every mantissa only over this many decades or fewer.
const LIGHT_DECADES: f64 = 10.0;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Points,
    LinePoints,
    /// A dashed-look reference: thin line with square markers.
    Reference,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    /// With units: "Δx [m]".
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Colours of our series, in order; references are drawn in black.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn usable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// (min, max) of the usable values, padded; (0, 1) or (0.1, 10) when there are none.
fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|&v| usable(v, log))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (lo, hi) = if lo == hi { (lo / 2.0, hi * 2.0) } else { (lo, hi) };
        (lo / LOG_PAD, hi * LOG_PAD)
    } else {
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - PAD * span, hi + PAD * span)
    }
}

/// Labelled and light tick values of a log axis over [lo, hi] (0 < lo < hi):
/// the powers of ten; over fewer than `DENSE_DECADES` decades the 1-2-5 values
/// (every integer mantissa if fewer than two of those fall inside); at most
/// `LOG_TICKS` labels (every n-th power over a very wide range). Each value is
/// the double nearest its decimal (`5e-3`), so its label prints short.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let decades = (hi / lo).log10();
    let pick = |ms: &[u32]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| ms.iter().map(move |&m| format!("{m}e{k}").parse::<f64>().unwrap_or(f64::NAN)))
            .filter(|v| *v >= lo && *v <= hi)
            .collect()
    };
    let every: Vec<u32> = (1..=9).collect();
    let mut bold = if decades >= DENSE_DECADES {
        pick(&[1])
    } else {
        let b = pick(&DENSE_MANTISSAS);
        if b.len() >= 2 { b } else { pick(&every) }
    };
    if bold.len() > LOG_TICKS {
        let step = bold.len().div_ceil(LOG_TICKS);
        bold = bold.into_iter().step_by(step).collect();
    }
    let light = if decades <= LIGHT_DECADES { pick(&every).into_iter().filter(|v| !bold.contains(v)).collect() } else { Vec::new() };
    (bold, light)
}

/// Outline of the k-th reference's marker around its point [px offsets]: square,
/// triangle, diamond in turn, so that black references stay distinguishable.
fn reference_marker(k: usize) -> Vec<(i32, i32)> {
    let m = MARKER as i32;
    let n = m + 1;
    match k % 3 {
        0 => vec![(-m, -m), (m, -m), (m, m), (-m, m), (-m, -m)],
        1 => vec![(0, -n), (n, m), (-n, m), (0, -n)],
        _ => vec![(0, -n), (n, 0), (0, n), (-n, 0), (0, -n)],
    }
}

/// Index of each reference among the references (its marker), None for ours.
fn reference_index(series: &[Series]) -> Vec<Option<usize>> {
    let mut k = 0usize;
    series
        .iter()
        .map(|s| {
            (s.style == Style::Reference).then(|| {
                k += 1;
                k - 1
            })
        })
        .collect()
}

/// Colour of each series: our series take the palette in order, references black.
fn colours(series: &[Series]) -> Vec<RGBColor> {
    let mut k = 0usize;
    series
        .iter()
        .map(|s| {
            if s.style == Style::Reference {
                BLACK
            } else {
                k += 1;
                PALETTE[(k - 1) % PALETTE.len()]
            }
        })
        .collect()
}

/// The legend in its own area below the chart: a swatch drawn as the series is
/// (line, points, or reference line with its marker) and the label, a row each.
fn draw_legend(area: &DrawingArea<SVGBackend, plotters::coord::Shift>, c: &Chart) -> Result<(), String> {
    let x0 = (MARGIN + Y_LABEL_AREA) as i32;
    let refs = reference_index(&c.series);
    let text = TextStyle::from(("sans-serif", LABEL_FONT).into_font()).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    ));
    for ((k, s), col) in c.series.iter().enumerate().zip(colours(&c.series)) {
        let y = (k as u32 * LEGEND_ROW + LEGEND_ROW / 2) as i32;
        match s.style {
            Style::Points => area.draw(&Circle::new((x0 + SWATCH / 2, y), MARKER, col.filled())),
            Style::Reference => {
                area.draw(&PathElement::new(vec![(x0, y), (x0 + SWATCH, y)], col.stroke_width(1))).map_err(io_err)?;
                let marker = reference_marker(refs[k].unwrap_or(0));
                area.draw(&(EmptyElement::at((x0 + SWATCH / 2, y)) + PathElement::new(marker, col.stroke_width(1))))
            }
            Style::Line | Style::LinePoints => area.draw(&PathElement::new(vec![(x0, y), (x0 + SWATCH, y)], col.stroke_width(2))),
        }
        .map_err(io_err)?;
        area.draw(&Text::new(s.label.clone(), (x0 + SWATCH + LEGEND_GAP, y), text.clone())).map_err(io_err)?;
    }
    Ok(())
}

fn io_err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

fn draw<XS, YS>(root: &DrawingArea<SVGBackend, plotters::coord::Shift>, c: &Chart, xs: XS, ys: YS) -> Result<(), String>
where
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
    YS::CoordDescType: ValueFormatter<f64>,
{
    let mut ch = ChartBuilder::on(root)
        .caption(&c.title, ("sans-serif", TITLE_FONT))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(xs, ys)
        .map_err(io_err)?;
    ch.configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .x_labels(if c.log_x { LOG_TICKS } else { LIN_TICKS })
        .y_labels(if c.log_y { LOG_TICKS } else { LIN_TICKS })
        .label_style(("sans-serif", LABEL_FONT))
        .max_light_lines(LIGHT_LINES)
        .draw()
        .map_err(io_err)?;
    for ((s, col), r) in c.series.iter().zip(colours(&c.series)).zip(reference_index(&c.series)) {
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|&(x, y)| usable(x, c.log_x) && usable(y, c.log_y)).collect();
        match s.style {
            Style::Line | Style::LinePoints | Style::Reference => {
                let width = if s.style == Style::Reference { 1 } else { 2 };
                ch.draw_series(LineSeries::new(pts.clone(), col.stroke_width(width))).map_err(io_err)?;
                if s.style == Style::LinePoints {
                    ch.draw_series(pts.iter().map(|&p| Circle::new(p, MARKER, col.filled()))).map_err(io_err)?;
                }
                if let Some(r) = r {
                    let marker = reference_marker(r);
                    ch.draw_series(pts.iter().map(|&p| EmptyElement::at(p) + PathElement::new(marker.clone(), col.stroke_width(1))))
                        .map_err(io_err)?;
                }
            }
            Style::Points => {
                ch.draw_series(pts.iter().map(|&p| Circle::new(p, MARKER, col.filled()))).map_err(io_err)?;
            }
        }
    }
    Ok(())
}

/// The chart as an SVG document.
pub fn render_svg(c: &Chart) -> Result<String, String> {
    let mut svg = String::new();
    {
        let legend_h = if c.series.is_empty() { 0 } else { c.series.len() as u32 * LEGEND_ROW + MARGIN };
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT + legend_h)).into_drawing_area();
        root.fill(&WHITE).map_err(io_err)?;
        let (plot_area, legend_area) = root.split_vertically(HEIGHT);
        draw_legend(&legend_area, c)?;
        let root = plot_area;
        let xr = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), c.log_x);
        let yr = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), c.log_y);
        let log_axis = |r: (f64, f64)| {
            let (bold, light) = log_ticks(r.0, r.1);
            (r.0..r.1).log_scale().with_key_points(bold).with_light_points(light)
        };
        match (c.log_x, c.log_y) {
            (false, false) => draw(&root, c, xr.0..xr.1, yr.0..yr.1)?,
            (true, false) => draw(&root, c, log_axis(xr), yr.0..yr.1)?,
            (false, true) => draw(&root, c, xr.0..xr.1, log_axis(yr))?,
            (true, true) => draw(&root, c, log_axis(xr), log_axis(yr))?,
        }
        root.present().map_err(io_err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    fn chart(log: bool) -> Chart {
        Chart {
            title: "mean error vs Δx".into(),
            x_label: "Δx [m]".into(),
            y_label: "error [%]".into(),
            log_x: log,
            log_y: log,
            series: vec![
                Series {
                    label: "this code".into(),
                    points: vec![(0.05, 9.7), (0.04, 8.1), (0.03, f64::NAN)],
                    style: Style::LinePoints,
                },
                Series {
                    label: "paper".into(),
                    points: vec![(0.03, 1.6), (0.02, 1.51)],
                    style: Style::Reference,
                },
                Series {
                    label: "particles".into(),
                    points: vec![(0.01, 2.0), (0.02, -1.0)],
                    style: Style::Points,
                },
            ],
        }
    }
    #[test]
    fn svg_has_labels_and_legend_and_is_deterministic() {
        for log in [false, true] {
            let a = render_svg(&chart(log)).unwrap();
            assert!(a.starts_with("<svg"));
            for text in ["Δx [m]", "error [%]", "this code", "paper", "particles", "mean error vs Δx"] {
                assert!(a.contains(text), "{text} missing (log {log})");
            }
            assert_eq!(a, render_svg(&chart(log)).unwrap());
        }
        let empty = Chart { series: vec![], ..chart(true) };
        assert!(render_svg(&empty).unwrap().contains("<svg"));
    }
    #[test]
    fn references_take_distinct_markers_and_the_legend_sits_below() {
        let c = chart(false);
        assert_eq!(reference_index(&c.series), vec![None, Some(0), None]);
        assert_eq!(colours(&c.series)[1], BLACK);
        let (a, b, d) = (reference_marker(0), reference_marker(1), reference_marker(2));
        assert!(a != b && b != d && a != d);
        assert_eq!(reference_marker(3), a);
        let svg = render_svg(&c).unwrap();
        let height = HEIGHT + c.series.len() as u32 * LEGEND_ROW + MARGIN;
        assert!(svg.contains(&format!("height=\"{height}\"")), "the picture grows by the legend's rows");
    }

    #[test]
    fn log_ticks_label_short_ranges_densely() {
        // a convergence sweep: 0.6 decade gets 1-2-5 labels, not one power of ten
        let (bold, light) = log_ticks(0.0025 / LOG_PAD, 0.01 * LOG_PAD);
        assert_eq!(bold, vec![0.002, 0.005, 0.01]);
        assert!(light.contains(&0.003) && light.contains(&0.008) && !light.contains(&0.005));
        assert_eq!(format!("{:?}", bold[1]), "0.005", "labels print short");
        // under one 1-2-5 step: every mantissa
        assert_eq!(log_ticks(2.1, 4.9).0, vec![3.0, 4.0]);
        // wide: the powers of ten only, at most LOG_TICKS of them
        assert_eq!(log_ticks(1e-4, 1e3).0, vec![1e-4, 1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3]);
        assert!(log_ticks(1e-100, 1e100).0.len() <= LOG_TICKS);
        assert!(log_ticks(1e-100, 1e100).1.is_empty());
        assert_eq!(log_ticks(0.0, 1.0), (vec![], vec![]));
    }

    #[test]
    fn ranges_pad_and_skip_unusable_values() {
        assert_eq!(range([1.0, 3.0, f64::NAN].into_iter(), false), (0.9, 3.1));
        let (lo, hi) = range([-1.0, 0.0, 2.0, 8.0].into_iter(), true);
        assert!((lo - 2.0 / LOG_PAD).abs() < 1e-12 && (hi - 8.0 * LOG_PAD).abs() < 1e-12);
        assert_eq!(range(std::iter::empty(), false), (0.0, 1.0));
    }
}
