//! `flotilla sweep`, `flotilla suite` and `flotilla merge`: Monte-Carlo and grid parameter
//! sweeps over a base world, and scenario suites (families of such grids, each over its own
//! base world), in parallel, resumable, shardable across machines.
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
//! A parameter with `key = "team.size"` (whole `values`) sets the team size N: the base
//! world's first vehicle replicated at [`crate::control::default_cable_angles`]`(N)` (cable
//! length unchanged), before every other override. A key `vehicles.*.rest` sets `rest` on every
//! vehicle (of the team, or of the base world). Both are the world loader's overrides
//! ([`crate::world::apply_override`]), so `flotilla run --set` takes them too.
//!
//! # Suites (`flotilla suite SUITE.toml`)
//!
//! A suite file has the sweep's `name`, `controllers`, `seeds`, `seed`, `draws` and `[success]`,
//! and instead of `world`, `set` and `[[param]]` a list of families, each with its own:
//!
//! ```toml
//! [[family]]
//! name = "circle"                      # letters, digits, `_`, `-`; unique
//! world = "../worlds/paper_tank.toml"  # relative to the suite file
//! set = ["reference={kind=\"circle\",center=[0.0,0.0],radius=0.8,speed=0.06}"]
//! [[family.param]]                     # the sweep's [[param]] syntax
//! name = "vehicles"
//! key = "team.size"
//! values = [2, 3, 4]
//! ```
//!
//! A family's scenarios are its cells; cells are numbered across the families in file order,
//! and runs, seeds and draws derive from that global numbering exactly as in a sweep (a sweep
//! is the one-family case, with the same run numbers, seeds and bytes as before suites). Every
//! scenario must also keep its reference inside the tank less the team's reach (cable + hull)
//! over the run. A suite writes `results.csv` (with a `family` column after `cell`),
//! `scorecard.md`, `scorecard.svg` and `suite.json` instead of summary.md, the heatmaps and
//! sweep.json.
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
//!   flags in one `controller_flags` column as `name=count;...`), read and written with the `csv`
//!   crate (a field with a comma or a quote is quoted). Rows are appended as runs end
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
//!
//! # Modules
//!
//! This module loads and checks the worlds (`prepare`) and runs the sweep or suite; [`spec`]
//! parses both files and enumerates the runs; `scenario` names the parameters a world problem
//! blames; `results` holds the results.csv I/O
//! and the resume check, `manifest` the typed `sweep.json` / `suite.json`, `summary` summary.md
//! and the heatmaps, `scorecard` a suite's scorecard, `merge` the merge.

mod manifest;
mod merge;
mod prepare;
mod results;
pub mod scenario;
mod scorecard;
pub mod spec;
mod summary;

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use merge::merge;
pub use spec::{Plan, RunId, SpecError};

use manifest::Manifest;
use prepare::{prepare, Prepared};
use results::{read_results, write_rows, Row};
use summary::{heatmaps, overall, summary, Table};

use crate::compare::{columns, unstarted};
use crate::control::registry::Registry;
use crate::metrics::Metrics;
use crate::runner::Episode;
use crate::world::{Model, WorldError};

/// Why a sweep or merge stopped: bad input (exit 2) or an I/O failure (exit 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The spec, a file it names, or an output directory is refused; the message names the
    /// file (and line), the field and the rule.
    #[error("{0}")]
    Bad(String),
    /// An output could not be written or read back.
    #[error("{0}")]
    Io(String),
    /// Stopped by its interrupt flag ([`Options::interrupt`]); the finished runs' rows stay.
    #[error("interrupted: the finished runs are kept; rerun the same command to resume")]
    Interrupted,
}

impl SweepError {
    pub fn exit_code(&self) -> u8 {
        match self {
            SweepError::Bad(_) => 2,
            SweepError::Io(_) => 1,
            SweepError::Interrupted => 3,
        }
    }
}

impl From<SpecError> for SweepError {
    fn from(e: SpecError) -> Self {
        SweepError::Bad(e.to_string())
    }
}

/// Takes `out` for this process (created if needed); another writer is bad input.
fn hold(out: &Path) -> Result<crate::outdir::Held, SweepError> {
    crate::outdir::hold(out).map_err(|e| match e {
        crate::outdir::OutDirError::Busy(_) | crate::outdir::OutDirError::NotADirectory(_) => {
            SweepError::Bad(e.to_string())
        }
        crate::outdir::OutDirError::Io(..) => SweepError::Io(e.to_string()),
    })
}

pub(crate) fn io_err(what: &str, path: &Path) -> impl FnOnce(std::io::Error) -> SweepError {
    let what = format!("{what} {}", path.display());
    move |e| SweepError::Io(format!("{what}: {e}"))
}

/// The text of an output file read back (to resume or merge): a file that cannot be read is
/// an i/o error, one that is not a regular file, too large or not text is bad input.
pub(crate) fn read_input(
    path: &Path,
    what: &'static str,
    limit: u64,
) -> Result<String, SweepError> {
    use crate::input::{read_bytes, InputError};
    let bytes = read_bytes(path, what, limit).map_err(|e| match e {
        InputError::Io { .. } => SweepError::Io(e.to_string()),
        _ => SweepError::Bad(e.to_string()),
    })?;
    String::from_utf8(bytes)
        .map_err(|_| SweepError::Bad(format!("{}: not UTF-8 text", path.display())))
}

/// `--shard K/N`: this process does the runs with index % N == K.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    /// Whether it was a suite (else a sweep).
    pub suite: bool,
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

/// How a sweep or suite runs: its worker threads, its shard, and a flag that stops it.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Worker threads (default: all cores); at most [`JOBS_PER_CORE`] × the cores.
    pub jobs: Option<usize>,
    /// Only the runs of this shard.
    pub shard: Option<Shard>,
    /// Set from outside (a signal handler, Python's Ctrl-C) to stop: the runs under way end,
    /// are not written, and the sweep returns [`SweepError::Interrupted`]; the rows of
    /// finished runs stay, so that rerunning it resumes.
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// Worker threads per core: more only add memory (a plant per thread) and contention; the
/// slack covers a container reporting fewer cores than it may use.
pub const JOBS_PER_CORE: usize = 8;

/// Refuses a number of worker threads that is 0 or more than [`JOBS_PER_CORE`] × the cores
/// (the command line's `--jobs` and Python's `jobs=` alike).
pub fn check_jobs(jobs: Option<usize>) -> Result<(), SweepError> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        Some(0) => Err(SweepError::Bad("jobs must be ≥ 1".into())),
        Some(n) if n > JOBS_PER_CORE * cores => Err(SweepError::Bad(format!(
            "jobs {n} is more than {JOBS_PER_CORE} × the {cores} cores this machine reports \
             ({}): more threads than cores only add memory and contention",
            JOBS_PER_CORE * cores
        ))),
        _ => Ok(()),
    }
}

/// Runs (or resumes) a sweep into `out`, with the controllers of `reg`.
pub fn sweep(
    spec_path: &Path,
    reg: &Registry,
    options: &Options,
    out: &Path,
) -> Result<Outcome, SweepError> {
    check_jobs(options.jobs)?;
    execute(Plan::load(spec_path, reg)?, reg, options, out)
}

/// Runs (or resumes) a suite into `out`: the same machinery as a sweep, over its families.
pub fn suite(
    suite_path: &Path,
    reg: &Registry,
    options: &Options,
    out: &Path,
) -> Result<Outcome, SweepError> {
    check_jobs(options.jobs)?;
    execute(Plan::load_suite(suite_path, reg)?, reg, options, out)
}

/// The progress bar (hidden off a terminal): runs done, elapsed and the estimate of the rest.
fn progress(len: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let style = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} runs, {elapsed_precise} elapsed, {eta_precise} left",
    )
    .expect("a valid template");
    indicatif::ProgressBar::new(len).with_style(style)
}

fn execute(
    plan: Plan,
    reg: &Registry,
    options: &Options,
    out: &Path,
) -> Result<Outcome, SweepError> {
    let (jobs, shard) = (options.jobs, options.shard);
    let stopped = || {
        options
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    };
    let p = prepare(plan, reg)?;
    let plan = &p.plan;
    let total = plan.total_runs().expect("checked");
    let mine = |i: &u64| shard.is_none_or(|s| i % s.n == s.k);
    let in_shard = (0..total).filter(mine).count() as u64;

    // one sweep writes a directory at a time; an existing one must come from this very spec
    // and shard
    let _held = hold(out)?;
    let results = out.join("results.csv");
    let done = results::resume(out, &p.hash, shard, &p.header, total, mine)?;
    let skipped = done.len() as u64;
    let todo: Vec<u64> = (0..total)
        .filter(|i| mine(i) && !done.contains_key(i))
        .collect();
    let mpath = out.join(Manifest::file_name(plan));
    Manifest::new(plan, &p.hash, shard, (total, in_shard, skipped, 0), false).write(&mpath)?;
    // start from the kept rows (drops a partial last line), then append as runs end
    write_rows(&results, &p.header, &done)?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&results)
        .map_err(io_err("cannot open", &results))?;
    let writer = Mutex::new(file);

    let bar = progress(todo.len() as u64);
    let run_one = |i: &u64| -> Result<(), SweepError> {
        if stopped() {
            return Err(SweepError::Interrupted);
        }
        let line = run_row(&p, reg, *i, options.interrupt.as_ref());
        if stopped() {
            // the run was cut short: not a result, not written (a resume runs it again)
            return Err(SweepError::Interrupted);
        }
        let mut f = writer.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(&line)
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
    Manifest::new(
        plan,
        &p.hash,
        shard,
        (total, in_shard, skipped, todo.len() as u64),
        true,
    )
    .write(&mpath)?;
    files.push(mpath);
    Ok(Outcome {
        total,
        in_shard,
        skipped,
        executed: todo.len() as u64,
        overall: overall(plan, &p.header, &rows),
        files,
        suite: plan.is_suite(),
    })
}

/// Simulates run `i` and formats its `results.csv` line.
fn run_row(p: &Prepared, reg: &Registry, i: u64, interrupt: Option<&Arc<AtomicBool>>) -> Vec<u8> {
    let plan = &p.plan;
    let id = plan.run(i);
    let k = (id.cell * plan.draws + id.draw) as usize;
    let model = &p.worlds[k];
    let name = &plan.controllers[id.controller];
    let episode = Episode {
        seed: plan.world_seed(i),
        controller: name.clone(),
        ..Episode::of(model)
    };
    let mut runner = episode
        .runner(model, reg)
        .unwrap_or_else(|e| unstarted(model, e));
    if let Some(flag) = interrupt {
        runner.watch_interrupt(flag.clone());
    }
    let m = runner.run(None::<std::io::Sink>).expect("no log, no i/o");
    let mut cells = vec![i.to_string(), id.cell.to_string()];
    if plan.is_suite() {
        cells.push(plan.family_of(id.cell).0.name.clone());
    }
    cells.extend([id.draw.to_string(), name.clone(), episode.seed.to_string()]);
    cells.extend(p.values[k].iter().cloned());
    cells.push(plan.success_of(id.cell).judge(&m).to_string());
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
    results::line(&cells)
}

/// Writes the sorted results.csv and, for a sweep, summary.md and the heatmaps, for a suite
/// scorecard.md and scorecard.svg, of `rows` into `out`.
pub(crate) fn finish(
    plan: &Plan,
    header: &[String],
    rows: &BTreeMap<u64, Row>,
    out: &Path,
) -> Result<Vec<PathBuf>, SweepError> {
    let csv = out.join("results.csv");
    write_rows(&csv, header, rows)?;
    if plan.is_suite() {
        let mut files = vec![csv];
        files.extend(scorecard::write(plan, header, rows, out)?);
        return Ok(files);
    }
    let table = Table::new(header, rows);
    let md = out.join("summary.md");
    std::fs::write(&md, summary(plan, &table)).map_err(io_err("cannot write", &md))?;
    let mut files = vec![csv, md];
    files.extend(heatmaps(plan, &table, out)?);
    Ok(files)
}
