//! The monitors of physical sanity: a state no tank tow can reach ends the run with a named
//! termination and a detail (time, body, value, bound), never `completed`. A 10 m/s current
//! flings a vehicle faster than the water in one step (explicit drag at 200× the rated
//! relative speed) and, with the speed bound lifted, out through the walls; a 30 m/s current
//! stretches a rope by 14 % in one step; a 1e6 m/s current never completes. Every bundled world
//! runs clear of the default bounds with its own controller, and each bound in `[monitors]` is
//! honoured when lowered.

use crate::support;

use flotilla::metrics::{Metrics, Termination};
use flotilla::world::{load_world, Current, MonitorName, World};

fn in_current(speed: f64) -> World {
    let mut w = support::paper();
    w.water.current = Current::Uniform {
        velocity: [speed, 0.0],
    };
    w
}

fn run(w: &World) -> Metrics {
    support::runner(w, support::world_controller(w))
        .run(None::<std::io::Sink>)
        .unwrap()
}

/// Asserts the run ended as `t` with `needle` in its detail.
fn assert_ended(m: &Metrics, t: Termination, needle: &str) {
    assert_eq!(m.termination, t, "{m:?}");
    assert!(
        m.termination_detail.contains(needle),
        "`{needle}` missing from: {}",
        m.termination_detail
    );
}

#[test]
fn ten_mps_current_flings_a_vehicle_faster_than_the_water() {
    let m = run(&in_current(10.0));
    assert_eq!(m.termination, Termination::SpeedExceeded, "{m:?}");
    assert_eq!(m.steps, 1, "{}", m.termination_detail);
    let d = &m.termination_detail;
    // 18.9 m/s measured: the explicit sway drag overshoots the 10 m/s water
    assert!(d.starts_with("vehicle 0 at t = 0.0042 s: 18.9"), "{d}");
    assert!(d.contains("bound max_speed = 10 m/s"), "{d}");
}

#[test]
fn ten_mps_current_puts_a_vehicle_outside_the_walled_tank() {
    let mut w = in_current(10.0);
    w.monitors.off = vec![MonitorName::MaxSpeed, MonitorName::MaxStretch];
    let m = run(&w);
    assert_eq!(m.termination, Termination::LeftTank, "{m:?}");
    let d = &m.termination_detail;
    // measured: vehicle 0 at x = 1.575 m after 0.3875 s, past the walls' outer face at 1.55 m
    // (which vehicle leaves first is the controller's doing: vehicle 1 after 0.3958 s with the
    // load's own current estimate, `current = "load"`, before the vehicles bounded it)
    assert!(d.starts_with("vehicle 0 at t = 0.387"), "{d}");
    assert!(d.contains("centre (1.5"), "{d}");
    assert!(
        d.contains("beyond the walls' outer face, ±1.55 × ±1.55 m"),
        "{d}"
    );
    assert!((0.35..0.45).contains(&m.sim_time_s), "{}", m.sim_time_s);
}

#[test]
fn thirty_mps_current_overstretches_a_rope() {
    let m = run(&in_current(30.0));
    assert_eq!(m.termination, Termination::RopeOverstretched, "{m:?}");
    assert_eq!(m.steps, 1);
    let d = &m.termination_detail;
    // measured: 0.3434 m between the attach points of a 0.3 m rope after one step
    assert!(
        d.starts_with("cable 0 at t = 0.0042 s: attach points 0.34"),
        "{d}"
    );
    assert!(d.contains("stretch 0.14"), "{d}");
    assert!(d.contains("(bound max_stretch = 0.05)"), "{d}");
    assert!((0.1..0.2).contains(&m.max_stretch), "{}", m.max_stretch);
}

#[test]
fn million_mps_current_never_completes() {
    let m = run(&in_current(1e6));
    assert_ne!(m.termination, Termination::Completed, "{m:?}");
    assert!(m.steps <= 1, "{} steps before {:?}", m.steps, m.termination);
    assert!(!m.termination_detail.is_empty());
}

#[test]
fn every_bundled_world_runs_clear_of_the_monitors() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds");
    let mut seen = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let w = load_world(&p, &[]).unwrap();
        let mut r = support::runner(&w, support::world_controller(&w));
        // a few seconds each (the whole set takes minutes in a debug build)
        let steps = (4.0 / w.simulation.dt) as usize;
        for _ in 0..steps {
            if !r.step() {
                break;
            }
        }
        let m = r.finish(0.0);
        assert_eq!(
            m.termination,
            Termination::Completed,
            "{}: {}",
            p.display(),
            m.termination_detail
        );
        assert_eq!(m.steps as usize, steps, "{}", p.display());
        seen += 1;
    }
    assert!(seen >= 6, "{seen} worlds");
}

#[test]
fn lowered_max_speed_fires_on_a_normal_paper_tank_run() {
    let mut w = support::paper();
    // the paper tank's vehicles peak at 0.14 m/s (log rate)
    w.monitors.max_speed = 0.1;
    let m = run(&w);
    assert_eq!(m.termination, Termination::SpeedExceeded, "{m:?}");
    let d = &m.termination_detail;
    assert!(
        d.contains("m/s over ground (bound max_speed = 0.1 m/s)"),
        "{d}"
    );
    assert!(m.sim_time_s < w.simulation.duration);
}

#[test]
fn lowered_max_stretch_fires_on_a_normal_paper_tank_run() {
    let mut w = support::paper();
    // the paper tank's ropes stretch at most 4.0e-7 (the rope joint's solver residual)
    w.monitors.max_stretch = 1e-7;
    let m = run(&w);
    assert_ended(
        &m,
        Termination::RopeOverstretched,
        "(bound max_stretch = 0.0000001)",
    );
}

#[test]
fn tank_margin_bounds_a_tank_without_walls() {
    let mut w = support::paper();
    // the paper tank's bodies reach |x| = 1.365 m, inside a 2.6 m tank's extent + 1 m margin
    w.tank.walls = false;
    w.tank.size = [2.6, 2.6];
    support::assert_valid(&w);
    assert_eq!(run(&w).termination, Termination::Completed);
    // a margin the reference's reach (cable + hull beyond the path) does not fit in is refused
    // before the run
    w.monitors.tank_margin = 0.01;
    let p = flotilla::world::validate(&w);
    assert!(
        p.iter()
            .any(|(f, r)| f == "reference" && r.contains("its extent plus tank_margin")),
        "{p:?}"
    );
    // one it fits in still ends the run of a team that a current pushes out
    w.monitors.tank_margin = 0.2;
    w.water.current = Current::Uniform {
        velocity: [1.0, 0.0],
    };
    support::assert_valid(&w);
    let m = run(&w);
    assert_ended(
        &m,
        Termination::LeftTank,
        "beyond the tank's extent plus tank_margin, ±1.5 × ±1.5 m",
    );
}
