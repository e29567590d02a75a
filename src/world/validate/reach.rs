//! The reference against the tank and the team: a world whose reference path leaves the tank
//! (less the team's reach), or moves faster than any of its vehicles can go, can only mislead
//! (the run ends on a wall or "completes" with an enormous error), so it is refused before
//! the run like any other broken rule. The suites' pre-check uses the same rule.

use super::super::{hull_radius, Current, MonitorName, World};

/// Samples of the reference's speed over a run. Every world of a sweep is compiled (up to
/// 100 000), so this stays cheap (~0.1 ms); a peak between samples is missed, which can only
/// let a world through, never refuse one that is fine.
const SPEED_SAMPLES: usize = 2_000;

/// Why the reference leaves the tank, if it does: the path's box over the run must stay
/// inside the tank less the team's reach (the longest cable plus its vehicle's hull radius),
/// so that no vehicle is pushed into a wall by the reference itself. Without walls the tank
/// reaches as far as its monitor (`tank_margin` beyond its extent; no bound when it is off).
pub fn reference_leaves_tank(w: &World) -> Option<String> {
    let reach = w
        .vehicles
        .iter()
        .map(|v| v.cable.length + hull_radius(&v.hull))
        .fold(0.0, f64::max);
    let d = w.simulation.duration;
    let b = w.reference.bounds(d);
    // without walls a body may go as far as the tank monitor lets it (extent + tank_margin)
    let (pad, edge) = if w.tank.walls {
        (0.0, "")
    } else if w.monitors.is_on(MonitorName::TankMargin) {
        (
            w.monitors.tank_margin,
            " (without walls: its extent plus tank_margin)",
        )
    } else {
        return None;
    };
    let (hx, hy) = (
        w.tank.size[0] / 2.0 + pad - reach,
        w.tank.size[1] / 2.0 + pad - reach,
    );
    let inside = b[0] >= -hx && b[1] >= -hy && b[2] <= hx && b[3] <= hy;
    (!inside).then(|| {
        format!(
            "the reference leaves the tank: over the {d} s run the `{}` path spans x [{:.3}, {:.3}], \
             y [{:.3}, {:.3}] m, but with the team's reach of {reach:.3} m (cable + hull) it must \
             stay within ±{hx:.3} × ±{hy:.3} m of the centre of the {} × {} m tank{edge}",
            w.reference.kind_name(),
            b[0],
            b[2],
            b[1],
            b[3],
            w.tank.size[0],
            w.tank.size[1]
        )
    })
}

/// A vehicle's top surge speed through still water: both thrusters at their maximum against
/// its surge drag, Xu·u + Xuu·u² = 2·max (infinite without drag).
fn top_speed(xu: f64, xuu: f64, thrust: f64) -> f64 {
    if thrust <= 0.0 {
        0.0
    } else if xuu > 0.0 {
        (-xu + (xu * xu + 4.0 * xuu * thrust).sqrt()) / (2.0 * xuu)
    } else if xu > 0.0 {
        thrust / xu
    } else {
        f64::INFINITY
    }
}

/// An upper bound of the current's speed anywhere (m/s); infinite where none is simple (the
/// double gyre), which leaves the speed rule to the other terms.
fn current_bound(c: &Current) -> f64 {
    match *c {
        Current::None => 0.0,
        Current::Uniform { velocity } => velocity[0].hypot(velocity[1]),
        // five standard deviations of each component
        Current::GaussMarkov { mean, sigma, .. } => {
            mean[0].hypot(mean[1]) + 5.0 * std::f64::consts::SQRT_2 * sigma
        }
        // the Lamb–Oseen profile peaks at 0.64 Γ/(2π r_c)
        Current::PointVortex {
            circulation,
            core_radius,
            ..
        } => circulation.abs() / (std::f64::consts::TAU * core_radius),
        Current::DoubleGyre { .. } => f64::INFINITY,
    }
}

/// The reference's rules against the tank and the team, pushed to `o` at `reference`.
pub(super) fn reference_reach(w: &World, o: &mut Vec<(String, String)>) {
    if let Some(why) = reference_leaves_tank(w) {
        o.push(("reference".into(), why));
    }
    let d = w.simulation.duration;
    if w.vehicles.is_empty() {
        return;
    }
    let peak = (0..=SPEED_SAMPLES)
        .map(|k| {
            w.reference
                .sample(d * k as f64 / SPEED_SAMPLES as f64)
                .velocity
                .norm()
        })
        .fold(0.0, f64::max);
    let (fastest, top) = w
        .vehicles
        .iter()
        .enumerate()
        .map(|(i, v)| (i, top_speed(v.drag.xu, v.drag.xuu, 2.0 * v.thrusters.max)))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let water = current_bound(&w.water.current);
    // 1 % above what can be reached: the sampled peak and the drag balance are not exact
    if peak > 1.01 * (top + water) {
        o.push((
            "reference".into(),
            format!(
                "the reference moves at up to {peak:.4} m/s, faster than any vehicle can go: the \
                 fastest, vehicles[{fastest}], tops out at {top:.4} m/s through the water (both \
                 thrusters at {} N against its surge drag) and the current adds at most \
                 {water:.4} m/s",
                w.vehicles[fastest].thrusters.max
            ),
        ));
    }
}
