//! The stepping environments under `flotilla.gym`: [`Env`] (one world) and [`VecEnv`] (K
//! worlds stepped inside Rust across threads), thin shells over the core's
//! [`flotilla::task::Task`], which owns the task (observation, action, reward, termination and
//! truncation; documented there and in `flotilla/gym.py`). This file only converts: numpy
//! arrays and dicts in and out, [`TaskError`] as `flotilla.WorldError`, and the rayon threads
//! of [`VecEnv`].

use flotilla::control::registry::Registry;
use flotilla::runner::PlantKind;
use flotilla::task::{Draw, Randomize, RewardTerms, StepOutcome, Task, TaskError, Weights};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::sync::{Mutex, MutexGuard};

use crate::{bad, guard, metrics_dict, registry, world_error, World};

/// A `{name: number}` dict from Python set, key by key, into `T::default()` by `set` (the
/// core checks each name and value).
fn named_numbers<T: Default, E: std::fmt::Display>(
    d: Option<&Bound<'_, PyDict>>,
    set: impl Fn(&mut T, &str, f64) -> Result<(), E>,
) -> PyResult<T> {
    let mut out = T::default();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let k: String = k.extract()?;
            let v: f64 = v.extract()?;
            set(&mut out, &k, v).map_err(|e| bad(e.to_string()))?;
        }
    }
    Ok(out)
}

/// The reward weights from Python's `reward_weights` dict.
fn weights(d: Option<&Bound<'_, PyDict>>) -> PyResult<Weights> {
    named_numbers(d, Weights::set)
}

/// The start-state ranges from Python's `randomize` dict.
fn randomize(d: Option<&Bound<'_, PyDict>>) -> PyResult<Randomize> {
    named_numbers(d, Randomize::set)
}

/// An episode's start-state draws as a dict with the keys that were drawn.
fn drawn_dict<'py>(py: Python<'py>, d: &Draw) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    if let Some(v) = d.load_lateral {
        out.set_item("load_lateral", v)?;
    }
    if let Some(v) = d.load_heading {
        out.set_item("load_heading", v)?;
    }
    if let Some(v) = &d.slack {
        out.set_item("slack", v.clone())?;
    }
    if let Some(v) = d.current {
        out.set_item("current", v.to_vec())?;
    }
    Ok(out)
}

/// A task that could not be made or reset: bad input, `flotilla.WorldError` (with `problems`
/// when the world broke a rule).
fn task_error(py: Python<'_>, e: TaskError) -> PyErr {
    match &e {
        TaskError::World(we) => world_error(py, we),
        _ => bad(e.to_string()),
    }
}

/// An environment's constructor arguments, as the core takes them.
#[derive(Clone, Copy)]
struct Args {
    plant: PlantKind,
    duration: Option<f64>,
    terminate_on_collision: bool,
    weights: Weights,
    randomize: Randomize,
    tracking_scale: Option<f64>,
}

impl Args {
    /// The arguments from Python's, each checked by the core.
    fn of(
        plant: &str,
        duration: Option<f64>,
        reward_weights: Option<&Bound<'_, PyDict>>,
        terminate_on_collision: bool,
        randomize: Option<&Bound<'_, PyDict>>,
        tracking_scale: Option<f64>,
    ) -> PyResult<Self> {
        Ok(Args {
            plant: plant_arg(plant)?,
            duration,
            terminate_on_collision,
            weights: weights(reward_weights)?,
            randomize: self::randomize(randomize)?,
            tracking_scale,
        })
    }
}

/// The task on `world` from the constructor's arguments; `reg` (the bundled and the
/// Python-registered controllers) recompiles the world, which may name one, at each reset.
fn task(py: Python<'_>, world: &World, a: Args, reg: Registry) -> PyResult<Task> {
    let mut t = Task::new(
        &world.model,
        a.plant,
        a.duration,
        a.terminate_on_collision,
        a.weights,
        reg,
    )
    .map_err(|e| task_error(py, e))?;
    t.set_randomize(a.randomize)
        .map_err(|e| task_error(py, e))?;
    if let Some(l) = a.tracking_scale {
        t.set_tracking_scale(l).map_err(|e| task_error(py, e))?;
    }
    Ok(t)
}

/// (termination, detail) once the episode ended other than by its duration, else (None, "").
fn termination(t: &Task) -> (Option<&'static str>, String) {
    match t.termination() {
        Some((t, d)) => (Some(t), d.to_string()),
        None => (None, String::new()),
    }
}

fn plant_arg(plant: &str) -> PyResult<PlantKind> {
    plant.parse().map_err(bad)
}

/// One world as a stepping environment (the core of `flotilla.gym.TowEnv`).
/// Unsendable: an environment lives on the Python thread that made it.
/// The reward terms of `terms` as a dict of `value(the term's values)`.
fn terms_dict<'py>(
    py: Python<'py>,
    terms: &[RewardTerms],
    value: impl Fn(&[f64]) -> PyResult<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let pick = |f: fn(&RewardTerms) -> f64| terms.iter().map(f).collect::<Vec<f64>>();
    d.set_item("tracking", value(&pick(|t| t.tracking))?)?;
    d.set_item("effort", value(&pick(|t| t.effort))?)?;
    d.set_item("slack", value(&pick(|t| t.slack))?)?;
    d.set_item("snap", value(&pick(|t| t.snap))?)?;
    d.set_item("collision", value(&pick(|t| t.collision))?)?;
    Ok(d)
}

/// The value of a mutex only this object holds (see `Env::task`).
fn exclusive<T>(m: &mut Mutex<T>) -> &mut T {
    m.get_mut().unwrap_or_else(|e| e.into_inner())
}

#[pyclass(module = "flotilla")]
pub struct Env {
    /// In a mutex only so that the class is `Sync` (an env used from another thread is then a
    /// Python error, not a panic); PyO3's borrow flag already makes every access exclusive, so
    /// the lock is never contended.
    task: Mutex<Task>,
    obs: Vec<f64>,
    /// The last step's reward terms.
    terms: RewardTerms,
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (world, plant = "rapier", duration = None, reward_weights = None, terminate_on_collision = true, randomize = None, tracking_scale = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        world: &World,
        plant: &str,
        duration: Option<f64>,
        reward_weights: Option<&Bound<'_, PyDict>>,
        terminate_on_collision: bool,
        randomize: Option<&Bound<'_, PyDict>>,
        tracking_scale: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let args = Args::of(
                plant,
                duration,
                reward_weights,
                terminate_on_collision,
                randomize,
                tracking_scale,
            )?;
            let task = task(py, world, args, registry())?;
            let n = task.vehicles();
            Ok(Env {
                terms: RewardTerms::default(),
                task: Mutex::new(task),
                obs: vec![0.0; Task::obs_dim(n)],
            })
        })
    }

    /// Number of vehicles.
    #[getter]
    fn vehicles(&self) -> usize {
        self.task().vehicles()
    }
    /// Length of the observation vector.
    #[getter]
    fn obs_dim(&self) -> usize {
        Task::obs_dim(self.task().vehicles())
    }
    /// Each observation entry's finite (low, high) bounds, what observations are clipped to.
    fn obs_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let t = self.task();
        let (lo, hi) = t.observation_bounds();
        (PyArray1::from_slice(py, lo), PyArray1::from_slice(py, hi))
    }
    /// Observation entries clipped to their bounds this episode.
    #[getter]
    fn clipped(&self) -> u64 {
        self.task().clipped()
    }
    /// Control period (s): the time one step advances.
    #[getter]
    fn control_period(&self) -> f64 {
        self.task().control_period()
    }
    /// Seed of the current episode.
    #[getter]
    fn seed(&self) -> u64 {
        self.task().seed()
    }
    /// The reward's tracking scale ℓ (m): the load's distance from its reference at which the
    /// tracking bonus is ½ (a tenth of the mean cable length).
    #[getter]
    fn tracking_scale(&self) -> f64 {
        self.task().tracking_scale()
    }

    /// Starts an episode with world seed `seed` (and, for this episode only, the start-state
    /// ranges `randomize`); returns the first observation.
    #[pyo3(signature = (seed, randomize = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        randomize: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let r = match randomize {
                Some(d) => self::randomize(Some(d))?,
                None => self.task().randomize(),
            };
            let (task, obs) = (exclusive(&mut self.task), &mut self.obs);
            py.detach(|| task.reset_with(seed, r, obs))
                .map_err(|e| task_error(py, e))?;
            Ok(PyArray1::from_slice(py, &self.obs))
        })
    }

    /// What the current episode's start drew (`randomize`): a dict with `load_lateral` (m),
    /// `load_heading` (rad), `slack` (per vehicle), `current` ([vx, vy] m/s) for the ranges > 0.
    fn drawn<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        drawn_dict(py, self.task().drawn())
    }

    /// One control tick: returns (observation, reward, terminated, truncated, tracking error).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, bool, bool, f64)> {
        guard(|| {
            let a = action.as_array();
            let n = self.task().vehicles();
            if a.shape() != [n, 2] {
                return Err(bad(format!(
                    "action has shape {:?}; expected ({n}, 2)",
                    a.shape()
                )));
            }
            let flat: Vec<f64> = a.iter().copied().collect();
            let (task, obs) = (exclusive(&mut self.task), &mut self.obs);
            let s = py.detach(|| task.step(&flat, obs));
            self.terms = s.terms;
            Ok((
                PyArray1::from_slice(py, &self.obs),
                s.reward,
                s.terminated,
                s.truncated,
                s.error,
            ))
        })
    }

    /// Simulation time (s).
    #[getter]
    fn t(&self) -> f64 {
        self.task().t()
    }

    /// The scene as the ground truth has it now, for drawing: `t`, `tank` [x, y] size (m),
    /// `reference` [x, y, heading], `load` [x, y, heading] and `load_size` [length, width],
    /// `vehicles` [[x, y, heading], ...] and `vehicle_sizes`, `cables` (per cable its polyline
    /// from the vehicle's hitch through a chain's nodes to the load's attach point; empty once
    /// broken). `None` if the task has no episode.
    fn scene<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let task = self.task();
        let Some(r) = task.runner() else {
            return Ok(None);
        };
        let model = r.model();
        let w = model.world();
        let s = r.plant().state();
        let size = |h: &flotilla::world::Hull| match *h {
            flotilla::world::Hull::Box { length, width }
            | flotilla::world::Hull::Capsule { length, width } => [length, width],
            flotilla::world::Hull::Circle { radius } => [2.0 * radius, 2.0 * radius],
        };
        let pose = |b: &flotilla::plant::BodyState| [b.position.x, b.position.y, b.heading];
        let at = |b: &flotilla::plant::BodyState, p: [f64; 2]| {
            let (sn, cs) = b.heading.sin_cos();
            [
                b.position.x + cs * p[0] - sn * p[1],
                b.position.y + sn * p[0] + cs * p[1],
            ]
        };
        let d = PyDict::new(py);
        d.set_item("t", s.t)?;
        d.set_item("tank", w.tank.size.to_vec())?;
        let rf = w.reference.sample(s.t);
        d.set_item("reference", vec![rf.position.x, rf.position.y, rf.heading])?;
        d.set_item("load", pose(&s.load).to_vec())?;
        d.set_item("load_size", size(&w.load.hull).to_vec())?;
        let vehicles: Vec<Vec<f64>> = s.vehicles.iter().map(|v| pose(v).to_vec()).collect();
        d.set_item("vehicles", vehicles)?;
        let sizes: Vec<Vec<f64>> = w.vehicles.iter().map(|v| size(&v.hull).to_vec()).collect();
        d.set_item("vehicle_sizes", sizes)?;
        let cables: Vec<Vec<[f64; 2]>> = (0..s.vehicles.len())
            .map(|i| {
                if s.cables[i].condition == flotilla::plant::CableCondition::Broken {
                    return Vec::new();
                }
                let h = model.hitch(i);
                let mut line = vec![at(&s.vehicles[i], h.vehicle)];
                line.extend(s.cable_nodes[i].iter().map(|p| [p.x, p.y]));
                line.push(at(&s.load, h.load));
                line
            })
            .collect();
        d.set_item("cables", cables)?;
        Ok(Some(d))
    }

    /// The last step's reward terms, unweighted: `tracking` (the bonus 1/(1 + (e/ℓ)²)),
    /// `effort`, `slack`, `snap`, `collision` (the reward is w_tracking × tracking − Σ weight ×
    /// the others).
    fn reward_terms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        terms_dict(py, std::slice::from_ref(&self.terms), |v| {
            Ok(pyo3::types::PyFloat::new(py, v[0]).into_any())
        })
    }

    /// (termination, detail) once the episode ended other than by its duration, else
    /// (None, "").
    fn termination(&self) -> (Option<&'static str>, String) {
        termination(&self.task())
    }

    /// The metrics of the episode so far (the keys of `metrics.json`).
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| match self.task().metrics() {
            Some(m) => metrics_dict(py, &m),
            None => Err(bad("metrics before reset")),
        })
    }
}

/// K copies of one world stepped inside Rust, in parallel (the core of
/// `flotilla.gym.TowVectorEnv` and `flotilla.sb3.TowSB3VecEnv`). Next-step autoreset (the
/// default): an environment whose episode ended at a step is reset at its next step (that
/// step's action ignored, reward 0, the reset observation returned). Same-step autoreset
/// (`same_step=True`): it is reset within the step that ended it, the reset observation
/// returned and the ended episode's last one kept (`final_observations`). Either way episode
/// e since the last `reset` of env k has the seed `base + k + K·e`.
#[pyclass(module = "flotilla")]
pub struct VecEnv {
    /// In a mutex for `Sync`, as `Env::task`.
    tasks: Mutex<Vec<Task>>,
    needs_reset: Vec<bool>,
    episode: Vec<u64>,
    base: u64,
    same_step: bool,
    obs: Vec<f64>,
    /// Same-step mode: the last observation of each episode that ended in the last step.
    final_obs: Vec<f64>,
    out: Vec<StepOutcome>,
    /// (termination, detail) of each episode that ended in the last step.
    ended: Vec<(Option<&'static str>, String)>,
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (world, num_envs, plant = "rapier", duration = None, reward_weights = None, terminate_on_collision = true, randomize = None, same_step = false, tracking_scale = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        world: &World,
        num_envs: usize,
        plant: &str,
        duration: Option<f64>,
        reward_weights: Option<&Bound<'_, PyDict>>,
        terminate_on_collision: bool,
        randomize: Option<&Bound<'_, PyDict>>,
        same_step: bool,
        tracking_scale: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            if num_envs == 0 || num_envs > 4096 {
                return Err(bad(format!(
                    "num_envs must be in 1..=4096 (got {num_envs})"
                )));
            }
            let args = Args::of(
                plant,
                duration,
                reward_weights,
                terminate_on_collision,
                randomize,
                tracking_scale,
            )?;
            let reg = registry();
            let tasks = (0..num_envs)
                .map(|_| task(py, world, args, reg.clone()))
                .collect::<PyResult<Vec<Task>>>()?;
            let dim = Task::obs_dim(tasks[0].vehicles());
            Ok(VecEnv {
                needs_reset: vec![false; num_envs],
                episode: vec![0; num_envs],
                base: world.model.world().simulation.seed,
                same_step,
                obs: vec![0.0; dim * num_envs],
                final_obs: vec![0.0; dim * num_envs],
                out: vec![StepOutcome::default(); num_envs],
                ended: vec![(None, String::new()); num_envs],
                tasks: Mutex::new(tasks),
            })
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.tasks().len()
    }
    #[getter]
    fn vehicles(&self) -> usize {
        self.tasks()[0].vehicles()
    }
    #[getter]
    fn obs_dim(&self) -> usize {
        Task::obs_dim(self.tasks()[0].vehicles())
    }
    /// Control period (s): the time one step advances.
    #[getter]
    fn control_period(&self) -> f64 {
        self.tasks()[0].control_period()
    }
    /// The reward's tracking scale ℓ (m), as `Env.tracking_scale`.
    #[getter]
    fn tracking_scale(&self) -> f64 {
        self.tasks()[0].tracking_scale()
    }
    /// Each observation entry's finite (low, high) bounds (every env's: the same world).
    fn obs_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let tasks = self.tasks();
        let (lo, hi) = tasks[0].observation_bounds();
        (PyArray1::from_slice(py, lo), PyArray1::from_slice(py, hi))
    }

    /// Resets every environment (env k with seed `seed + k`; the episodes this reset begins
    /// with the start-state ranges `randomize` when given, later ones with the
    /// constructor's); returns observations (K, D).
    #[pyo3(signature = (seed, randomize = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        randomize: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let r = match randomize {
                Some(d) => self::randomize(Some(d))?,
                None => self.tasks()[0].randomize(),
            };
            self.base = seed;
            let k = self.tasks().len();
            let dim = self.obs.len() / k;
            let (tasks, obs) = (exclusive(&mut self.tasks), &mut self.obs);
            py.detach(|| {
                tasks
                    .par_iter_mut()
                    .zip(obs.par_chunks_mut(dim))
                    .enumerate()
                    .try_for_each(|(i, (t, o))| t.reset_with(seed.wrapping_add(i as u64), r, o))
            })
            .map_err(|e| task_error(py, e))?;
            self.needs_reset.fill(false);
            self.episode.fill(0);
            self.out.fill(StepOutcome::default());
            self.ended.fill((None, String::new()));
            self.observations(py)
        })
    }

    /// One control tick of every environment with actions (K, N, 2): returns (observations
    /// (K, D), rewards (K), terminated (K), truncated (K), tracking errors (K)).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray3<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        guard(|| {
            let k = self.tasks().len();
            let n = self.tasks()[0].vehicles();
            let a = actions.as_array();
            if a.shape() != [k, n, 2] {
                return Err(bad(format!(
                    "actions have shape {:?}; expected ({k}, {n}, 2)",
                    a.shape()
                )));
            }
            let a = a.as_standard_layout();
            let flat = a.as_slice().expect("standard layout");
            let dim = self.obs.len() / k;
            let (base, kk, same_step) = (self.base, k as u64, self.same_step);
            let (tasks, obs, fin, out, ended, needs, episode) = (
                exclusive(&mut self.tasks),
                &mut self.obs,
                &mut self.final_obs,
                &mut self.out,
                &mut self.ended,
                &mut self.needs_reset,
                &mut self.episode,
            );
            py.detach(|| {
                tasks
                    .par_iter_mut()
                    .zip(obs.par_chunks_mut(dim))
                    .zip(fin.par_chunks_mut(dim))
                    .zip(out.par_iter_mut())
                    .zip(ended.par_iter_mut())
                    .zip(needs.par_iter_mut())
                    .zip(episode.par_iter_mut())
                    .enumerate()
                    .try_for_each(|(i, ((((((t, o), f), s), end), need), e))| {
                        let mut next_episode = |t: &mut Task, o: &mut [f64]| {
                            *e += 1;
                            t.reset(base.wrapping_add(i as u64).wrapping_add(kk * *e), o)
                        };
                        *end = (None, String::new());
                        if *need {
                            next_episode(t, o)?;
                            *s = StepOutcome::default();
                            *need = false;
                            return Ok::<(), TaskError>(());
                        }
                        *s = t.step(&flat[2 * n * i..2 * n * (i + 1)], o);
                        if s.terminated || s.truncated {
                            *end = termination(t);
                            if same_step {
                                f.copy_from_slice(o);
                                next_episode(t, o)?;
                            } else {
                                *need = true;
                            }
                        }
                        Ok(())
                    })
            })
            .map_err(|e| task_error(py, e))?;
            let rewards: Vec<f64> = self.out.iter().map(|s| s.reward).collect();
            let term: Vec<bool> = self.out.iter().map(|s| s.terminated).collect();
            let trunc: Vec<bool> = self.out.iter().map(|s| s.truncated).collect();
            let err: Vec<f64> = self.out.iter().map(|s| s.error).collect();
            Ok((
                self.observations(py)?,
                PyArray1::from_vec(py, rewards),
                PyArray1::from_vec(py, term),
                PyArray1::from_vec(py, trunc),
                PyArray1::from_vec(py, err),
            ))
        })
    }

    /// Same-step mode: the last observation (K, D) of each episode that ended in the last step
    /// (the rows of the others are those of earlier ends, or 0).
    fn final_observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.tasks().len();
        let dim = self.final_obs.len() / k;
        PyArray1::from_slice(py, &self.final_obs).reshape([k, dim])
    }

    /// Per environment: (termination, detail) of the episode that ended in the last step other
    /// than by its duration, else (None, "").
    fn terminations(&self) -> Vec<(Option<&'static str>, String)> {
        self.ended.clone()
    }

    /// The last step's reward terms per environment, unweighted: a dict of arrays (K) with
    /// the keys of `Env.reward_terms` (zeros for an environment that was reset in the step).
    fn reward_terms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let terms: Vec<RewardTerms> = self.out.iter().map(|o| o.terms).collect();
        terms_dict(py, &terms, |v| Ok(PyArray1::from_slice(py, v).into_any()))
    }
}

impl Env {
    fn task(&self) -> MutexGuard<'_, Task> {
        self.task.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl VecEnv {
    fn tasks(&self) -> MutexGuard<'_, Vec<Task>> {
        self.tasks.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.tasks().len();
        let dim = self.obs.len() / k;
        PyArray1::from_slice(py, &self.obs).reshape([k, dim])
    }
}
