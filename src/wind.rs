//! The wind: a uniform field whose speed along its mean direction is the mean plus a sum of
//! seeded cosines drawn from a gust spectrum, and the force and moment it puts on a body's
//! windage through the wind's velocity relative to the body. Spec and rules in
//! `world::wind`; the model, its formulas, its regimes and its sources in `docs/sea.md`.
//!
//! The realisation draws from the seed's own ChaCha8 stream ([`WIND_STREAM`]): the same world
//! and seed give the same wind. Evaluating the field is a sum over the components, with no
//! allocation.

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::world::{simpson, GustSpectrum, ResolvedWindage, Wind};

/// Random stream of the wind's gust components (distinct from the others of a seed).
pub const WIND_STREAM: u64 = 5;

/// One gust component: amplitude (m/s), angular frequency (rad/s), phase (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// Amplitude a = √(2 ∫S df) over its bin (m/s).
    pub amplitude: f64,
    /// Angular frequency ω = 2π f (rad/s).
    pub omega: f64,
    /// Phase φ (rad).
    pub phase: f64,
}

/// A wind realisation: mean speed and direction, the gust components, the air's density.
#[derive(Debug, Clone, PartialEq)]
pub struct WindField {
    speed: f64,
    direction: Vector2<f64>,
    density: f64,
    components: Vec<Component>,
}

impl GustSpectrum {
    /// S(f) (m²/s² per Hz) at frequency `f` (Hz) for mean speed `u` (m/s).
    pub fn density(&self, f: f64, u: f64) -> f64 {
        match *self {
            GustSpectrum::Harris {
                length,
                surface_drag,
            } => {
                let x = length * f / u;
                4.0 * surface_drag * length * u / (2.0 + x * x).powf(5.0 / 6.0)
            }
        }
    }
}

impl WindField {
    /// The wind `w` (checked by the world's rules), its gusts drawn from `seed`'s wind stream.
    pub fn new(w: &Wind, seed: u64) -> Self {
        let mut components = Vec::new();
        if let Some(g) = &w.gusts {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(WIND_STREAM);
            let df = (g.f_max - g.f_min) / g.components as f64;
            components = (0..g.components)
                .map(|i| {
                    // one frequency at a random place in each bin, so that the sum does not
                    // repeat with the period 1/Δf of an evenly spaced comb; its amplitude
                    // carries the bin's whole energy ∫S df (Simpson's rule), so the record's
                    // variance is the spectrum's over [f_min, f_max] wherever the draw fell
                    let lo = g.f_min + i as f64 * df;
                    let f = lo + rng.random_range(0.0..1.0) * df;
                    let energy = simpson(|f| g.spectrum.density(f, w.speed), lo, lo + df);
                    Component {
                        amplitude: (2.0 * energy).sqrt(),
                        omega: std::f64::consts::TAU * f,
                        phase: rng.random_range(0.0..std::f64::consts::TAU),
                    }
                })
                .collect();
        }
        WindField {
            speed: w.speed,
            direction: Vector2::new(w.toward.cos(), w.toward.sin()),
            density: w.density,
            components,
        }
    }

    /// The gust components.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The wind's speed along its mean direction at time `t` (s): the mean plus the gusts.
    pub fn speed(&self, t: f64) -> f64 {
        self.speed
            + self
                .components
                .iter()
                .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
                .sum::<f64>()
    }

    /// The wind's velocity at time `t` (m/s, world frame).
    pub fn velocity(&self, t: f64) -> Vector2<f64> {
        self.speed(t) * self.direction
    }

    /// The air's density (kg/m³).
    pub fn density(&self) -> f64 {
        self.density
    }
}

/// The wind's force (world frame, N) and yaw moment (N m) on a body of windage `w` at heading
/// `heading` (rad) moving at `velocity` (m/s) in wind `wind` (m/s) of air density `rho`: with
/// (uᵣ, vᵣ) the wind's velocity relative to the body in the body frame and Vᵣ its magnitude,
/// X = ½ρ c_x A_F Vᵣ uᵣ, Y = ½ρ c_y A_L Vᵣ vᵣ, N = center · Y.
pub fn wind_force(
    w: &ResolvedWindage,
    rho: f64,
    heading: f64,
    velocity: Vector2<f64>,
    wind: Vector2<f64>,
) -> (Vector2<f64>, f64) {
    let rel = wind - velocity;
    let (s, c) = heading.sin_cos();
    let (u, v) = (c * rel.x + s * rel.y, -s * rel.x + c * rel.y);
    let q = 0.5 * rho * rel.norm();
    let (x, y) = (q * w.cx * w.frontal_area * u, q * w.cy * w.lateral_area * v);
    (Vector2::new(c * x - s * y, s * x + c * y), w.center * y)
}
