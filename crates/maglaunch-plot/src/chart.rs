//! Figures as data (panels of line series with titles, axis labels, event markers and an
//! optional right-hand axis) and their rendering to PNG or SVG, written atomically (a
//! temporary file beside the target, then a rename; see [`render`]).
//!
//! Layout rules, each there because a figure without it misled a reader:
//! - a flat signal gets a symmetric range about its value (`0` gets -1..1) and tick labels
//!   with as many decimals as the tick step needs, never `-0.0` or ten equal labels;
//! - the legend goes where no data is: the first of nine places inside the plot whose box
//!   (with a small margin) covers no drawn point, line, marker or marker label, else a strip
//!   to the right of the plot; [`render`] reports what the legend covers, so a test can see it;
//! - events are vertical dashed lines with their label at the top of the plot (failures in
//!   red), time windows (a gust) shaded bands.

use crate::font::ensure_registered;
use crate::PlotError;
use maglaunch::output::write_atomically;
use plotters::chart::DualCoordChartContext;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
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
const INFO_COLOR: RGBColor = RGBColor(90, 90, 90);
const FAILURE_COLOR: RGBColor = RGBColor(190, 0, 0);
const WINDOW_COLOR: RGBColor = RGBColor(230, 159, 0);

/// One line (or, with `points`, markers) of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Draw markers instead of a line (anchor points).
    pub points: bool,
    /// Draw the line dashed (a quantity on the right-hand axis, a reference).
    pub dashed: bool,
    /// Palette index; `None` takes the series' position.
    pub color: Option<usize>,
}

impl Series {
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.into(), x, y, points: false, dashed: false, color: None }
    }

    pub fn markers(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.into(), x, y, points: true, dashed: false, color: None }
    }

    #[must_use]
    pub fn color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }

    #[must_use]
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// What a marker on the time axis stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// Something that happened (separation, a thrust switch, a stall).
    Event,
    /// A failure event (rail contact, derailment, track end, ground contact).
    Failure,
    /// A time window (a gust): drawn as a band from `t_s` to `end_s`.
    Window,
}

/// A vertical marker (or a band) on a time axis, with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    pub t_s: f64,
    /// End of a window; `None` for an instant.
    pub end_s: Option<f64>,
    /// Empty: a line without a label (the same event of another run, labelled once).
    pub label: String,
    pub kind: MarkerKind,
    /// Palette index of the run it belongs to; `None`: the kind's colour.
    pub color: Option<usize>,
    /// Something the cart alone does (a thrust switch): not drawn on the UAV's panels.
    pub of_cart: bool,
}

/// Quantities drawn against a right-hand axis of their own (the wind beside a force).
#[derive(Debug, Clone, PartialEq)]
pub struct Secondary {
    pub y_label: String,
    pub series: Vec<Series>,
    /// One legend entry (a black dashed swatch) for all of them, instead of one per series.
    pub legend: Option<String>,
}

/// One chart: axes with quantities and units, its series, markers and right-hand axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Drawn only on panels whose x axis is time.
    pub markers: Vec<Marker>,
    pub secondary: Option<Secondary>,
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            markers: Vec::new(),
            secondary: None,
        }
    }

    #[must_use]
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    #[must_use]
    pub fn with_markers(mut self, markers: &[Marker]) -> Self {
        self.markers.extend_from_slice(markers);
        self
    }

    /// Keeps the markers that concern the panel's body when it shows only the UAV's
    /// quantities (a channel `uav_*`): the cart's own (its thrust switches) are left out.
    pub fn keep_markers_of(&mut self, channels: &[&str]) {
        if !channels.is_empty() && channels.iter().all(|c| c.starts_with("uav_")) {
            self.markers.retain(|m| !m.of_cart);
        }
    }

    #[must_use]
    pub fn with_secondary(mut self, secondary: Secondary) -> Self {
        self.secondary = Some(secondary);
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

/// Where a panel's legend went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// Inside the plot, at this box (pixels of the image).
    Inside(Rect),
    /// In a strip to the right of the plot: every place inside covered data.
    Outside(Rect),
    /// The panel has no labelled series.
    None,
}

/// What rendering a panel did with its legend: where it went and how many of the panel's
/// drawn pixels (data, markers, marker labels) it covers (0 unless a bug).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PanelReport {
    pub legend: LegendPlace,
    pub covered_px: usize,
    /// Pixels of the series under a marker's label, and pairs of labels that overlap (both
    /// kept at 0 by the layout: the labels' rows sit above the data).
    pub label_covered_px: usize,
    pub label_overlaps: usize,
    /// Drawn pixels the placement looked at (a check that it looked at something).
    pub drawn_px: usize,
}

/// An axis-aligned pixel box, `x0 <= x < x1`, `y0 <= y < y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    fn contains(&self, (x, y): (i32, i32), margin: i32) -> bool {
        x >= self.x0 - margin && x < self.x1 + margin && y >= self.y0 - margin && y < self.y1 + margin
    }

    fn width(&self) -> i32 {
        self.x1 - self.x0
    }
}

/// Largest magnitude an axis spans: beyond it the padded span would overflow to infinity and
/// the tick search would never end; such values are drawn clipped at the axis edge.
const AXIS_LIMIT: f64 = 1e300;

/// Below this magnitude a signal is zero (SI units: a picometre, a piconewton, a picoradian).
const ZERO_SIGNAL: f64 = 1e-12;

/// Finite range of values, padded by 5 %, within +-[`AXIS_LIMIT`]. A flat signal gets a
/// range symmetric about its value: +-10 % of it, or -1..1 for a zero signal.
pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-AXIS_LIMIT, AXIS_LIMIT))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let scale = hi.abs().max(lo.abs());
    if scale < ZERO_SIGNAL {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-9 * scale {
        let mid = 0.5 * (lo + hi);
        return (mid - 0.1 * scale, mid + 0.1 * scale);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A tick label for `v` on the axis `lo..hi`: as many decimals as a tenth of the span needs,
/// scientific on an axis of very large or very small magnitude (every label alike), and `0`
/// for anything that rounds to zero (never `-0.0`).
pub(crate) fn tick_label(v: f64, (lo, hi): (f64, f64)) -> String {
    let step = ((hi - lo) / 10.0).abs().max(f64::MIN_POSITIVE);
    if v.abs() < 0.5 * step {
        return "0".into();
    }
    let magnitude = lo.abs().max(hi.abs());
    if !(1e-3..1e6).contains(&magnitude) {
        let digits = (magnitude / step).log10().ceil().clamp(0.0, 6.0) as usize;
        return format!("{v:.digits$e}");
    }
    let decimals = (-step.log10().floor()).clamp(0.0, 12.0) as usize;
    format!("{v:.decimals$}")
}

/// The nine legend places, in the order tried (the upper right first, as readers expect).
fn legend_candidates(plot: Rect, (w, h): (i32, i32)) -> [Rect; 9] {
    let inset = 8;
    let xs = [plot.x1 - inset - w, plot.x0 + inset, (plot.x0 + plot.x1 - w) / 2];
    let ys = [plot.y0 + inset, plot.y1 - inset - h, (plot.y0 + plot.y1 - h) / 2];
    let at = |x: i32, y: i32| Rect { x0: x, y0: y, x1: x + w, y1: y + h };
    [
        at(xs[0], ys[0]),
        at(xs[1], ys[0]),
        at(xs[0], ys[1]),
        at(xs[1], ys[1]),
        at(xs[2], ys[0]),
        at(xs[2], ys[1]),
        at(xs[0], ys[2]),
        at(xs[1], ys[2]),
        at(xs[2], ys[2]),
    ]
}

/// How many of `drawn` fall inside `r` (with a 4 px margin).
fn covered(r: &Rect, drawn: &[(i32, i32)]) -> usize {
    drawn.iter().filter(|p| r.contains(**p, 4)).count()
}

/// The first place inside `plot` where a legend of `size` covers nothing drawn.
fn free_place(plot: Rect, size: (i32, i32), drawn: &[(i32, i32)]) -> Option<Rect> {
    if size.0 + 16 > plot.width() || size.1 + 16 > plot.y1 - plot.y0 {
        return None;
    }
    legend_candidates(plot, size).into_iter().find(|r| covered(r, drawn) == 0)
}

/// The place inside `plot` covering the fewest drawn pixels.
fn least_covered(plot: Rect, size: (i32, i32), drawn: &[(i32, i32)]) -> Rect {
    let candidates = legend_candidates(plot, size);
    candidates.into_iter().min_by_key(|r| covered(r, drawn)).unwrap_or(candidates[0])
}

/// The pixels a polyline passes through, at most 2 px apart.
fn trace(points: &[(i32, i32)], out: &mut Vec<(i32, i32)>) {
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()) / 2).clamp(1, 4000);
        for k in 0..n {
            let f = f64::from(k) / f64::from(n);
            out.push((a.0 + (f * f64::from(b.0 - a.0)) as i32, a.1 + (f * f64::from(b.1 - a.1)) as i32));
        }
    }
    if let Some(last) = points.last() {
        out.push(*last);
    }
}

/// Linear map from a data range onto a pixel range.
#[derive(Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    px0: i32,
    px1: i32,
}

impl Axis {
    fn px(&self, v: f64) -> i32 {
        let f = (v.clamp(-AXIS_LIMIT, AXIS_LIMIT) - self.lo) / (self.hi - self.lo);
        (f64::from(self.px0) + f.clamp(-1.0, 2.0) * f64::from(self.px1 - self.px0)).round() as i32
    }
}

fn finite_points(s: &Series) -> Vec<(f64, f64)> {
    s.x.iter().zip(&s.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y)).collect()
}

/// One panel's ranges and the pixels its content occupies.
struct Plan {
    x: (f64, f64),
    y: (f64, f64),
    y2: Option<(f64, f64)>,
}

impl Plan {
    fn of(p: &Panel) -> Self {
        let all = || p.series.iter().chain(p.secondary.iter().flat_map(|s| s.series.iter()));
        let x = range(all().flat_map(|s| s.x.iter().copied()));
        let y = range(p.series.iter().flat_map(|s| s.y.iter().copied()));
        let y2 = p.secondary.as_ref().map(|s| range(s.series.iter().flat_map(|s| s.y.iter().copied())));
        Self { x, y, y2 }
    }

    /// Raises the top of the y axes so that the rows the markers' labels take at the top of
    /// `plot` lie above every curve: a label never hides data (nor the data a label).
    fn make_room_for_labels(&mut self, p: &Panel, plot: Rect, label_box: &dyn Fn(&str) -> (i32, i32)) {
        let Some(band_px) = marker_layout(p, self.x, plot, label_box)
            .iter()
            .filter_map(|(_, _, label)| label.map(|r| r.y1 - plot.y0 + 4))
            .max()
        else {
            return;
        };
        let factor = band_px as f64 / (plot.y1 - plot.y0 - band_px).max(20) as f64;
        let raise = |(lo, hi): (f64, f64)| (lo, hi + (hi - lo) * factor);
        self.y2 = self.y2.map(raise);
        self.y = raise(self.y);
    }

    /// The series' pixels under a marker label, and the pairs of labels that overlap.
    fn label_clashes(&self, p: &Panel, plot: Rect, label_box: &dyn Fn(&str) -> (i32, i32)) -> (usize, usize) {
        let labels: Vec<Rect> =
            marker_layout(p, self.x, plot, label_box).iter().filter_map(|l| l.2).collect();
        let series = self.series_px(p, plot);
        let under = series.iter().filter(|pt| labels.iter().any(|r| r.contains(**pt, 0))).count();
        let overlaps = labels
            .iter()
            .enumerate()
            .flat_map(|(i, a)| labels[i + 1..].iter().map(move |b| (a, b)))
            .filter(|(a, b)| a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1)
            .count();
        (under, overlaps)
    }

    /// Every pixel the panel's series draw inside `plot` (both axes).
    fn series_px(&self, p: &Panel, plot: Rect) -> Vec<(i32, i32)> {
        let xa = Axis { lo: self.x.0, hi: self.x.1, px0: plot.x0, px1: plot.x1 };
        let ya = Axis { lo: self.y.0, hi: self.y.1, px0: plot.y1, px1: plot.y0 };
        let mut out = Vec::new();
        let mut add = |s: &Series, ya: &Axis| {
            let pts: Vec<(i32, i32)> = finite_points(s).iter().map(|(x, y)| (xa.px(*x), ya.px(*y))).collect();
            if s.points {
                out.extend(
                    pts.iter().flat_map(|&(x, y)| [(x, y), (x - 3, y), (x + 3, y), (x, y - 3), (x, y + 3)]),
                );
            } else {
                trace(&pts, &mut out);
            }
        };
        for s in &p.series {
            add(s, &ya);
        }
        if let (Some(sec), Some(y2)) = (&p.secondary, self.y2) {
            let ya2 = Axis { lo: y2.0, hi: y2.1, px0: plot.y1, px1: plot.y0 };
            for s in &sec.series {
                add(s, &ya2);
            }
        }
        out.retain(|pt| plot.contains(*pt, 0));
        out
    }

    /// Every pixel the panel draws inside `plot`: its series (both axes), its markers' lines
    /// and their labels' boxes.
    fn drawn(&self, p: &Panel, plot: Rect, label_box: &dyn Fn(&str) -> (i32, i32)) -> Vec<(i32, i32)> {
        let mut out = self.series_px(p, plot);
        for (_, x, label) in marker_layout(p, self.x, plot, label_box) {
            trace(&[(x, plot.y0), (x, plot.y1)], &mut out);
            if let Some(r) = label {
                for px in (r.x0..=r.x1).step_by(4) {
                    for py in (r.y0..=r.y1).step_by(4) {
                        out.push((px, py));
                    }
                }
            }
        }
        out.retain(|pt| plot.contains(*pt, 0));
        out
    }
}

/// The markers within the x range, in time order.
fn visible_markers(p: &Panel, x: (f64, f64)) -> impl Iterator<Item = &Marker> {
    p.markers.iter().filter(move |m| m.t_s.is_finite() && m.t_s >= x.0 && m.t_s <= x.1)
}

/// Each visible marker, its line's pixel column and its label's box: right of the line (left
/// of it near the plot's right edge), in the first of four rows at the top where it overlaps
/// no other label; a label that fits in no row is left out (the line is still drawn).
fn marker_layout<'p>(
    p: &'p Panel,
    x: (f64, f64),
    plot: Rect,
    label_box: &dyn Fn(&str) -> (i32, i32),
) -> Vec<(&'p Marker, i32, Option<Rect>)> {
    let xa = Axis { lo: x.0, hi: x.1, px0: plot.x0, px1: plot.x1 };
    let mut rows: [Vec<(i32, i32)>; 4] = Default::default();
    let mut out = Vec::new();
    for m in visible_markers(p, x) {
        let px = xa.px(m.t_s);
        let mut label = None;
        if !m.label.is_empty() {
            let (w, _) = label_box(&m.label);
            let h = MARKER_ROW_PX;
            let x0 = if px + 3 + w <= plot.x1 { px + 3 } else { px - 3 - w };
            for (k, row) in rows.iter_mut().enumerate() {
                if row.iter().all(|&(a, b)| x0 + w + 6 <= a || x0 >= b + 6) {
                    row.push((x0, x0 + w));
                    let y0 = plot.y0 + 3 + k as i32 * h;
                    label = Some(Rect { x0, y0, x1: x0 + w, y1: y0 + h });
                    break;
                }
            }
        }
        out.push((m, px, label));
    }
    out
}

const LEGEND_FONT: (&str, u32) = ("sans-serif", 14);
const MARKER_FONT: (&str, u32) = ("sans-serif", 12);
/// One row of marker labels: the font's full height (ascender to descender) and a gap.
const MARKER_ROW_PX: i32 = 16;
const LEGEND_ROW_PX: i32 = 19;
const LEGEND_SWATCH_PX: i32 = 26;

fn text_box(font: (&str, u32), text: &str) -> (i32, i32) {
    let f: FontDesc = font.into_font();
    f.box_size(text).map_or((7 * text.len() as i32, font.1 as i32), |(w, h)| (w as i32, h as i32))
}

/// How a legend entry's swatch is drawn.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Swatch {
    Line,
    Dashed,
    Points,
}

fn swatch(s: &Series) -> Swatch {
    match (s.points, s.dashed) {
        (true, _) => Swatch::Points,
        (false, true) => Swatch::Dashed,
        (false, false) => Swatch::Line,
    }
}

type Entry = (String, RGBColor, Swatch);

/// The legend's entries, primary series first, then the right axis's (one entry for all of
/// them where it has a shared legend).
fn legend_entries(p: &Panel) -> Vec<Entry> {
    let mut out: Vec<Entry> = p
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(k, s)| (s.label.clone(), series_color(s, k), swatch(s)))
        .collect();
    if let Some(sec) = &p.secondary {
        match &sec.legend {
            Some(l) => out.push((format!("{l} (right axis)"), BLACK, Swatch::Dashed)),
            None => out.extend(
                sec.series
                    .iter()
                    .enumerate()
                    .filter(|(_, s)| !s.label.is_empty())
                    .map(|(k, s)| (format!("{} (right axis)", s.label), series_color(s, k), swatch(s))),
            ),
        }
    }
    out
}

fn series_color(s: &Series, k: usize) -> RGBColor {
    PALETTE[s.color.unwrap_or(k) % PALETTE.len()]
}

fn legend_size(entries: &[Entry]) -> (i32, i32) {
    let text_w = entries.iter().map(|(l, _, _)| text_box(LEGEND_FONT, l).0).max().unwrap_or(0);
    (text_w + LEGEND_SWATCH_PX + 18, LEGEND_ROW_PX * entries.len() as i32 + 8)
}

type Err = String;

fn e2s<E: std::fmt::Display>(e: E) -> Err {
    e.to_string()
}

fn plot_rect<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Rect {
    let (xr, yr) = area.get_pixel_range();
    Rect { x0: xr.start, y0: yr.start, x1: xr.end, y1: yr.end }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn build_chart<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plan: &Plan,
    title: &str,
) -> Result<Chart<'a, DB>, Err> {
    let mut b = ChartBuilder::on(area);
    b.caption(title, ("sans-serif", 20)).margin(12).x_label_area_size(42).y_label_area_size(86);
    if plan.y2.is_some() {
        b.right_y_label_area_size(86);
    }
    b.build_cartesian_2d(plan.x.0..plan.x.1, plan.y.0..plan.y.1).map_err(e2s)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<PanelReport, Err> {
    let mut plan = Plan::of(p);
    let entries = legend_entries(p);
    let size = legend_size(&entries);
    let label_box = |t: &str| text_box(MARKER_FONT, t);
    // The caption is drawn when the chart is built: decide the layout on the area's geometry
    // (a chart built on a copy of the area's rectangle would draw the caption twice).
    let probe = plot_rect_of(area, &plan);
    plan.make_room_for_labels(p, probe, &label_box);
    let drawn = plan.drawn(p, probe, &label_box);
    let inside = if entries.is_empty() { None } else { free_place(probe, size, &drawn) };
    let outside = !entries.is_empty() && inside.is_none();
    let (chart_area, strip) = if outside {
        let (w, _) = area.dim_in_pixel();
        let (a, b) = area.split_horizontally(w as i32 - size.0 - 16);
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let chart = build_chart(&chart_area, &plan, &p.title)?;
    let plot = plot_rect(chart.plotting_area());
    match (&p.secondary, plan.y2) {
        (Some(sec), Some(y2)) => {
            // The right-hand label area passes to the secondary axes here: the primary mesh,
            // drawn after, labels the left side only.
            let mut dual = chart.set_secondary_coord(plan.x.0..plan.x.1, y2.0..y2.1);
            draw_primary(&mut dual, p, &plan, plot)?;
            draw_secondary(&mut dual, sec, y2)?;
        }
        _ => {
            let mut chart = chart;
            draw_primary(&mut chart, p, &plan, plot)?;
        }
    }
    draw_markers(area, p, &plan, plot)?;
    let drawn = plan.drawn(p, plot, &label_box);
    let legend = match strip {
        _ if entries.is_empty() => LegendPlace::None,
        Some(strip) => {
            let (x0, _) = strip.get_base_pixel();
            LegendPlace::Outside(Rect {
                x0: x0 + 4,
                y0: plot.y0 + 4,
                x1: x0 + 4 + size.0,
                y1: plot.y0 + 4 + size.1,
            })
        }
        // The probe's estimate of the plot rectangle found a free place; on the real one,
        // take the free place there (or, if the estimate was wrong, the least covered one,
        // which the report then shows).
        None => LegendPlace::Inside(
            free_place(plot, size, &drawn).unwrap_or_else(|| least_covered(plot, size, &drawn)),
        ),
    };
    let rect = match legend {
        LegendPlace::Inside(r) | LegendPlace::Outside(r) => Some(r),
        LegendPlace::None => None,
    };
    if let Some(r) = rect {
        draw_legend(area, &entries, r)?;
    }
    let covered_px = match legend {
        LegendPlace::Inside(r) => covered(&r, &drawn),
        _ => 0,
    };
    let (label_covered_px, label_overlaps) = plan.label_clashes(p, plot, &label_box);
    Ok(PanelReport { legend, covered_px, label_covered_px, label_overlaps, drawn_px: drawn.len() })
}

/// The plot rectangle a chart built on `area` will have (the same builder, no drawing).
fn plot_rect_of<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plan: &Plan) -> Rect {
    // Mirrors `build_chart`: margins 12, caption 20 px font, label areas 42 (x), 86 (y).
    let (w, h) = area.dim_in_pixel();
    let (bx, by) = area.get_base_pixel();
    let caption_h = text_box(("sans-serif", 20), "Ag").1;
    let right = if plan.y2.is_some() { 86 } else { 0 };
    Rect {
        x0: bx + 12 + 86,
        y0: by + 12 + caption_h + 10,
        x1: bx + w as i32 - 12 - right,
        y1: by + h as i32 - 12 - 42,
    }
}

/// The primary axes: mesh, gust windows (under the lines), series.
fn draw_primary<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Panel,
    plan: &Plan,
    plot: Rect,
) -> Result<(), Err> {
    draw_mesh(chart, p, plan)?;
    draw_windows(chart, p, plan, plot)?;
    for (k, s) in p.series.iter().enumerate() {
        draw_series(chart, s, series_color(s, k))?;
    }
    Ok(())
}

fn draw_mesh<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, p: &Panel, plan: &Plan) -> Result<(), Err> {
    let (x, y) = (plan.x, plan.y);
    let fx = move |v: &f64| tick_label(*v, x);
    let fy = move |v: &f64| tick_label(*v, y);
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_labels(10)
        .y_labels(9)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e2s)
}

fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    s: &Series,
    color: RGBColor,
) -> Result<(), Err> {
    let pts = finite_points(s);
    let style = ShapeStyle { color: color.to_rgba(), filled: true, stroke_width: 2 };
    if s.points {
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, style))).map_err(e2s)?;
    } else if s.dashed {
        chart.draw_series(std::iter::once(DashedPathElement::new(pts, 8, 5, style))).map_err(e2s)?;
    } else {
        chart.draw_series(LineSeries::new(pts, style)).map_err(e2s)?;
    }
    Ok(())
}

type DualChart<'a, DB> = DualCoordChartContext<
    'a,
    DB,
    Cartesian2d<RangedCoordf64, RangedCoordf64>,
    Cartesian2d<RangedCoordf64, RangedCoordf64>,
>;

fn draw_secondary<DB: DrawingBackend>(
    dual: &mut DualChart<'_, DB>,
    sec: &Secondary,
    y2: (f64, f64),
) -> Result<(), Err> {
    let fy = move |v: &f64| tick_label(*v, y2);
    dual.configure_secondary_axes()
        .y_desc(&sec.y_label)
        .y_labels(9)
        .y_label_formatter(&fy)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(e2s)?;
    for (k, s) in sec.series.iter().enumerate() {
        let style = ShapeStyle { color: series_color(s, k).to_rgba(), filled: true, stroke_width: 2 };
        let pts = finite_points(s);
        if s.dashed {
            dual.draw_secondary_series(std::iter::once(DashedPathElement::new(pts, 8, 5, style)))
                .map_err(e2s)?;
        } else {
            dual.draw_secondary_series(LineSeries::new(pts, style)).map_err(e2s)?;
        }
    }
    Ok(())
}

fn draw_windows<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    p: &Panel,
    plan: &Plan,
    plot: Rect,
) -> Result<(), Err> {
    let area = chart.plotting_area().strip_coord_spec().use_screen_coord();
    let xa = Axis { lo: plan.x.0, hi: plan.x.1, px0: plot.x0, px1: plot.x1 };
    for m in visible_markers(p, plan.x) {
        if let (MarkerKind::Window, Some(end)) = (m.kind, m.end_s) {
            let (a, b) = (xa.px(m.t_s), xa.px(end.min(plan.x.1)));
            area.draw(&Rectangle::new([(a, plot.y0), (b, plot.y1)], WINDOW_COLOR.mix(0.15).filled()))
                .map_err(e2s)?;
        }
    }
    Ok(())
}

fn draw_markers<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    plan: &Plan,
    plot: Rect,
) -> Result<(), Err> {
    let screen = area.use_screen_coord();
    let label_box = |t: &str| text_box(MARKER_FONT, t);
    for (m, x, label) in marker_layout(p, plan.x, plot, &label_box) {
        let color = match (m.kind, m.color) {
            (MarkerKind::Failure, _) => FAILURE_COLOR,
            (_, Some(c)) => PALETTE[c % PALETTE.len()],
            (MarkerKind::Event, None) => INFO_COLOR,
            (MarkerKind::Window, None) => WINDOW_COLOR,
        };
        let style = ShapeStyle { color: color.to_rgba(), filled: true, stroke_width: 1 };
        screen.draw(&DashedPathElement::new(vec![(x, plot.y0), (x, plot.y1)], 5, 4, style)).map_err(e2s)?;
        if let Some(r) = label {
            // A light backing keeps the label readable over the lines it crosses.
            screen
                .draw(&Rectangle::new([(r.x0 - 1, r.y0), (r.x1 + 1, r.y1 - 2)], WHITE.mix(0.75).filled()))
                .map_err(e2s)?;
            let font = MARKER_FONT.into_font().color(&color);
            screen.draw(&Text::new(m.label.clone(), (r.x0, r.y0), font)).map_err(e2s)?;
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    r: Rect,
) -> Result<(), Err> {
    let screen = area.use_screen_coord();
    screen.draw(&Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], WHITE.mix(0.9).filled())).map_err(e2s)?;
    screen.draw(&Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], RGBColor(180, 180, 180))).map_err(e2s)?;
    for (k, (label, color, kind)) in entries.iter().enumerate() {
        let y = r.y0 + 4 + LEGEND_ROW_PX * k as i32 + LEGEND_ROW_PX / 2;
        let style = ShapeStyle { color: color.to_rgba(), filled: true, stroke_width: 2 };
        let swatch = vec![(r.x0 + 6, y), (r.x0 + 6 + LEGEND_SWATCH_PX, y)];
        match kind {
            Swatch::Dashed => screen.draw(&DashedPathElement::new(swatch, 6, 4, style)).map_err(e2s)?,
            Swatch::Line => screen.draw(&PathElement::new(swatch, style)).map_err(e2s)?,
            Swatch::Points => {
                let mid = (r.x0 + 6 + LEGEND_SWATCH_PX / 2, y);
                screen.draw(&Circle::new(mid, 3, style)).map_err(e2s)?;
            }
        }
        let (_, h) = text_box(LEGEND_FONT, label);
        let at = (r.x0 + 12 + LEGEND_SWATCH_PX, y - h / 2);
        screen.draw(&Text::new(label.clone(), at, LEGEND_FONT.into_font().color(&BLACK))).map_err(e2s)?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<Vec<PanelReport>, Err> {
    root.fill(&WHITE).map_err(e2s)?;
    let root = root.titled(&fig.title, ("sans-serif", 24)).map_err(e2s)?;
    let mut reports = Vec::new();
    for (area, panel) in root.split_evenly((fig.panels.len().max(1), 1)).iter().zip(&fig.panels) {
        reports.push(draw_panel(area, panel)?);
    }
    root.present().map_err(e2s)?;
    Ok(reports)
}

/// Renders `fig` to `path` (`.png` or `.svg`), atomically; returns what each panel's legend
/// placement did.
///
/// Both formats are drawn into memory (a PNG's pixels encoded by the `image` crate's PNG
/// encoder with its defaults, as plotters' own file output does: the same bytes) and written
/// by [`write_atomically`], whose temporary file is tracked, so an interrupt removes it.
pub fn render(fig: &Figure, path: &Path) -> Result<Vec<PanelReport>, PlotError> {
    ensure_registered();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let size = fig.size_px();
    let failed = |message: String| PlotError::Draw { path: path.display().to_string(), message };
    match ext.as_str() {
        "png" => {
            let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
            let reports = draw_figure(BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area(), fig)
                .map_err(failed)?;
            write_atomically(path, |w| {
                use image::ImageEncoder;
                image::codecs::png::PngEncoder::new(w)
                    .write_image(&pixels, size.0, size.1, image::ColorType::Rgb8)
                    .map_err(std::io::Error::other)
            })
            .map_err(|e| failed(e.to_string()))?;
            Ok(reports)
        }
        "svg" => {
            let mut svg = String::new();
            let reports = draw_figure(SVGBackend::with_string(&mut svg, size).into_drawing_area(), fig)
                .map_err(failed)?;
            // A file that cannot be written is a `Draw` error, as when plotters wrote it itself.
            write_atomically(path, |w| w.write_all(svg.as_bytes())).map_err(|e| failed(e.to_string()))?;
            Ok(reports)
        }
        _ => Err(PlotError::Format(path.display().to_string())),
    }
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

    #[test]
    fn analytic_a_flat_signal_gets_a_symmetric_range_and_distinct_tick_labels() {
        // The longitudinal run's roll is exactly zero: its axis read `0.0 0.0 ... -0.0`.
        assert_eq!(range([0.0, -0.0, 1e-15].into_iter()), (-1.0, 1.0));
        let (lo, hi) = range([-0.005; 10].into_iter());
        assert!((lo + 0.0055).abs() < 1e-12 && (hi + 0.0045).abs() < 1e-12, "{lo} {hi}");
        for (lo, hi) in [(-1.0, 1.0), (lo, hi), (0.0, 25.0), (-2e-4, 3e-4), (1e6, 3e6)] {
            let ticks: Vec<String> =
                (0..=8).map(|k| tick_label(lo + (hi - lo) * f64::from(k) / 8.0, (lo, hi))).collect();
            let mut unique = ticks.clone();
            unique.dedup();
            assert_eq!(unique.len(), ticks.len(), "{lo}..{hi}: {ticks:?}");
            assert!(ticks.iter().all(|t| !(t.starts_with('-') && t.parse::<f64>() == Ok(0.0))), "{ticks:?}");
        }
        assert_eq!(tick_label(-1e-17, (-1.0, 1.0)), "0");
        // One style per axis: the roll of Fig. 13 read `5.0e-4` beside `0.0010`.
        let roll: Vec<String> =
            [-5e-4, 5e-4, 1e-3].iter().map(|v| tick_label(*v, (-0.0018, 0.0025))).collect();
        assert_eq!(roll, ["-0.0005", "0.0005", "0.0010"]);
    }

    #[test]
    fn analytic_the_legend_avoids_drawn_pixels_or_goes_outside() {
        let plot = Rect { x0: 0, y0: 0, x1: 800, y1: 300 };
        // Data along the top edge: the legend leaves the upper corners.
        let top: Vec<(i32, i32)> = (0..800).map(|x| (x, 20)).collect();
        let r = free_place(plot, (150, 60), &top).unwrap();
        assert!(r.y0 > 30 && covered(&r, &top) == 0, "{r:?}");
        // Data everywhere: no place inside.
        let all: Vec<(i32, i32)> =
            (0..800).step_by(5).flat_map(|x| (0..300).step_by(5).map(move |y| (x, y))).collect();
        assert_eq!(free_place(plot, (150, 60), &all), None);
    }
}
