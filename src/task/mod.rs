//! The Gymnasium task in the core: one world as a reinforcement-learning environment, stepped
//! one control tick at a time over the runner's controller-free mode
//! ([`Runner::without_controller`], [`Runner::advance_to_tick`], [`Runner::apply_tick`]). It owns
//! what `flotilla.gym` (the Python bindings, `python/flotilla/gym.py`) exposes, so that a Rust
//! user runs the same task bit for bit: the observation vector and its layout, the action's
//! meaning and bounds, the reward's terms and [`Weights`], termination and truncation. The
//! Python environments only convert numpy arrays and dicts to and from a [`Task`].
//!
//! # Action
//!
//! `N × 2` floats (row-major: vehicle `i`'s left thruster at `2 i`, its right at `2 i + 1`),
//! normalised to `[-1, 1]` and mapped affinely onto that thruster's `[min, max]` from the world
//! file: `T = min + (a + 1) (max − min) / 2`, so −1 → `min` and 1 → `max`; values outside are
//! clipped. **Action 0 is the midpoint of the thrust range, not zero thrust**: on the paper
//! tank (`min = −0.02`, `max = 0.04` N) it asks each thruster for 0.01 N forward. The pair
//! becomes the vehicle's command (surge force `f = T_left + T_right`, yaw torque
//! `(T_right − T_left) · separation / 2`), held over the control period; the thrusters' lag,
//! deadband and reverse efficiency act downstream, as for every controller. A non-finite action
//! (NaN or ±inf: not clipped) makes a non-finite command, which ends the episode as
//! `controller_failed`.
//!
//! # Observation
//!
//! `f64`, length [`Task::obs_dim`]`(N) = 10 + 13 N`, from the *measured* state (sensor noise,
//! latency and dropout as the world sets them; the last delivered measurement is held through a
//! dropout), world frame, SI units:
//!
//! | index             | count   | content |
//! |-------------------|---------|---------|
//! | `0..3`            | 3       | load position minus reference position (m), load heading minus reference heading (rad, wrapped) |
//! | `3..6`            | 3       | load velocity vx, vy (m/s), yaw rate (rad/s) |
//! | `6..9`            | 3       | reference velocity vx, vy (m/s), reference turn rate (rad/s) |
//! | `9 + 7 i ..`      | 7 N     | vehicle i: position minus load position (m), cos and sin of heading, vx, vy (m/s), yaw rate (rad/s) |
//! | `9 + 7 N + 3 i ..`| 3 N     | cable i: length / nominal length, tension (N), taut (0/1) |
//! | `9 + 10 N + 2 i ..`| 2 N    | command applied to vehicle i over the last period: surge force (N), yaw torque (N m) |
//! | `9 + 12 N ..`     | N + 1   | 1 when the load's (then each vehicle's) measurement was delivered at this tick, 0 when held or never measured |
//!
//! While the load has never been measured its error, heading error and velocities are 0 and
//! the vehicles are placed relative to the reference; a vehicle never measured gives 7 zeros.
//!
//! Every entry has finite bounds from the world ([`Task::observation_bounds`]; how each is
//! derived: the `bounds` module), and is clipped to them: the arena's extent for positions,
//! the speed monitor's bound for velocities, the reference's own largest velocity and turn
//! rate, the stretch monitor's for a cable's length, 100 × the team's thrust for a tension,
//! the thrusters' ranges for the applied command. A clip is counted ([`Task::clipped`]).
//!
//! # Reward
//!
//! Per step, from the ground truth at the new tick:
//! `−(w_tracking e² + w_effort u + w_slack s + w_snap k + w_collision c)`, with `e` the load's
//! distance from its reference (m; `√f64::MAX` when not finite), `u` the mean over thrusters of
//! `(set point / largest |limit|)²` (1 when not finite), `s` the fraction of cables slack, `k`
//! the number of snaps (a slack cable coming taut) and `c` the number of contact onsets
//! (hull–hull, hull–wall) during the step. The default [`Weights`] are 100, 0.01, 1, 1 and 10;
//! every reward is therefore ≤ 0.
//!
//! # Termination and truncation
//!
//! Terminated: the run ended other than by its duration (`diverged`, a monitor's `left_tank`,
//! `rope_overstretched` or `speed_exceeded`, `controller_failed`), a cable broke (the load is
//! lost to that vehicle), or a collision happened in the step (unless `terminate_on_collision`
//! is false). Truncated: the episode's duration (the world's, or the one given) is reached. A
//! step after the end changes nothing: it returns the last observation, reward 0 and
//! `terminated`.
//!
//! # Reproducibility
//!
//! [`Task::reset`] with seed `s` compiles the world again with seed `s` (its sensor noise,
//! gusts and random currents) and runs it bit for bit: the same seed and actions give the same
//! observations and rewards, in Rust and through Python.

mod bounds;

use thiserror::Error;

use crate::control::registry::Registry;
use crate::control::{wrap_angle, HeldMeasurements, Wrench};
use crate::metrics::{LiveCounts, Metrics, Termination};
use crate::runner::{Episode, PlantKind, Runner, SetupError};
use crate::world::{Model, WorldError};

/// Why a task could not be made or an episode could not start: all of them are bad input.
#[derive(Debug, Error)]
pub enum TaskError {
    /// The episode length is not a finite number > 0 (s).
    #[error("duration must be a finite number > 0 (got {0})")]
    Duration(f64),
    /// A reward weight that is not a finite number ≥ 0.
    #[error("reward_weights.{key} must be a finite number >= 0 (got {value})")]
    Weight {
        /// The weight's key in `reward_weights`.
        key: String,
        /// The value refused.
        value: f64,
    },
    /// A reward weight that does not exist (see [`Weights::KEYS`]).
    #[error("reward_weights: unknown key `{0}` (known: tracking, effort, slack, snap, collision)")]
    UnknownWeight(String),
    /// The world with the episode's seed and duration breaks a rule (one line per problem).
    #[error("{}", problem_lines(.0))]
    World(#[from] WorldError),
    /// The chosen plant cannot represent the world (the ideal plant refuses some).
    #[error(transparent)]
    Plant(SetupError),
}

fn problem_lines(e: &WorldError) -> String {
    let lines: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
    lines.join("\n")
}

/// The weights of the reward's five terms (see the [module docs](self#reward)); each a finite
/// number ≥ 0. [`Weights::default`] is the task's own reward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Of the squared tracking error e² (m²); default 100.
    pub tracking: f64,
    /// Of the mean squared normalised thrust u; default 0.01.
    pub effort: f64,
    /// Of the fraction of cables slack; default 1.
    pub slack: f64,
    /// Of each snap (a slack cable coming taut) in the step; default 1.
    pub snap: f64,
    /// Of each contact onset in the step; default 10.
    pub collision: f64,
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

impl Weights {
    /// The weights' names, as [`Weights::set`] (and Python's `reward_weights`) take them.
    pub const KEYS: [&'static str; 5] = ["tracking", "effort", "slack", "snap", "collision"];

    /// Sets the weight named `key` to `value`: [`TaskError::Weight`] unless `value` is finite
    /// and ≥ 0 (checked first), [`TaskError::UnknownWeight`] for a name not in
    /// [`Weights::KEYS`].
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), TaskError> {
        if !value.is_finite() || value < 0.0 {
            return Err(TaskError::Weight {
                key: key.to_string(),
                value,
            });
        }
        let w = match key {
            "tracking" => &mut self.tracking,
            "effort" => &mut self.effort,
            "slack" => &mut self.slack,
            "snap" => &mut self.snap,
            "collision" => &mut self.collision,
            _ => return Err(TaskError::UnknownWeight(key.to_string())),
        };
        *w = value;
        Ok(())
    }
}

/// What one step gives back.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepOutcome {
    /// The step's reward (≤ 0; see the [module docs](self#reward)).
    pub reward: f64,
    /// The episode ended other than by its duration (or had already ended).
    pub terminated: bool,
    /// The episode reached its duration.
    pub truncated: bool,
    /// Ground-truth distance of the load from its reference at the new tick (m;
    /// `√f64::MAX` when not finite).
    pub error: f64,
    /// The reward's terms before their weights (the reward is −Σ weight × term).
    pub terms: RewardTerms,
}

/// The terms of a step's reward, unweighted (see the [module docs](self#reward)): what a
/// learner's logs show beside the reward, and what a reward of one's own is built from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RewardTerms {
    /// e²: the load's squared distance from its reference (m²).
    pub tracking: f64,
    /// u: the mean over thrusters of (set point / largest |limit|)² (1 when not finite).
    pub effort: f64,
    /// s: the fraction of cables slack.
    pub slack: f64,
    /// k: the snaps during the step.
    pub snap: f64,
    /// c: the contact onsets during the step.
    pub collision: f64,
}

/// One world driven tick by tick as a reinforcement-learning task (see the [module
/// docs](self)). Made from a compiled [`Model`]; every [`Task::reset`] compiles the world again
/// with the episode's seed against the [`Registry`] it was given (the world's controller is
/// never built, only its name is part of the model).
pub struct Task {
    base: Model,
    plant: PlantKind,
    duration: f64,
    terminate_on_collision: bool,
    w: Weights,
    registry: Registry,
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
    /// Each observation entry's bounds, and the entries clipped to them this episode.
    low: Vec<f64>,
    high: Vec<f64>,
    clipped: u64,
}

impl Task {
    /// The task on `model` with plant `plant`, episodes of `duration` s (default: the world's),
    /// ending at the first collision when `terminate_on_collision`, rewarded with `weights`;
    /// `registry` holds the world's controller (for recompiling the world at each reset). The
    /// episode with the world's own seed is set up here, so that a world the plant refuses
    /// fails now; steps return `terminated` until the first [`Task::reset`].
    pub fn new(
        model: &Model,
        plant: PlantKind,
        duration: Option<f64>,
        terminate_on_collision: bool,
        weights: Weights,
        registry: Registry,
    ) -> Result<Self, TaskError> {
        let m = model;
        let duration = duration.unwrap_or(m.world().simulation.duration);
        if !duration.is_finite() || duration <= 0.0 {
            return Err(TaskError::Duration(duration));
        }
        let info = m.plant_info();
        let n = m.vehicle_count();
        let (low, high) = bounds::bounds(m, duration);
        let mut task = Task {
            base: m.clone(),
            plant,
            duration,
            terminate_on_collision,
            w: weights,
            registry,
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
            low,
            high,
            clipped: 0,
        };
        // the episode must be valid (the ideal plant refuses some worlds): fail at creation
        task.build(task.seed)?;
        Ok(task)
    }

    /// Length of the observation vector for `n` vehicles: `10 + 13 n`.
    pub const fn obs_dim(n: usize) -> usize {
        10 + 13 * n
    }

    /// Each observation entry's lower and upper bound (finite; see the [module
    /// docs](self#observation)).
    pub fn observation_bounds(&self) -> (&[f64], &[f64]) {
        (&self.low, &self.high)
    }

    /// How many observation entries were clipped to their bounds this episode.
    pub fn clipped(&self) -> u64 {
        self.clipped
    }

    /// Number of vehicles N (the action has `2 N` entries).
    pub fn vehicles(&self) -> usize {
        self.n
    }

    /// Control period (s): the time one step advances.
    pub fn control_period(&self) -> f64 {
        self.base.plant_info().control_period
    }

    /// Seed of the current episode (the world's until the first reset).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The reward's weights.
    pub fn weights(&self) -> Weights {
        self.w
    }

    /// Whether the episode is over (terminated or truncated, or never reset).
    pub fn is_done(&self) -> bool {
        self.done
    }

    fn build(&mut self, seed: u64) -> Result<(), TaskError> {
        // the world's own controller: never built, only its name is part of the model
        let episode = Episode {
            seed,
            duration: self.duration,
            plant: self.plant,
            ..Episode::of(&self.base)
        };
        let model = episode.model(&self.base, &self.registry)?;
        let plant = self.plant.build(&model).map_err(TaskError::Plant)?;
        self.runner = Some(Runner::without_controller(&model, plant));
        Ok(())
    }

    /// Starts an episode with world seed `seed` and writes its first observation into `obs`.
    ///
    /// # Panics
    ///
    /// When `obs` is shorter than [`Task::obs_dim`] (entries beyond it are set to 0).
    pub fn reset(&mut self, seed: u64, obs: &mut [f64]) -> Result<(), TaskError> {
        self.build(seed)?;
        self.seed = seed;
        self.held = HeldMeasurements::new(self.n);
        self.cmd.fill(Wrench::default());
        self.counts = LiveCounts::default();
        self.clipped = 0;
        let r = self.runner.as_mut().expect("built");
        self.done = !r.advance_to_tick();
        self.slack_before = r.observation().cables.iter().map(|c| !c.taut).collect();
        self.observe(obs);
        Ok(())
    }

    /// The observation vector (see the [module docs](self#observation) for the layout).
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
        for ((x, lo), hi) in out.iter_mut().zip(&self.low).zip(&self.high) {
            // NaN stays NaN (a diverged state ends the episode)
            if *x < *lo || *x > *hi {
                *x = x.clamp(*lo, *hi);
                self.clipped += 1;
            }
        }
    }

    /// One control tick with the normalised action `a` (see the [module docs](self#action):
    /// N × 2, left then right thruster of each vehicle, in [−1, 1]); writes the new
    /// observation into `obs`.
    ///
    /// # Panics
    ///
    /// When `a` has fewer than `2 N` entries or `obs` is shorter than [`Task::obs_dim`].
    pub fn step(&mut self, a: &[f64], obs: &mut [f64]) -> StepOutcome {
        if self.done {
            self.observe(obs);
            return StepOutcome {
                terminated: true,
                ..Default::default()
            };
        }
        let mut effort = 0.0;
        for (i, (w, &(lo, hi, sep))) in self.cmd.iter_mut().zip(&self.limits).enumerate() {
            let t = |x: f64| {
                // a non-finite action (NaN or ±inf) is not clipped: it makes a non-finite
                // command, which ends the episode (an infinite action clipped to ±1 hid a
                // policy that had diverged)
                let x = if x.is_finite() {
                    x.clamp(-1.0, 1.0)
                } else {
                    f64::NAN
                };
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
        let terms = RewardTerms {
            tracking: error * error,
            effort: if effort.is_finite() { effort } else { 1.0 },
            slack,
            snap: snaps,
            collision: collisions,
        };
        let reward = -(self.w.tracking * terms.tracking
            + self.w.effort * terms.effort
            + self.w.slack * terms.slack
            + self.w.snap * terms.snap
            + self.w.collision * terms.collision);
        let terminated = failed || broken || (self.terminate_on_collision && collisions > 0.0);
        let truncated = !alive && !terminated;
        self.done = terminated || truncated;
        self.observe(obs);
        StepOutcome {
            reward,
            terminated,
            truncated,
            error,
            terms,
        }
    }

    /// Simulation time (s).
    pub fn t(&self) -> f64 {
        self.runner
            .as_ref()
            .map_or(0.0, |r| r.steps_done() as f64 * r.model().dt())
    }

    /// Why the episode ended, once it has ended other than by its duration (a cable that broke
    /// or a collision alone is not a termination of the run: `None` then).
    pub fn termination(&self) -> Option<(Termination, &str)> {
        self.runner.as_ref().and_then(|r| r.termination())
    }

    /// The runner of the current episode (`None` only before the first episode was set up).
    pub fn runner(&self) -> Option<&Runner> {
        self.runner.as_ref()
    }

    /// The metrics of the episode so far (those of `metrics.json`).
    pub fn metrics(&self) -> Option<Metrics> {
        self.runner.as_ref().map(|r| r.finish(0.0))
    }
}
