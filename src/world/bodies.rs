//! The bodies of a world: the towed load and the towing vehicles, with their hulls, drag,
//! added mass, thrusters (and onboard speed loop), cables (rope, elastic or chain) and where
//! they start.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::trajectory::{exact, exact_opt};

/// Hull outline in the body frame, centred on the centre of mass, +x forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Hull {
    /// A rectangle `length` (along x) by `width` (m).
    Box {
        /// Length along the body's x axis (m).
        length: f64,
        /// Width across it (m).
        width: f64,
    },
    /// A stadium: a rectangle with semicircular ends, overall `length` by `width` (m).
    Capsule {
        /// Overall length along the body's x axis, semicircular ends included (m).
        length: f64,
        /// Width across it, the ends' diameter (m).
        width: f64,
    },
    /// A disc of `radius` (m).
    Circle {
        /// Radius (m).
        radius: f64,
    },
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

    /// The surge drag (xu + xuu·|u|)·u at a surge speed `u` through the water (N; the force
    /// is minus this).
    pub fn surge(&self, u: f64) -> f64 {
        (self.xu + self.xuu * u.abs()) * u
    }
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
    /// The load's hull outline (body frame, centred on the centre of mass).
    pub hull: Hull,
    /// Rigid mass (kg), without added mass.
    pub mass: f64,
    /// Yaw inertia about the centre of mass (kg m²), without added inertia.
    pub inertia: f64,
    /// The load's hydrodynamic drag, on its velocity relative to the water.
    pub drag: Drag,
    /// The load's added mass and inertia; none (all 0) when omitted.
    #[serde(default)]
    pub added_mass: AddedMass,
    /// What the wind acts on (`[wind]`); defaults from the hull when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub windage: Option<super::Windage>,
    /// What the waves' slow drift acts on (`[water.waves]`); defaults from the hull and mass
    /// when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_drift: Option<super::WaveDrift>,
    /// Default cable attach point in the load frame (m). Ahead of the centre (x > 0) so the
    /// cables can turn the load (model notes E18).
    #[serde(deserialize_with = "exact")]
    pub tow_point: [f64; 2],
    /// Where the load starts.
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
    World {
        /// The centre's x (m, east).
        x: f64,
        /// The centre's y (m, north).
        y: f64,
        /// Heading (rad, counter-clockwise from east).
        heading: f64,
    },
    /// Offset from the reference at t = 0, in the reference's path frame: `along` the path,
    /// `lateral` to its left (m), and `heading` added to the reference heading (rad).
    Reference {
        /// Offset along the reference path from the reference at t = 0 (m); 0 when omitted.
        #[serde(default)]
        along: f64,
        /// Offset to the left of the reference path (m).
        lateral: f64,
        /// Heading added to the reference heading (rad, counter-clockwise).
        heading: f64,
    },
}

/// One towing vehicle (a small ASV with two thrusters) and its cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// The vehicle's hull outline (body frame, centred on the centre of mass).
    pub hull: Hull,
    /// Rigid mass (kg), without added mass.
    pub mass: f64,
    /// Yaw inertia (kg m²), without added inertia.
    pub inertia: f64,
    /// The vehicle's hydrodynamic drag, on its velocity relative to the water.
    pub drag: Drag,
    /// The vehicle's added mass and inertia; none (all 0) when omitted.
    #[serde(default)]
    pub added_mass: AddedMass,
    /// What the wind acts on (`[wind]`); defaults from the hull when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub windage: Option<super::Windage>,
    /// What the waves' slow drift acts on (`[water.waves]`); defaults from the hull and mass
    /// when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_drift: Option<super::WaveDrift>,
    /// The vehicle's two thrusters (limits, lag, optional onboard speed loop).
    pub thrusters: Thrusters,
    /// The vehicle's cable to the load.
    pub cable: Cable,
    /// Where the vehicle starts.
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
    /// How the cable carries load (rope, elastic or chain).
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
        /// Sub-steps of the cable per physics step; by default, for the implicit integrator 8
        /// per axial transit time L·sqrt(μ′/EA) (a calm step takes one), for the explicit one
        /// the fewest that
        /// keep ω_max·dt/substeps ≤ 1 (ω_max = 2·sqrt(EA/(m·Δl)), the chain's highest axial
        /// mode).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        substeps: Option<usize>,
        /// How the nodes are stepped: `implicit` (default; linearised backward Euler, one
        /// block-tridiagonal solve per sub-step, stable at any sub-step) or `explicit`
        /// (semi-implicit Euler, its sub-step set by the axial wave: the reference).
        #[serde(default, skip_serializing_if = "is_implicit")]
        integrator: ChainIntegrator,
    },
}

/// How a chain cable's nodes are stepped (see `crate::chain::Integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ChainIntegrator {
    /// Semi-implicit Euler with sub-steps set by the axial wave: the reference.
    Explicit,
    /// Backward Euler linearised about each sub-step's start.
    #[default]
    Implicit,
}

fn is_implicit(i: &ChainIntegrator) -> bool {
    *i == ChainIntegrator::Implicit
}

/// The implicit chain's default sub-steps per axial transit time L·sqrt(μ′/EA) (what a snap
/// needs resolved, not the axial wave's segment time, which is K times shorter; a calm step is
/// taken in one sub-step anyway: `crate::chain`). Measured on a 30 %-slack line of the bundled
/// chain worlds snapping taut on prescribed ends (`tests/plant/chain_implicit.rs`, transit
/// 1.84 ms, dt = 1/240 s): the peak segment tension −15.7 %, −5.7 %, −1.8 %, −1.2 % from the
/// explicit chain's at 5, 10, 20, 40 sub-steps; 8 per transit is 19.
pub const IMPLICIT_CHAIN_SUBSTEPS_PER_TRANSIT: f64 = 8.0;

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

    /// Sub-steps a chain cable takes per physics step `dt` (its own, or the fewest stable
    /// for the explicit integrator, [`IMPLICIT_CHAIN_SUBSTEPS_PER_TRANSIT`] per axial transit
    /// for the implicit).
    pub fn chain_substeps(&self, length: f64, dt: f64) -> Option<usize> {
        let spec = self.chain_spec(length)?;
        let (own, integrator) = match *self {
            CableModel::Chain {
                substeps,
                integrator,
                ..
            } => (substeps, integrator),
            _ => (None, ChainIntegrator::Explicit),
        };
        Some(own.unwrap_or_else(|| match integrator {
            ChainIntegrator::Explicit => crate::chain::Chain::substeps_for(&spec, dt) as usize,
            ChainIntegrator::Implicit => {
                let h = spec.axial_transit() / IMPLICIT_CHAIN_SUBSTEPS_PER_TRANSIT;
                ((dt / h).ceil() as usize).max(1)
            }
        }))
    }

    /// The chain's integrator (none for a rope or an elastic cable).
    pub fn chain_integrator(&self) -> Option<ChainIntegrator> {
        match *self {
            CableModel::Chain { integrator, .. } => Some(integrator),
            _ => None,
        }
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
    World {
        /// The centre's x (m, east).
        x: f64,
        /// The centre's y (m, north).
        y: f64,
        /// Heading (rad, counter-clockwise from east).
        heading: f64,
    },
    /// Along its cable from the load attach point: `angle` is the cable direction in the load
    /// frame (rad, 0 = straight ahead), the attach points are `length`·(1 − `slack`) apart, and
    /// `heading` is relative to the load heading (rad).
    Cable {
        /// Cable direction in the load frame (rad, 0 = straight ahead, counter-clockwise).
        angle: f64,
        /// Vehicle heading relative to the load heading (rad, counter-clockwise).
        heading: f64,
        /// Fraction of the cable length by which the attach points start closer than the length (0
        /// = taut, the default).
        #[serde(default)]
        slack: f64,
    },
}

impl Cable {
    /// Load-frame attach point, falling back to the load's tow point.
    pub fn load_point(&self, load: &Load) -> [f64; 2] {
        self.load_attach.unwrap_or(load.tow_point)
    }
}
