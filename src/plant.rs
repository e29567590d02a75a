//! The plant interface every simulated plant implements (the Rapier plant now, the ideal
//! reduced-ODE plant later), and the true state it exposes to the runner. Only the runner and
//! the metrics read true state; controllers get measurements.

use nalgebra::Vector2;
use thiserror::Error;

/// Tension below which a cable counts as slack (N): the momentum balance of a 45 g hull
/// resolves ~1e-10 N at dt = 1/240 in f64 (shared by every plant).
pub const TAUT_THRESHOLD: f64 = 1e-6;

/// Surge force and yaw torque of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Surge force along the hull's +x (N).
    pub force: f64,
    /// Yaw torque, counter-clockwise positive (N m).
    pub torque: f64,
}

/// True planar rigid-body state (world frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Position of the body's centre (m, world frame: x east, y north).
    pub position: Vector2<f64>,
    /// Heading (rad, counter-clockwise from east).
    pub heading: f64,
    /// Velocity of the body's centre over ground (m/s, world frame).
    pub velocity: Vector2<f64>,
    /// Yaw rate (rad/s, counter-clockwise positive).
    pub yaw_rate: f64,
}

impl BodyState {
    /// Whether every component is finite (no NaN or infinity).
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|x| x.is_finite())
            && self.velocity.iter().all(|x| x.is_finite())
            && self.heading.is_finite()
            && self.yaw_rate.is_finite()
    }
}

/// Whether a cable carries load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CableCondition {
    /// The cable carries load (a rope's tension is above [`TAUT_THRESHOLD`]; so is every
    /// segment's of a chain, at the end of the step; before the first step a chain's chord is
    /// within [`CHAIN_SLACK_TOLERANCE`] of its length).
    #[default]
    Taut,
    /// The cable has gone slack and carries no load.
    Slack,
    /// The cable has broken and carries nothing for the rest of the run.
    Broken,
}

impl CableCondition {
    /// The condition's name as logged (`taut`, `slack`, `broken`).
    pub fn as_str(self) -> &'static str {
        match self {
            CableCondition::Taut => "taut",
            CableCondition::Slack => "slack",
            CableCondition::Broken => "broken",
        }
    }
}

/// True state of one cable after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableState {
    /// Distance between the attach points (m).
    pub length: f64,
    /// Mean tension over the last step (N), ≥ 0; exactly 0 when slack or broken.
    pub tension: f64,
    /// Whether the cable was taut, slack or broken over the last step.
    pub condition: CableCondition,
    /// The step's mean tension came from the rope solver's impulse instead of the vehicle's
    /// momentum balance (the vehicle touched something, so the balance included a contact).
    pub from_impulse: bool,
    /// A chain cable's further readings (`tension` is then the mean tension at the vehicle's
    /// end, and `length` the chord); `None` for a rope or an elastic cable.
    pub chain: Option<ChainReading>,
}

/// What a chain cable reads besides the vehicle-end tension and the chord.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainReading {
    /// Mean tension at the load's end over the last step (N).
    pub load_tension: f64,
    /// Largest segment tension during the last step (N).
    pub max_tension: f64,
    /// Largest distance of the cable from its chord (m).
    pub bow: f64,
}

/// A chain cable starts slack when its chord is shorter than its length by more than this
/// fraction of the length (after a step, a chain is slack while a segment carries no tension).
pub const CHAIN_SLACK_TOLERANCE: f64 = 0.01;

/// The true state of the whole plant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlantState {
    /// Simulation time (s).
    pub t: f64,
    /// The load's state.
    pub load: BodyState,
    /// Each vehicle's state, in vehicle order.
    pub vehicles: Vec<BodyState>,
    /// Each vehicle's cable's state, in vehicle order.
    pub cables: Vec<CableState>,
    /// Contact onsets (collision events) during the last step.
    pub new_contacts: u32,
    /// Of those, the onsets of a hull touching an obstacle.
    pub new_obstacle_contacts: u32,
    /// Per cable, the free nodes of a chain cable (vehicle end first, K − 1 of them; the ends
    /// are the attach points); empty for a rope or an elastic cable and once a chain broke.
    /// Sized once when the plant is built.
    pub cable_nodes: Vec<Vec<Vector2<f64>>>,
}

/// The sea at the load's centre and time, as the plant's forces read it (what a run's log
/// shows beside the state: `load_water_u`, `load_eta`, `wind_u`, …).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// The water's velocity at the load's centre (m/s, world frame): the current plus the
    /// waves' surface orbital velocity.
    pub water: Vector2<f64>,
    /// The waves' surface elevation at the load's centre (m); 0 without waves.
    pub elevation: f64,
    /// The wind's velocity (m/s, world frame; uniform in space); zero without wind.
    pub wind: Vector2<f64>,
}

/// A plant failure that ends the run as `diverged`.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum PlantFault {
    /// The physics engine quarantined a body; the string names it.
    #[error("the physics engine quarantined {0} (non-finite state)")]
    Quarantine(String),
    /// A body's state became non-finite; the string says which.
    #[error("non-finite state: {0}")]
    NonFinite(String),
}

/// Time a plant spent in its parts since profiling was switched on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantTimings {
    /// Drag, thrust and cable forces.
    pub hydro: std::time::Duration,
    /// The engine step and reading the state back.
    pub physics: std::time::Duration,
}

/// A simulated plant: advances by one fixed step with a held wrench per vehicle.
pub trait Plant: Send {
    /// The true state after the last step.
    fn state(&self) -> &PlantState;
    /// The water, waves and wind at the load now (at the state's time and the load's centre):
    /// evaluated on demand, at the log rate, not in the step.
    fn environment(&self) -> Environment;
    /// Advances by `dt` with `applied` (one wrench per vehicle, already saturated).
    fn step(&mut self, applied: &[Wrench]) -> Result<(), PlantFault>;
    /// External world-frame forces (N) at the centres of mass, load first then each vehicle,
    /// held over the following steps until set again (gusts). A plant that cannot apply them
    /// rejects worlds that have them when it is built.
    fn set_external_forces(&mut self, _forces: &[Vector2<f64>]) {}
    /// Breaks vehicle `i`'s cable now (a scheduled fault): from the next step on it carries
    /// nothing and reports `Broken`. A plant without breakable cables rejects such worlds.
    fn break_cable(&mut self, _i: usize) {}
    /// Starts or stops timing the plant's parts (benchmarks only).
    fn set_profiling(&mut self, _on: bool) {}
    /// Time spent in the plant's parts since profiling was switched on (zero when it never was).
    fn timings(&self) -> PlantTimings {
        PlantTimings::default()
    }
}
