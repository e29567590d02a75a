//! The sizes that bound a run's time and memory (physics steps, log rows, solver substeps,
//! gusts, the sensor queue, chain cables' segments and sub-steps), and the rule that checks
//! them before anything is allocated for them.

use crate::world::World;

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
pub(super) fn limits(w: &World, o: &mut Vec<(String, String)>) {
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
