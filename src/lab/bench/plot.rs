//! PNG charts (plotters, bitmap backend, no system font library): panels of log-log
//! scatter plots with lines.
//!
//! Text needs a TrueType font, read at run time from `BLINN_PHONG_FONT` or the usual
//! DejaVu Sans paths; without one the charts are drawn without any text (the Markdown that
//! embeds them names the axes).

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;

use crate::error::{Error, Result};

/// A colour, RGB.
pub(crate) type Colour = (u8, u8, u8);

/// The shading models' colours: flat, Gouraud, Phong.
pub(crate) const SHADING_COLOURS: [Colour; 3] = [(214, 39, 40), (44, 160, 44), (31, 119, 180)];

/// One set of points in a panel.
#[derive(Clone, Debug)]
pub(crate) struct Series {
    /// Legend entry (empty: none).
    pub label: String,
    /// Colour.
    pub colour: Colour,
    /// (x, y), both > 0 on log axes.
    pub points: Vec<(f64, f64)>,
    /// Join the points (in the given order).
    pub line: bool,
    /// Marker radius in pixels (0: none).
    pub marker: u32,
}

/// One chart.
#[derive(Clone, Debug)]
pub(crate) struct Panel {
    /// Title above the chart.
    pub title: String,
    /// X axis description.
    pub x_label: String,
    /// Y axis description.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The data.
    pub series: Vec<Series>,
}

fn font_loaded() -> bool {
    static LOADED: OnceLock<bool> = OnceLock::new();
    *LOADED.get_or_init(|| {
        let mut candidates: Vec<std::path::PathBuf> = Vec::new();
        if let Some(p) = std::env::var_os("BLINN_PHONG_FONT") {
            candidates.push(p.into());
        }
        for p in [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
        ] {
            candidates.push(p.into());
        }
        candidates.iter().any(|p| {
            std::fs::read(p).is_ok_and(|bytes| {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok()
            })
        })
    })
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::invalid("plot", e.to_string())
}

/// The range of the values, padded (by a factor on log axes), never empty.
fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        (lo / 1.3, hi * 1.3)
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-9);
        (lo - pad, hi + pad)
    }
}

/// Draws `panels` in a grid of `columns`, each `panel_size` pixels, into a PNG at `path`.
pub(crate) fn draw(
    path: &Path,
    panels: &[Panel],
    columns: usize,
    panel_size: (u32, u32),
) -> Result<()> {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let (w, h) = (panel_size.0 * columns as u32, panel_size.1 * rows as u32);
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    let text = font_loaded();
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas) {
            draw_panel(&area, panel, text)?;
        }
        root.present().map_err(plot_error)?;
    }
    let rgb = image::RgbImage::from_raw(w, h, buf).ok_or_else(|| plot_error("buffer size"))?;
    let rgba = image::DynamicImage::ImageRgb8(rgb).into_rgba8();
    crate::output::write_png(path, &rgba)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    text: bool,
) -> Result<()> {
    let all = || panel.series.iter().flat_map(|s| s.points.iter().copied());
    let (x0, x1) = range(all().map(|p| p.0), panel.log_x);
    let (y0, y1) = range(all().map(|p| p.1), panel.log_y);
    let mut builder = ChartBuilder::on(area);
    builder.margin(10);
    if text {
        builder
            .caption(&panel.title, ("sans-serif", 18))
            .x_label_area_size(40)
            .y_label_area_size(60);
    } else {
        builder.x_label_area_size(8).y_label_area_size(8);
    }
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            let mut mesh = chart.configure_mesh();
            let fmt = |v: &f64| significant(*v);
            mesh.light_line_style(RGBColor(238, 238, 238))
                .bold_line_style(RGBColor(200, 200, 200));
            if text {
                mesh.x_desc(panel.x_label.as_str())
                    .y_desc(panel.y_label.as_str())
                    .x_label_formatter(&fmt)
                    .y_label_formatter(&fmt)
                    .label_style(("sans-serif", 12));
            } else {
                mesh.x_labels(0).y_labels(0);
            }
            mesh.draw().map_err(plot_error)?;
            let mut labelled = false;
            for s in &panel.series {
                let c = RGBColor(s.colour.0, s.colour.1, s.colour.2);
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| {
                        x.is_finite()
                            && y.is_finite()
                            && (!panel.log_x || *x > 0.0)
                            && (!panel.log_y || *y > 0.0)
                    })
                    .collect();
                if s.line && pts.len() > 1 {
                    let a = chart
                        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                        .map_err(plot_error)?;
                    if text && !s.label.is_empty() && s.marker == 0 {
                        labelled = true;
                        a.label(s.label.as_str()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                        });
                    }
                }
                if s.marker > 0 {
                    let r = s.marker as i32;
                    let a = chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, r, c.filled())))
                        .map_err(plot_error)?;
                    if text && !s.label.is_empty() {
                        labelled = true;
                        a.label(s.label.as_str())
                            .legend(move |(x, y)| Circle::new((x + 8, y), r, c.filled()));
                    }
                }
            }
            if labelled {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(plot_error)?;
            }
        }};
    }
    match (panel.log_x, panel.log_y) {
        (true, true) => body!(
            builder
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(plot_error)?
        ),
        (true, false) => body!(
            builder
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(plot_error)?
        ),
        (false, true) => body!(
            builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(plot_error)?
        ),
        (false, false) => body!(
            builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(plot_error)?
        ),
    }
    Ok(())
}

/// `v` with at most three significant digits and no trailing zeros.
pub(crate) fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// Least-squares fit of `log y = slope * log x + c` over the points with x, y > 0:
/// (slope, c), or `None` with fewer than two distinct x.
pub(crate) fn log_log_slope(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    Some((slope, my - slope * mx))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_have_three_significant_digits() {
        assert_eq!(significant(0.30000000000000004), "0.3");
        assert_eq!(significant(1234.6), "1235");
        assert_eq!(significant(0.012345), "0.0123");
        assert_eq!(significant(20.0), "20");
    }

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = (1..6)
            .map(|i| (f64::from(i), 3.0 * f64::from(i).powf(1.5)))
            .collect();
        let (s, c) = log_log_slope(&pts).unwrap();
        assert!((s - 1.5).abs() < 1e-12 && (c - 3f64.ln()).abs() < 1e-12);
        assert_eq!(log_log_slope(&[(1.0, 1.0)]), None);
    }

    #[test]
    fn draws_a_png() {
        let dir = std::env::temp_dir().join(format!("bp-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.png");
        let panel = Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y: true,
            series: vec![Series {
                label: "a".into(),
                colour: SHADING_COLOURS[0],
                points: vec![(1.0, 2.0), (10.0, 0.5), (0.0, 1.0)],
                line: true,
                marker: 3,
            }],
        };
        draw(&path, &[panel.clone(), panel], 2, (200, 150)).unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!((img.width(), img.height()), (400, 150));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
