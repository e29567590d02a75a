//! The controller boundary. A controller reads an [`Observation`] (measurements, cable
//! readings, the reference, the last applied command) and its [`PlantInfo`] (what it believes
//! about the plant), and writes a requested [`Command`]. It never sees engine types or ground
//! truth, and cannot touch the world: saturation and lag happen downstream, and the runner logs
//! the request next to what was applied.

pub mod allocation;
pub mod clearance;
pub mod current;
pub mod formation_pd;
pub mod geometric;
pub mod geometric_recovery;
pub mod kinematic;
pub mod line;
pub mod mpc;
pub mod open_loop;
pub mod registry;
pub mod scale;
pub mod tension_allocation;

use nalgebra::Vector2;
use thiserror::Error;

use serde::de::DeserializeOwned;

pub use crate::geometry::wrap_angle;
pub use crate::plant::Wrench;
pub use crate::trajectory::ReferenceSample;
pub use crate::world::{BodyInfo, HullOutline, PlantInfo, VehicleInfo};

/// Why a controller could not produce a command.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{0}")]
pub struct ControlError(pub String);

/// A measured planar rigid-body state (world frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyMeasurement {
    /// Position of the body's centre (m, world frame: x east, y north).
    pub position: Vector2<f64>,
    /// Heading (rad, counter-clockwise from east).
    pub heading: f64,
    /// Velocity of the body's centre over ground (m/s, world frame).
    pub velocity: Vector2<f64>,
    /// Yaw rate (rad/s, counter-clockwise positive).
    pub yaw_rate: f64,
    /// Time the sample was taken (s); older than `Observation::t` under latency.
    pub stamp: f64,
}

impl BodyMeasurement {
    /// Where the body-frame point `a` (m) is, in the world frame.
    pub fn point(&self, a: Vector2<f64>) -> Vector2<f64> {
        self.position + self.arm(a)
    }

    /// The velocity over ground of the body-frame point `a` (m/s).
    pub fn point_velocity(&self, a: Vector2<f64>) -> Vector2<f64> {
        let r = self.arm(a);
        self.velocity + self.yaw_rate * Vector2::new(-r.y, r.x)
    }

    /// The body-frame offset `a` turned into the world frame.
    pub fn arm(&self, a: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = self.heading.sin_cos();
        Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y)
    }

    /// The state this sample predicts at `t` (≥ its stamp): the body carried on at its measured
    /// velocity and yaw rate, its velocity turning with it (a latency or a held sample is then
    /// acted on where the body is now, not where it was). At `t` = the stamp, the sample itself.
    pub fn predicted(&self, t: f64) -> BodyMeasurement {
        let dt = t - self.stamp;
        if dt <= 0.0 {
            return *self;
        }
        let turn = self.yaw_rate * dt;
        let (s, c) = turn.sin_cos();
        let v = self.velocity;
        // the mean velocity over the interval of a constant-speed turn: v rotated by turn/2,
        // scaled by sinc(turn/2)
        let half = 0.5 * turn;
        let sinc = if half.abs() > 1e-9 {
            half.sin() / half
        } else {
            1.0
        };
        let (hs, hc) = half.sin_cos();
        let mean = sinc * Vector2::new(hc * v.x - hs * v.y, hs * v.x + hc * v.y);
        BodyMeasurement {
            position: self.position + mean * dt,
            heading: crate::geometry::wrap_angle(self.heading + turn),
            velocity: Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y),
            yaw_rate: self.yaw_rate,
            stamp: t,
        }
    }
}

/// The latest delivered measurement of the load and of each vehicle, held through dropouts
/// (what every bundled controller acts on).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeldMeasurements {
    /// The load's latest measurement; `None` until one has arrived.
    pub load: Option<BodyMeasurement>,
    /// Each vehicle's latest measurement; `None` until one has arrived.
    pub vehicles: Vec<Option<BodyMeasurement>>,
}

impl HeldMeasurements {
    /// Nothing measured yet, for `n` vehicles.
    pub fn new(n: usize) -> Self {
        HeldMeasurements {
            load: None,
            vehicles: vec![None; n],
        }
    }

    /// Once every body has been measured: the load's measurement, the vehicles' copied into
    /// `out` (one per vehicle). `None` while some body has never been seen.
    pub fn complete(&self, out: &mut [BodyMeasurement]) -> Option<BodyMeasurement> {
        let load = self.load?;
        for (o, h) in out.iter_mut().zip(&self.vehicles) {
            *o = (*h)?;
        }
        Some(load)
    }

    /// Takes the observation's measurements ([`HeldMeasurements::update`]) and returns the
    /// load's latest; while the load has never been measured, idles `cmd` and returns `None`.
    pub fn load_or_idle(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
    ) -> Option<BodyMeasurement> {
        self.update(obs);
        if self.load.is_none() {
            cmd.idle();
        }
        self.load
    }

    /// Takes every measurement the observation delivers; keeps the old one where it has none.
    pub fn update(&mut self, obs: &Observation) {
        if obs.load.is_some() {
            self.load = obs.load;
        }
        for (h, m) in self.vehicles.iter_mut().zip(&obs.vehicles) {
            if m.is_some() {
                *h = *m;
            }
        }
    }
}

/// What a tension/length sensor on a cable reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableReading {
    /// Distance between the attach points (m).
    pub length: f64,
    /// Tension (N), ≥ 0.
    pub tension: f64,
    /// The cable is taut (carries tension).
    pub taut: bool,
    /// The cable has broken (for good).
    pub broken: bool,
}

/// Everything a controller may read at one tick.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Observation {
    /// Simulation time of this tick (s).
    pub t: f64,
    /// Latest delivered load measurement; `None` while none has arrived (dropout).
    pub load: Option<BodyMeasurement>,
    /// Latest delivered measurement of each vehicle; `None` on dropout.
    pub vehicles: Vec<Option<BodyMeasurement>>,
    /// What each cable's sensor reports, one per vehicle.
    pub cables: Vec<CableReading>,
    /// The load's reference at `t`, with derivatives.
    pub reference: ReferenceSample,
    /// The command actually applied during the previous period (after saturation and lag).
    pub last_applied: Vec<Wrench>,
}

/// The requested command, one wrench per vehicle.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Command {
    /// Surge force and yaw torque requested of each vehicle, in vehicle order.
    pub vehicles: Vec<Wrench>,
}

impl Command {
    /// Requests nothing from any vehicle (nothing measured yet: hold still).
    pub fn idle(&mut self) {
        self.vehicles.fill(Wrench::default());
    }
}

/// What a controller kept at `reset` (its plant description, its model), or the error of an
/// `update` called before `reset`.
pub(crate) fn after_reset<T>(kept: &Option<T>) -> Result<&T, ControlError> {
    kept.as_ref()
        .ok_or_else(|| ControlError("update before reset".into()))
}

/// Named scalars a controller reports at each tick (Lyapunov value, planned tensions, modes…).
/// They land in `log.csv` as `d_<name>` columns. Names starting with `flag_` are guards: the
/// metrics count the ticks where they are non-zero. Set every diagnostic at every update (also
/// on a tick without measurements, e.g. under sensor latency): the log's columns are the names
/// present after the first update, and a name first set later is left out of the log and
/// reported in `Metrics::late_diagnostics`. Setting a known name does not
/// allocate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Diagnostics {
    names: Vec<String>,
    values: Vec<f64>,
    /// Where the next `set` most likely lands: controllers set their names in the same order
    /// every tick, so this makes `set` one comparison instead of a search.
    cursor: usize,
}

impl Diagnostics {
    /// Sets diagnostic `name` to `value` this tick, adding the name on first use.
    pub fn set(&mut self, name: &str, value: f64) {
        let i = if self.names.get(self.cursor).is_some_and(|n| n == name) {
            Some(self.cursor)
        } else {
            self.names.iter().position(|n| n == name)
        };
        match i {
            Some(i) => {
                self.values[i] = value;
                self.cursor = (i + 1) % self.names.len();
            }
            None => {
                self.names.push(name.to_string());
                self.values.push(value);
                self.cursor = 0;
            }
        }
    }
    /// The value of diagnostic `name`, `None` if it was never set.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.values[i])
    }
    /// The diagnostics' names, in the order they were first set.
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// The diagnostics' values, in the order of [`Diagnostics::names`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

/// A towing controller. `reset` starts a run; `update` is called at the control rate and the
/// command is held in between.
///
/// A controller of your own, registered beside the bundled ones so that a world file can name
/// it (`[controller] kind = "steady"`) and every harness can run it:
///
/// ```
/// use flotilla::control::registry::{Entry, Registry};
/// use flotilla::control::{
///     Command, ControlError, Controller, Diagnostics, Observation, ParamError, PlantInfo,
/// };
///
/// /// Every vehicle pulls with a constant force.
/// struct Steady(f64);
///
/// impl Controller for Steady {
///     fn reset(&mut self, _plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
///         Ok(())
///     }
///     fn update(
///         &mut self,
///         _obs: &Observation,
///         cmd: &mut Command,
///         diag: &mut Diagnostics,
///     ) -> Result<(), ControlError> {
///         for w in &mut cmd.vehicles {
///             w.force = self.0;
///             w.torque = 0.0;
///         }
///         diag.set("pull", self.0);
///         Ok(())
///     }
/// }
///
/// fn build(t: &toml::Table) -> Result<Box<dyn Controller>, ParamError> {
///     let pull = t.get("pull").and_then(|v| v.as_float()).unwrap_or(0.01);
///     if !pull.is_finite() {
///         return Err("pull must be finite".into());
///     }
///     Ok(Box::new(Steady(pull)))
/// }
///
/// let mut registry = Registry::builtin();
/// registry.register(Entry { name: "steady", summary: "a constant pull", build })?;
/// assert!(registry.names().ends_with("steady"));
/// // a taken name is refused, typed
/// let again = registry.register(Entry { name: "steady", summary: "", build });
/// assert!(matches!(again, Err(flotilla::control::registry::RegistryError::Taken(_))));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Controller: Send {
    /// Start of a run: clear internal state, seed internal randomness.
    fn reset(&mut self, plant: &PlantInfo, seed: u64) -> Result<(), ControlError>;
    /// One control tick: read the observation, write the requested command (already sized to
    /// the number of vehicles) and any diagnostics.
    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError>;
}

/// Unit vector at angle `a`.
pub(crate) fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// The 90° rotation J: `perp(v)` is `v` turned counter-clockwise by π/2.
pub(crate) fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// Rotation by angle `a` (body frame → world frame for a heading `a`).
pub(crate) fn rot(a: f64) -> nalgebra::Matrix2<f64> {
    let (s, c) = a.sin_cos();
    nalgebra::Matrix2::new(c, -s, s, c)
}

pub use crate::geometry::default_cable_angles;

/// Why a controller's parameters were refused: the message names the parameter and the rule
/// (`k1 must be a finite number > 0 (got -1)`).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct ParamError(pub String);

impl From<String> for ParamError {
    fn from(m: String) -> Self {
        ParamError(m)
    }
}

impl From<&str> for ParamError {
    fn from(m: &str) -> Self {
        ParamError(m.to_string())
    }
}

/// Reads a controller's parameter table into its typed parameters (use
/// `#[serde(deny_unknown_fields, default)]` on them, so typos are errors).
pub fn params<P: DeserializeOwned>(t: &toml::Table) -> Result<P, ParamError> {
    P::deserialize(toml::Value::Table(t.clone()))
        .map_err(|e| ParamError(e.message().trim().to_string()))
}

/// Checks that every named parameter is a finite number > 0 (the controllers' constructors).
pub(crate) fn check_positive(params: &[(&str, f64)]) -> Result<(), ParamError> {
    for (k, v) in params {
        if !v.is_finite() || *v <= 0.0 {
            return Err(format!("{k} must be a finite number > 0 (got {v})").into());
        }
    }
    Ok(())
}

/// Checks that every named parameter is a finite number ≥ 0.
pub(crate) fn check_non_negative(params: &[(&str, f64)]) -> Result<(), ParamError> {
    for (k, v) in params {
        if !v.is_finite() || *v < 0.0 {
            return Err(format!("{k} must be a finite number ≥ 0 (got {v})").into());
        }
    }
    Ok(())
}

/// The nominal cable angles of a formation of `n`: the given ones (one per vehicle), or the
/// symmetric defaults.
pub(crate) fn formation_angles(
    given: &Option<Vec<f64>>,
    n: usize,
) -> Result<Vec<f64>, ControlError> {
    match given {
        Some(a) if a.len() == n => Ok(a.clone()),
        Some(a) => Err(ControlError(format!(
            "cable_angles has {} entries for {n} vehicles",
            a.len()
        ))),
        None => Ok(default_cable_angles(n).collect()),
    }
}

/// The reduced model (`crate::geometry`) of what the controller believes: the plant
/// description's masses and drag (its quadratic drag scaled by `quad`: 1 described, 0 the
/// paper's linear model), the tow point d of the first cable, and each cable at its vehicle's
/// hitch on the axis (`hitch`) or at the no-sway point (the paper's).
pub(crate) fn tow_model(plant: &PlantInfo, quad: f64, hitch: bool) -> crate::geometry::TowModel {
    use crate::geometry::{TowModel, VehicleModel};
    TowModel {
        load_mass: plant.load.mass,
        load_inertia: plant.load.inertia,
        load_drag_v: plant.load.drag.xu,
        load_drag_w: plant.load.drag.nr,
        load_drag_vv: quad * plant.load.drag.xuu,
        load_drag_ww: quad * plant.load.drag.nrr,
        tow_offset: plant.vehicles.first().map_or(0.0, |v| v.load_attach.x),
        vehicles: plant
            .vehicles
            .iter()
            .map(|v| VehicleModel {
                mass: v.body.mass,
                inertia: v.body.inertia,
                drag_v: v.body.drag.xu,
                drag_w: v.body.drag.nr,
                drag_vv: quad * v.body.drag.xuu,
                drag_ww: quad * v.body.drag.nrr,
                cable_length: v.cable_length,
                hitch: if hitch { v.vehicle_attach.x } else { 0.0 },
            })
            .collect(),
    }
}

/// Nominal tow force (N) the load needs to follow the reference: its drag at the reference
/// speed plus its inertia times the reference's speed rate.
pub(crate) fn nominal_tow_force(load: &BodyInfo, r: &ReferenceSample) -> f64 {
    let v = r.speed;
    load.mass * r.speed_rate + load.drag.xu * v + load.drag.xuu * v.abs() * v
}
