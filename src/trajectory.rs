//! Reference trajectories for the towed load in the plane, with analytic derivatives up to the
//! third (jerk), and the unicycle quantities (heading, speed, turn rate and their rates) that
//! controllers track. A [`ReferenceSpec`] is the `[reference]` table of a world file; its
//! [`sample`](ReferenceSpec::sample) is a pure, allocation-free function of time.
//!
//! Frame: x east, y north, heading counter-clockwise from +x; SI units, radians.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::Vector2;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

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
    fn from_derivatives(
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

/// Minimum and maximum of sin over [lo, hi] (lo ≤ hi); the full range [-1, 1] when the interval
/// spans a period or is not finite.
fn sin_range(lo: f64, hi: f64) -> (f64, f64) {
    let width = hi - lo;
    if width.is_nan() || width >= TAU {
        return (-1.0, 1.0);
    }
    let (s0, s1) = (lo.sin(), hi.sin());
    let mut mn = s0.min(s1);
    let mut mx = s0.max(s1);
    // First crest (π/2 + 2πn) and trough (−π/2 + 2πn) at or after lo.
    let crest = FRAC_PI_2 + TAU * ((lo - FRAC_PI_2) / TAU).ceil();
    let trough = -FRAC_PI_2 + TAU * ((lo + FRAC_PI_2) / TAU).ceil();
    if crest <= hi {
        mx = 1.0;
    }
    if trough <= hi {
        mn = -1.0;
    }
    (mn, mx)
}

fn finite(out: &mut Vec<(String, String)>, field: &str, v: f64) {
    if !v.is_finite() {
        out.push((field.into(), format!("must be finite (got {v})")));
    }
}

fn positive(out: &mut Vec<(String, String)>, field: &str, v: f64) {
    if v <= 0.0 {
        out.push((field.into(), format!("must be > 0 (got {v})")));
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

    /// Semantic rules, as (field name relative to the reference table, rule broken) pairs,
    /// empty if valid.
    ///
    /// Rules: every number finite; paper_tan: speed_x > 0, x_end > x_start, k != 0, and
    /// |k x| < π/2 on [x_start, x_end] (tan must not blow up); line: speed > 0; circle:
    /// radius > 0, speed > 0; lemniscate: half_width > 0, period > 0.
    pub fn validate(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let o = &mut out;
        match *self {
            ReferenceSpec::PaperTan {
                x_start,
                x_end,
                speed_x,
                k,
            } => {
                finite(o, "x_start", x_start);
                finite(o, "x_end", x_end);
                finite(o, "speed_x", speed_x);
                finite(o, "k", k);
                positive(o, "speed_x", speed_x);
                if x_start.is_finite() && x_end.is_finite() && x_end <= x_start {
                    o.push((
                        "x_end".into(),
                        format!("must be > x_start (got {x_end} ≤ {x_start})"),
                    ));
                }
                if k == 0.0 {
                    o.push(("k".into(), "must be ≠ 0 (got 0)".into()));
                } else if k.is_finite() {
                    // |k x| is convex in x, so its maximum on the interval is at an end.
                    for (field, x) in [("x_start", x_start), ("x_end", x_end)] {
                        let kx = (k * x).abs();
                        if x.is_finite() && kx >= FRAC_PI_2 {
                            o.push((
                                field.into(),
                                format!(
                                    "tan(k·x) blows up: |k·{field}| = |{k} · {x}| = {kx} must be < π/2 ≈ {FRAC_PI_2:.6}"
                                ),
                            ));
                        }
                    }
                }
            }
            ReferenceSpec::Line {
                start,
                heading,
                speed,
            } => {
                finite(o, "start[0]", start[0]);
                finite(o, "start[1]", start[1]);
                finite(o, "heading", heading);
                finite(o, "speed", speed);
                positive(o, "speed", speed);
            }
            ReferenceSpec::Circle {
                center,
                radius,
                speed,
                phase,
                clockwise: _,
            } => {
                finite(o, "center[0]", center[0]);
                finite(o, "center[1]", center[1]);
                finite(o, "radius", radius);
                finite(o, "speed", speed);
                finite(o, "phase", phase);
                positive(o, "radius", radius);
                positive(o, "speed", speed);
            }
            ReferenceSpec::Lemniscate {
                center,
                half_width,
                period,
            } => {
                finite(o, "center[0]", center[0]);
                finite(o, "center[1]", center[1]);
                finite(o, "half_width", half_width);
                finite(o, "period", period);
                positive(o, "half_width", half_width);
                positive(o, "period", period);
            }
        }
        out
    }

    /// Short name of the kind ("paper_tan", "line", "circle", "lemniscate").
    pub fn kind_name(&self) -> &'static str {
        match self {
            ReferenceSpec::PaperTan { .. } => "paper_tan",
            ReferenceSpec::Line { .. } => "line",
            ReferenceSpec::Circle { .. } => "circle",
            ReferenceSpec::Lemniscate { .. } => "lemniscate",
        }
    }

    /// Axis-aligned box [xmin, ymin, xmax, ymax] containing the reference path over [0, t_end]
    /// (over [t_end, 0] if t_end < 0). Exact and analytic for every kind.
    pub fn bounds(&self, t_end: f64) -> [f64; 4] {
        let (t0, t1) = (t_end.min(0.0), t_end.max(0.0));
        match *self {
            // Both coordinates are monotone in t (also on the tangent extensions), so the path
            // lies in the box spanned by its end points. f64::min/max skip a NaN from 0·∞.
            ReferenceSpec::PaperTan { .. } | ReferenceSpec::Line { .. } => {
                let (p, q) = (self.sample(t0).position, self.sample(t1).position);
                [p.x.min(q.x), p.y.min(q.y), p.x.max(q.x), p.y.max(q.y)]
            }
            ReferenceSpec::Circle {
                center,
                radius,
                speed,
                phase,
                clockwise,
            } => {
                let sigma = if clockwise { -1.0 } else { 1.0 };
                let w = sigma * speed / radius;
                let (a, b) = (phase + w * t0, phase + w * t1);
                let (lo, hi) = (a.min(b), a.max(b));
                // x = cx + r sin(θ + π/2), y = cy + r sin θ.
                let (xmn, xmx) = sin_range(lo + FRAC_PI_2, hi + FRAC_PI_2);
                let (ymn, ymx) = sin_range(lo, hi);
                let r = radius.abs();
                [
                    center[0] + r * xmn,
                    center[1] + r * ymn,
                    center[0] + r * xmx,
                    center[1] + r * ymx,
                ]
            }
            ReferenceSpec::Lemniscate {
                center,
                half_width,
                period,
            } => {
                let w = TAU / period;
                let (a, b) = (w * t0, w * t1);
                let (lo, hi) = (a.min(b), a.max(b));
                let (xmn, xmx) = sin_range(lo, hi);
                let (ymn, ymx) = sin_range(2.0 * lo, 2.0 * hi);
                let (ax, ay) = (half_width.abs(), 0.5 * half_width.abs());
                [
                    center[0] + ax * xmn,
                    center[1] + ay * ymn,
                    center[0] + ax * xmx,
                    center[1] + ay * ymx,
                ]
            }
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
