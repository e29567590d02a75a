//! `flotilla._flotilla`: the Python bindings' compiled core (PyO3). It owns the boundary
//! between Python and the library: worlds compiled once into a [`World`] (bad input raises
//! `flotilla.WorldError` with the CLI's file/line/field/rule lines), runs, comparisons, sweeps
//! and suites with the Python-registered controllers beside the bundled ones, Python
//! controllers inside the Rust runner ([`controller`]), and the stepping environments under
//! `flotilla.gym` ([`env`]). No Rust panic crosses into Python: every entry point catches one
//! and raises `flotilla.FlotillaError`; the GIL is released while Rust runs.

mod controller;
mod dict;
mod env;
mod interrupt;
mod sweeps;

use std::collections::BTreeMap;
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use flotilla::control::registry::Registry;
use flotilla::metrics::Metrics;
use flotilla::rundir::{write_run, Provenance, RunOptions};
use flotilla::runlog::{LogColumn, LogTable};
use flotilla::runner::{Episode, LogObserver, PlantKind};
use flotilla::world::Model;
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(
    flotilla,
    WorldError,
    PyValueError,
    "Bad input: a world file, an override, a spec or an argument breaks a rule. The message \
     has one line per problem (file, line, field, rule), as the command line prints them; \
     `problems` holds them as dicts."
);
create_exception!(
    flotilla,
    FlotillaError,
    PyRuntimeError,
    "A failure that is not bad input: an output that could not be written, or an internal \
     error (a caught Rust panic)."
);

/// Runs `f`, turning a Rust panic into `FlotillaError` (a panic must never reach Python).
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = flotilla::runner::panic_message(payload.as_ref());
            Err(FlotillaError::new_err(format!(
                "internal error (please report): {msg}"
            )))
        }
    }
}

/// `flotilla.WorldError` from the library's world error: one line per problem.
fn world_error(py: Python<'_>, e: &flotilla::world::WorldError) -> PyErr {
    let lines: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
    let err = WorldError::new_err(lines.join("\n"));
    let problems = PyList::empty(py);
    for p in &e.problems {
        let d = PyDict::new(py);
        let _ = d.set_item("file", &p.file);
        let _ = d.set_item("line", p.line);
        let _ = d.set_item("col", p.col);
        let _ = d.set_item("field", &p.field);
        let _ = d.set_item("rule", &p.rule);
        let _ = problems.append(d);
    }
    let _ = err.value(py).setattr("problems", problems);
    err
}

fn bad(msg: impl std::fmt::Display) -> PyErr {
    WorldError::new_err(msg.to_string())
}

/// Controllers registered from Python: name → (summary, factory).
type PyRegistered = BTreeMap<String, (String, Arc<Py<PyAny>>)>;

static PY_CONTROLLERS: Mutex<PyRegistered> = Mutex::new(BTreeMap::new());

/// The bundled controllers and every one registered from Python.
pub(crate) fn registry() -> Registry {
    let mut reg = Registry::builtin();
    let py_ctrls = PY_CONTROLLERS.lock().unwrap_or_else(|e| e.into_inner());
    for (name, (summary, factory)) in py_ctrls.iter() {
        let factory = factory.clone();
        let label = name.clone();
        // a name taken by a bundled controller was refused at registration
        let _ = reg.register_fn(name, summary, move |params| {
            controller::build_from_factory(&factory, &label, params)
        });
    }
    reg
}

/// Registers a controller *instance* under `name`. With `copy`, every run gets its own
/// `copy.deepcopy` of it (`compare` runs in parallel: a shared object would interleave its
/// runs' state); without, the runs use the object itself (`run`: the caller may inspect it).
fn register_instance(
    reg: &mut Registry,
    name: &str,
    obj: Arc<Py<PyAny>>,
    copy: bool,
) -> PyResult<()> {
    let label = name.to_string();
    reg.register_fn(name, "a Python controller instance", move |_| {
        let obj = if copy {
            Python::attach(|py| {
                let c = py
                    .import("copy")
                    .and_then(|m| m.call_method1("deepcopy", (obj.bind(py),)))
                    .map_err(|e| controller::describe(py, &e))?;
                Ok::<_, String>(Arc::new(c.unbind()))
            })?
        } else {
            obj.clone()
        };
        Ok::<_, String>(Box::new(controller::PyController::new(obj, label.clone())))
    })
    .map_err(bad)
}

/// The registry with, in addition, a controller instance passed to `run` (see
/// [`register_instance`]).
fn registry_with_instance(instance: Option<(&str, Arc<Py<PyAny>>)>) -> PyResult<Registry> {
    let mut reg = registry();
    if let Some((name, obj)) = instance {
        register_instance(&mut reg, name, obj, false)?;
    }
    Ok(reg)
}

/// An episode that could not start, as the Python exception of its kind.
fn setup_error(py: Python<'_>, e: &flotilla::runner::SetupError) -> PyErr {
    match e {
        flotilla::runner::SetupError::World(we) => world_error(py, we),
        _ => bad(e.to_string()),
    }
}

/// A world file compiled once into an immutable model (MuJoCo's model): `load_world`'s result.
#[pyclass(module = "flotilla", frozen)]
pub struct World {
    pub(crate) model: Model,
    pub(crate) path: PathBuf,
    pub(crate) overrides: Vec<String>,
    /// The text the world was read from (before the overrides): what a pickle carries, so
    /// that the unpickled world is this one even where the file is not (another process, a
    /// Ray worker) or has changed since.
    pub(crate) text: Arc<str>,
}

/// A world from its `text` (named `name` in messages) after `overrides`.
fn world_from_text(
    py: Python<'_>,
    text: &str,
    name: &str,
    overrides: Vec<String>,
) -> PyResult<World> {
    let reg = registry();
    let spec =
        flotilla::world::load_str_with(text, name, &overrides).map_err(|e| world_error(py, &e))?;
    let model = Model::compile(&spec, &reg).map_err(|e| world_error(py, &e))?;
    Ok(World {
        model,
        path: PathBuf::from(name),
        overrides,
        text: Arc::from(text),
    })
}

/// Unpickles a `World` (see `World.__reduce__`).
#[pyfunction]
fn _world_from_pickle(
    py: Python<'_>,
    text: &str,
    name: &str,
    overrides: Vec<String>,
) -> PyResult<World> {
    guard(|| world_from_text(py, text, name, overrides))
}

#[pymethods]
impl World {
    /// Path of the world file.
    #[getter]
    fn path(&self) -> String {
        self.path.display().to_string()
    }
    /// The `--set` overrides applied.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }
    /// The text the world was read from, before the overrides.
    #[getter]
    fn text(&self) -> String {
        self.text.to_string()
    }
    /// Number of vehicles.
    #[getter]
    fn vehicles(&self) -> usize {
        self.model.vehicle_count()
    }
    /// Physics step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.model.dt()
    }
    /// Time between two control ticks (s).
    #[getter]
    fn control_period(&self) -> f64 {
        self.model.plant_info().control_period
    }
    /// Run length (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.model.world().simulation.duration
    }
    /// The world's seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.model.world().simulation.seed
    }
    /// The world's controller (`[controller] kind`).
    #[getter]
    fn controller(&self) -> String {
        self.model.world().controller.kind.clone()
    }
    /// What a controller is told about the plant (masses, drag, thrusters, cables), as at
    /// `reset`.
    fn plant_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        controller::plant_info(py, self.model.plant_info())
    }
    /// A world from TOML text (a world file's content); `name` stands for the file in
    /// messages; `set` as `load_world`'s. Raises `WorldError` on bad input.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", set = None))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        name: &str,
        set: Option<Vec<String>>,
    ) -> PyResult<World> {
        guard(|| world_from_text(py, text, name, set.unwrap_or_default()))
    }

    /// A world from a dict of a world file's tables (what `tomllib.loads` of a world file
    /// gives); `name` stands for the file in messages, `set` as `load_world`'s. Raises
    /// `TypeError` for a key that is not a `str` or a value a world file cannot hold (naming
    /// its key path), `WorldError` for a world that breaks a rule.
    #[staticmethod]
    #[pyo3(signature = (d, name = "<dict>", set = None))]
    fn from_dict(
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
        name: &str,
        set: Option<Vec<String>>,
    ) -> PyResult<World> {
        guard(|| {
            let table = dict::table(d)?;
            let text = toml::to_string(&table).map_err(|e| bad(format!("world dict: {e}")))?;
            world_from_text(py, &text, name, set.unwrap_or_default())
        })
    }

    /// Pickles as its text, name and overrides (compiled again on unpickling).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let f = py
            .import("flotilla._flotilla")?
            .getattr("_world_from_pickle")?;
        let args = (
            self.text.to_string(),
            self.path.display().to_string(),
            self.overrides.clone(),
        )
            .into_pyobject(py)?
            .into_any();
        Ok((f, args))
    }

    fn __repr__(&self) -> String {
        format!(
            "World('{}', vehicles={}, dt={}, duration={})",
            self.path.display(),
            self.model.vehicle_count(),
            self.model.dt(),
            self.duration()
        )
    }
}

/// Reads and compiles a world file with `--set`-style overrides (`"load.mass=0.3"`), against
/// the bundled and the Python-registered controllers. Raises `WorldError` on bad input.
#[pyfunction]
#[pyo3(signature = (path, set = None))]
fn load_world(py: Python<'_>, path: PathBuf, set: Option<Vec<String>>) -> PyResult<World> {
    guard(|| {
        let overrides = set.unwrap_or_default();
        let reg = registry();
        let model = Model::load(&path, &overrides, &reg).map_err(|e| world_error(py, &e))?;
        // read again for pickling (the loader checked it is a readable regular file)
        let text = std::fs::read_to_string(&path).map_err(internal)?;
        Ok(World {
            model,
            path,
            overrides,
            text: Arc::from(text),
        })
    })
}

/// The metrics as a Python dict (through their JSON form, the same as `metrics.json`).
fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyAny>> {
    json_to_py(py, &serde_json::to_string(m).map_err(internal)?)
}

fn json_to_py<'py>(py: Python<'py>, json: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (json,))
}

fn internal(e: impl std::fmt::Display) -> PyErr {
    FlotillaError::new_err(e.to_string())
}

/// A controller argument: a registered name, or a Python object with `reset` and `update`
/// (run under the name `python:<its class>`).
fn controller_arg(
    py: Python<'_>,
    world: &World,
    controller: Option<&Bound<'_, PyAny>>,
) -> PyResult<(String, Option<Arc<Py<PyAny>>>)> {
    match controller {
        None => Ok((world.model.world().controller.kind.clone(), None)),
        Some(c) => {
            if let Ok(name) = c.extract::<String>() {
                // blame the argument, not the world file's `controller.kind` it would land in
                let reg = registry();
                if reg.find(&name).is_none() {
                    return Err(bad(format!(
                        "controller (argument): unknown controller `{name}`; registered: {}",
                        reg.names()
                    )));
                }
                return Ok((name, None));
            }
            controller::check_controller_object(c)?;
            let class: String = c.get_type().name()?.extract()?;
            let _ = py;
            Ok((
                format!("python:{class}"),
                Some(Arc::new(c.clone().unbind())),
            ))
        }
    }
}

/// Runs one episode of `world` and returns its metrics as a dict (the keys of
/// `metrics.json`). `controller`: a registered name (default: the world's) or a Python
/// controller object; `plant`: "rapier" or "ideal"; `seed` and `duration` default to the
/// world's. With `out`, the run directory is written as `flotilla run --out` writes it
/// (`log.csv`, `metrics.json`, `manifest.json`; `plots`, `replay`, `mcap` add theirs) and its
/// path is under `"run_dir"`. A run that ends other than `completed` still returns its metrics
/// (`termination`, `termination_detail`): it is not an exception.
#[pyfunction]
#[pyo3(signature = (world, controller = None, plant = "rapier", seed = None, duration = None, out = None, log = true, plots = false, replay = false, mcap = false))]
#[allow(clippy::too_many_arguments)]
fn run<'py>(
    py: Python<'py>,
    world: &World,
    controller: Option<&Bound<'py, PyAny>>,
    plant: &str,
    seed: Option<u64>,
    duration: Option<f64>,
    out: Option<PathBuf>,
    log: bool,
    plots: bool,
    replay: bool,
    mcap: bool,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let (name, instance) = controller_arg(py, world, controller)?;
        let reg = registry_with_instance(instance.as_ref().map(|o| (name.as_str(), o.clone())))?;
        let plant: PlantKind = plant.parse().map_err(bad)?;
        let w = world.model.world();
        let episode = Episode {
            seed: seed.unwrap_or(w.simulation.seed),
            controller: name,
            duration: duration.unwrap_or(w.simulation.duration),
            plant,
        };
        if !episode.duration.is_finite() || episode.duration <= 0.0 {
            return Err(bad(format!(
                "duration must be a finite number > 0 (got {})",
                episode.duration
            )));
        }
        let model = &world.model;
        // Ctrl-C ends the run at its next step and is raised (see `interrupt`)
        let flag = Arc::new(std::sync::atomic::AtomicBool::new(false));
        match out {
            Some(dir) => {
                let options = RunOptions {
                    log: log || plots || replay || mcap,
                    plots,
                    replay,
                    mcap,
                    interrupt: Some(flag.clone()),
                };
                let provenance = Provenance {
                    world_file: world.path.display().to_string(),
                    overrides: world.overrides.clone(),
                };
                let rec = interrupt::interruptible(py, &flag, || {
                    write_run(model, &episode, &reg, &dir, &options, &provenance)
                })?
                .map_err(|e| match &e {
                    flotilla::rundir::RunError::Setup(flotilla::runner::SetupError::World(we)) => {
                        world_error(py, we)
                    }
                    _ if e.is_bad_input() => bad(e.to_string()),
                    _ => internal(e),
                })?;
                let d = metrics_dict(py, &rec.metrics)?;
                d.set_item("run_dir", rec.dir.display().to_string())?;
                Ok(d)
            }
            None => {
                let m = interrupt::interruptible(py, &flag, || {
                    let mut runner = episode.runner(model, &reg)?;
                    runner.watch_interrupt(flag.clone());
                    Ok::<_, flotilla::runner::SetupError>(
                        runner
                            .run(None::<std::io::Sink>)
                            .expect("no output to fail"),
                    )
                })?
                .map_err(|e| setup_error(py, &e))?;
                metrics_dict(py, &m)
            }
        }
    })
}

/// Every named controller (default: all registered) on `world` over `seeds` seeds (1, 2, …;
/// or the given list), in parallel: a list of dicts, one per run, with `controller`, `seed`
/// and the metrics. With `out`, `compare.csv`, `summary.md` and the figures are written there
/// as `flotilla compare --out` writes them.
#[pyfunction]
#[pyo3(signature = (world, controllers = None, seeds = None, out = None))]
fn compare<'py>(
    py: Python<'py>,
    world: &World,
    controllers: Option<Vec<Bound<'py, PyAny>>>,
    seeds: Option<&Bound<'py, PyAny>>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let mut reg = registry();
        let names: Vec<String> = match controllers {
            None => reg.entries().iter().map(|e| e.name.clone()).collect(),
            Some(list) => {
                let mut names: Vec<String> = Vec::new();
                let mut instances: Vec<Arc<Py<PyAny>>> = Vec::new();
                for c in &list {
                    let (mut name, instance) = controller_arg(py, world, Some(c))?;
                    if let Some(obj) = instance {
                        if instances.iter().any(|o| o.bind(py).is(obj.bind(py))) {
                            return Err(bad(format!(
                                "controllers: the same `{name}` instance is listed twice"
                            )));
                        }
                        // two instances of one class are two controllers: `Name`, `Name#2`
                        let base = name.clone();
                        let mut k = 2;
                        while names.contains(&name) {
                            name = format!("{base}#{k}");
                            k += 1;
                        }
                        register_instance(&mut reg, &name, obj.clone(), true)?;
                        instances.push(obj);
                    }
                    names.push(name);
                }
                names
            }
        };
        flotilla::compare::check_controllers(&names, &reg)
            .map_err(|e| bad(format!("controllers: {e}")))?;
        let seeds: Vec<u64> = match seeds {
            None => vec![1],
            Some(s) => {
                if let Ok(n) = s.extract::<u64>() {
                    if n == 0 || n > 100_000 {
                        return Err(bad(format!("seeds must be in 1..=100000 (got {n})")));
                    }
                    (1..=n).collect()
                } else {
                    s.extract::<Vec<u64>>()?
                }
            }
        };
        if seeds.is_empty() {
            return Err(bad("seeds: the list is empty"));
        }
        let model = &world.model;
        let flag = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let runs = interrupt::interruptible(py, &flag, || {
            flotilla::compare::run_all_with(model, &reg, &names, &seeds, false, Some(&flag))
        })?;
        if let Some(dir) = &out {
            py.detach(|| flotilla::compare::write_outputs(model.world(), &runs, &names, dir))
                .map_err(internal)?;
        }
        let list = PyList::empty(py);
        for r in &runs {
            let d = metrics_dict(py, &r.metrics)?;
            d.set_item("controller", &r.controller)?;
            d.set_item("seed", r.seed)?;
            list.append(d)?;
        }
        Ok(list.into_any())
    })
}

/// Registers a Python controller class (or any factory) by name, so world files, `run`,
/// `compare`, `sweep` and `suite` can name it. Each run calls `factory(**params)` with the
/// world's `[controller.params.<name>]` table, then `reset(plant_info, seed)` and
/// `update(obs)` on the object it returns.
#[pyfunction]
#[pyo3(signature = (name, factory, summary = ""))]
fn register_controller(name: &str, factory: Bound<'_, PyAny>, summary: &str) -> PyResult<()> {
    guard(|| {
        if !factory.is_callable() {
            return Err(bad(format!(
                "register_controller(`{name}`): the factory must be callable (a class)"
            )));
        }
        // the name must be new, also among the bundled ones
        let mut probe = registry();
        probe
            .register_fn(name, summary, |_| Err(String::new()))
            .map_err(bad)?;
        PY_CONTROLLERS
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(
                name.to_string(),
                (summary.to_string(), Arc::new(factory.unbind())),
            );
        Ok(())
    })
}

/// Removes a controller registered from Python; `KeyError` when no Python controller of that
/// name is registered (a bundled one cannot be removed).
#[pyfunction]
fn unregister_controller(name: &str) -> PyResult<()> {
    let removed = PY_CONTROLLERS
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .remove(name);
    match removed {
        Some(_) => Ok(()),
        None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
            "name: no controller `{name}` was registered from Python (registered: {})",
            registry().names()
        ))),
    }
}

/// Registered controllers: a list of (name, summary), bundled first.
#[pyfunction]
fn controllers() -> Vec<(String, String)> {
    registry()
        .entries()
        .iter()
        .map(|e| (e.name.clone(), e.summary.clone()))
        .collect()
}

/// Reads a run's `log.csv` (a run directory or the file) into a dict of column name → 1-D
/// float64 numpy array.
#[pyfunction]
fn read_log<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let file = if path.is_dir() {
            path.join("log.csv")
        } else {
            path.clone()
        };
        // the core's one log reader: the same checks as `flotilla plot` and `replay`
        let table = py.detach(|| LogTable::read(&file)).map_err(bad)?;
        columns_dict(py, table)
    })
}

/// The columns as a dict of numpy arrays (float64, or str for the state columns).
fn columns_dict<'py>(py: Python<'py>, table: LogTable) -> PyResult<Bound<'py, PyDict>> {
    let np = py.import("numpy")?;
    let d = PyDict::new(py);
    for (n, c) in table.names.iter().zip(table.columns) {
        match c {
            LogColumn::Numbers(v) => d.set_item(n, PyArray1::from_vec(py, v))?,
            LogColumn::States(v) => {
                let words: Vec<&str> = v.iter().map(|s| s.as_str()).collect();
                d.set_item(n, np.call_method1("array", (words,))?)?
            }
        }
    }
    Ok(d)
}

/// `run` without a directory, keeping the log in memory: (metrics dict, log dict of column →
/// numpy array, the columns of `log.csv`).
#[pyfunction]
#[pyo3(signature = (world, controller = None, seed = None))]
fn run_log<'py>(
    py: Python<'py>,
    world: &World,
    controller: Option<&Bound<'py, PyAny>>,
    seed: Option<u64>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    guard(|| {
        let (name, instance) = controller_arg(py, world, controller)?;
        let reg = registry_with_instance(instance.as_ref().map(|o| (name.as_str(), o.clone())))?;
        let episode = Episode {
            seed: seed.unwrap_or(world.model.world().simulation.seed),
            controller: name,
            ..Episode::of(&world.model)
        };
        let model = &world.model;
        let (m, bytes) = py
            .detach(|| {
                let runner = episode.runner(model, &reg)?;
                let mut buf = Vec::new();
                let m = runner
                    .run_observed(&mut [&mut LogObserver::new(&mut buf)])
                    .expect("memory");
                Ok::<_, flotilla::runner::SetupError>((m, buf))
            })
            .map_err(|e| setup_error(py, &e))?;
        let table =
            LogTable::from_reader(bytes.as_slice(), "log.csv".as_ref()).map_err(internal)?;
        Ok((metrics_dict(py, &m)?, columns_dict(py, table)?))
    })
}

#[pymodule]
fn _flotilla(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("WorldError", py.get_type::<WorldError>())?;
    m.add("FlotillaError", py.get_type::<FlotillaError>())?;
    m.add_class::<World>()?;
    m.add_class::<controller::Observation>()?;
    m.add_class::<env::Env>()?;
    m.add_class::<env::VecEnv>()?;
    m.add_function(wrap_pyfunction!(load_world, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_log, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(sweeps::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweeps::suite, m)?)?;
    m.add_function(wrap_pyfunction!(sweeps::merge, m)?)?;
    m.add_function(wrap_pyfunction!(register_controller, m)?)?;
    m.add_function(wrap_pyfunction!(unregister_controller, m)?)?;
    m.add_function(wrap_pyfunction!(controllers, m)?)?;
    m.add_function(wrap_pyfunction!(read_log, m)?)?;
    m.add_function(wrap_pyfunction!(_world_from_pickle, m)?)?;
    Ok(())
}
