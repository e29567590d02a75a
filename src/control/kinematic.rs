//! `kinematic`: the kinematic geometric controller, the reference paper's predecessor
//! (Hajieghrary, Kularatne & Hsieh, "Cooperative transport of a buoyant load: a differential
//! geometric approach", IROS 2017). It works at the velocity level: a kinematic tracking law
//! (Kanayama) gives the load's desired surge v_c and yaw rate ω_c, the constrained distribution D
//! prescribes each vehicle's speed v_i = (a_i v_c + d c_i ω_c)/b_i for that motion, and the
//! cable-angle law its heading; low-level PI loops on speed and heading track them. No
//! dynamics: tension, drag and inertia are left to the PI loops.

use nalgebra::Vector2;
use serde::Deserialize;

use super::scale::{carried, Carried, Scales, Stated};

use super::geometric::{heading_torque, CableAngleLaw};
use super::HeldMeasurements;
use super::{
    after_reset, check_non_negative, check_positive, formation_angles, wrap_angle, Command,
    ControlError, Controller, Diagnostics, Observation, PlantInfo,
};
use crate::geometry::{n, u};

/// Parameters of `kinematic` (`[controller.params.kinematic]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Kanayama gains (1/s, 1/m², 1/m).
    pub k1: f64,
    /// Kanayama gain k2 on the cross-track error in the yaw-rate command (1/m²).
    pub k2: f64,
    /// Kanayama gain k3 on the heading error in the yaw-rate command (1/m).
    pub k3: f64,
    /// Speed loop: proportional (1/s) and integral (1/s²) gains, per unit mass.
    pub speed_kp: f64,
    /// Integral gain of the speed loop, per unit mass (1/s²); 0 for none.
    pub speed_ki: f64,
    /// Heading loop natural frequency (rad/s) and damping.
    pub heading_omega_n: f64,
    /// Damping ratio of the heading loop.
    pub heading_zeta: f64,
    /// Convergence rate of the cable angle φ_i towards φ_i* (1/s).
    pub k_phi: f64,
    /// Clip on the vehicle–cable angle ε_i (rad).
    pub eps_max: f64,
    /// Attach-point speed along the cable (m/s) below which the vehicle is held parallel to the
    /// load.
    pub v_min: f64,
    /// Nominal cable angles φ_i* in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`crate::control::scale`). Not a table key.
    #[serde(skip)]
    pub stated: Stated,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            k1: 1.0,
            k2: 40.0,
            k3: 8.0,
            speed_kp: 4.0,
            speed_ki: 2.0,
            heading_omega_n: 4.0,
            heading_zeta: 1.0,
            k_phi: 0.3,
            eps_max: 70f64.to_radians(),
            v_min: 0.02,
            cable_angles: None,
            stated: Stated::All,
        }
    }
}

carried!(Params {
    k1: Rate,
    k2: PerLength2,
    k3: PerLength,
    speed_kp: Rate,
    speed_ki: Rate2,
    heading_omega_n: YawRate,
    k_phi: Rate,
    v_min: Speed,
});

/// The `kinematic` controller: a velocity-level tracking law with PI loops on each vehicle's speed
/// and heading.
pub struct Kinematic {
    /// The parameters as built; `p`, those of the run (carried to the world at reset).
    given: Params,
    p: Params,
    plant: Option<PlantInfo>,
    phi_star: Vec<f64>,
    integral: Vec<f64>,
    held: HeldMeasurements,
}

impl Kinematic {
    /// The controller with parameters `p`; refuses values out of range.
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        check_positive(&[
            ("k1", p.k1),
            ("k2", p.k2),
            ("k3", p.k3),
            ("speed_kp", p.speed_kp),
            ("heading_omega_n", p.heading_omega_n),
            ("heading_zeta", p.heading_zeta),
            ("eps_max", p.eps_max),
            ("v_min", p.v_min),
        ])?;
        check_non_negative(&[("speed_ki", p.speed_ki), ("k_phi", p.k_phi)])?;
        Ok(Kinematic {
            given: p.clone(),
            p,
            plant: None,
            phi_star: Vec::new(),
            integral: Vec::new(),
            held: HeldMeasurements::default(),
        })
    }
}

impl Controller for Kinematic {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        self.p = self
            .given
            .carried(Scales::of(plant))
            .map_err(ControlError)?;
        let n = plant.vehicles.len();
        self.phi_star = formation_angles(&self.p.cable_angles, n)?;
        self.integral = vec![0.0; n];
        self.held = HeldMeasurements::new(n);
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
            // every diagnostic at every tick (the log's columns are the first tick's names);
            // no command velocity yet
            diag.set("v_c", 0.0);
            diag.set("w_c", 0.0);
            return Ok(());
        };
        let r = &obs.reference;
        let th = load.heading;
        let dp = r.position - load.position;
        let e1 = th.cos() * dp.x + th.sin() * dp.y;
        let e2 = -th.sin() * dp.x + th.cos() * dp.y;
        let e3 = wrap_angle(r.heading - th);
        let vc = r.speed * e3.cos() + p.k1 * e1;
        let wc = r.turn_rate + p.k2 * r.speed * e2 + p.k3 * r.speed * e3.sin();
        diag.set("v_c", vc);
        diag.set("w_c", wc);
        let law = CableAngleLaw {
            k_phi: p.k_phi,
            eps_max: p.eps_max,
            v_min: p.v_min,
        };
        let dt = plant.control_period;
        for i in 0..plant.vehicles.len() {
            let Some(m) = self.held.vehicles[i] else {
                cmd.vehicles[i] = Default::default();
                continue;
            };
            let veh = &plant.vehicles[i];
            let (s, c) = m.heading.sin_cos();
            let a = veh.vehicle_attach;
            let pi = m.position + Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y);
            let pa = load.position + veh.load_attach.x * u(th);
            let rvec = pi - pa;
            let len = rvec.norm().max(1e-9);
            let (ai, ci, bi) = (rvec.dot(&u(th)), rvec.dot(&n(th)), rvec.dot(&u(m.heading)));
            // the speed D prescribes for the load's desired motion (guarded near b_i = 0)
            let bi_safe = if (bi / len).abs() < 0.1 {
                0.1 * len * if bi < 0.0 { -1.0 } else { 1.0 }
            } else {
                bi
            };
            let vd = (ai * vc + veh.load_attach.x * ci * wc) / bi_safe;
            let vi = m.velocity.dot(&u(m.heading));
            let ev = vd - vi;
            // anti-windup: integrate only while the thrusters are not saturated
            let lim = veh.thrusters.max * 2.0 / veh.body.mass / p.speed_ki.max(1e-9);
            self.integral[i] = (self.integral[i] + ev * dt).clamp(-lim, lim);
            let d = &veh.body.drag;
            cmd.vehicles[i].force = veh.body.mass
                * (p.speed_kp * ev + p.speed_ki * self.integral[i])
                + d.xu * vd
                + d.xuu * vd.abs() * vd;
            let h = law.heading(rvec, th, vc, wc, veh.load_attach.x, (self.phi_star[i], 0.0));
            let (hd, hdd) = (h.heading, h.rate);
            cmd.vehicles[i].torque = heading_torque(
                veh.body.inertia,
                d.nr,
                p.heading_omega_n,
                p.heading_zeta,
                &m,
                (hd, hdd, 0.0),
            );
        }
        Ok(())
    }
}
