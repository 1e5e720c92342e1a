//! Particle scatter pictures as SVG (plotters' SVG backend, no fonts needed,
//! byte-identical for identical input): one panel per time in a grid, the same
//! x–z window and equal axis scales in every panel, each particle a small dot
//! coloured by its phase or by a continuous field on a fixed colour ramp. A panel
//! of more than `RASTER_ABOVE` particles has its dots painted into one embedded
//! PNG (`report::raster`) at `RASTER_SCALE` pixels per SVG pixel instead.

use super::raster::Raster;
use plotters::prelude::*;

/// Panel width [px]; its height follows the data's aspect ratio.
pub const PANEL_WIDTH: u32 = 460;
/// Panels per row.
pub const COLUMNS: usize = 2;
/// Dot radius as a fraction of the mean particle spacing on screen, and its range [px].
const DOT_FRACTION: f64 = 0.4;
const DOT_MIN: f64 = 1.0;
const DOT_MAX: f64 = 6.0;
const MARGIN: u32 = 8;
const X_LABEL_AREA: u32 = 40;
const Y_LABEL_AREA: u32 = 56;
const CAPTION_FONT: u32 = 15;
const LABEL_FONT: u32 = 12;
const TICKS: usize = 6;
/// Height of the picture's title band and legend band [px].
const TITLE_BAND: u32 = 30;
const LEGEND_BAND: u32 = 26;
/// Fraction of the window added on each side.
const PAD: f64 = 0.02;
/// Tallest panel relative to its width (very tall windows are clipped to this).
const MAX_ASPECT: f64 = 2.5;
/// Particles in a panel above which its dots become one raster (one SVG circle
/// is ~80 bytes: 5 000 dots are ~0.4 MB).
pub const RASTER_ABOVE: usize = 5_000;
/// Raster pixels per SVG pixel, each way (sharp on a 2× display and at 200 % zoom).
pub const RASTER_SCALE: u32 = 2;
/// Raster pixels added to a dot's radius: the raster has no antialiasing, so a
/// pixel a circle would shade about half is painted (without it, the slivers
/// between dots at ~1.6 px spacing show as a white moiré).
const RASTER_COVER: f64 = 0.5;

/// How values become colours.
#[derive(Debug, Clone, PartialEq)]
pub enum Colouring {
    /// Value k (0, 1, ...) takes category k: (legend label, colour).
    Categories(Vec<(String, RGBColor)>),
    /// A continuous field from `min` (dark blue) to `max` (yellow); `label` with unit.
    Ramp { label: String, min: f64, max: f64 },
}

/// Phase colours: water, air, wall.
pub fn phase_colouring() -> Colouring {
    Colouring::Categories(vec![
        ("water".into(), RGBColor(31, 119, 180)),
        ("air".into(), RGBColor(200, 200, 200)),
        ("wall".into(), RGBColor(0, 0, 0)),
    ])
}

/// One panel: its caption and (x, z, value) per particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub caption: String,
    pub points: Vec<[f32; 3]>,
}

/// A picture of panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Scatter {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub colouring: Colouring,
    pub panels: Vec<Panel>,
}

/// Ramp stops (a viridis-like sequence), from low to high.
const RAMP: [(u8, u8, u8); 5] = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)];

fn ramp(s: f64) -> RGBColor {
    let s = if s.is_finite() { s.clamp(0.0, 1.0) } else { 0.0 };
    let f = s * (RAMP.len() - 1) as f64;
    let k = (f.floor() as usize).min(RAMP.len() - 2);
    let w = f - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + w * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (RAMP[k], RAMP[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn colour_of(c: &Colouring, v: f32) -> RGBColor {
    match c {
        Colouring::Categories(cats) => cats.get(v.max(0.0) as usize).map_or(RGBColor(255, 0, 255), |x| x.1),
        Colouring::Ramp { min, max, .. } => {
            let span = if max > min { max - min } else { 1.0 };
            ramp((v as f64 - min) / span)
        }
    }
}

/// The box (x_min, x_max, z_min, z_max) [m] of the points' finite positions
/// (None when there are none).
pub fn bounds<'a>(points: impl IntoIterator<Item = &'a [f32; 3]>) -> Option<[f64; 4]> {
    let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for q in points {
        let (x, z) = (q[0] as f64, q[1] as f64);
        if x.is_finite() && z.is_finite() {
            b = [b[0].min(x), b[1].max(x), b[2].min(z), b[3].max(z)];
        }
    }
    (b[0] <= b[1] && b[2] <= b[3]).then_some(b)
}

/// The x and z window of every point, padded ((0, 1) when there are none).
fn window(panels: &[Panel]) -> ((f64, f64), (f64, f64)) {
    let b = match bounds(panels.iter().flat_map(|p| &p.points)) {
        Some(b) if b[0] < b[1] && b[2] < b[3] => b,
        _ => return ((0.0, 1.0), (0.0, 1.0)),
    };
    let pad = PAD * (b[1] - b[0]).max(b[3] - b[2]);
    ((b[0] - pad, b[1] + pad), (b[2] - pad, b[3] + pad))
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// The picture as an SVG document.
pub fn render_scatter(s: &Scatter) -> Result<String, String> {
    let (xr, zr) = window(&s.panels);
    let aspect = ((zr.1 - zr.0) / (xr.1 - xr.0)).min(MAX_ASPECT);
    let plot_w = PANEL_WIDTH - Y_LABEL_AREA - 2 * MARGIN;
    let panel_h = (plot_w as f64 * aspect).round() as u32 + X_LABEL_AREA + 2 * MARGIN + CAPTION_FONT + MARGIN;
    let n = s.panels.len().max(1);
    let cols = n.min(COLUMNS);
    let rows = n.div_ceil(cols);
    let size = (PANEL_WIDTH * cols as u32, TITLE_BAND + LEGEND_BAND + panel_h * rows as u32);
    let mut svg = String::new();
    let mut images = Vec::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (top, rest) = root.split_vertically(TITLE_BAND);
        top.titled(&s.title, ("sans-serif", CAPTION_FONT + 2)).map_err(err)?;
        let (legend, grid) = rest.split_vertically(LEGEND_BAND);
        draw_legend(&legend, &s.colouring)?;
        let areas = grid.split_evenly((rows, cols));
        for (area, panel) in areas.iter().zip(&s.panels) {
            // mean spacing of the panel's particles over the window, on screen
            let spacing = ((xr.1 - xr.0) * (zr.1 - zr.0) / panel.points.len().max(1) as f64).sqrt();
            let px_per_m = plot_w as f64 / (xr.1 - xr.0);
            let dot = (DOT_FRACTION * spacing * px_per_m).clamp(DOT_MIN, DOT_MAX).round() as u32;
            let mut ch = ChartBuilder::on(area)
                .caption(&panel.caption, ("sans-serif", CAPTION_FONT))
                .margin(MARGIN)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(xr.0..xr.1, zr.0..zr.1)
                .map_err(err)?;
            ch.configure_mesh()
                .disable_mesh()
                .x_desc(&s.x_label)
                .y_desc(&s.y_label)
                .x_labels(TICKS)
                .y_labels(TICKS)
                .label_style(("sans-serif", LABEL_FONT))
                .draw()
                .map_err(err)?;
            let finite = panel.points.iter().filter(|q| q[0].is_finite() && q[1].is_finite());
            if panel.points.len() > RASTER_ABOVE {
                let area = ch.plotting_area();
                images.push(raster_image(area.get_base_pixel(), area.dim_in_pixel(), (xr, zr), dot, finite.map(|q| (q, colour_of(&s.colouring, q[2]))))?);
            } else {
                ch.draw_series(finite.map(|q| Circle::new((q[0] as f64, q[1] as f64), dot, colour_of(&s.colouring, q[2]).filled())))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    if !images.is_empty() {
        let end = svg.rfind("</svg>").ok_or("the SVG backend wrote no closing tag")?;
        svg.insert_str(end, &images.concat());
    }
    Ok(svg)
}

/// One panel's dots as an SVG `<image>` over its plotting area: `base` and `dim`
/// are the area's top-left corner and size [px], `window` its x and z ranges [m];
/// the dots are placed as plotters maps a point (the range onto pixels 0 … dim − 1,
/// z upwards) with the circles' radius `dot` [px].
fn raster_image<'a>(
    base: (i32, i32),
    dim: (u32, u32),
    window: ((f64, f64), (f64, f64)),
    dot: u32,
    dots: impl Iterator<Item = (&'a [f32; 3], RGBColor)>,
) -> Result<String, String> {
    let ((x0, x1), (z0, z1)) = window;
    let k = RASTER_SCALE as f64;
    let (w, h) = (dim.0.saturating_sub(1).max(1) as f64, dim.1.saturating_sub(1).max(1) as f64);
    let mut r = Raster::new(dim.0 * RASTER_SCALE, dim.1 * RASTER_SCALE);
    for (q, c) in dots {
        let px = (q[0] as f64 - x0) / (x1 - x0) * w;
        let pz = h - (q[1] as f64 - z0) / (z1 - z0) * h;
        r.disc(k * px, k * pz, k * dot as f64 + RASTER_COVER, (c.0, c.1, c.2));
    }
    Ok(format!(
        "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" href=\"{}\"/>\n",
        base.0,
        base.1,
        dim.0,
        dim.1,
        r.data_uri()?
    ))
}

fn draw_legend(area: &DrawingArea<SVGBackend, plotters::coord::Shift>, c: &Colouring) -> Result<(), String> {
    const SWATCH: i32 = 10;
    const STEP: i32 = 110;
    let style = ("sans-serif", LABEL_FONT).into_font();
    let y = (LEGEND_BAND / 2) as i32;
    match c {
        Colouring::Categories(cats) => {
            for (k, (label, col)) in cats.iter().enumerate() {
                let x = MARGIN as i32 + STEP * k as i32;
                area.draw(&Rectangle::new([(x, y - SWATCH / 2), (x + SWATCH, y + SWATCH / 2)], col.filled())).map_err(err)?;
                area.draw(&Text::new(label.clone(), (x + SWATCH + 4, y - SWATCH / 2), style.clone())).map_err(err)?;
            }
        }
        Colouring::Ramp { label, min, max } => {
            const STOPS: i32 = 40;
            const STOP_W: i32 = 4;
            let x0 = MARGIN as i32;
            area.draw(&Text::new(format!("{label}: {}", crate::report::format::sig(*min, 4)), (x0, y - SWATCH / 2), style.clone())).map_err(err)?;
            let bar = x0 + 180;
            for k in 0..STOPS {
                let col = ramp(k as f64 / (STOPS - 1) as f64);
                let x = bar + STOP_W * k;
                area.draw(&Rectangle::new([(x, y - SWATCH / 2), (x + STOP_W, y + SWATCH / 2)], col.filled())).map_err(err)?;
            }
            area.draw(&Text::new(crate::report::format::sig(*max, 4), (bar + STOP_W * STOPS + 6, y - SWATCH / 2), style)).map_err(err)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    fn picture(c: Colouring) -> Scatter {
        Scatter {
            title: "dam break".into(),
            x_label: "x [m]".into(),
            y_label: "z [m]".into(),
            colouring: c,
            panels: vec![
                Panel { caption: "τ = 1.6".into(), points: vec![[0.0, 0.0, 0.0], [1.0, 0.5, 1.0], [f32::NAN, 0.0, 0.0]] },
                Panel { caption: "τ = 2.8".into(), points: vec![[0.5, 0.2, 2.0]] },
                Panel { caption: "τ = 5.3".into(), points: vec![] },
            ],
        }
    }
    #[test]
    fn svg_is_deterministic_and_labelled() {
        for c in [phase_colouring(), Colouring::Ramp { label: "p [Pa]".into(), min: 0.0, max: 2.0 }] {
            let a = render_scatter(&picture(c.clone())).unwrap();
            assert!(a.starts_with("<svg"));
            for t in ["dam break", "x [m]", "z [m]", "τ = 1.6", "τ = 5.3"] {
                assert!(a.contains(t), "{t} missing");
            }
            assert_eq!(a, render_scatter(&picture(c)).unwrap());
        }
        assert!(render_scatter(&picture(phase_colouring())).unwrap().contains("water"));
    }
    #[test]
    fn a_dense_panel_is_one_raster_and_a_sparse_one_circles() {
        let n = RASTER_ABOVE + 1;
        let lattice: Vec<[f32; 3]> = (0..n).map(|k| [(k % 100) as f32 * 0.01, (k / 100) as f32 * 0.01, (k % 2) as f32]).collect();
        let mut p = picture(phase_colouring());
        p.panels = vec![Panel { caption: "dense".into(), points: lattice.clone() }, Panel { caption: "sparse".into(), points: lattice[..3].to_vec() }];
        let a = render_scatter(&p).unwrap();
        assert_eq!(a.matches("<image ").count(), 1);
        assert!(a.contains("href=\"data:image/png;base64,"));
        assert_eq!(a.matches("<circle").count(), 3);
        assert!(a.trim_end().ends_with("</svg>"));
        assert_eq!(a, render_scatter(&p).unwrap());
        // the raster is far smaller than a circle per dot
        assert!(a.len() < 80 * n / 4, "{} bytes", a.len());
    }
    #[test]
    fn ramp_ends_and_window() {
        assert_eq!(ramp(0.0), RGBColor(68, 1, 84));
        assert_eq!(ramp(1.0), RGBColor(253, 231, 37));
        assert_eq!(ramp(f64::NAN), ramp(0.0));
        let ((x0, x1), (z0, z1)) = window(&picture(phase_colouring()).panels);
        assert!(x0 < 0.0 && x1 > 1.0 && z0 < 0.0 && z1 > 0.5);
    }
}
