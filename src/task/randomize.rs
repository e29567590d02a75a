//! Start-state randomisation of a [`Task`](super::Task)'s episodes: the load's start offset and
//! heading, each cable's slack and a uniform current, drawn from the episode's seed. It owns
//! the ranges ([`Randomize`]), their rules, and how a draw rewrites the world before the
//! episode's model is compiled (so every rule of a world — walls, overlaps, cable lengths —
//! holds for a drawn start as for a written one).
//!
//! The draws come from the episode seed's own ChaCha8 stream ([`START_STREAM`], apart from the
//! sensors', the current's and the gusts'), always the same number of them in the same order
//! (load offset, load heading, each vehicle's slack, the current's speed and direction), so
//! turning one range on or off leaves the others' draws unchanged, and an episode is
//! reproduced by its seed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

use crate::world::{Current, LoadStart, VehicleStart, World};

/// Random stream of the start-state draws (streams of one seed never overlap).
pub const START_STREAM: u64 = 4;

/// The ranges of the start-state draws; 0 leaves that part of the start as the world writes
/// it. [`Randomize::default`] draws nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Randomize {
    /// The load starts offset to the left of the reference path by a draw uniform in
    /// ±`load_lateral` (m). A reference-frame start's `lateral` is replaced; a world-frame
    /// start is moved across the reference's heading at t = 0 by the draw.
    pub load_lateral: f64,
    /// The load's heading relative to the reference, uniform in ±`load_heading` (rad),
    /// replacing a reference-frame start's `heading` (added to a world-frame start's).
    pub load_heading: f64,
    /// Each cable-frame vehicle start's `slack`, uniform in [0, `slack`] (a fraction of the
    /// cable length, < 1).
    pub slack: f64,
    /// A uniform current of speed uniform in [0, `current`] (m/s) from a uniform direction,
    /// replacing the world's current.
    pub current: f64,
}

/// A range that breaks its rule, or a world whose start a range cannot rewrite.
#[derive(Debug, Error, PartialEq)]
pub enum RandomizeError {
    /// A range that is not a finite number ≥ 0 (slack: also < 1).
    #[error("randomize.{key} must be a finite number >= 0{} (got {value})", if *.key == "slack" { " and < 1" } else { "" })]
    Range {
        /// The range's key in [`Randomize::KEYS`].
        key: &'static str,
        /// The value refused.
        value: f64,
    },
    /// A range whose name does not exist.
    #[error("randomize: unknown key `{0}` (known: load_lateral, load_heading, slack, current)")]
    Unknown(String),
    /// `slack` asked of a vehicle whose start is in the world frame (it has no slack).
    #[error("randomize.slack needs every vehicle to start in the cable frame; vehicles.{0}.start is in the world frame")]
    WorldFrameVehicle(usize),
}

impl Randomize {
    /// The ranges' names, as [`Randomize::set`] (and Python's `randomize`) take them.
    pub const KEYS: [&'static str; 4] = ["load_lateral", "load_heading", "slack", "current"];

    /// Sets the range named `key` to `value` (its rule checked first).
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), RandomizeError> {
        let Some(&name) = Self::KEYS.iter().find(|k| **k == key) else {
            return Err(RandomizeError::Unknown(key.to_string()));
        };
        if !value.is_finite() || value < 0.0 || (name == "slack" && value >= 1.0) {
            return Err(RandomizeError::Range { key: name, value });
        }
        *match name {
            "load_lateral" => &mut self.load_lateral,
            "load_heading" => &mut self.load_heading,
            "slack" => &mut self.slack,
            _ => &mut self.current,
        } = value;
        Ok(())
    }

    /// Whether nothing is drawn.
    pub fn is_off(&self) -> bool {
        *self == Randomize::default()
    }

    /// Every range against its rule, and against `world` (slack needs cable-frame starts).
    pub fn check(&self, world: &World) -> Result<(), RandomizeError> {
        let all = [
            ("load_lateral", self.load_lateral),
            ("load_heading", self.load_heading),
            ("slack", self.slack),
            ("current", self.current),
        ];
        for (k, v) in all {
            Randomize::default().set(k, v)?;
        }
        if self.slack > 0.0 {
            if let Some(i) = world
                .vehicles
                .iter()
                .position(|v| matches!(v.start, VehicleStart::World { .. }))
            {
                return Err(RandomizeError::WorldFrameVehicle(i));
            }
        }
        Ok(())
    }

    /// What the episode with seed `seed` draws for a team of `n` vehicles (only the parts
    /// whose range is > 0; the rest `None`).
    pub fn draw(&self, seed: u64, n: usize) -> Draw {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(START_STREAM);
        let mut sym = |r: f64| r * rng.random_range(-1.0..=1.0);
        let (lateral, heading) = (sym(self.load_lateral), sym(self.load_heading));
        let slack: Vec<f64> = (0..n)
            .map(|_| self.slack * rng.random_range(0.0..=1.0))
            .collect();
        let speed = self.current * rng.random_range(0.0..=1.0);
        let direction = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let on = |r: f64| r > 0.0;
        Draw {
            load_lateral: on(self.load_lateral).then_some(lateral),
            load_heading: on(self.load_heading).then_some(heading),
            slack: on(self.slack).then_some(slack),
            current: on(self.current).then(|| [speed * direction.cos(), speed * direction.sin()]),
        }
    }

    /// Rewrites `world`'s start for the episode with seed `seed` (see the fields; the ranges
    /// checked by [`Randomize::check`]); returns what was drawn.
    pub fn apply(&self, world: &mut World, seed: u64) -> Draw {
        let d = self.draw(seed, world.vehicles.len());
        if d.load_lateral.is_some() || d.load_heading.is_some() {
            let (lateral, heading) = (d.load_lateral.unwrap_or(0.0), d.load_heading.unwrap_or(0.0));
            match &mut world.load.start {
                LoadStart::Reference {
                    lateral: l,
                    heading: h,
                    ..
                } => {
                    if d.load_lateral.is_some() {
                        *l = lateral;
                    }
                    if d.load_heading.is_some() {
                        *h = heading;
                    }
                }
                LoadStart::World { x, y, heading: h } => {
                    let r = world.reference.sample(0.0).heading;
                    *x -= lateral * r.sin();
                    *y += lateral * r.cos();
                    *h += heading;
                }
            }
        }
        if let Some(slack) = &d.slack {
            for (v, s) in world.vehicles.iter_mut().zip(slack) {
                if let VehicleStart::Cable { slack, .. } = &mut v.start {
                    *slack = *s;
                }
            }
        }
        if let Some(velocity) = d.current {
            world.water.current = Current::Uniform { velocity };
        }
        d
    }
}

/// One episode's start-state draws ([`Randomize::draw`]): `None` where the range is 0.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Draw {
    /// The load's offset to the left of the reference path (m).
    pub load_lateral: Option<f64>,
    /// The load's heading relative to the reference (rad).
    pub load_heading: Option<f64>,
    /// Each vehicle's start slack (fraction of its cable length).
    pub slack: Option<Vec<f64>>,
    /// The uniform current's velocity [vx, vy] (m/s).
    pub current: Option<[f64; 2]>,
}
