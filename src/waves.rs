//! The waves: a sea state realised as a sum of linear waves (Airy), each with its own
//! frequency, direction, wavenumber and seeded phase, evaluated as a field wherever a body or a
//! chain node is — the surface elevation, the orbital velocity and its local acceleration at
//! the surface — and the slow drift force each hull feels (wall-sided reflection per
//! component, slowly varying by Newman's approximation). Spec and rules in `world::waves`; the
//! model, its formulas, its regimes and its sources in `docs/sea.md`.
//!
//! The realisation draws from the seed's own ChaCha8 stream ([`WAVE_STREAM`]): the same world
//! and seed give the same sea. Evaluating the field is one sine–cosine pair per component,
//! with no allocation.

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

use crate::chain::RHO_WATER;
pub use crate::world::wavenumber;
use crate::world::{hull_area, simpson, Hull, WaveDrift, WaveSpectrum, Waves, GRAVITY};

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

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn flow_avx2(&self, p: Vector2<f64>, t: f64) -> (Vector2<f64>, Vector2<f64>) {
        self.flow_sums(p, t)
    }

    #[inline(always)]
    fn flow_sums(&self, p: Vector2<f64>, t: f64) -> (Vector2<f64>, Vector2<f64>) {
        let z = [0.0; LANES];
        let (mut ux, mut uy, mut ax, mut ay) = (z, z, z, z);
        for l in &self.lanes {
            for j in 0..LANES {
                let (s, co) = sincos(l.kx[j] * p.x + l.ky[j] * p.y - l.omega[j] * t + l.phase[j]);
                let u = l.gain[j] * co;
                ux[j] += u * l.dx[j];
                uy[j] += u * l.dy[j];
                let a = l.gain[j] * (co * l.step0[j] + s * l.step1[j]);
                ax[j] += a * l.dx[j];
                ay[j] += a * l.dy[j];
            }
        }
        let sum = |v: [f64; LANES]| v.iter().sum::<f64>();
        (
            Vector2::new(sum(ux), sum(uy)),
            Vector2::new(sum(ax), sum(ay)),
        )
    }

    /// The waves at a hull's centre `p` at time `t` (the acceleration the mean over the coming
    /// step after [`WaveField::with_step`]), and the slow drift force (N, world frame)
    /// on the hull of drift `d` at `heading`: with cᵢ = √(Tᵢ) aᵢ, Tᵢ = ½ρ g Rᵢ² Bᵢ(heading),
    /// and θᵢ each component's phase at `p`, Newman's approximation Σᵢⱼ cᵢcⱼ cos(θᵢ − θⱼ)
    /// (dᵢ + dⱼ)/2 = Re[(Σ cᵢ e^{iθᵢ} dᵢ) · conj(Σ cⱼ e^{iθⱼ})], one pass over the
    /// components; its mean is Σ Tᵢ aᵢ² dᵢ, the regular wave's ½ρ g R² B a² along d.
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
                // times d, and Σᵢⱼ cᵢcⱼ cos(θᵢ − θⱼ) d = B |Σ √(Tᵢ/B) aᵢ e^{iθᵢ}|² d
                let d0 = c.direction;
                let b = hull_width(&d.shape, sh, ch, d0.x, d0.y);
                let [eta, u, a, pr, pi] = self.crested(p, t, &d.gain);
                let (pr, pi) = (b * sum(&pr), b * sum(&pi));
                let out = WavePoint {
                    elevation: sum(&eta),
                    velocity: sum(&u) * d0,
                    acceleration: sum(&a) * d0,
                };
                (out, (pr * pr + pi * pi) * d0)
            }
            _ => {
                let [eta, ux, uy, ax, ay, pr, pi, qrx, qry, qix, qiy] =
                    self.spread(p, t, &d.gain, heading, &d.shape);
                let (pr, pi) = (sum(&pr), sum(&pi));
                let out = WavePoint {
                    elevation: sum(&eta),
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

    /// [`WaveField::crested_sums`], in AVX2 where the CPU has it.
    fn crested(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 5] {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked when the field was made)
            return unsafe { self.crested_avx2(p, t, gain) };
        }
        self.crested_sums(p, t, gain)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn crested_avx2(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 5] {
        self.crested_sums(p, t, gain)
    }

    /// [`WaveField::hull_sums`] for a hull at `heading` of width coefficients `shape`, in AVX2
    /// where the CPU has it.
    fn spread(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 11] {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked when the field was made)
            return unsafe { self.spread_avx2(p, t, gain, heading, shape) };
        }
        self.hull_sums(p, t, gain, heading, shape)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn spread_avx2(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 11] {
        self.hull_sums(p, t, gain, heading, shape)
    }

    /// The lane sums of [`WaveField::at_hull`] in a long-crested sea: η, the speed along the
    /// waves and its mean rate over the step, and Σ √(Tᵢ/B) aᵢ e^{iθᵢ}.
    #[inline(always)]
    fn crested_sums(&self, p: Vector2<f64>, t: f64, gain: &[f64]) -> [[f64; LANES]; 5] {
        let z = [0.0; LANES];
        let (mut eta, mut u, mut a, mut pr, mut pi) = (z, z, z, z, z);
        for (l, gains) in self.lanes.iter().zip(gain.chunks_exact(LANES)) {
            for j in 0..LANES {
                let (s, co) = sincos(l.kx[j] * p.x + l.ky[j] * p.y - l.omega[j] * t + l.phase[j]);
                eta[j] += l.amplitude[j] * co;
                u[j] += l.gain[j] * co;
                a[j] += l.gain[j] * (co * l.step0[j] + s * l.step1[j]);
                pr[j] += gains[j] * co;
                pi[j] += gains[j] * s;
            }
        }
        [eta, u, a, pr, pi]
    }

    /// The lane sums of [`WaveField::at_hull`]: η, u, ∂u/∂t (mean over the step), and the drift's
    /// Σ cᵢ e^{iθᵢ} and Σ cᵢ e^{iθᵢ} dᵢ, with √B from `width(dx, dy)`.
    #[inline(always)]
    fn hull_sums(
        &self,
        p: Vector2<f64>,
        t: f64,
        gain: &[f64],
        heading: f64,
        shape: &[f64; 3],
    ) -> [[f64; LANES]; 11] {
        let (sh, ch) = heading.sin_cos();
        let z = [0.0; LANES];
        let (mut eta, mut ux, mut uy, mut ax, mut ay) = (z, z, z, z, z);
        let (mut pr, mut pi, mut qrx, mut qry, mut qix, mut qiy) = (z, z, z, z, z, z);
        for (l, gains) in self.lanes.iter().zip(gain.chunks_exact(LANES)) {
            for j in 0..LANES {
                let (s, co) = sincos(l.kx[j] * p.x + l.ky[j] * p.y - l.omega[j] * t + l.phase[j]);
                let (dx, dy) = (l.dx[j], l.dy[j]);
                eta[j] += l.amplitude[j] * co;
                let u = l.gain[j] * co;
                ux[j] += u * dx;
                uy[j] += u * dy;
                // cos(θ − ωΔt) − cos θ = cos θ (cos ωΔt − 1) + sin θ sin ωΔt
                let a = l.gain[j] * (co * l.step0[j] + s * l.step1[j]);
                ax[j] += a * dx;
                ay[j] += a * dy;
                let g = gains[j] * hull_width(shape, sh, ch, dx, dy);
                let (gc, gs) = (g * co, g * s);
                pr[j] += gc;
                pi[j] += gs;
                qrx[j] += gc * dx;
                qry[j] += gc * dy;
                qix[j] += gs * dx;
                qiy[j] += gs * dy;
            }
        }
        [eta, ux, uy, ax, ay, pr, pi, qrx, qry, qix, qiy]
    }
}

/// √B of a hull of width coefficients `shape` at heading (sin, cos) = (`sh`, `ch`) across a wave
/// travelling along (`dx`, `dy`): B(γ) at the wave's body-frame angle γ.
#[inline(always)]
fn hull_width(shape: &[f64; 3], sh: f64, ch: f64, dx: f64, dy: f64) -> f64 {
    let (cg, sg) = (dx * ch + dy * sh, dy * ch - dx * sh);
    (shape[0] * sg.abs() + shape[1] * cg.abs() + shape[2]).sqrt()
}

/// Whether the CPU has AVX2.
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Components per lane of the hot loop: eight independent sums, which the compiler keeps in
/// vector registers (a float sum in one accumulator cannot be reordered, so is not vectorised;
/// eight measured faster than four with AVX2, slower without: 2.9 against 3.1 µs a step, 9.2
/// against 7.1, for 64 components on nine hulls).
const LANES: usize = 8;

/// [`LANES`] components, structure of arrays.
#[derive(Debug, Clone, PartialEq, Default)]
struct Lane {
    kx: [f64; LANES],
    ky: [f64; LANES],
    omega: [f64; LANES],
    phase: [f64; LANES],
    amplitude: [f64; LANES],
    gain: [f64; LANES],
    dx: [f64; LANES],
    dy: [f64; LANES],
    step0: [f64; LANES],
    step1: [f64; LANES],
}

/// The components in lanes, the last padded with zero-amplitude components.
fn lanes(components: &[WaveComponent]) -> Vec<Lane> {
    components
        .chunks(LANES)
        .map(|chunk| {
            let mut l = Lane::default();
            for (j, c) in chunk.iter().enumerate() {
                l.kx[j] = c.k * c.direction.x;
                l.ky[j] = c.k * c.direction.y;
                l.omega[j] = c.omega;
                l.phase[j] = c.phase;
                l.amplitude[j] = c.amplitude;
                l.gain[j] = c.velocity_gain;
                l.dx[j] = c.direction.x;
                l.dy[j] = c.direction.y;
                (l.step0[j], l.step1[j]) = c.step;
            }
            l
        })
        .collect()
}

/// (sin x, cos x) without branches, so that the hot loop vectorises (the library's pair of
/// calls costs ~29 ns here, this ~9 ns within a lane): x reduced by the nearest multiple q of
/// π/2 in three parts (Cody–Waite, fdlibm's split of π/2: exact products up to |q| ~ 2²⁰), then
/// fdlibm's minimax kernels on |r| ≤ π/4 (by Estrin's scheme), the quadrant from q's low bits. Within 2.3e-16 of
/// the library's on |x| ≤ 3e5 (tested), far below what linear wave theory resolves.
#[inline(always)]
pub fn sincos(x: f64) -> (f64, f64) {
    const PIO2_1: f64 = 1.570_796_326_734_125_6;
    const PIO2_2: f64 = 6.077_100_506_303_966e-11;
    const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;
    // 1.5 · 2⁵²: adding it rounds to an integer, held in the low bits of the mantissa
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let qs = x * std::f64::consts::FRAC_2_PI + SHIFT;
    let bits = qs.to_bits();
    let q = qs - SHIFT;
    let r = ((x - q * PIO2_1) - q * PIO2_2) - q * PIO2_3;
    // the kernels' polynomials by Estrin's scheme: a third of Horner's chain of dependent
    // operations, so that the lanes do not wait on each other
    let z = r * r;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let ps = (-1.666_666_666_666_663_2e-1 + z * 8.333_333_333_322_49e-3)
        + z2 * (-1.984_126_982_985_795e-4 + z * 2.755_731_370_707_006_8e-6)
        + z4 * (-2.505_076_025_340_686_3e-8 + z * 1.589_690_995_211_55e-10);
    let pc = (4.166_666_666_666_66e-2 + z * -1.388_888_888_887_411e-3)
        + z2 * (2.480_158_728_947_673e-5 + z * -2.755_731_435_139_066_3e-7)
        + z4 * (2.087_572_321_298_175e-9 + z * -1.135_964_755_778_819_5e-11);
    let sin = r + (r * z) * ps;
    let cos = (1.0 - 0.5 * z) + z2 * pc;
    let odd = bits & 1 == 1;
    let (s, c) = (if odd { cos } else { sin }, if odd { sin } else { cos });
    // sin is negated in quadrants 2 and 3, cos in quadrants 1 and 2
    let s_sign = ((bits >> 1) & 1) << 63;
    let c_sign = (((bits + 1) >> 1) & 1) << 63;
    (
        f64::from_bits(s.to_bits() ^ s_sign),
        f64::from_bits(c.to_bits() ^ c_sign),
    )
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

/// What one hull's slow drift takes from each component: √(½ρ g Rᵢ²) aᵢ per component (in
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
                (0.5 * RHO_WATER * GRAVITY * r2).sqrt() * c.amplitude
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 loop and the portable one give the same bits: logs do not depend on the CPU.
    #[test]
    fn the_vector_loop_gives_the_portable_loops_bits() {
        for spreading in [None, Some(6.0)] {
            let w = Waves {
                spectrum: WaveSpectrum::Jonswap {
                    hs: 0.01,
                    tp: 0.8,
                    gamma: 3.3,
                },
                toward: 0.7,
                spreading,
                components: Some(61),
                f_min: None,
                f_max: None,
                depth: Some(0.4),
            };
            let fast = WaveField::new(&w, 9).with_step(1.0 / 240.0);
            let mut portable = fast.clone();
            portable.avx2 = false;
            let hull = Hull::Box {
                length: 0.15,
                width: 0.1,
            };
            let d = HullDrift::new(&fast, &hull, 0.1, None);
            for (x, y, t, h) in [(0.0, 0.0, 0.0, 0.0), (1.3, -0.4, 77.1, 2.0)] {
                let p = Vector2::new(x, y);
                let (a, fa) = fast.at_hull(p, t, h, &d);
                let (b, fb) = portable.at_hull(p, t, h, &d);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&[
                        a.elevation,
                        a.velocity.x,
                        a.velocity.y,
                        a.acceleration.x,
                        fa.x,
                        fa.y
                    ]),
                    bits(&[
                        b.elevation,
                        b.velocity.x,
                        b.velocity.y,
                        b.acceleration.x,
                        fb.x,
                        fb.y
                    ])
                );
                let (va, vb) = (fast.velocity(p, t), portable.velocity(p, t));
                assert_eq!(bits(&[va.x, va.y]), bits(&[vb.x, vb.y]));
            }
        }
    }
}
