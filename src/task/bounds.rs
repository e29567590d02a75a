//! The observation's bounds ([`Task::observation_bounds`]): finite, from the world, and what
//! an observation is clipped to.
//!
//! Per entry of the layout (the [module docs](super#observation)):
//! - positions relative to the reference or the load: ± the arena's extent, per axis (the
//!   arena: the tank with its walls, or grown by the `left_tank` monitor's margin without
//!   walls, joined with the reference's path over the run), plus 6 σ of position noise;
//! - the heading error: ±π; cos and sin of a heading, taut and delivered flags: their ranges;
//! - body velocities: ± the `speed_exceeded` monitor's bound (100 m/s with the monitor off)
//!   plus 6 σ of velocity noise; yaw rates: that speed over the smallest hull's half-length
//!   (its tip at the speed bound) plus 6 σ of yaw-rate noise;
//! - the reference's velocity and turn rate: their largest magnitudes over the control ticks
//!   of the run (exact: the reference is observed only there);
//! - a cable's length over its nominal: [0, 1 + the stretch monitor's bound] (2 with it off);
//!   its tension: [0, 100 × the team's whole forward thrust] (a snap is an impulse; the paper
//!   tank's largest, 3.1 N with eight boats, is 5× theirs);
//! - the applied command: the thrusters' surge range [2 min, 2 max] and torque range
//!   ±(max − min)·separation/2, exact.
//!
//! An observation outside is clipped to them, and counted ([`Task::clipped`]): noise beyond
//! 6 σ, a snap beyond the tension bound, the last tick of a run a monitor ended.

use std::f64::consts::PI;

use super::Task;
use crate::world::{Model, MonitorName, MAX_SPEED_LIMIT, MAX_STRETCH_LIMIT};

/// Sigmas of sensor noise the bounds allow beyond the physical ones.
const NOISE_SIGMAS: f64 = 6.0;
/// The tension bound as a multiple of the team's whole forward thrust.
const TENSION_PER_THRUST: f64 = 100.0;

/// The bounds (low, high) of every observation entry of `model` over `duration` s.
pub(super) fn bounds(model: &Model, duration: f64) -> (Vec<f64>, Vec<f64>) {
    let w = model.world();
    let info = model.plant_info();
    let n = model.vehicle_count();
    let on = |m: MonitorName| !w.monitors.off.contains(&m);
    let s = &w.sensors;
    // the arena: the tank (and its walls or margin), joined with the reference's path
    let grow = if w.tank.walls {
        w.tank.wall_thickness
    } else if on(MonitorName::TankMargin) {
        w.monitors.tank_margin
    } else {
        // without the monitor a body may wander: the margin's upper limit
        10.0 * w.tank.size[0].max(w.tank.size[1])
    };
    let rb = w.reference.bounds(duration);
    let half = |k: usize| 0.5 * w.tank.size[k] + grow;
    let (x0, x1) = ((-half(0)).min(rb[0]), half(0).max(rb[2]));
    let (y0, y1) = ((-half(1)).min(rb[1]), half(1).max(rb[3]));
    let pos_noise = NOISE_SIGMAS * s.position_noise;
    let (dx, dy) = (x1 - x0 + pos_noise, y1 - y0 + pos_noise);
    let v_max = if on(MonitorName::MaxSpeed) {
        w.monitors.max_speed
    } else {
        MAX_SPEED_LIMIT
    };
    let v_obs = v_max + NOISE_SIGMAS * s.velocity_noise;
    let r_min = info
        .vehicles
        .iter()
        .map(|v| v.hull.half_length + v.hull.radius)
        .chain(std::iter::once(load_half_length(model)))
        .fold(f64::INFINITY, f64::min)
        .max(1e-3);
    let w_obs = v_max / r_min + NOISE_SIGMAS * s.yaw_rate_noise;
    // the reference at every control tick of the run
    let period = info.control_period;
    let ticks = (duration / period).ceil() as usize;
    let (mut rv, mut rw) = (0.0f64, 0.0f64);
    for k in 0..=ticks {
        let r = w.reference.sample(k as f64 * period);
        rv = rv.max(r.velocity.x.abs()).max(r.velocity.y.abs());
        rw = rw.max(r.turn_rate.abs());
    }
    let stretch = if on(MonitorName::MaxStretch) {
        w.monitors.max_stretch
    } else {
        MAX_STRETCH_LIMIT
    };
    let thrust: f64 = info.vehicles.iter().map(|v| 2.0 * v.thrusters.max).sum();
    let t_max = TENSION_PER_THRUST * thrust.max(f64::MIN_POSITIVE);

    let mut lo = Vec::with_capacity(Task::obs_dim(n));
    let mut hi = Vec::with_capacity(Task::obs_dim(n));
    let mut put = |a: f64, b: f64| {
        lo.push(a);
        hi.push(b);
    };
    put(-dx, dx);
    put(-dy, dy);
    put(-PI, PI);
    put(-v_obs, v_obs);
    put(-v_obs, v_obs);
    put(-w_obs, w_obs);
    put(-rv, rv);
    put(-rv, rv);
    put(-rw, rw);
    for _ in 0..n {
        put(-dx, dx);
        put(-dy, dy);
        put(-1.0, 1.0);
        put(-1.0, 1.0);
        put(-v_obs, v_obs);
        put(-v_obs, v_obs);
        put(-w_obs, w_obs);
    }
    for _ in 0..n {
        put(0.0, 1.0 + stretch);
        put(0.0, t_max);
        put(0.0, 1.0);
    }
    for v in &info.vehicles {
        let t = &v.thrusters;
        let torque = 0.5 * (t.max - t.min) * t.separation;
        put(2.0 * t.min, 2.0 * t.max);
        put(-torque, torque);
    }
    for _ in 0..=n {
        put(0.0, 1.0);
    }
    (lo, hi)
}

/// From the load's centre to the farthest point of the stadium covering its hull (m).
fn load_half_length(model: &Model) -> f64 {
    let h = crate::world::HullOutline::of(&model.world().load.hull);
    h.half_length + h.radius
}

#[cfg(test)]
mod tests {
    use crate::control::registry::Registry;
    use crate::runner::PlantKind;
    use crate::task::{Task, Weights};
    use crate::world::Model;

    #[test]
    fn an_entry_beyond_its_bounds_is_clipped_and_counted() {
        let reg = Registry::builtin();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
        let model = Model::load(path.as_ref(), &[], &reg).expect("bundled world");
        let mut t = Task::new(
            &model,
            PlantKind::Rapier,
            None,
            true,
            Weights::default(),
            reg,
        )
        .unwrap();
        // the paper tank starts 15° off the reference's heading (+0.26 rad in this entry):
        // narrow the entry to ±0.1 rad
        t.low[2] = -0.1;
        t.high[2] = 0.1;
        let mut obs = vec![0.0; Task::obs_dim(2)];
        t.reset(1, &mut obs).unwrap();
        assert_eq!(obs[2], 0.1);
        assert_eq!(t.clipped(), 1);
        t.step(&[0.0; 4], &mut obs);
        assert_eq!((obs[2], t.clipped()), (0.1, 2));
        t.reset(1, &mut obs).unwrap();
        assert_eq!(t.clipped(), 1, "counted per episode");
    }
}
