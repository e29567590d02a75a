//! The field checks the world's rules are made of: a value > 0 or ≥ 0, a time within the run,
//! a vehicle index or a body that exists, a hull's and a drag table's values, a rate whose
//! period is a whole number of steps. Each pushes its (field path, rule broken) pair.

use crate::world::{BodyRef, Drag, Hull};

/// A scheduled time must lie within the run.
pub(super) fn in_run(out: &mut Vec<(String, String)>, path: String, t: f64, duration: f64) {
    if !(0.0..=duration).contains(&t) {
        out.push((
            path,
            format!("must be within the run, in [0, duration = {duration} s] (got {t})"),
        ));
    }
}

pub(super) fn vehicle_index(out: &mut Vec<(String, String)>, path: String, i: usize, n: usize) {
    if i >= n {
        out.push((
            path,
            format!(
                "no vehicle {i}: the world has {n} (indices 0 to {})",
                n as i64 - 1
            ),
        ));
    }
}

pub(super) fn body_ref(out: &mut Vec<(String, String)>, path: String, b: BodyRef, n: usize) {
    if let BodyRef::Vehicle(i) = b {
        vehicle_index(out, path, i, n);
    }
}

pub(super) fn pos(out: &mut Vec<(String, String)>, path: String, v: f64) {
    if v <= 0.0 {
        out.push((path, format!("must be > 0 (got {v})")));
    }
}

/// `v` ≥ 0, the rule said of `subject` ("{subject} must be ≥ 0").
pub(super) fn nonneg_as(out: &mut Vec<(String, String)>, path: String, v: f64, subject: &str) {
    if v < 0.0 {
        out.push((path, format!("{subject} must be ≥ 0 (got {v})")));
    }
}

pub(super) fn nonneg(out: &mut Vec<(String, String)>, path: String, v: f64) {
    if v < 0.0 {
        out.push((path, format!("must be ≥ 0 (got {v})")));
    }
}

pub(super) fn hull(out: &mut Vec<(String, String)>, path: &str, h: &Hull) {
    match *h {
        Hull::Box { length, width } => {
            pos(out, format!("{path}.length"), length);
            pos(out, format!("{path}.width"), width);
        }
        Hull::Capsule { length, width } => {
            pos(out, format!("{path}.length"), length);
            pos(out, format!("{path}.width"), width);
            if width > length {
                out.push((
                    format!("{path}.width"),
                    format!("a capsule's width must not exceed its length ({width} > {length})"),
                ));
            }
        }
        Hull::Circle { radius } => pos(out, format!("{path}.radius"), radius),
    }
}

pub(super) fn drag(out: &mut Vec<(String, String)>, path: &str, d: &Drag) {
    for (k, v) in [
        ("xu", d.xu),
        ("xuu", d.xuu),
        ("yv", d.yv),
        ("yvv", d.yvv),
        ("nr", d.nr),
        ("nrr", d.nrr),
    ] {
        nonneg_as(
            out,
            format!("{path}.{k}"),
            v,
            "drag coefficients are damping magnitudes and",
        );
    }
}

pub(super) fn whole_steps(
    out: &mut Vec<(String, String)>,
    path: &str,
    what: &str,
    rate: f64,
    dt: f64,
) {
    if rate <= 0.0 || dt <= 0.0 {
        return;
    }
    let n = 1.0 / (rate * dt);
    if n < 1.0 - 1e-9 || (n - n.round()).abs() > 1e-6 * n.max(1.0) {
        out.push((
            path.to_string(),
            format!(
                "the {what} period 1/{rate} Hz must be a whole multiple of dt = {dt} s (it is {n:.6} steps)"
            ),
        ));
    }
}
