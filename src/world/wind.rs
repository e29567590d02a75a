//! The wind section of a world (`[wind]`) and each body's windage (`windage` on the load and
//! on a vehicle): the spec, its defaults and its rules. The forces and the gust realisation
//! are in `src/wind.rs`; the model and its sources in `docs/sea.md`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::hull::hull_aabb;
use super::{Hull, Pose2};

/// Largest number of gust components (each is a cosine evaluated every step).
pub const MAX_GUST_COMPONENTS: usize = 4096;

/// Wind over the water: a mean wind of `speed` blowing toward `toward`, and, with `gusts`,
/// a fluctuation of its speed along that direction drawn from a spectrum. Uniform in space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// Mean wind speed (m/s, ≥ 0).
    pub speed: f64,
    /// Direction the wind blows toward (rad, counter-clockwise from east): `toward = 0` is a
    /// wind from the west, π/2 a wind from the south.
    pub toward: f64,
    /// Air density (kg/m³); 1.225 (sea level, 15 °C) when omitted.
    #[serde(default = "air_density")]
    pub density: f64,
    /// Gusts along the mean direction; a steady wind when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gusts: Option<WindGusts>,
}

fn air_density() -> f64 {
    1.225
}

/// The gusts' spectrum and how it is realised: `components` cosines at frequencies one to a
/// bin of equal width in [`f_min`, `f_max`] (each at a seeded random place in its bin), each
/// with the amplitude √(2 ∫S df) of its bin's energy and a seeded random phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WindGusts {
    /// The spectrum of the speed fluctuation.
    pub spectrum: GustSpectrum,
    /// Number of components (1 to 4096); 64 when omitted.
    #[serde(default = "default_components")]
    pub components: usize,
    /// Lowest frequency realised (Hz, > 0); 0.005 when omitted.
    #[serde(default = "default_f_min")]
    pub f_min: f64,
    /// Highest frequency realised (Hz, > f_min); 2.0 when omitted.
    #[serde(default = "default_f_max")]
    pub f_max: f64,
}

fn default_components() -> usize {
    64
}
fn default_f_min() -> f64 {
    0.005
}
fn default_f_max() -> f64 {
    2.0
}

/// A one-sided spectrum S(f) of the wind speed's fluctuation (m²/s² per Hz).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GustSpectrum {
    /// Harris (1971): S(f) = 4 κ L U / (2 + (L f / U)²)^(5/6), U the mean speed.
    Harris {
        /// Length scale L (m); 1800 when omitted.
        #[serde(default = "harris_length")]
        length: f64,
        /// Surface drag coefficient κ; 0.0026 when omitted.
        #[serde(default = "harris_kappa")]
        surface_drag: f64,
    },
}

fn harris_length() -> f64 {
    1800.0
}
fn harris_kappa() -> f64 {
    0.0026
}

/// A body's windage: the areas the wind acts on and their coefficients. The force, in the
/// body frame, on the wind's velocity relative to the body (uᵣ, vᵣ) of magnitude Vᵣ:
/// X = ½ρ c_x A_F Vᵣ uᵣ, Y = ½ρ c_y A_L Vᵣ vᵣ, and N = `center` · Y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Windage {
    /// Frontal projected area above the water A_F (m²); by default the hull's width × its
    /// default height above the water (half its width).
    #[serde(default)]
    pub frontal_area: Option<f64>,
    /// Lateral projected area above the water A_L (m²); by default the hull's length × half
    /// its width.
    #[serde(default)]
    pub lateral_area: Option<f64>,
    /// Surge coefficient c_x; 0.6 when omitted.
    #[serde(default = "default_cx")]
    pub cx: f64,
    /// Sway coefficient c_y; 0.8 when omitted.
    #[serde(default = "default_cy")]
    pub cy: f64,
    /// Body-frame x of the lateral force's line of action (m; > 0 ahead of the centre), which
    /// makes the yaw moment N = center · Y; 0 when omitted.
    #[serde(default)]
    pub center: f64,
}

fn default_cx() -> f64 {
    0.6
}
fn default_cy() -> f64 {
    0.8
}

impl Default for Windage {
    fn default() -> Self {
        Windage {
            frontal_area: None,
            lateral_area: None,
            cx: default_cx(),
            cy: default_cy(),
            center: 0.0,
        }
    }
}

/// A windage with its areas resolved against a hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedWindage {
    /// A_F (m²).
    pub frontal_area: f64,
    /// A_L (m²).
    pub lateral_area: f64,
    /// c_x.
    pub cx: f64,
    /// c_y.
    pub cy: f64,
    /// x of the lateral force's line of action (m).
    pub center: f64,
}

impl Windage {
    /// The areas stated, or the defaults of `hull` (its body-frame extent: length along x,
    /// width along y, and a height above the water of half the width).
    pub fn resolve(w: Option<&Windage>, hull: &Hull) -> ResolvedWindage {
        let w = w.copied().unwrap_or_default();
        let b = hull_aabb(hull, &Pose2::default());
        let (length, width) = (b[2] - b[0], b[3] - b[1]);
        let height = 0.5 * width;
        ResolvedWindage {
            frontal_area: w.frontal_area.unwrap_or(width * height),
            lateral_area: w.lateral_area.unwrap_or(length * height),
            cx: w.cx,
            cy: w.cy,
            center: w.center,
        }
    }
}

/// The rules of `[wind]` and of a body's windage: (field path, rule) pairs.
pub(super) fn validate(
    wind: Option<&Wind>,
    windages: &[(String, Option<&Windage>)],
    o: &mut Vec<(String, String)>,
) {
    let finite_nonneg = |o: &mut Vec<(String, String)>, path: String, v: f64| {
        if !(v.is_finite() && v >= 0.0) {
            o.push((path, format!("must be a finite number >= 0 (got {v})")));
        }
    };
    let finite_pos = |o: &mut Vec<(String, String)>, path: String, v: f64| {
        if !(v.is_finite() && v > 0.0) {
            o.push((path, format!("must be a finite number > 0 (got {v})")));
        }
    };
    if let Some(w) = wind {
        finite_nonneg(o, "wind.speed".into(), w.speed);
        if w.speed > 100.0 {
            o.push((
                "wind.speed".into(),
                format!(
                    "must be at most 100 m/s (got {}): beyond any sea state",
                    w.speed
                ),
            ));
        }
        if !w.toward.is_finite() {
            o.push((
                "wind.toward".into(),
                format!("must be finite (got {})", w.toward),
            ));
        }
        finite_pos(o, "wind.density".into(), w.density);
        if let Some(g) = &w.gusts {
            if !(1..=MAX_GUST_COMPONENTS).contains(&g.components) {
                o.push((
                    "wind.gusts.components".into(),
                    format!(
                        "must be in 1..={MAX_GUST_COMPONENTS} (got {})",
                        g.components
                    ),
                ));
            }
            finite_pos(o, "wind.gusts.f_min".into(), g.f_min);
            if !(g.f_max.is_finite() && g.f_max > g.f_min) {
                o.push((
                    "wind.gusts.f_max".into(),
                    format!("must be finite and > f_min = {} (got {})", g.f_min, g.f_max),
                ));
            }
            if w.speed <= 0.0 {
                o.push((
                    "wind.gusts".into(),
                    "the spectrum scales with the mean speed: gusts need wind.speed > 0".into(),
                ));
            }
            let GustSpectrum::Harris {
                length,
                surface_drag,
            } = g.spectrum;
            finite_pos(o, "wind.gusts.spectrum.length".into(), length);
            finite_pos(o, "wind.gusts.spectrum.surface_drag".into(), surface_drag);
        }
    }
    for (path, w) in windages {
        let Some(w) = w else { continue };
        if let Some(a) = w.frontal_area {
            finite_nonneg(o, format!("{path}.frontal_area"), a);
        }
        if let Some(a) = w.lateral_area {
            finite_nonneg(o, format!("{path}.lateral_area"), a);
        }
        finite_nonneg(o, format!("{path}.cx"), w.cx);
        finite_nonneg(o, format!("{path}.cy"), w.cy);
        if !w.center.is_finite() {
            o.push((
                format!("{path}.center"),
                format!("must be finite (got {})", w.center),
            ));
        }
    }
}

/// ∫ₐᵇ f by Simpson's rule on 16 intervals: a spectrum's energy in one bin (the wind's gusts'
/// and the waves').
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 16;
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|k| f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + inner + f(b)) * h / 3.0
}
