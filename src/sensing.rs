//! The measurement model: samples of each body's pose and velocity at the sensor rate, with
//! Gaussian noise, per-body dropout and a fixed latency, from its own seeded random stream;
//! a sensor blackout (scheduled fault) makes one body's samples missing for a while.
//! Cable readings (length, tension) are passed through exactly.

use std::collections::VecDeque;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::control::{BodyMeasurement, Observation};
use crate::plant::{BodyState, PlantState};
use crate::world::{steps_per, Sensors, MAX_SAMPLES_IN_FLIGHT};

/// Random stream of the sensors (streams of one seed never overlap).
pub const SENSOR_STREAM: u64 = 1;

struct Sample {
    step: usize,
    bodies: Vec<Option<BodyMeasurement>>,
}

/// Produces what the controller sees.
pub struct Sensing {
    cfg: Sensors,
    rng: ChaCha8Rng,
    /// Steps between samples; 0 = sample at every delivery.
    every: usize,
    latency_steps: usize,
    dt: f64,
    queue: VecDeque<Sample>,
    spare: Vec<Sample>,
    /// Latest delivered measurement per body (load first).
    delivered: Vec<Option<BodyMeasurement>>,
    /// Per body (load first): samples taken before this step are lost (blackout).
    blind_until: Vec<usize>,
}

impl Sensing {
    /// The sensors of `cfg` on `bodies` bodies (load first), stepped every `dt` (s), drawing their
    /// noise from `seed`'s sensor stream; nothing delivered yet.
    pub fn new(cfg: Sensors, dt: f64, bodies: usize, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(SENSOR_STREAM);
        let every = if cfg.rate > 0.0 {
            steps_per(dt, cfg.rate)
        } else {
            0
        };
        let latency_steps = (cfg.latency / dt).round() as usize;
        // bounded by the rule on samples in flight, whatever world reaches here
        let cap = (latency_steps / every.max(1)).min(MAX_SAMPLES_IN_FLIGHT as usize) + 2;
        let spare = (0..cap)
            .map(|_| Sample {
                step: 0,
                bodies: vec![None; bodies],
            })
            .collect();
        Sensing {
            cfg,
            rng,
            every,
            latency_steps,
            dt,
            queue: VecDeque::with_capacity(cap),
            spare,
            delivered: vec![None; bodies],
            blind_until: vec![0; bodies],
        }
    }

    /// Body `body` (0 = load, i + 1 = vehicle i) takes no samples before step `until`.
    pub fn blackout(&mut self, body: usize, until: usize) {
        if let Some(b) = self.blind_until.get_mut(body) {
            *b = (*b).max(until);
        }
    }

    fn sample_body(&mut self, body: usize, b: &BodyState, step: usize) -> Option<BodyMeasurement> {
        if step < self.blind_until[body] {
            return None;
        }
        self.measure(b, step as f64 * self.dt)
    }

    fn measure(&mut self, b: &BodyState, t: f64) -> Option<BodyMeasurement> {
        let c = self.cfg;
        if c.dropout > 0.0 && self.rng.random::<f64>() < c.dropout {
            return None;
        }
        let mut n = |s: f64| {
            if s > 0.0 {
                s * self.rng.sample::<f64, _>(StandardNormal)
            } else {
                0.0
            }
        };
        Some(BodyMeasurement {
            position: b.position + nalgebra::Vector2::new(n(c.position_noise), n(c.position_noise)),
            heading: b.heading + n(c.heading_noise),
            velocity: b.velocity + nalgebra::Vector2::new(n(c.velocity_noise), n(c.velocity_noise)),
            yaw_rate: b.yaw_rate + n(c.yaw_rate_noise),
            stamp: t,
        })
    }

    fn take_sample(&mut self, step: usize, s: &PlantState) {
        let mut sample = self.spare.pop().unwrap_or_else(|| Sample {
            step: 0,
            bodies: vec![None; s.vehicles.len() + 1],
        });
        sample.step = step;
        sample.bodies[0] = self.sample_body(0, &s.load, step);
        for i in 0..s.vehicles.len() {
            sample.bodies[i + 1] = self.sample_body(i + 1, &s.vehicles[i], step);
        }
        self.queue.push_back(sample);
    }

    /// Called once per physics step with the state at the start of step `step`.
    pub fn on_step(&mut self, step: usize, s: &PlantState) {
        if self.every > 0 && step.is_multiple_of(self.every) {
            self.take_sample(step, s);
        }
    }

    /// Fills the measurement part of `obs` at step `step` (a control tick).
    pub fn deliver(&mut self, step: usize, s: &PlantState, obs: &mut Observation) {
        if self.every == 0 {
            self.take_sample(step, s);
        }
        // deliver every sample that is old enough; a newer sample replaces an older one,
        // except for bodies it lost (dropout keeps the last delivered value out: None)
        while let Some(front) = self.queue.front() {
            if front.step + self.latency_steps > step {
                break;
            }
            let smp = self.queue.pop_front().expect("front exists");
            self.delivered.copy_from_slice(&smp.bodies);
            self.spare.push(smp);
        }
        obs.load = self.delivered[0];
        for (o, d) in obs.vehicles.iter_mut().zip(&self.delivered[1..]) {
            *o = *d;
        }
    }
}
