//! The line-plot renderer behind Fig. 2 and the compare overlays: a `Panel` (lines, markers
//! and legend entries in data coordinates) drawn as a 600 × 400 SVG with plotters, with the
//! axis-range and tick-label helpers, the legend, and the decimation that bounds file sizes.
//!
//! Non-finite samples, and the astronomically large ones of a diverged run (beyond ±1e150),
//! break a line instead of being drawn. Long series are decimated to what the ~400 px wide plot
//! can show (per-pixel-column minimum and maximum, duplicate pixels dropped). Dashed lines are
//! plotters' [`DashedLineSeries`], their pattern stretched so a line has at most a bounded
//! number of dashes. Text is emitted as SVG `<text>` elements, so no font files are needed. The
//! same panel gives the same bytes.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::error::{write_error, ReportError};

const WIDTH: u32 = 600;
const HEIGHT: u32 = 400;
const LEGEND_WIDTH: u32 = 120;
const MARGIN: u32 = 10;
const X_LABEL_AREA: u32 = 40;
const Y_LABEL_AREA: u32 = 62;
/// Width of the plotting area in pixels: one min/max pair is kept per pixel column.
pub(crate) const PLOT_WIDTH: usize = (WIDTH - LEGEND_WIDTH - 2 * MARGIN - Y_LABEL_AREA) as usize;
/// Most points kept for one trajectory.
const PATH_MAX_POINTS: usize = 1500;
pub(crate) const FONT: &str = "sans-serif";

pub(crate) const REFERENCE: RGBColor = RGBColor(120, 120, 120);
pub(crate) const LOAD: RGBColor = RGBColor(0, 0, 0);
/// The obstacles' outlines.
pub(crate) const OBSTACLE: RGBColor = RGBColor(138, 127, 114);
/// Vehicle colours (the "tab10" palette without its grey), reused cyclically.
const PALETTE: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

pub(crate) fn vehicle_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dash {
    Solid,
    /// Dashes of `on` pixels separated by `off` pixels, stretched so there are at most `max`
    /// of them per segment.
    Dashed {
        on: u32,
        off: u32,
        max: u32,
    },
}

pub(crate) const DASHED: Dash = Dash::Dashed {
    on: 7,
    off: 4,
    max: 120,
};
pub(crate) const DOTTED: Dash = Dash::Dashed {
    on: 2,
    off: 4,
    max: 400,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mark {
    Circle,
    Cross,
}

struct Line {
    color: RGBColor,
    width: u32,
    dash: Dash,
    /// Runs of finite points; a non-finite sample ends a run.
    segments: Vec<Vec<(f64, f64)>>,
}

pub(crate) struct Markers {
    pub(crate) color: RGBColor,
    pub(crate) mark: Mark,
    pub(crate) points: Vec<(f64, f64)>,
}

pub(crate) enum LegendSample {
    Line {
        color: RGBColor,
        width: u32,
        dash: Dash,
    },
    Mark {
        color: RGBColor,
        mark: Mark,
    },
}

pub(crate) struct LegendEntry {
    pub(crate) text: String,
    pub(crate) sample: LegendSample,
}

/// One figure: what to draw, in data coordinates.
pub(crate) struct Panel {
    pub(crate) file: &'static str,
    title: &'static str,
    x_desc: &'static str,
    y_desc: &'static str,
    /// Trajectories: one metre is as long on both axes.
    pub(crate) equal_axes: bool,
    /// A fixed x range (time panels: the log's time span); `None` fits the data.
    pub(crate) x_span: Option<(f64, f64)>,
    lines: Vec<Line>,
    pub(crate) markers: Vec<Markers>,
    pub(crate) legend: Vec<LegendEntry>,
}

impl Panel {
    pub(crate) fn new(
        file: &'static str,
        title: &'static str,
        x_desc: &'static str,
        y_desc: &'static str,
    ) -> Self {
        Panel {
            file,
            title,
            x_desc,
            y_desc,
            equal_axes: false,
            x_span: None,
            lines: Vec::new(),
            markers: Vec::new(),
            legend: Vec::new(),
        }
    }

    /// Adds a line (and its legend entry when `label` is given).
    pub(crate) fn line(
        &mut self,
        label: Option<String>,
        color: RGBColor,
        width: u32,
        dash: Dash,
        segments: Vec<Vec<(f64, f64)>>,
    ) {
        if let Some(text) = label {
            self.legend.push(LegendEntry {
                text,
                sample: LegendSample::Line { color, width, dash },
            });
        }
        self.lines.push(Line {
            color,
            width,
            dash,
            segments,
        });
    }
}

/// Renders every panel and writes it as `out_dir/<panel.file>` (creating `out_dir`); returns
/// the paths written.
pub(crate) fn write_panels(panels: &[Panel], out_dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out_dir).map_err(write_error(out_dir))?;
    let mut written = Vec::with_capacity(panels.len());
    for panel in panels {
        let svg = render(panel)?;
        let path = out_dir.join(panel.file);
        std::fs::write(&path, svg).map_err(write_error(&path))?;
        written.push(path);
    }
    Ok(written)
}

// ---------------------------------------------------------------------------------------------
// Series: plottable runs and decimation
// ---------------------------------------------------------------------------------------------

/// Whether a value can be drawn: finite and no larger than 1e150 in magnitude (a diverged
/// run's astronomically large values are skipped like non-finite ones, so that axis spans and
/// pixel coordinates cannot overflow).
pub(crate) fn plottable(v: f64) -> bool {
    v.is_finite() && v.abs() <= 1e150
}

/// Splits `points` into runs of plottable points.
fn finite_runs(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for p in points {
        if plottable(p.0) && plottable(p.1) {
            run.push(p);
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Keeps, for each of `buckets` consecutive chunks of `run`, its lowest and highest point in
/// time order, plus the run's first and last point: the drawn envelope is unchanged.
fn min_max_decimate(run: Vec<(f64, f64)>, buckets: usize) -> Vec<(f64, f64)> {
    let n = run.len();
    if n <= 2 * buckets + 2 {
        return run;
    }
    let mut out = Vec::with_capacity(2 * buckets + 2);
    out.push(run[0]);
    for b in 0..buckets {
        let chunk = &run[b * n / buckets..(b + 1) * n / buckets];
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        out.push(chunk[lo.min(hi)]);
        if lo != hi {
            out.push(chunk[lo.max(hi)]);
        }
    }
    out.push(run[n - 1]);
    out
}

/// Keeps every k-th point of a long trajectory (and its last point).
fn stride_decimate(run: Vec<(f64, f64)>, max_points: usize) -> Vec<(f64, f64)> {
    let n = run.len();
    if n <= max_points {
        return run;
    }
    let stride = n.div_ceil(max_points - 1);
    let mut out: Vec<_> = run.iter().copied().step_by(stride).collect();
    if !(n - 1).is_multiple_of(stride) {
        out.push(run[n - 1]);
    }
    out
}

/// A signal over time as plottable runs, min/max-decimated to the plot's pixel columns.
pub(crate) fn time_series(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    finite_runs(points)
        .into_iter()
        .map(|run| min_max_decimate(run, PLOT_WIDTH))
        .collect()
}

/// A path (x, y) as plottable runs, stride-decimated to at most `PATH_MAX_POINTS` each.
pub(crate) fn path_series(xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
    finite_runs(xs.iter().copied().zip(ys.iter().copied()))
        .into_iter()
        .map(|run| stride_decimate(run, PATH_MAX_POINTS))
        .collect()
}

/// Keeps markers at least `spacing` pixels apart along the time axis of a `PLOT_WIDTH` plot.
pub(crate) fn thin_markers(
    points: Vec<(f64, f64)>,
    span: Option<(f64, f64)>,
    spacing: f64,
) -> Vec<(f64, f64)> {
    let Some((t0, t1)) = span else {
        return points;
    };
    let min_dt = (t1 - t0) / PLOT_WIDTH as f64 * spacing;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in points {
        match out.last() {
            Some(last) if (p.0 - last.0).abs() < min_dt => {}
            _ => out.push(p),
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Axes
// ---------------------------------------------------------------------------------------------

/// The smallest and largest plottable value, if any.
pub(crate) fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| plottable(*v))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A usable axis range: padded by `pad` of its span; a constant signal gets a ±5 % (or ±1)
/// window, and a nearly constant one a span of at least 0.1 % of its magnitude (and 1e-6), so
/// rounding noise is not blown up to full height.
fn axis_range(range: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let Some((lo, hi)) = range else {
        return (0.0, 1.0);
    };
    let scale = lo.abs().max(hi.abs());
    if hi <= lo {
        let half = if scale > 0.0 { scale * 0.05 } else { 1.0 };
        return (lo - half, hi + half);
    }
    let span = (hi - lo).max(scale * 1e-3).max(1e-6);
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span * (1.0 + 2.0 * pad);
    (mid - half, mid + half)
}

/// How many mantissa decimals an axis's tick labels need in scientific notation, or `None`
/// when the default labels (at most five decimals, no exponent) suit it: they would vanish on
/// tiny spans and overflow the label area on huge values.
fn exponent_decimals(range: (f64, f64)) -> Option<usize> {
    let magnitude = range.0.abs().max(range.1.abs());
    let step = (range.1 - range.0) / 7.0;
    if magnitude < 1e5 && step >= 1e-4 {
        return None;
    }
    let digits = (magnitude / step).log10().ceil();
    Some(if digits.is_finite() {
        digits.clamp(1.0, 8.0) as usize
    } else {
        3
    })
}

fn tick_label(v: f64, exponent: Option<usize>) -> String {
    match exponent {
        Some(decimals) => format!("{v:.decimals$e}"),
        None => <RangedCoordf64 as ValueFormatter<f64>>::format(&v),
    }
}

/// Widens the shorter range so that a metre spans as many pixels on x as on y.
fn equalize(x: (f64, f64), y: (f64, f64), px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(px.0.max(1)), f64::from(px.1.max(1)));
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let grow = |r: (f64, f64), pixels: f64| {
        let mid = 0.5 * (r.0 + r.1);
        let half = 0.5 * scale * pixels;
        (mid - half, mid + half)
    };
    (grow(x, w), grow(y, h))
}

// ---------------------------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------------------------

fn plot_error(e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot(e.to_string())
}

/// Drops consecutive points that land on the same pixel (the run's last point is kept).
fn dedupe_pixels(
    run: &[(f64, f64)],
    to_px: &impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(run.len());
    let mut last = None;
    for (k, p) in run.iter().enumerate() {
        let px = to_px(p);
        if last == Some(px) {
            if k + 1 == run.len() {
                if let Some(kept) = out.last_mut() {
                    *kept = *p;
                }
            }
            continue;
        }
        out.push(*p);
        last = Some(px);
    }
    out
}

/// The (dash, gap) lengths in pixels for a run: `on` and `off`, stretched so the run's drawn
/// length holds at most `max` dashes.
fn dash_pattern(
    run: &[(f64, f64)],
    to_px: &impl Fn(&(f64, f64)) -> (i32, i32),
    (on, off, max): (u32, u32, u32),
) -> (f64, f64) {
    let total: f64 = run
        .windows(2)
        .map(|w| {
            let (a, b) = (to_px(&w[0]), to_px(&w[1]));
            f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1))
        })
        .sum();
    let (on, off) = (f64::from(on), f64::from(off));
    let stretch = (total / ((on + off) * f64::from(max))).max(1.0);
    (on * stretch, off * stretch)
}

fn render(panel: &Panel) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let body = root
            .titled(panel.title, (FONT, 17).into_font())
            .map_err(plot_error)?;
        let (plot_area, legend_area) = body.split_horizontally(WIDTH - LEGEND_WIDTH);

        let all_points = || {
            panel
                .lines
                .iter()
                .flat_map(|l| l.segments.iter().flatten())
                .chain(panel.markers.iter().flat_map(|m| m.points.iter()))
        };
        let data_x = finite_range(all_points().map(|p| p.0));
        let data_y = finite_range(all_points().map(|p| p.1));
        let (mut x, mut y) = match panel.x_span {
            Some(span) => (axis_range(Some(span), 0.0), axis_range(data_y, 0.05)),
            None => (axis_range(data_x, 0.05), axis_range(data_y, 0.05)),
        };
        if panel.equal_axes {
            let (w, h) = plot_area.dim_in_pixel();
            let inner = (
                w.saturating_sub(2 * MARGIN + Y_LABEL_AREA),
                h.saturating_sub(2 * MARGIN + X_LABEL_AREA),
            );
            (x, y) = equalize(x, y, inner);
        }

        let mut chart = ChartBuilder::on(&plot_area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(plot_error)?;
        let (x_exp, y_exp) = (exponent_decimals(x), exponent_decimals(y));
        let x_label = |v: &f64| tick_label(*v, x_exp);
        let y_label = |v: &f64| tick_label(*v, y_exp);
        chart
            .configure_mesh()
            .x_label_formatter(&x_label)
            .y_label_formatter(&y_label)
            .x_desc(panel.x_desc)
            .y_desc(panel.y_desc)
            .axis_desc_style((FONT, 14))
            .label_style((FONT, 12))
            .x_labels(8)
            .y_labels(7)
            .max_light_lines(4)
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .map_err(plot_error)?;

        let coords = chart.as_coord_spec().clone();
        let to_px = |p: &(f64, f64)| coords.translate(p);
        for line in &panel.lines {
            let style = ShapeStyle {
                color: line.color.to_rgba(),
                filled: false,
                stroke_width: line.width,
            };
            for run in &line.segments {
                let run = dedupe_pixels(run, &to_px);
                if run.len() == 1 {
                    // A lone sample between gaps: a dot, so it is not lost.
                    chart
                        .draw_series(std::iter::once(Circle::new(run[0], 2, style.filled())))
                        .map_err(plot_error)?;
                    continue;
                }
                match line.dash {
                    Dash::Solid => {
                        chart
                            .draw_series(std::iter::once(PathElement::new(run, style)))
                            .map_err(plot_error)?;
                    }
                    Dash::Dashed { on, off, max } => {
                        let (on, off) = dash_pattern(&run, &to_px, (on, off, max));
                        chart
                            .draw_series(DashedLineSeries::new(run, on, off, style))
                            .map_err(plot_error)?;
                    }
                }
            }
        }
        for m in &panel.markers {
            let style = ShapeStyle {
                color: m.color.to_rgba(),
                filled: false,
                stroke_width: 1,
            };
            match m.mark {
                Mark::Circle => chart
                    .draw_series(m.points.iter().map(|p| Circle::new(*p, 3, style)))
                    .map_err(plot_error)?,
                Mark::Cross => chart
                    .draw_series(m.points.iter().map(|p| Cross::new(*p, 3, style)))
                    .map_err(plot_error)?,
            };
        }
        draw_legend(&legend_area, &panel.legend)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[LegendEntry],
) -> Result<(), ReportError> {
    const ROW: i32 = 16;
    const TOP: i32 = 20;
    let (_, h) = area.dim_in_pixel();
    let rows = ((h as i32 - TOP) / ROW).max(1) as usize;
    let text_style =
        TextStyle::from((FONT, 12).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let shown = if entries.len() > rows {
        rows - 1
    } else {
        entries.len()
    };
    for (k, entry) in entries.iter().take(shown).enumerate() {
        let y = TOP + ROW * k as i32;
        match entry.sample {
            LegendSample::Line { color, width, dash } => {
                let style = ShapeStyle {
                    color: color.to_rgba(),
                    filled: false,
                    stroke_width: width,
                };
                let sample = [(2, y), (24, y)];
                match dash {
                    Dash::Solid => area.draw(&PathElement::new(sample, style)),
                    Dash::Dashed { on, off, .. } => {
                        area.draw(&DashedPathElement::new(sample, on, off, style))
                    }
                }
                .map_err(plot_error)?;
            }
            LegendSample::Mark { color, mark } => {
                let style = ShapeStyle {
                    color: color.to_rgba(),
                    filled: false,
                    stroke_width: 1,
                };
                match mark {
                    Mark::Circle => area.draw(&Circle::new((13, y), 3, style)),
                    Mark::Cross => area.draw(&Cross::new((13, y), 3, style)),
                }
                .map_err(plot_error)?;
            }
        }
        area.draw(&Text::new(entry.text.clone(), (30, y), text_style.clone()))
            .map_err(plot_error)?;
    }
    if shown < entries.len() {
        let y = TOP + ROW * shown as i32;
        area.draw(&Text::new(
            format!("+ {} more", entries.len() - shown),
            (30, y),
            text_style.clone(),
        ))
        .map_err(plot_error)?;
    }
    Ok(())
}
