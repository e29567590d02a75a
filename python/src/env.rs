//! The stepping environments under `flotilla.gym`: [`Env`] (one world) and [`VecEnv`] (K
//! worlds stepped inside Rust across threads). One step is one control tick of the runner's
//! externally driven mode (`Runner::advance_to_tick` / `apply_tick`): the agent's action is
//! the tick's command, held over the control period like any controller's, with saturation
//! and lag downstream. The vector, the action, the reward and the termination are defined
//! here once and documented in `flotilla/gym.py`.

use flotilla::control::{wrap_angle, HeldMeasurements, Wrench};
use flotilla::metrics::LiveCounts;
use flotilla::runner::{Episode, PlantKind, Runner};
use flotilla::world::Model;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::{bad, guard, metrics_dict, World};

/// Weights of the default reward (see `flotilla/gym.py`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Weights {
    tracking: f64,
    effort: f64,
    slack: f64,
    snap: f64,
    collision: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            tracking: 100.0,
            effort: 0.01,
            slack: 1.0,
            snap: 1.0,
            collision: 10.0,
        }
    }
}

fn weights(d: Option<&Bound<'_, PyDict>>) -> PyResult<Weights> {
    let mut w = Weights::default();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let k: String = k.extract()?;
            let v: f64 = v.extract()?;
            if !v.is_finite() || v < 0.0 {
                return Err(bad(format!(
                    "reward_weights.{k} must be a finite number >= 0 (got {v})"
                )));
            }
            match k.as_str() {
                "tracking" => w.tracking = v,
                "effort" => w.effort = v,
                "slack" => w.slack = v,
                "snap" => w.snap = v,
                "collision" => w.collision = v,
                _ => {
                    return Err(bad(format!(
                        "reward_weights: unknown key `{k}` (known: tracking, effort, slack, \
                         snap, collision)"
                    )))
                }
            }
        }
    }
    Ok(w)
}

/// What one step gives back.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepOut {
    reward: f64,
    terminated: bool,
    truncated: bool,
    /// Ground-truth distance of the load from its reference at the new tick (m).
    error: f64,
}

/// One world driven tick by tick.
pub(crate) struct Core {
    base: Model,
    plant: PlantKind,
    duration: f64,
    terminate_on_collision: bool,
    w: Weights,
    n: usize,
    /// Per vehicle: thruster min, max, separation.
    limits: Vec<(f64, f64, f64)>,
    cable_length: Vec<f64>,
    runner: Option<Runner>,
    held: HeldMeasurements,
    cmd: Vec<Wrench>,
    counts: LiveCounts,
    slack_before: Vec<bool>,
    /// The episode's seed.
    seed: u64,
    done: bool,
}

impl Core {
    fn new(
        world: &World,
        plant: PlantKind,
        duration: Option<f64>,
        terminate_on_collision: bool,
        w: Weights,
    ) -> PyResult<Self> {
        let m = &world.model;
        let duration = duration.unwrap_or(m.world().simulation.duration);
        if !duration.is_finite() || duration <= 0.0 {
            return Err(bad(format!(
                "duration must be a finite number > 0 (got {duration})"
            )));
        }
        let info = m.plant_info();
        let n = m.vehicle_count();
        let mut core = Core {
            base: m.clone(),
            plant,
            duration,
            terminate_on_collision,
            w,
            n,
            limits: info
                .vehicles
                .iter()
                .map(|v| (v.thrusters.min, v.thrusters.max, v.thrusters.separation))
                .collect(),
            cable_length: info.vehicles.iter().map(|v| v.cable_length).collect(),
            runner: None,
            held: HeldMeasurements::new(n),
            cmd: vec![Wrench::default(); n],
            counts: LiveCounts::default(),
            slack_before: vec![false; n],
            seed: m.world().simulation.seed,
            done: true,
        };
        // the episode must be valid (the ideal plant refuses some worlds): fail at creation
        core.build(core.seed).map_err(bad)?;
        Ok(core)
    }

    fn obs_dim(n: usize) -> usize {
        10 + 13 * n
    }

    fn build(&mut self, seed: u64) -> Result<(), String> {
        let reg = crate::registry();
        // the world's own controller: never built, only its name is part of the model
        let episode = Episode {
            seed,
            duration: self.duration,
            plant: self.plant,
            ..Episode::of(&self.base)
        };
        let model = episode.model(&self.base, &reg).map_err(|e| {
            e.problems
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        })?;
        let plant = self.plant.build(&model).map_err(|e| e.to_string())?;
        self.runner = Some(Runner::without_controller(&model, plant));
        Ok(())
    }

    fn reset(&mut self, seed: u64, obs: &mut [f64]) -> Result<(), String> {
        self.build(seed)?;
        self.seed = seed;
        self.held = HeldMeasurements::new(self.n);
        self.cmd.fill(Wrench::default());
        self.counts = LiveCounts::default();
        let r = self.runner.as_mut().expect("built");
        self.done = !r.advance_to_tick();
        self.slack_before = r.observation().cables.iter().map(|c| !c.taut).collect();
        self.observe(obs);
        Ok(())
    }

    /// The observation vector (see `flotilla/gym.py` for the layout).
    fn observe(&mut self, out: &mut [f64]) {
        let r = self.runner.as_ref().expect("reset");
        let o = r.observation();
        self.held.update(o);
        out.fill(0.0);
        let rf = &o.reference;
        let mut k = 0;
        let mut put = |x: f64| {
            out[k] = x;
            k += 1;
        };
        let load = self.held.load.unwrap_or_default();
        let pl = if self.held.load.is_some() {
            load.position
        } else {
            rf.position
        };
        put(pl.x - rf.position.x);
        put(pl.y - rf.position.y);
        put(if self.held.load.is_some() {
            wrap_angle(load.heading - rf.heading)
        } else {
            0.0
        });
        put(load.velocity.x);
        put(load.velocity.y);
        put(load.yaw_rate);
        put(rf.velocity.x);
        put(rf.velocity.y);
        put(rf.turn_rate);
        for v in &self.held.vehicles {
            match v {
                Some(m) => {
                    put(m.position.x - pl.x);
                    put(m.position.y - pl.y);
                    put(m.heading.cos());
                    put(m.heading.sin());
                    put(m.velocity.x);
                    put(m.velocity.y);
                    put(m.yaw_rate);
                }
                None => (0..7).for_each(|_| put(0.0)),
            }
        }
        for (c, l) in o.cables.iter().zip(&self.cable_length) {
            put(c.length / l);
            put(c.tension);
            put(f64::from(u8::from(c.taut)));
        }
        for w in &o.last_applied {
            put(w.force);
            put(w.torque);
        }
        put(f64::from(u8::from(o.load.is_some())));
        for v in &o.vehicles {
            put(f64::from(u8::from(v.is_some())));
        }
    }

    /// One control tick with the normalised action `a` (N × 2: left, right thruster in
    /// [−1, 1]).
    fn step(&mut self, a: &[f64], obs: &mut [f64]) -> StepOut {
        if self.done {
            self.observe(obs);
            return StepOut {
                terminated: true,
                ..Default::default()
            };
        }
        let mut effort = 0.0;
        for (i, (w, &(lo, hi, sep))) in self.cmd.iter_mut().zip(&self.limits).enumerate() {
            let t = |x: f64| {
                let x = if x.is_nan() { x } else { x.clamp(-1.0, 1.0) };
                lo + 0.5 * (x + 1.0) * (hi - lo)
            };
            let (l, r) = (t(a[2 * i]), t(a[2 * i + 1]));
            let scale = hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE);
            effort += ((l / scale).powi(2) + (r / scale).powi(2)) / (2 * self.n) as f64;
            w.force = l + r;
            w.torque = 0.5 * (r - l) * sep;
        }
        let r = self.runner.as_mut().expect("reset");
        let alive = r.apply_tick(&self.cmd) && r.advance_to_tick();
        let counts = r.counts();
        let s = r.plant().state();
        let rf = r.model().world().reference.sample(s.t);
        let error = (s.load.position - rf.position).norm();
        let o = r.observation();
        let broken = o.cables.iter().any(|c| c.broken);
        let slack = o.cables.iter().filter(|c| !c.taut).count() as f64 / self.n as f64;
        let snaps = (counts.snaps - self.counts.snaps) as f64;
        let collisions = (counts.collisions - self.counts.collisions) as f64;
        self.counts = counts;
        let failed = r.termination().is_some();
        let error = if error.is_finite() {
            error
        } else {
            f64::MAX.sqrt()
        };
        let reward = -(self.w.tracking * error * error
            + self.w.effort * if effort.is_finite() { effort } else { 1.0 }
            + self.w.slack * slack
            + self.w.snap * snaps
            + self.w.collision * collisions);
        let terminated = failed || broken || (self.terminate_on_collision && collisions > 0.0);
        let truncated = !alive && !terminated;
        self.done = terminated || truncated;
        self.observe(obs);
        StepOut {
            reward,
            terminated,
            truncated,
            error,
        }
    }

    fn t(&self) -> f64 {
        self.runner
            .as_ref()
            .map_or(0.0, |r| r.steps_done() as f64 * r.model().dt())
    }

    fn termination(&self) -> (Option<&'static str>, String) {
        match self.runner.as_ref().and_then(|r| r.termination()) {
            Some((t, d)) => (Some(t.as_str()), d.to_string()),
            None => (None, String::new()),
        }
    }
}

fn plant_arg(plant: &str) -> PyResult<PlantKind> {
    plant.parse().map_err(bad)
}

/// One world as a stepping environment (the core of `flotilla.gym.TowEnv`).
/// Unsendable: an environment lives on the Python thread that made it.
#[pyclass(module = "flotilla", unsendable)]
pub struct Env {
    core: Core,
    obs: Vec<f64>,
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (world, plant = "rapier", duration = None, reward_weights = None, terminate_on_collision = true))]
    fn new(
        world: &World,
        plant: &str,
        duration: Option<f64>,
        reward_weights: Option<&Bound<'_, PyDict>>,
        terminate_on_collision: bool,
    ) -> PyResult<Self> {
        guard(|| {
            let core = Core::new(
                world,
                plant_arg(plant)?,
                duration,
                terminate_on_collision,
                weights(reward_weights)?,
            )?;
            let n = core.n;
            Ok(Env {
                core,
                obs: vec![0.0; Core::obs_dim(n)],
            })
        })
    }

    /// Number of vehicles.
    #[getter]
    fn vehicles(&self) -> usize {
        self.core.n
    }
    /// Length of the observation vector.
    #[getter]
    fn obs_dim(&self) -> usize {
        Core::obs_dim(self.core.n)
    }
    /// Control period (s): the time one step advances.
    #[getter]
    fn control_period(&self) -> f64 {
        self.core.base.plant_info().control_period
    }
    /// Seed of the current episode.
    #[getter]
    fn seed(&self) -> u64 {
        self.core.seed
    }

    /// Starts an episode with world seed `seed`; returns the first observation.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let (core, obs) = (&mut self.core, &mut self.obs);
            py.detach(|| core.reset(seed, obs)).map_err(bad)?;
            Ok(PyArray1::from_slice(py, &self.obs))
        })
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
            if a.shape() != [self.core.n, 2] {
                return Err(bad(format!(
                    "action has shape {:?}; expected ({}, 2)",
                    a.shape(),
                    self.core.n
                )));
            }
            let flat: Vec<f64> = a.iter().copied().collect();
            let (core, obs) = (&mut self.core, &mut self.obs);
            let s = py.detach(|| core.step(&flat, obs));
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
        self.core.t()
    }

    /// (termination, detail) once the episode ended other than by its duration, else
    /// (None, "").
    fn termination(&self) -> (Option<&'static str>, String) {
        self.core.termination()
    }

    /// The metrics of the episode so far (the keys of `metrics.json`).
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| match &self.core.runner {
            Some(r) => metrics_dict(py, &r.finish(0.0)),
            None => Err(bad("metrics before reset")),
        })
    }
}

/// K copies of one world stepped inside Rust, in parallel (the core of
/// `flotilla.gym.TowVectorEnv`). Next-step autoreset: an environment whose episode ended at
/// a step is reset at its next step (that step's action ignored, reward 0, the reset
/// observation returned), with the seed `base + k + K·e` (episode e since the last `reset`).
#[pyclass(module = "flotilla", unsendable)]
pub struct VecEnv {
    cores: Vec<Core>,
    needs_reset: Vec<bool>,
    episode: Vec<u64>,
    base: u64,
    obs: Vec<f64>,
    out: Vec<StepOut>,
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (world, num_envs, plant = "rapier", duration = None, reward_weights = None, terminate_on_collision = true))]
    fn new(
        world: &World,
        num_envs: usize,
        plant: &str,
        duration: Option<f64>,
        reward_weights: Option<&Bound<'_, PyDict>>,
        terminate_on_collision: bool,
    ) -> PyResult<Self> {
        guard(|| {
            if num_envs == 0 || num_envs > 4096 {
                return Err(bad(format!(
                    "num_envs must be in 1..=4096 (got {num_envs})"
                )));
            }
            let plant = plant_arg(plant)?;
            let w = weights(reward_weights)?;
            let first = Core::new(world, plant, duration, terminate_on_collision, w)?;
            let dim = Core::obs_dim(first.n);
            let mut cores = vec![first];
            for _ in 1..num_envs {
                cores.push(Core::new(
                    world,
                    plant,
                    duration,
                    terminate_on_collision,
                    w,
                )?);
            }
            Ok(VecEnv {
                needs_reset: vec![false; num_envs],
                episode: vec![0; num_envs],
                base: world.model.world().simulation.seed,
                obs: vec![0.0; dim * num_envs],
                out: vec![StepOut::default(); num_envs],
                cores,
            })
        })
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.cores.len()
    }
    #[getter]
    fn vehicles(&self) -> usize {
        self.cores[0].n
    }
    #[getter]
    fn obs_dim(&self) -> usize {
        Core::obs_dim(self.cores[0].n)
    }

    /// Resets every environment (env k with seed `seed + k`); returns observations (K, D).
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            self.base = seed;
            let k = self.cores.len();
            let dim = self.obs.len() / k;
            let (cores, obs) = (&mut self.cores, &mut self.obs);
            py.detach(|| {
                cores
                    .par_iter_mut()
                    .zip(obs.par_chunks_mut(dim))
                    .enumerate()
                    .try_for_each(|(i, (c, o))| c.reset(seed.wrapping_add(i as u64), o))
            })
            .map_err(bad)?;
            self.needs_reset.fill(false);
            self.episode.fill(0);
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
            let k = self.cores.len();
            let n = self.cores[0].n;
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
            let (base, kk) = (self.base, k as u64);
            let (cores, obs, out, needs, episode) = (
                &mut self.cores,
                &mut self.obs,
                &mut self.out,
                &mut self.needs_reset,
                &mut self.episode,
            );
            py.detach(|| {
                cores
                    .par_iter_mut()
                    .zip(obs.par_chunks_mut(dim))
                    .zip(out.par_iter_mut())
                    .zip(needs.par_iter_mut())
                    .zip(episode.par_iter_mut())
                    .enumerate()
                    .try_for_each(|(i, ((((c, o), s), need), e))| {
                        if *need {
                            *e += 1;
                            let seed = base.wrapping_add(i as u64).wrapping_add(kk * *e);
                            c.reset(seed, o)?;
                            *s = StepOut::default();
                            *need = false;
                        } else {
                            *s = c.step(&flat[2 * n * i..2 * n * (i + 1)], o);
                            *need = s.terminated || s.truncated;
                        }
                        Ok::<(), String>(())
                    })
            })
            .map_err(bad)?;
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

    /// Per environment: (termination, detail) of an episode that ended other than by its
    /// duration, else (None, "").
    fn terminations(&self) -> Vec<(Option<&'static str>, String)> {
        self.cores.iter().map(|c| c.termination()).collect()
    }
}

impl VecEnv {
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.cores.len();
        let dim = self.obs.len() / k;
        PyArray1::from_slice(py, &self.obs).reshape([k, dim])
    }
}
