//! The ideal plant: exactly the geometric model (taut inextensible cables meeting at one tow
//! point, each hitched on its vehicle's axis, perfect no-sway at the hull centres, the world's
//! surge and yaw drag, linear and quadratic), integrated in full coordinates with the
//! constraints' multipliers (`dae.rs`: the model notes' §3.3 system before its reduction, which
//! stays regular where a vehicle's axis is perpendicular to its cable) by RK4 at the world's dt
//! with the inputs held over the step, projected back onto the constraints after each step. A cable
//! whose multiplier (tension) goes negative is reported slack: the bilateral model no longer
//! holds there, and the run says so instead of carrying on silently. A uniform constant current
//! is exact (the model in the frame moving with the water); the world's initial velocities are
//! then through the water.

mod dae;

use nalgebra::{DVector, Vector2};
use thiserror::Error;

use crate::geometry::{TowModel, VehicleModel};
use crate::plant::Wrench;
use crate::plant::{
    BodyState, CableCondition, CableState, Environment, Plant, PlantFault, PlantState,
};
use crate::world::Model;

/// Why a world cannot be run on the ideal plant.
#[derive(Debug, Error, PartialEq)]
#[error("the ideal plant cannot represent this world: {0}")]
pub struct IdealError(pub String);

/// The geometric model of a world as the ideal plant (and the geometric controller) sees it.
pub fn tow_model(m: &Model) -> Result<TowModel, IdealError> {
    let w = m.world();
    if w.wind.is_some() {
        return Err(IdealError(
            "wind ([wind]) acts outside the reduced model".into(),
        ));
    }
    if !w.obstacles.is_empty() {
        return Err(IdealError(
            "obstacles ([[obstacles]]) are outside the reduced model (it has no contacts)".into(),
        ));
    }
    if w.water.waves.is_some() {
        return Err(IdealError(
            "waves ([water.waves]) act outside the reduced model".into(),
        ));
    }
    if !w.disturbances.is_none() {
        return Err(IdealError(
            "gusts ([disturbances]) act outside the reduced model".into(),
        ));
    }
    if w.faults
        .iter()
        .any(|f| matches!(f, crate::world::Fault::CableBreak { .. }))
    {
        return Err(IdealError(
            "its cables cannot break (a cable_break fault)".into(),
        ));
    }
    if !matches!(
        w.water.current,
        crate::world::Current::None | crate::world::Current::Uniform { .. }
    ) {
        return Err(IdealError(
            "its water moves as one body: only a uniform, constant current (water.current kind = \"uniform\") is exact in it".into(),
        ));
    }
    if let Some(i) = w
        .vehicles
        .iter()
        .position(|v| !matches!(v.cable.model, crate::world::CableModel::Rope))
    {
        let kind = match w.vehicles[i].cable.model {
            crate::world::CableModel::Chain { .. } => "a chain (mass, stretch and drag)",
            _ => "elastic",
        };
        return Err(IdealError(format!(
            "its cables are massless and inextensible: vehicles[{i}].cable is {kind}, which \
             would be ignored"
        )));
    }
    if w.load.added_mass.anisotropic || w.vehicles.iter().any(|v| v.added_mass.anisotropic) {
        return Err(IdealError(
            "anisotropic added mass needs sway, which the reduced model does not have".into(),
        ));
    }
    let tp = w.load.tow_point;
    if tp[1] != 0.0 {
        return Err(IdealError(format!(
            "the tow point must lie on the load's axis (load.tow_point[1] = {})",
            tp[1]
        )));
    }
    for (i, v) in w.vehicles.iter().enumerate() {
        if v.cable.vehicle_attach[1] != 0.0 {
            return Err(IdealError(format!(
                "the hitch must lie on the vehicle's axis (vehicles[{i}].cable.vehicle_attach[1] = {})",
                v.cable.vehicle_attach[1]
            )));
        }
        if v.cable.load_point(&w.load) != tp {
            return Err(IdealError(format!(
                "every cable must attach at the load's tow point (vehicles[{i}].cable.load_attach differs)"
            )));
        }
    }
    let load = m.load_mass();
    Ok(TowModel {
        load_mass: load.mass,
        load_inertia: load.inertia,
        load_drag_v: w.load.drag.xu,
        load_drag_w: w.load.drag.nr,
        load_drag_vv: w.load.drag.xuu,
        load_drag_ww: w.load.drag.nrr,
        tow_offset: tp[0],
        vehicles: w
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| VehicleModel {
                mass: m.vehicle_mass(i).mass,
                inertia: m.vehicle_mass(i).inertia,
                drag_v: v.drag.xu,
                drag_w: v.drag.nr,
                drag_vv: v.drag.xuu,
                drag_ww: v.drag.nrr,
                cable_length: v.cable.length,
                hitch: v.cable.vehicle_attach[0],
            })
            .collect(),
    })
}

/// The reduced-ODE plant. With a uniform constant current it integrates the model in the frame
/// moving with the water (drag and keel act on the velocity through the water, so the physics
/// there is the still-water model exactly) and publishes positions and velocities over ground.
pub struct IdealPlant {
    model: TowModel,
    /// The uniform current (m/s); zero in still water.
    current: Vector2<f64>,
    q: DVector<f64>,
    /// q̇, the chart velocities.
    qd: DVector<f64>,
    /// ν = (v, ω, ω_i) of q̇ (published for tests and oracles).
    nu: DVector<f64>,
    dt: f64,
    state: PlantState,
    inputs: Vec<(f64, f64)>,
    tensions: Vec<f64>,
    dae: dae::Dae,
}

impl IdealPlant {
    /// The ideal plant of model `m` at its start poses; refuses a world the reduced model cannot
    /// represent (gusts, cable breaks, a non-uniform current, non-rope cables, ...).
    pub fn new(m: &Model) -> Result<Self, IdealError> {
        let w = m.world();
        let model = tow_model(m)?;
        let n = model.n();
        let lp = m.load_start();
        let mut q = DVector::zeros(model.dim_q());
        q[0] = lp.x;
        q[1] = lp.y;
        q[2] = lp.heading;
        let mut nu = DVector::zeros(model.dim_nu());
        let [u0, v0, r0] = w.load.initial_velocity;
        if v0 != 0.0 {
            return Err(IdealError(
                "the load cannot start with sway velocity (no-sway)".into(),
            ));
        }
        nu[0] = u0;
        nu[1] = r0;
        for (i, v) in w.vehicles.iter().enumerate() {
            let vp = m.vehicle_start(i);
            // the chart holds the hull centre (the no-sway point); the hitch is on the model
            q[3 + 3 * i] = vp.x;
            q[4 + 3 * i] = vp.y;
            q[5 + 3 * i] = vp.heading;
            nu[2 + i] = v.initial_velocity[2];
        }
        let c = model.constraints(&q);
        for (i, v) in w.vehicles.iter().enumerate() {
            let l = v.cable.length;
            if c[i].abs() > 1e-9 * l * l {
                return Err(IdealError(format!(
                    "vehicles[{i}] must start with a taut cable (attach points {:.4} m apart, length {l} m)",
                    (c[i] + l * l).max(0.0).sqrt()
                )));
            }
        }
        let current = match w.water.current {
            crate::world::Current::Uniform { velocity } => Vector2::from(velocity),
            _ => Vector2::zeros(),
        };
        let mut p = IdealPlant {
            current,
            dt: w.simulation.dt,
            state: PlantState {
                vehicles: vec![BodyState::default(); n],
                cables: vec![CableState::default(); n],
                cable_nodes: vec![Vec::new(); n],
                ..Default::default()
            },
            inputs: vec![(0.0, 0.0); n],
            tensions: vec![0.0; n],
            dae: dae::Dae::new(&model),
            qd: model.qdot(&q, &nu),
            model,
            q,
            nu,
        };
        if let Some(i) = (0..n).find(|&i| {
            let t = p.model.cable_terms(&p.q, &p.nu, i);
            !t.v_i.is_finite() || t.b.abs() < 1e-9 * t.len
        }) {
            return Err(IdealError(format!(
                "vehicles[{i}] starts with its axis perpendicular to its cable: its surge speed \
                 is not set by the start velocities"
            )));
        }
        if !p.dae.project(&p.model, &mut p.q, &mut p.qd) {
            return Err(IdealError(
                "its constraints are degenerate at the start".into(),
            ));
        }
        p.publish();
        // the cables were checked taut above; with no input yet their tension is zero
        for c in &mut p.state.cables {
            c.condition = CableCondition::Taut;
        }
        Ok(p)
    }

    /// The chart coordinates q and generalized velocities ν = (v, ω, ω_i) (for tests and
    /// oracles).
    pub fn coordinates(&self) -> (&DVector<f64>, &DVector<f64>) {
        (&self.q, &self.nu)
    }

    /// The chart velocities q̇.
    pub fn velocities(&self) -> &DVector<f64> {
        &self.qd
    }

    /// The reduced towing model the plant integrates.
    pub fn model(&self) -> &TowModel {
        &self.model
    }

    fn publish(&mut self) {
        let m = &self.model;
        let (q, qd) = (&self.q, &self.qd);
        let th = q[2];
        // the water frame's origin is the ground's at t = 0
        let (drift, c) = (self.current * self.state.t, self.current);
        self.nu[0] = crate::geometry::u(th).dot(&Vector2::new(qd[0], qd[1]));
        self.nu[1] = qd[2];
        self.state.load = BodyState {
            position: Vector2::new(q[0], q[1]) + drift,
            heading: th,
            velocity: Vector2::new(qd[0], qd[1]) + c,
            yaw_rate: qd[2],
        };
        // the tensions at the new state under the held inputs (NaN if the KKT system is
        // singular: the step reports it)
        if !self
            .dae
            .tensions_at(m, q, qd, &self.inputs, &mut self.tensions)
        {
            self.tensions.fill(f64::NAN);
        }
        let pa = m.attach_point(q);
        for i in 0..m.n() {
            let (pi, thi) = TowModel::vehicle_pose(q, i);
            let k = 3 + 3 * i;
            self.nu[2 + i] = qd[k + 2];
            self.state.vehicles[i] = BodyState {
                position: pi + drift,
                heading: thi,
                velocity: Vector2::new(qd[k], qd[k + 1]) + c,
                yaw_rate: qd[k + 2],
            };
            let tension = self.tensions[i];
            self.state.cables[i] = CableState {
                length: (m.hitch_point(q, i) - pa).norm(),
                tension: tension.max(0.0),
                condition: if tension > crate::plant::TAUT_THRESHOLD {
                    CableCondition::Taut
                } else {
                    CableCondition::Slack
                },
                from_impulse: false,
                chain: None,
            };
        }
    }
}

impl Plant for IdealPlant {
    fn state(&self) -> &PlantState {
        &self.state
    }

    fn environment(&self) -> Environment {
        // its worlds have no waves or wind (refused), at most a uniform current
        Environment {
            water: self.current,
            ..Environment::default()
        }
    }

    fn step(&mut self, applied: &[Wrench]) -> Result<(), PlantFault> {
        for (inp, w) in self.inputs.iter_mut().zip(applied) {
            *inp = (w.force, w.torque);
        }
        let h = self.dt;
        let ok = self
            .dae
            .step(&self.model, &mut self.q, &mut self.qd, &self.inputs, h);
        if !ok || self.q.iter().chain(self.qd.iter()).any(|x| !x.is_finite()) {
            return Err(PlantFault::NonFinite(
                "the constrained model's state (its constraints lost rank)".into(),
            ));
        }
        self.state.t += h;
        self.publish();
        Ok(())
    }
}
