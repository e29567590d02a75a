//! The Rapier plant, and the only module that imports rapier. It builds bodies, colliders, walls
//! and rope joints from a validated world; every step it re-applies drag (relative to the
//! current), thrust and elastic cable forces (Rapier keeps user forces, so they are reset
//! first), external forces (gusts) and the anisotropic added mass when enabled, steps, and
//! reads each cable's length, mean tension and condition. A cable breaks when its tension
//! exceeds the breaking load, or when a scheduled fault says so.
//!
//! Tension is read from each vehicle's momentum balance, T = −(m(v⁺−v⁻)/dt − F_ext)·ê, which
//! stays right during snaps (the solver's last-substep impulse does not); while a vehicle
//! touches something the balance includes the contact, so the rope impulse is used instead.

use nalgebra::{Matrix2, Vector2};
use rapier2d_f64::prelude::*;

use crate::chain::{Chain, ChainEnd, ChainStep};
use crate::hydro::{added_mass_force, drag_force, to_body};
use crate::plant::Wrench;
use crate::plant::{
    BodyState, CableCondition, CableState, ChainReading, Plant, PlantFault, PlantState,
    PlantTimings, CHAIN_SLACK_TOLERANCE,
};
use crate::water::CurrentField;
use crate::world::{AddedMass, CableModel, Drag, Hull, MassProps, Model, Pose2};

pub use crate::plant::TAUT_THRESHOLD;

fn v2(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

fn gv(v: Vector2<f64>) -> Vector {
    Vector::new(v.x, v.y)
}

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

/// Which colliders touch, and collisions: a pair touches when one of its contact points is at or
/// inside contact (distance ≤ 0) or the solver pushed on it this step. Pairs merely inside
/// Rapier's prediction distance (2 cm; speculative contacts with no impulse) do not, so hulls
/// that pass close are no collision. A collision starts with a touch and lasts until the pair
/// leaves the prediction distance, so a hull's rebounds off what it hit are the same collision.
/// Bitsets over collider indices, allocated once.
struct Touches {
    /// Collider index bound (arena indices are below it).
    n: usize,
    now: Vec<u64>,
    before: Vec<u64>,
    /// Per collider: whether it touches anything this step.
    collider: Vec<bool>,
}

impl Touches {
    fn new(n: usize) -> Self {
        let words = (n * n).div_ceil(64);
        Touches {
            n,
            now: vec![0; words],
            before: vec![0; words],
            collider: vec![false; n],
        }
    }

    /// Reads the narrow phase after a step; returns the number of pairs that started touching.
    fn update(&mut self, narrow: &NarrowPhase) -> u32 {
        std::mem::swap(&mut self.now, &mut self.before);
        self.now.fill(0);
        self.collider.fill(false);
        for pair in narrow.contact_pairs() {
            let (a, b) = (index(pair.collider1), index(pair.collider2));
            if a >= self.n || b >= self.n {
                continue;
            }
            let bit = a.min(b) * self.n + a.max(b);
            let (word, mask) = (bit / 64, 1 << (bit % 64));
            let touching = pair.total_impulse_magnitude() > 0.0
                || pair
                    .manifolds()
                    .iter()
                    .any(|m| m.points.iter().any(|c| c.dist <= 0.0));
            let in_reach = pair.manifolds().iter().any(|m| !m.points.is_empty());
            if touching {
                self.collider[a] = true;
                self.collider[b] = true;
            }
            if touching || (in_reach && self.before[word] & mask != 0) {
                self.now[word] |= mask;
            }
        }
        self.now
            .iter()
            .zip(&self.before)
            .map(|(n, b)| (n & !b).count_ones())
            .sum()
    }

    fn touching(&self, c: ColliderHandle) -> bool {
        self.collider.get(index(c)).copied().unwrap_or(false)
    }
}

fn index(c: ColliderHandle) -> usize {
    c.into_raw_parts().0 as usize
}

struct Cable {
    /// The rope joint of a rope or elastic cable (none once broken, none for a chain).
    joint: Option<ImpulseJointHandle>,
    /// A chain cable's nodes (none once broken).
    chain: Option<Chain>,
    /// The chain's last step.
    chain_step: ChainStep,
    /// The attach points' velocities at the start of the last step (vehicle, load), from
    /// which the next step's end accelerations are estimated; `None` before the first.
    chain_end_velocity: Option<(Vector2<f64>, Vector2<f64>)>,
    length: f64,
    model: CableModel,
    breaking: Option<f64>,
    vehicle_attach: Vector,
    load_attach: Vector,
    /// Distance at which the rope joint engages (L, or backstop·L for elastic cables).
    joint_length: f64,
}

struct Body {
    handle: RigidBodyHandle,
    collider: ColliderHandle,
    mass: f64,
    inertia: f64,
    drag: Drag,
    added: AddedMass,
    /// Body-frame velocity relative to the water at the previous step (anisotropic added mass).
    prev_uv: Vector2<f64>,
}

impl Body {
    /// Drag, plus the anisotropic added mass when on, for state `s` in water moving at `water`:
    /// the world force and the torque. Remembers the relative velocity for the next step.
    fn hydro(&mut self, s: &BodyState, water: Vector2<f64>, dt: f64) -> (Vector2<f64>, f64) {
        let rel = s.velocity - water;
        let (mut f, mut n) = drag_force(&self.drag, s.heading, rel, s.yaw_rate);
        if self.added.anisotropic {
            let uv = to_body(s.heading, rel);
            let (fa, na) = added_mass_force(
                &self.added,
                s.heading,
                uv,
                (uv - self.prev_uv) / dt,
                s.yaw_rate,
            );
            self.prev_uv = uv;
            f += fa;
            n += na;
        }
        (f, n)
    }
}

/// A world simulated by Rapier (rapier2d-f64).
pub struct RapierPlant {
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: ImpulseJointSet,
    multibody: MultibodyJointSet,
    soft: SoftBodySet,
    ccd: CCDSolver,
    touches: Touches,
    /// Pairs that started touching during the last step.
    new_contacts: u32,
    load: Body,
    vehicles: Vec<Body>,
    cables: Vec<Cable>,
    water: CurrentField,
    dt: f64,
    state: PlantState,
    /// Per vehicle: external force other than the cable during the step, and velocity before.
    ext_force: Vec<Vector2<f64>>,
    v_before: Vec<Vector2<f64>>,
    spring: Vec<f64>,
    /// External forces (gusts), load first, world frame.
    external: Vec<Vector2<f64>>,
    profiling: bool,
    timings: PlantTimings,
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

        if w.tank.walls {
            let (hx, hy) = (w.tank.size[0] / 2.0, w.tank.size[1] / 2.0);
            let t = w.tank.wall_thickness;
            let walls = bodies.insert(RigidBodyBuilder::fixed());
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
                }
            };
        let l = &w.load;
        let load = make(
            &l.hull,
            m.load_start(),
            l.initial_velocity,
            l.drag,
            m.load_mass(),
            l.added_mass,
        );
        let vehicles: Vec<Body> = w
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                make(
                    &v.hull,
                    m.vehicle_start(i),
                    v.initial_velocity,
                    v.drag,
                    m.vehicle_mass(i),
                    v.added_mass,
                )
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
                    let chain = Chain::new(spec, v2(pv), v2(pl), sub);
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
                    chain_end_velocity: None,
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
        let touches = Touches::new(max_index);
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
            new_contacts: 0,
            load,
            vehicles,
            cables,
            water: CurrentField::new(&w.water.current, w.tank.size, w.simulation.seed),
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
            profiling: false,
            timings: PlantTimings::default(),
        };
        plant.read_bodies();
        let s = &plant.state;
        plant.load.prev_uv = to_body(
            s.load.heading,
            s.load.velocity - plant.water.velocity(s.load.position),
        );
        for (b, s) in plant.vehicles.iter_mut().zip(&s.vehicles) {
            b.prev_uv = to_body(s.heading, s.velocity - plant.water.velocity(s.position));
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

    fn body_state(&self, h: RigidBodyHandle) -> BodyState {
        let b = &self.bodies[h];
        BodyState {
            position: v2(b.translation()),
            heading: b.rotation().angle(),
            velocity: v2(b.linvel()),
            yaw_rate: b.angvel(),
        }
    }

    fn read_bodies(&mut self) {
        self.state.load = self.body_state(self.load.handle);
        for i in 0..self.vehicles.len() {
            self.state.vehicles[i] = self.body_state(self.vehicles[i].handle);
        }
    }

    /// World attach points (vehicle, load) and their distance.
    fn cable_points(&self, i: usize) -> (Vector2<f64>, Vector2<f64>, f64) {
        let c = &self.cables[i];
        let pv = v2(self.bodies[self.vehicles[i].handle]
            .position()
            .transform_point(c.vehicle_attach));
        let pl = v2(self.bodies[self.load.handle]
            .position()
            .transform_point(c.load_attach));
        (pv, pl, (pv - pl).norm())
    }

    /// World attach points (vehicle, load), their distance, and its rate of change.
    fn cable_geometry(&self, i: usize) -> (Vector2<f64>, Vector2<f64>, f64, f64) {
        let c = &self.cables[i];
        let vb = &self.bodies[self.vehicles[i].handle];
        let lb = &self.bodies[self.load.handle];
        let pv = vb.position().transform_point(c.vehicle_attach);
        let pl = lb.position().transform_point(c.load_attach);
        let (pv64, pl64) = (v2(pv), v2(pl));
        let r = pv64 - pl64;
        let d = r.norm();
        let rel = v2(vb.velocity_at_point(pv)) - v2(lb.velocity_at_point(pl));
        let ddot = if d > 0.0 { rel.dot(&r) / d } else { 0.0 };
        (pv64, pl64, d, ddot)
    }

    fn water(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.water.velocity(p)
    }

    fn in_contact(&self, c: ColliderHandle) -> bool {
        self.touches.touching(c)
    }

    /// Removes cable `i`'s rope joint or chain (an overload or a scheduled fault); idempotent.
    fn break_joint(&mut self, i: usize) {
        let c = &mut self.cables[i];
        c.chain = None;
        self.state.cable_nodes[i].clear();
        if let Some(jh) = c.joint.take() {
            self.joints.remove(jh, false);
        }
    }

    /// Node positions of chain cable `i` (vehicle end first), for the replay and tests.
    pub fn chain_nodes(&self, i: usize) -> Option<&[Vector2<f64>]> {
        self.cables.get(i)?.chain.as_ref().map(|c| c.nodes())
    }

    /// Number of rigid bodies and joints (for benchmarks and reports).
    pub fn counts(&self) -> (usize, usize) {
        (self.bodies.len(), self.joints.len())
    }
}

impl Plant for RapierPlant {
    fn state(&self) -> &PlantState {
        &self.state
    }

    fn step(&mut self, applied: &[Wrench]) -> Result<(), PlantFault> {
        let t0 = self.profiling.then(std::time::Instant::now);
        self.apply_forces(applied);
        let t1 = self.profiling.then(std::time::Instant::now);
        self.engine_step();
        let r = self.read_out();
        if let (Some(t0), Some(t1)) = (t0, t1) {
            self.timings.hydro += t1 - t0;
            self.timings.physics += t1.elapsed();
        }
        r
    }

    fn set_profiling(&mut self, on: bool) {
        self.profiling = on;
    }

    fn set_external_forces(&mut self, forces: &[Vector2<f64>]) {
        for (e, f) in self.external.iter_mut().zip(forces) {
            *e = *f;
        }
    }

    fn break_cable(&mut self, i: usize) {
        self.break_joint(i);
    }

    fn timings(&self) -> PlantTimings {
        self.timings
    }
}

impl RapierPlant {
    /// The bare-Rapier baseline of the benchmarks: the same bodies, joints and forces (drag,
    /// thrust, springs) stepped through the pipeline, with nothing read back.
    pub fn step_bare(&mut self, applied: &[Wrench]) {
        self.apply_forces(applied);
        self.engine_step();
        self.read_bodies(); // drag needs the velocities
    }

    fn apply_forces(&mut self, applied: &[Wrench]) {
        // forces: reset (Rapier keeps user forces across steps), then drag, thrust, springs
        let s = self.state.load;
        let water = self.water(s.position);
        let (f, n) = self.load.hydro(&s, water, self.dt);
        let lb = &mut self.bodies[self.load.handle];
        lb.reset_forces(false);
        lb.reset_torques(false);
        lb.add_force(gv(f + self.external[0]), false);
        lb.add_torque(n, false);
        for i in 0..self.vehicles.len() {
            // a vehicle without a command coasts
            let cmd = applied.get(i).copied().unwrap_or_default();
            let s = self.state.vehicles[i];
            let water = self.water(s.position);
            let (mut f, mut n) = self.vehicles[i].hydro(&s, water, self.dt);
            let (sn, cs) = s.heading.sin_cos();
            f += cmd.force * Vector2::new(cs, sn) + self.external[i + 1];
            n += cmd.torque;
            self.ext_force[i] = f;
            self.v_before[i] = s.velocity;
            let b = &mut self.bodies[self.vehicles[i].handle];
            b.reset_forces(false);
            b.reset_torques(false);
            b.add_force(gv(f), false);
            b.add_torque(n, false);
        }
        for i in 0..self.cables.len() {
            self.spring[i] = 0.0;
            if self.cables[i].chain.is_some() {
                self.step_chain(i);
                continue;
            }
            let c = &self.cables[i];
            if c.joint.is_none() {
                continue;
            }
            if let CableModel::Elastic {
                stiffness, damping, ..
            } = c.model
            {
                let (pv, pl, d, ddot) = self.cable_geometry(i);
                if d > c.length {
                    let t = (stiffness * (d - c.length) + damping * ddot).max(0.0);
                    let e = (pv - pl) / d;
                    self.spring[i] = t;
                    self.bodies[self.vehicles[i].handle].add_force_at_point(
                        gv(-t * e),
                        gv(pv),
                        false,
                    );
                    self.bodies[self.load.handle].add_force_at_point(gv(t * e), gv(pl), false);
                }
            }
        }
        // the field at t was used for this step's drag; move it to t + dt
        self.water.advance(self.dt);
    }

    /// Advances chain cable `i` over the coming step from the hulls' state now, and puts its
    /// mean end forces on the vehicle's hitch and the load's tow point (held over the step).
    fn step_chain(&mut self, i: usize) {
        let (pv, pl, _, _) = self.cable_geometry(i);
        let vb = &self.bodies[self.vehicles[i].handle];
        let lb = &self.bodies[self.load.handle];
        let vv = v2(vb.velocity_at_point(gv(pv)));
        let vl = v2(lb.velocity_at_point(gv(pl)));
        let water = &self.water;
        let c = &mut self.cables[i];
        let chain = c.chain.as_mut().expect("a chain");
        let dt = self.dt;
        let (av, al) = match c.chain_end_velocity {
            Some((pvv, pvl)) => ((vv - pvv) / dt, (vl - pvl) / dt),
            None => (Vector2::zeros(), Vector2::zeros()),
        };
        c.chain_end_velocity = Some((vv, vl));
        let veh = &self.vehicles[i];
        let ends = [
            ChainEnd {
                position: pv,
                velocity: vv,
                acceleration: av,
                mobility: mobility(veh.mass, veh.inertia, pv - v2(vb.translation())),
                force: c.chain_step.force_a,
            },
            ChainEnd {
                position: pl,
                velocity: vl,
                acceleration: al,
                mobility: mobility(self.load.mass, self.load.inertia, pl - v2(lb.translation())),
                force: c.chain_step.force_b,
            },
        ];
        let s = chain.step_coupled(&ends, dt, &|p| water.velocity(p));
        c.chain_step = s;
        self.bodies[self.vehicles[i].handle].add_force_at_point(gv(s.force_a), gv(pv), false);
        self.bodies[self.load.handle].add_force_at_point(gv(s.force_b), gv(pl), false);
    }

    fn engine_step(&mut self) {
        self.pipeline.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody,
            &mut self.soft,
            &mut self.ccd,
            &(),
            &(),
        );
        self.new_contacts = self.touches.update(&self.narrow_phase);
    }

    fn read_out(&mut self) -> Result<(), PlantFault> {
        let q = self.pipeline.quarantine();
        if !q.is_empty() {
            let what = q
                .bodies()
                .iter()
                .map(|h| {
                    if *h == self.load.handle {
                        "the load".to_string()
                    } else {
                        match self.vehicles.iter().position(|b| b.handle == *h) {
                            Some(i) => format!("vehicle {i}"),
                            None => "a body".to_string(),
                        }
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            return Err(PlantFault::Quarantine(what));
        }
        self.state.t += self.dt;
        self.state.new_contacts = self.new_contacts;
        self.read_bodies();
        if !self.state.load.is_finite() {
            return Err(PlantFault::NonFinite("the load".into()));
        }
        for (i, v) in self.state.vehicles.iter().enumerate() {
            if !v.is_finite() {
                return Err(PlantFault::NonFinite(format!("vehicle {i}")));
            }
        }

        let inv_dt = 1.0 / self.dt;
        for i in 0..self.cables.len() {
            let (pv, pl, d) = self.cable_points(i);
            let c = &self.cables[i];
            if let Some(chain) = &c.chain {
                let s = c.chain_step;
                let mut condition = if d < (1.0 - CHAIN_SLACK_TOLERANCE) * c.length {
                    CableCondition::Slack
                } else {
                    CableCondition::Taut
                };
                let bow = chain.bow_between(pv, pl);
                let nodes = chain.nodes();
                self.state.cable_nodes[i].copy_from_slice(&nodes[1..nodes.len() - 1]);
                if c.breaking.is_some_and(|b| s.max_tension > b) {
                    self.break_joint(i);
                    condition = CableCondition::Broken;
                }
                self.state.cables[i] = CableState {
                    length: d,
                    tension: s.tension_a,
                    condition,
                    from_impulse: false,
                    chain: Some(ChainReading {
                        load_tension: s.tension_b,
                        max_tension: s.max_tension,
                        bow,
                    }),
                };
                continue;
            }
            let Some(jh) = c.joint else {
                self.state.cables[i] = CableState {
                    length: d,
                    tension: 0.0,
                    condition: CableCondition::Broken,
                    from_impulse: false,
                    chain: None,
                };
                continue;
            };
            let imp = self
                .joints
                .get(jh)
                .expect("live joint")
                .data
                .limits(JointAxis::LinX)
                .map(|l| l.impulse)
                .unwrap_or(0.0);
            let was = self.state.cables[i].length;
            let engaged = (1.0 - 1e-6) * c.joint_length;
            let veh = &self.vehicles[i];
            let (tension, from_impulse) = if imp == 0.0 && d < engaged && was < engaged {
                // the rope never reached its limit during the step: it applied nothing
                (self.spring[i], false)
            } else if self.in_contact(veh.collider) {
                (
                    imp * self.params.num_solver_iterations as f64 * inv_dt + self.spring[i],
                    true,
                )
            } else {
                let e = (pv - pl) / d.max(1e-12);
                let f_cable =
                    veh.mass * (self.state.vehicles[i].velocity - self.v_before[i]) * inv_dt
                        - self.ext_force[i];
                ((-f_cable.dot(&e)).max(0.0), false)
            };
            let mut condition = if tension > TAUT_THRESHOLD {
                CableCondition::Taut
            } else {
                CableCondition::Slack
            };
            if c.breaking.is_some_and(|b| tension > b) {
                self.break_joint(i);
                condition = CableCondition::Broken;
            }
            self.state.cables[i] = CableState {
                length: d,
                tension: if condition == CableCondition::Slack {
                    0.0
                } else {
                    tension
                },
                condition,
                from_impulse,
                chain: None,
            };
        }
        Ok(())
    }
}

/// The mobility at a point `r` from the centre of a body of `mass` and `inertia`: the point's
/// acceleration per unit force there, 1/m + (r⊥ r⊥ᵀ)/I with r⊥ = (−r_y, r_x).
fn mobility(mass: f64, inertia: f64, r: Vector2<f64>) -> Matrix2<f64> {
    let rp = Vector2::new(-r.y, r.x);
    Matrix2::identity() / mass + rp * rp.transpose() / inertia
}
