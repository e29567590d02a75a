//! The exact, analytic bounding box of a reference path over a time interval
//! ([`ReferenceSpec::bounds`]), for every kind.

use std::f64::consts::{FRAC_PI_2, TAU};

use super::spline::spline_bounds;
use super::ReferenceSpec;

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

impl ReferenceSpec {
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
