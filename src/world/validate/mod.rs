//! The semantic rules of a world file, as (field path, rule broken) pairs, all collected at
//! once. Types, unknown and missing keys are serde's job; spans are the loader's.
//!
//! This file owns [`validate`], the walk over every section of a world, with its rules for the
//! name, the events (gusts, faults) and the geometry at t = 0. The field checks the rules are
//! made of are in `fields`, the sizes that bound a run's time and memory in `limits`, and the
//! stability rules of the explicit integration (the stiffest time constant, the anisotropic
//! added mass, a chain cable's sub-steps) in `stability`.

mod fields;
mod limits;
mod reach;
mod stability;

use super::{hull_aabb, hulls_overlap, CableModel, Fault, ObstacleShape, World};
use fields::{body_ref, drag, hull, in_run, nonneg, nonneg_as, pos, vehicle_index, whole_steps};
use limits::limits;
pub use limits::{DEFAULT_MAX_STEPS, MAX_ACTIVE_GUSTS, MAX_SAMPLES_IN_FLIGHT};
pub use reach::reference_leaves_tank;
pub use stability::stiffest_time_constant;
use stability::{added_mass, chain_rules};

/// Longest world name (it becomes part of a directory name).
const NAME_MAX: usize = 100;

/// A name that is safe as one path component: no separators, no `..`, no control characters.
fn valid_name(name: &str) -> bool {
    name.len() <= NAME_MAX
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// Every semantic rule broken by `w`, except the controller section's, which only the
/// controller catalogue can judge (see [`super::Model::compile`]).
pub fn validate(w: &World) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let o = &mut out;
    if w.name.trim().is_empty() {
        o.push(("name".into(), "must not be empty".into()));
    } else if !valid_name(&w.name) {
        o.push((
            "name".into(),
            format!(
                "names the run directory (runs/<name>-…): use 1 to {NAME_MAX} letters, digits, `_`, `-` and `.`, not starting with `.` (got {:?})",
                w.name
            ),
        ));
    }
    pos(o, "tank.size[0]".into(), w.tank.size[0]);
    pos(o, "tank.size[1]".into(), w.tank.size[1]);
    if w.tank.walls {
        pos(o, "tank.wall_thickness".into(), w.tank.wall_thickness);
    }

    match w.water.current {
        super::Current::GaussMarkov { sigma, tau, .. } => {
            nonneg(o, "water.current.sigma".into(), sigma);
            pos(o, "water.current.tau".into(), tau);
        }
        super::Current::PointVortex { core_radius, .. } => {
            pos(o, "water.current.core_radius".into(), core_radius)
        }
        super::Current::DoubleGyre { epsilon, omega, .. } => {
            nonneg(o, "water.current.omega".into(), omega);
            if !(0.0..0.5).contains(&epsilon) {
                o.push((
                    "water.current.epsilon".into(),
                    format!("the gyre perturbation must be in [0, 0.5) (got {epsilon})"),
                ));
            }
        }
        _ => {}
    }

    let mut windages = vec![("load.windage".to_string(), w.load.windage.as_ref())];
    for (i, v) in w.vehicles.iter().enumerate() {
        windages.push((format!("vehicles[{i}].windage"), v.windage.as_ref()));
    }
    super::wind::validate(w.wind.as_ref(), &windages, o);
    let mut drifts = vec![("load.wave_drift".to_string(), w.load.wave_drift.as_ref())];
    for (i, v) in w.vehicles.iter().enumerate() {
        drifts.push((format!("vehicles[{i}].wave_drift"), v.wave_drift.as_ref()));
    }
    super::waves::validate(w.water.waves.as_ref(), &drifts, w.simulation.dt, o);
    super::obstacles::validate(&w.obstacles, o);

    let l = &w.load;
    hull(o, "load.hull", &l.hull);
    pos(o, "load.mass".into(), l.mass);
    pos(o, "load.inertia".into(), l.inertia);
    drag(o, "load.drag", &l.drag);
    added_mass(o, "load.added_mass", l.mass, &l.added_mass);

    if w.vehicles.is_empty() {
        o.push((
            "vehicles".into(),
            "a towing world needs at least one vehicle ([[vehicles]]); with none there is nothing \
             to tow or control"
                .into(),
        ));
    }
    for (i, v) in w.vehicles.iter().enumerate() {
        let p = format!("vehicles[{i}]");
        hull(o, &format!("{p}.hull"), &v.hull);
        pos(o, format!("{p}.mass"), v.mass);
        pos(o, format!("{p}.inertia"), v.inertia);
        drag(o, &format!("{p}.drag"), &v.drag);
        added_mass(o, &format!("{p}.added_mass"), v.mass, &v.added_mass);
        let t = &v.thrusters;
        pos(o, format!("{p}.thrusters.separation"), t.separation);
        nonneg(o, format!("{p}.thrusters.lag"), t.lag);
        nonneg(o, format!("{p}.thrusters.deadband"), t.deadband);
        if !(0.0..=1.0).contains(&t.reverse_efficiency) {
            o.push((
                format!("{p}.thrusters.reverse_efficiency"),
                format!("must be in [0, 1] (got {})", t.reverse_efficiency),
            ));
        }
        if let Some(l) = &t.speed_loop {
            let q = format!("{p}.thrusters.speed_loop");
            nonneg(o, format!("{q}.kp"), l.kp);
            nonneg(o, format!("{q}.ki"), l.ki);
            nonneg(o, format!("{q}.time_constant"), l.time_constant);
            if l.kp <= 0.0 && l.ki <= 0.0 {
                o.push((format!("{q}.kp"), "kp or ki must be > 0".into()));
            }
            if v.drag.xu <= 0.0 && v.drag.xuu <= 0.0 {
                o.push((
                    q,
                    "the speed set point comes from the vehicle's surge drag: needs xu > 0 or xuu > 0"
                        .into(),
                ));
            }
        }
        if t.max < t.min {
            o.push((
                format!("{p}.thrusters.max"),
                format!("thruster max must be ≥ min (max {} < min {})", t.max, t.min),
            ));
        }
        let c = &v.cable;
        pos(o, format!("{p}.cable.length"), c.length);
        if let Some(b) = c.breaking_load {
            pos(o, format!("{p}.cable.breaking_load"), b);
        }
        if let CableModel::Elastic {
            stiffness,
            damping,
            backstop,
        } = c.model
        {
            pos(o, format!("{p}.cable.model.stiffness"), stiffness);
            nonneg(o, format!("{p}.cable.model.damping"), damping);
            if backstop <= 1.0 {
                o.push((
                    format!("{p}.cable.model.backstop"),
                    format!("the backstop must be > 1 × the cable length (got {backstop})"),
                ));
            }
        }
        if let Some(spec) = c.model.chain_spec(c.length) {
            chain_rules(o, &p, &spec, &c.model, w.simulation.dt);
        }
        if let super::VehicleStart::Cable { slack, .. } = v.start {
            if !(0.0..1.0).contains(&slack) {
                o.push((
                    format!("{p}.start.slack"),
                    format!("slack must be in [0, 1) (got {slack})"),
                ));
            }
        }
    }

    let s = &w.sensors;
    for (k, x) in [
        ("position_noise", s.position_noise),
        ("heading_noise", s.heading_noise),
        ("velocity_noise", s.velocity_noise),
        ("yaw_rate_noise", s.yaw_rate_noise),
    ] {
        nonneg_as(o, format!("sensors.{k}"), x, "a noise standard deviation");
    }
    nonneg(o, "sensors.latency".into(), s.latency);
    if s.latency > w.simulation.duration {
        o.push((
            "sensors.latency".into(),
            format!(
                "must not exceed the run's duration {} s (got {})",
                w.simulation.duration, s.latency
            ),
        ));
    }
    nonneg(o, "sensors.rate".into(), s.rate);
    if !(0.0..=1.0).contains(&s.dropout) {
        o.push((
            "sensors.dropout".into(),
            format!("a probability must be in [0, 1] (got {})", s.dropout),
        ));
    }

    let b = &w.controller.belief;
    for (k, x) in [
        ("load_mass_factor", b.load_mass_factor),
        ("load_drag_factor", b.load_drag_factor),
        ("vehicle_mass_factor", b.vehicle_mass_factor),
        ("vehicle_drag_factor", b.vehicle_drag_factor),
    ] {
        pos(o, format!("controller.belief.{k}"), x);
    }
    events(w, o);
    monitors(w, o);

    let reference = w.reference.validate();
    let reference_ok = reference.is_empty();
    for (k, rule) in reference {
        o.push((format!("reference.{k}"), rule));
    }

    let sim = &w.simulation;
    pos(o, "simulation.dt".into(), sim.dt);
    if sim.substeps == 0 {
        o.push(("simulation.substeps".into(), "must be ≥ 1 (got 0)".into()));
    }
    pos(o, "simulation.control_rate".into(), sim.control_rate);
    pos(o, "simulation.log_rate".into(), sim.log_rate);
    pos(o, "simulation.duration".into(), sim.duration);
    limits(w, o);
    whole_steps(
        o,
        "simulation.control_rate",
        "control",
        sim.control_rate,
        sim.dt,
    );
    whole_steps(o, "simulation.log_rate", "log", sim.log_rate, sim.dt);
    if s.rate > 0.0 {
        whole_steps(o, "sensors.rate", "sensor", s.rate, sim.dt);
    }
    if sim.settle_time < 0.0 || (sim.duration > 0.0 && sim.settle_time >= sim.duration) {
        o.push((
            "simulation.settle_time".into(),
            format!(
                "must be in [0, duration = {} s) (got {})",
                sim.duration, sim.settle_time
            ),
        ));
    }
    if sim.duration < 1.0 / sim.control_rate && sim.duration > 0.0 && sim.control_rate > 0.0 {
        o.push((
            "simulation.duration".into(),
            format!(
                "must be at least one control period, 1/control_rate = {} s (got {}): a shorter \
                 run has no control tick and would end `completed` having done nothing",
                1.0 / sim.control_rate,
                sim.duration
            ),
        ));
    }
    if let Some(d) = w.reference.duration() {
        if sim.duration > d + 1e-9 {
            o.push((
                "simulation.duration".into(),
                format!(
                    "must not exceed the reference's duration {d:.4} s (got {})",
                    sim.duration
                ),
            ));
        }
    }
    if sim.dt > 0.0
        && !o
            .iter()
            .any(|(p, _)| p.contains("mass") || p.contains("drag"))
    {
        let (tau, what) = stiffest_time_constant(w);
        if sim.dt > 0.5 * tau {
            o.push((
                "simulation.dt".into(),
                format!(
                    "dt = {} s is too large for the stiffest time constant, {what} = {tau:.4} s: \
                     need dt ≤ τ/2 = {:.4} s",
                    sim.dt,
                    0.5 * tau
                ),
            ));
        }
    }

    // geometry at t = 0 (only meaningful when the shapes themselves are valid)
    if !o
        .iter()
        .any(|(p, _)| p.contains("hull") || p.starts_with("reference"))
    {
        geometry(w, o);
    }
    // the reference against the tank and the team: judged when the reference, the run's
    // length and the bodies at t = 0 are valid (a body outside the tank is the first thing)
    let clean = !o.iter().any(|(p, _)| {
        ["simulation.duration", "vehicles", "tank", "load"]
            .iter()
            .any(|q| p.starts_with(q))
    });
    if reference_ok && sim.duration > 0.0 && clean {
        reach::reference_reach(w, o);
    }
    out
}

/// Gusts and faults: times within the run, bodies and vehicles that exist, durations > 0.
fn events(w: &World, o: &mut Vec<(String, String)>) {
    let (n, run) = (w.vehicles.len(), w.simulation.duration);
    if let Some(g) = &w.disturbances.gusts {
        nonneg(o, "disturbances.gusts.rate".into(), g.rate);
        nonneg(o, "disturbances.gusts.impulse_mean".into(), g.impulse_mean);
        nonneg(o, "disturbances.gusts.impulse_std".into(), g.impulse_std);
        pos(o, "disturbances.gusts.duration".into(), g.duration);
        if g.on == super::GustTargets::Vehicles && n == 0 {
            o.push((
                "disturbances.gusts.on".into(),
                "gusts on `vehicles` need at least one vehicle".into(),
            ));
        }
    }
    for (i, g) in w.disturbances.gusts_at.iter().enumerate() {
        let p = format!("disturbances.gusts_at[{i}]");
        in_run(o, format!("{p}.t"), g.t, run);
        pos(o, format!("{p}.duration"), g.duration);
        body_ref(o, format!("{p}.body"), g.body, n);
    }
    for (i, f) in w.faults.iter().enumerate() {
        let p = format!("faults[{i}]");
        in_run(o, format!("{p}.t"), f.t(), run);
        match *f {
            Fault::CableBreak { vehicle, .. } | Fault::ThrusterDead { vehicle, .. } => {
                vehicle_index(o, format!("{p}.vehicle"), vehicle, n)
            }
            Fault::SensorBlackout { body, duration, .. } => {
                body_ref(o, format!("{p}.body"), body, n);
                pos(o, format!("{p}.duration"), duration);
            }
        }
    }
}

fn geometry(w: &World, o: &mut Vec<(String, String)>) {
    let lp = w.load_start();
    let mut bodies = vec![("load".to_string(), w.load.hull, lp)];
    for (i, v) in w.vehicles.iter().enumerate() {
        let vp = w.vehicle_start(i);
        bodies.push((format!("vehicles[{i}]"), v.hull, vp));
        let a = lp.transform(v.cable.load_point(&w.load));
        let b = vp.transform(v.cable.vehicle_attach);
        let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        if d > v.cable.length * (1.0 + 1e-9) {
            o.push((
                format!("vehicles[{i}].start"),
                format!(
                    "the cable starts longer than its length: attach points are {d:.4} m apart, length is {} m",
                    v.cable.length
                ),
            ));
        }
    }
    let (hx, hy) = (w.tank.size[0] / 2.0, w.tank.size[1] / 2.0);
    for (name, h, p) in &bodies {
        let b = hull_aabb(h, p);
        if b[0] < -hx || b[1] < -hy || b[2] > hx || b[3] > hy {
            o.push((
                format!("{name}.start"),
                format!(
                    "the body starts outside the tank: its hull spans x [{:.3}, {:.3}], y [{:.3}, {:.3}], the tank is ±{hx} × ±{hy} m",
                    b[0], b[2], b[1], b[3]
                ),
            ));
        }
    }
    for i in 0..bodies.len() {
        for j in i + 1..bodies.len() {
            let (ni, hi, pi) = &bodies[i];
            let (nj, hj, pj) = &bodies[j];
            if hulls_overlap(hi, pi, hj, pj) {
                o.push((
                    format!("{nj}.start"),
                    format!("the hulls of {ni} and {nj} overlap at t = 0"),
                ));
            }
        }
    }
    // the obstacles' shapes exist only once their own rules hold
    if !o.iter().any(|(p, _)| p.starts_with("obstacles")) {
        let shapes: Vec<_> = w.obstacles.iter().map(ObstacleShape::new).collect();
        for (name, h, p) in &bodies {
            for (k, s) in shapes.iter().enumerate() {
                if s.distance(h, p) <= 0.0 {
                    o.push((
                        format!("{name}.start"),
                        format!("the hull of {name} touches obstacles[{k}] at t = 0"),
                    ));
                }
            }
        }
    }
}

/// Each monitor bound in (0, its upper limit]: a bound above it would switch the monitor off
/// without saying so (`max_speed = 1e308`); `off` does that explicitly.
fn monitors(w: &World, o: &mut Vec<(String, String)>) {
    let m = &w.monitors;
    let tank = 10.0 * w.tank.size[0].max(w.tank.size[1]);
    for (k, v, limit, why) in [
        (
            "max_stretch",
            m.max_stretch,
            super::MAX_STRETCH_LIMIT,
            "a cable with its ends twice its length apart is not towing".to_string(),
        ),
        (
            "max_speed",
            m.max_speed,
            super::MAX_SPEED_LIMIT,
            "far above any surface vehicle".to_string(),
        ),
        (
            "tank_margin",
            m.tank_margin,
            tank,
            "ten times the tank's longer side: a body that far beyond its edge has left it"
                .to_string(),
        ),
    ] {
        // a world built in code skips the loader's finite-number scan
        if !(v > 0.0 && v.is_finite()) {
            o.push((
                format!("monitors.{k}"),
                format!("a monitor bound must be > 0 and finite (got {v})"),
            ));
        } else if v > limit {
            o.push((
                format!("monitors.{k}"),
                format!(
                    "must be at most {limit} ({why}; got {v}); to run without this monitor, \
                     say so: `off = [\"{k}\"]`"
                ),
            ));
        }
    }
    for (i, n) in m.off.iter().enumerate() {
        if m.off[..i].contains(n) {
            o.push((
                format!("monitors.off[{i}]"),
                "lists a monitor twice".to_string(),
            ));
        }
    }
}
