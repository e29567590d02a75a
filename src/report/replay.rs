//! `replay.html`: one self-contained page (inline JS and data, no network) that replays one or
//! more runs on a canvas: the tank, the reference path, the load and vehicle hulls to scale
//! with their headings, the cables coloured by tension and dashed when slack (a chain cable
//! drawn through its nodes, so a slack line shows its shape), snap and break
//! markers, the load's trail, the sea (an arrow for the water's velocity at the load, one for
//! the wind, the waves' elevation at the load in the caption) where the world has one, and live
//! plots of tracking error and tensions. Several runs are overlaid, one colour each.
//!
//! A run is a [`Track`]: read back from a run directory (`log.csv` for the motion,
//! `manifest.json`'s resolved world for the geometry), or recorded from plant states (how
//! `compare --replay` keeps its runs without writing logs). Frames are decimated to at most
//! [`MAX_FPS`] per simulated second; snap and break events are found at the full log rate, so
//! decimation loses none. The page exposes `window.__flotilla` (`ready`, `time()`, `play()`,
//! `pause()`, `seek(t)`, `pixelsNonBlank()`, `errors`) and, with `#autoplay` in the URL,
//! presses play by itself and keeps `<pre id="status">` up to date for headless checks.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::json;

use super::error::{io_error, write_error, ReportError};
use crate::manifest::RunManifest;
use crate::plant::{CableCondition, Environment, PlantState};
use crate::record::{LogSchema, ELEVATION};
use crate::runlog::RunLog;
use crate::trajectory::ReferenceSample;
use crate::world::{Pose2, World};

/// Most frames kept per simulated second.
pub const MAX_FPS: f64 = 30.0;
/// Points of the drawn reference path.
const REFERENCE_POINTS: usize = 400;
const TEMPLATE: &str = include_str!("replay.html");

/// One run's motion at the log rate, with the world that gives its geometry.
#[derive(Debug, Clone)]
pub struct Track {
    /// Legend text (the controller's name).
    pub label: String,
    pub world: World,
    pub t: Vec<f64>,
    /// Reference position.
    pub reference: Vec<[f64; 2]>,
    /// Load pose (x, y, heading).
    pub load: Vec<[f64; 3]>,
    /// Per vehicle, its pose at each sample.
    pub vehicles: Vec<Vec<[f64; 3]>>,
    /// Per cable, its tension (N) at each sample.
    pub tension: Vec<Vec<f64>>,
    /// Per cable, its condition at each sample.
    pub state: Vec<Vec<CableCondition>>,
    /// Per cable, the free nodes of a chain cable (0 for any other cable).
    pub chain_nodes: Vec<usize>,
    /// Per cable, its free nodes' positions, sample after sample (x, y of each node from the
    /// vehicle's end; `NaN` once broken); empty for a cable that is not a chain.
    pub shape: Vec<Vec<f64>>,
    /// The sea at the load as the log has it: (column, values) for those of `load_water_u`,
    /// `load_water_v`, `load_eta`, `wind_u`, `wind_v` the world has, in log order.
    pub sea: Vec<(String, Vec<f64>)>,
    /// The world's log columns, whose sea columns `sea` follows.
    columns: LogSchema,
}

impl Track {
    /// An empty track for `world`'s vehicles and cables.
    pub fn new(label: &str, world: &World) -> Track {
        let n = world.vehicles.len();
        let columns = LogSchema::for_world(world, &[]);
        Track {
            label: label.to_string(),
            world: world.clone(),
            t: Vec::new(),
            reference: Vec::new(),
            load: Vec::new(),
            vehicles: vec![Vec::new(); n],
            tension: vec![Vec::new(); n],
            state: vec![Vec::new(); n],
            chain_nodes: world
                .vehicles
                .iter()
                .map(|v| match v.cable.model {
                    crate::world::CableModel::Chain { segments, .. } => segments - 1,
                    _ => 0,
                })
                .collect(),
            shape: vec![Vec::new(); n],
            sea: columns
                .sea()
                .into_iter()
                .map(|c| (c.to_owned(), Vec::new()))
                .collect(),
            columns,
        }
    }

    /// Appends the sea at the load at the instant of the last [`Track::push`] (the columns
    /// the world has; nothing for a still, windless world).
    pub fn push_environment(&mut self, e: &Environment) {
        for ((_, values), v) in self.sea.iter_mut().zip(self.columns.sea_values(e)) {
            values.push(v);
        }
    }

    /// Appends the plant state `s` and the reference `r` at the same instant.
    pub fn push(&mut self, s: &PlantState, r: &ReferenceSample) {
        let pose = |b: &crate::plant::BodyState| [b.position.x, b.position.y, b.heading];
        self.t.push(s.t);
        self.reference.push([r.position.x, r.position.y]);
        self.load.push(pose(&s.load));
        for (v, b) in self.vehicles.iter_mut().zip(&s.vehicles) {
            v.push(pose(b));
        }
        for ((ten, st), c) in self.tension.iter_mut().zip(&mut self.state).zip(&s.cables) {
            ten.push(c.tension);
            st.push(c.condition);
        }
        for (c, shape) in self.shape.iter_mut().enumerate() {
            let nodes = s.cable_nodes.get(c).map_or(&[][..], |v| &v[..]);
            for k in 0..self.chain_nodes[c] {
                let p = nodes.get(k).map_or([f64::NAN; 2], |p| [p.x, p.y]);
                shape.extend(p);
            }
        }
    }

    /// The track of a run log, with `world` for the geometry.
    pub fn from_log(label: &str, world: &World, log: &RunLog) -> Track {
        let zip3 = |a: &[f64], b: &[f64], c: &[f64]| -> Vec<[f64; 3]> {
            a.iter()
                .zip(b)
                .zip(c)
                .map(|((x, y), h)| [*x, *y, *h])
                .collect()
        };
        let body = |b: &crate::runlog::BodySeries| zip3(&b.x, &b.y, &b.heading);
        Track {
            label: label.to_string(),
            world: world.clone(),
            t: log.t.clone(),
            reference: log
                .ref_x
                .iter()
                .zip(&log.ref_y)
                .map(|(x, y)| [*x, *y])
                .collect(),
            load: body(&log.load),
            vehicles: log.vehicles.iter().map(|v| body(&v.body)).collect(),
            tension: log.cables.iter().map(|c| c.tension.clone()).collect(),
            state: log.cables.iter().map(|c| c.state.clone()).collect(),
            chain_nodes: log
                .cables
                .iter()
                .map(|c| c.chain.as_ref().map_or(0, |ch| ch.nodes.len()))
                .collect(),
            shape: log
                .cables
                .iter()
                .map(|c| match &c.chain {
                    Some(ch) => (0..log.len())
                        .flat_map(|i| ch.nodes.iter().flat_map(move |(x, y)| [x[i], y[i]]))
                        .collect(),
                    None => Vec::new(),
                })
                .collect(),
            sea: log.sea.clone(),
            columns: LogSchema::for_world(world, &[]),
        }
    }

    /// Reads a run directory written by `flotilla run`: the world from `manifest.json`, the
    /// motion from `log.csv`; the label is the manifest's controller.
    pub fn from_run_dir(dir: &Path) -> Result<Track, ReportError> {
        let manifest = read_manifest(dir)?;
        let world = &manifest.world;
        let log = RunLog::read(&dir.join("log.csv"))?;
        let label = manifest.controller.clone();
        if log.vehicles.len() != world.vehicles.len() || log.cables.len() != world.vehicles.len() {
            return Err(ReportError::Format(format!(
                "{}: log.csv has {} vehicle(s) and {} cable(s), the manifest's world {}",
                dir.display(),
                log.vehicles.len(),
                log.cables.len(),
                world.vehicles.len()
            )));
        }
        Ok(Track::from_log(&label, world, &log))
    }
}

/// Reads `manifest.json` of a run directory.
pub fn read_manifest(dir: &Path) -> Result<RunManifest, ReportError> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(|e| io_error(e, "cannot read", &path))?;
    serde_json::from_str(&text)
        .map_err(|e| ReportError::Format(format!("{}: not a run manifest: {e}", path.display())))
}

/// A number for the page: `decimals` after the point, trailing zeros dropped; `null` when it
/// is not finite or beyond ±1e9 (a diverged run), which the page draws as a gap.
fn num(out: &mut String, v: f64, decimals: usize) {
    if !v.is_finite() || v.abs() > 1e9 {
        out.push_str("null");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{v:.decimals$}");
    if out[start..].contains('.') {
        while out.ends_with('0') {
            out.pop();
        }
        if out.ends_with('.') {
            out.pop();
        }
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// A JSON array of `values` written with [`num`].
fn array(values: impl Iterator<Item = f64>, decimals: usize) -> String {
    let mut s = String::from("[");
    for (k, v) in values.enumerate() {
        if k > 0 {
            s.push(',');
        }
        num(&mut s, v, decimals);
    }
    s.push(']');
    s
}

/// Decimals that resolve `scale` to about four significant digits.
fn decimals_for(scale: f64) -> usize {
    if scale > 0.0 && scale.is_finite() {
        (4 - scale.log10().floor() as i64).clamp(0, 12) as usize
    } else {
        4
    }
}

/// Sample stride that keeps at most [`MAX_FPS`] frames per simulated second.
fn stride(t: &[f64]) -> usize {
    if t.len() < 2 {
        return 1;
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if dt > 0.0 && dt.is_finite() {
        // the tolerance keeps 120 Hz at a stride of 4 despite rounding in the times
        ((1.0 / dt) / MAX_FPS - 1e-6).ceil().max(1.0) as usize
    } else {
        1
    }
}

/// One run as the page's JSON (numbers already formatted), with the largest finite tension.
fn run_json(track: &Track, index: usize, pos_dec: usize, out: &mut String) -> f64 {
    let w = &track.world;
    let k = stride(&track.t);
    let frames: Vec<usize> = (0..track.t.len()).step_by(k).collect();
    let pick = |f: &dyn Fn(usize) -> f64, dec: usize| array(frames.iter().map(|&i| f(i)), dec);
    let pose = |p: &[[f64; 3]]| {
        let mut s = String::from("[");
        for (k, &i) in frames.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            num(&mut s, p[i][0], pos_dec);
            s.push(',');
            num(&mut s, p[i][1], pos_dec);
            s.push(',');
            num(&mut s, p[i][2], 3);
        }
        s.push(']');
        s
    };
    let peak = track
        .tension
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let tdec = decimals_for(peak);
    let error = |i: usize| {
        let (l, r) = (track.load[i], track.reference[i]);
        (l[0] - r[0]).hypot(l[1] - r[1])
    };
    // events at the full log rate: slack → taut is a snap, → broken a break
    let mut events = Vec::new();
    for (c, states) in track.state.iter().enumerate() {
        let v = &w.vehicles[c];
        for i in 1..states.len() {
            let kind = match (states[i - 1], states[i]) {
                (CableCondition::Slack, CableCondition::Taut) => "snap",
                (a, CableCondition::Broken) if a != CableCondition::Broken => "break",
                _ => continue,
            };
            let at = |p: [f64; 3], attach: [f64; 2]| {
                Pose2 {
                    x: p[0],
                    y: p[1],
                    heading: p[2],
                }
                .transform(attach)
            };
            let a = at(track.load[i], v.cable.load_point(&w.load));
            let b = at(track.vehicles[c][i], v.cable.vehicle_attach);
            let mut e = String::from("[");
            num(&mut e, track.t[i], 4);
            let _ = write!(e, ",{c},\"{kind}\",");
            num(&mut e, 0.5 * (a[0] + b[0]), pos_dec);
            e.push(',');
            num(&mut e, 0.5 * (a[1] + b[1]), pos_dec);
            e.push(']');
            events.push((track.t[i], e));
        }
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let meta = json!({
        "label": track.label,
        "index": index,
        "load_hull": w.load.hull,
        "vehicle_hulls": w.vehicles.iter().map(|v| v.hull).collect::<Vec<_>>(),
        "vehicle_attach": w.vehicles.iter().map(|v| v.cable.vehicle_attach).collect::<Vec<_>>(),
        "load_attach": w.vehicles.iter().map(|v| v.cable.load_point(&w.load)).collect::<Vec<_>>(),
        "cable_length": w.vehicles.iter().map(|v| v.cable.length).collect::<Vec<_>>(),
    });
    let meta = meta.to_string();
    out.push_str(&meta[..meta.len() - 1]);
    let _ = write!(out, ",\"t\":{}", pick(&|i| track.t[i], 4));
    let _ = write!(
        out,
        ",\"ref\":{}",
        array(
            frames
                .iter()
                .flat_map(|&i| [track.reference[i][0], track.reference[i][1]]),
            pos_dec
        )
    );
    let _ = write!(out, ",\"load\":{}", pose(&track.load));
    let vehicles: Vec<String> = track.vehicles.iter().map(|v| pose(v)).collect();
    let _ = write!(out, ",\"vehicles\":[{}]", vehicles.join(","));
    let tension: Vec<String> = track
        .tension
        .iter()
        .map(|c| pick(&|i| c[i], tdec))
        .collect();
    let _ = write!(out, ",\"tension\":[{}]", tension.join(","));
    let states: Vec<String> = track
        .state
        .iter()
        .map(|c| {
            let s: String = frames
                .iter()
                .map(|&i| match c[i] {
                    CableCondition::Taut => 't',
                    CableCondition::Slack => 's',
                    CableCondition::Broken => 'b',
                })
                .collect();
            format!("\"{s}\"")
        })
        .collect();
    let _ = write!(out, ",\"state\":[{}]", states.join(","));
    // a chain cable's free nodes per frame, flat (x, y, x, y, ...); null for other cables
    let shapes: Vec<String> = track
        .shape
        .iter()
        .zip(&track.chain_nodes)
        .map(|(v, &n)| {
            if n == 0 {
                return "null".to_string();
            }
            array(
                frames
                    .iter()
                    .flat_map(|&i| v[2 * n * i..2 * n * (i + 1)].iter().copied()),
                pos_dec,
            )
        })
        .collect();
    let _ = write!(out, ",\"shape\":[{}]", shapes.join(","));
    let _ = write!(
        out,
        ",\"shape_nodes\":{}",
        serde_json::to_string(&track.chain_nodes).unwrap_or_else(|_| "[]".into())
    );
    let _ = write!(out, ",\"error\":{}", pick(&error, pos_dec + 1));
    // the sea at the load: velocities to 0.1 mm/s, the elevation to 10 µm
    let sea: Vec<String> = track
        .sea
        .iter()
        .filter(|(_, v)| v.len() == track.t.len())
        .map(|(c, v)| {
            let dec = if c == ELEVATION { 5 } else { 4 };
            format!("{}:{}", json!(c), pick(&|i| v[i], dec))
        })
        .collect();
    let _ = write!(out, ",\"sea\":{{{}}}", sea.join(","));
    let events: Vec<String> = events.into_iter().map(|e| e.1).collect();
    let _ = write!(out, ",\"events\":[{}]}}", events.join(","));
    peak
}

/// The page for `tracks` (overlaid in order; the first gives the tank and the reference).
pub fn render(tracks: &[Track]) -> Result<String, ReportError> {
    let first = tracks
        .first()
        .ok_or_else(|| ReportError::Format("a replay needs at least one run".into()))?;
    let w = &first.world;
    let extent = w.tank.size[0].max(w.tank.size[1]);
    // 0.1 mm in the paper's 3 m tank; coarser in larger tanks
    let pos_dec = decimals_for(extent).min(6);
    let t_end = tracks
        .iter()
        .filter_map(|t| t.t.last().copied())
        .fold(w.simulation.duration, f64::max);
    let reference: Vec<f64> = (0..=REFERENCE_POINTS)
        .flat_map(|k| {
            let p = w
                .reference
                .sample(t_end * k as f64 / REFERENCE_POINTS as f64)
                .position;
            [p.x, p.y]
        })
        .collect();
    let mut runs = String::from("[");
    let mut peak = 0.0f64;
    for (i, t) in tracks.iter().enumerate() {
        if i > 0 {
            runs.push(',');
        }
        peak = peak.max(run_json(t, i, pos_dec, &mut runs));
    }
    runs.push(']');
    let tank = json!({
        "size": w.tank.size,
        "walls": w.tank.walls,
        "wall_thickness": w.tank.wall_thickness,
        "obstacles": w.obstacles.iter().map(|o| o.outline()).collect::<Vec<_>>(),
    });
    let data = format!(
        "{{\"world\":{},\"tank\":{tank},\"max_fps\":{MAX_FPS},\"peak_tension\":{},\"reference\":{},\"runs\":{runs}}}",
        json!(w.name),
        json!(peak),
        array(reference.into_iter(), pos_dec),
    );
    // inside <script>, "</" would end the element; "<\/" is the same JSON string
    let data = data.replace("</", "<\\/");
    let title: String = tracks
        .iter()
        .map(|t| t.label.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    let title = format!("{}: {title}", w.name)
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    Ok(TEMPLATE
        .replacen("__TITLE__", &title, 1)
        .replacen("__DATA__", &data, 1))
}

/// Writes the replay of `tracks` to `out` (a file path); returns its size in bytes.
pub fn write_replay(tracks: &[Track], out: &Path) -> Result<u64, ReportError> {
    let html = render(tracks)?;
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(write_error(parent))?;
    }
    std::fs::write(out, &html).map_err(write_error(out))?;
    Ok(html.len() as u64)
}

/// Reads the run directories and writes their overlaid replay to `out`, by default
/// `RUN_DIR/replay.html` for one run and `replay.html` for several. Returns the path and size.
pub fn replay_run_dirs(
    dirs: &[PathBuf],
    out: Option<PathBuf>,
) -> Result<(PathBuf, u64), ReportError> {
    let tracks = dirs
        .iter()
        .map(|d| Track::from_run_dir(d))
        .collect::<Result<Vec<_>, _>>()?;
    let out = out.unwrap_or_else(|| match dirs {
        [one] => one.join("replay.html"),
        _ => PathBuf::from("replay.html"),
    });
    let size = write_replay(&tracks, &out)?;
    Ok((out, size))
}
