//! The semantic rules of a reference ([`ReferenceSpec::validate`]): every number finite, and
//! each kind's own (speeds and sizes > 0, the paper curve's tan within its branch, a spline's
//! waypoints and its speed along the loop).

use std::f64::consts::FRAC_PI_2;

use super::spline::SplineSegment;
use super::{ReferenceSpec, MAX_WAYPOINTS};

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
}
