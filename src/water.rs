//! The water: the current field the drag acts against, evaluated at each hull's centre every
//! step. Time-varying fields advance with the plant's clock; the random one draws from its own
//! seeded stream, so the same world and seed give the same current.

use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::world::Current;

/// Random stream of the current (distinct from the sensors').
pub const CURRENT_STREAM: u64 = 2;

/// A current field with its state.
pub struct CurrentField {
    spec: Current,
    tank: [f64; 2],
    t: f64,
    /// Gauss–Markov state (m/s).
    gm: Vector2<f64>,
    rng: ChaCha8Rng,
}

impl CurrentField {
    /// The current `spec` in a tank of inner size `tank` [x extent, y extent] (m), drawing its
    /// randomness from `seed`'s current stream.
    pub fn new(spec: &Current, tank: [f64; 2], seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(CURRENT_STREAM);
        let gm = match spec {
            Current::GaussMarkov { mean, .. } => Vector2::from(*mean),
            _ => Vector2::zeros(),
        };
        CurrentField {
            spec: spec.clone(),
            tank,
            t: 0.0,
            gm,
            rng,
        }
    }

    /// Advances time-varying fields by `dt` (exact discretisation of the Ornstein–Uhlenbeck
    /// process: stationary variance σ² whatever dt).
    pub fn advance(&mut self, dt: f64) {
        self.t += dt;
        if let Current::GaussMarkov { mean, sigma, tau } = self.spec {
            let a = (-dt / tau).exp();
            let s = sigma * (1.0 - a * a).sqrt();
            for (g, m) in self.gm.iter_mut().zip(mean) {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                *g = m + a * (*g - m) + s * z;
            }
        }
    }

    /// Water velocity at a point (m/s, world frame).
    pub fn velocity(&self, p: Vector2<f64>) -> Vector2<f64> {
        match self.spec {
            Current::None => Vector2::zeros(),
            Current::Uniform { velocity } => Vector2::from(velocity),
            Current::GaussMarkov { .. } => self.gm,
            Current::PointVortex {
                center,
                circulation,
                core_radius,
            } => {
                let d = p - Vector2::from(center);
                let r2 = d.norm_squared();
                if r2 == 0.0 {
                    return Vector2::zeros();
                }
                let vt = circulation / (2.0 * std::f64::consts::PI * r2.sqrt())
                    * (1.0 - (-r2 / (core_radius * core_radius)).exp());
                vt / r2.sqrt() * Vector2::new(-d.y, d.x)
            }
            Current::DoubleGyre {
                amplitude,
                epsilon,
                omega,
            } => {
                use std::f64::consts::PI;
                let (lx, ly) = (self.tank[0], self.tank[1]);
                // tank → the gyres' unit domain [0, 2] × [0, 1]
                let x = 2.0 * (p.x + lx / 2.0) / lx;
                let y = (p.y + ly / 2.0) / ly;
                let st = (omega * self.t).sin();
                let a = epsilon * st;
                let b = 1.0 - 2.0 * epsilon * st;
                let f = a * x * x + b * x;
                let dfdx = 2.0 * a * x + b;
                // the map X ↦ x = 2(X + Lx/2)/Lx, Y ↦ y = (Y + Ly/2)/Ly carries velocities as
                // (U, V) = (u Lx/2, v Ly), which keeps the field divergence-free; `amplitude` is
                // the peak U of the unperturbed gyres, π A_d Lx/2
                let ad = amplitude / (PI * lx / 2.0);
                let u = -PI * ad * (PI * f).sin() * (PI * y).cos();
                let v = PI * ad * (PI * f).cos() * (PI * y).sin() * dfdx;
                Vector2::new(u * lx / 2.0, v * ly)
            }
        }
    }
}
