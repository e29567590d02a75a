//! The closed cubic spline of a `spline` reference: its knot accelerations (in closed form,
//! nothing solved or allocated), the segment of an instant, a segment's position and
//! derivatives, and its exact bounding box.

use nalgebra::Vector2;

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
pub(super) fn spline_segment(n: usize, period: f64, t: f64) -> (usize, f64, f64) {
    let h = period / n as f64;
    let tl = t.rem_euclid(period);
    let k = ((tl / h).floor() as usize).min(n - 1);
    (k, tl - k as f64 * h, h)
}

/// One segment of a spline: its end points and knot accelerations (computed once; sampling the
/// segment is then O(1)).
pub(super) struct SplineSegment {
    p0: Vector2<f64>,
    p1: Vector2<f64>,
    m0: Vector2<f64>,
    m1: Vector2<f64>,
    h: f64,
}

impl SplineSegment {
    pub(super) fn new(points: &[[f64; 2]], h: f64, k: usize) -> Self {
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
    pub(super) fn eval(&self, tau: f64) -> [Vector2<f64>; 4] {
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

/// Exact box of a spline over [t0, t1]: per segment, the end points and the zeros of the
/// velocity (each coordinate is a cubic in τ, its derivative a quadratic).
pub(super) fn spline_bounds(points: &[[f64; 2]], period: f64, t0: f64, t1: f64) -> [f64; 4] {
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
