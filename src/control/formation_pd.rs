//! `formation_pd`: a virtual structure (Lewis & Tan, 1997). Each vehicle owns a slot fixed in
//! the frame of the load's *reference* pose: the place where its cable would sit at its nominal
//! angle if the load were exactly on the reference. A PD law on the slot position gives a desired
//! force, of which the vehicle thrusts the part along its hull, with feedforward of the nominal
//! cable tension, its own drag and the slot's acceleration; it heads along the slot velocity
//! corrected by the position error. It never looks at the load's measured state: the load is
//! towed as a passive trailer.

use nalgebra::Vector2;
use serde::Deserialize;

use super::scale::{carried, Carried, Scales, Stated};

use super::{
    after_reset, check_positive, formation_angles, nominal_tow_force, unit, wrap_angle, Command,
    ControlError, Controller, Diagnostics, Observation, PlantInfo,
};
use super::{perp, rot, HeldMeasurements};

/// Parameters of `formation_pd` (`[controller.params.formation_pd]`); every field has a default.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Natural frequency of the slot-position loop (rad/s).
    pub omega_n: f64,
    /// Damping ratio of the slot-position loop.
    pub zeta: f64,
    /// Natural frequency of the heading loop (rad/s).
    pub heading_omega_n: f64,
    /// Damping ratio of the heading loop.
    pub heading_zeta: f64,
    /// Cable angle of each vehicle in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`crate::control::scale`). Not a table key.
    #[serde(skip)]
    pub stated: Stated,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            omega_n: 1.2,
            zeta: 1.0,
            heading_omega_n: 4.0,
            heading_zeta: 1.0,
            cable_angles: None,
            stated: Stated::All,
        }
    }
}

// None: its loops are per unit of the vehicle's mass and inertia, and hold at the tank's
// values on a field-scale tow (harbour_tow: 75 mm settled), where carrying them made it
// worse (by the formation's time L/V, 1.18 m; by the hull's yaw time, 0.49 m): a loop on
// the vehicle's own motion is limited by its actuators, not by the formation's pace.
carried!(Params {});

/// The `formation_pd` controller: each vehicle tracks a slot fixed in the load's reference frame,
/// never looking at the load's measured state.
pub struct FormationPd {
    /// The parameters as built; `p`, those of the run (carried to the world at reset).
    given: Params,
    p: Params,
    plant: Option<PlantInfo>,
    /// Slot offsets in the reference frame and nominal cable angles.
    slots: Vec<(Vector2<f64>, f64)>,
    held: HeldMeasurements,
}

impl FormationPd {
    /// The controller with parameters `p`; refuses gains that are not finite and > 0.
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        check_positive(&[
            ("omega_n", p.omega_n),
            ("zeta", p.zeta),
            ("heading_omega_n", p.heading_omega_n),
            ("heading_zeta", p.heading_zeta),
        ])?;
        if let Some(a) = &p.cable_angles {
            if a.iter().any(|x| !x.is_finite()) {
                return Err("cable_angles must be finite".into());
            }
        }
        Ok(FormationPd {
            given: p.clone(),
            p,
            plant: None,
            slots: Vec::new(),
            held: HeldMeasurements::default(),
        })
    }

    /// Vehicle `i`'s command towards its slot, from its measurement `m` (after `reset`).
    /// `geometric_recovery` falls back on this when its formation has folded.
    pub(crate) fn vehicle_command(
        &self,
        i: usize,
        m: &super::BodyMeasurement,
        r: &super::ReferenceSample,
    ) -> super::Wrench {
        let Some(plant) = self.plant.as_ref() else {
            return Default::default();
        };
        let n = plant.vehicles.len().max(1) as f64;
        let tow = nominal_tow_force(&plant.load, r);
        let rr = rot(r.heading);
        let (wn, z) = (self.p.omega_n, self.p.zeta);
        let (hwn, hz) = (self.p.heading_omega_n, self.p.heading_zeta);
        let v = &plant.vehicles[i];
        let (w, phi) = self.slots[i];
        let rw = rr * w;
        let ps = r.position + rw;
        let vs = r.velocity + r.turn_rate * perp(rw);
        let as_ = r.acceleration + r.turn_accel * perp(rw) - r.turn_rate.powi(2) * rw;
        let cable_dir = rr * unit(phi);
        let tension = tow / (n * phi.cos().max(0.2));
        let mass = v.body.mass;
        let hdg = unit(m.heading);
        let u = m.velocity.dot(&hdg);
        let d = &v.body.drag;
        let drag = (d.xu * u + d.xuu * u.abs() * u) * hdg;
        let f_des = mass * (as_ + 2.0 * z * wn * (vs - m.velocity) + wn * wn * (ps - m.position))
            + tension * cable_dir
            + drag;
        // head along the desired velocity (an underactuated hull cannot sway on demand:
        // its keel takes the lateral part of the cable force), thrust the force's surge part
        let v_des = vs + wn / (2.0 * z) * (ps - m.position);
        let theta_d = if v_des.norm() > 1e-3 {
            v_des.y.atan2(v_des.x)
        } else {
            r.heading
        };
        let e = wrap_angle(m.heading - theta_d);
        let wd = r.turn_rate;
        let alpha = -2.0 * hz * hwn * (m.yaw_rate - wd) - hwn * hwn * e;
        super::Wrench {
            force: f_des.dot(&hdg),
            torque: v.body.inertia * alpha
                + d.nr * m.yaw_rate
                + d.nrr * m.yaw_rate.abs() * m.yaw_rate,
        }
    }
}

impl Controller for FormationPd {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        self.p = self
            .given
            .carried(Scales::of(plant))
            .map_err(ControlError)?;
        let n = plant.vehicles.len();
        let angles: Vec<f64> = formation_angles(&self.p.cable_angles, n)?;
        self.slots = plant
            .vehicles
            .iter()
            .zip(angles)
            .map(|(v, phi)| {
                // vehicle heading along its cable: centre = attach + L·u(φ) − R(φ)·vehicle_attach
                let w = v.load_attach + v.cable_length * unit(phi) - rot(phi) * v.vehicle_attach;
                (w, phi)
            })
            .collect();
        self.held = HeldMeasurements::new(n);
        self.plant = Some(plant.clone());
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        _diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let plant = after_reset(&self.plant)?;
        self.held.update(obs);
        for i in 0..plant.vehicles.len() {
            cmd.vehicles[i] = match self.held.vehicles[i] {
                Some(m) => self.vehicle_command(i, &m, &obs.reference),
                None => Default::default(),
            };
        }
        Ok(())
    }
}
