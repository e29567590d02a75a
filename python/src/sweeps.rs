//! `sweep`, `suite` and `merge` for Python: argument conversion around the core's
//! [`flotilla::sweep`] harness (the same plans, shards, resume and outputs as the command
//! line), and the outcome as a dict.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use flotilla::control::registry::Registry;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{bad, guard, registry, FlotillaError};

fn shard_arg(shard: Option<&str>) -> PyResult<Option<flotilla::sweep::Shard>> {
    shard.map(|s| s.parse().map_err(bad)).transpose()
}

fn outcome_dict<'py>(
    py: Python<'py>,
    out: &Path,
    o: &flotilla::sweep::Outcome,
) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("out", out.display().to_string())?;
    d.set_item("total", o.total)?;
    d.set_item("in_shard", o.in_shard)?;
    d.set_item("skipped", o.skipped)?;
    d.set_item("executed", o.executed)?;
    let overall = PyDict::new(py);
    for (name, runs, ok) in &o.overall {
        let c = PyDict::new(py);
        c.set_item("runs", runs)?;
        c.set_item("successes", ok)?;
        overall.set_item(name, c)?;
    }
    d.set_item("controllers", overall)?;
    let files: Vec<String> = o.files.iter().map(|f| f.display().to_string()).collect();
    d.set_item("files", files)?;
    Ok(d.into_any())
}

fn sweep_error(e: flotilla::sweep::SweepError) -> PyErr {
    match e {
        flotilla::sweep::SweepError::Bad(m) => bad(m),
        flotilla::sweep::SweepError::Io(m) => FlotillaError::new_err(m),
        e @ flotilla::sweep::SweepError::Interrupted => FlotillaError::new_err(e.to_string()),
    }
}

/// What `sweep` and `suite` call: a plan file run (or resumed) into a directory.
type PlanRun = fn(
    &Path,
    &Registry,
    &flotilla::sweep::Options,
    &Path,
) -> Result<flotilla::sweep::Outcome, flotilla::sweep::SweepError>;

/// Runs plan file `file` into `out` with the Python-registered controllers, GIL released.
fn run_plan<'py>(
    py: Python<'py>,
    run: PlanRun,
    file: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let shard = shard_arg(shard)?;
        let reg = registry();
        let flag = Arc::new(AtomicBool::new(false));
        let options = flotilla::sweep::Options {
            jobs,
            shard,
            interrupt: Some(flag.clone()),
        };
        // Ctrl-C stops the runs under way; the finished rows stay (see `interrupt`)
        let o = crate::interrupt::interruptible(py, &flag, || run(&file, &reg, &options, &out))?
            .map_err(sweep_error)?;
        outcome_dict(py, &out, &o)
    })
}

/// Runs (or resumes) a sweep spec into `out`, as `flotilla sweep SPEC --out OUT` does; Python
/// controllers registered by name may be named in it. Returns a dict with the output paths.
#[pyfunction]
#[pyo3(signature = (spec, out, jobs = None, shard = None))]
pub(crate) fn sweep<'py>(
    py: Python<'py>,
    spec: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    run_plan(py, flotilla::sweep::sweep, spec, out, jobs, shard)
}

/// Runs (or resumes) a scenario suite into `out`, as `flotilla suite SUITE --out OUT` does.
#[pyfunction]
#[pyo3(signature = (suite, out, jobs = None, shard = None))]
pub(crate) fn suite<'py>(
    py: Python<'py>,
    suite: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    run_plan(py, flotilla::sweep::suite, suite, out, jobs, shard)
}

/// Joins the outputs of sharded sweeps or suites (`dirs`) into what one unsharded run writes,
/// as `flotilla merge` does.
#[pyfunction]
pub(crate) fn merge<'py>(
    py: Python<'py>,
    dirs: Vec<PathBuf>,
    out: PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        if dirs.is_empty() {
            return Err(bad("merge: no directories given"));
        }
        let reg = registry();
        let o = py
            .detach(|| flotilla::sweep::merge(&dirs, &out, &reg))
            .map_err(sweep_error)?;
        outcome_dict(py, &out, &o)
    })
}
