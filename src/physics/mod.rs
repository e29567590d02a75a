//! The Rapier plant, and the only module that imports rapier. It builds bodies, colliders, walls
//! and rope joints from a validated world; every step it re-applies drag (relative to the
//! current), the wind on each body's windage, thrust and elastic cable forces (Rapier keeps user
//! forces, so they are reset first), external forces (gusts) and the anisotropic added mass
//! when enabled, steps, and
//! reads each cable's length, mean tension and condition. A cable breaks when its tension
//! exceeds the breaking load, or when a scheduled fault says so.
//!
//! Tension is read from each vehicle's momentum balance, T = −(m(v⁺−v⁻)/dt − F_ext)·ê, which
//! stays right during snaps (the solver's last-substep impulse does not); while a vehicle
//! touches something the balance includes the contact, so the rope impulse is used instead.
//!
//! Rapier is imported here and in this module's own files only. This file owns the plant's data
//! (its bodies, cables and Rapier sets), what it reads back of a body and a cable, and the
//! [`Plant`] interface; building the plant from a model is in `build`, the forces and the engine
//! step in `step`, the cables' tension and condition after a step in `readout`, and which
//! colliders touch in `touches`.

mod build;
mod readout;
mod step;
mod touches;

use nalgebra::Vector2;
use rapier2d_f64::prelude::*;

use crate::chain::{Chain, ChainStep};
use crate::hydro::{added_mass_force, drag_force, to_body};
use crate::plant::Wrench;
use crate::plant::{BodyState, Environment, Plant, PlantFault, PlantState, PlantTimings};
use crate::water::CurrentField;
use crate::waves::{HullDrift, WaveField};
use crate::wind::{wind_force, WindField};
use crate::world::{AddedMass, CableModel, Drag, ResolvedWindage};
use touches::Touches;

pub use crate::plant::TAUT_THRESHOLD;

fn v2(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

fn gv(v: Vector2<f64>) -> Vector {
    Vector::new(v.x, v.y)
}

struct Cable {
    /// The rope joint of a rope or elastic cable (none once broken, none for a chain).
    joint: Option<ImpulseJointHandle>,
    /// A chain cable's nodes (none once broken).
    chain: Option<Chain>,
    /// The chain's last step.
    chain_step: ChainStep,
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
    /// What the wind acts on.
    windage: ResolvedWindage,
    /// What the waves' drift acts on (with waves only).
    drift: Option<HullDrift>,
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

    /// The wind's force and moment on the body in state `s` (none without wind).
    fn wind(&self, s: &BodyState, wind: Option<(Vector2<f64>, f64)>) -> (Vector2<f64>, f64) {
        match wind {
            Some((w, rho)) => wind_force(&self.windage, rho, s.heading, s.velocity, w),
            None => (Vector2::zeros(), 0.0),
        }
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
    /// Pairs that started touching during the last step: all, and those with an obstacle.
    new_contacts: (u32, u32),
    load: Body,
    vehicles: Vec<Body>,
    cables: Vec<Cable>,
    water: CurrentField,
    /// The wind, when the world has one.
    wind: Option<WindField>,
    /// The waves, when the world has them.
    waves: Option<WaveField>,
    dt: f64,
    state: PlantState,
    /// Per vehicle: external force other than the cable during the step, and velocity before.
    ext_force: Vec<Vector2<f64>>,
    v_before: Vec<Vector2<f64>>,
    spring: Vec<f64>,
    /// External forces (gusts), load first, world frame.
    external: Vec<Vector2<f64>>,
    /// The chains' pull on the load not yet replaced this step (force, torque about its
    /// centre), while the chains are stepped one after the other.
    load_pending: (Vector2<f64>, f64),
    profiling: bool,
    timings: PlantTimings,
}

impl RapierPlant {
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

    /// The water's velocity at `p` now: the current plus the waves' orbital velocity.
    fn water(&self, p: Vector2<f64>) -> Vector2<f64> {
        let v = self.water.velocity(p);
        match &self.waves {
            Some(w) => v + w.velocity(p, self.state.t),
            None => v,
        }
    }

    /// The waves on body `b` in state `s` now: the orbital velocity at its centre, and the
    /// force of the flow's acceleration on its displaced and added mass (Froude–Krylov and
    /// the mean added mass, the body's folded mass times ∂u/∂t) plus the slow drift. Zero
    /// without waves.
    fn waves_on(&self, b: &Body, s: &BodyState) -> (Vector2<f64>, Vector2<f64>) {
        match (&self.waves, &b.drift) {
            (Some(w), Some(d)) => {
                let (at, drift) = w.at_hull(s.position, self.state.t, s.heading, d);
                (at.velocity, b.mass * at.acceleration + drift)
            }
            _ => (Vector2::zeros(), Vector2::zeros()),
        }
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

    /// How far chain cable `i`'s end nodes are from the hulls' attach points now (vehicle end,
    /// load end; m): after a step, the gap between the path the chain moved its ends on and the
    /// path the bodies took, which the next step closes by moving the ends onto the bodies.
    pub fn chain_end_gap(&self, i: usize) -> Option<(f64, f64)> {
        let nodes = self.chain_nodes(i)?;
        let (pv, pl, _) = self.cable_points(i);
        Some(((nodes[0] - pv).norm(), (nodes[nodes.len() - 1] - pl).norm()))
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

    fn environment(&self) -> Environment {
        let (p, t) = (self.state.load.position, self.state.t);
        let sea = self.waves.as_ref().map(|w| w.at(p, t)).unwrap_or_default();
        Environment {
            water: self.water.velocity(p) + sea.velocity,
            elevation: sea.elevation,
            wind: self
                .wind
                .as_ref()
                .map_or(Vector2::zeros(), |w| w.velocity(t)),
        }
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
