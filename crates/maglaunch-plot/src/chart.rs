//! Figures as data (panels of line series with titles and axis labels) and their rendering to
//! PNG or SVG, written atomically (a temporary file beside the target, then a rename).

use crate::font::ensure_registered;
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Line colours, in series order (Okabe-Ito, readable for colour-blind viewers).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// One line (or, with `points`, markers) of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Draw markers instead of a line (anchor points).
    pub points: bool,
    /// Palette index; `None` takes the series' position.
    pub color: Option<usize>,
}

impl Series {
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.into(), x, y, points: false, color: None }
    }

    pub fn markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.into(), x, y, points: true, color: None }
    }

    #[must_use]
    pub fn color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }
}

/// One chart: axes with quantities and units, and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), series: Vec::new() }
    }

    #[must_use]
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// Panels stacked vertically under one title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
    pub width_px: u32,
    /// Height of one panel.
    pub panel_height_px: u32,
}

impl Figure {
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Self {
        Self { title: title.into(), panels, width_px: 1000, panel_height_px: 420 }
    }

    pub fn size_px(&self) -> (u32, u32) {
        (self.width_px, 50 + self.panel_height_px * self.panels.len().max(1) as u32)
    }
}

/// Largest magnitude an axis spans: beyond it the padded span would overflow to infinity and
/// the tick search would never end; such values are drawn clipped at the axis edge.
const AXIS_LIMIT: f64 = 1e300;

/// Finite range of all series along one axis, padded by 5 % (a flat line gets a band),
/// within +-[`AXIS_LIMIT`].
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-AXIS_LIMIT, AXIS_LIMIT))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * hi.abs().max(lo.abs()).max(1e-30) {
        0.05 * span
    } else {
        0.01 * lo.abs().max(1e-9)
    };
    (lo - pad, hi + pad)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), String> {
    let (x0, x1) = range(p.series.iter().flat_map(|s| s.x.iter().copied()));
    let (y0, y1) = range(p.series.iter().flat_map(|s| s.y.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, s) in p.series.iter().enumerate() {
        let color = PALETTE[s.color.unwrap_or(k) % PALETTE.len()];
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (*x, *y))
                .collect();
        let style = ShapeStyle { color: color.to_rgba(), filled: true, stroke_width: 2 };
        let anno = if s.points {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, style))).map_err(|e| e.to_string())?
        } else {
            chart.draw_series(LineSeries::new(pts, style)).map_err(|e| e.to_string())?
        };
        if !s.label.is_empty() {
            anno.label(&s.label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        }
    }
    if p.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root.titled(&fig.title, ("sans-serif", 24)).map_err(|e| e.to_string())?;
    for (area, panel) in root.split_evenly((fig.panels.len().max(1), 1)).iter().zip(&fig.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Renders `fig` to `path` (`.png` or `.svg`), atomically.
pub fn render(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    ensure_registered();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp.{ext}", std::process::id()));
    let size = fig.size_px();
    let drawn = match ext.as_str() {
        "png" => draw_figure(BitMapBackend::new(&tmp, size).into_drawing_area(), fig),
        "svg" => draw_figure(SVGBackend::new(&tmp, size).into_drawing_area(), fig),
        _ => return Err(PlotError::Format(path.display().to_string())),
    };
    let result = drawn
        .map_err(|message| PlotError::Draw { path: path.display().to_string(), message })
        .and_then(|()| std::fs::rename(&tmp, path).map_err(PlotError::from));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_an_axis_over_the_whole_float_range_stays_finite() {
        // +-1e308 spans 2e308 = inf: the padded range was infinite and plotting never ended.
        let (lo, hi) = range([-1e308, 1e308, f64::MAX, f64::NAN].into_iter());
        assert!(lo.is_finite() && hi.is_finite() && lo < -1e299 && hi > 1e299, "{lo} {hi}");
        assert_eq!(range([f64::NAN].into_iter()), (0.0, 1.0));
    }
}
