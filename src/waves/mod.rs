//! The waves: a sea state realised as a sum of linear waves (Airy), each with its own
//! frequency, direction, wavenumber and seeded phase, evaluated as a field wherever a body or a
//! chain node is — the surface elevation, the orbital velocity and its local acceleration at
//! the surface — and the slow drift force each hull feels (wall-sided reflection per
//! component, slowly varying by Newman's approximation). Spec and rules in `world::waves`; the
//! model, its formulas, its regimes and its sources in `docs/sea.md`.
//!
//! The realisation draws from the seed's own ChaCha8 stream ([`WAVE_STREAM`]): the same world
//! and seed give the same sea. Evaluating the field is one sine–cosine pair per component,
//! with no allocation; the plant's loops over the components are in `lanes`.

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

use crate::chain::RHO_WATER;
pub use crate::world::wavenumber;
use crate::world::{hull_area, simpson, Hull, WaveDrift, WaveSpectrum, Waves, GRAVITY};

mod lanes;

pub use lanes::sincos;
use lanes::{has_avx2, hull_width, lanes, Lane, LANES};

/// Random stream of the waves' components (distinct from the others of a seed).
pub const WAVE_STREAM: u64 = 6;

/// One linear wave: η = a cos(k d·x − ω t + φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Amplitude a (m): √(2 ∫S df) over its bin, or H/2 for a regular wave.
    pub amplitude: f64,
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// Wavenumber k (rad/m), from ω² = g k tanh(k h).
    pub k: f64,
    /// Unit direction of travel d (world frame).
    pub direction: Vector2<f64>,
    /// Phase φ (rad).
    pub phase: f64,
    /// a ω coth(k h): the surface orbital speed's amplitude (m/s).
    velocity_gain: f64,
    /// ((cos ωΔt − 1)/Δt, sin ωΔt/Δt) of the plant's step Δt: the orbital velocity's mean
    /// rate over a step from its phase at the step's start; (0, ω), the rate ∂u/∂t itself,
    /// until [`WaveField::with_step`].
    step: (f64, f64),
}

/// The waves at a point of the surface.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WavePoint {
    /// Surface elevation η (m).
    pub elevation: f64,
    /// Horizontal orbital velocity at the surface (m/s, world frame).
    pub velocity: Vector2<f64>,
    /// Its local (Eulerian) acceleration ∂u/∂t (m/s², world frame).
    pub acceleration: Vector2<f64>,
}

/// A sea state's realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveField {
    components: Vec<WaveComponent>,
    /// The same components in lanes of [`LANES`] for the hot loop (zero-amplitude padding).
    lanes: Vec<Lane>,
    /// Whether every component travels the same way (one width across the waves per hull).
    long_crested: bool,
    /// Whether this CPU runs the hot loop in 256-bit vectors (AVX2): the same IEEE operations
    /// in the same order, so the same bits, four at a time instead of two.
    avx2: bool,
    /// The spectrum's normalisation (1 unless JONSWAP).
    norm: f64,
    spectrum: WaveSpectrum,
}

/// coth(k h), 1 in deep water.
fn coth_kh(k: f64, depth: Option<f64>) -> f64 {
    match depth {
        Some(h) if k * h < 20.0 => 1.0 / (k * h).tanh(),
        _ => 1.0,
    }
}

impl WaveSpectrum {
    /// S(f) (m² per Hz) at `f` (Hz), before normalisation: Pierson–Moskowitz, times γ^r for
    /// JONSWAP; zero for a regular wave.
    fn shape(&self, f: f64) -> f64 {
        if f <= 0.0 {
            return 0.0;
        }
        let (hs, tp) = match *self {
            WaveSpectrum::Jonswap { hs, tp, .. } | WaveSpectrum::PiersonMoskowitz { hs, tp } => {
                (hs, tp)
            }
            WaveSpectrum::Regular { .. } => return 0.0,
        };
        let (w, wp) = (TAU * f, TAU / tp);
        let x = wp / w;
        let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) / w.powi(5) * (-1.25 * x.powi(4)).exp();
        let peak = match *self {
            WaveSpectrum::Jonswap { gamma, .. } => {
                let sigma = if w <= wp { 0.07 } else { 0.09 };
                gamma.powf((-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp())
            }
            _ => 1.0,
        };
        TAU * pm * peak
    }

    /// JONSWAP's normalisation: (H_s²/16) / ∫S dω, the peak enhancement's extra variance
    /// integrated where it is not negligible (γ^r − 1 < 1e-11 outside 0.5–2.5 f_p), by
    /// Simpson's rule on each side of the peak (whose σ jumps there).
    fn normalisation(&self) -> f64 {
        let WaveSpectrum::Jonswap { hs, tp, .. } = *self else {
            return 1.0;
        };
        let pm = WaveSpectrum::PiersonMoskowitz { hs, tp };
        let extra = |f: f64| self.shape(f) - pm.shape(f);
        let fp = 1.0 / tp;
        let pieces = 64;
        let mut e = 0.0;
        for (a, b) in [(0.5 * fp, fp), (fp, 2.5 * fp)] {
            let h = (b - a) / pieces as f64;
            e += (0..pieces)
                .map(|i| simpson(extra, a + i as f64 * h, a + (i + 1) as f64 * h))
                .sum::<f64>();
        }
        let m0 = hs * hs / 16.0;
        m0 / (m0 + e)
    }
}

impl WaveField {
    /// The waves `w` (checked by the world's rules), drawn from `seed`'s wave stream.
    pub fn new(w: &Waves, seed: u64) -> Self {
        let dir = |a: f64| Vector2::new(a.cos(), a.sin());
        let component = |amplitude: f64, omega: f64, direction, phase| {
            let k = wavenumber(omega, w.depth);
            WaveComponent {
                amplitude,
                omega,
                k,
                direction,
                phase,
                velocity_gain: amplitude * omega * coth_kh(k, w.depth),
                step: (0.0, omega),
            }
        };
        let norm = w.spectrum.normalisation();
        let components = match w.spectrum {
            WaveSpectrum::Regular {
                height,
                period,
                phase,
            } => vec![component(0.5 * height, TAU / period, dir(w.toward), phase)],
            spectrum => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(WAVE_STREAM);
                let (f_min, f_max, n) = w.band();
                let df = (f_max - f_min) / n as f64;
                (0..n)
                    .map(|i| {
                        // as the wind's gusts: one frequency at a random place in each bin, the
                        // bin's whole energy in its amplitude
                        let lo = f_min + i as f64 * df;
                        let f = lo + rng.random_range(0.0..1.0) * df;
                        let energy = norm * simpson(|f| spectrum.shape(f), lo, lo + df);
                        let phase = rng.random_range(0.0..TAU);
                        let theta = match w.spreading {
                            Some(s) => w.toward + spread(&mut rng, s),
                            None => w.toward,
                        };
                        component((2.0 * energy).sqrt(), TAU * f, dir(theta), phase)
                    })
                    .collect()
            }
        };
        WaveField {
            lanes: lanes(&components),
            components,
            long_crested: w.spreading.is_none(),
            avx2: has_avx2(),
            norm,
            spectrum: w.spectrum,
        }
    }

    /// The field as a plant stepping by `dt` (s) reads it: [`WaveField::at_hull`] gives the
    /// orbital velocity's mean rate over the step, (u(t + Δt) − u(t))/Δt, so that a body moved
    /// by the flow's inertia force follows the flow over whole steps instead of lagging it by
    /// half a step (an explicit step's error).
    pub fn with_step(mut self, dt: f64) -> Self {
        for c in &mut self.components {
            let (s, co) = (c.omega * dt).sin_cos();
            c.step = ((co - 1.0) / dt, s / dt);
        }
        self.lanes = lanes(&self.components);
        self
    }

    /// The components.
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// The one-sided spectrum S(f) realised (m² per Hz; normalised; zero for a regular wave).
    pub fn spectrum_density(&self, f: f64) -> f64 {
        self.norm * self.spectrum.shape(f)
    }

    /// The waves at point `p` (m) at time `t` (s).
    pub fn at(&self, p: Vector2<f64>, t: f64) -> WavePoint {
        let mut out = WavePoint::default();
        for c in &self.components {
            let (s, co) = (c.k * c.direction.dot(&p) - c.omega * t + c.phase).sin_cos();
            out.elevation += c.amplitude * co;
            out.velocity += (c.velocity_gain * co) * c.direction;
            out.acceleration += (c.velocity_gain * c.omega * s) * c.direction;
        }
        out
    }

    /// The orbital velocity at the surface at `p` (m) at time `t` (s), m/s, by the plant's
    /// fast loop (within 1e-15 of [`WaveField::at`]'s).
    pub fn velocity(&self, p: Vector2<f64>, t: f64) -> Vector2<f64> {
        self.flow(p, t).0
    }

    /// The orbital velocity at `p` at `t` and its rate (the mean over the coming step after
    /// [`WaveField::with_step`], as [`WaveField::at_hull`]'s): what a chain's segment reads.
    pub fn flow(&self, p: Vector2<f64>, t: f64) -> (Vector2<f64>, Vector2<f64>) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked when the field was made)
            return unsafe { self.flow_avx2(p, t) };
        }
        self.flow_sums(p, t)
    }

    /// The waves at a hull's centre `p` at time `t` (the acceleration the mean over the coming
    /// step after [`WaveField::with_step`]), and the slow drift force (N, world frame)
    /// on the hull of drift `d` at `heading`: with Tᵢ = ½ρ g Rᵢ² Bᵢ(heading) each component's
    /// mean drift per unit amplitude squared and θᵢ its phase at `p`, Newman's approximation
    /// Tᵢⱼ = (Tᵢ dᵢ + Tⱼ dⱼ)/2 of the difference-frequency transfer function, so that
    /// Σᵢⱼ aᵢaⱼ cos(θᵢ − θⱼ) Tᵢⱼ = Re[(Σ Tᵢ aᵢ e^{iθᵢ} dᵢ) · conj(Σ aⱼ e^{iθⱼ})], one pass over
    /// the components with no square root; its mean is Σ Tᵢ aᵢ² dᵢ, the regular wave's
    /// ½ρ g R² B a² along d.
    pub fn at_hull(
        &self,
        p: Vector2<f64>,
        t: f64,
        heading: f64,
        d: &HullDrift,
    ) -> (WavePoint, Vector2<f64>) {
        let (sh, ch) = heading.sin_cos();
        let sum = |v: &[f64]| v.iter().sum::<f64>();
        match (self.long_crested, self.components.first()) {
            (true, Some(c)) => {
                // one direction d and one width B for all: the vector sums are scalar sums
                // times d
                let d0 = c.direction;
                let b = hull_width(&d.shape, sh, ch, d0.x, d0.y);
                let [eta, etas, u, a, qr, qi] = self.crested(p, t, &d.gain);
                let (pr, pi) = (sum(&eta), sum(&etas));
                let out = WavePoint {
                    elevation: pr,
                    velocity: sum(&u) * d0,
                    acceleration: sum(&a) * d0,
                };
                (out, (b * (sum(&qr) * pr + sum(&qi) * pi)) * d0)
            }
            _ => {
                let [eta, etas, ux, uy, ax, ay, qrx, qry, qix, qiy] =
                    self.spread(p, t, &d.gain, heading, &d.shape);
                let (pr, pi) = (sum(&eta), sum(&etas));
                let out = WavePoint {
                    elevation: pr,
                    velocity: Vector2::new(sum(&ux), sum(&uy)),
                    acceleration: Vector2::new(sum(&ax), sum(&ay)),
                };
                let drift = Vector2::new(
                    sum(&qrx) * pr + sum(&qix) * pi,
                    sum(&qry) * pr + sum(&qiy) * pi,
                );
                (out, drift)
            }
        }
    }
}

/// A direction offset (rad) drawn from D(Δ) ∝ cos^{2s}(Δ/2) on (−π, π], by rejection.
fn spread(rng: &mut ChaCha8Rng, s: f64) -> f64 {
    loop {
        let delta = rng.random_range(-PI..PI);
        let accept = (0.5 * delta).cos().powf(2.0 * s);
        if rng.random_range(0.0..1.0) < accept {
            return delta;
        }
    }
}

/// What one hull's slow drift takes from each component: ½ρ g Rᵢ² aᵢ per component (in
/// the lanes' order and padding), and the
/// hull's width across a wave at body-frame angle γ, B(γ) = s₀|sin γ| + s₁|cos γ| + s₂ (a box
/// L|sin γ| + W|cos γ|, a capsule (L − W)|sin γ| + W, a disc 2r).
#[derive(Debug, Clone, PartialEq)]
pub struct HullDrift {
    gain: Vec<f64>,
    shape: [f64; 3],
}

impl HullDrift {
    /// The drift of a hull `hull` of rigid mass `mass` (kg) with drift spec `d` (defaults when
    /// none) in the sea `field`: Rᵢ² = reflection² (1 − e^{−2 kᵢ draft}), the draft by default
    /// m / (ρ A).
    pub fn new(field: &WaveField, hull: &Hull, mass: f64, d: Option<&WaveDrift>) -> Self {
        let d = d.copied().unwrap_or_default();
        let draft = d
            .draft
            .unwrap_or_else(|| mass / (RHO_WATER * hull_area(hull)));
        let mut gain: Vec<f64> = field
            .components
            .iter()
            .map(|c| {
                let r2 = d.reflection * d.reflection * (1.0 - (-2.0 * c.k * draft).exp());
                0.5 * RHO_WATER * GRAVITY * r2 * c.amplitude
            })
            .collect();
        // padded as the lanes are
        gain.resize(field.lanes.len() * LANES, 0.0);
        let shape = match *hull {
            Hull::Box { length, width } => [length, width, 0.0],
            Hull::Capsule { length, width } => [length - width, 0.0, width],
            Hull::Circle { radius } => [0.0, 0.0, 2.0 * radius],
        };
        HullDrift { gain, shape }
    }
}
