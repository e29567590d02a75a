//! One step of the Rapier plant: the forces put on the bodies (drag relative to the current
//! and the waves' orbital flow, the waves' inertia and drift forces, the wind, thrust, elastic cables, gusts, the anisotropic added mass, a chain cable's end forces), then
//! the engine step and the touches it leaves.

use nalgebra::{Matrix2, Vector2};
use rapier2d_f64::prelude::*;

use super::{gv, v2, RapierPlant};
use crate::chain::ChainEnd;
use crate::plant::Wrench;
use crate::world::CableModel;

impl RapierPlant {
    /// The bare-Rapier baseline of the benchmarks: the same bodies, joints and forces (drag,
    /// thrust, springs) stepped through the pipeline, with nothing read back.
    pub fn step_bare(&mut self, applied: &[Wrench]) {
        self.apply_forces(applied);
        self.engine_step();
        self.read_bodies(); // drag needs the velocities
    }

    pub(super) fn apply_forces(&mut self, applied: &[Wrench]) {
        // forces: reset (Rapier keeps user forces across steps), then drag, thrust, springs
        // the wind now (the same at every body: the field is uniform)
        let t = self.state.t;
        let wind = self.wind.as_ref().map(|w| (w.velocity(t), w.density()));
        let s = self.state.load;
        let (orbital, fwave) = self.waves_on(&self.load, &s);
        let water = self.water.velocity(s.position) + orbital;
        let (mut f, mut n) = self.load.hydro(&s, water, self.dt);
        let (fw, nw) = self.load.wind(&s, wind);
        f += fw + fwave;
        n += nw;
        let lb = &mut self.bodies[self.load.handle];
        lb.reset_forces(false);
        lb.reset_torques(false);
        lb.add_force(gv(f + self.external[0]), false);
        lb.add_torque(n, false);
        for i in 0..self.vehicles.len() {
            // a vehicle without a command coasts
            let cmd = applied.get(i).copied().unwrap_or_default();
            let s = self.state.vehicles[i];
            let (orbital, fwave) = self.waves_on(&self.vehicles[i], &s);
            let water = self.water.velocity(s.position) + orbital;
            let (mut f, mut n) = self.vehicles[i].hydro(&s, water, self.dt);
            let (fw, nw) = self.vehicles[i].wind(&s, wind);
            f += fw + fwave;
            n += nw;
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
        // the chains' last pull on the load, which its end's acceleration counts until each
        // chain is stepped again (their torques taken about the load's centre now)
        let centre = v2(self.bodies[self.load.handle].translation());
        self.load_pending = (Vector2::zeros(), 0.0);
        for i in 0..self.cables.len() {
            if self.cables[i].chain.is_some() {
                let (_, pl, _) = self.cable_points(i);
                let f = self.cables[i].chain_step.force_b;
                self.load_pending.0 += f;
                self.load_pending.1 += cross(pl - centre, f);
            }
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
    /// Each end moves as its body will: under the forces already on the body this step (the
    /// chains stepped before this one included; those after it at their last pull), plus the
    /// body's mobility times this chain's pull, on the path of Rapier's sub-steps. So the
    /// first step moves the ends with the bodies, and a held tow's end nodes finish each step
    /// on the attach points (`RapierPlant::chain_end_gap`).
    fn step_chain(&mut self, i: usize) {
        let (pv, pl, _, _) = self.cable_geometry(i);
        let vb = &self.bodies[self.vehicles[i].handle];
        let lb = &self.bodies[self.load.handle];
        let vv = v2(vb.velocity_at_point(gv(pv)));
        let vl = v2(lb.velocity_at_point(gv(pl)));
        let (rv, rl) = (pv - v2(vb.translation()), pl - v2(lb.translation()));
        // this chain's last pull on the load leaves the pending sum: it is this step's unknown
        let last_b = self.cables[i].chain_step.force_b;
        self.load_pending.0 -= last_b;
        self.load_pending.1 -= cross(rl, last_b);
        let veh = &self.vehicles[i];
        let n = self.params.num_solver_iterations;
        let a_vehicle = point_acceleration(
            (v2(vb.user_force()), vb.user_torque()),
            vb.angvel(),
            (veh.mass, veh.inertia),
            rv,
            n,
        );
        let a_load = point_acceleration(
            (
                v2(lb.user_force()) + self.load_pending.0,
                lb.user_torque() + self.load_pending.1,
            ),
            lb.angvel(),
            (self.load.mass, self.load.inertia),
            rl,
            n,
        );
        let ends = [
            ChainEnd {
                position: pv,
                velocity: vv,
                acceleration: a_vehicle,
                mobility: mobility(veh.mass, veh.inertia, rv),
                force: Vector2::zeros(),
            },
            ChainEnd {
                position: pl,
                velocity: vl,
                acceleration: a_load,
                mobility: mobility(self.load.mass, self.load.inertia, rl),
                force: Vector2::zeros(),
            },
        ];
        let (water, waves, t) = (&self.water, self.waves.as_ref(), self.state.t);
        let dt = self.dt;
        let c = &mut self.cables[i];
        let chain = c.chain.as_mut().expect("a chain");
        // each segment in the water at its place: the current, and the waves' orbital flow
        // with its acceleration
        if let Some(w) = waves {
            chain.set_flow(&|p| {
                let (u, a) = w.flow(p, t);
                (water.velocity(p) + u, a)
            });
        }
        let s = chain.step_coupled(&ends, dt, &|p| water.velocity(p));
        c.chain_step = s;
        self.bodies[self.vehicles[i].handle].add_force_at_point(gv(s.force_a), gv(pv), false);
        self.bodies[self.load.handle].add_force_at_point(gv(s.force_b), gv(pl), false);
    }

    pub(super) fn engine_step(&mut self) {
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
}

/// z-component of a × b.
fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The acceleration of a body's point at `r` from its centre under a force `f` at the centre
/// and a torque `tau`, turning at `omega`, as the chain's end path takes it (see
/// `Chain::with_body_substeps`): f/m + (τ/I)·r⊥ − ω²·r·n/(n + 1) for `n` solver sub-steps. The
/// forces' part moves the point by a·dt²·(n + 1)/(2n), as the sub-steps integrate it; the
/// turn's part is the rotation's own geometry, ½·ω²·r·dt² whatever the sub-steps, so it is
/// scaled to land there (measured on a body turning at 0.7 rad/s: the point's end-of-step
/// position then within 4.3e-9 m of Rapier's, 3.3e-7 m with the turn's part unscaled).
fn point_acceleration(
    (f, tau): (Vector2<f64>, f64),
    omega: f64,
    (mass, inertia): (f64, f64),
    r: Vector2<f64>,
    n: usize,
) -> Vector2<f64> {
    let turn = n as f64 / (n as f64 + 1.0);
    f / mass + (tau / inertia) * Vector2::new(-r.y, r.x) - (turn * omega * omega) * r
}

/// The mobility at a point `r` from the centre of a body of `mass` and `inertia`: the point's
/// acceleration per unit force there, 1/m + (r⊥ r⊥ᵀ)/I with r⊥ = (−r_y, r_x).
fn mobility(mass: f64, inertia: f64, r: Vector2<f64>) -> Matrix2<f64> {
    let rp = Vector2::new(-r.y, r.x);
    Matrix2::identity() / mass + rp * rp.transpose() / inertia
}
