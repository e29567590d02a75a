//! World types of the robustness lab: disturbances (random and scheduled gusts), scheduled
//! faults, and the controller's belief about the plant (model mismatch). All optional; a world
//! without them runs exactly as before.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `"load"` in a body reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LoadName {
    /// The load, written `"load"`.
    Load,
}

/// A body of the world: `"load"`, or a vehicle by its index in `[[vehicles]]` (from 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum BodyRef {
    /// A vehicle, by its index in `[[vehicles]]` (from 0).
    Vehicle(usize),
    /// The load.
    Load(LoadName),
}

impl BodyRef {
    /// Index among all bodies, load first: 0 = the load, i + 1 = vehicle i.
    pub fn index(self) -> usize {
        match self {
            BodyRef::Load(_) => 0,
            BodyRef::Vehicle(i) => i + 1,
        }
    }
    /// `load` or `vehicles[i]`.
    pub fn name(self) -> String {
        match self {
            BodyRef::Load(_) => "load".into(),
            BodyRef::Vehicle(i) => format!("vehicles[{i}]"),
        }
    }
}

/// External disturbances acting on the bodies (world frame). None by default.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Disturbances {
    /// Random gusts: Poisson arrivals of impulses in random directions; none when omitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gusts: Option<RandomGusts>,
    /// Scheduled gusts (`[[disturbances.gusts_at]]`), for deterministic episodes.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gusts_at: Vec<ScheduledGust>,
}

impl Disturbances {
    /// Whether the world has no disturbances (no random and no scheduled gusts).
    pub fn is_none(&self) -> bool {
        self.gusts.is_none() && self.gusts_at.is_empty()
    }
}

/// Which bodies random gusts hit; each gust picks one of them uniformly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GustTargets {
    /// Only the load (the default).
    #[default]
    Load,
    /// Only the vehicles.
    Vehicles,
    /// The load and every vehicle.
    All,
}

/// Random gusts, drawn from the world seed's gust stream (reproducible).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomGusts {
    /// Mean arrival rate (1/s), Poisson.
    pub rate: f64,
    /// Mean impulse of one gust (N s).
    pub impulse_mean: f64,
    /// Standard deviation of the impulse (N s); normal, clipped at 0.
    #[serde(default)]
    pub impulse_std: f64,
    /// Time over which a gust's impulse is spread as a constant force (s), rounded to whole
    /// steps (at least one); the force is impulse / that time, so the impulse is exact.
    pub duration: f64,
    /// Bodies the gusts hit: `load` (default), `vehicles` or `all`.
    #[serde(default)]
    pub on: GustTargets,
}

/// A gust at a given time: a constant world-frame force on one body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScheduledGust {
    /// Start (s); the force acts on the steps starting in [t, t + duration).
    pub t: f64,
    /// `"load"` or a vehicle index.
    pub body: BodyRef,
    /// World-frame force [fx, fy] (N) at the centre of mass.
    #[serde(deserialize_with = "crate::trajectory::exact")]
    pub force: [f64; 2],
    /// How long it blows (s).
    pub duration: f64,
}

/// Which thruster of a vehicle a fault hits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ThrusterSide {
    /// The left (port, +y in the body frame) thruster.
    Left,
    /// The right (starboard, −y in the body frame) thruster.
    Right,
    /// Both thrusters.
    Both,
}

/// A fault scheduled at time `t` (s), fired at the first step starting at or after `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Fault {
    /// Vehicle `vehicle`'s cable breaks (as if its breaking load were exceeded): it reports
    /// `broken` and carries nothing for the rest of the run.
    CableBreak {
        /// When the cable breaks (s).
        t: f64,
        /// The vehicle's index in `[[vehicles]]` (from 0).
        vehicle: usize,
    },
    /// A thruster (`left`, `right` or `both`) of vehicle `vehicle` stops and delivers no thrust
    /// for the rest of the run; a non-zero request to it counts as saturated.
    ThrusterDead {
        /// When the thruster stops (s).
        t: f64,
        /// The vehicle's index in `[[vehicles]]` (from 0).
        vehicle: usize,
        /// Which of its thrusters stops.
        thruster: ThrusterSide,
    },
    /// The sensors of `body` (`"load"` or a vehicle index) take no samples (the controller gets
    /// `None`) for `duration` s; with latency the gap reaches the controller that much later.
    SensorBlackout {
        /// When the blackout starts (s).
        t: f64,
        /// The body whose sensors black out.
        body: BodyRef,
        /// How long the blackout lasts (s).
        duration: f64,
    },
}

impl Fault {
    /// The time the fault is scheduled at (s).
    pub fn t(&self) -> f64 {
        match *self {
            Fault::CableBreak { t, .. }
            | Fault::ThrusterDead { t, .. }
            | Fault::SensorBlackout { t, .. } => t,
        }
    }
    /// The `kind` tag.
    pub fn kind(&self) -> &'static str {
        match self {
            Fault::CableBreak { .. } => "cable_break",
            Fault::ThrusterDead { .. } => "thruster_dead",
            Fault::SensorBlackout { .. } => "sensor_blackout",
        }
    }
}

/// What the controller believes about the plant, as factors on the true values (model
/// mismatch): `PlantInfo` is scaled, the plant is not. All 1 (nominal) by default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Belief {
    /// Factor on the load's mass and yaw inertia (with added mass).
    pub load_mass_factor: f64,
    /// Factor on every drag coefficient of the load.
    pub load_drag_factor: f64,
    /// Factor on each vehicle's mass and yaw inertia (with added mass).
    pub vehicle_mass_factor: f64,
    /// Factor on every drag coefficient of each vehicle.
    pub vehicle_drag_factor: f64,
}

impl Default for Belief {
    fn default() -> Self {
        Belief {
            load_mass_factor: 1.0,
            load_drag_factor: 1.0,
            vehicle_mass_factor: 1.0,
            vehicle_drag_factor: 1.0,
        }
    }
}

impl Belief {
    /// Whether every factor is 1: the controller's belief is the true plant.
    pub fn is_nominal(&self) -> bool {
        *self == Belief::default()
    }
}
