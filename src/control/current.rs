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
//! A push on the load (a gust) is, at the load alone, the same measurement as a current along
//! its path: a push ahead slackens the cables and the balance reads it as water moving with the
//! tow (4 cm/s on suites/gusts.toml's line). The vehicles tell them apart — the current moves
//! them, the push does not — so [`CurrentObserver::with_vehicles`] (`current = "estimate"`, the
//! geometric law's default) integrates each vehicle's surge balance as well, m v̇^w = (its
//! applied thrust) − (its cable's measured pull along its axis) − D(v^w) + m v^w_sway r (the
//! body frame turns), fits the current along the load's axis to the vehicles' readings along
//! theirs (least squares), and keeps the load's own reading within [`BAND_FRACTION`] of the
//! reference's speed of that fit; across the load's axis, the load's keel as before. A band, not
//! the fit itself: the load's reading also carries what the law's model misses on the load (on
//! the centre-hitched lemniscate it is worth 67 → 19 mm settled against still water), which the
//! vehicles do not see. Only surges: a vehicle's sway through the water is biased by its
//! cable's pull across it.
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
    /// Each vehicle's surge balance through the water (`None`: the load's balance alone).
    boats: Option<Vec<BoatSurge>>,
    /// With the vehicles: the band (m/s) about their reading within which the load's own
    /// reading along its axis is kept.
    band: f64,
}

/// With the vehicles' balances, the load's reading of the current along its axis is kept
/// within this fraction of the reference's nominal speed of the vehicles' (3.5 mm/s on the
/// paper tank's 7 cm/s, 2.5 cm/s on the harbour's 0.5 m/s). Measured on `suites/gusts.toml`
/// (geometric / geometric_recovery, of 36; the load alone 15 / 17): 0.05 → 28 / 27, 0.1 →
/// 26 / 27, 0.2 → 22 / 24.
pub const BAND_FRACTION: f64 = 0.05;

/// One vehicle's surge balance: m v̇^w = thrust − (cable pull along its axis) − D(v^w).
struct BoatSurge {
    mass: f64,
    drag: Drag,
    /// The surge thrust applied at the last update (N).
    thrust: f64,
    vw: Option<f64>,
    last_surge: f64,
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
            boats: None,
            band: 0.0,
        }
    }

    /// An observer whose load reading along its axis is kept near the vehicles' surge balances'
    /// (`current = "estimate"`): a push on the load moves none of them.
    pub fn with_vehicles(plant: &PlantInfo, tau: f64) -> Self {
        CurrentObserver {
            boats: Some(
                plant
                    .vehicles
                    .iter()
                    .map(|v| BoatSurge {
                        mass: v.body.mass,
                        drag: v.body.drag,
                        thrust: 0.0,
                        vw: None,
                        last_surge: 0.0,
                    })
                    .collect(),
            ),
            band: BAND_FRACTION * plant.reference.nominal_speed(),
            ..Self::new(plant, tau)
        }
    }

    /// The current estimate (m/s, world frame).
    pub fn estimate(&self) -> Vector2<f64> {
        self.estimate
    }

    /// One control period: integrates the load's surge balance with the measured cable forces
    /// (and, [`with_vehicles`](Self::with_vehicles), each vehicle's with `applied`, the thrust
    /// the observation says was applied last) and updates the estimate.
    pub fn update(
        &mut self,
        load: &BodyMeasurement,
        vehicles: &[BodyMeasurement],
        cables: &[CableReading],
        applied: &[crate::plant::Wrench],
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
        let drag = self.drag.surge(v);
        let v = if snapped {
            v + (surge - last_surge)
        } else {
            v + self.dt * (force - drag) / self.mass
        };
        self.vw = Some(v);
        let mut raw = load.velocity - v * ul;
        if let Some(boats) = self.boats.as_mut() {
            // the current along the load's axis from the vehicles' surge balances (a push on
            // the load moves none of them), across it from the load's keel
            let nl = Vector2::new(-ul.y, ul.x);
            let cn = raw.dot(&nl);
            let (mut num, mut den) = (0.0, 0.0);
            for (i, (b, m)) in boats.iter_mut().zip(vehicles).enumerate() {
                let ub = u(m.heading);
                let surge = m.velocity.dot(&ub);
                let last = std::mem::replace(&mut b.last_surge, surge);
                let vb = *b.vw.get_or_insert(surge);
                // the thrust over the last period: the mean of the applied at its two ends
                let now = applied.get(i).map_or(0.0, |w| w.force);
                let f_thr = 0.5 * (b.thrust + now);
                b.thrust = now;
                let r = m.point(self.hitch[i]) - load.point(self.tow[i]);
                let t = cables.get(i).map_or(0.0, |c| c.tension);
                let mut pull = 0.0;
                if r.norm() > 0.0 {
                    pull -= t * r.dot(&ub) / r.norm();
                }
                // the body frame turns: u̇ = X/m + v r, v the sway through the estimated water
                let nb = Vector2::new(-ub.y, ub.x);
                pull += b.mass * (m.velocity - self.estimate).dot(&nb) * m.yaw_rate;
                let drag_b = b.drag.surge(vb);
                let vb = if snapped {
                    vb + (surge - last)
                } else {
                    vb + self.dt * (f_thr + pull - drag_b) / b.mass
                };
                b.vw = Some(vb);
                let s_i = surge - vb;
                let a = ul.dot(&ub);
                num += a * (s_i - cn * nl.dot(&ub));
                den += a * a;
            }
            // no bound while no vehicle heads along the load at all (Σ (u_L·u_i)² ≈ 0): their
            // surges then say nothing about the current along it
            if den > 1e-3 {
                let cv = num / den;
                // max/min, not clamp: a non-finite reading must not panic
                let cl = raw.dot(&ul).max(cv - self.band).min(cv + self.band);
                raw = cl * ul + cn * nl;
            }
        }
        self.estimate += (self.dt / (self.tau + self.dt)) * (raw - self.estimate);
        self.estimate
    }
}
