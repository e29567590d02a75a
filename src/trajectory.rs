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

/// The spline's knot accelerations: with h the time per segment, M_j solves the periodic system
/// M_{j−1} + 4 M_j + M_{j+1} = 6 (P_{j+1} − 2 P_j + P_{j−1}) / h², whose inverse is known in
/// closed form (the circulant of [1 4 1]: c_k = ((−r)^k + (−r)^{n−k}) / (2√3 (1 − (−r)^n)),
/// r = 2 − √3), so no system is solved and nothing is allocated: O(n) per knot.
fn spline_knot_acc(points: &[[f64; 2]], h: f64, j: usize) -> Vector2<f64> {
    let n = points.len();
    let rho = -(2.0 - 3f64.sqrt());
    let a = 1.0 / (2.0 * 3f64.sqrt() * (1.0 - rho.powi(n as i32)));
    let p = |i: usize| Vector2::from(points[i % n]);
    let mut m = Vector2::zeros();
    for i in 0..n {
        let b = (p(i + 1) - 2.0 * p(i) + p(i + n - 1)) * (6.0 / (h * h));
        let k = (j + n - i) % n;
        m += b * (a * (rho.powi(k as i32) + rho.powi((n - k) as i32)));
    }
    m
}

/// Segment index and time within it of a spline at t.
fn spline_segment(n: usize, period: f64, t: f64) -> (usize, f64, f64) {
    let h = period / n as f64;
    let tl = t.rem_euclid(period);
    let k = ((tl / h).floor() as usize).min(n - 1);
    (k, tl - k as f64 * h, h)
}

/// One segment of a spline: its end points and knot accelerations (computed once; sampling the
/// segment is then O(1)).
struct SplineSegment {
    p0: Vector2<f64>,
    p1: Vector2<f64>,
    m0: Vector2<f64>,
    m1: Vector2<f64>,
    h: f64,
}

impl SplineSegment {
    fn new(points: &[[f64; 2]], h: f64, k: usize) -> Self {
        let n = points.len();
        SplineSegment {
            p0: Vector2::from(points[k]),
            p1: Vector2::from(points[(k + 1) % n]),
            m0: spline_knot_acc(points, h, k),
            m1: spline_knot_acc(points, h, (k + 1) % n),
            h,
        }
    }

    /// Position and its three derivatives at time τ into the segment.
    fn eval(&self, tau: f64) -> [Vector2<f64>; 4] {
        let SplineSegment { p0, p1, m0, m1, h } = *self;
        let (s, u) = (h - tau, tau);
        let (c0, c1) = (p0 / h - m0 * (h / 6.0), p1 / h - m1 * (h / 6.0));
        [
            m0 * (s * s * s / (6.0 * h)) + m1 * (u * u * u / (6.0 * h)) + c0 * s + c1 * u,
            -m0 * (s * s / (2.0 * h)) + m1 * (u * u / (2.0 * h)) - c0 + c1,
            m0 * (s / h) + m1 * (u / h),
            (m1 - m0) / h,
        ]
    }
}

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

    /// Semantic rules, as (field name relative to the reference table, rule broken) pairs,
    /// empty if valid.
    ///
    /// Rules: every number finite; paper_tan: speed_x > 0, x_end > x_start, k != 0, and
    /// |k x| < π/2 on [x_start, x_end] (tan must not blow up); line: speed > 0; circle:
    /// radius > 0, speed > 0; lemniscate: half_width > 0, period > 0; spline: period > 0, 3 to
    /// [`MAX_WAYPOINTS`] waypoints, consecutive ones distinct, the speed > 0 along the loop.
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
            ReferenceSpec::Spline {
                ref waypoints,
                period,
            } => {
                finite(o, "period", period);
                positive(o, "period", period);
                let n = waypoints.len();
                if !(3..=MAX_WAYPOINTS).contains(&n) {
                    o.push((
                        "waypoints".into(),
                        format!("needs 3 to {MAX_WAYPOINTS} points (got {n})"),
                    ));
                }
                for (i, w) in waypoints.iter().enumerate() {
                    finite(o, &format!("waypoints[{i}][0]"), w[0]);
                    finite(o, &format!("waypoints[{i}][1]"), w[1]);
                }
                for i in 0..n {
                    if n > 1 && waypoints[i] == waypoints[(i + 1) % n] {
                        o.push((
                            format!("waypoints[{}]", (i + 1) % n),
                            format!("repeats waypoints[{i}]: consecutive points must differ"),
                        ));
                    }
                }
                if o.is_empty() {
                    // the heading needs a moving reference: check the speed along the loop
                    let h = period / n as f64;
                    let slowest = (0..n)
                        .flat_map(|k| {
                            let seg = SplineSegment::new(waypoints, h, k);
                            (0..32).map(move |q| (seg.eval(h * q as f64 / 32.0)[1].norm(), k))
                        })
                        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
                    if slowest.0 < 1e-6 {
                        o.push((
                            "waypoints".into(),
                            format!(
                                "the spline stops on the segment from waypoints[{}] (speed {:.1e} m/s): its heading is undefined there",
                                slowest.1, slowest.0
                            ),
                        ));
                    }
                }
            }
        }
        out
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
            ReferenceSpec::Spline {
                ref waypoints,
                period,
            } => spline_bounds(waypoints, period, t0, t1),
        }
    }
}

/// Exact box of a spline over [t0, t1]: per segment, the end points and the zeros of the
/// velocity (each coordinate is a cubic in τ, its derivative a quadratic).
fn spline_bounds(points: &[[f64; 2]], period: f64, t0: f64, t1: f64) -> [f64; 4] {
    let n = points.len();
    if n == 0 || period.is_nan() || period <= 0.0 {
        return [f64::NAN; 4];
    }
    let h = period / n as f64;
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut add = |p: Vector2<f64>| {
        b = [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)];
    };
    // a whole loop (or more) covers every segment fully
    let (t0, t1) = if t1 - t0 >= period {
        (0.0, period)
    } else {
        (t0, t1)
    };
    let first = (t0 / h).floor() as i64;
    let last = (t1 / h).ceil() as i64;
    for seg in first..last.max(first + 1) {
        let (s0, s1) = ((seg as f64 * h).max(t0), ((seg + 1) as f64 * h).min(t1));
        if s1 < s0 {
            continue;
        }
        let k = seg.rem_euclid(n as i64) as usize;
        let (lo, hi) = (s0 - seg as f64 * h, s1 - seg as f64 * h);
        let seg = SplineSegment::new(points, h, k);
        let at = |tau: f64| seg.eval(tau);
        add(at(lo)[0]);
        add(at(hi)[0]);
        // velocity = A τ² + B τ + C per coordinate, from its values at 0, h/2, h
        let (v0, vm, v1) = (at(0.0)[1], at(h / 2.0)[1], at(h)[1]);
        for c in 0..2 {
            let (f0, fm, f1) = (v0[c], vm[c], v1[c]);
            let qa = 2.0 * (f0 - 2.0 * fm + f1) / (h * h);
            let qb = (4.0 * fm - 3.0 * f0 - f1) / h;
            let roots = if qa.abs() < 1e-300 {
                [-f0 / qb, f64::NAN]
            } else {
                let disc = qb * qb - 4.0 * qa * f0;
                if disc < 0.0 {
                    [f64::NAN; 2]
                } else {
                    let sq = disc.sqrt();
                    [(-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa)]
                }
            };
            for r in roots {
                if r.is_finite() && r > lo && r < hi {
                    add(at(r)[0]);
                }
            }
        }
    }
    b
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
