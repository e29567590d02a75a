//! The waves on the water (`[water.waves]`) and each body's wave drift (`wave_drift` on the
//! load and on a vehicle): the spec, its defaults and its rules. The realisation, the orbital
//! field and the forces are in `src/waves.rs`; the model and its sources in `docs/sea.md`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::Hull;

/// Largest number of wave components (each is a cosine evaluated per body every step).
pub const MAX_WAVE_COMPONENTS: usize = 4096;

/// Gravity (m/s²) of the waves' dispersion and drift forces.
pub const GRAVITY: f64 = 9.81;

/// Steepest wave linear theory is asked for: H/λ at the breaking limit 1/7 (Michell 1893).
pub const MAX_STEEPNESS: f64 = 1.0 / 7.0;

/// A sea state: a spectrum realised as `components` linear waves travelling toward `toward`
/// (spread over directions with `spreading`), drawn from the world's seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Waves {
    /// The spectrum (JONSWAP, Pierson–Moskowitz, or one regular wave).
    pub spectrum: WaveSpectrum,
    /// Main direction the waves travel toward (rad, counter-clockwise from east).
    pub toward: f64,
    /// Directional spreading s of D(θ) ∝ cos^{2s}((θ − toward)/2) (Longuet-Higgins et al.
    /// 1963; 1–100, larger is narrower): each component travels in its own direction drawn
    /// from D. Long-crested (every component toward `toward`) when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spreading: Option<f64>,
    /// Number of components (1 to 4096); 64 when omitted. Not for a regular wave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
    /// Lowest frequency realised (Hz); 0.5/tp when omitted. Not for a regular wave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_min: Option<f64>,
    /// Highest frequency realised (Hz); 4/tp when omitted. Not for a regular wave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_max: Option<f64>,
    /// Water depth (m) of the dispersion relation ω² = g k tanh(k h); deep water when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
}

/// A one-sided wave spectrum, or one regular wave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WaveSpectrum {
    /// JONSWAP (Hasselmann et al. 1973): the Pierson–Moskowitz shape times the peak
    /// enhancement γ^exp(−(ω−ω_p)²/(2σ²ω_p²)), σ = 0.07 below the peak and 0.09 above,
    /// normalised so that its variance is exactly hs²/16.
    Jonswap {
        /// Significant wave height H_s = 4√m₀ (m).
        hs: f64,
        /// Peak period T_p (s).
        tp: f64,
        /// Peak enhancement factor γ (1–10); 3.3 when omitted.
        #[serde(default = "default_gamma")]
        gamma: f64,
    },
    /// Pierson–Moskowitz in its two-parameter (Bretschneider, ITTC) form:
    /// S(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴), variance hs²/16.
    PiersonMoskowitz {
        /// Significant wave height H_s (m).
        hs: f64,
        /// Peak period T_p (s).
        tp: f64,
    },
    /// One regular (monochromatic) linear wave, η = (H/2) cos(k·x − ωt + phase).
    Regular {
        /// Wave height H, crest to trough (m).
        height: f64,
        /// Period T (s).
        period: f64,
        /// Phase (rad); 0 when omitted (a crest at the origin at t = 0).
        #[serde(default)]
        phase: f64,
    },
}

fn default_gamma() -> f64 {
    3.3
}

impl WaveSpectrum {
    /// The peak (or the regular wave's) period (s).
    pub fn peak_period(&self) -> f64 {
        match *self {
            WaveSpectrum::Jonswap { tp, .. } | WaveSpectrum::PiersonMoskowitz { tp, .. } => tp,
            WaveSpectrum::Regular { period, .. } => period,
        }
    }
}

impl Waves {
    /// The realised band [f_min, f_max] (Hz) and number of components of a spectrum.
    pub fn band(&self) -> (f64, f64, usize) {
        let tp = self.spectrum.peak_period();
        (
            self.f_min.unwrap_or(0.5 / tp),
            self.f_max.unwrap_or(4.0 / tp),
            self.components.unwrap_or(64),
        )
    }
}

/// What the waves' slow drift acts on, per body: the wall-sided reflection formula
/// F = ½ ρ g R² B a² per component, with B the hull's width across the wave and
/// R² = reflection² · (1 − e^{−2 k draft}) (Wiegel's energy-flux transmission past a barrier).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaveDrift {
    /// Reflection coefficient in [0, 1] of the hull's side for short waves; 1 when omitted,
    /// 0 for no drift force.
    #[serde(default = "one")]
    pub reflection: f64,
    /// Draft (m); by default the mass's displacement spread over the hull's waterplane,
    /// m / (ρ A).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draft: Option<f64>,
}

fn one() -> f64 {
    1.0
}

impl Default for WaveDrift {
    fn default() -> Self {
        WaveDrift {
            reflection: 1.0,
            draft: None,
        }
    }
}

/// The wavenumber k (rad/m) of angular frequency `omega` in water of `depth` (m; deep when
/// none): the root of ω² = g k tanh(k h) by Newton's method from above (the function is concave
/// in k, so the iterates decrease monotonically onto the root).
pub fn wavenumber(omega: f64, depth: Option<f64>) -> f64 {
    let deep = omega * omega / GRAVITY;
    let Some(h) = depth else { return deep };
    // start above the root: max of the deep and the shallow-water wavenumbers
    let mut k = deep.max(omega / (GRAVITY * h).sqrt());
    for _ in 0..100 {
        let th = (k * h).tanh();
        let f = GRAVITY * k * th - omega * omega;
        let df = GRAVITY * (th + k * h * (1.0 - th * th));
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// The hull's waterplane area (m²).
pub fn hull_area(h: &Hull) -> f64 {
    match *h {
        Hull::Box { length, width } => length * width,
        Hull::Capsule { length, width } => {
            (length - width) * width + 0.25 * std::f64::consts::PI * width * width
        }
        Hull::Circle { radius } => std::f64::consts::PI * radius * radius,
    }
}

/// The rules of `[water.waves]` and of each body's `wave_drift`, given the step `dt`: (field
/// path, rule) pairs.
pub(super) fn validate(
    waves: Option<&Waves>,
    drifts: &[(String, Option<&WaveDrift>)],
    dt: f64,
    o: &mut Vec<(String, String)>,
) {
    let pos = |o: &mut Vec<(String, String)>, path: &str, v: f64| {
        let ok = v.is_finite() && v > 0.0;
        if !ok {
            o.push((
                path.into(),
                format!("must be a finite number > 0 (got {v})"),
            ));
        }
        ok
    };
    if let Some(w) = waves {
        if !w.toward.is_finite() {
            o.push((
                "water.waves.toward".into(),
                format!("must be finite (got {})", w.toward),
            ));
        }
        let depth_ok = match w.depth {
            Some(d) => pos(o, "water.waves.depth", d),
            None => true,
        };
        if let Some(s) = w.spreading {
            if !(s.is_finite() && (1.0..=100.0).contains(&s)) {
                o.push((
                    "water.waves.spreading".into(),
                    format!("must be in [1, 100] (got {s}); omit it for long-crested waves"),
                ));
            }
        }
        let sp = "water.waves.spectrum";
        let (h, t, h_path, t_path) = match w.spectrum {
            WaveSpectrum::Jonswap { hs, tp, gamma } => {
                if !(gamma.is_finite() && (1.0..=10.0).contains(&gamma)) {
                    o.push((
                        format!("{sp}.gamma"),
                        format!("must be in [1, 10] (got {gamma})"),
                    ));
                }
                (hs, tp, "hs", "tp")
            }
            WaveSpectrum::PiersonMoskowitz { hs, tp } => (hs, tp, "hs", "tp"),
            WaveSpectrum::Regular {
                height,
                period,
                phase,
            } => {
                if !phase.is_finite() {
                    o.push((
                        format!("{sp}.phase"),
                        format!("must be finite (got {phase})"),
                    ));
                }
                for (name, set) in [
                    ("components", w.components.is_some()),
                    ("f_min", w.f_min.is_some()),
                    ("f_max", w.f_max.is_some()),
                    ("spreading", w.spreading.is_some()),
                ] {
                    if set {
                        o.push((
                            format!("water.waves.{name}"),
                            "a regular wave is one component in one direction: omit it".into(),
                        ));
                    }
                }
                (height, period, "height", "period")
            }
        };
        let h_ok = pos(o, &format!("{sp}.{h_path}"), h);
        let t_ok = pos(o, &format!("{sp}.{t_path}"), t);
        if h_ok && t_ok && depth_ok {
            // the peak wave's length from the dispersion relation
            let omega = std::f64::consts::TAU / t;
            let k = wavenumber(omega, w.depth);
            let lambda = std::f64::consts::TAU / k;
            if h / lambda > MAX_STEEPNESS {
                o.push((
                    format!("{sp}.{h_path}"),
                    format!(
                        "{h} m on a {lambda:.4} m wave (period {t} s) is steeper than the breaking \
                         limit H/λ = 1/7: linear waves do not exist there"
                    ),
                ));
            }
        }
        if !matches!(w.spectrum, WaveSpectrum::Regular { .. }) && t_ok {
            let (f_min, f_max, n) = w.band();
            if !(1..=MAX_WAVE_COMPONENTS).contains(&n) {
                o.push((
                    "water.waves.components".into(),
                    format!("must be in 1..={MAX_WAVE_COMPONENTS} (got {n})"),
                ));
            }
            let lo_ok = pos(o, "water.waves.f_min", f_min);
            if lo_ok && !(f_max.is_finite() && f_max > f_min) {
                o.push((
                    "water.waves.f_max".into(),
                    format!("must be finite and > f_min = {f_min} (got {f_max})"),
                ));
            }
        }
        // the step must resolve the shortest wave: ten steps to its period at least
        let f_top = match w.spectrum {
            WaveSpectrum::Regular { period, .. } => 1.0 / period,
            _ => w.band().1,
        };
        if f_top.is_finite() && dt.is_finite() && dt > 0.0 && f_top * dt > 0.1 {
            o.push((
                "water.waves".into(),
                format!(
                    "the shortest wave ({f_top} Hz) gets {:.1} steps of dt = {dt} s a period: at \
                     least 10 are needed (lower f_max or dt)",
                    1.0 / (f_top * dt)
                ),
            ));
        }
    }
    for (path, d) in drifts {
        let Some(d) = d else { continue };
        if !(d.reflection.is_finite() && (0.0..=1.0).contains(&d.reflection)) {
            o.push((
                format!("{path}.reflection"),
                format!("must be in [0, 1] (got {})", d.reflection),
            ));
        }
        if let Some(dr) = d.draft {
            pos(o, &format!("{path}.draft"), dr);
        }
    }
}
