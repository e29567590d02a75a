//! Reference trajectories for the towed load in the plane, with analytic derivatives up to the
//! third (jerk), and the unicycle quantities (heading, speed, turn rate and their rates) that
//! controllers track. A [`ReferenceSpec`] is the `[reference]` table of a world file; its
//! [`sample`](ReferenceSpec::sample) is a pure, allocation-free function of time.
//!
//! Frame: x east, y north, heading counter-clockwise from +x; SI units, radians.
//!
//! This file owns the [`ReferenceSpec`] (the `[reference]` table), its [`ReferenceSample`] and
//! sampling, and the readers of exact-length arrays the world format uses. The closed cubic
//! spline's math is in `spline`, the semantic rules ([`ReferenceSpec::validate`]) in `rules`,
//! and the exact bounding box of a path ([`ReferenceSpec::bounds`]) in `bounds`.

mod bounds;
mod rules;
mod spline;

use std::f64::consts::{PI, TAU};

use nalgebra::Vector2;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use spline::{spline_segment, SplineSegment};

fn default_k() -> f64 {
    2.0 / PI
}

/// One reference trajectory, chosen in the world file by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ReferenceSpec {
    /// The reference paper's curve y = tan(k x), k = 2/π by default, traversed at constant speed
    /// along x: x(t) = x_start + speed_x * t for t in [0, (x_end - x_start)/speed_x].
    ///
    /// Outside that interval the reference continues along the tangent line at the nearest end
    /// (constant velocity, zero acceleration and jerk), so it stays finite for every t.
    PaperTan {
        /// x at t = 0 (m).
        x_start: f64,
        /// x at the end of the reference (m); must exceed `x_start`.
        x_end: f64,
        /// Constant speed along x (m/s).
        speed_x: f64,
        /// Wavenumber of tan(k x) (rad/m); |k x| must stay below π/2 on [x_start, x_end].
        #[serde(default = "default_k")]
        k: f64,
    },
    /// Straight line from `start` along `heading` (rad) at `speed` (m/s).
    Line {
        /// Position at t = 0 [x, y] (m).
        #[serde(deserialize_with = "exact")]
        start: [f64; 2],
        /// Direction of travel, counter-clockwise from +x (rad).
        heading: f64,
        /// Constant speed (m/s).
        speed: f64,
    },
    /// Circle of `radius` about `center` at constant `speed`, starting at polar angle `phase`
    /// (rad), counter-clockwise unless `clockwise = true` (default false).
    Circle {
        /// Centre [x, y] (m).
        #[serde(deserialize_with = "exact")]
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Constant speed along the circle (m/s).
        speed: f64,
        /// Polar angle of the start point about the centre (rad).
        #[serde(default)]
        phase: f64,
        /// Travel clockwise instead of counter-clockwise.
        #[serde(default)]
        clockwise: bool,
    },
    /// Lemniscate of Gerono about `center`: x = cx + a sin(w t), y = cy + (a/2) sin(2 w t),
    /// w = 2π/period; `half_width` = a.
    Lemniscate {
        /// Centre (the crossing point) [x, y] (m).
        #[serde(deserialize_with = "exact")]
        center: [f64; 2],
        /// Half the width along x, a (m).
        half_width: f64,
        /// Time for one full figure-eight (s).
        period: f64,
    },
    /// Closed cubic spline through `waypoints` (periodic, C²: position, velocity and acceleration
    /// continuous, jerk constant on each segment), traversed once every `period` seconds with the
    /// waypoints equally spaced in time (the speed varies along the loop), forever.
    Spline {
        /// The points the path passes through, in order [[x, y], ...] (m); 3 to 256, consecutive
        /// ones distinct; the loop closes from the last back to the first.
        #[serde(deserialize_with = "exact_points")]
        #[schemars(with = "Vec<[f64; 2]>")]
        waypoints: Vec<[f64; 2]>,
        /// Time for one loop (s).
        period: f64,
    },
}

/// Most waypoints of a spline (sampling costs O(n)).
pub const MAX_WAYPOINTS: usize = 256;

/// [`exact`] for a list of points.
fn exact_points<'de, D>(d: D) -> Result<Vec<[f64; 2]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    #[derive(Deserialize)]
    struct Point(#[serde(deserialize_with = "exact")] [f64; 2]);
    Ok(Vec::<Point>::deserialize(d)?
        .into_iter()
        .map(|p| p.0)
        .collect())
}

/// The reference at one instant: position and its first three time derivatives, plus the
/// unicycle quantities controllers use.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceSample {
    /// Time of the sample (s).
    pub t: f64,
    /// Position (m).
    pub position: Vector2<f64>,
    /// First derivative of position (m/s).
    pub velocity: Vector2<f64>,
    /// Second derivative of position (m/s²).
    pub acceleration: Vector2<f64>,
    /// Third derivative of position (m/s³).
    pub jerk: Vector2<f64>,
    /// atan2(ẏ, ẋ)
    pub heading: f64,
    /// |ṗ|
    pub speed: f64,
    /// d(heading)/dt = (ẋÿ − ẏẍ)/v²
    pub turn_rate: f64,
    /// dv/dt = (ẋẍ + ẏÿ)/v
    pub speed_rate: f64,
    /// d(turn_rate)/dt = (ẋ y⃛ − ẏ x⃛)/v² − 2(ẋÿ − ẏẍ)(ẋẍ + ẏÿ)/v⁴
    pub turn_accel: f64,
}

impl ReferenceSample {
    /// Builds a sample from the position derivatives, deriving the unicycle quantities.
    /// At zero speed (only reachable with an invalid spec) the rates are zero, not NaN.
    pub fn from_derivatives(
        t: f64,
        position: Vector2<f64>,
        velocity: Vector2<f64>,
        acceleration: Vector2<f64>,
        jerk: Vector2<f64>,
    ) -> Self {
        let (v, a, j) = (velocity, acceleration, jerk);
        let v2 = v.norm_squared();
        let speed = v2.sqrt();
        let (turn_rate, speed_rate, turn_accel) = if v2 > 0.0 {
            let cross = v.x * a.y - v.y * a.x;
            let dot = v.x * a.x + v.y * a.y;
            let cross_j = v.x * j.y - v.y * j.x;
            (
                cross / v2,
                dot / speed,
                cross_j / v2 - 2.0 * cross * dot / (v2 * v2),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        Self {
            t,
            position,
            velocity,
            acceleration,
            jerk,
            heading: v.y.atan2(v.x),
            speed,
            turn_rate,
            speed_rate,
            turn_accel,
        }
    }
}

impl ReferenceSpec {
    /// Sample at time t ≥ 0 (pure function, no allocation).
    ///
    /// `paper_tan` is defined on [0, duration]; beyond either end it continues along the
    /// tangent line at that end (see [`ReferenceSpec::PaperTan`]).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        match *self {
            ReferenceSpec::PaperTan {
                x_start,
                x_end,
                speed_x,
                k,
            } => {
                let v = speed_x;
                let end = (x_end - x_start) / v;
                // max/min instead of clamp: clamp panics on NaN bounds of an invalid spec.
                let tc = t.max(0.0).min(end);
                let x = x_start + v * tc;
                let tn = (k * x).tan();
                let s = 1.0 + tn * tn;
                let kv = k * v;
                let position = Vector2::new(x, tn);
                let velocity = Vector2::new(v, kv * s);
                if tc == t {
                    let acceleration = Vector2::new(0.0, 2.0 * kv * kv * s * tn);
                    let jerk = Vector2::new(0.0, 2.0 * kv * kv * kv * s * (2.0 * tn * tn + s));
                    ReferenceSample::from_derivatives(t, position, velocity, acceleration, jerk)
                } else {
                    ReferenceSample::from_derivatives(
                        t,
                        position + velocity * (t - tc),
                        velocity,
                        Vector2::zeros(),
                        Vector2::zeros(),
                    )
                }
            }
            ReferenceSpec::Line {
                start,
                heading,
                speed,
            } => {
                let dir = Vector2::new(heading.cos(), heading.sin());
                ReferenceSample::from_derivatives(
                    t,
                    Vector2::from(start) + dir * (speed * t),
                    dir * speed,
                    Vector2::zeros(),
                    Vector2::zeros(),
                )
            }
            ReferenceSpec::Circle {
                center,
                radius,
                speed,
                phase,
                clockwise,
            } => {
                // θ = phase + σ ω t with σ = ±1; p = c + r (cos θ, sin θ).
                let sigma = if clockwise { -1.0 } else { 1.0 };
                let w = speed / radius;
                let th = phase + sigma * w * t;
                let (sn, cs) = th.sin_cos();
                let r = radius;
                ReferenceSample::from_derivatives(
                    t,
                    Vector2::from(center) + Vector2::new(cs, sn) * r,
                    Vector2::new(-sn, cs) * (sigma * r * w),
                    Vector2::new(cs, sn) * (-r * w * w),
                    Vector2::new(sn, -cs) * (sigma * r * w * w * w),
                )
            }
            ReferenceSpec::Lemniscate {
                center,
                half_width,
                period,
            } => {
                let a = half_width;
                let w = TAU / period;
                let (s1, c1) = (w * t).sin_cos();
                let (s2, c2) = (2.0 * w * t).sin_cos();
                let (aw, aw2, aw3) = (a * w, a * w * w, a * w * w * w);
                ReferenceSample::from_derivatives(
                    t,
                    Vector2::from(center) + Vector2::new(a * s1, 0.5 * a * s2),
                    Vector2::new(aw * c1, aw * c2),
                    Vector2::new(-aw2 * s1, -2.0 * aw2 * s2),
                    Vector2::new(-aw3 * c1, -4.0 * aw3 * c2),
                )
            }
            ReferenceSpec::Spline {
                ref waypoints,
                period,
            } => {
                let (k, tau, h) = spline_segment(waypoints.len(), period, t);
                let [p, v, a, j] = SplineSegment::new(waypoints, h, k).eval(tau);
                ReferenceSample::from_derivatives(t, p, v, a, j)
            }
        }
    }

    /// Time over which the reference is defined: Some((x_end-x_start)/speed_x) for paper_tan,
    /// None (unbounded) for the others.
    pub fn duration(&self) -> Option<f64> {
        match *self {
            ReferenceSpec::PaperTan {
                x_start,
                x_end,
                speed_x,
                ..
            } => Some((x_end - x_start) / speed_x),
            _ => None,
        }
    }

    /// The reference's mean speed over one pass (m/s): its duration for `paper_tan`, one
    /// period for a lemniscate or a spline, the stated speed for a line or a circle. The speed
    /// scale the controllers' defaults are carried by (`crate::control::scale`).
    pub fn nominal_speed(&self) -> f64 {
        let span = match *self {
            ReferenceSpec::Line { speed, .. } | ReferenceSpec::Circle { speed, .. } => {
                return speed.abs()
            }
            ReferenceSpec::PaperTan { .. } => self.duration().unwrap_or(0.0),
            ReferenceSpec::Lemniscate { period, .. } | ReferenceSpec::Spline { period, .. } => {
                period
            }
        };
        // the midpoint rule on 256 samples: a mean to well under 0.1 %, once per reset
        const SAMPLES: usize = 256;
        (0..SAMPLES)
            .map(|k| self.sample(span * (k as f64 + 0.5) / SAMPLES as f64).speed)
            .sum::<f64>()
            / SAMPLES as f64
    }

    /// Short name of the kind ("paper_tan", "line", "circle", "lemniscate", "spline").
    pub fn kind_name(&self) -> &'static str {
        match self {
            ReferenceSpec::PaperTan { .. } => "paper_tan",
            ReferenceSpec::Line { .. } => "line",
            ReferenceSpec::Circle { .. } => "circle",
            ReferenceSpec::Lemniscate { .. } => "lemniscate",
            ReferenceSpec::Spline { .. } => "spline",
        }
    }
}

/// Reads a fixed-size array of exactly `N` numbers. serde's array impl stops after `N`
/// elements and the TOML reader drops the rest, so `size = [3, 3, 3]` would pass as `[3, 3]`;
/// every fixed-size array of the world format goes through this (`deserialize_with`).
pub(crate) fn exact<'de, D, const N: usize>(d: D) -> Result<[f64; N], D::Error>
where
    D: serde::Deserializer<'de>,
{
    let v = Vec::<f64>::deserialize(d)?;
    let n = v.len();
    v.try_into().map_err(|_| {
        serde::de::Error::invalid_length(n, &format!("an array of length {N}").as_str())
    })
}

/// [`exact`] for an optional array.
pub(crate) fn exact_opt<'de, D, const N: usize>(d: D) -> Result<Option<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    #[derive(Deserialize)]
    struct Exact<const M: usize>(#[serde(deserialize_with = "exact")] [f64; M]);
    Ok(Option::<Exact<N>>::deserialize(d)?.map(|e| e.0))
}
