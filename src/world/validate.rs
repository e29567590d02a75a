//! The semantic rules of a world file, as (field path, rule broken) pairs, all collected at
//! once. Types, unknown and missing keys are serde's job; spans are the loader's.

use super::{hull_aabb, hulls_overlap, AddedMass, BodyRef, CableModel, Drag, Fault, Hull, World};

/// Characteristic speeds at which the quadratic drag is linearised for the time-step rule.
const CHAR_SPEED: f64 = 0.5; // m/s: a fast mASV in a tank
const CHAR_YAW_RATE: f64 = 2.0; // rad/s

/// The stiffest (shortest) time constant of the world, and what it belongs to.
///
/// Drag and spring forces are held constant over a step (zero-order hold), so they behave like
/// explicit Euler: the step must stay well below the shortest drag time constant m/(∂F/∂v) and
/// below the period of an elastic cable.
pub fn stiffest_time_constant(w: &World) -> (f64, String) {
    let mut best = (f64::INFINITY, String::from("none"));
    let mut consider = |tau: f64, what: String| {
        if tau.is_finite() && tau > 0.0 && tau < best.0 {
            best = (tau, what);
        }
    };
    // with the anisotropic added mass on, the explicit feedback makes the drag recursion of
    // the heavier axis as stiff as a body of mass m + min(surge, sway) (see `AddedMass`)
    let lin = |m: f64, a: &AddedMass| {
        if a.anisotropic {
            m + a.surge.min(a.sway)
        } else {
            a.folded_mass(m)
        }
    };
    let mut body = |name: &str, m: f64, j: f64, d: &Drag| {
        consider(
            m / (d.xu + 2.0 * d.xuu * CHAR_SPEED),
            format!("{name} surge drag τ = m/(Xu + 2·Xuu·{CHAR_SPEED} m/s)"),
        );
        consider(
            m / (d.yv + 2.0 * d.yvv * CHAR_SPEED),
            format!("{name} sway drag τ = m/(Yv + 2·Yvv·{CHAR_SPEED} m/s)"),
        );
        consider(
            j / (d.nr + 2.0 * d.nrr * CHAR_YAW_RATE),
            format!("{name} yaw drag τ = I/(Nr + 2·Nrr·{CHAR_YAW_RATE} rad/s)"),
        );
    };
    let lm = w.load.added_mass.folded_mass(w.load.mass);
    body(
        "load",
        lin(w.load.mass, &w.load.added_mass),
        w.load.inertia + w.load.added_mass.yaw,
        &w.load.drag,
    );
    let mut springs = Vec::new();
    for (i, v) in w.vehicles.iter().enumerate() {
        let m = v.added_mass.folded_mass(v.mass);
        body(
            &format!("vehicles[{i}]"),
            lin(v.mass, &v.added_mass),
            v.inertia + v.added_mass.yaw,
            &v.drag,
        );
        if let CableModel::Elastic { stiffness, .. } = v.cable.model {
            let mu = m * lm / (m + lm);
            springs.push((
                (mu / stiffness).sqrt(),
                format!("vehicles[{i}].cable elastic period τ = √(μ/k)"),
            ));
        }
        // a chain's end forces are held over the step like a spring's: the hull on the whole
        // line's stiffness EA/L is the same explicit oscillator
        if let CableModel::Chain { ea, .. } = v.cable.model {
            let mu = m * lm / (m + lm);
            let k = ea / v.cable.length;
            if k.is_finite() && k > 0.0 {
                springs.push((
                    (mu / k).sqrt(),
                    format!("vehicles[{i}].cable chain's axial period on the hulls τ = √(μ·L/EA)"),
                ));
            }
        }
    }
    for (t, what) in springs {
        consider(t, what);
    }
    best
}

/// Physics steps a run may take unless `simulation.max_steps` says otherwise: ≈ 50 s of wall
/// time with two vehicles (≈ 200 k steps/s, `flotilla bench --vehicles 2`, release), 11.6 h
/// simulated at the paper tank's 240 Hz.
pub const DEFAULT_MAX_STEPS: u64 = 10_000_000;
/// Log rows of a run: log.csv (≈ 0.9 kB a row with two vehicles), and compare's traces and a
/// replay hold every row in memory. Not raisable: a lower `log_rate` gives the same run.
pub const MAX_LOG_ROWS: f64 = 1e6;
/// Solver substeps: each costs a full constraint solve per step; past this a smaller dt is both
/// cheaper and more accurate.
pub const MAX_SUBSTEPS: u32 = 100;
/// Random gusts active at once (rate × max(gust duration, dt)): the gust queue is reserved for
/// ten times this, so a step never allocates; also the per-step cost of the gusts.
pub const MAX_ACTIVE_GUSTS: f64 = 1000.0;
/// Random gusts expected over a run (rate × duration): the arrivals are drawn one by one.
pub const MAX_GUSTS_PER_RUN: f64 = 1e6;
/// Sensor samples in flight (latency × sample rate): the latency queue is allocated up front.
pub const MAX_SAMPLES_IN_FLIGHT: f64 = 1e4;

/// The sizes that drive a run's time and memory: steps, log rows, substeps, gusts and the
/// sensor queue, each checked before anything is allocated for them.
fn limits(w: &World, o: &mut Vec<(String, String)>) {
    let sim = &w.simulation;
    if sim.substeps > MAX_SUBSTEPS {
        o.push((
            "simulation.substeps".into(),
            format!(
                "must be ≤ {MAX_SUBSTEPS} (got {}): lower dt instead, which is cheaper and more accurate",
                sim.substeps
            ),
        ));
    }
    if !(sim.dt > 0.0 && sim.duration > 0.0) {
        return;
    }
    let steps = sim.duration / sim.dt;
    let max = sim.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
    let how = if sim.max_steps.is_some() {
        "raise `simulation.max_steps`"
    } else {
        "set `simulation.max_steps` to allow more"
    };
    if steps.round() > max as f64 {
        o.push((
            "simulation.duration".into(),
            format!(
                "the run would take {steps:.3e} physics steps (duration {} s / dt {} s), more than \
                 the limit of {max}; {how}",
                sim.duration, sim.dt
            ),
        ));
    } else {
        let per_step = chain_work_per_step(w);
        let work = steps.round() * (1.0 + per_step / CHAIN_SUBSTEPS_PER_STEP);
        if work > max as f64 {
            o.push((
                "simulation.duration".into(),
                format!(
                    "the run's chain cables would take {:.3e} segment sub-steps ({steps:.3e} \
                     physics steps × {per_step} segments × sub-steps), as much work as {work:.3e} \
                     physics steps ({CHAIN_SUBSTEPS_PER_STEP} segment sub-steps a step), more \
                     than the limit of {max}; {how}, or use fewer segments or a softer line",
                    steps.round() * per_step
                ),
            ));
        }
    }
    if sim.log_rate > 0.0 {
        let rows = sim.duration * sim.log_rate.min(1.0 / sim.dt);
        if rows > MAX_LOG_ROWS {
            o.push((
                "simulation.log_rate".into(),
                format!(
                    "the log would have {rows:.3e} rows (duration {} s × log_rate {} Hz), more than \
                     the limit of {MAX_LOG_ROWS:e}; lower log_rate",
                    sim.duration, sim.log_rate
                ),
            ));
        }
    }
    if let Some(g) = &w.disturbances.gusts {
        let active = g.rate * g.duration.max(sim.dt);
        if active > MAX_ACTIVE_GUSTS {
            o.push((
                "disturbances.gusts.rate".into(),
                format!(
                    "{active:.3e} random gusts would act at once (rate {} Hz × duration {} s), more \
                     than the limit of {MAX_ACTIVE_GUSTS}; use fewer, stronger gusts",
                    g.rate, g.duration
                ),
            ));
        }
        let total = g.rate * sim.duration;
        if total > MAX_GUSTS_PER_RUN {
            o.push((
                "disturbances.gusts.rate".into(),
                format!(
                    "{total:.3e} random gusts expected in the run (rate {} Hz × duration {} s), \
                     more than the limit of {MAX_GUSTS_PER_RUN:e}",
                    g.rate, sim.duration
                ),
            ));
        }
    }
    let s = &w.sensors;
    // rate 0: a sample every control tick
    let rate = if s.rate > 0.0 {
        s.rate
    } else {
        sim.control_rate
    };
    let in_flight = s.latency * rate;
    if in_flight > MAX_SAMPLES_IN_FLIGHT {
        o.push((
            "sensors.latency".into(),
            format!(
                "{in_flight:.3e} sensor samples would be in flight (latency {} s × {rate} Hz), more \
                 than the limit of {MAX_SAMPLES_IN_FLIGHT:e}; lower sensors.rate",
                s.latency
            ),
        ));
    }
}

/// Largest |Δ|/(m + m_a) of the explicit anisotropic added mass: an acceleration error is
/// multiplied by −Δ/(m + m_a) every step, so this bound at least halves it per step.
pub const ANISOTROPY_MAX: f64 = 0.5;

fn added_mass(out: &mut Vec<(String, String)>, path: &str, m: f64, a: &AddedMass) {
    for (k, v) in [("surge", a.surge), ("sway", a.sway), ("yaw", a.yaw)] {
        nonneg(out, format!("{path}.{k}"), v);
    }
    let total = a.folded_mass(m);
    let d = a.delta();
    if total > 0.0 && d.abs() > ANISOTROPY_MAX * total {
        out.push((
            format!("{path}.anisotropic"),
            format!(
                "the explicit anisotropic added mass is stable only for |surge − sway|/2 ≤ \
                 {ANISOTROPY_MAX}·(mass + (surge + sway)/2): |Δ| = {:.4} kg > {:.4} kg",
                d.abs(),
                ANISOTROPY_MAX * total
            ),
        ));
    }
}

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

/// A scheduled time must lie within the run.
fn in_run(out: &mut Vec<(String, String)>, path: String, t: f64, duration: f64) {
    if !(0.0..=duration).contains(&t) {
        out.push((
            path,
            format!("must be within the run, in [0, duration = {duration} s] (got {t})"),
        ));
    }
}

fn vehicle_index(out: &mut Vec<(String, String)>, path: String, i: usize, n: usize) {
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

fn body_ref(out: &mut Vec<(String, String)>, path: String, b: BodyRef, n: usize) {
    if let BodyRef::Vehicle(i) = b {
        vehicle_index(out, path, i, n);
    }
}

fn pos(out: &mut Vec<(String, String)>, path: String, v: f64) {
    if v <= 0.0 {
        out.push((path, format!("must be > 0 (got {v})")));
    }
}

/// `v` ≥ 0, the rule said of `subject` ("{subject} must be ≥ 0").
fn nonneg_as(out: &mut Vec<(String, String)>, path: String, v: f64, subject: &str) {
    if v < 0.0 {
        out.push((path, format!("{subject} must be ≥ 0 (got {v})")));
    }
}

fn nonneg(out: &mut Vec<(String, String)>, path: String, v: f64) {
    if v < 0.0 {
        out.push((path, format!("must be ≥ 0 (got {v})")));
    }
}

fn hull(out: &mut Vec<(String, String)>, path: &str, h: &Hull) {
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

fn drag(out: &mut Vec<(String, String)>, path: &str, d: &Drag) {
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

fn whole_steps(out: &mut Vec<(String, String)>, path: &str, what: &str, rate: f64, dt: f64) {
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
    let m = &w.monitors;
    for (k, v) in [
        ("max_stretch", m.max_stretch),
        ("max_speed", m.max_speed),
        ("tank_margin", m.tank_margin),
    ] {
        // a world built in code skips the loader's finite-number scan
        if !(v > 0.0 && v.is_finite()) {
            o.push((
                format!("monitors.{k}"),
                format!("a monitor bound must be > 0 and finite (got {v})"),
            ));
        }
    }

    for (k, rule) in w.reference.validate() {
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
}

/// Segment sub-steps of chain cables that count as one physics step against
/// `simulation.max_steps`: a segment's sub-step costs ≈ 25 ns, a two-vehicle step on ropes
/// ≈ 5.8 µs (`flotilla bench`, release), so the default limit stays ≈ 50 s of wall time.
pub const CHAIN_SUBSTEPS_PER_STEP: f64 = 200.0;

/// Σ segments × sub-steps over the world's chain cables that pass their own rules (a cable that
/// breaks them is reported there, not counted here).
fn chain_work_per_step(w: &World) -> f64 {
    let dt = w.simulation.dt;
    w.vehicles
        .iter()
        .filter_map(|v| {
            let spec = v.cable.model.chain_spec(v.cable.length)?;
            spec.check().ok()?;
            let n = v.cable.model.chain_substeps(v.cable.length, dt)?;
            (spec.segments <= MAX_CHAIN_SEGMENTS && (1..=MAX_CHAIN_SUBSTEPS).contains(&n))
                .then(|| (spec.segments * n) as f64)
        })
        .sum()
}

/// Most sub-steps a chain cable may take per physics step, and most segments: sizes that drive
/// run time, checked before any work starts.
pub const MAX_CHAIN_SUBSTEPS: usize = 20_000;
pub const MAX_CHAIN_SEGMENTS: usize = 1000;

/// A chain cable's rules: its values, its size, and the stability of its sub-step.
fn chain_rules(
    o: &mut Vec<(String, String)>,
    p: &str,
    spec: &crate::chain::ChainSpec,
    model: &CableModel,
    dt: f64,
) {
    let f = format!("{p}.cable.model");
    if let Err(crate::chain::ChainError(m)) = spec.check() {
        let field = m.split_whitespace().next().unwrap_or("").to_string();
        o.push((format!("{f}.{field}"), m));
        return;
    }
    if spec.segments > MAX_CHAIN_SEGMENTS {
        o.push((
            format!("{f}.segments"),
            format!(
                "at most {MAX_CHAIN_SEGMENTS} segments (got {})",
                spec.segments
            ),
        ));
        return;
    }
    if !dt.is_finite() || dt <= 0.0 {
        return; // the step's own rule reports it
    }
    let w = spec.max_frequency();
    let needed = crate::chain::Chain::substeps_for(spec, dt);
    let rule = format!(
        "the chain's highest axial mode ω_max = 2·sqrt(EA/(m·Δl)) = {w:.4e} rad/s (m = {:.3e} kg \
         per node, Δl = {:.4e} m) and its damping need dt/substeps ≤ {:.3e} s at dt = {dt} s: at \
         least {needed} sub-steps",
        spec.node_mass(),
        spec.segment_length(),
        dt / needed
    );
    match model {
        CableModel::Chain {
            substeps: Some(n), ..
        } => {
            if *n == 0 || (*n as f64) < needed {
                o.push((format!("{f}.substeps"), format!("{n} is too few: {rule}")));
            } else if *n > MAX_CHAIN_SUBSTEPS {
                o.push((
                    format!("{f}.substeps"),
                    format!("at most {MAX_CHAIN_SUBSTEPS} sub-steps (got {n})"),
                ));
            }
        }
        _ => {
            if needed > MAX_CHAIN_SUBSTEPS as f64 {
                o.push((
                    format!("{f}.ea"),
                    format!(
                        "too stiff for this step: {rule}, more than the {MAX_CHAIN_SUBSTEPS} \
                         allowed (a smaller dt, fewer segments, a lower EA or a heavier line)"
                    ),
                ));
            }
        }
    }
}
