//! The six panels of the reference paper's Fig. 2, drawn as SVG from a run's `log.csv`:
//! trajectories, yaw rates, speeds, cable lengths, torques and surge forces.
//!
//! Columns are found by header name (unknown ones are ignored). Non-finite samples, and the
//! astronomically large ones of a diverged run (beyond ±1e150), break a line instead of being
//! drawn. Long logs are decimated to what the ~400 px wide plot can show (per-pixel-column
//! minimum and maximum, duplicate pixels dropped), so file sizes stay bounded whatever the log's
//! length. Cable samples are marked ○ when slack and × when broken. Text is emitted as SVG
//! `<text>` elements, so no font files are needed. The same log gives the same bytes.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::plant::CableCondition;

/// Why the figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Reading the log or writing a panel failed; the message names the file.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// The log is malformed (missing column, wrong field count, non-numeric value, …).
    #[error("malformed log: {0}")]
    Format(String),
    /// The plotting library failed.
    #[error("plotting failed: {0}")]
    Plot(String),
}

/// Writes the six panels of the paper's Fig. 2 for the run whose log is `log_csv` into `out_dir`:
/// fig2_trajectories.svg (reference dotted, load solid, each vehicle; x east, y north, equal axis scale),
/// fig2_angular_velocities.svg (each vehicle's yaw rate r and the load's, rad/s vs t),
/// fig2_speeds.svg (each vehicle's and the load's speed |v|, m/s vs t),
/// fig2_cable_lengths.svg (distance between attach points per cable, m vs t, with the slack samples marked),
/// fig2_torques.svg (each vehicle's applied torque tau_app, dashed requested tau_req, N m vs t),
/// fig2_forces.svg (each vehicle's applied surge force f_app, dashed requested f_req, N vs t).
/// Returns the paths written.
///
/// `out_dir` is created if missing. A log with a header and no rows gives empty axes.
pub fn write_fig2(log_csv: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let log = read_log(log_csv)?;
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(e, "cannot create", out_dir))?;
    let panels = [
        trajectories(&log),
        angular_velocities(&log),
        speeds(&log),
        cable_lengths(&log),
        wrench_panel(&log, Wrench::Torque),
        wrench_panel(&log, Wrench::Force),
    ];
    let mut written = Vec::with_capacity(panels.len());
    for panel in &panels {
        let svg = render(panel)?;
        let path = out_dir.join(panel.file);
        std::fs::write(&path, svg).map_err(|e| io_error(e, "cannot write", &path))?;
        written.push(path);
    }
    Ok(written)
}

/// An i/o error that names what failed on which file.
pub(crate) fn io_error(e: std::io::Error, what: &str, path: &Path) -> ReportError {
    ReportError::Io(std::io::Error::new(
        e.kind(),
        format!("{what} {}: {e}", path.display()),
    ))
}

// ---------------------------------------------------------------------------------------------
// Reading the log
// ---------------------------------------------------------------------------------------------

/// Positions in [`Columns::num`] of one body's columns.
pub(crate) struct BodyCols {
    pub(crate) x: usize,
    pub(crate) y: usize,
    pub(crate) vx: usize,
    pub(crate) vy: usize,
    pub(crate) r: usize,
}

struct VehicleCols {
    body: BodyCols,
    f_req: usize,
    tau_req: usize,
    f_app: usize,
    tau_app: usize,
}

struct CableCols {
    length: usize,
    /// Position in [`Log::states`].
    state: usize,
}

/// The columns Fig. 2 needs, one vector per column.
struct Log {
    t: usize,
    ref_x: usize,
    ref_y: usize,
    load: BodyCols,
    vehicles: Vec<VehicleCols>,
    cables: Vec<CableCols>,
    num: Vec<Vec<f64>>,
    states: Vec<Vec<CableCondition>>,
}

impl Log {
    fn col(&self, i: usize) -> &[f64] {
        &self.num[i]
    }
}

/// The columns of a `log.csv` that a reader picked by header name: numbers in
/// [`Columns::num`] and cable states in [`Columns::states`], both in the order picked.
pub(crate) struct Columns<T> {
    /// What the pick returned (typically the positions of the picked columns).
    pub(crate) picked: T,
    pub(crate) num: Vec<Vec<f64>>,
    pub(crate) states: Vec<Vec<CableCondition>>,
}

/// Maps the columns a reader needs to their position in a CSV row.
pub(crate) struct Schema<'h> {
    file: &'h Path,
    index: HashMap<&'h str, usize>,
    num: Vec<(usize, String)>,
    states: Vec<(usize, String)>,
}

impl<'h> Schema<'h> {
    pub(crate) fn find(&self, name: &str) -> Result<usize, ReportError> {
        self.index.get(name).copied().ok_or_else(|| {
            ReportError::Format(format!(
                "{}: missing column `{name}` in the header",
                self.file.display()
            ))
        })
    }

    /// Picks the numeric column `name`; returns its position in [`Columns::num`].
    pub(crate) fn num(&mut self, name: &str) -> Result<usize, ReportError> {
        let at = self.find(name)?;
        self.num.push((at, name.to_owned()));
        Ok(self.num.len() - 1)
    }

    /// Picks the cable-state column `name`; returns its position in [`Columns::states`].
    pub(crate) fn state(&mut self, name: &str) -> Result<usize, ReportError> {
        let at = self.find(name)?;
        self.states.push((at, name.to_owned()));
        Ok(self.states.len() - 1)
    }

    pub(crate) fn body(&mut self, prefix: &str) -> Result<BodyCols, ReportError> {
        Ok(BodyCols {
            x: self.num(&format!("{prefix}_x"))?,
            y: self.num(&format!("{prefix}_y"))?,
            vx: self.num(&format!("{prefix}_vx"))?,
            vy: self.num(&format!("{prefix}_vy"))?,
            r: self.num(&format!("{prefix}_r"))?,
        })
    }
}

/// How many columns are named `{prefix}{i}{suffix}` with `i` a canonical decimal index.
pub(crate) fn count_indexed(names: &[&str], prefix: &str, suffix: &str) -> usize {
    names
        .iter()
        .filter(|n| {
            n.strip_prefix(prefix)
                .and_then(|rest| rest.strip_suffix(suffix))
                .and_then(|i| i.parse::<usize>().ok().filter(|v| v.to_string() == i))
                .is_some()
        })
        .count()
}

/// Shortens a field for an error message.
fn excerpt(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if out.len() < s.len() {
        out.push('…');
    }
    out
}

fn read_log(path: &Path) -> Result<Log, ReportError> {
    let c = read_columns(path, |schema, names| {
        let t = schema.num("t")?;
        let ref_x = schema.num("ref_x")?;
        let ref_y = schema.num("ref_y")?;
        let load = schema.body("load")?;
        let n_vehicles = count_indexed(names, "v", "_x");
        let mut vehicles = Vec::with_capacity(n_vehicles);
        for i in 0..n_vehicles {
            vehicles.push(VehicleCols {
                body: schema.body(&format!("v{i}"))?,
                f_req: schema.num(&format!("v{i}_f_req"))?,
                tau_req: schema.num(&format!("v{i}_tau_req"))?,
                f_app: schema.num(&format!("v{i}_f_app"))?,
                tau_app: schema.num(&format!("v{i}_tau_app"))?,
            });
        }
        let n_cables = count_indexed(names, "c", "_length");
        let mut cables = Vec::with_capacity(n_cables);
        for i in 0..n_cables {
            cables.push(CableCols {
                length: schema.num(&format!("c{i}_length"))?,
                state: schema.state(&format!("c{i}_state"))?,
            });
        }
        Ok((t, ref_x, ref_y, load, vehicles, cables))
    })?;
    let (t, ref_x, ref_y, load, vehicles, cables) = c.picked;
    Ok(Log {
        t,
        ref_x,
        ref_y,
        load,
        vehicles,
        cables,
        num: c.num,
        states: c.states,
    })
}

/// Reads the `log.csv` at `path`: `pick` chooses the columns by name through the [`Schema`]
/// (it also gets every header name), then every row is parsed into the picked columns. Errors
/// name the file and the line or column.
pub(crate) fn read_columns<T>(
    path: &Path,
    pick: impl FnOnce(&mut Schema<'_>, &[&str]) -> Result<T, ReportError>,
) -> Result<Columns<T>, ReportError> {
    let file = File::open(path).map_err(|e| io_error(e, "cannot open", path))?;
    let mut reader = BufReader::new(file);
    let format = |msg: String| ReportError::Format(format!("{}: {msg}", path.display()));
    let mut line_no = 0usize;
    let mut buf = String::new();
    // Reads one line into `buf` (without the line ending); false at end of file.
    let mut next_line = |buf: &mut String, line_no: &mut usize| -> Result<bool, ReportError> {
        buf.clear();
        *line_no += 1;
        match reader.read_line(buf) {
            Ok(0) => Ok(false),
            Ok(_) => {
                while buf.ends_with('\n') || buf.ends_with('\r') {
                    buf.pop();
                }
                Ok(true)
            }
            Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                Err(format(format!("line {line_no} is not valid UTF-8")))
            }
            Err(e) => Err(io_error(e, "cannot read", path)),
        }
    };

    if !next_line(&mut buf, &mut line_no)? {
        return Err(format("empty file, expected a header line".into()));
    }
    let header_line = buf.trim_start_matches('\u{feff}').to_owned();
    let names: Vec<&str> = header_line.split(',').map(str::trim).collect();
    let mut index = HashMap::with_capacity(names.len());
    for (i, n) in names.iter().enumerate() {
        if index.insert(*n, i).is_some() {
            return Err(format(format!("column `{n}` appears twice in the header")));
        }
    }
    let mut schema = Schema {
        file: path,
        index,
        num: Vec::new(),
        states: Vec::new(),
    };
    let picked = pick(&mut schema, &names)?;

    let mut num = vec![Vec::new(); schema.num.len()];
    let mut states = vec![Vec::new(); schema.states.len()];
    while next_line(&mut buf, &mut line_no)? {
        if buf.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = buf.split(',').collect();
        if fields.len() != names.len() {
            return Err(format(format!(
                "line {line_no} has {} fields but the header has {}",
                fields.len(),
                names.len()
            )));
        }
        for ((at, name), column) in schema.num.iter().zip(num.iter_mut()) {
            let field = fields[*at].trim();
            let value = field.parse::<f64>().map_err(|_| {
                format(format!(
                    "line {line_no}, column `{name}`: `{}` is not a number",
                    excerpt(field)
                ))
            })?;
            column.push(value);
        }
        for ((at, name), column) in schema.states.iter().zip(states.iter_mut()) {
            let field = fields[*at].trim();
            column.push(match field {
                "taut" => CableCondition::Taut,
                "slack" => CableCondition::Slack,
                "broken" => CableCondition::Broken,
                other => {
                    let found = excerpt(other);
                    return Err(format(format!(
                        "line {line_no}, column `{name}`: `{found}` is not taut, slack or broken"
                    )));
                }
            });
        }
    }
    Ok(Columns {
        picked,
        num,
        states,
    })
}

// ---------------------------------------------------------------------------------------------
// Panels: what to draw, in data coordinates
// ---------------------------------------------------------------------------------------------

const WIDTH: u32 = 600;
const HEIGHT: u32 = 400;
const LEGEND_WIDTH: u32 = 120;
const MARGIN: u32 = 10;
const X_LABEL_AREA: u32 = 40;
const Y_LABEL_AREA: u32 = 62;
/// Width of the plotting area in pixels: one min/max pair is kept per pixel column.
const PLOT_WIDTH: usize = (WIDTH - LEGEND_WIDTH - 2 * MARGIN - Y_LABEL_AREA) as usize;
/// Most points kept for one trajectory.
const PATH_MAX_POINTS: usize = 1500;
pub(crate) const FONT: &str = "sans-serif";

const REFERENCE: RGBColor = RGBColor(120, 120, 120);
const LOAD: RGBColor = RGBColor(0, 0, 0);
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

fn vehicle_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dash {
    Solid,
    /// Dashes of `on` pixels separated by `off` pixels, at most `max` of them per segment.
    Dashed {
        on: u32,
        off: u32,
        max: u32,
    },
}

const DASHED: Dash = Dash::Dashed {
    on: 7,
    off: 4,
    max: 120,
};
const DOTTED: Dash = Dash::Dashed {
    on: 2,
    off: 4,
    max: 400,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mark {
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

struct Markers {
    color: RGBColor,
    mark: Mark,
    points: Vec<(f64, f64)>,
}

enum LegendSample {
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

struct LegendEntry {
    text: String,
    sample: LegendSample,
}

struct Panel {
    file: &'static str,
    title: &'static str,
    x_desc: &'static str,
    y_desc: &'static str,
    /// Trajectories: one metre is as long on both axes.
    equal_axes: bool,
    /// A fixed x range (time panels: the log's time span); `None` fits the data.
    x_span: Option<(f64, f64)>,
    lines: Vec<Line>,
    markers: Vec<Markers>,
    legend: Vec<LegendEntry>,
}

impl Panel {
    fn new(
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

    fn line(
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

/// Whether a value can be drawn: finite and no larger than 1e150 in magnitude (a diverged
/// run's astronomically large values are skipped like non-finite ones, so that axis spans and
/// pixel coordinates cannot overflow).
fn plottable(v: f64) -> bool {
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
    if (n - 1) % stride != 0 {
        out.push(run[n - 1]);
    }
    out
}

fn time_series(log: &Log, values: impl Iterator<Item = f64>) -> Vec<Vec<(f64, f64)>> {
    finite_runs(log.col(log.t).iter().copied().zip(values))
        .into_iter()
        .map(|run| min_max_decimate(run, PLOT_WIDTH))
        .collect()
}

fn path_series(xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
    finite_runs(xs.iter().copied().zip(ys.iter().copied()))
        .into_iter()
        .map(|run| stride_decimate(run, PATH_MAX_POINTS))
        .collect()
}

fn speed<'a>(log: &'a Log, body: &BodyCols) -> impl Iterator<Item = f64> + 'a {
    let vx = log.col(body.vx);
    let vy = log.col(body.vy);
    vx.iter().zip(vy).map(|(a, b)| a.hypot(*b))
}

/// The finite time span of the log, for the x axis of the time panels.
fn time_span(log: &Log) -> Option<(f64, f64)> {
    finite_range(log.col(log.t).iter().copied())
}

fn time_panel(log: &Log, file: &'static str, title: &'static str, y_desc: &'static str) -> Panel {
    let mut p = Panel::new(file, title, "t (s)", y_desc);
    p.x_span = time_span(log);
    p
}

fn trajectories(log: &Log) -> Panel {
    let mut p = Panel::new(
        "fig2_trajectories.svg",
        "Trajectories",
        "x, east (m)",
        "y, north (m)",
    );
    p.equal_axes = true;
    p.line(
        Some("reference".into()),
        REFERENCE,
        2,
        DOTTED,
        path_series(log.col(log.ref_x), log.col(log.ref_y)),
    );
    p.line(
        Some("load".into()),
        LOAD,
        2,
        Dash::Solid,
        path_series(log.col(log.load.x), log.col(log.load.y)),
    );
    for (i, v) in log.vehicles.iter().enumerate() {
        p.line(
            Some(format!("vehicle {i}")),
            vehicle_color(i),
            1,
            Dash::Solid,
            path_series(log.col(v.body.x), log.col(v.body.y)),
        );
    }
    p
}

fn angular_velocities(log: &Log) -> Panel {
    let mut p = time_panel(
        log,
        "fig2_angular_velocities.svg",
        "Angular velocities",
        "yaw rate r (rad/s)",
    );
    p.line(
        Some("load".into()),
        LOAD,
        2,
        Dash::Solid,
        time_series(log, log.col(log.load.r).iter().copied()),
    );
    for (i, v) in log.vehicles.iter().enumerate() {
        p.line(
            Some(format!("vehicle {i}")),
            vehicle_color(i),
            1,
            Dash::Solid,
            time_series(log, log.col(v.body.r).iter().copied()),
        );
    }
    p
}

fn speeds(log: &Log) -> Panel {
    let mut p = time_panel(log, "fig2_speeds.svg", "Speeds", "speed |v| (m/s)");
    p.line(
        Some("load".into()),
        LOAD,
        2,
        Dash::Solid,
        time_series(log, speed(log, &log.load)),
    );
    for (i, v) in log.vehicles.iter().enumerate() {
        p.line(
            Some(format!("vehicle {i}")),
            vehicle_color(i),
            1,
            Dash::Solid,
            time_series(log, speed(log, &v.body)),
        );
    }
    p
}

/// Keeps markers at least `spacing` pixels apart along the time axis of a `PLOT_WIDTH` plot.
fn thin_markers(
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

fn cable_lengths(log: &Log) -> Panel {
    let mut p = time_panel(
        log,
        "fig2_cable_lengths.svg",
        "Cable lengths (distance between attach points)",
        "length (m)",
    );
    // Cable i joins vehicle i to the load when there is one cable per vehicle.
    let per_vehicle = log.cables.len() == log.vehicles.len();
    let t = log.col(log.t);
    let mut any = [false; 2];
    for (i, c) in log.cables.iter().enumerate() {
        let color = vehicle_color(i);
        let label = if per_vehicle {
            format!("vehicle {i}")
        } else {
            format!("cable {i}")
        };
        let length = log.col(c.length);
        p.line(
            Some(label),
            color,
            1,
            Dash::Solid,
            time_series(log, length.iter().copied()),
        );
        let states = &log.states[c.state];
        for (k, (wanted, mark)) in [
            (CableCondition::Slack, Mark::Circle),
            (CableCondition::Broken, Mark::Cross),
        ]
        .into_iter()
        .enumerate()
        {
            let points: Vec<(f64, f64)> = t
                .iter()
                .zip(length)
                .zip(states)
                .filter(|((t, l), s)| **s == wanted && plottable(**t) && plottable(**l))
                .map(|((t, l), _)| (*t, *l))
                .collect();
            if points.is_empty() {
                continue;
            }
            any[k] = true;
            p.markers.push(Markers {
                color,
                mark,
                points: thin_markers(points, p.x_span, 4.0),
            });
        }
    }
    if any[0] {
        p.legend.push(LegendEntry {
            text: "slack".into(),
            sample: LegendSample::Mark {
                color: LOAD,
                mark: Mark::Circle,
            },
        });
    }
    if any[1] {
        p.legend.push(LegendEntry {
            text: "broken".into(),
            sample: LegendSample::Mark {
                color: LOAD,
                mark: Mark::Cross,
            },
        });
    }
    p
}

#[derive(Debug, Clone, Copy)]
enum Wrench {
    Torque,
    Force,
}

fn wrench_panel(log: &Log, which: Wrench) -> Panel {
    let mut p = match which {
        Wrench::Torque => time_panel(
            log,
            "fig2_torques.svg",
            "Yaw torques (applied solid, requested dashed)",
            "torque (N m)",
        ),
        Wrench::Force => time_panel(
            log,
            "fig2_forces.svg",
            "Surge forces (applied solid, requested dashed)",
            "force (N)",
        ),
    };
    for (i, v) in log.vehicles.iter().enumerate() {
        let (applied, requested) = match which {
            Wrench::Torque => (v.tau_app, v.tau_req),
            Wrench::Force => (v.f_app, v.f_req),
        };
        let color = vehicle_color(i);
        p.line(
            None,
            color,
            1,
            DASHED,
            time_series(log, log.col(requested).iter().copied()),
        );
        p.line(
            Some(format!("vehicle {i}")),
            color,
            1,
            Dash::Solid,
            time_series(log, log.col(applied).iter().copied()),
        );
    }
    if !log.vehicles.is_empty() {
        p.legend.push(LegendEntry {
            text: "requested".into(),
            sample: LegendSample::Line {
                color: LOAD,
                width: 1,
                dash: DASHED,
            },
        });
    }
    p
}

// ---------------------------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------------------------

fn plot_error(e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot(e.to_string())
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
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

/// Cuts a run into dashes `on` pixels long separated by `off` pixels, measured along the
/// drawn curve; the pattern is stretched so there are at most `max` dashes.
fn dashes(
    run: &[(f64, f64)],
    to_px: &impl Fn(&(f64, f64)) -> (i32, i32),
    on: f64,
    off: f64,
    max: f64,
) -> Vec<Vec<(f64, f64)>> {
    let px: Vec<(f64, f64)> = run
        .iter()
        .map(|p| {
            let (x, y) = to_px(p);
            (f64::from(x), f64::from(y))
        })
        .collect();
    let total: f64 = px
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    let stretch = (total / ((on + off) * max)).max(1.0);
    let (on, off) = (on * stretch, off * stretch);
    let lerp =
        |a: (f64, f64), b: (f64, f64), f: f64| (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f);

    let mut out = Vec::new();
    let mut current = vec![run[0]];
    let mut drawing = true;
    let mut left = on; // pixels left in the current dash or gap
    for k in 1..run.len() {
        let seg = (px[k].0 - px[k - 1].0).hypot(px[k].1 - px[k - 1].1);
        let mut used = 0.0; // pixels of this segment already consumed
        while seg - used > left {
            used += left;
            let at = lerp(run[k - 1], run[k], used / seg);
            if drawing {
                current.push(at);
                out.push(std::mem::take(&mut current));
                left = off;
            } else {
                current.push(at);
                left = on;
            }
            drawing = !drawing;
        }
        left -= seg - used;
        if drawing {
            current.push(run[k]);
        }
    }
    if drawing && current.len() > 1 {
        out.push(current);
    }
    out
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
                        let pieces =
                            dashes(&run, &to_px, f64::from(on), f64::from(off), f64::from(max));
                        chart
                            .draw_series(pieces.into_iter().map(|d| PathElement::new(d, style)))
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
                let pieces: Vec<(i32, i32)> = match dash {
                    Dash::Solid => vec![(2, 24)],
                    Dash::Dashed { on, off, .. } => {
                        let (on, off) = (on as i32, off as i32);
                        (0..)
                            .map(|j| (2 + j * (on + off), 2 + j * (on + off) + on))
                            .take_while(|(a, _)| *a < 24)
                            .map(|(a, b)| (a, b.min(24)))
                            .collect()
                    }
                };
                for (a, b) in pieces {
                    area.draw(&PathElement::new(vec![(a, y), (b, y)], style))
                        .map_err(plot_error)?;
                }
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

/// One controller's curves for the `compare` overlays.
pub struct Overlay {
    pub label: String,
    /// Load path (x, y) in metres.
    pub path: Vec<(f64, f64)>,
    /// Tracking error (t, ‖p − p_ref‖) in seconds and metres.
    pub error: Vec<(f64, f64)>,
}

/// Writes `trajectories.svg` (the reference dotted and every overlay's load path, equal axes)
/// and `errors.svg` (each overlay's tracking error over time) into `out_dir`.
pub fn write_overlays(
    reference: &[(f64, f64)],
    overlays: &[Overlay],
    out_dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(e, "cannot create", out_dir))?;
    let split = |pts: &[(f64, f64)]| -> (Vec<f64>, Vec<f64>) { pts.iter().copied().unzip() };
    let mut paths = Panel::new(
        "trajectories.svg",
        "Load paths",
        "x, east (m)",
        "y, north (m)",
    );
    paths.equal_axes = true;
    let (rx, ry) = split(reference);
    paths.line(
        Some("reference".into()),
        REFERENCE,
        2,
        DOTTED,
        path_series(&rx, &ry),
    );
    let mut errors = Panel::new("errors.svg", "Tracking error", "t (s)", "error (m)");
    errors.x_span = finite_range(overlays.iter().flat_map(|o| o.error.iter().map(|p| p.0)));
    for (i, o) in overlays.iter().enumerate() {
        let (x, y) = split(&o.path);
        paths.line(
            Some(o.label.clone()),
            vehicle_color(i),
            1,
            Dash::Solid,
            path_series(&x, &y),
        );
        let series = finite_runs(o.error.iter().copied())
            .into_iter()
            .map(|run| min_max_decimate(run, PLOT_WIDTH))
            .collect();
        errors.line(
            Some(o.label.clone()),
            vehicle_color(i),
            1,
            Dash::Solid,
            series,
        );
    }
    let mut written = Vec::new();
    for panel in [&paths, &errors] {
        let svg = render(panel)?;
        let path = out_dir.join(panel.file);
        std::fs::write(&path, svg).map_err(|e| io_error(e, "cannot write", &path))?;
        written.push(path);
    }
    Ok(written)
}
