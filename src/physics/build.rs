//! Building a [`RapierPlant`] from a compiled model: the tank's walls, a rigid body and
//! collider per hull, a rope joint per rope or elastic cable and the nodes of a chain cable,
//! then the initial readings.

use nalgebra::Vector2;
use rapier2d_f64::prelude::*;

use super::touches::Touches;
use super::{v2, Body, Cable, RapierPlant};
use crate::chain::{Chain, ChainStep, Integrator};
use crate::hydro::to_body;
use crate::plant::{
    BodyState, CableCondition, CableState, ChainReading, PlantState, PlantTimings,
    CHAIN_SLACK_TOLERANCE,
};
use crate::water::CurrentField;
use crate::waves::{HullDrift, WaveField};
use crate::wind::WindField;
use crate::world::{
    AddedMass, CableModel, ChainIntegrator, Drag, Hull, MassProps, Model, ObstacleShape, Pose2,
    Windage,
};

fn collider(h: &Hull) -> ColliderBuilder {
    match *h {
        Hull::Box { length, width } => ColliderBuilder::cuboid(length / 2.0, width / 2.0),
        Hull::Capsule { length, width } => {
            let r = width / 2.0;
            ColliderBuilder::capsule_x((length / 2.0 - r).max(0.0), r)
        }
        Hull::Circle { radius } => ColliderBuilder::ball(radius),
    }
}

fn body_builder(p: &Pose2, mass: f64, inertia: f64, vel: [f64; 3]) -> RigidBodyBuilder {
    let (s, c) = p.heading.sin_cos();
    RigidBodyBuilder::dynamic()
        .translation(Vector::new(p.x, p.y))
        .rotation(p.heading)
        .linvel(Vector::new(
            c * vel[0] - s * vel[1],
            s * vel[0] + c * vel[1],
        ))
        .angvel(vel[2])
        .additional_mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
        .linear_damping(0.0)
        .angular_damping(0.0)
        .can_sleep(false)
}

impl RapierPlant {
    /// Builds the plant of a compiled (so valid) world.
    pub fn new(m: &Model) -> Self {
        let w = m.world();
        let params = IntegrationParameters {
            dt: w.simulation.dt,
            num_solver_iterations: w.simulation.substeps as usize,
            ..Default::default()
        };
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut joints = ImpulseJointSet::new();

        // one fixed body for the walls and the obstacles, when there are any
        let statics = (w.tank.walls || !w.obstacles.is_empty())
            .then(|| bodies.insert(RigidBodyBuilder::fixed()));
        if let (true, Some(walls)) = (w.tank.walls, statics) {
            let (hx, hy) = (w.tank.size[0] / 2.0, w.tank.size[1] / 2.0);
            let t = w.tank.wall_thickness;
            for (cx, cy, ex, ey) in [
                (hx + t / 2.0, 0.0, t / 2.0, hy + t),
                (-hx - t / 2.0, 0.0, t / 2.0, hy + t),
                (0.0, hy + t / 2.0, hx + t, t / 2.0),
                (0.0, -hy - t / 2.0, hx + t, t / 2.0),
            ] {
                colliders.insert_with_parent(
                    ColliderBuilder::cuboid(ex, ey).translation(Vector::new(cx, cy)),
                    walls,
                    &mut bodies,
                );
            }
        }

        // the obstacles: colliders on the same fixed body as the walls, told apart by index
        let mut obstacle_colliders = Vec::with_capacity(w.obstacles.len());
        if let Some(statics) = statics {
            for o in &w.obstacles {
                let (shape, pose) = ObstacleShape::new(o).parts();
                obstacle_colliders.push(
                    colliders.insert_with_parent(
                        ColliderBuilder::new(shape)
                            .position(pose)
                            .friction(0.2)
                            .restitution(0.1),
                        statics,
                        &mut bodies,
                    ),
                );
            }
        }
        let mut make =
            |hull: &Hull, pose: Pose2, vel: [f64; 3], drag: Drag, p: MassProps, a: AddedMass| {
                let handle = bodies.insert(body_builder(&pose, p.mass, p.inertia, vel));
                let collider = colliders.insert_with_parent(
                    collider(hull).density(0.0).friction(0.2).restitution(0.1),
                    handle,
                    &mut bodies,
                );
                Body {
                    handle,
                    collider,
                    mass: p.mass,
                    inertia: p.inertia,
                    drag,
                    added: a,
                    prev_uv: Vector2::zeros(),
                    windage: Windage::resolve(None, hull),
                    drift: None,
                }
            };
        let l = &w.load;
        let mut load = make(
            &l.hull,
            m.load_start(),
            l.initial_velocity,
            l.drag,
            m.load_mass(),
            l.added_mass,
        );
        load.windage = Windage::resolve(l.windage.as_ref(), &l.hull);
        let waves = w
            .water
            .waves
            .as_ref()
            .map(|wv| WaveField::new(wv, w.simulation.seed).with_step(w.simulation.dt));
        if let Some(f) = &waves {
            load.drift = Some(HullDrift::new(f, &l.hull, l.mass, l.wave_drift.as_ref()));
        }
        let vehicles: Vec<Body> = w
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut b = make(
                    &v.hull,
                    m.vehicle_start(i),
                    v.initial_velocity,
                    v.drag,
                    m.vehicle_mass(i),
                    v.added_mass,
                );
                b.windage = Windage::resolve(v.windage.as_ref(), &v.hull);
                if let Some(f) = &waves {
                    b.drift = Some(HullDrift::new(f, &v.hull, v.mass, v.wave_drift.as_ref()));
                }
                b
            })
            .collect();
        let cables = w
            .vehicles
            .iter()
            .zip(&vehicles)
            .enumerate()
            .map(|(i, (v, b))| {
                let hitch = m.hitch(i);
                let joint_length = match v.cable.model {
                    CableModel::Rope | CableModel::Chain { .. } => hitch.length,
                    CableModel::Elastic { backstop, .. } => backstop * hitch.length,
                };
                let va = Vector::new(hitch.vehicle[0], hitch.vehicle[1]);
                let la = Vector::new(hitch.load[0], hitch.load[1]);
                let spec = v.cable.model.chain_spec(hitch.length);
                // a chain carries the load itself: no joint; its nodes start on the chord
                let chain = spec.map(|spec| {
                    let pv = bodies[b.handle].position().transform_point(va);
                    let pl = bodies[load.handle].position().transform_point(la);
                    let sub = v
                        .cable
                        .model
                        .chain_substeps(hitch.length, w.simulation.dt)
                        .expect("a chain");
                    let integrator = match v.cable.model.chain_integrator() {
                        Some(ChainIntegrator::Implicit) => Integrator::Implicit,
                        _ => Integrator::Explicit,
                    };
                    let chain = Chain::new(spec, v2(pv), v2(pl), sub)
                        .with_integrator(integrator)
                        .with_body_substeps(w.simulation.substeps as usize);
                    match w.tank.walls {
                        true => {
                            chain.with_walls(Vector2::new(w.tank.size[0], w.tank.size[1]) / 2.0)
                        }
                        false => chain,
                    }
                });
                let joint = chain.is_none().then(|| {
                    joints.insert(
                        b.handle,
                        load.handle,
                        RopeJointBuilder::new(joint_length)
                            .local_anchor1(va)
                            .local_anchor2(la)
                            .contacts_enabled(false),
                        true,
                    )
                });
                Cable {
                    joint,
                    chain,
                    chain_step: ChainStep::default(),
                    length: v.cable.length,
                    model: v.cable.model,
                    breaking: v.cable.breaking_load,
                    vehicle_attach: va,
                    load_attach: la,
                    joint_length,
                }
            })
            .collect::<Vec<Cable>>();
        let n = w.vehicles.len();
        let max_index = colliders
            .iter()
            .map(|(h, _)| h.into_raw_parts().0 as usize + 1)
            .max()
            .unwrap_or(0);
        let touches = Touches::new(max_index, &obstacle_colliders);
        let cable_nodes: Vec<Vec<Vector2<f64>>> = cables
            .iter()
            .map(|c| match &c.chain {
                Some(chain) => chain.nodes()[1..chain.nodes().len() - 1].to_vec(),
                None => Vec::new(),
            })
            .collect();
        let mut plant = RapierPlant {
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            joints,
            multibody: MultibodyJointSet::new(),
            soft: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            touches,
            new_contacts: (0, 0),
            load,
            vehicles,
            cables,
            water: CurrentField::new(&w.water.current, w.tank.size, w.simulation.seed),
            wind: w
                .wind
                .as_ref()
                .map(|wd| WindField::new(wd, w.simulation.seed)),
            waves,
            dt: w.simulation.dt,
            state: PlantState {
                t: 0.0,
                vehicles: vec![BodyState::default(); n],
                cables: vec![CableState::default(); n],
                cable_nodes,
                ..Default::default()
            },
            ext_force: vec![Vector2::zeros(); n],
            v_before: vec![Vector2::zeros(); n],
            spring: vec![0.0; n],
            external: vec![Vector2::zeros(); n + 1],
            load_pending: (Vector2::zeros(), 0.0),
            profiling: false,
            timings: PlantTimings::default(),
        };
        plant.read_bodies();
        let s = &plant.state;
        let uv = |s: &BodyState| to_body(s.heading, s.velocity - plant.water(s.position));
        let load_uv = uv(&s.load);
        let vehicle_uv: Vec<_> = s.vehicles.iter().map(uv).collect();
        plant.load.prev_uv = load_uv;
        for (b, uv) in plant.vehicles.iter_mut().zip(vehicle_uv) {
            b.prev_uv = uv;
        }
        for i in 0..n {
            let (_, _, d, _) = plant.cable_geometry(i);
            let c = &plant.cables[i];
            let tolerance = if c.chain.is_some() {
                CHAIN_SLACK_TOLERANCE
            } else {
                1e-6
            };
            plant.state.cables[i] = CableState {
                length: d,
                tension: 0.0,
                condition: if d >= c.length * (1.0 - tolerance) {
                    CableCondition::Taut
                } else {
                    CableCondition::Slack
                },
                from_impulse: false,
                // a chain starts on its chord, carrying nothing
                chain: c.chain.as_ref().map(|_| ChainReading::default()),
            };
        }
        plant
    }
}
