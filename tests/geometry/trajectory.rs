//! Pins the contract of `flotilla::trajectory`: the analytic velocity, acceleration and jerk of
//! every reference kind match finite differences, and so do the unicycle quantities (heading,
//! speed, turn rate and their rates); the paper's tan curve has the speeds, headings, turn
//! rates, duration and arc length the reference paper reports; circles and lines keep their
//! invariants; `validate` flags each semantic rule; `bounds` contains the path tightly; and the
//! `[reference]` TOML table is strict (unknown fields and kinds are rejected).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use approx::{assert_abs_diff_eq, assert_relative_eq};
use flotilla::trajectory::*;
use nalgebra::Vector2;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

/// Finite-difference step.
const H: f64 = 1e-5;

/// Wraps an angle difference into (−π, π].
fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    if r > PI {
        r - TAU
    } else {
        r
    }
}

/// Checks a central difference `fd` against the analytic derivative `g`.
///
/// The allowance is 1e-6 relative to the derivative and its own rate of change `g_rate` (the
/// truncation error of a step-`H` central difference is about H²/6 times the third derivative),
/// plus 1e-9 times `f_scale`, the magnitude of the differenced quantity in its natural units
/// (rounding: about 2e-11 of it for this step).
fn close(what: &str, t: f64, fd: f64, g: f64, g_rate: f64, f_scale: f64) -> Result<(), String> {
    let tol = 1e-6 * (g.abs() + g_rate.abs()) + 1e-9 * f_scale + 1e-12;
    let err = (fd - g).abs();
    if err <= tol && fd.is_finite() && g.is_finite() {
        Ok(())
    } else {
        Err(format!(
            "{what} at t = {t}: finite difference {fd} vs analytic {g} (|Δ| = {err:e} > {tol:e})"
        ))
    }
}

/// [`close`] for vectors, on the norm of the difference.
fn close_vec(
    what: &str,
    t: f64,
    fd: Vector2<f64>,
    g: Vector2<f64>,
    g_rate: Vector2<f64>,
    f_scale: f64,
) -> Result<(), String> {
    let tol = 1e-6 * (g.norm() + g_rate.norm()) + 1e-9 * f_scale + 1e-12;
    let err = (fd - g).norm();
    if err <= tol && fd.iter().all(|v| v.is_finite()) && g.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(format!(
            "{what} at t = {t}: finite difference {fd:?} vs analytic {g:?} (|Δ| = {err:e} > {tol:e})"
        ))
    }
}

/// Checks every analytic derivative of `spec` at `t` against central differences.
fn check_derivatives(spec: &ReferenceSpec, t: f64) -> Result<(), String> {
    let (m, s, p) = (spec.sample(t - H), spec.sample(t), spec.sample(t + H));
    let d = |a: f64, b: f64| (b - a) / (2.0 * H);
    let dv = |a: Vector2<f64>, b: Vector2<f64>| (b - a) / (2.0 * H);
    let (pn, vn, an) = (s.position.norm(), s.velocity.norm(), s.acceleration.norm());
    let zero = Vector2::zeros();
    close_vec(
        "velocity",
        t,
        dv(m.position, p.position),
        s.velocity,
        s.acceleration,
        pn,
    )?;
    close_vec(
        "acceleration",
        t,
        dv(m.velocity, p.velocity),
        s.acceleration,
        s.jerk,
        vn,
    )?;
    close_vec(
        "jerk",
        t,
        dv(m.acceleration, p.acceleration),
        s.jerk,
        zero,
        an,
    )?;
    // Natural scale of the turn quantities: the turn rate, and |a|/v, the size of the terms
    // whose difference it is.
    let turn_scale = s.turn_rate.abs() + an / s.speed;
    let fd_turn = wrap(p.heading - m.heading) / (2.0 * H);
    close(
        "turn_rate",
        t,
        fd_turn,
        s.turn_rate,
        s.turn_accel,
        PI + turn_scale,
    )?;
    let fd_speed_rate = d(m.speed, p.speed);
    close(
        "speed_rate",
        t,
        fd_speed_rate,
        s.speed_rate,
        0.0,
        s.speed + an,
    )?;
    let fd_turn_accel = d(m.turn_rate, p.turn_rate);
    close(
        "turn_accel",
        t,
        fd_turn_accel,
        s.turn_accel,
        0.0,
        turn_scale,
    )?;
    // The sample's own definitions.
    close("speed", t, s.velocity.norm(), s.speed, 0.0, 0.0)?;
    let heading_err = wrap(s.heading - s.velocity.y.atan2(s.velocity.x));
    close("heading", t, heading_err, 0.0, 0.0, 0.0)?;
    if s.t != t {
        return Err(format!("sample.t = {} for t = {t}", s.t));
    }
    Ok(())
}

fn paper(x_start: f64, x_end: f64, speed_x: f64, k: f64) -> ReferenceSpec {
    ReferenceSpec::PaperTan {
        x_start,
        x_end,
        speed_x,
        k,
    }
}

fn paper_default() -> ReferenceSpec {
    paper(-1.0, 1.0, 0.07, 2.0 / PI)
}

fn circle(center: [f64; 2], radius: f64, speed: f64, phase: f64, clockwise: bool) -> ReferenceSpec {
    ReferenceSpec::Circle {
        center,
        radius,
        speed,
        phase,
        clockwise,
    }
}

// ---------------------------------------------------------------- generators

/// A valid paper_tan spec: |k x| ≤ 1.45 on the interval.
fn arb_paper() -> impl Strategy<Value = ReferenceSpec> {
    (
        0.1..3.0f64,
        any::<bool>(),
        -1.45..1.2f64,
        0.05..1.0f64,
        0.01..0.5f64,
    )
        .prop_map(|(kmag, neg, u0, frac, v)| {
            let k = if neg { -kmag } else { kmag };
            let u1 = u0 + 0.1 + frac * (1.45 - u0 - 0.1).max(0.0);
            let (a, b) = (u0 / k, u1 / k);
            paper(a.min(b), a.max(b), v, k)
        })
}

fn arb_point() -> impl Strategy<Value = [f64; 2]> {
    (-100.0..100.0f64, -100.0..100.0f64).prop_map(|(x, y)| [x, y])
}

fn arb_line() -> impl Strategy<Value = ReferenceSpec> {
    (arb_point(), -7.0..7.0f64, 0.01..5.0f64).prop_map(|(start, heading, speed)| {
        ReferenceSpec::Line {
            start,
            heading,
            speed,
        }
    })
}

fn arb_circle() -> impl Strategy<Value = ReferenceSpec> {
    (
        arb_point(),
        0.1..100.0f64,
        0.01..5.0f64,
        -10.0..10.0f64,
        any::<bool>(),
    )
        .prop_map(|(c, r, v, phase, cw)| circle(c, r, v, phase, cw))
}

fn arb_lemniscate() -> impl Strategy<Value = ReferenceSpec> {
    (arb_point(), 0.1..50.0f64, 1.0..500.0f64).prop_map(|(center, half_width, period)| {
        ReferenceSpec::Lemniscate {
            center,
            half_width,
            period,
        }
    })
}

fn arb_spec() -> impl Strategy<Value = ReferenceSpec> {
    prop_oneof![arb_paper(), arb_line(), arb_circle(), arb_lemniscate()]
}

/// A time inside the spec's interval of definition (strictly inside for paper_tan, so that the
/// difference stencil does not straddle an end).
fn time_in(spec: &ReferenceSpec, frac: f64) -> f64 {
    match spec.duration() {
        Some(d) => d * (0.005 + 0.99 * frac),
        None => 1000.0 * frac,
    }
}

// ---------------------------------------------------------------- derivatives

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn paper_tan_derivatives_match_finite_differences(spec in arb_paper(), frac in 0.0..1.0f64) {
        let t = time_in(&spec, frac);
        prop_assert!(spec.validate().is_empty(), "{:?}", spec.validate());
        check_derivatives(&spec, t).map_err(|e| TestCaseError::fail(format!("{spec:?}: {e}")))?;
    }

    #[test]
    fn line_derivatives_match_finite_differences(spec in arb_line(), frac in 0.0..1.0f64) {
        let t = time_in(&spec, frac);
        check_derivatives(&spec, t).map_err(|e| TestCaseError::fail(format!("{spec:?}: {e}")))?;
    }

    #[test]
    fn circle_derivatives_match_finite_differences(spec in arb_circle(), frac in 0.0..1.0f64) {
        let t = time_in(&spec, frac);
        check_derivatives(&spec, t).map_err(|e| TestCaseError::fail(format!("{spec:?}: {e}")))?;
    }

    #[test]
    fn lemniscate_derivatives_match_finite_differences(spec in arb_lemniscate(), frac in 0.0..1.0f64) {
        let t = time_in(&spec, frac);
        check_derivatives(&spec, t).map_err(|e| TestCaseError::fail(format!("{spec:?}: {e}")))?;
    }

    #[test]
    fn valid_specs_validate_and_sample_finite(spec in arb_spec(), frac in 0.0..1.0f64) {
        prop_assert!(spec.validate().is_empty(), "{spec:?}: {:?}", spec.validate());
        let t = match spec.duration() {
            Some(d) => d * frac,
            None => 1e4 * frac,
        };
        let s = spec.sample(t);
        let all = [
            s.t, s.position.x, s.position.y, s.velocity.x, s.velocity.y, s.acceleration.x,
            s.acceleration.y, s.jerk.x, s.jerk.y, s.heading, s.speed, s.turn_rate,
            s.speed_rate, s.turn_accel,
        ];
        prop_assert!(all.iter().all(|v| v.is_finite()), "{spec:?} at {t}: {s:?}");
        prop_assert!(s.speed > 0.0);
    }

    #[test]
    fn bounds_contain_the_path_tightly(spec in arb_spec(), frac in 0.0..1.0f64) {
        let t_end = match spec.duration() {
            Some(d) => d * (0.05 + 1.2 * frac), // also past the end of paper_tan
            None => 0.5 + 300.0 * frac,
        };
        let b = spec.bounds(t_end);
        prop_assert!(b.iter().all(|v| v.is_finite()));
        prop_assert!(b[0] <= b[2] && b[1] <= b[3]);
        let scale = 1e-9 * (1.0 + b.iter().fold(0.0f64, |m, v| m.max(v.abs())));
        let n = 4000;
        let mut seen = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        let mut max_step = 0.0f64;
        let mut prev = spec.sample(0.0).position;
        for i in 0..=n {
            let p = spec.sample(t_end * i as f64 / n as f64).position;
            prop_assert!(
                p.x >= b[0] - scale && p.x <= b[2] + scale && p.y >= b[1] - scale && p.y <= b[3] + scale,
                "{spec:?}: {p:?} outside {b:?}"
            );
            seen = [seen[0].min(p.x), seen[1].min(p.y), seen[2].max(p.x), seen[3].max(p.y)];
            max_step = max_step.max((p - prev).norm());
            prev = p;
        }
        // Tight: dense samples come within one sampling step of every edge.
        for i in 0..4 {
            prop_assert!((seen[i] - b[i]).abs() <= max_step + scale, "{spec:?}: edge {i} {b:?} vs {seen:?}");
        }
    }

    #[test]
    fn circle_invariants(spec in arb_circle(), t in 0.0..1e4f64) {
        let ReferenceSpec::Circle { center, radius, speed, phase, clockwise } = spec else {
            unreachable!()
        };
        let s = spec.sample(t);
        let c = Vector2::from(center);
        assert_relative_eq!((s.position - c).norm(), radius, max_relative = 1e-9);
        assert_relative_eq!(s.speed, speed, max_relative = 1e-12);
        assert_abs_diff_eq!(s.speed_rate, 0.0, epsilon = 1e-9 * speed * speed / radius);
        let flipped = circle(center, radius, speed, phase, !clockwise).sample(t);
        assert_relative_eq!(s.turn_rate, speed / radius * if clockwise { -1.0 } else { 1.0 }, max_relative = 1e-9);
        assert_relative_eq!(flipped.turn_rate, -s.turn_rate, max_relative = 1e-9);
        // Heading points along the motion: 90° ahead of the radius vector counter-clockwise,
        // 90° behind it clockwise.
        let polar = (s.position.y - c.y).atan2(s.position.x - c.x);
        let expected = polar + if clockwise { -FRAC_PI_2 } else { FRAC_PI_2 };
        assert_abs_diff_eq!(wrap(s.heading - expected), 0.0, epsilon = 1e-6);
        prop_assert!(s.velocity.dot(&(s.position - c)).abs() <= 1e-9 * speed * radius);
    }

    #[test]
    fn line_invariants(spec in arb_line(), t in 0.0..1e4f64) {
        let ReferenceSpec::Line { start, heading, speed } = spec else { unreachable!() };
        let s = spec.sample(t);
        prop_assert_eq!(s.turn_rate, 0.0);
        prop_assert_eq!(s.turn_accel, 0.0);
        prop_assert_eq!(s.speed_rate, 0.0);
        prop_assert_eq!(s.acceleration, Vector2::zeros());
        prop_assert_eq!(s.jerk, Vector2::zeros());
        assert_relative_eq!(s.speed, speed, max_relative = 1e-12);
        assert_abs_diff_eq!(wrap(s.heading - heading), 0.0, epsilon = 1e-12);
        let expected = Vector2::from(start) + Vector2::new(heading.cos(), heading.sin()) * speed * t;
        assert_relative_eq!(s.position, expected, epsilon = 1e-9, max_relative = 1e-12);
    }
}

/// A few fixed parameter sets per kind, including the ones the worlds use.
#[test]
fn fixed_parameter_sets_match_finite_differences() {
    let specs = [
        paper_default(),
        paper(-1.0, 1.0, 0.2, 2.0 / PI),
        paper(0.0, 2.0, 0.05, -0.7),
        ReferenceSpec::Line {
            start: [0.5, -1.0],
            heading: PI,
            speed: 0.1,
        },
        ReferenceSpec::Line {
            start: [0.0, 0.0],
            heading: -FRAC_PI_2,
            speed: 1.0,
        },
        circle([0.0, 0.0], 1.0, 0.1, 0.0, false),
        circle([2.0, -1.0], 0.5, 0.2, 1.0, true),
        ReferenceSpec::Lemniscate {
            center: [0.0, 0.0],
            half_width: 1.0,
            period: 60.0,
        },
        ReferenceSpec::Lemniscate {
            center: [3.0, 2.0],
            half_width: 0.4,
            period: 5.0,
        },
    ];
    for spec in &specs {
        assert!(
            spec.validate().is_empty(),
            "{spec:?}: {:?}",
            spec.validate()
        );
        for i in 0..200 {
            let t = time_in(spec, i as f64 / 199.0);
            if let Err(e) = check_derivatives(spec, t) {
                panic!("{spec:?}: {e}");
            }
        }
    }
}

// ---------------------------------------------------------------- the paper's curve

#[test]
fn paper_tan_reference_facts() {
    let spec = paper_default();
    assert!(spec.validate().is_empty());
    assert_eq!(spec.kind_name(), "paper_tan");
    let d = spec.duration().expect("paper_tan has a duration");
    assert_abs_diff_eq!(d, 28.571, epsilon = 5e-4);

    let n = 20_000;
    let (mut vmin, mut vmax) = (f64::INFINITY, 0.0f64);
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut hmin, mut hmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut wmax = 0.0f64;
    let mut arc = 0.0;
    for i in 0..=n {
        let s = spec.sample(d * i as f64 / n as f64);
        vmin = vmin.min(s.speed);
        vmax = vmax.max(s.speed);
        ymin = ymin.min(s.position.y);
        ymax = ymax.max(s.position.y);
        hmin = hmin.min(s.heading.to_degrees());
        hmax = hmax.max(s.heading.to_degrees());
        wmax = wmax.max(s.turn_rate.abs());
        // Simpson's rule on the speed.
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        arc += w * s.speed;
    }
    arc *= d / n as f64 / 3.0;

    // The paper quotes 0.083–0.098 m/s; exactly V·√(1 + (kS)²) spans 0.08298–0.09823.
    assert!((0.0829..=0.0983).contains(&vmin), "min speed {vmin}");
    assert!((0.0829..=0.0983).contains(&vmax), "max speed {vmax}");
    assert_abs_diff_eq!(vmin, 0.082_981, epsilon = 1e-5);
    assert_abs_diff_eq!(vmax, 0.098_234, epsilon = 1e-5);
    // y = tan(±2/π) = ±0.73930…
    assert!(ymax > 0.739 && ymax < 0.7394, "y max {ymax}");
    assert!(ymin < -0.739 && ymin > -0.7394, "y min {ymin}");
    // The paper quotes 32.5°–44.6°; exactly atan(k S) spans 32.48°–44.55°.
    assert!(hmin >= 32.45 && hmax <= 44.6, "heading {hmin}°..{hmax}°");
    assert_abs_diff_eq!(hmin, 32.4816, epsilon = 1e-3);
    assert_abs_diff_eq!(hmax, 44.5547, epsilon = 1e-3);
    assert!(wmax <= 0.033, "turn rate {wmax}");
    assert!(wmax > 0.0325, "turn rate {wmax}");
    assert_abs_diff_eq!(arc, 2.49, epsilon = 0.01);
    assert_abs_diff_eq!(arc, 2.492_149, epsilon = 1e-5);

    // End points.
    let (a, b) = (spec.sample(0.0), spec.sample(d));
    assert_abs_diff_eq!(a.position.x, -1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(b.position.x, 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(b.position.y, (2.0 / PI).tan(), epsilon = 1e-12);
    // The curve is symmetric about the origin: the middle has the lowest speed, no turn.
    let mid = spec.sample(d / 2.0);
    assert_abs_diff_eq!(mid.position, Vector2::zeros(), epsilon = 1e-12);
    assert_abs_diff_eq!(mid.turn_rate, 0.0, epsilon = 1e-12);
}

#[test]
fn paper_tan_default_k_is_two_over_pi() {
    #[derive(Deserialize)]
    struct W {
        reference: ReferenceSpec,
    }
    let w: W = toml::from_str(
        "[reference]\nkind = \"paper_tan\"\nx_start = -1.0\nx_end = 1.0\nspeed_x = 0.07\n",
    )
    .expect("parses");
    assert_eq!(w.reference, paper_default());
}

#[test]
fn paper_tan_continues_along_the_tangent_outside_its_interval() {
    let spec = paper_default();
    let d = spec.duration().expect("duration");
    for (edge, dir) in [(d, 1.0), (0.0, -1.0)] {
        let e = spec.sample(edge);
        for dt in [1e-9, 1.0, 10.0, 1e3] {
            let s = spec.sample(edge + dir * dt);
            assert_eq!(s.t, edge + dir * dt);
            assert_relative_eq!(
                s.position,
                e.position + e.velocity * (dir * dt),
                epsilon = 1e-9
            );
            assert_eq!(s.velocity, e.velocity);
            assert_eq!(s.acceleration, Vector2::zeros());
            assert_eq!(s.jerk, Vector2::zeros());
            assert_eq!(s.turn_rate, 0.0);
            assert_eq!(s.heading, e.heading);
        }
    }
}

// ---------------------------------------------------------------- misc API

#[test]
fn kind_names_and_durations() {
    let line = ReferenceSpec::Line {
        start: [0.0, 0.0],
        heading: 0.0,
        speed: 1.0,
    };
    let circ = circle([0.0, 0.0], 1.0, 1.0, 0.0, false);
    let lem = ReferenceSpec::Lemniscate {
        center: [0.0, 0.0],
        half_width: 1.0,
        period: 10.0,
    };
    assert_eq!(line.kind_name(), "line");
    assert_eq!(circ.kind_name(), "circle");
    assert_eq!(lem.kind_name(), "lemniscate");
    assert_eq!(line.duration(), None);
    assert_eq!(circ.duration(), None);
    assert_eq!(lem.duration(), None);
    assert_eq!(paper(0.0, 3.0, 0.5, 0.1).duration(), Some(6.0));
}

#[test]
fn bounds_examples() {
    // A full circle is its square.
    let c = circle([1.0, 2.0], 0.5, 0.1, 0.3, true);
    let full = 2.0 * PI * 0.5 / 0.1;
    assert_eq!(c.bounds(full * 1.01), [0.5, 1.5, 1.5, 2.5]);
    // A quarter circle counter-clockwise from phase 0.
    let q = circle([0.0, 0.0], 1.0, 1.0, 0.0, false).bounds(FRAC_PI_2);
    assert_abs_diff_eq!(
        q.as_slice(),
        [0.0, 0.0, 1.0, 1.0].as_slice(),
        epsilon = 1e-12
    );
    // The same quarter clockwise sweeps the fourth quadrant.
    let q = circle([0.0, 0.0], 1.0, 1.0, 0.0, true).bounds(FRAC_PI_2);
    assert_abs_diff_eq!(
        q.as_slice(),
        [0.0, -1.0, 1.0, 0.0].as_slice(),
        epsilon = 1e-12
    );
    // A full lemniscate is a by a/2 about its centre.
    let l = ReferenceSpec::Lemniscate {
        center: [0.0, 1.0],
        half_width: 2.0,
        period: 10.0,
    };
    assert_eq!(l.bounds(10.0), [-2.0, 0.0, 2.0, 2.0]);
    // The paper's curve over its interval.
    let p = paper_default();
    let b = p.bounds(p.duration().expect("duration"));
    let y = (2.0 / PI).tan();
    assert_abs_diff_eq!(b.as_slice(), [-1.0, -y, 1.0, y].as_slice(), epsilon = 1e-12);
    // A line west-south-west.
    let line = ReferenceSpec::Line {
        start: [1.0, 1.0],
        heading: PI + 0.5,
        speed: 2.0,
    };
    let b = line.bounds(3.0);
    let e = line.sample(3.0).position;
    assert_abs_diff_eq!(
        b.as_slice(),
        [e.x, e.y, 1.0, 1.0].as_slice(),
        epsilon = 1e-12
    );
    // t_end = 0 is the start point.
    let s = c.sample(0.0).position;
    assert_abs_diff_eq!(
        c.bounds(0.0).as_slice(),
        [s.x, s.y, s.x, s.y].as_slice(),
        epsilon = 1e-12
    );
}

#[test]
fn json_schema_lists_every_kind() {
    let schema = schemars::schema_for!(ReferenceSpec);
    let text = schema.as_value().to_string();
    for kind in ["paper_tan", "line", "circle", "lemniscate", "spline"] {
        assert!(text.contains(kind), "{kind} missing from {text}");
    }
}

// ---------------------------------------------------------------- validate

fn fields(spec: &ReferenceSpec) -> Vec<String> {
    spec.validate().into_iter().map(|(f, _)| f).collect()
}

fn flags(spec: ReferenceSpec, field: &str, words: &str) {
    let problems = spec.validate();
    assert!(
        problems
            .iter()
            .any(|(f, rule)| f == field && rule.contains(words)),
        "{spec:?}: expected {field} '{words}', got {problems:?}"
    );
}

#[test]
fn good_specs_validate_clean() {
    for spec in [
        paper_default(),
        paper(-2.0, 2.0, 0.1, 0.7),
        paper(0.0, 5.0, 1.0, -0.3),
        ReferenceSpec::Line {
            start: [0.0, 0.0],
            heading: -3.0,
            speed: 0.1,
        },
        circle([0.0, 0.0], 1.0, 0.1, 0.0, false),
        circle([-3.0, 4.0], 0.2, 0.05, -7.0, true),
        ReferenceSpec::Lemniscate {
            center: [0.0, 0.0],
            half_width: 1.0,
            period: 60.0,
        },
    ] {
        assert_eq!(spec.validate(), vec![], "{spec:?}");
    }
}

#[test]
fn validate_paper_speed_x_positive() {
    let spec = paper(-1.0, 1.0, -0.07, 2.0 / PI);
    assert!(spec
        .validate()
        .contains(&("speed_x".into(), "must be > 0 (got -0.07)".into())));
    flags(paper(-1.0, 1.0, 0.0, 2.0 / PI), "speed_x", "> 0");
}

#[test]
fn validate_paper_x_end_after_x_start() {
    flags(paper(1.0, -1.0, 0.07, 2.0 / PI), "x_end", "> x_start");
    flags(paper(0.5, 0.5, 0.07, 2.0 / PI), "x_end", "> x_start");
}

#[test]
fn validate_paper_k_nonzero() {
    flags(paper(-1.0, 1.0, 0.07, 0.0), "k", "≠ 0");
    assert_eq!(fields(&paper(-1.0, 1.0, 0.07, 0.0)), vec!["k".to_string()]);
}

#[test]
fn validate_paper_tan_domain() {
    // |k x_end| = 1.6 ≥ π/2.
    let spec = paper(0.0, 2.0, 0.07, 0.8);
    flags(spec.clone(), "x_end", "π/2");
    assert_eq!(fields(&spec), vec!["x_end".to_string()]);
    // The start breaks it too, with a negative k.
    let spec = paper(-3.0, 1.0, 0.07, -0.6);
    flags(spec.clone(), "x_start", "π/2");
    assert_eq!(fields(&spec), vec!["x_start".to_string()]);
    // Exactly at the pole is out; just inside is in.
    flags(paper(-1.0, 1.0, 0.07, FRAC_PI_2), "x_end", "π/2");
    assert!(paper(-1.0, 1.0, 0.07, FRAC_PI_2 * (1.0 - 1e-9))
        .validate()
        .is_empty());
}

#[test]
fn validate_line_speed_positive() {
    let spec = ReferenceSpec::Line {
        start: [0.0, 0.0],
        heading: 0.0,
        speed: 0.0,
    };
    flags(spec, "speed", "> 0");
}

#[test]
fn validate_circle_radius_and_speed_positive() {
    flags(circle([0.0, 0.0], -1.0, 0.1, 0.0, false), "radius", "> 0");
    flags(circle([0.0, 0.0], 0.0, 0.1, 0.0, false), "radius", "> 0");
    flags(circle([0.0, 0.0], 1.0, -0.1, 0.0, true), "speed", "> 0");
    assert_eq!(
        fields(&circle([0.0, 0.0], 0.0, 0.0, 0.0, false)),
        vec!["radius".to_string(), "speed".to_string()]
    );
}

#[test]
fn validate_lemniscate_half_width_and_period_positive() {
    let lem = |half_width, period| ReferenceSpec::Lemniscate {
        center: [0.0, 0.0],
        half_width,
        period,
    };
    flags(lem(0.0, 10.0), "half_width", "> 0");
    flags(lem(1.0, -10.0), "period", "> 0");
}

#[test]
fn validate_every_number_finite() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for x in bad {
        flags(paper(x, 1.0, 0.07, 0.5), "x_start", "finite");
        flags(paper(-1.0, x, 0.07, 0.5), "x_end", "finite");
        flags(paper(-1.0, 1.0, x, 0.5), "speed_x", "finite");
        flags(paper(-1.0, 1.0, 0.07, x), "k", "finite");
        let line = |start, heading, speed| ReferenceSpec::Line {
            start,
            heading,
            speed,
        };
        flags(line([x, 0.0], 0.0, 1.0), "start[0]", "finite");
        flags(line([0.0, x], 0.0, 1.0), "start[1]", "finite");
        flags(line([0.0, 0.0], x, 1.0), "heading", "finite");
        flags(line([0.0, 0.0], 0.0, x), "speed", "finite");
        flags(
            circle([x, 0.0], 1.0, 1.0, 0.0, false),
            "center[0]",
            "finite",
        );
        flags(
            circle([0.0, x], 1.0, 1.0, 0.0, false),
            "center[1]",
            "finite",
        );
        flags(circle([0.0, 0.0], x, 1.0, 0.0, false), "radius", "finite");
        flags(circle([0.0, 0.0], 1.0, x, 0.0, false), "speed", "finite");
        flags(circle([0.0, 0.0], 1.0, 1.0, x, false), "phase", "finite");
        let lem = |center, half_width, period| ReferenceSpec::Lemniscate {
            center,
            half_width,
            period,
        };
        flags(lem([x, 0.0], 1.0, 1.0), "center[0]", "finite");
        flags(lem([0.0, x], 1.0, 1.0), "center[1]", "finite");
        flags(lem([0.0, 0.0], x, 1.0), "half_width", "finite");
        flags(lem([0.0, 0.0], 1.0, x), "period", "finite");
    }
}

#[test]
fn invalid_specs_do_not_panic() {
    let specs = [
        paper(1.0, -1.0, 0.0, 0.0),
        paper(f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        paper(0.0, 10.0, 1.0, 1.0),
        circle([0.0, 0.0], 0.0, 0.0, 0.0, false),
        ReferenceSpec::Line {
            start: [0.0, 0.0],
            heading: 0.0,
            speed: 0.0,
        },
        ReferenceSpec::Lemniscate {
            center: [0.0, 0.0],
            half_width: 0.0,
            period: 0.0,
        },
    ];
    for spec in &specs {
        assert!(!spec.validate().is_empty(), "{spec:?}");
        for t in [0.0, 1.0, 1e3, f64::INFINITY, f64::NAN] {
            let _ = spec.sample(t);
            let _ = spec.bounds(t);
        }
        let _ = spec.duration();
    }
}

// ---------------------------------------------------------------- TOML

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Wrapper {
    reference: ReferenceSpec,
}

#[test]
fn toml_circle_parses_with_defaults_and_round_trips() {
    let w: Wrapper = toml::from_str(
        r#"
[reference]
kind = "circle"
center = [1.0, -2]
radius = 1.5
speed = 0.1
"#,
    )
    .expect("parses");
    assert_eq!(w.reference, circle([1.0, -2.0], 1.5, 0.1, 0.0, false));
    let text = toml::to_string(&w).expect("serialises");
    assert!(text.contains("kind = \"circle\""), "{text}");
    let back: Wrapper = toml::from_str(&text).expect("parses back");
    assert_eq!(back, w);
}

#[test]
fn toml_every_kind_round_trips() {
    for reference in [
        paper(-1.0, 1.0, 0.07, 0.5),
        ReferenceSpec::Line {
            start: [0.5, 1.0],
            heading: -0.25,
            speed: 2.0,
        },
        circle([0.0, 1.0], 2.0, 0.3, 1.25, true),
        ReferenceSpec::Lemniscate {
            center: [0.0, 0.0],
            half_width: 1.0,
            period: 30.0,
        },
        spline(),
    ] {
        let w = Wrapper { reference };
        let text = toml::to_string(&w).expect("serialises");
        assert!(
            text.contains(&format!("kind = \"{}\"", w.reference.kind_name())),
            "{text}"
        );
        let back: Wrapper = toml::from_str(&text).expect("parses back");
        assert_eq!(back, w);
    }
}

#[test]
fn toml_clockwise_and_phase_parse() {
    let w: Wrapper = toml::from_str(
        "[reference]\nkind = \"circle\"\ncenter = [0, 0]\nradius = 1\nspeed = 1\nphase = 0.5\nclockwise = true\n",
    )
    .expect("parses");
    assert_eq!(w.reference, circle([0.0, 0.0], 1.0, 1.0, 0.5, true));
}

#[test]
fn toml_unknown_field_is_rejected() {
    let err = toml::from_str::<Wrapper>(
        "[reference]\nkind = \"circle\"\ncenter = [0.0, 0.0]\nradiuss = 1.0\nradius = 1.0\nspeed = 0.1\n",
    )
    .expect_err("radiuss must be rejected");
    assert!(err.to_string().contains("radiuss"), "{err}");
    for (kind, body) in [
        (
            "paper_tan",
            "x_start = -1.0\nx_end = 1.0\nspeed_x = 0.07\nspeed = 1.0\n",
        ),
        (
            "line",
            "start = [0.0, 0.0]\nheading = 0.0\nspeed = 1.0\nk = 1.0\n",
        ),
        (
            "lemniscate",
            "center = [0.0, 0.0]\nhalf_width = 1.0\nperiod = 10.0\nradius = 1.0\n",
        ),
    ] {
        let text = format!("[reference]\nkind = \"{kind}\"\n{body}");
        assert!(toml::from_str::<Wrapper>(&text).is_err(), "{text}");
    }
}

#[test]
fn toml_unknown_or_missing_kind_is_rejected() {
    let err = toml::from_str::<Wrapper>(
        "[reference]\nkind = \"spiral\"\ncenter = [0.0, 0.0]\nradius = 1.0\nspeed = 0.1\n",
    )
    .expect_err("unknown kind");
    assert!(err.to_string().contains("spiral"), "{err}");
    assert!(toml::from_str::<Wrapper>(
        "[reference]\ncenter = [0.0, 0.0]\nradius = 1.0\nspeed = 0.1\n"
    )
    .is_err());
    // Kinds are snake_case.
    assert!(toml::from_str::<Wrapper>(
        "[reference]\nkind = \"PaperTan\"\nx_start = -1.0\nx_end = 1.0\nspeed_x = 0.07\n"
    )
    .is_err());
}

#[test]
fn toml_missing_field_is_rejected() {
    assert!(toml::from_str::<Wrapper>(
        "[reference]\nkind = \"circle\"\nradius = 1.0\nspeed = 0.1\n"
    )
    .is_err());
}

// ---------------------------------------------------------------- spline

/// A closed loop through six points of a 2 m × 1.2 m tank area, 60 s per loop.
fn spline() -> ReferenceSpec {
    ReferenceSpec::Spline {
        waypoints: vec![
            [-0.8, -0.4],
            [0.0, -0.6],
            [0.8, -0.3],
            [0.7, 0.4],
            [0.0, 0.2],
            [-0.7, 0.5],
        ],
        period: 60.0,
    }
}

#[test]
fn spline_passes_through_its_waypoints_and_closes() {
    let s = spline();
    let ReferenceSpec::Spline { waypoints, period } = s.clone() else {
        unreachable!()
    };
    let h = period / waypoints.len() as f64;
    for (k, w) in waypoints.iter().enumerate() {
        let p = s.sample(k as f64 * h).position;
        assert_abs_diff_eq!(p.x, w[0], epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, w[1], epsilon = 1e-12);
    }
    for t in [0.0, 3.3, 17.0, 59.9] {
        let (a, b) = (s.sample(t), s.sample(t + period));
        assert_abs_diff_eq!((a.position - b.position).norm(), 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(
            (a.acceleration - b.acceleration).norm(),
            0.0,
            epsilon = 1e-12
        );
    }
}

#[test]
fn spline_is_c2_at_its_knots_with_a_constant_jerk_between() {
    let s = spline();
    let h = 10.0;
    let e = 1e-7;
    for k in 0..7 {
        let t = k as f64 * h;
        // either side of the knot, less the motion over 2e (a jump would be O(1))
        let (l, r) = (s.sample(t - e), s.sample(t + e));
        let dp = r.position - l.position - (l.velocity + r.velocity) * e;
        let dv = r.velocity - l.velocity - (l.acceleration + r.acceleration) * e;
        let da = r.acceleration - l.acceleration - (l.jerk + r.jerk) * e;
        assert!(dp.norm() < 1e-12, "position jumps at knot {k}: {dp:?}");
        assert!(dv.norm() < 1e-12, "velocity jumps at knot {k}: {dv:?}");
        assert!(da.norm() < 1e-12, "acceleration jumps at knot {k}: {da:?}");
        // jerk is constant on a segment
        let (a, b) = (s.sample(t + 0.1 * h), s.sample(t + 0.9 * h));
        assert_abs_diff_eq!((a.jerk - b.jerk).norm(), 0.0, epsilon = 1e-15);
    }
}

#[test]
fn spline_derivatives_match_finite_differences() {
    let s = spline();
    for k in 0..6 {
        for frac in [0.13, 0.5, 0.77] {
            let t = (k as f64 + frac) * 10.0;
            check_derivatives(&s, t).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

#[test]
fn spline_bounds_contain_the_path_and_are_reached() {
    let s = spline();
    for t_end in [7.0, 23.5, 60.0, 150.0] {
        let b = s.bounds(t_end);
        let mut seen = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for q in 0..=20000 {
            let p = s.sample(t_end * q as f64 / 20000.0).position;
            seen = [
                seen[0].min(p.x),
                seen[1].min(p.y),
                seen[2].max(p.x),
                seen[3].max(p.y),
            ];
        }
        for c in 0..4 {
            let outside = if c < 2 {
                b[c] - seen[c]
            } else {
                seen[c] - b[c]
            };
            assert!(
                outside <= 1e-12,
                "t_end {t_end}: path outside the box {b:?} ({seen:?})"
            );
            assert!(
                (b[c] - seen[c]).abs() < 1e-6,
                "t_end {t_end}: box {b:?} not reached ({seen:?})"
            );
        }
    }
}

#[test]
fn spline_rules_name_the_field() {
    let sp = |w: Vec<[f64; 2]>, period: f64| ReferenceSpec::Spline {
        waypoints: w,
        period,
    };
    flags(
        sp(vec![[0.0, 0.0], [1.0, 0.0]], 10.0),
        "waypoints",
        "needs 3 to 256 points (got 2)",
    );
    flags(
        sp(vec![[0.0, 0.0]; 300], 10.0),
        "waypoints",
        "needs 3 to 256 points (got 300)",
    );
    flags(
        sp(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 10.0),
        "waypoints[2]",
        "repeats waypoints[1]",
    );
    flags(
        sp(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 0.0),
        "period",
        "must be > 0",
    );
    flags(
        sp(vec![[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]], 10.0),
        "waypoints[1][0]",
        "finite",
    );
    // back and forth along a line: the loop stops where it turns round
    flags(
        sp(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [1.0, 0.0]], 10.0),
        "waypoints",
        "the spline stops",
    );
    assert!(spline().validate().is_empty(), "{:?}", spline().validate());
}

#[test]
fn spline_waypoint_with_three_numbers_is_rejected() {
    let text = "[reference]\nkind = \"spline\"\nwaypoints = [[0.0, 0.0], [1.0, 0.0, 5.0], [0.0, 1.0]]\nperiod = 10.0\n";
    let err = toml::from_str::<Wrapper>(text).unwrap_err().to_string();
    assert!(err.contains("invalid length 3"), "{err}");
}
