//! Estimating a uniform current from what a controller measures.
//!
//! In the frame moving with a uniform, constant current the towing system is the still-water
//! system exactly: drag acts on the velocity through the water and a keel holds the sway through
//! the water. So each body's velocity over ground is its velocity through the water plus the
//! current, ṗ_k = v_k^w u_k + c, and its velocity through the water obeys the surge balance
//! m_k v̇_k^w = (surge force) − D_k(v_k^w), whose forces the controller knows: the measured cable
//! tensions along the measured cable directions, and for a vehicle its applied thrust. The
//! observer integrates that balance for every body (the load and each vehicle) and takes the
//! current as the mean over the bodies of ṗ_k − v̂_k^w u_k, low-passed.
//!
//! Error: the lateral part of each body's term is exact (no sway through the water); the surge
//! part is off by e_k = v_k^w − v̂_k^w, and m_k ė_k = −(D_k(v_k^w) − D_k(v̂_k^w)), which decays
//! (D_k is increasing) at least as fast as the linear drag alone, e^(−c_k t/m_k): 3.3 s for
//! the paper tank's load, 2.3 s for a vehicle, whatever the controller does. On a plant with
//! finite sway (Rapier) the sway through the water biases it by the bodies' sway speeds
//! (a few mm/s under the paper tank's cable forces).

use nalgebra::Vector2;

use super::{BodyMeasurement, CableReading, PlantInfo, Wrench};
use crate::geometry::u;
use crate::world::Drag;

struct Body {
    mass: f64,
    drag: Drag,
}

impl Body {
    fn surge_drag(&self, v: f64) -> f64 {
        (self.drag.xu + self.drag.xuu * v.abs()) * v
    }
}

/// The observer's state: each body's modelled surge speed through the water and the estimate.
pub struct CurrentObserver {
    load: Body,
    vehicles: Vec<Body>,
    /// Each cable's hitch in its vehicle's frame and the tow point in the load's (m).
    hitch: Vec<Vector2<f64>>,
    tow: Vec<Vector2<f64>>,
    dt: f64,
    /// Low-pass time constant (s).
    tau: f64,
    /// v̂^w of the load, then of each vehicle (m/s); empty until the first measurement.
    vw: Vec<f64>,
    estimate: Vector2<f64>,
}

impl CurrentObserver {
    pub fn new(plant: &PlantInfo, tau: f64) -> Self {
        let body = |b: &super::BodyInfo| Body {
            mass: b.mass,
            drag: b.drag,
        };
        CurrentObserver {
            load: body(&plant.load),
            vehicles: plant.vehicles.iter().map(|v| body(&v.body)).collect(),
            hitch: plant.vehicles.iter().map(|v| v.vehicle_attach).collect(),
            tow: plant.vehicles.iter().map(|v| v.load_attach).collect(),
            dt: plant.control_period,
            tau,
            vw: Vec::with_capacity(plant.vehicles.len() + 1),
            estimate: Vector2::zeros(),
        }
    }

    /// The current estimate (m/s, world frame).
    pub fn estimate(&self) -> Vector2<f64> {
        self.estimate
    }

    /// One control period: integrates every body's surge balance with the measured forces and
    /// updates the estimate. `applied` is the thrust applied during the last period.
    pub fn update(
        &mut self,
        load: &BodyMeasurement,
        vehicles: &[BodyMeasurement],
        cables: &[CableReading],
        applied: &[Wrench],
    ) -> Vector2<f64> {
        let ul = u(load.heading);
        if self.vw.is_empty() {
            // first measurement: assume still water, the observer's error then decays
            self.vw.push(load.velocity.dot(&ul));
            for m in vehicles {
                self.vw.push(m.velocity.dot(&u(m.heading)));
            }
        }
        let (s, c) = load.heading.sin_cos();
        let mut load_force = 0.0;
        let mut raw = Vector2::zeros();
        for (i, m) in vehicles.iter().enumerate() {
            let ui = u(m.heading);
            let (si, ci) = m.heading.sin_cos();
            let (h, a) = (self.hitch[i], self.tow[i]);
            let hitch = m.position + Vector2::new(ci * h.x - si * h.y, si * h.x + ci * h.y);
            let tow = load.position + Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y);
            let r = hitch - tow;
            let t = cables.get(i).map_or(0.0, |c| c.tension);
            let rho = if r.norm() > 0.0 { r / r.norm() } else { r };
            load_force += t * rho.dot(&ul);
            let f = applied.get(i).map_or(0.0, |w| w.force);
            let b = &self.vehicles[i];
            let v = self.vw[1 + i];
            self.vw[1 + i] = v + self.dt * (f - b.surge_drag(v) - t * rho.dot(&ui)) / b.mass;
            raw += m.velocity - self.vw[1 + i] * ui;
        }
        let v = self.vw[0];
        self.vw[0] = v + self.dt * (load_force - self.load.surge_drag(v)) / self.load.mass;
        raw += load.velocity - self.vw[0] * ul;
        raw /= (vehicles.len() + 1) as f64;
        self.estimate += (self.dt / (self.tau + self.dt)) * (raw - self.estimate);
        self.estimate
    }
}
