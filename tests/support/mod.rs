//! Worlds derived from the bundled paper tank for the plant tests, models and runners of them,
//! and (in `geometry`) the reduced model's samples for the geometry tests.
#![allow(dead_code)]

pub mod geometry;

use flotilla::control::registry::Registry;
use flotilla::control::Controller;
use flotilla::runner::{PlantKind, Runner};
use flotilla::world::{load_world, validate, Model, VehicleStart, World};

/// The bundled world `worlds/<name>.toml` with `sets` overrides.
pub fn bundled(name: &str, sets: &[String]) -> World {
    let path = format!("{}/worlds/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    flotilla::world::load_world(path.as_ref(), sets).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `w` with `[controller.params.<controller>] key = value`.
pub fn with_param(w: &World, controller: &str, key: &str, value: toml::Value) -> World {
    let mut w = w.clone();
    w.controller
        .params
        .entry(controller.to_string())
        .or_default()
        .insert(key.into(), value);
    w
}

pub fn paper() -> World {
    load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world")
}

/// The paper tank with `n` copies of its first vehicle on one fan at the controllers' default
/// cable angles, each heading along its cable and hitched `h` along its axis (−0.06 m: the
/// stern, as in the paper tank).
pub fn paper_team(n: usize, h: f64) -> World {
    team(paper(), n, h)
}

/// `w` with `n` copies of its first vehicle on one fan at the controllers' default cable
/// angles, each heading along its cable and hitched `h` along its axis (as the suites'
/// `team.size` builds a team).
pub fn team(mut w: World, n: usize, h: f64) -> World {
    let proto = w.vehicles[0].clone();
    w.vehicles.clear();
    for a in flotilla::control::default_cable_angles(n) {
        let mut v = proto.clone();
        v.cable.vehicle_attach = [h, 0.0];
        v.start = VehicleStart::Cable {
            angle: a,
            heading: a,
            slack: 0.0,
        };
        w.vehicles.push(v);
    }
    assert_valid(&w);
    w
}

/// Runs `controller` on `w` (the ideal plant or Rapier) to completion and reads its log back.
pub fn run_logged(
    w: &World,
    ideal: bool,
    controller: &str,
) -> (flotilla::metrics::Metrics, flotilla::runlog::RunLog) {
    let ctrl =
        flotilla::control::registry::build(&w.controller, Some(controller)).expect("controller");
    let runner = if ideal {
        let m = model(w);
        let plant = flotilla::ideal::IdealPlant::new(&m).expect("ideal");
        Runner::with_plant(&m, Box::new(plant), ctrl)
    } else {
        runner(w, ctrl)
    };
    let mut log = Vec::new();
    let m = runner.run(Some(&mut log)).expect("run");
    assert_eq!(m.termination.as_str(), "completed", "{m:?}");
    let log = flotilla::runlog::RunLog::from_reader(&log[..], "log.csv".as_ref())
        .expect("the log reads back");
    (m, log)
}

/// One vehicle straight ahead of the load on a taut cable, in open water (no walls).
pub fn single_tow() -> World {
    let mut w = paper();
    w.vehicles.truncate(1);
    w.tank.walls = false;
    w.tank.size = [40.0, 40.0];
    w.load.start = flotilla::world::LoadStart::World {
        x: -15.0,
        y: 0.0,
        heading: 0.0,
    };
    w.vehicles[0].start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack: 0.0,
    };
    assert_valid(&w);
    w
}

/// `w` compiled against the bundled controllers (the test's world must be valid).
pub fn model(w: &World) -> Model {
    Model::compile(w, &Registry::builtin()).unwrap_or_else(|e| panic!("test world invalid: {e:?}"))
}

/// A runner of `w` on the Rapier plant.
pub fn runner(w: &World, controller: Box<dyn Controller>) -> Runner {
    Runner::new(&model(w), PlantKind::Rapier, controller).expect("rapier runner")
}

/// The world's own controller, from the bundled registry.
pub fn world_controller(w: &World) -> Box<dyn Controller> {
    Registry::builtin()
        .build(&w.controller, None)
        .expect("controller")
}

pub fn assert_valid(w: &World) {
    let p = validate(w);
    assert!(p.is_empty(), "test world invalid: {p:?}");
}

/// A controller that requests nothing (for plant-level runs, also with no vehicles).
pub struct Idle;

impl flotilla::control::Controller for Idle {
    fn reset(
        &mut self,
        _p: &flotilla::control::PlantInfo,
        _seed: u64,
    ) -> Result<(), flotilla::control::ControlError> {
        Ok(())
    }
    fn update(
        &mut self,
        _o: &flotilla::control::Observation,
        cmd: &mut flotilla::control::Command,
        _d: &mut flotilla::control::Diagnostics,
    ) -> Result<(), flotilla::control::ControlError> {
        cmd.vehicles.fill(Default::default());
        Ok(())
    }
}

/// `w` with its load effectively alone: one drag-free vehicle at rest 2.5 m ahead of it on a
/// 5 m cable (50 % slack), too far to touch or pull it in a short test (a world needs a
/// vehicle). The tank must hold it.
pub fn lone_load(w: &mut World) {
    w.vehicles.truncate(1);
    let v = &mut w.vehicles[0];
    v.drag = flotilla::world::Drag::ZERO;
    v.cable.length = 5.0;
    v.start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack: 0.5,
    };
}

/// The paper tank's load alone in open water without drag, at rest at the origin facing
/// `heading` (free-body tests).
pub fn free_load(heading: f64) -> World {
    let mut w = paper();
    lone_load(&mut w);
    w.tank.walls = false;
    w.tank.size = [40.0, 40.0];
    w.load.drag = flotilla::world::Drag::ZERO;
    w.load.start = flotilla::world::LoadStart::World {
        x: 0.0,
        y: 0.0,
        heading,
    };
    w.simulation.settle_time = 0.0;
    assert_valid(&w);
    w
}

/// A fresh scratch directory under Cargo's per-target temp dir (names are unique per test:
/// the tests of one binary run in parallel).
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Welch's estimate of a record's one-sided spectrum (units² per Hz) at the bins below
/// `top_hz`: Hann-windowed segments of `seg` samples, half overlapping, the periodograms
/// averaged (a DFT of the wanted bins only, from a sine–cosine table). Returns the estimate
/// per bin (bin j at j·df) and df = 1/(seg·dt).
pub fn welch(record: &[f64], dt: f64, seg: usize, top_hz: f64) -> (Vec<f64>, f64) {
    let tau = std::f64::consts::TAU;
    let hann: Vec<f64> = (0..seg)
        .map(|k| 0.5 - 0.5 * (tau * k as f64 / seg as f64).cos())
        .collect();
    let norm: f64 = hann.iter().map(|w| w * w).sum::<f64>();
    let table: Vec<(f64, f64)> = (0..seg)
        .map(|k| (tau * k as f64 / seg as f64).sin_cos())
        .collect();
    let top = ((top_hz * seg as f64 * dt) as usize).min(seg / 2);
    let mut psd = vec![0.0; top];
    let (mut count, mut start) = (0, 0);
    while start + seg <= record.len() {
        let x: Vec<f64> = (0..seg).map(|k| record[start + k] * hann[k]).collect();
        for (j, p) in psd.iter_mut().enumerate().skip(1) {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, xk) in x.iter().enumerate() {
                let (sn, cs) = table[(j * k) % seg];
                re += xk * cs;
                im -= xk * sn;
            }
            // one-sided PSD: 2 |X|² dt / Σw²
            *p += 2.0 * (re * re + im * im) * dt / norm;
        }
        count += 1;
        start += seg / 2;
    }
    psd.iter_mut().for_each(|p| *p /= count as f64);
    (psd, 1.0 / (seg as f64 * dt))
}

/// Runs `w` (duration and settle time as given) twice with its world controller and checks the
/// two logs are the same bytes, and that the next seed gives another log.
pub fn assert_same_seed_same_log(w: &World) {
    let run = |w: &World| {
        let mut log = Vec::new();
        let m = runner(w, world_controller(w))
            .run(Some(&mut log))
            .expect("run");
        assert_eq!(m.termination.as_str(), "completed", "{m:?}");
        log
    };
    assert_eq!(run(w), run(w), "the same seed gave another log");
    let mut other = w.clone();
    other.simulation.seed += 1;
    assert_ne!(run(w), run(&other), "another seed gave the same log");
}

/// The controller diagnostic `name` (its `d_<name>` column) over the log, if logged.
pub fn diagnostic<'a>(log: &'a flotilla::runlog::RunLog, name: &str) -> Option<&'a [f64]> {
    log.diagnostics
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.as_slice())
}

/// The largest distance of the current estimate logged in `log` (`current_x`, `current_y`)
/// from `truth` over the times in `[t0, t1]` (m/s); NaN where no estimate is logged.
pub fn estimate_error(log: &flotilla::runlog::RunLog, truth: [f64; 2], t0: f64, t1: f64) -> f64 {
    match (diagnostic(log, "current_x"), diagnostic(log, "current_y")) {
        (Some(x), Some(y)) => log
            .t
            .iter()
            .zip(x.iter().zip(y))
            .filter(|(t, _)| (t0..=t1).contains(*t))
            .map(|(_, (x, y))| (x - truth[0]).hypot(y - truth[1]))
            .fold(0.0, f64::max),
        _ => f64::NAN,
    }
}
