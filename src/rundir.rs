//! One run written to a directory, in one library call: `manifest.json`, `log.csv`,
//! `metrics.json`, and the optional outputs drawn from the log (the Fig. 2 panels,
//! `replay.html`, `run.mcap`). `flotilla run` is this call (and the Python bindings will be).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use thiserror::Error;

use crate::control::registry::Registry;
use crate::manifest::{sorted_json, RunManifest};
use crate::metrics::Metrics;
#[cfg(feature = "report")]
use crate::report::{error::ReportError, mcap::McapSummary};
use crate::runner::{Episode, LogObserver, SetupError};
use crate::world::Model;

/// What to write besides `manifest.json` and `metrics.json`, and how the run may be stopped.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// `log.csv` (needed by the three below).
    pub log: bool,
    /// The Fig. 2 panels (`fig2_*.svg`).
    pub plots: bool,
    /// `replay.html`.
    pub replay: bool,
    /// `run.mcap`.
    pub mcap: bool,
    /// When set (by a signal handler, say), the run stops at its next step as `interrupted`;
    /// metrics.json is still written and says so.
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// The files a run directory may hold from an earlier run: all cleared before a new one.
fn ours(name: &str) -> bool {
    matches!(
        name,
        "manifest.json" | "log.csv" | "metrics.json" | "replay.html" | "run.mcap"
    ) || (name.starts_with("fig2_") && name.ends_with(".svg"))
}

/// Where the world came from, recorded in the manifest.
#[derive(Debug, Clone, Default)]
pub struct Provenance {
    /// The world file's path as given (recorded in the manifest).
    pub world_file: String,
    /// The `--set` overrides applied to the world file, in order.
    pub overrides: Vec<String>,
}

/// Why a run directory could not be written.
#[derive(Debug, Error)]
pub enum RunError {
    /// The episode cannot start (bad input).
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// Another process writes into the directory, or it is not a directory (bad input:
    /// choose another).
    #[error("{0}")]
    Busy(String),
    /// The plots, replay and MCAP are drawn from the log.
    #[error("plots, replay and mcap need the log")]
    NoLog,
    /// The plots, replay and MCAP need flotilla's `report` cargo feature.
    #[error("plots, replay and mcap need flotilla built with its `report` feature")]
    NoReport,
    /// A file or directory of the run could not be written.
    #[error("{what} {}: {source}", path.display())]
    Io {
        /// What was being done (`cannot write`, `cannot create`, `cannot lock`, ...).
        what: &'static str,
        /// The file or directory it was done to.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A figure, the replay or the MCAP file could not be drawn from the log.
    #[cfg(feature = "report")]
    #[error("{what}: {source}")]
    Report {
        /// Which output (`plotting`, `replay`, `mcap`).
        what: &'static str,
        /// Why.
        source: ReportError,
    },
}

impl RunError {
    /// Bad input (exit 2) rather than a failure to write (exit 1).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            RunError::Setup(_) | RunError::NoLog | RunError::NoReport | RunError::Busy(_)
        )
    }
}

/// What a written run directory holds.
#[derive(Debug)]
pub struct RunRecord {
    /// The run directory.
    pub dir: PathBuf,
    /// The manifest written as `manifest.json`.
    pub manifest: RunManifest,
    /// The metrics written as `metrics.json`.
    pub metrics: Metrics,
    /// The Fig. 2 panels written.
    pub figures: Vec<PathBuf>,
    /// Size of `replay.html` (bytes), when written.
    pub replay_bytes: Option<u64>,
    #[cfg(feature = "report")]
    /// What `run.mcap` holds, when written.
    pub mcap: Option<McapSummary>,
}

/// Runs `episode` of `model` (controllers from `registry`) and writes its directory `dir`.
/// The manifest is written before the run, so a directory always says what it holds.
///
/// ```
/// use flotilla::control::registry::Registry;
/// use flotilla::rundir::{write_run, Provenance, RunOptions};
/// use flotilla::runner::{Episode, PlantKind};
/// use flotilla::world::Model;
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// let short = ["simulation.duration=1.0".into(), "simulation.settle_time=0.5".into()];
/// let registry = Registry::builtin();
/// let model = Model::load(path.as_ref(), &short, &registry)?;
/// let episode = Episode { plant: PlantKind::Ideal, ..Episode::of(&model) };
/// let dir = std::env::temp_dir().join(format!("flotilla-doc-run-{}", std::process::id()));
/// let options = RunOptions { log: true, ..Default::default() };
/// let record = write_run(&model, &episode, &registry, &dir, &options, &Provenance::default())?;
/// for f in ["manifest.json", "log.csv", "metrics.json"] {
///     assert!(dir.join(f).is_file(), "{f}");
/// }
/// assert_eq!(record.metrics.termination.as_str(), "completed");
/// std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_run(
    model: &Model,
    episode: &Episode,
    registry: &Registry,
    dir: &Path,
    options: &RunOptions,
    provenance: &Provenance,
) -> Result<RunRecord, RunError> {
    let drawn = options.plots || options.replay || options.mcap;
    if !options.log && drawn {
        return Err(RunError::NoLog);
    }
    if drawn && cfg!(not(feature = "report")) {
        return Err(RunError::NoReport);
    }
    // the episode's own model, compiled once; the runner reuses it as it is
    let run_model = episode.model(model, registry).map_err(SetupError::from)?;
    let mut runner = episode.runner(&run_model, registry)?;
    if let Some(flag) = &options.interrupt {
        runner.watch_interrupt(flag.clone());
    }
    let io = |what: &'static str, path: &Path| {
        let path = path.to_path_buf();
        move |source| RunError::Io { what, path, source }
    };
    // one writer at a time; then nothing of an earlier run stays beside the new options
    let _held = crate::outdir::hold(dir).map_err(|e| match e {
        crate::outdir::OutDirError::Busy(_) | crate::outdir::OutDirError::NotADirectory(_) => {
            RunError::Busy(e.to_string())
        }
        crate::outdir::OutDirError::Io(_, source) => RunError::Io {
            what: "cannot lock",
            path: dir.to_path_buf(),
            source,
        },
    })?;
    crate::outdir::clear(dir, ours).map_err(io("cannot clear", dir))?;
    let manifest = RunManifest::new(
        run_model.world(),
        &provenance.world_file,
        &provenance.overrides,
        episode.plant.name(),
    );
    let path = dir.join("manifest.json");
    std::fs::write(&path, sorted_json(&manifest)).map_err(io("cannot write", &path))?;
    let log_path = dir.join("log.csv");
    let metrics = if options.log {
        let f = File::create(&log_path).map_err(io("cannot create", &log_path))?;
        runner.run_observed(&mut [&mut LogObserver::new(BufWriter::new(f))])
    } else {
        runner.run_observed(&mut [])
    }
    .map_err(io("cannot write", &log_path))?;
    let path = dir.join("metrics.json");
    std::fs::write(&path, sorted_json(&metrics)).map_err(io("cannot write", &path))?;
    #[allow(unused_mut)] // the drawn outputs need the `report` feature
    let mut record = RunRecord {
        dir: dir.to_path_buf(),
        manifest,
        metrics,
        figures: Vec::new(),
        replay_bytes: None,
        #[cfg(feature = "report")]
        mcap: None,
    };
    #[cfg(feature = "report")]
    draw(options, &log_path, &mut record)?;
    Ok(record)
}

/// The outputs drawn from the written log: the Fig. 2 panels, the replay, the MCAP file.
#[cfg(feature = "report")]
fn draw(options: &RunOptions, log_path: &Path, record: &mut RunRecord) -> Result<(), RunError> {
    let dir = record.dir.clone();
    let dir = dir.as_path();
    let report = |what| move |source| RunError::Report { what, source };
    if options.plots {
        record.figures =
            crate::report::fig2::write_fig2(log_path, dir).map_err(report("plotting"))?;
    }
    if options.replay {
        let track = crate::report::replay::Track::from_run_dir(dir).map_err(report("replay"))?;
        let n = crate::report::replay::write_replay(&[track], &dir.join("replay.html"))
            .map_err(report("replay"))?;
        record.replay_bytes = Some(n);
    }
    if options.mcap {
        let log = crate::runlog::RunLog::read(log_path)
            .map_err(|e| report("mcap")(ReportError::from(e)))?;
        let s = crate::report::mcap::write_mcap(
            &log,
            &record.manifest.world.obstacles,
            &dir.join("run.mcap"),
        )
        .map_err(report("mcap"))?;
        record.mcap = Some(s);
    }
    Ok(())
}
