//! Line and point charts as SVG text, with plotters' SVG backend (no fonts needed,
//! byte-identical output for identical input): axis labels with units, a legend,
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
/// Fraction of the data range added on each side of a linear axis.
const PAD: f64 = 0.05;
/// Factor applied on each side of a log axis.
const LOG_PAD: f64 = 1.25;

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
    let mut colour = 0usize;
    for s in &c.series {
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|&(x, y)| usable(x, c.log_x) && usable(y, c.log_y)).collect();
        let col = if s.style == Style::Reference {
            BLACK
        } else {
            colour += 1;
            PALETTE[(colour - 1) % PALETTE.len()]
        };
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + SWATCH, y)], col.stroke_width(2));
        match s.style {
            Style::Line | Style::LinePoints | Style::Reference => {
                let width = if s.style == Style::Reference { 1 } else { 2 };
                ch.draw_series(LineSeries::new(pts.clone(), col.stroke_width(width)))
                    .map_err(io_err)?
                    .label(&s.label)
                    .legend(legend);
                if s.style == Style::LinePoints {
                    ch.draw_series(pts.iter().map(|&p| Circle::new(p, MARKER, col.filled()))).map_err(io_err)?;
                }
                if s.style == Style::Reference {
                    let m = MARKER as i32;
                    ch.draw_series(
                        pts.iter()
                            .map(|&p| EmptyElement::at(p) + Rectangle::new([(-m, -m), (m, m)], col.stroke_width(1))),
                    )
                    .map_err(io_err)?;
                }
            }
            Style::Points => {
                ch.draw_series(pts.iter().map(|&p| Circle::new(p, MARKER, col.filled())))
                    .map_err(io_err)?
                    .label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + SWATCH / 2, y), MARKER, col.filled()));
            }
        }
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", LABEL_FONT))
        .draw()
        .map_err(io_err)?;
    Ok(())
}

/// The chart as an SVG document.
pub fn render_svg(c: &Chart) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(io_err)?;
        let xr = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), c.log_x);
        let yr = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)), c.log_y);
        match (c.log_x, c.log_y) {
            (false, false) => draw(&root, c, xr.0..xr.1, yr.0..yr.1)?,
            (true, false) => draw(&root, c, (xr.0..xr.1).log_scale(), yr.0..yr.1)?,
            (false, true) => draw(&root, c, xr.0..xr.1, (yr.0..yr.1).log_scale())?,
            (true, true) => draw(&root, c, (xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale())?,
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
    fn ranges_pad_and_skip_unusable_values() {
        assert_eq!(range([1.0, 3.0, f64::NAN].into_iter(), false), (0.9, 3.1));
        let (lo, hi) = range([-1.0, 0.0, 2.0, 8.0].into_iter(), true);
        assert!((lo - 2.0 / LOG_PAD).abs() < 1e-12 && (hi - 8.0 * LOG_PAD).abs() < 1e-12);
        assert_eq!(range(std::iter::empty(), false), (0.0, 1.0));
    }
}
