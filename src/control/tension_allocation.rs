//! `tension_allocation`: the cable-driven-parallel-robot way (Pott, "Cable-Driven Parallel
//! Robots", Springer 2018; Gosselin's wrench-feasible force distribution). A PD with feedforward
//! on the load gives the force it needs along its axis and, through the tow point, the torque
//! that turns it toward the path (F·n = τ/d); a small QP (`allocation`) distributes that force
//! into cable tensions T_i ≥ T_min along the nominal cable directions; each vehicle steers to the
//! point that puts its cable in that direction (position feedback across the cable only) and
//! thrusts to hold its tension along it.

use nalgebra::{Matrix2, Vector2};
use serde::Deserialize;

use super::scale::{carried, check_box, Carried, Scales, Stated};

use super::allocation::{distribute, AllocStatus};
use super::geometric::heading_torque;
use super::{
    after_reset, check_positive, formation_angles, wrap_angle, Command, ControlError, Controller,
    Diagnostics, Observation, PlantInfo,
};
use super::{rot, HeldMeasurements};
use crate::geometry::{n, u};

/// Parameters of `tension_allocation` (`[controller.params.tension_allocation]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Load position loop (1/s², 1/s).
    pub kp: f64,
    /// Derivative gain of the load position loop (1/s).
    pub kd: f64,
    /// Load heading loop (1/s², 1/s) and the look-ahead gain turning lateral error into heading (1/m).
    pub k_theta: f64,
    /// Derivative gain of the load heading loop (1/s).
    pub k_omega: f64,
    /// Look-ahead gain turning the load's lateral error into a heading correction (1/m); 0 for
    /// none.
    pub k_lateral: f64,
    /// Vehicle station-keeping loop natural frequency (rad/s) and damping.
    pub omega_n: f64,
    /// Damping ratio of the vehicle station-keeping loop.
    pub zeta: f64,
    /// Natural frequency of each vehicle's heading loop (rad/s).
    pub heading_omega_n: f64,
    /// Damping ratio of each vehicle's heading loop.
    pub heading_zeta: f64,
    /// Lower bound of the allocated cable tensions (N).
    pub t_min: f64,
    /// Upper bound of the allocated cable tensions (N).
    pub t_max: f64,
    /// Nominal cable angles in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`crate::control::scale`). Not a table key.
    #[serde(skip)]
    pub stated: Stated,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            kp: 0.5,
            kd: 1.5,
            k_theta: 9.0,
            k_omega: 6.0,
            k_lateral: 5.0,
            omega_n: 1.5,
            zeta: 1.0,
            heading_omega_n: 4.0,
            heading_zeta: 1.0,
            t_min: 2e-4,
            t_max: 0.05,
            cable_angles: None,
            stated: Stated::All,
        }
    }
}

carried!(Params {
    kp: Rate2,
    kd: Rate,
    k_theta: Rate2,
    k_omega: Rate,
    k_lateral: PerLength,
    omega_n: Rate,
    heading_omega_n: YawRate,
    t_min: Force,
    t_max: Force,
});

/// The `tension_allocation` controller: a PD on the load, a QP distributing its force into cable
/// tensions, each vehicle holding its cable's direction and tension.
pub struct TensionAllocation {
    /// The parameters as built; `p`, those of the run (carried to the world at reset).
    given: Params,
    p: Params,
    plant: Option<PlantInfo>,
    phi_star: Vec<f64>,
    rho: Vec<Vector2<f64>>,
    tensions: Vec<f64>,
    names: Vec<String>,
    held: HeldMeasurements,
}

impl TensionAllocation {
    /// The allocation's guard and the planned tensions (zero before the first plan).
    fn report(&self, status: AllocStatus, diag: &mut Diagnostics) {
        diag.set(
            "flag_infeasible",
            (status == AllocStatus::Soft) as u8 as f64,
        );
        for i in 0..self.tensions.len() {
            diag.set(&self.names[i], self.tensions[i]);
        }
    }

    /// The controller with parameters `p`; refuses gains and limits out of range.
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        check_positive(&[
            ("kp", p.kp),
            ("kd", p.kd),
            ("k_theta", p.k_theta),
            ("k_omega", p.k_omega),
            ("omega_n", p.omega_n),
            ("zeta", p.zeta),
            ("heading_omega_n", p.heading_omega_n),
            ("heading_zeta", p.heading_zeta),
            ("t_max", p.t_max),
        ])?;
        if !p.k_lateral.is_finite() || p.k_lateral < 0.0 {
            return Err(format!("k_lateral must be ≥ 0 (got {})", p.k_lateral).into());
        }
        if !p.t_min.is_finite() || p.t_min < 0.0 || p.t_min > p.t_max {
            return Err(format!("t_min must be in [0, t_max] (got {})", p.t_min).into());
        }
        Ok(TensionAllocation {
            given: p.clone(),
            p,
            plant: None,
            phi_star: Vec::new(),
            rho: Vec::new(),
            tensions: Vec::new(),
            names: Vec::new(),
            held: HeldMeasurements::default(),
        })
    }
}

impl Controller for TensionAllocation {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        self.p = self
            .given
            .carried(Scales::of(plant))
            .map_err(ControlError)?;
        check_box(self.p.t_min, self.p.t_max)?;
        let nv = plant.vehicles.len();
        self.phi_star = formation_angles(&self.p.cable_angles, nv)?;
        self.rho = vec![Vector2::zeros(); nv];
        self.tensions = vec![0.0; nv];
        self.names = (0..nv).map(|i| format!("T{i}_plan")).collect();
        self.held = HeldMeasurements::new(nv);
        self.plant = Some(plant.clone());
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let plant = after_reset(&self.plant)?;
        let p = &self.p;
        let Some(load) = self.held.load_or_idle(obs, cmd) else {
            // every diagnostic at every tick: the log's columns are the first tick's names
            self.report(AllocStatus::Exact, diag);
            return Ok(());
        };
        let r = &obs.reference;
        let th = load.heading;
        let (uu, nn) = (u(th), n(th));
        let v = load.velocity.dot(&uu);
        let w = load.yaw_rate;
        let lb = &plant.load;
        // surge: PD + feedforward of the reference acceleration and the load's drag
        let acc = r.acceleration
            + p.kd * (r.velocity - load.velocity)
            + p.kp * (r.position - load.position);
        let f_u = lb.mass * acc.dot(&uu) + lb.drag.xu * v + lb.drag.xuu * v.abs() * v;
        // heading: toward the path, with a look-ahead on the lateral error
        let e_lat = (r.position - load.position).dot(&n(r.heading));
        let th_d = r.heading + (p.k_lateral * e_lat).atan();
        let tau = lb.inertia
            * (r.turn_accel + p.k_omega * (r.turn_rate - w) + p.k_theta * wrap_angle(th_d - th))
            + lb.drag.nr * w;
        let d = plant
            .vehicles
            .first()
            .map(|v| v.load_attach.x)
            .unwrap_or(0.0);
        let f_n = if d.abs() > 1e-3 { tau / d } else { 0.0 };
        let force = f_u * uu + f_n * nn;
        for (rho, phi) in self.rho.iter_mut().zip(&self.phi_star) {
            *rho = u(th + phi);
        }
        let status = distribute(&self.rho, force, p.t_min, p.t_max, &mut self.tensions);
        self.report(status, diag);
        let rl = rot(th);
        for i in 0..plant.vehicles.len() {
            let Some(m) = self.held.vehicles[i] else {
                cmd.vehicles[i] = Default::default();
                continue;
            };
            let veh = &plant.vehicles[i];
            let rho = self.rho[i];
            // the station that puts the cable along ρ_i with the vehicle heading along it
            let pa = load.position + rl * veh.load_attach;
            let psi = th + self.phi_star[i];
            let target = pa + veh.cable_length * rho - rot(psi) * veh.vehicle_attach;
            let lever = target - load.position;
            let v_target = load.velocity + w * Vector2::new(-lever.y, lever.x);
            let (wn, z) = (p.omega_n, p.zeta);
            let hdg = u(m.heading);
            let ui = m.velocity.dot(&hdg);
            let dr = &veh.body.drag;
            // position feedback only across the cable: along it the vehicle is force-controlled
            // (it holds the planned tension; a taut cable fixes the distance anyway)
            let across = Matrix2::identity() - rho * rho.transpose();
            let e_p = across * (target - m.position);
            let e_v = across * (v_target - m.velocity);
            let f_des = veh.body.mass * (wn * wn * e_p + 2.0 * z * wn * e_v)
                + self.tensions[i] * rho
                + (dr.xu * ui + dr.xuu * ui.abs() * ui) * hdg;
            cmd.vehicles[i].force = f_des.dot(&hdg);
            let v_des = v_target + wn / (2.0 * z) * e_p;
            let h_d = if v_des.norm() > 1e-3 {
                v_des.y.atan2(v_des.x)
            } else {
                psi
            };
            cmd.vehicles[i].torque = heading_torque(
                veh.body.inertia,
                dr.nr,
                p.heading_omega_n,
                p.heading_zeta,
                &m,
                (h_d, w, 0.0),
            );
        }
        Ok(())
    }
}
