//! `flotilla compare`: every named controller on the same world and the same seeds, in
//! parallel (rayon), through the same runner as `run`. Writes `compare.csv` (one row per
//! controller × seed, every metric), `summary.md` (per controller: median and worst of the key
//! metrics, termination counts), `trajectories.svg` and `errors.svg`; with `--replay` also
//! `replay.html`, from the states [`run_all_with`] keeps.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use rayon::prelude::*;

use crate::control::registry::Registry;
use crate::metrics::{Metrics, Termination};
use crate::report::overlay::{write_overlays, Overlay};
use crate::report::replay::Track;
use crate::runner::{Episode, Frame, Observer, Runner};
use crate::world::{Model, World};

/// One run of a comparison.
pub struct CompareRun {
    pub controller: String,
    pub seed: u64,
    pub metrics: Metrics,
    /// Load path and tracking error sampled at the log rate.
    pub path: Vec<(f64, f64)>,
    pub error: Vec<(f64, f64)>,
    /// The states a replay needs, at the log rate, when [`run_all_with`] was asked to keep them.
    pub track: Option<Track>,
}

/// A list of controllers a comparison refuses.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompareError {
    /// No controller at all.
    #[error("names no controller")]
    Empty,
    /// A name the registry does not know.
    #[error("unknown controller `{name}` (known: {known})")]
    Unknown {
        /// The name as given.
        name: String,
        /// The registry's names, comma-separated.
        known: String,
    },
    /// A name given twice: its rows would be written twice and counted as two runs per seed.
    #[error("`{0}` is listed twice (each controller runs once per seed)")]
    Twice(String),
}

/// The controllers of a comparison: at least one, each known to `registry`, none twice (the
/// command line and the Python package both check with this, before any run).
pub fn check_controllers(controllers: &[String], registry: &Registry) -> Result<(), CompareError> {
    if controllers.is_empty() {
        return Err(CompareError::Empty);
    }
    for (i, c) in controllers.iter().enumerate() {
        if registry.find(c).is_none() {
            return Err(CompareError::Unknown {
                name: c.clone(),
                known: registry.names(),
            });
        }
        if controllers[..i].contains(c) {
            return Err(CompareError::Twice(c.clone()));
        }
    }
    Ok(())
}

/// Runs `controllers` × `seeds` on `model` in parallel. A controller that cannot be built ends
/// its runs as `controller_failed` with the message; the others go on.
pub fn run_all(
    model: &Model,
    registry: &Registry,
    controllers: &[String],
    seeds: &[u64],
) -> Vec<CompareRun> {
    run_all_with(model, registry, controllers, seeds, false, None)
}

/// [`run_all`], also keeping each run's [`Track`] (for `compare --replay`) when `tracks`, and
/// ending every run as `interrupted` once `interrupt` is set (a signal, Python's Ctrl-C).
pub fn run_all_with(
    model: &Model,
    registry: &Registry,
    controllers: &[String],
    seeds: &[u64],
    tracks: bool,
    interrupt: Option<&Arc<AtomicBool>>,
) -> Vec<CompareRun> {
    let jobs: Vec<(&String, u64)> = controllers
        .iter()
        .flat_map(|c| seeds.iter().map(move |s| (c, *s)))
        .collect();
    jobs.par_iter()
        .map(|(name, seed)| {
            let episode = Episode {
                seed: *seed,
                controller: (*name).clone(),
                ..Episode::of(model)
            };
            let mut trace = Trace {
                path: Vec::new(),
                error: Vec::new(),
                track: tracks.then(|| Track::new(name, model.world())),
            };
            let metrics = match episode.runner(model, registry) {
                Err(e) => unstarted(model, e).finish(0.0),
                Ok(mut r) => {
                    if let Some(flag) = interrupt {
                        r.watch_interrupt(flag.clone());
                    }
                    r.run_observed(&mut [&mut trace]).expect("no i/o")
                }
            };
            CompareRun {
                controller: (*name).clone(),
                seed: *seed,
                metrics,
                path: trace.path,
                error: trace.error,
                track: trace.track,
            }
        })
        .collect()
}

/// What a comparison keeps of a run, at the log rate: the load's path, its tracking error and,
/// for a replay, the states.
struct Trace {
    path: Vec<(f64, f64)>,
    error: Vec<(f64, f64)>,
    track: Option<Track>,
}

impl Observer for Trace {
    fn start(&mut self, _: &crate::record::LogSchema) -> std::io::Result<()> {
        Ok(())
    }

    fn frame(&mut self, f: &Frame<'_>) -> std::io::Result<()> {
        let p = f.state.load.position;
        self.path.push((p.x, p.y));
        self.error
            .push((f.state.t, (p - f.reference.position).norm()));
        if let Some(t) = &mut self.track {
            t.push(f.state, f.reference);
            t.push_environment(&f.environment);
        }
        Ok(())
    }
}

/// A run of `model` that could not be set up (`why`: the episode's error), already ended as
/// `controller_failed` at t = 0, so that it is recorded and the other runs go on.
pub(crate) fn unstarted(model: &Model, why: impl std::fmt::Display) -> Runner {
    let plant = Box::new(crate::physics::RapierPlant::new(model));
    let mut runner = Runner::without_controller(model, plant);
    runner.terminate(
        crate::metrics::Termination::ControllerFailed,
        format!("reset: {why}"),
    );
    runner
}

/// Every metric of a run as (column, value) pairs: numbers, termination, flags flattened
/// (`flag_<name>`), per-cable figures as `c<i>_<field>`. Shared by `compare` and `sweep`, which
/// write them through the `csv` crate (a field with a comma or a quote is quoted).
pub(crate) fn columns(m: &Metrics) -> Vec<(String, String)> {
    let v = serde_json::to_value(m).expect("metrics serialize");
    let mut out = Vec::new();
    if let serde_json::Value::Object(map) = v {
        for (k, x) in map {
            match x {
                serde_json::Value::Object(flags) => {
                    for (f, c) in flags {
                        out.push((format!("flag_{f}"), c.to_string()));
                    }
                }
                serde_json::Value::Array(items) => {
                    // per-cable figures: c0_slack_fraction, …
                    for (i, item) in items.iter().enumerate() {
                        if let serde_json::Value::Object(fields) = item {
                            for (f, x) in fields {
                                let text = match x {
                                    serde_json::Value::Null => "nan".to_string(),
                                    x => x.to_string(),
                                };
                                out.push((format!("c{i}_{f}"), text));
                            }
                        }
                    }
                }
                serde_json::Value::String(s) => out.push((k, s)),
                serde_json::Value::Null => out.push((k, "nan".into())),
                other => out.push((k, other.to_string())),
            }
        }
    }
    out
}

/// The median of `v` (NaN when empty).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The per-controller summary as a Markdown table.
pub fn summary(runs: &[CompareRun], controllers: &[String]) -> String {
    let mut s = String::from(
        "| controller | runs | completed | diverged | unphysical | failed | settled RMS (m) median / worst | max error (m) median / worst | slack fraction median / worst | peak tension (N) median / worst | effort (N s) median / worst |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in controllers {
        let mine: Vec<&CompareRun> = runs.iter().filter(|r| &r.controller == c).collect();
        let count = |t: Termination| mine.iter().filter(|r| r.metrics.termination == t).count();
        // over completed runs only: a run that diverged before the settle time has no settled
        // samples, and its zeros would read as perfect tracking
        let stat = |f: &dyn Fn(&Metrics) -> f64| {
            let v: Vec<f64> = mine
                .iter()
                .filter(|r| r.metrics.termination == Termination::Completed)
                .map(|r| f(&r.metrics))
                .collect();
            if v.is_empty() {
                return "— / —".to_string();
            }
            let worst = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            format!("{:.3e} / {:.3e}", median(v), worst)
        };
        let _ = writeln!(
            s,
            "| {c} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            mine.len(),
            count(Termination::Completed),
            count(Termination::Diverged),
            mine.iter()
                .filter(|r| r.metrics.termination.is_unphysical())
                .count(),
            count(Termination::ControllerFailed),
            stat(&|m| m.tracking_rms_settled_m),
            stat(&|m| m.tracking_max_m),
            stat(&|m| m.slack_fraction),
            stat(&|m| m.peak_tension_n),
            stat(&|m| m.thrust_effort_ns),
        );
    }
    if runs
        .iter()
        .any(|r| r.metrics.termination != Termination::Completed)
    {
        s.push_str("\nFigures are over the completed runs only (— when none completed).\n");
    }
    s
}

/// Writes compare.csv, summary.md, trajectories.svg and errors.svg into `out`.
pub fn write_outputs(
    world: &World,
    runs: &[CompareRun],
    controllers: &[String],
    out: &Path,
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)?;
    let mut header: Vec<String> = Vec::new();
    let rows: Vec<Vec<(String, String)>> = runs.iter().map(|r| columns(&r.metrics)).collect();
    for row in &rows {
        for (k, _) in row {
            if !header.contains(k) {
                header.push(k.clone());
            }
        }
    }
    let csv_path = out.join("compare.csv");
    let mut csv = csv::Writer::from_path(&csv_path)?;
    csv.write_record(
        ["controller", "seed"]
            .into_iter()
            .chain(header.iter().map(String::as_str)),
    )?;
    for (r, row) in runs.iter().zip(&rows) {
        let seed = r.seed.to_string();
        let cells = header.iter().map(|h| {
            row.iter()
                .find(|(k, _)| k == h)
                .map(|(_, v)| v.as_str())
                .unwrap_or("")
        });
        csv.write_record([r.controller.as_str(), &seed].into_iter().chain(cells))?;
    }
    csv.flush()?;
    drop(csv);
    let md_path = out.join("summary.md");
    std::fs::write(
        &md_path,
        format!(
            "# {}: {} controller(s) × {} seed(s)\n\n{}",
            world.name,
            controllers.len(),
            runs.len() / controllers.len().max(1),
            summary(runs, controllers)
        ),
    )?;
    // overlays: the first seed of each controller
    let t_end = world.simulation.duration;
    let n = 400;
    let reference: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let p = world.reference.sample(t_end * k as f64 / n as f64).position;
            (p.x, p.y)
        })
        .collect();
    let overlays: Vec<Overlay> = controllers
        .iter()
        .filter_map(|c| runs.iter().find(|r| &r.controller == c))
        .map(|r| Overlay {
            label: r.controller.clone(),
            path: r.path.clone(),
            error: r.error.clone(),
        })
        .collect();
    let mut written = vec![csv_path, md_path];
    written.extend(
        write_overlays(&reference, &overlays, out)
            .map_err(|e| std::io::Error::other(e.to_string()))?,
    );
    Ok(written)
}
