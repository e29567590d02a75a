//! The ideal plant: exactly the geometric model (taut inextensible cables meeting at one tow
//! point, each hitched on its vehicle's axis, perfect no-sway at the hull centres, the world's
//! surge and yaw drag, linear and quadratic), the reduced ODE of the model
//! notes §3.3 integrated by RK4 at the world's dt with the inputs held over the step. A cable
//! whose multiplier (tension) goes negative is reported slack: the bilateral model no longer
//! holds there, and the run says so instead of carrying on silently. A uniform constant current
//! is exact (the model in the frame moving with the water); the world's initial velocities are
//! then through the water.

use nalgebra::{DVector, Vector2};
use thiserror::Error;

use crate::geometry::{TowModel, VehicleModel};
use crate::plant::Wrench;
use crate::plant::{BodyState, CableCondition, CableState, Plant, PlantFault, PlantState};
use crate::world::Model;

/// Why a world cannot be run on the ideal plant.
#[derive(Debug, Error, PartialEq)]
#[error("the ideal plant cannot represent this world: {0}")]
pub struct IdealError(pub String);

/// The geometric model of a world as the ideal plant (and the geometric controller) sees it.
pub fn tow_model(m: &Model) -> Result<TowModel, IdealError> {
    let w = m.world();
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
    nu: DVector<f64>,
    dt: f64,
    state: PlantState,
    inputs: Vec<(f64, f64)>,
    tensions: Vec<f64>,
    // RK4 workspace (no allocation per step)
    k_q: [DVector<f64>; 4],
    k_nu: [DVector<f64>; 4],
    q_tmp: DVector<f64>,
    nu_tmp: DVector<f64>,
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
        let dq = model.dim_q();
        let dn = model.dim_nu();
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
            k_q: std::array::from_fn(|_| DVector::zeros(dq)),
            k_nu: std::array::from_fn(|_| DVector::zeros(dn)),
            q_tmp: DVector::zeros(dq),
            nu_tmp: DVector::zeros(dn),
            model,
            q,
            nu,
        };
        p.publish();
        // the cables were checked taut above; with no input yet their tension is zero
        for c in &mut p.state.cables {
            c.condition = CableCondition::Taut;
        }
        Ok(p)
    }

    /// The chart coordinates q and generalized velocities ν (for tests and oracles).
    pub fn coordinates(&self) -> (&DVector<f64>, &DVector<f64>) {
        (&self.q, &self.nu)
    }

    /// The reduced towing model the plant integrates.
    pub fn model(&self) -> &TowModel {
        &self.model
    }

    fn publish(&mut self) {
        let m = &self.model;
        let (q, nu) = (&self.q, &self.nu);
        let th = q[2];
        // the water frame's origin is the ground's at t = 0
        let (drift, c) = (self.current * self.state.t, self.current);
        self.state.load = BodyState {
            position: Vector2::new(q[0], q[1]) + drift,
            heading: th,
            velocity: nu[0] * crate::geometry::u(th) + c,
            yaw_rate: nu[1],
        };
        m.reduced_dynamics(q, nu, &self.inputs, &mut self.nu_tmp, &mut self.tensions);
        for i in 0..m.n() {
            let t = m.cable_terms(q, nu, i);
            let (pi, thi) = TowModel::vehicle_pose(q, i);
            self.state.vehicles[i] = BodyState {
                position: pi + drift,
                heading: thi,
                velocity: t.v_i * crate::geometry::u(thi) + c,
                yaw_rate: nu[2 + i],
            };
            let tension = self.tensions[i];
            self.state.cables[i] = CableState {
                length: t.len,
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

    fn deriv(&mut self, stage: usize) {
        let m = &self.model;
        m.qdot_into(&self.q_tmp, &self.nu_tmp, &mut self.k_q[stage]);
        let mut nd = std::mem::take(&mut self.k_nu[stage]);
        m.reduced_dynamics(
            &self.q_tmp,
            &self.nu_tmp,
            &self.inputs,
            &mut nd,
            &mut self.tensions,
        );
        self.k_nu[stage] = nd;
    }
}

impl Plant for IdealPlant {
    fn state(&self) -> &PlantState {
        &self.state
    }

    fn step(&mut self, applied: &[Wrench]) -> Result<(), PlantFault> {
        for (inp, w) in self.inputs.iter_mut().zip(applied) {
            *inp = (w.force, w.torque);
        }
        let h = self.dt;
        self.q_tmp.copy_from(&self.q);
        self.nu_tmp.copy_from(&self.nu);
        self.deriv(0);
        for (stage, frac) in [(1usize, 0.5), (2, 0.5), (3, 1.0)] {
            self.q_tmp.copy_from(&self.q);
            self.q_tmp.axpy(frac * h, &self.k_q[stage - 1], 1.0);
            self.nu_tmp.copy_from(&self.nu);
            self.nu_tmp.axpy(frac * h, &self.k_nu[stage - 1], 1.0);
            self.deriv(stage);
        }
        for s in 0..4 {
            let wgt = h / 6.0 * if s == 1 || s == 2 { 2.0 } else { 1.0 };
            self.q.axpy(wgt, &self.k_q[s], 1.0);
            self.nu.axpy(wgt, &self.k_nu[s], 1.0);
        }
        if self.q.iter().chain(self.nu.iter()).any(|x| !x.is_finite()) {
            return Err(PlantFault::NonFinite(
                "the reduced model's state (a vehicle nearly perpendicular to its cable?)".into(),
            ));
        }
        self.state.t += h;
        self.publish();
        Ok(())
    }
}
