//! The world file: typed, strict (`deny_unknown_fields` everywhere), SI units, immutable once
//! loaded. `load` parses and validates a TOML file and reports every problem at once with its
//! file, line, field and rule; see [`load`] and [`validate`].
//!
//! Frame convention (stated once, used throughout flotilla): x east, y north, headings measured
//! counter-clockwise from +x, in radians; body frames have +x forward (surge) and +y to port
//! (sway). Positions in metres, velocities in m/s, forces in N, torques in N m.

mod events;
mod hull;
mod load;
mod model;
mod validate;

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use crate::trajectory::ReferenceSpec;
use crate::trajectory::{exact, exact_opt};
pub use events::{
    Belief, BodyRef, Disturbances, Fault, GustTargets, LoadName, RandomGusts, ScheduledGust,
    ThrusterSide,
};
pub use hull::{hull_aabb, hull_distance, hull_radius, hulls_overlap};
pub use load::{apply_override, load_str, load_world, OverrideError, Problem, Source, WorldError};
// the sweep and suite loader (the `harness` feature) reads its files with these too
#[cfg_attr(not(feature = "harness"), allow(unused_imports))]
pub(crate) use load::{line_col, non_finite, span_in};
pub use model::{
    BodyInfo, ControllerCatalog, Hitch, HullOutline, MassProps, Model, NoControllers, PlantInfo,
    VehicleInfo,
};
pub use validate::{
    stiffest_time_constant, validate, DEFAULT_MAX_STEPS, MAX_ACTIVE_GUSTS, MAX_SAMPLES_IN_FLIGHT,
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
    pub tank: Tank,
    pub water: Water,
    pub load: Load,
    /// The towing vehicles; each has exactly one cable to the load.
    pub vehicles: Vec<Vehicle>,
    /// Measurement model; perfect when omitted.
    #[serde(default)]
    pub sensors: Sensors,
    /// The load's reference trajectory.
    pub reference: ReferenceSpec,
    pub controller: ControllerSpec,
    pub simulation: Simulation,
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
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
}

impl Default for Monitors {
    fn default() -> Self {
        // a holding rope joint stretches ≤ 1e-3; a tank tow runs at ~0.1 m/s (see
        // docs/world-format.md for the figures behind these)
        Monitors {
            max_stretch: 0.05,
            max_speed: 10.0,
            tank_margin: 1.0,
        }
    }
}

impl Monitors {
    pub fn is_default(&self) -> bool {
        *self == Monitors::default()
    }
}

/// The water: drag acts on velocity relative to the current.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Water {
    pub current: Current,
}

/// The water current field (see `src/water.rs` for the formulas).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Current {
    /// Still water.
    None,
    /// The same velocity [vx, vy] (m/s) everywhere.
    Uniform {
        #[serde(deserialize_with = "exact")]
        velocity: [f64; 2],
    },
    /// A uniform current whose velocity is a Gauss–Markov (Ornstein–Uhlenbeck) process about
    /// `mean` (m/s): each component has stationary standard deviation `sigma` (m/s) and
    /// correlation time `tau` (s); seeded from the world's seed.
    GaussMarkov {
        #[serde(deserialize_with = "exact")]
        mean: [f64; 2],
        sigma: f64,
        tau: f64,
    },
    /// A Lamb–Oseen point vortex at `center`: tangential speed Γ/(2πr)·(1 − e^(−r²/r_c²)),
    /// counter-clockwise for `circulation` Γ > 0 (m²/s), core radius `core_radius` (m).
    PointVortex {
        #[serde(deserialize_with = "exact")]
        center: [f64; 2],
        circulation: f64,
        core_radius: f64,
    },
    /// The time-periodic double gyre (Shadden et al. 2005), as used in the mCoSTe tank
    /// literature, mapped onto the tank (x ∈ tank width ↦ [0, 2], y ∈ tank height ↦ [0, 1]):
    /// stream function A sin(π f(x, t)) sin(π y), f = ε sin(ωt) x² + (1 − 2ε sin(ωt)) x.
    /// `amplitude` is the peak x-speed (m/s) of the unperturbed gyres, `omega` (rad/s) and
    /// `epsilon` (< 0.5) the period and size of the gyres' oscillation.
    DoubleGyre {
        amplitude: f64,
        epsilon: f64,
        omega: f64,
    },
}

/// Hull outline in the body frame, centred on the centre of mass, +x forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Hull {
    /// A rectangle `length` (along x) by `width` (m).
    Box { length: f64, width: f64 },
    /// A stadium: a rectangle with semicircular ends, overall `length` by `width` (m).
    Capsule { length: f64, width: f64 },
    /// A disc of `radius` (m).
    Circle { radius: f64 },
}

/// Linear + quadratic drag in body axes (Fossen's notation). Values are positive damping
/// magnitudes: the surge force is X = −(Xu·u + Xuu·|u|·u), likewise for sway (Y, v) and yaw (N, r),
/// where (u, v, r) is the body velocity relative to the water.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Drag {
    /// Linear surge damping (N s/m).
    pub xu: f64,
    /// Quadratic surge damping (N s²/m²).
    pub xuu: f64,
    /// Linear sway damping (N s/m).
    pub yv: f64,
    /// Quadratic sway damping (N s²/m²).
    pub yvv: f64,
    /// Linear yaw damping (N m s).
    pub nr: f64,
    /// Quadratic yaw damping (N m s²).
    pub nrr: f64,
}

impl Drag {
    /// No drag at all (free-body tests).
    pub const ZERO: Drag = Drag {
        xu: 0.0,
        xuu: 0.0,
        yv: 0.0,
        yvv: 0.0,
        nr: 0.0,
        nrr: 0.0,
    };
}

/// Added mass, folded into the rigid body: the mean m_a = (surge + sway)/2 into the mass, yaw
/// into the inertia. Rapier bodies have one scalar mass, so the anisotropic remainder
/// diag(Δ, −Δ), Δ = (surge − sway)/2, is dropped unless `anisotropic = true`: then it acts as a
/// force from the previous step's body-frame acceleration (explicit), X = −Δ(u̇ + v r),
/// Y = Δ(v̇ − u r), with the Munk moment N = (surge − sway)·u·v (Fossen's C_A, velocities
/// relative to the water). The explicit feedback multiplies an acceleration error by
/// −Δ/(m + m_a) each step, so validation requires |Δ| ≤ (m + m_a)/2 (errors at least halve every
/// step), and the drag time-step rule then uses m + min(surge, sway): the linearised drag
/// recursion is stable for c·dt/(m + m_a) < 2(1 − |Δ|/(m + m_a)).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AddedMass {
    /// Surge added mass (kg).
    pub surge: f64,
    /// Sway added mass (kg).
    pub sway: f64,
    /// Yaw added inertia (kg m²).
    pub yaw: f64,
    /// Apply the anisotropic remainder as a force (see above); off by default.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub anisotropic: bool,
}

impl AddedMass {
    /// The rigid body's mass with the mean added mass (surge + sway)/2 folded in: what a body
    /// with one scalar mass (Rapier's, the reduced model's, a controller's) carries.
    pub fn folded_mass(&self, mass: f64) -> f64 {
        mass + 0.5 * (self.surge + self.sway)
    }

    /// Δ = (surge − sway)/2 when the anisotropic part is on, else 0.
    pub fn delta(&self) -> f64 {
        if self.anisotropic {
            0.5 * (self.surge - self.sway)
        } else {
            0.0
        }
    }
}

/// The towed load: passive, no actuators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Load {
    pub hull: Hull,
    /// Rigid mass (kg), without added mass.
    pub mass: f64,
    /// Yaw inertia about the centre of mass (kg m²), without added inertia.
    pub inertia: f64,
    pub drag: Drag,
    #[serde(default)]
    pub added_mass: AddedMass,
    /// Default cable attach point in the load frame (m). Ahead of the centre (x > 0) so the
    /// cables can turn the load (model notes E18).
    #[serde(deserialize_with = "exact")]
    pub tow_point: [f64; 2],
    pub start: LoadStart,
    /// Initial body-frame velocity [u, v, r] (m/s, m/s, rad/s); at rest when omitted.
    #[serde(default, deserialize_with = "exact")]
    pub initial_velocity: [f64; 3],
}

/// Where the load starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "frame", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadStart {
    /// Absolute pose.
    World { x: f64, y: f64, heading: f64 },
    /// Offset from the reference at t = 0, in the reference's path frame: `along` the path,
    /// `lateral` to its left (m), and `heading` added to the reference heading (rad).
    Reference {
        #[serde(default)]
        along: f64,
        lateral: f64,
        heading: f64,
    },
}

/// One towing vehicle (a small ASV with two thrusters) and its cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub hull: Hull,
    /// Rigid mass (kg), without added mass.
    pub mass: f64,
    /// Yaw inertia (kg m²), without added inertia.
    pub inertia: f64,
    pub drag: Drag,
    #[serde(default)]
    pub added_mass: AddedMass,
    pub thrusters: Thrusters,
    pub cable: Cable,
    pub start: VehicleStart,
    /// Initial body-frame velocity [u, v, r]; at rest when omitted.
    #[serde(default, deserialize_with = "exact")]
    pub initial_velocity: [f64; 3],
}

/// Two fixed thrusters at ±separation/2 across the hull, both pointing forward. The command
/// (surge force f, yaw torque τ) maps to f_left = f/2 − τ/separation, f_right = f/2 + τ/separation;
/// each thruster set point is clamped to [min, max], zeroed inside the deadband, scaled by
/// `reverse_efficiency` when negative, and followed with a first-order lag. With a `speed_loop`,
/// f is first turned into thrust by the vehicle's onboard surge-speed loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Thrusters {
    /// Lateral distance between the two thrusters (m).
    pub separation: f64,
    /// Minimum force of one thruster (N); negative means it can reverse.
    pub min: f64,
    /// Maximum force of one thruster (N).
    pub max: f64,
    /// First-order time constant of the thrust response (s); 0 = instantaneous.
    pub lag: f64,
    /// Set points with |force| below this (N) give no thrust; 0 (default) = none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub deadband: f64,
    /// Thrust delivered per newton of reverse (negative) set point, in [0, 1]; 1 by default.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub reverse_efficiency: f64,
    /// Onboard surge-speed loop between the controller and the thrusters; none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_loop: Option<SpeedLoop>,
}

/// The vehicle's own low-level speed loop: the requested surge force f is read as the speed
/// set point u_sp of the vehicle's steady drag balance, Xu·u + Xuu·|u|·u = f, and a PI loop on
/// the true surge speed over ground produces the surge thrust (with conditional-integration
/// anti-windup); the yaw torque passes through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedLoop {
    /// Proportional gain (N per m/s).
    pub kp: f64,
    /// Integral gain (N per m).
    pub ki: f64,
    /// First-order filter on the speed set point (s); 0 (default) = none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub time_constant: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

fn one() -> f64 {
    1.0
}

/// The cable from the vehicle to the load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Cable {
    /// Unstretched length (m).
    pub length: f64,
    /// Attach point in the vehicle frame (m).
    #[serde(deserialize_with = "exact")]
    pub vehicle_attach: [f64; 2],
    /// Attach point in the load frame (m); the load's `tow_point` when omitted.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact_opt"
    )]
    pub load_attach: Option<[f64; 2]>,
    pub model: CableModel,
    /// Tension (N) above which the cable breaks; unbreakable when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breaking_load: Option<f64>,
}

/// How a cable carries load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CableModel {
    /// Inextensible when taut, no force when slack (a Rapier rope joint).
    Rope,
    /// One-sided spring-damper T = max(0, k·(d−L) + c·ḋ) for d > L, with a rope joint at
    /// `backstop`·L as a hard limit.
    Elastic {
        /// k (N/m).
        stiffness: f64,
        /// c (N s/m).
        damping: f64,
        /// Hard-limit length as a multiple of L (> 1).
        #[serde(default = "default_backstop")]
        backstop: f64,
    },
    /// A lumped-mass cable in the water (`crate::chain`): `segments` segments of the line
    /// between the hitch and the tow point, K − 1 free nodes, tension-only axial springs with
    /// internal damping, Morison drag on the velocity relative to the current. The nodes touch
    /// nothing (no hull, no wall).
    Chain {
        /// K, the number of segments (2..=1000).
        segments: usize,
        /// μ (kg/m).
        mass_per_length: f64,
        /// EA, the axial stiffness (N).
        ea: f64,
        /// Internal damping (N s), on the strain rate.
        damping: f64,
        /// Diameter (m), for the drag and the added mass.
        diameter: f64,
        /// Normal drag coefficient.
        cdn: f64,
        /// Tangential drag coefficient (on the wetted perimeter π·d).
        cdt: f64,
        /// Normal added-mass coefficient; 0 by default.
        #[serde(default, skip_serializing_if = "is_zero")]
        added_mass_n: f64,
        /// Sub-steps of the cable per physics step; by default the fewest that keep
        /// ω_max·dt/substeps ≤ 1 (ω_max = 2·sqrt(EA/(m·Δl)), the chain's highest axial mode).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        substeps: Option<usize>,
    },
}

impl CableModel {
    /// The chain's description, for a chain cable of unstretched length `length`.
    pub fn chain_spec(&self, length: f64) -> Option<crate::chain::ChainSpec> {
        match *self {
            CableModel::Chain {
                segments,
                mass_per_length,
                ea,
                damping,
                diameter,
                cdn,
                cdt,
                added_mass_n,
                ..
            } => Some(crate::chain::ChainSpec {
                segments,
                length,
                mass_per_length,
                ea,
                damping,
                diameter,
                cdn,
                cdt,
                added_mass_n,
            }),
            _ => None,
        }
    }

    /// Sub-steps a chain cable takes per physics step `dt` (its own, or the fewest stable).
    pub fn chain_substeps(&self, length: f64, dt: f64) -> Option<usize> {
        let spec = self.chain_spec(length)?;
        let own = match *self {
            CableModel::Chain { substeps, .. } => substeps,
            _ => None,
        };
        Some(own.unwrap_or_else(|| crate::chain::Chain::substeps_for(&spec, dt) as usize))
    }
}

fn default_backstop() -> f64 {
    1.05
}

/// Where a vehicle starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "frame", rename_all = "snake_case", deny_unknown_fields)]
pub enum VehicleStart {
    /// Absolute pose.
    World { x: f64, y: f64, heading: f64 },
    /// Along its cable from the load attach point: `angle` is the cable direction in the load
    /// frame (rad, 0 = straight ahead), the attach points are `length`·(1 − `slack`) apart, and
    /// `heading` is relative to the load heading (rad).
    Cable {
        angle: f64,
        heading: f64,
        #[serde(default)]
        slack: f64,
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
    pub x: f64,
    pub y: f64,
    pub heading: f64,
}

impl Pose2 {
    /// A body-frame point expressed in the world frame.
    pub fn transform(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.heading.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }
}

impl Cable {
    /// Load-frame attach point, falling back to the load's tow point.
    pub fn load_point(&self, load: &Load) -> [f64; 2] {
        self.load_attach.unwrap_or(load.tow_point)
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
