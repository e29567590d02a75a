//! `flotilla sweep` and `flotilla merge`: Monte-Carlo and grid parameter sweeps over a base
//! world, in parallel, resumable, shardable across machines.
//!
//! # The spec file (TOML, strict: unknown keys and non-finite numbers are errors)
//!
//! ```toml
//! name = "smoke"                       # optional label (default: the file's stem)
//! world = "../worlds/paper_tank.toml"  # the base world, relative to this file
//! set = ["simulation.duration=3.0"]    # overrides for every run (`run --set` syntax)
//! controllers = ["geometric", "formation_pd"]   # registry names
//! seeds = 2                            # world seeds (replicates) per cell, draw and controller
//! seed = 7                             # the sweep seed (u64)
//! draws = 1                            # random draws per grid cell (with random parameters)
//!
//! [success]                            # always: completed and no cable broken, plus
//! settled_rms_max = 0.05               # tracking_rms_settled_m < this (default 0.05 m)
//! slack_fraction_settled_max = 0.2     # optional; also settled_max_error_max, peak_tension_max
//!
//! [[param]]                            # a grid axis
//! name = "load_mass"                   # the CSV column and axis label
//! key = "load.mass"                    # a `--set` path
//! values = [0.08, 0.12]                # or linspace = { start = 0.0, stop = 0.1, num = 3 }
//!
//! [[param]]                            # several keys, one value
//! name = "slack"
//! keys = ["vehicles.0.start.slack", "vehicles.1.start.slack"]
//! linspace = { start = 0.0, stop = 0.1, num = 2 }
//!
//! [[param]]                            # a random parameter through a template
//! name = "current"
//! key = "water.current"
//! template = "{kind=\"uniform\",velocity=[{},0.0]}"   # every `{}` becomes the value
//! uniform = { low = 0.0, high = 0.02 } # or normal = { mean, std }, log_uniform = { low, high }
//! ```
//!
//! Grid parameters (`values`, `linspace`) form a Cartesian product, the *cells* (the last
//! parameter varies fastest). Random parameters (`uniform`, `normal`, `log_uniform`) take
//! `draws` values per cell. Runs are enumerated cell, draw, seed replicate, controller
//! (controller fastest): run index = ((cell·draws + draw)·seeds + replicate)·controllers +
//! controller. From the sweep seed through ChaCha8: the world seed (`simulation.seed`) of a run
//! is the first word of stream `run index / controllers`, and the random draws of (cell, draw)
//! come from stream 2^63 + cell·draws + draw. So every controller meets the same worlds
//! (common random numbers), the replicates of a draw share its parameter values, and nothing
//! depends on the thread count or the order of the runs. Every (cell, draw) world is checked
//! with `load_world` before any run starts.
//!
//! # Outputs (`--out DIR`)
//!
//! - `results.csv`: a row per run: `run, cell, draw, controller, seed`, each parameter, `success`,
//!   then every metric (compare's flattening without the wall-clock columns, the controller's
//!   flags in one `controller_flags` column as `name=count;...`). Rows are appended as runs end
//!   and the file is rewritten sorted by run index at the end, so it is the same bytes whatever
//!   `--jobs`, interruptions and shards.
//! - `sweep.json`: the spec (and its hash with the base world's text), run counts, the shard.
//! - `summary.md`: per controller and cell, runs, success rate, median and p90 of the key
//!   metrics, and an overall line per controller.
//! - With exactly two grid parameters, `heatmap_<metric>.svg` for `success_rate`,
//!   `tracking_rms_settled_m` and `slack_fraction` (medians): one panel per controller, side by
//!   side, the first grid parameter along x, the second along y.
//!
//! Rerunning on the same `--out` resumes: rows already in `results.csv` are kept (a truncated
//! last line is dropped) and only the other runs are done; a directory written by another spec
//! (or shard) is refused. `--shard K/N` does the runs with index % N == K; `merge` joins shard
//! directories into what one unsharded sweep writes, refusing mixed specs, duplicates and gaps.

pub mod spec;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde_json::json;

pub use spec::{Plan, RunId, SpecError};

use crate::compare::{columns, median, stand_in};
use crate::control::registry::Registry;
use crate::metrics::Metrics;
use crate::runner::Episode;
use crate::world::{Model, WorldError};

/// Why a sweep or merge stopped: bad input (exit 2) or an I/O failure (exit 1).
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    Bad(String),
    Io(String),
}

impl SweepError {
    pub fn exit_code(&self) -> u8 {
        match self {
            SweepError::Bad(_) => 2,
            SweepError::Io(_) => 1,
        }
    }
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepError::Bad(m) | SweepError::Io(m) => f.write_str(m),
        }
    }
}

impl From<SpecError> for SweepError {
    fn from(e: SpecError) -> Self {
        SweepError::Bad(e.0)
    }
}

fn io_err(what: &str, path: &Path) -> impl FnOnce(std::io::Error) -> SweepError {
    let what = format!("{what} {}", path.display());
    move |e| SweepError::Io(format!("{what}: {e}"))
}

/// `--shard K/N`: this process does the runs with index % N == K.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: u64,
    pub n: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("--shard `{s}`: {why}");
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 0/4"))?;
        let k: u64 = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be ≥ 1"));
        }
        if k >= n {
            return Err(bad("K must satisfy 0 ≤ K < N (K is 0-based)"));
        }
        Ok(Shard { k, n })
    }
}

/// What a sweep or merge did.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub total: u64,
    pub in_shard: u64,
    /// Runs found already done in `results.csv`.
    pub skipped: u64,
    /// Runs simulated by this invocation.
    pub executed: u64,
    /// Per controller: (name, runs, successes).
    pub overall: Vec<(String, u64, u64)>,
    pub files: Vec<PathBuf>,
}

/// Columns of `Metrics` that are wall-clock and so not reproducible.
const WALL_CLOCK: [&str; 2] = ["wall_time_s", "real_time_factor"];

/// A run's metric columns for `results.csv`: compare's flattening without the wall clock, the
/// controller's flags gathered in one `controller_flags` column.
fn metric_columns(m: &Metrics) -> Vec<(String, String)> {
    let mut flags = Vec::new();
    let mut out: Vec<(String, String)> = columns(m)
        .into_iter()
        .filter_map(|(k, v)| {
            if WALL_CLOCK.contains(&k.as_str()) {
                None
            } else if let Some(f) = k.strip_prefix("flag_") {
                flags.push(format!("{f}={v}"));
                None
            } else {
                Some((k, v.replace(['\n', '\r'], " ")))
            }
        })
        .collect();
    out.push(("controller_flags".into(), flags.join(";")));
    out
}

/// The checked sweep: the plan, the base world's text, every (cell, draw) world and values.
struct Prepared {
    plan: Plan,
    hash: String,
    worlds: Vec<Model>,
    values: Vec<Vec<toml::Value>>,
    header: Vec<String>,
}

fn world_problems(e: &WorldError) -> String {
    e.problems.iter().map(|p| format!("\n  {p}")).collect()
}

/// `vehicles[0].start.slack` → `vehicles.0.start.slack`, to match `--set` keys.
fn dotted(field: &str) -> String {
    field.replace('[', ".").replace(']', "")
}

fn prepare(spec_path: &Path, reg: &Registry) -> Result<Prepared, SweepError> {
    let plan = Plan::load(spec_path, reg)?;
    let file = spec_path.display();
    let world_path = plan.world_path();
    let world_text = std::fs::read_to_string(&world_path).map_err(|e| {
        SweepError::Bad(format!(
            "{file}: world: cannot read {}: {e}",
            world_path.display()
        ))
    })?;
    Model::load(&world_path, &plan.spec.set, reg).map_err(|e| {
        SweepError::Bad(format!(
            "{file}: the base world with `set` is invalid:{}",
            world_problems(&e)
        ))
    })?;
    let draws = plan.spec.draws;
    let mut worlds = Vec::new();
    let mut values = Vec::new();
    for cell in 0..plan.cells {
        for draw in 0..draws {
            let v = plan.values(cell, draw);
            let w = Model::load(&world_path, &plan.overrides(cell, draw), reg).map_err(|e| {
                // name the parameters whose keys the problems point at (all when none does)
                let blamed: Vec<usize> = (0..plan.params.len())
                    .filter(|&i| {
                        e.problems.iter().any(|p| {
                            let f = dotted(&p.field);
                            plan.params[i]
                                .keys
                                .iter()
                                .any(|k| f.starts_with(k.as_str()))
                        })
                    })
                    .collect();
                let blamed = if blamed.is_empty() {
                    (0..plan.params.len()).collect()
                } else {
                    blamed
                };
                let names: Vec<String> = blamed
                    .iter()
                    .map(|&i| {
                        format!(
                            "parameter `{}` = {}",
                            plan.params[i].name,
                            spec::toml_text(&v[i])
                        )
                    })
                    .collect();
                SweepError::Bad(format!(
                    "{file}: {} (cell {cell}, draw {draw}) makes an invalid world:{}",
                    names.join(", "),
                    world_problems(&e)
                ))
            })?;
            worlds.push(w);
            values.push(v);
        }
    }
    // the header: the metric columns of the world with the most cables
    let widest = worlds
        .iter()
        .max_by_key(|w| w.vehicle_count())
        .expect("at least one cell");
    let template = stand_in(widest, "the header's template").finish(0.0);
    let mut header: Vec<String> = ["run", "cell", "draw", "controller", "seed"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(plan.params.iter().map(|p| p.name.clone()));
    header.push("success".into());
    for (k, _) in metric_columns(&template) {
        if header.contains(&k) {
            return Err(SweepError::Bad(format!(
                "{file}: parameter name `{k}` is also a metric column; rename it"
            )));
        }
        header.push(k);
    }
    Ok(Prepared {
        hash: plan.hash(&world_text),
        plan,
        worlds,
        values,
        header,
    })
}

/// The `sweep.json` manifest.
fn manifest(
    plan: &Plan,
    hash: &str,
    shard: Option<Shard>,
    counts: (u64, u64, u64, u64),
    complete: bool,
) -> serde_json::Value {
    let (total, in_shard, skipped, executed) = counts;
    json!({
        "spec_file": plan.spec_file.display().to_string(),
        "spec_hash": hash,
        "spec": plan.spec,
        "name": plan.name,
        "cells": plan.cells,
        "runs_total": total,
        "shard": shard.map(|s| json!({"k": s.k, "n": s.n})),
        "runs_in_shard": in_shard,
        "skipped_existing": skipped,
        "executed": executed,
        "complete": complete,
        "crate_version": env!("CARGO_PKG_VERSION"),
    })
}

fn write_json(path: &Path, v: &serde_json::Value) -> Result<(), SweepError> {
    std::fs::write(path, serde_json::to_string_pretty(v).expect("json") + "\n")
        .map_err(io_err("cannot write", path))
}

fn read_manifest(dir: &Path) -> Result<Option<serde_json::Value>, SweepError> {
    let p = dir.join("sweep.json");
    if !p.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&p).map_err(io_err("cannot read", &p))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| SweepError::Bad(format!("{}: not a sweep manifest: {e}", p.display())))
}

/// The complete rows of a `results.csv` by run index, and its header line. A last line without
/// its newline (an interrupted write) and lines of the wrong width are dropped.
fn read_results(path: &Path) -> Result<(String, BTreeMap<u64, String>), SweepError> {
    let text = std::fs::read_to_string(path).map_err(io_err("cannot read", path))?;
    let mut lines = text.split_inclusive('\n').filter(|l| l.ends_with('\n'));
    let header = lines.next().unwrap_or("").trim_end().to_string();
    let width = header.split(',').count();
    let mut rows = BTreeMap::new();
    for l in lines {
        let l = l.trim_end_matches('\n');
        if l.split(',').count() != width {
            continue;
        }
        if let Some(i) = l.split(',').next().and_then(|f| f.parse::<u64>().ok()) {
            rows.insert(i, l.to_string());
        }
    }
    Ok((header, rows))
}

/// Runs (or resumes) a sweep into `out`, with the controllers of `reg`.
pub fn sweep(
    spec_path: &Path,
    reg: &Registry,
    jobs: Option<usize>,
    shard: Option<Shard>,
    out: &Path,
) -> Result<Outcome, SweepError> {
    let p = prepare(spec_path, reg)?;
    let plan = &p.plan;
    let total = plan.total_runs().expect("checked");
    let mine = |i: &u64| shard.is_none_or(|s| i % s.n == s.k);
    let in_shard = (0..total).filter(mine).count() as u64;

    // an existing directory must come from this very spec and shard
    let results = out.join("results.csv");
    match read_manifest(out)? {
        Some(m) => {
            let same_spec = m["spec_hash"] == json!(p.hash);
            let same_shard = m["shard"] == json!(shard.map(|s| json!({"k": s.k, "n": s.n})));
            if !same_spec || !same_shard {
                return Err(SweepError::Bad(format!(
                    "{}: written by a different {} (spec hash {} here, {} there); use another --out or remove it",
                    out.display(),
                    if same_spec { "shard" } else { "sweep spec" },
                    p.hash,
                    m["spec_hash"]
                )));
            }
        }
        None if results.exists() => {
            return Err(SweepError::Bad(format!(
                "{}: has results.csv but no sweep.json; refusing to mix outputs",
                out.display()
            )))
        }
        None => {}
    }
    std::fs::create_dir_all(out).map_err(io_err("cannot create", out))?;
    let header = p.header.join(",");
    let done = if results.exists() {
        let (h, rows) = read_results(&results)?;
        if h != header {
            return Err(SweepError::Bad(format!(
                "{}: its columns differ from this sweep's (another flotilla version?); use another --out",
                results.display()
            )));
        }
        rows.into_iter()
            .filter(|(i, _)| *i < total && mine(i))
            .collect()
    } else {
        BTreeMap::new()
    };
    let skipped = done.len() as u64;
    let todo: Vec<u64> = (0..total)
        .filter(|i| mine(i) && !done.contains_key(i))
        .collect();
    let mpath = out.join("sweep.json");
    write_json(
        &mpath,
        &manifest(plan, &p.hash, shard, (total, in_shard, skipped, 0), false),
    )?;
    // start from the kept rows (drops a partial last line), then append as runs end
    write_rows(&results, &header, &done)?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&results)
        .map_err(io_err("cannot open", &results))?;
    let writer = Mutex::new(file);

    let bar = {
        use std::io::IsTerminal;
        if std::io::stderr().is_terminal() {
            indicatif::ProgressBar::new(todo.len() as u64)
        } else {
            indicatif::ProgressBar::hidden()
        }
    };
    let run_one = |i: &u64| -> Result<(), SweepError> {
        let line = run_row(&p, reg, *i);
        let mut f = writer.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(line.as_bytes())
            .and_then(|_| f.flush())
            .map_err(io_err("cannot write", &results))?;
        bar.inc(1);
        Ok(())
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = jobs {
        builder = builder.num_threads(n);
    }
    let pool = builder
        .build()
        .map_err(|e| SweepError::Io(format!("cannot start the thread pool: {e}")))?;
    pool.install(|| todo.par_iter().try_for_each(run_one))?;
    bar.finish_and_clear();
    drop(writer);

    let (_, rows) = read_results(&results)?;
    let mut files = finish(plan, &p.header, &rows, out)?;
    write_json(
        &mpath,
        &manifest(
            plan,
            &p.hash,
            shard,
            (total, in_shard, skipped, todo.len() as u64),
            true,
        ),
    )?;
    files.push(mpath);
    Ok(Outcome {
        total,
        in_shard,
        skipped,
        executed: todo.len() as u64,
        overall: overall(plan, &p.header, &rows),
        files,
    })
}

/// Simulates run `i` and formats its `results.csv` line.
fn run_row(p: &Prepared, reg: &Registry, i: u64) -> String {
    let plan = &p.plan;
    let id = plan.run(i);
    let k = (id.cell * plan.spec.draws + id.draw) as usize;
    let model = &p.worlds[k];
    let name = &plan.spec.controllers[id.controller];
    let episode = Episode {
        seed: plan.world_seed(i),
        controller: name.clone(),
        ..Episode::of(model)
    };
    let m = episode
        .runner(model, reg)
        .unwrap_or_else(|e| stand_in(model, e))
        .run(None::<std::io::Sink>)
        .expect("no log, no i/o");
    let mut cells = vec![
        i.to_string(),
        id.cell.to_string(),
        id.draw.to_string(),
        name.clone(),
        episode.seed.to_string(),
    ];
    cells.extend(p.values[k].iter().map(spec::csv_text));
    cells.push(plan.spec.success.judge(&m).to_string());
    let metrics = metric_columns(&m);
    let first_metric = cells.len();
    for h in &p.header[first_metric..] {
        cells.push(
            metrics
                .iter()
                .find(|(k, _)| k == h)
                .map(|(_, v)| v.clone())
                .unwrap_or_default(),
        );
    }
    cells.join(",") + "\n"
}

fn write_rows(path: &Path, header: &str, rows: &BTreeMap<u64, String>) -> Result<(), SweepError> {
    let mut s =
        String::with_capacity(header.len() + 1 + rows.values().map(|r| r.len() + 1).sum::<usize>());
    s += header;
    s.push('\n');
    for r in rows.values() {
        s += r;
        s.push('\n');
    }
    // through a temporary file, so an interruption never leaves half a rewrite
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, s).map_err(io_err("cannot write", &tmp))?;
    std::fs::rename(&tmp, path).map_err(io_err("cannot replace", path))
}

/// Writes the sorted results.csv, summary.md and the heatmaps of `rows` into `out`.
fn finish(
    plan: &Plan,
    header: &[String],
    rows: &BTreeMap<u64, String>,
    out: &Path,
) -> Result<Vec<PathBuf>, SweepError> {
    let csv = out.join("results.csv");
    write_rows(&csv, &header.join(","), rows)?;
    let table = Table::new(header, rows);
    let md = out.join("summary.md");
    std::fs::write(&md, summary(plan, &table)).map_err(io_err("cannot write", &md))?;
    let mut files = vec![csv, md];
    files.extend(heatmaps(plan, &table, out)?);
    Ok(files)
}

/// The parsed rows: controller, cell, success and the numeric columns.
struct Table {
    rows: Vec<(String, u64, bool, Vec<f64>)>,
    names: Vec<String>,
}

/// The metrics summary.md and the heatmaps report, with their labels.
const KEY_METRICS: [(&str, &str); 5] = [
    ("tracking_rms_settled_m", "settled RMS (m)"),
    ("tracking_max_m", "max error (m)"),
    ("slack_fraction", "slack fraction"),
    ("peak_tension_n", "peak tension (N)"),
    ("thrust_effort_ns", "effort (N s)"),
];

impl Table {
    fn new(header: &[String], rows: &BTreeMap<u64, String>) -> Table {
        let col = |n: &str| header.iter().position(|h| h == n);
        let (c_ctrl, c_cell, c_ok) = (col("controller"), col("cell"), col("success"));
        let metric_cols: Vec<Option<usize>> = KEY_METRICS.iter().map(|(k, _)| col(k)).collect();
        let rows = rows
            .values()
            .map(|line| {
                let f: Vec<&str> = line.split(',').collect();
                let get = |c: Option<usize>| c.and_then(|c| f.get(c).copied()).unwrap_or("");
                (
                    get(c_ctrl).to_string(),
                    get(c_cell).parse().unwrap_or(u64::MAX),
                    get(c_ok) == "true",
                    metric_cols
                        .iter()
                        .map(|&c| get(c).parse().unwrap_or(f64::NAN))
                        .collect(),
                )
            })
            .collect();
        Table {
            rows,
            names: KEY_METRICS.iter().map(|(k, _)| k.to_string()).collect(),
        }
    }

    fn select<'a>(
        &'a self,
        controller: &'a str,
        cell: Option<u64>,
    ) -> impl Iterator<Item = &'a (String, u64, bool, Vec<f64>)> + 'a {
        self.rows
            .iter()
            .filter(move |r| r.0 == controller && cell.is_none_or(|c| r.1 == c))
    }

    /// (runs, successes, per key metric the finite values) of a controller (and cell).
    fn stats(&self, controller: &str, cell: Option<u64>) -> (u64, u64, Vec<Vec<f64>>) {
        let mut v = vec![Vec::new(); self.names.len()];
        let (mut n, mut ok) = (0, 0);
        for r in self.select(controller, cell) {
            n += 1;
            ok += r.2 as u64;
            for (k, x) in r.3.iter().enumerate() {
                if x.is_finite() {
                    v[k].push(*x);
                }
            }
        }
        (n, ok, v)
    }
}

/// The nearest-rank 90th percentile (NaN when empty).
fn p90(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[((0.9 * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1]
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "–".into()
    }
}

fn rate(ok: u64, n: u64) -> f64 {
    if n == 0 {
        f64::NAN
    } else {
        ok as f64 / n as f64
    }
}

fn percent(r: f64) -> String {
    if r.is_finite() {
        format!("{:.0} %", 100.0 * r)
    } else {
        "–".into()
    }
}

/// summary.md: per controller a table of its cells and an overall line.
fn summary(plan: &Plan, t: &Table) -> String {
    let s = &plan.spec;
    let mut md = format!(
        "# sweep `{}`: {} runs ({} cell(s) × {} draw(s) × {} seed(s) × {} controller(s))\n\nsuccess: {}\n",
        plan.name,
        plan.total_runs().unwrap_or(0),
        plan.cells,
        s.draws,
        s.seeds,
        s.controllers.len(),
        s.success.describe()
    );
    let random: Vec<&str> = plan
        .params
        .iter()
        .filter(|p| !matches!(p.axis, spec::Axis::Grid(_)))
        .map(|p| p.name.as_str())
        .collect();
    if !random.is_empty() {
        let _ = writeln!(
            md,
            "\nrandom parameters (over the draws of each cell): {}",
            random.join(", ")
        );
    }
    let grid_names: Vec<&str> = plan
        .grid
        .iter()
        .map(|&i| plan.params[i].name.as_str())
        .collect();
    for c in &s.controllers {
        let _ = write!(md, "\n## {c}\n\n| cell |");
        for n in &grid_names {
            let _ = write!(md, " {n} |");
        }
        md += " runs | success |";
        for (_, label) in KEY_METRICS {
            let _ = write!(md, " {label} median / p90 |");
        }
        md += "\n|---|";
        md += &"---|".repeat(grid_names.len() + 2 + KEY_METRICS.len());
        md.push('\n');
        let line = |md: &mut String, label: String, cols: Vec<String>, cell: Option<u64>| {
            let (n, ok, v) = t.stats(c, cell);
            let _ = write!(md, "| {label} |");
            for x in cols {
                let _ = write!(md, " {x} |");
            }
            let _ = write!(md, " {n} | {} |", percent(rate(ok, n)));
            for x in v {
                let _ = write!(md, " {} / {} |", sci(median(x.clone())), sci(p90(x)));
            }
            md.push('\n');
        };
        for cell in 0..plan.cells {
            let pos = plan.cell_position(cell);
            let cols = plan
                .grid
                .iter()
                .zip(&pos)
                .map(|(&i, &k)| spec::csv_text(&plan.grid_values(i)[k]))
                .collect();
            line(&mut md, cell.to_string(), cols, Some(cell));
        }
        line(
            &mut md,
            "all".into(),
            vec![String::new(); grid_names.len()],
            None,
        );
    }
    md
}

/// Per controller: (name, runs, successes).
fn overall(
    plan: &Plan,
    header: &[String],
    rows: &BTreeMap<u64, String>,
) -> Vec<(String, u64, u64)> {
    let t = Table::new(header, rows);
    plan.spec
        .controllers
        .iter()
        .map(|c| {
            let (n, ok, _) = t.stats(c, None);
            (c.clone(), n, ok)
        })
        .collect()
}

/// With exactly two grid parameters: heatmap_success_rate.svg and the median heatmaps.
fn heatmaps(plan: &Plan, t: &Table, out: &Path) -> Result<Vec<PathBuf>, SweepError> {
    use crate::report::heatmap::{render, Grid2, Panel, Scale};
    if plan.grid.len() != 2 {
        return Ok(Vec::new());
    }
    let labels =
        |i: usize| -> Vec<String> { plan.grid_values(i).iter().map(spec::csv_text).collect() };
    let grid = Grid2 {
        x_name: plan.params[plan.grid[0]].name.clone(),
        x_labels: labels(plan.grid[0]),
        y_name: plan.params[plan.grid[1]].name.clone(),
        y_labels: labels(plan.grid[1]),
    };
    let mut files = Vec::new();
    let metrics: [(&str, &str, Option<usize>); 3] = [
        ("success_rate", "success rate", None),
        ("tracking_rms_settled_m", "median settled RMS (m)", Some(0)),
        ("slack_fraction", "median slack fraction", Some(2)),
    ];
    for (file_key, title, metric) in metrics {
        let panels: Vec<Panel> = plan
            .spec
            .controllers
            .iter()
            .map(|c| Panel {
                title: c.clone(),
                values: (0..plan.cells)
                    .map(|cell| {
                        let (n, ok, v) = t.stats(c, Some(cell));
                        match metric {
                            None => rate(ok, n),
                            Some(k) => median(v[k].clone()),
                        }
                    })
                    .collect(),
            })
            .collect();
        let scale = match metric {
            None => Scale::Percent,
            Some(_) => Scale::Scientific,
        };
        let svg = render(&format!("{}: {title}", plan.name), &grid, &panels, scale)
            .map_err(|e| SweepError::Io(format!("heatmap {file_key}: {e}")))?;
        let path = out.join(format!("heatmap_{file_key}.svg"));
        std::fs::write(&path, svg).map_err(io_err("cannot write", &path))?;
        files.push(path);
    }
    Ok(files)
}

/// Joins shard directories into `out`: the same results.csv, summary.md and heatmaps as one
/// unsharded sweep. Refuses mixed specs, duplicate runs and missing runs.
pub fn merge(dirs: &[PathBuf], out: &Path, reg: &Registry) -> Result<Outcome, SweepError> {
    let bad = SweepError::Bad;
    let mut first: Option<(serde_json::Value, String, PathBuf)> = None;
    let mut rows: BTreeMap<u64, String> = BTreeMap::new();
    let mut origin: BTreeMap<u64, usize> = BTreeMap::new();
    for (d, dir) in dirs.iter().enumerate() {
        let m = read_manifest(dir)?.ok_or_else(|| {
            bad(format!(
                "{}: no sweep.json (not a sweep output?)",
                dir.display()
            ))
        })?;
        let (header, mine) = read_results(&dir.join("results.csv"))?;
        match &first {
            None => first = Some((m, header, dir.clone())),
            Some((m0, h0, d0)) => {
                if m0["spec_hash"] != m["spec_hash"] {
                    return Err(bad(format!(
                        "{} and {} come from different sweep specs (hash {} and {})",
                        d0.display(),
                        dir.display(),
                        m0["spec_hash"],
                        m["spec_hash"]
                    )));
                }
                if *h0 != header {
                    return Err(bad(format!(
                        "{} and {} have different results.csv columns",
                        d0.display(),
                        dir.display()
                    )));
                }
            }
        }
        for (i, line) in mine {
            if let Some(&e) = origin.get(&i) {
                return Err(bad(format!(
                    "run {i} appears in both {} and {}",
                    dirs[e].display(),
                    dir.display()
                )));
            }
            origin.insert(i, d);
            rows.insert(i, line);
        }
    }
    let Some((m0, header, _)) = first else {
        return Err(bad("merge: no directories given".into()));
    };
    let spec: spec::Spec = serde_json::from_value(m0["spec"].clone())
        .map_err(|e| bad(format!("{}: sweep.json: bad spec: {e}", dirs[0].display())))?;
    let spec_file = PathBuf::from(m0["spec_file"].as_str().unwrap_or("spec.toml"));
    let plan = Plan::from_spec(spec, &spec_file, reg)?;
    let total = plan.total_runs().expect("checked");
    let missing: Vec<u64> = (0..total).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(bad(format!(
            "merge: {} of {total} runs missing: {} (an unfinished shard? rerun its `flotilla sweep` command to resume it)",
            missing.len(),
            ranges(&missing)
        )));
    }
    if let Some((&i, _)) = rows.range(total..).next() {
        return Err(bad(format!(
            "merge: run {i} is beyond the sweep's {total} runs"
        )));
    }
    if let Some(m) = read_manifest(out)? {
        if m["spec_hash"] != m0["spec_hash"] {
            return Err(bad(format!(
                "{}: written by a different sweep spec; use another --out",
                out.display()
            )));
        }
    }
    std::fs::create_dir_all(out).map_err(io_err("cannot create", out))?;
    let header: Vec<String> = header.split(',').map(str::to_string).collect();
    let mut files = finish(&plan, &header, &rows, out)?;
    let mut man = manifest(
        &plan,
        m0["spec_hash"].as_str().unwrap_or(""),
        None,
        (total, total, 0, 0),
        true,
    );
    man["merged_from"] = json!(dirs
        .iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>());
    let mpath = out.join("sweep.json");
    write_json(&mpath, &man)?;
    files.push(mpath);
    Ok(Outcome {
        total,
        in_shard: total,
        skipped: 0,
        executed: 0,
        overall: overall(&plan, &header, &rows),
        files,
    })
}

/// `1, 4-7, 9` (at most 20 pieces, then `…`).
fn ranges(v: &[u64]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < v.len() {
        let mut j = k;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if j > k {
            format!("{}-{}", v[k], v[j])
        } else {
            v[k].to_string()
        });
        k = j + 1;
    }
    if parts.len() > 20 {
        parts.truncate(20);
        parts.push("…".into());
    }
    parts.join(", ")
}
