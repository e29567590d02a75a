//! The world file: typed, strict (`deny_unknown_fields` everywhere), SI units, immutable once
//! loaded. `load` parses and validates a TOML file and reports every problem at once with its
//! file, line, field and rule; see `load` and `validate`.
//!
//! Frame convention (stated once, used throughout flotilla): x east, y north, headings measured
//! counter-clockwise from +x, in radians; body frames have +x forward (surge) and +y to port
//! (sway). Positions in metres, velocities in m/s, forces in N, torques in N m.
//!
//! This file owns the [`World`] itself and its sections other than the bodies: the tank, the
//! water and its current, the sensors, the controller section, the simulation settings and the
//! monitors, with the starting poses they give. The load and the vehicles are in `bodies`, the
//! optional disturbances, faults and belief in `events`, the wind and windage in `wind`, hull
//! geometry in `hull`, reading a
//! file in `load`, the rules in `validate` and the compiled [`Model`] in `model`.

mod bodies;
mod events;
mod hull;
mod load;
mod model;
mod obstacles;
mod overrides;
mod validate;
mod waves;
mod wind;

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::trajectory::exact;
pub use crate::trajectory::ReferenceSpec;
pub use bodies::{
    AddedMass, Cable, CableModel, ChainIntegrator, Drag, Hull, Load, LoadStart, SpeedLoop,
    Thrusters, Vehicle, VehicleStart, IMPLICIT_CHAIN_SUBSTEPS_PER_TRANSIT,
};
pub use events::{
    Belief, BodyRef, Disturbances, Fault, GustTargets, LoadName, RandomGusts, ScheduledGust,
    ThrusterSide,
};
pub use hull::{hull_aabb, hull_distance, hull_radius, hulls_overlap};
pub use load::{load_str, load_str_with, load_world, Problem, Source, WorldError};
pub use model::{
    BodyInfo, ControllerCatalog, Hitch, HullOutline, LineInfo, MassProps, Model, NoControllers,
    PlantInfo, VehicleInfo,
};
pub use obstacles::{clearance, Obstacle, ObstacleShape, MAX_OBSTACLES, MAX_POLYGON_POINTS};
#[cfg(feature = "harness")]
pub(crate) use overrides::reach as override_reach;
pub use overrides::{apply_override, OverrideError, MAX_TEAM, TEAM_KEY};
pub use validate::{
    reference_leaves_tank, stiffest_time_constant, validate, DEFAULT_MAX_STEPS, MAX_ACTIVE_GUSTS,
    MAX_SAMPLES_IN_FLIGHT,
};
pub use waves::{
    hull_area, wavenumber, WaveDrift, WaveSpectrum, Waves, GRAVITY, MAX_STEEPNESS,
    MAX_WAVE_COMPONENTS,
};
pub use wind::{
    simpson, GustSpectrum, ResolvedWindage, Wind, WindGusts, Windage, MAX_GUST_COMPONENTS,
};

/// A complete scenario: tank, water, load, vehicles with their cables, sensors, reference,
/// controller and simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// Short name used in run directories.
    pub name: String,
    /// Free text: where the scenario comes from.
    #[serde(default)]
    pub description: String,
    /// The tank the run happens in (`[tank]`).
    pub tank: Tank,
    /// The water and its current (`[water]`).
    pub water: Water,
    /// The towed load (`[load]`).
    pub load: Load,
    /// The towing vehicles; each has exactly one cable to the load.
    pub vehicles: Vec<Vehicle>,
    /// Measurement model; perfect when omitted.
    #[serde(default)]
    pub sensors: Sensors,
    /// The load's reference trajectory.
    pub reference: ReferenceSpec,
    /// Which controller runs and its parameters (`[controller]`).
    pub controller: ControllerSpec,
    /// Time step, rates, duration and seed (`[simulation]`).
    pub simulation: Simulation,
    /// Static obstacles (`[[obstacles]]`: buoys, piers, banks), colliders like the walls;
    /// none when omitted.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<Obstacle>,
    /// Wind over the water (`[wind]`); none when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<Wind>,
    /// Gusts (`[disturbances]`); none when omitted.
    #[serde(default, skip_serializing_if = "Disturbances::is_none")]
    pub disturbances: Disturbances,
    /// Scheduled faults (`[[faults]]`); none when omitted.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<Fault>,
    /// Bounds of physical sanity that end a run (`[monitors]`); defaults when omitted.
    #[serde(default, skip_serializing_if = "Monitors::is_default")]
    pub monitors: Monitors,
    /// The text the world was read from, for located messages; not part of its value.
    #[serde(skip)]
    #[schemars(skip)]
    pub source: Source,
}

/// A rectangular tank centred on the origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Inner size [x extent, y extent] (m).
    #[serde(deserialize_with = "exact")]
    pub size: [f64; 2],
    /// Whether the walls exist as static colliders.
    pub walls: bool,
    /// Wall thickness (m), outside the inner size.
    pub wall_thickness: f64,
}

/// Bounds of physical sanity, checked after every step: a run that breaks one ends with a
/// named termination (`left_tank`, `rope_overstretched`, `speed_exceeded`) instead of
/// `completed`. The defaults sit far above anything a valid tank tow shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Monitors {
    /// Largest stretch of a cable, (d − L)/L for a rope, (d − b·L)/(b·L) against an elastic
    /// cable's backstop b·L, where d is the distance between its attach points.
    pub max_stretch: f64,
    /// Largest speed over ground of any body (m/s).
    pub max_speed: f64,
    /// Without walls: how far (m) beyond the tank's extent a body's centre may go (with walls
    /// the bound is the walls' outer face, ±size/2 + wall_thickness).
    pub tank_margin: f64,
    /// End the run (`hit_obstacle`) when a hull touches an obstacle; off by default (the hits
    /// are counted in the metrics either way).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub end_on_obstacle_hit: bool,
    /// Monitors switched off, by the name of their bound (`["max_speed"]`): the one way to
    /// run without one, since each bound has an upper limit.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub off: Vec<MonitorName>,
}

/// A monitor, named by its bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MonitorName {
    /// The cable stretch monitor (`rope_overstretched`).
    MaxStretch,
    /// The speed monitor (`speed_exceeded`).
    MaxSpeed,
    /// The tank monitor (`left_tank`).
    TankMargin,
}

/// The largest `max_stretch`: a cable whose ends are twice its length apart is not towing.
pub const MAX_STRETCH_LIMIT: f64 = 1.0;
/// The largest `max_speed` (m/s): far above any surface vehicle that tows a load.
pub const MAX_SPEED_LIMIT: f64 = 100.0;

impl Default for Monitors {
    fn default() -> Self {
        // a holding rope joint stretches ≤ 1e-3; a tank tow runs at ~0.1 m/s (see
        // docs/world-format.md for the figures behind these)
        Monitors {
            max_stretch: 0.05,
            max_speed: 10.0,
            tank_margin: 1.0,
            end_on_obstacle_hit: false,
            off: Vec::new(),
        }
    }
}

impl Monitors {
    /// Whether every bound has its default value.
    pub fn is_default(&self) -> bool {
        *self == Monitors::default()
    }

    /// Whether the monitor of this bound is on.
    pub fn is_on(&self, m: MonitorName) -> bool {
        !self.off.contains(&m)
    }
}

/// The water: drag acts on velocity relative to the current.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Water {
    /// The current field the drag acts relative to.
    pub current: Current,
    /// Waves on the surface (`[water.waves]`); calm when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waves: Option<Waves>,
}

/// The water current field (see `src/water.rs` for the formulas).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Current {
    /// Still water.
    None,
    /// The same velocity [vx, vy] (m/s) everywhere.
    Uniform {
        /// The current's velocity [vx, vy] (m/s, world frame).
        #[serde(deserialize_with = "exact")]
        velocity: [f64; 2],
    },
    /// A uniform current whose velocity is a Gauss–Markov (Ornstein–Uhlenbeck) process about
    /// `mean` (m/s): each component has stationary standard deviation `sigma` (m/s) and
    /// correlation time `tau` (s); seeded from the world's seed.
    GaussMarkov {
        /// The mean velocity [vx, vy] (m/s, world frame).
        #[serde(deserialize_with = "exact")]
        mean: [f64; 2],
        /// Stationary standard deviation of each velocity component (m/s).
        sigma: f64,
        /// Correlation time of the process (s).
        tau: f64,
    },
    /// A Lamb–Oseen point vortex at `center`: tangential speed Γ/(2πr)·(1 − e^(−r²/r_c²)),
    /// counter-clockwise for `circulation` Γ > 0 (m²/s), core radius `core_radius` (m).
    PointVortex {
        /// The vortex's centre [x, y] (m, world frame).
        #[serde(deserialize_with = "exact")]
        center: [f64; 2],
        /// Circulation Γ (m²/s); > 0 turns counter-clockwise.
        circulation: f64,
        /// Core radius r_c (m).
        core_radius: f64,
    },
    /// The time-periodic double gyre (Shadden et al. 2005), as used in the mCoSTe tank
    /// literature, mapped onto the tank (x ∈ tank width ↦ [0, 2], y ∈ tank height ↦ [0, 1]):
    /// stream function A sin(π f(x, t)) sin(π y), f = ε sin(ωt) x² + (1 − 2ε sin(ωt)) x.
    /// `amplitude` is the peak x-speed (m/s) of the unperturbed gyres, `omega` (rad/s) and
    /// `epsilon` (< 0.5) the period and size of the gyres' oscillation.
    DoubleGyre {
        /// Peak x-speed of the unperturbed gyres (m/s).
        amplitude: f64,
        /// Size of the gyres' oscillation ε (< 0.5; 0 for steady gyres).
        epsilon: f64,
        /// Angular frequency of the gyres' oscillation ω (rad/s).
        omega: f64,
    },
}

/// Measurement model of poses and velocities. Defaults: perfect.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Sensors {
    /// Sampling rate (Hz); 0 = a fresh sample at every control tick.
    pub rate: f64,
    /// Position noise standard deviation (m).
    pub position_noise: f64,
    /// Heading noise standard deviation (rad).
    pub heading_noise: f64,
    /// Velocity noise standard deviation (m/s).
    pub velocity_noise: f64,
    /// Yaw-rate noise standard deviation (rad/s).
    pub yaw_rate_noise: f64,
    /// Delay between sampling and delivery (s).
    pub latency: f64,
    /// Probability that one body's sample is lost.
    pub dropout: f64,
}

impl Default for Sensors {
    fn default() -> Self {
        Sensors {
            rate: 0.0,
            position_noise: 0.0,
            heading_noise: 0.0,
            velocity_noise: 0.0,
            yaw_rate_noise: 0.0,
            latency: 0.0,
            dropout: 0.0,
        }
    }
}

/// The controller by registry name, with per-controller parameter tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Registry name (see `flotilla list`).
    pub kind: String,
    /// Parameters per controller name (`[controller.params.formation_pd]`); a controller
    /// without a table uses its defaults. Several tables may be present so `compare` can use
    /// each controller's own settings.
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, BTreeMap<String, serde_json::Value>>")]
    pub params: BTreeMap<String, toml::Table>,
    /// What the controller believes about the plant (`[controller.belief]`, model mismatch);
    /// nominal when omitted.
    #[serde(default, skip_serializing_if = "Belief::is_nominal")]
    pub belief: Belief,
}

/// Time stepping, control, logging and run length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Physics step (s).
    pub dt: f64,
    /// Solver substeps per step (Rapier's `num_solver_iterations`).
    pub substeps: u32,
    /// Controller rate (Hz); 1/(rate·dt) must be a whole number of steps.
    pub control_rate: f64,
    /// Log rate (Hz); 1/(rate·dt) must be a whole number of steps.
    pub log_rate: f64,
    /// Run length (s).
    pub duration: f64,
    /// Time after which tracking counts as settled for the `*_settled` metrics (s).
    pub settle_time: f64,
    /// Root seed of every random stream.
    pub seed: u64,
    /// Most physics steps (duration/dt) the run may take (default 10 000 000), chain cables'
    /// segment sub-steps counted at 200 a step; raise it to allow a longer run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
}

impl Simulation {
    /// Physics steps per control tick.
    pub fn control_every(&self) -> usize {
        steps_per(self.dt, self.control_rate)
    }
    /// Physics steps per log row.
    pub fn log_every(&self) -> usize {
        steps_per(self.dt, self.log_rate)
    }
    /// Number of physics steps in the run.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }
}

/// Whole steps of `dt` per period of `rate` (validated to be a whole number ≥ 1).
pub(crate) fn steps_per(dt: f64, rate: f64) -> usize {
    (1.0 / (rate * dt)).round().max(1.0) as usize
}

/// A 2-D pose (x, y, heading).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    /// x of the centre (m, east).
    pub x: f64,
    /// y of the centre (m, north).
    pub y: f64,
    /// Heading (rad, counter-clockwise from east).
    pub heading: f64,
}

impl Pose2 {
    /// A body-frame point expressed in the world frame.
    pub fn transform(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.heading.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }
}

impl World {
    /// The load's initial pose.
    pub fn load_start(&self) -> Pose2 {
        match self.load.start {
            LoadStart::World { x, y, heading } => Pose2 { x, y, heading },
            LoadStart::Reference {
                along,
                lateral,
                heading,
            } => {
                let r = self.reference.sample(0.0);
                let (s, c) = r.heading.sin_cos();
                Pose2 {
                    x: r.position.x + c * along - s * lateral,
                    y: r.position.y + s * along + c * lateral,
                    heading: r.heading + heading,
                }
            }
        }
    }

    /// Vehicle `i`'s initial pose.
    pub fn vehicle_start(&self, i: usize) -> Pose2 {
        let v = &self.vehicles[i];
        match v.start {
            VehicleStart::World { x, y, heading } => Pose2 { x, y, heading },
            VehicleStart::Cable {
                angle,
                heading,
                slack,
            } => {
                let load = self.load_start();
                let a = load.transform(v.cable.load_point(&self.load));
                let dir = load.heading + angle;
                let dist = v.cable.length * (1.0 - slack);
                let vattach = [a[0] + dist * dir.cos(), a[1] + dist * dir.sin()];
                let h = load.heading + heading;
                // place the body so that its attach point lands on `vattach`
                let (s, c) = h.sin_cos();
                let p = v.cable.vehicle_attach;
                Pose2 {
                    x: vattach[0] - (c * p[0] - s * p[1]),
                    y: vattach[1] - (s * p[0] + c * p[1]),
                    heading: h,
                }
            }
        }
    }
}
