//! The compiled model: [`Model::compile`] checks a [`World`] against every rule (its own and
//! the controller catalogue's) and folds it into what the plants, the runner and the
//! controllers read. A `Model` exists only for a valid world; it is immutable, and a run is
//! mutable data over it (MuJoCo's model/data split).

use nalgebra::Vector2;

use super::{ControllerSpec, Drag, Pose2, Thrusters, World, WorldError};
use crate::trajectory::ReferenceSpec;

/// What knows the controllers a world may name: checks the `[controller]` section (the
/// controller registry implements it; the world layer does not know the controllers).
pub trait ControllerCatalog {
    /// The controller section's broken rules, as (field path, rule) pairs.
    fn check(&self, spec: &ControllerSpec) -> Vec<(String, String)>;

    /// The rules that need the compiled model (a parameter's shape against the team: one
    /// cable angle per vehicle, ...), as (field path, rule) pairs; asked only of a world that
    /// breaks no other rule. None by default.
    fn check_model(&self, _model: &Model) -> Vec<(String, String)> {
        Vec::new()
    }
}

/// A catalogue that accepts any controller section: for plant-only uses (tests, benches of the
/// bare plant) where no controller is built from the world.
pub struct NoControllers;

impl ControllerCatalog for NoControllers {
    fn check(&self, _: &ControllerSpec) -> Vec<(String, String)> {
        Vec::new()
    }
}

/// A body's mass and yaw inertia with the added mass folded in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProps {
    /// Rigid mass plus the mean added mass (surge + sway)/2 (kg).
    pub mass: f64,
    /// Rigid yaw inertia plus the added yaw inertia (kg m²).
    pub inertia: f64,
}

/// One cable's hitch: its attach points and length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hitch {
    /// Attach point in the vehicle frame (m).
    pub vehicle: [f64; 2],
    /// Attach point in the load frame (m) (the cable's own, or the load's tow point).
    pub load: [f64; 2],
    /// Unstretched length (m).
    pub length: f64,
}

/// Inertia and drag of one body, as the controller believes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyInfo {
    /// Mass including the added mass folded into the rigid body (kg).
    pub mass: f64,
    /// Yaw inertia including added inertia (kg m²).
    pub inertia: f64,
    /// Drag coefficients, on the velocity relative to the water (scaled by the belief's drag
    /// factor).
    pub drag: Drag,
}

/// One vehicle as the controller believes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleInfo {
    /// The vehicle's inertia and drag as believed.
    pub body: BodyInfo,
    /// The vehicle's thrusters as the world describes them (limits, lag, speed loop).
    pub thrusters: Thrusters,
    /// Cable length (m).
    pub cable_length: f64,
    /// Cable attach point in the vehicle frame (m).
    pub vehicle_attach: Vector2<f64>,
    /// Cable attach point in the load frame (m).
    pub load_attach: Vector2<f64>,
    /// The hull's outline, as a stadium that covers it.
    pub hull: HullOutline,
    /// The drag the water puts on the cable itself (zero for a rope or an elastic cable, which
    /// the plant keeps out of the water's reach; a chain's Morison drag).
    pub line: LineInfo,
}

/// A cable's own drag, per unit length of line, as the plant description states it: the force
/// per metre is `normal`·|w_n| w_n + `tangential`·|w_t| w_t on the water's velocity relative to
/// the line, split into its parts across and along the line (`crate::chain`'s Morison drag).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LineInfo {
    /// ½ ρ c_dn d (N s²/m³).
    pub normal: f64,
    /// ½ ρ c_dt π d (N s²/m³).
    pub tangential: f64,
    /// Mass per metre with the water it carries across itself, μ + ρ C_a π d²/4 (kg/m).
    pub mass: f64,
}

impl LineInfo {
    /// The line's drag as the world's cable model states it.
    pub fn of(model: &super::CableModel) -> Self {
        match *model {
            super::CableModel::Chain {
                diameter,
                cdn,
                cdt,
                mass_per_length,
                added_mass_n,
                ..
            } => {
                use std::f64::consts::PI;
                let rho = crate::chain::RHO_WATER;
                LineInfo {
                    normal: 0.5 * rho * diameter * cdn,
                    tangential: 0.5 * rho * diameter * cdt * PI,
                    mass: mass_per_length + rho * added_mass_n * 0.25 * PI * diameter * diameter,
                }
            }
            _ => LineInfo::default(),
        }
    }

    /// The line has neither drag nor mass (a rope, an elastic cable).
    pub fn is_dry(&self) -> bool {
        self.normal == 0.0 && self.tangential == 0.0 && self.mass == 0.0
    }
}

/// A hull as a controller sees it: the stadium (a segment along the vehicle's axis, centred on
/// the hull centre, swept by a disc) that covers it, for keeping hulls clear of one another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullOutline {
    /// Half the length of the segment (m).
    pub half_length: f64,
    /// Radius of the swept disc (m).
    pub radius: f64,
}

impl HullOutline {
    /// The stadium covering a hull: a box's is its length by its width with rounded ends (it
    /// covers the corners), a capsule is its own, a disc a point with its radius.
    pub fn of(h: &super::Hull) -> Self {
        use super::Hull;
        match *h {
            Hull::Box { length, width } => HullOutline {
                half_length: 0.5 * length,
                radius: 0.5 * width,
            },
            Hull::Capsule { length, width } => HullOutline {
                half_length: 0.5 * (length - width).max(0.0),
                radius: 0.5 * width,
            },
            Hull::Circle { radius } => HullOutline {
                half_length: 0.0,
                radius,
            },
        }
    }
}

/// The immutable plant description handed to a controller at `reset`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantInfo {
    /// The load's inertia and drag as believed.
    pub load: BodyInfo,
    /// Each vehicle as believed, in vehicle order.
    pub vehicles: Vec<VehicleInfo>,
    /// Time between two `update` calls (s).
    pub control_period: f64,
    /// Inner tank size [x, y] (m), centred on the origin.
    pub tank_size: [f64; 2],
    /// The static obstacles (`[[obstacles]]`), as they are: a controller may steer clear of
    /// them (none is required to).
    pub obstacles: Vec<super::Obstacle>,
    /// The reference the load is to follow, for preview: `Observation::reference` is its sample
    /// at the tick, a predictive controller samples it ahead.
    pub reference: ReferenceSpec,
}

impl PlantInfo {
    /// What a controller believes about a world: the nominal plant, with masses and drag
    /// scaled by the world's `[controller.belief]` factors (all 1 = well informed).
    pub fn from_world(w: &World) -> Self {
        let b = &w.controller.belief;
        let body = |p: MassProps, d: &Drag, mf: f64, df: f64| BodyInfo {
            mass: mf * p.mass,
            inertia: mf * p.inertia,
            drag: Drag {
                xu: df * d.xu,
                xuu: df * d.xuu,
                yv: df * d.yv,
                yvv: df * d.yvv,
                nr: df * d.nr,
                nrr: df * d.nrr,
            },
        };
        PlantInfo {
            load: body(
                load_props(w),
                &w.load.drag,
                b.load_mass_factor,
                b.load_drag_factor,
            ),
            vehicles: (0..w.vehicles.len())
                .map(|i| {
                    let v = &w.vehicles[i];
                    let h = hitch(w, i);
                    VehicleInfo {
                        body: body(
                            vehicle_props(w, i),
                            &v.drag,
                            b.vehicle_mass_factor,
                            b.vehicle_drag_factor,
                        ),
                        thrusters: v.thrusters,
                        cable_length: h.length,
                        vehicle_attach: Vector2::from(h.vehicle),
                        load_attach: Vector2::from(h.load),
                        hull: HullOutline::of(&v.hull),
                        line: LineInfo::of(&v.cable.model),
                    }
                })
                .collect(),
            control_period: 1.0 / w.simulation.control_rate,
            tank_size: w.tank.size,
            obstacles: w.obstacles.clone(),
            reference: w.reference.clone(),
        }
    }
}

fn load_props(w: &World) -> MassProps {
    let l = &w.load;
    MassProps {
        mass: l.added_mass.folded_mass(l.mass),
        inertia: l.inertia + l.added_mass.yaw,
    }
}

fn vehicle_props(w: &World, i: usize) -> MassProps {
    let v = &w.vehicles[i];
    MassProps {
        mass: v.added_mass.folded_mass(v.mass),
        inertia: v.inertia + v.added_mass.yaw,
    }
}

fn hitch(w: &World, i: usize) -> Hitch {
    let c = &w.vehicles[i].cable;
    Hitch {
        vehicle: c.vehicle_attach,
        load: c.load_point(&w.load),
        length: c.length,
    }
}

/// A valid world, compiled: the spec itself and everything derived from it once.
#[derive(Debug, Clone)]
pub struct Model {
    world: World,
    load: MassProps,
    vehicles: Vec<MassProps>,
    hitches: Vec<Hitch>,
    load_start: Pose2,
    vehicle_starts: Vec<Pose2>,
    info: PlantInfo,
    steps: usize,
    control_every: usize,
    log_every: usize,
}

impl Model {
    /// Checks every rule of `world` (its own and, for the controller section, `controllers`')
    /// and compiles it. All broken rules are reported at once, located in the world's file.
    pub fn compile<C: ControllerCatalog + ?Sized>(
        world: &World,
        controllers: &C,
    ) -> Result<Model, WorldError> {
        let mut rules = super::validate(world);
        rules.extend(controllers.check(&world.controller));
        if !rules.is_empty() {
            return Err(world.source.error(rules));
        }
        let w = world;
        let n = w.vehicles.len();
        let sim = &w.simulation;
        let model = Model {
            load: load_props(w),
            vehicles: (0..n).map(|i| vehicle_props(w, i)).collect(),
            hitches: (0..n).map(|i| hitch(w, i)).collect(),
            load_start: w.load_start(),
            vehicle_starts: (0..n).map(|i| w.vehicle_start(i)).collect(),
            info: PlantInfo::from_world(w),
            steps: sim.steps(),
            control_every: sim.control_every(),
            log_every: sim.log_every(),
            world: world.clone(),
        };
        let rules = controllers.check_model(&model);
        if !rules.is_empty() {
            return Err(world.source.error(rules));
        }
        Ok(model)
    }

    /// Reads a world file with `--set` overrides and compiles it.
    pub fn load<C: ControllerCatalog + ?Sized>(
        path: &std::path::Path,
        overrides: &[String],
        controllers: &C,
    ) -> Result<Model, WorldError> {
        Model::compile(&super::load_world(path, overrides)?, controllers)
    }

    /// The spec this model was compiled from.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Number of vehicles.
    pub fn vehicle_count(&self) -> usize {
        self.vehicles.len()
    }

    /// The load's folded mass and inertia.
    pub fn load_mass(&self) -> MassProps {
        self.load
    }

    /// Vehicle `i`'s folded mass and inertia.
    pub fn vehicle_mass(&self, i: usize) -> MassProps {
        self.vehicles[i]
    }

    /// Vehicle `i`'s cable hitch.
    pub fn hitch(&self, i: usize) -> Hitch {
        self.hitches[i]
    }

    /// The load's initial pose.
    pub fn load_start(&self) -> Pose2 {
        self.load_start
    }

    /// Vehicle `i`'s initial pose.
    pub fn vehicle_start(&self, i: usize) -> Pose2 {
        self.vehicle_starts[i]
    }

    /// What the controllers believe about the plant.
    pub fn plant_info(&self) -> &PlantInfo {
        &self.info
    }

    /// Physics steps in the run.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Physics steps per control tick.
    pub fn control_every(&self) -> usize {
        self.control_every
    }

    /// Physics steps per log row.
    pub fn log_every(&self) -> usize {
        self.log_every
    }

    /// Physics step (s).
    pub fn dt(&self) -> f64 {
        self.world.simulation.dt
    }
}
