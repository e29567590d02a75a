//! Gusts: the external forces of `[disturbances]`, one world-frame force per body and step
//! (load first, then the vehicles), held over the step like every other force. Random gusts
//! arrive as a Poisson process and draw direction, impulse and body from their own seeded
//! stream, so the same world and seed give the same gusts; scheduled gusts are deterministic.
//! Allocation-free per step (the queue of active random gusts is reserved up front).

use std::collections::VecDeque;

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::world::{Disturbances, GustTargets, RandomGusts, MAX_ACTIVE_GUSTS};

/// Random stream of the gusts (distinct from the sensors' and the current's).
pub const GUST_STREAM: u64 = 3;

/// A gust acting on the steps `start..end` with a constant force on body `body` (0 = load).
#[derive(Debug, Clone, Copy)]
struct Active {
    start: usize,
    end: usize,
    body: usize,
    force: Vector2<f64>,
}

/// The gusts of one run.
pub struct Gusts {
    random: Option<RandomGusts>,
    /// Steps one random gust lasts.
    random_steps: usize,
    scheduled: Vec<Active>,
    active: VecDeque<Active>,
    rng: ChaCha8Rng,
    dt: f64,
    vehicles: usize,
    /// Time of the next random arrival (s).
    next_arrival: f64,
    count: u64,
    impulse: f64,
}

/// Steps of `dt` covering [t, t + duration): those whose start time lies in it.
pub fn step_window(t: f64, duration: f64, dt: f64) -> (usize, usize) {
    let start = (t / dt - 1e-9).ceil().max(0.0) as usize;
    let end = ((t + duration) / dt - 1e-9).ceil().max(0.0) as usize;
    (start, end.max(start + 1))
}

impl Gusts {
    /// The gusts of `d` on the load and `vehicles` vehicles, stepped every `dt` (s), drawing the
    /// random ones from `seed`'s gust stream.
    pub fn new(d: &Disturbances, vehicles: usize, dt: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(GUST_STREAM);
        let random_steps = d
            .gusts
            .map(|g| ((g.duration / dt).round() as usize).max(1))
            .unwrap_or(1);
        // ten times the mean number active; the rule bounding that mean (MAX_ACTIVE_GUSTS)
        // also bounds the reservation, whatever world reaches here
        let cap = d
            .gusts
            .map(|g| {
                (10.0 * (g.rate * random_steps as f64 * dt).min(MAX_ACTIVE_GUSTS)) as usize + 16
            })
            .unwrap_or(0);
        let scheduled = d
            .gusts_at
            .iter()
            .map(|g| {
                let (start, end) = step_window(g.t, g.duration, dt);
                Active {
                    start,
                    end,
                    body: g.body.index(),
                    force: Vector2::from(g.force),
                }
            })
            .collect();
        let mut gusts = Gusts {
            random: d.gusts,
            random_steps,
            scheduled,
            active: VecDeque::with_capacity(cap),
            rng,
            dt,
            vehicles,
            next_arrival: 0.0,
            count: 0,
            impulse: 0.0,
        };
        gusts.next_arrival = gusts.interval();
        gusts
    }

    /// Whether there is anything to apply at all.
    pub fn any(&self) -> bool {
        self.random.is_some() || !self.scheduled.is_empty()
    }

    /// An exponential inter-arrival time (s); infinite at rate 0.
    fn interval(&mut self) -> f64 {
        match self.random {
            Some(g) if g.rate > 0.0 => {
                let u: f64 = 1.0 - self.rng.random::<f64>(); // (0, 1]
                -u.ln() / g.rate
            }
            _ => f64::INFINITY,
        }
    }

    fn spawn(&mut self, g: RandomGusts, step: usize) {
        let theta = self.rng.random::<f64>() * std::f64::consts::TAU;
        let z: f64 = self.rng.sample(StandardNormal);
        let j = (g.impulse_mean + g.impulse_std * z).max(0.0);
        let body = match g.on {
            GustTargets::Load => 0,
            GustTargets::Vehicles => 1 + self.rng.random_range(0..self.vehicles.max(1)),
            GustTargets::All => self.rng.random_range(0..self.vehicles + 1),
        };
        let f = j / (self.random_steps as f64 * self.dt);
        self.active.push_back(Active {
            start: step,
            end: step + self.random_steps,
            body,
            force: f * Vector2::new(theta.cos(), theta.sin()),
        });
        self.count += 1;
    }

    /// The gust force on each body (load first) during step `step`, written into `out`.
    pub fn step(&mut self, step: usize, out: &mut [Vector2<f64>]) {
        out.fill(Vector2::zeros());
        if let Some(g) = self.random {
            let t_end = (step + 1) as f64 * self.dt;
            while self.next_arrival < t_end {
                self.spawn(g, step);
                self.next_arrival += self.interval();
            }
            while self.active.front().is_some_and(|a| a.end <= step) {
                self.active.pop_front();
            }
        }
        // random gusts were counted when spawned, scheduled ones count as they start
        self.count += self.scheduled.iter().filter(|a| a.start == step).count() as u64;
        for a in self.active.iter().chain(&self.scheduled) {
            if a.start <= step && step < a.end {
                if let Some(o) = out.get_mut(a.body) {
                    *o += a.force;
                }
                self.impulse += a.force.norm() * self.dt;
            }
        }
    }

    /// Gusts started so far.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Σ over gusts of |impulse| delivered so far (N s).
    pub fn impulse(&self) -> f64 {
        self.impulse
    }
}
