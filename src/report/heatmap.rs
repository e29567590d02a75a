//! Heatmaps of a two-parameter sweep grid as SVG: one panel per controller side by side, a
//! filled rectangle per cell coloured by its value (plotters' viridis map, one scale for all panels) with
//! the value printed in it, the first parameter along x and the second along y (its first value
//! at the bottom). Cells without a value are grey and show `–`. The SVG holds exactly one
//! `<rect>` for the background and one per cell per panel; text is SVG `<text>` (no fonts).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::error::ReportError;
use super::plot::FONT;

/// The grid's axes.
pub struct Grid2 {
    pub x_name: String,
    pub x_labels: Vec<String>,
    pub y_name: String,
    pub y_labels: Vec<String>,
}

/// One controller's panel: values indexed `ix * y_labels.len() + iy`.
pub struct Panel {
    pub title: String,
    pub values: Vec<f64>,
}

/// How values map to colour and text.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// A rate in [0, 1], printed as a percentage, coloured on the fixed range [0, 1].
    Percent,
    /// Any number, printed as `1.23e-3`, coloured from the smallest to the largest value.
    Scientific,
}

const CELL_W: i32 = 76;
const CELL_H: i32 = 34;
const Y_LABELS: i32 = 80;
const GAP: i32 = 24;
const TOP: i32 = 76;
const BOTTOM: i32 = 52;
const NO_VALUE: RGBColor = RGBColor(215, 215, 215);
/// The cell colour for `t` in [0, 1]: plotters' viridis map, dark to light.
fn colour(t: f64) -> RGBColor {
    ViridisRGB::get_color(t.clamp(0.0, 1.0))
}

fn text_of(v: f64, scale: Scale) -> String {
    match (v.is_finite(), scale) {
        (false, _) => "–".into(),
        (true, Scale::Percent) => format!("{:.0}%", 100.0 * v),
        (true, Scale::Scientific) => format!("{v:.2e}"),
    }
}

/// The SVG text of the heatmap.
pub fn render(
    title: &str,
    grid: &Grid2,
    panels: &[Panel],
    scale: Scale,
) -> Result<String, ReportError> {
    let (nx, ny) = (grid.x_labels.len() as i32, grid.y_labels.len() as i32);
    let panel_w = Y_LABELS + nx * CELL_W + GAP;
    let width = (panel_w * panels.len().max(1) as i32 + GAP) as u32;
    let height = (TOP + ny * CELL_H + BOTTOM) as u32;
    let finite = || {
        panels
            .iter()
            .flat_map(|p| p.values.iter().copied())
            .filter(|v| v.is_finite())
    };
    let (lo, hi) = match scale {
        Scale::Percent => (0.0, 1.0),
        Scale::Scientific => (
            finite().fold(f64::INFINITY, f64::min),
            finite().fold(f64::NEG_INFINITY, f64::max),
        ),
    };
    // values spanning decades (errors from mm to m) are coloured on a log scale, or one
    // diverged cell would flatten every other into the same dark shade
    let log = scale == Scale::Scientific && lo > 0.0 && hi / lo > 100.0;
    let t_of = |v: f64| {
        if hi <= lo {
            0.5
        } else if log {
            (v.max(lo).ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    };
    let plot = |e: DrawingAreaErrorKind<_>| ReportError::Plot(e.to_string());
    let centred = |size: u32| {
        TextStyle::from((FONT, size).into_font()).pos(Pos::new(HPos::Center, VPos::Center))
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot)?;
        root.draw(&Text::new(
            title.to_string(),
            (width as i32 / 2, 16),
            centred(16),
        ))
        .map_err(plot)?;
        let range = if finite().next().is_some() {
            format!(
                "colour: {} (dark) to {} (light){}",
                text_of(lo, scale),
                text_of(hi, scale),
                if log { ", log scale" } else { "" }
            )
        } else {
            "no values".into()
        };
        root.draw(&Text::new(range, (width as i32 / 2, 34), centred(11)))
            .map_err(plot)?;
        for (k, p) in panels.iter().enumerate() {
            let x0 = GAP + k as i32 * panel_w + Y_LABELS;
            let y0 = TOP;
            root.draw(&Text::new(
                p.title.clone(),
                (x0 + nx * CELL_W / 2, 56),
                centred(14),
            ))
            .map_err(plot)?;
            for ix in 0..nx {
                for iy in 0..ny {
                    let v = p
                        .values
                        .get((ix * ny + iy) as usize)
                        .copied()
                        .unwrap_or(f64::NAN);
                    let (fill, ink) = if v.is_finite() {
                        let t = t_of(v);
                        (colour(t), if t < 0.55 { WHITE } else { BLACK })
                    } else {
                        (NO_VALUE, BLACK)
                    };
                    let cx = x0 + ix * CELL_W;
                    let cy = y0 + (ny - 1 - iy) * CELL_H;
                    root.draw(&Rectangle::new(
                        [(cx + 1, cy + 1), (cx + CELL_W - 1, cy + CELL_H - 1)],
                        fill.filled(),
                    ))
                    .map_err(plot)?;
                    root.draw(&Text::new(
                        text_of(v, scale),
                        (cx + CELL_W / 2, cy + CELL_H / 2),
                        centred(12).color(&ink),
                    ))
                    .map_err(plot)?;
                }
            }
            let axis = |size| {
                TextStyle::from((FONT, size).into_font()).pos(Pos::new(HPos::Right, VPos::Center))
            };
            for (iy, l) in grid.y_labels.iter().enumerate() {
                let cy = y0 + (ny - 1 - iy as i32) * CELL_H + CELL_H / 2;
                root.draw(&Text::new(l.clone(), (x0 - 6, cy), axis(11)))
                    .map_err(plot)?;
            }
            root.draw(&Text::new(
                format!("{} ↑", grid.y_name),
                (x0 - 6, y0 - 8),
                axis(12),
            ))
            .map_err(plot)?;
            let base = y0 + ny * CELL_H;
            for (ix, l) in grid.x_labels.iter().enumerate() {
                let cx = x0 + ix as i32 * CELL_W + CELL_W / 2;
                root.draw(&Text::new(l.clone(), (cx, base + 12), centred(11)))
                    .map_err(plot)?;
            }
            root.draw(&Text::new(
                format!("{} →", grid.x_name),
                (x0 + nx * CELL_W / 2, base + 34),
                centred(12),
            ))
            .map_err(plot)?;
        }
        root.present().map_err(plot)?;
    }
    Ok(svg)
}
