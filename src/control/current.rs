//! Estimating a uniform current from what a controller measures.
//!
//! In the frame moving with a uniform, constant current the towing system is the still-water
//! system exactly: drag acts on the velocity through the water and a keel holds the sway through
//! the water. So the load's velocity over ground is its velocity through the water plus the
//! current, ṗ = v^w u + c, and its velocity through the water obeys the surge balance
//! M v̇^w = F·u − D(v^w), whose force the controller knows: the measured cable tensions along the
//! measured cable directions. The observer integrates that balance and takes the current as
//! ṗ − v̂^w u, low-passed.
//!
//! Error: the lateral part is exact under the keel; the surge part is off by e = v^w − v̂^w, and
//! M ė = −(D(v^w) − D(v̂^w)), which decays (D is increasing) at least as fast as the linear drag
//! alone, e^(−c t/M) (3.3 s for the paper tank's load), whatever the controller does: the
//! cable forces are measured, not planned. On a plant with finite sway (Rapier) the load's sway
//! through the water biases it (≤ 0.7 mm/s on the paper tank). The vehicles' own balances would
//! add information but couple the estimate to the control through their sway: averaged in, they
//! made the bench's 16- and 32-vehicle tows oscillate.
//!
//! A snap is not a force the observer can integrate: the tension of a cable that goes taut
//! is an impulse over a physics step, which a sample at the control rate either misses or
//! counts for a whole period (×4 on the paper tank). Read as surge, it kicks v̂^w and the kick
//! stays in the estimate as a spurious current (the issue that asked for this: 50 ms of
//! latency, 113 snaps, 0.059 m/s estimated against 0.01). So on a tick where a cable is taut
//! that was not at the last tick, v̂^w takes the change the load's measured surge speed over
//! ground made since the last tick (a uniform current changes nothing of it: the change is
//! the impulse's, through the water) instead of integrating the sampled tension. Only a dry
//! cable (a rope, an elastic cable) snaps so: a chain's taut flag (every segment in tension)
//! comes and goes as its bow changes, and its tension is smooth.
//!
//! A cable in the water (a chain) pulls the load besides its tension, by its own drag
//! ([`LineLoad`], on the velocities through the estimated water), which the balance includes:
//! without it the paper tank's chain read 6.2 mm/s of a 10 mm/s current as still water.
//!
//! [`LineLoad`]: super::line::LineLoad

use nalgebra::Vector2;

use super::line::LineLoad;
use super::{BodyMeasurement, CableReading, PlantInfo};
use crate::geometry::u;
use crate::world::{Drag, LineInfo};

/// The observer's state: the load's modelled surge speed through the water and the estimate.
pub struct CurrentObserver {
    mass: f64,
    drag: Drag,
    /// Each cable's hitch in its vehicle's frame and the tow point in the load's (m).
    hitch: Vec<Vector2<f64>>,
    tow: Vec<Vector2<f64>>,
    dt: f64,
    /// Low-pass time constant (s).
    tau: f64,
    /// v̂^w of the load (m/s); `None` until the first measurement.
    vw: Option<f64>,
    estimate: Vector2<f64>,
    /// Each cable's taut flag at the last update (a cable taut now that was not has snapped),
    /// and the load's measured surge speed over ground then (m/s).
    was_taut: Vec<bool>,
    last_surge: f64,
    /// Each cable's own drag and its length (all dry on ropes).
    lines: Vec<LineInfo>,
    lengths: Vec<f64>,
}

impl CurrentObserver {
    /// An observer for the load of `plant`, updated every control period, whose estimate is
    /// low-passed with time constant `tau` (s); no estimate (zero) until the first measurement.
    pub fn new(plant: &PlantInfo, tau: f64) -> Self {
        CurrentObserver {
            mass: plant.load.mass,
            drag: plant.load.drag,
            hitch: plant.vehicles.iter().map(|v| v.vehicle_attach).collect(),
            tow: plant.vehicles.iter().map(|v| v.load_attach).collect(),
            dt: plant.control_period,
            tau,
            vw: None,
            estimate: Vector2::zeros(),
            was_taut: vec![true; plant.vehicles.len()],
            last_surge: 0.0,
            lines: plant.vehicles.iter().map(|v| v.line).collect(),
            lengths: plant.vehicles.iter().map(|v| v.cable_length).collect(),
        }
    }

    /// The current estimate (m/s, world frame).
    pub fn estimate(&self) -> Vector2<f64> {
        self.estimate
    }

    /// One control period: integrates the load's surge balance with the measured cable forces
    /// and updates the estimate.
    pub fn update(
        &mut self,
        load: &BodyMeasurement,
        vehicles: &[BodyMeasurement],
        cables: &[CableReading],
    ) -> Vector2<f64> {
        let ul = u(load.heading);
        let mut snapped = false;
        for ((was, c), line) in self.was_taut.iter_mut().zip(cables).zip(&self.lines) {
            snapped |= c.taut && !*was && line.is_dry();
            *was = c.taut;
        }
        let surge = load.velocity.dot(&ul);
        let last_surge = std::mem::replace(&mut self.last_surge, surge);
        // first measurement: assume still water, the observer's error then decays
        let v = *self.vw.get_or_insert(surge);
        let mut force = 0.0;
        for (i, m) in vehicles.iter().enumerate() {
            let r = m.point(self.hitch[i]) - load.point(self.tow[i]);
            let t = cables.get(i).map_or(0.0, |c| c.tension);
            if r.norm() > 0.0 {
                force += t * r.dot(&ul) / r.norm();
                if !self.lines[i].is_dry() {
                    // the ends' velocities through the estimated water
                    let v_tow = load.point_velocity(self.tow[i]) - self.estimate;
                    let v_hitch = m.point_velocity(self.hitch[i]) - self.estimate;
                    let l = LineLoad::of(
                        &self.lines[i],
                        self.lengths[i],
                        r / r.norm(),
                        v_tow,
                        v_hitch,
                    );
                    force += l.at_load.dot(&ul);
                }
            }
        }
        let drag = (self.drag.xu + self.drag.xuu * v.abs()) * v;
        let v = if snapped {
            v + (surge - last_surge)
        } else {
            v + self.dt * (force - drag) / self.mass
        };
        self.vw = Some(v);
        let raw = load.velocity - v * ul;
        self.estimate += (self.dt / (self.tau + self.dt)) * (raw - self.estimate);
        self.estimate
    }
}
