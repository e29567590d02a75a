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
//! Per step, from the ground truth at the new tick (the `reward` module):
//! `w_tracking b − (w_effort u + w_slack s + w_snap k + w_collision c)`, with the tracking
//! bonus `b = 1 / (1 + (e/ℓ)²)` of `e` the load's distance from its reference (m; `b = 0` when
//! not finite) at the world's tracking scale `ℓ` (a tenth of the mean cable length:
//! [`tracking_scale`]), `u` the mean over thrusters of `(set point / largest |limit|)²` (1 when
//! not finite), `s` the fraction of cables slack, `k` the number of snaps (a slack cable coming
//! taut) and `c` the number of contact onsets (hull–hull, hull–wall) during the step. The
//! default [`Weights`] are 1, 0.05, 0.1, 0.1 and 1: a step is worth at most 1, an episode at
//! most its number of steps, the same at every scale of world, and ending an episode early
//! only forfeits reward.
//!
//! # Termination and truncation
//!
//! Terminated: the run ended other than by its duration (`diverged`, a monitor's `left_tank`,
//! `rope_overstretched` or `speed_exceeded`, `controller_failed`), a cable broke (the load is
//! lost to that vehicle: `cable_broke`), or a collision happened in the step (`collision`;
//! unless `terminate_on_collision` is false); [`Task::termination`] names which, with a
//! detail. Truncated: the episode's duration (the world's, or the one given) is reached. A
//! step after the end changes nothing: it returns the last observation, reward 0 and
//! `terminated`.
//!
//! # Reproducibility
//!
//! [`Task::reset`] with seed `s` compiles the world again with seed `s` (its sensor noise,
//! gusts and random currents) and runs it bit for bit: the same seed and actions give the same
//! observations and rewards, in Rust and through Python.
//!
//! # Start-state randomisation
//!
//! [`Task::set_randomize`] gives every episode a start drawn from its seed ([`Randomize`]: the
//! load's offset across the path and its heading, each cable's slack, a uniform current);
//! [`Task::reset_with`] does so for one episode. The drawn world is compiled like a written one
//! (every rule holds), and [`Task::drawn`] says what was drawn.

mod bounds;
mod randomize;
mod reward;

pub use randomize::{Draw, Randomize, RandomizeError, START_STREAM};
pub use reward::{tracking_bonus, tracking_scale, RewardTerms, Weights};

use thiserror::Error;

use crate::control::registry::Registry;
use crate::control::{wrap_angle, HeldMeasurements, Wrench};
use crate::metrics::{LiveCounts, Metrics};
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
    /// A tracking scale that is not a finite number > 0 (m).
    #[error("tracking_scale must be a finite number > 0 (got {0})")]
    TrackingScale(f64),
    /// A start-state range that breaks its rule (see [`Randomize`]).
    #[error(transparent)]
    Randomize(#[from] RandomizeError),
}

fn problem_lines(e: &WorldError) -> String {
    let lines: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
    lines.join("\n")
}

/// What one step gives back.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepOutcome {
    /// The step's reward (≤ `w_tracking`; see the [module docs](self#reward)).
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
    /// The tracking scale ℓ (m) of the reward's tracking bonus.
    scale: f64,
    registry: Registry,
    /// The start-state ranges of every episode [`Task::reset`] begins.
    randomize: Randomize,
    /// What the current episode's start drew.
    drawn: Draw,
    /// The episode's end by the task's own rules (a cable broke, a collision): name, detail.
    ended: Option<(&'static str, String)>,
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
            scale: tracking_scale(m),
            registry,
            randomize: Randomize::default(),
            drawn: Draw::default(),
            ended: None,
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
        task.build(task.seed, Randomize::default())?;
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

    /// The tracking scale ℓ (m) of the reward's tracking bonus ([`tracking_scale`] unless
    /// [`Task::set_tracking_scale`] set it).
    pub fn tracking_scale(&self) -> f64 {
        self.scale
    }

    /// Sets the reward's tracking scale ℓ (m): a finite number > 0.
    pub fn set_tracking_scale(&mut self, l: f64) -> Result<(), TaskError> {
        if !l.is_finite() || l <= 0.0 {
            return Err(TaskError::TrackingScale(l));
        }
        self.scale = l;
        Ok(())
    }

    /// Whether the episode is over (terminated or truncated, or never reset).
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The start-state ranges every episode that [`Task::reset`] begins draws from (checked
    /// against their rules and the world now; none by default).
    pub fn set_randomize(&mut self, r: Randomize) -> Result<(), TaskError> {
        r.check(self.base.world())?;
        self.randomize = r;
        Ok(())
    }

    /// The start-state ranges of [`Task::reset`]'s episodes.
    pub fn randomize(&self) -> Randomize {
        self.randomize
    }

    /// What the current episode's start drew (all `None` without ranges).
    pub fn drawn(&self) -> &Draw {
        &self.drawn
    }

    fn build(&mut self, seed: u64, r: Randomize) -> Result<(), TaskError> {
        // the world's own controller: never built, only its name is part of the model
        let episode = Episode {
            seed,
            duration: self.duration,
            plant: self.plant,
            ..Episode::of(&self.base)
        };
        let model = if r.is_off() {
            self.drawn = Draw::default();
            episode.model(&self.base, &self.registry)?
        } else {
            // the drawn start compiled like a written one: every rule of the world holds
            let mut w = self.base.world().clone();
            self.drawn = r.apply(&mut w, seed);
            w.simulation.seed = seed;
            w.simulation.duration = self.duration;
            Model::compile(&w, &self.registry)?
        };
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
        self.reset_with(seed, self.randomize, obs)
    }

    /// [`Task::reset`] with the start-state ranges `r` for this episode only (the ones of
    /// [`Task::set_randomize`] stay for later resets).
    ///
    /// # Panics
    ///
    /// As [`Task::reset`].
    pub fn reset_with(
        &mut self,
        seed: u64,
        r: Randomize,
        obs: &mut [f64],
    ) -> Result<(), TaskError> {
        r.check(self.base.world())?;
        self.build(seed, r)?;
        self.seed = seed;
        self.held = HeldMeasurements::new(self.n);
        self.cmd.fill(Wrench::default());
        self.counts = LiveCounts::default();
        self.clipped = 0;
        self.ended = None;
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
        let terms = RewardTerms {
            tracking: tracking_bonus(error, self.scale),
            effort: if effort.is_finite() { effort } else { 1.0 },
            slack,
            snap: snaps,
            collision: collisions,
        };
        let reward = self.w.reward(&terms);
        let error = if error.is_finite() {
            error
        } else {
            f64::MAX.sqrt()
        };
        let collided = self.terminate_on_collision && collisions > 0.0;
        let terminated = failed || broken || collided;
        if !failed && (broken || collided) {
            // the task's own endings, named as the runner names its own (formatted once, at
            // the end of an episode)
            let t = s.t;
            self.ended = Some(if broken {
                let i = o.cables.iter().position(|c| c.broken).unwrap_or(0);
                (
                    "cable_broke",
                    format!("cable {i} broke by t = {t:.3} s: the load is lost to vehicle {i}"),
                )
            } else {
                (
                    "collision",
                    format!("{collisions} contact onset(s) (hull-hull or hull-wall) in the step to t = {t:.3} s; terminate_on_collision is set"),
                )
            });
        }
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

    /// Why the episode ended, once it has ended other than by its duration: the run's
    /// [`Termination`](crate::metrics::Termination) by its name (`diverged`, `left_tank`, ...) or the task's own ending,
    /// `cable_broke` or `collision` (with `terminate_on_collision`), and its detail.
    pub fn termination(&self) -> Option<(&'static str, &str)> {
        if let Some((name, detail)) = &self.ended {
            return Some((name, detail));
        }
        self.runner
            .as_ref()
            .and_then(|r| r.termination())
            .map(|(t, d)| (t.as_str(), d))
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
