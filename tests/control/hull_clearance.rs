//! Six boats on one tow point sit a few centimetres apart: the extended `geometric` keeps each
//! hull clear of the others as it turns to its heading (`clearance`, the check of
//! `control::clearance`) and plans its fan's slots wide enough for the hulls the turn yaws
//! (`slot_margin`, `Geometric::fan_scale`); each alone keeps the hulls apart on the standard
//! suite's circle with six stern-hitched vehicles, where without either the hulls collide, the
//! cables go slack and the formation is lost.

use crate::support;

use flotilla::control::geometric::{Geometric, Params};
use flotilla::control::{Controller, PlantInfo};
use flotilla::metrics::Metrics;
use flotilla::world::World;

/// The paper tank's boats, six at the sterns, on the suite's circle (r 0.8 m at 6 cm/s).
fn six_on_the_circle() -> World {
    let mut w = support::paper_team(6, -0.06);
    w.reference =
        toml::from_str("kind = \"circle\"\ncenter = [0.0, 0.0]\nradius = 0.8\nspeed = 0.06")
            .expect("reference");
    support::assert_valid(&w);
    w
}

fn run(w: &World) -> Metrics {
    support::run_logged(w, false, "geometric").0
}

#[test]
fn six_stern_hitched_vehicles_on_a_circle_keep_their_hulls_apart() {
    // measured: no collision, hulls at least 8.8 mm apart, settled RMS 1.9 mm, no slack; the
    // check held a heading on 191 ticks (299 with slot_margin = 0)
    let m = run(&six_on_the_circle());
    assert_eq!(m.collisions, 0, "{m:?}");
    assert!(m.min_separation_m > 0.005, "{}", m.min_separation_m);
    assert!(
        m.tracking_rms_settled_m < 2.5e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
    assert!(m.controller_flags.get("clearance").copied().unwrap_or(0) > 0);
}

/// The circle with `geometric`'s parameters `zero` set to 0.
fn without(zero: &[&str]) -> World {
    let mut w = six_on_the_circle();
    let t = w
        .controller
        .params
        .entry("geometric".to_string())
        .or_default();
    for k in zero {
        t.insert(k.to_string(), toml::Value::Float(0.0));
    }
    w
}

#[test]
fn the_planned_slots_alone_keep_six_hulls_apart_on_the_circle() {
    // measured with clearance = 0: no collision, hulls at least 2.3 mm apart, settled RMS
    // 2.0 mm, no slack
    let m = run(&without(&["clearance"]));
    assert_eq!(m.collisions, 0, "{m:?}");
    assert!(m.min_separation_m > 1e-3, "{}", m.min_separation_m);
    assert!(
        m.tracking_rms_settled_m < 2.5e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
}

#[test]
fn without_hull_awareness_six_hulls_collide_and_lose_the_load() {
    // measured with clearance = 0 and slot_margin = 0 at the tank's gains (a controller built
    // in code takes its values as meant, so the figures do not move with the carrying of the
    // world file's defaults, `control::scale`): 24 collisions, 71 % settled slack, settled
    // RMS 0.26 m (with the world file's defaults carried to this circle's pace: 8 collisions,
    // 69 %, 76 mm)
    let p = Params {
        clearance: 0.0,
        slot_margin: 0.0,
        ..Params::default()
    };
    let ctrl = Box::new(Geometric::new(p).expect("params"));
    let m = support::runner(&six_on_the_circle(), ctrl)
        .run(None::<std::io::Sink>)
        .expect("run");
    assert!(m.collisions > 10, "{}", m.collisions);
    assert!(
        m.slack_fraction_settled > 0.3,
        "{}",
        m.slack_fraction_settled
    );
    assert!(
        m.tracking_rms_settled_m > 0.1,
        "{}",
        m.tracking_rms_settled_m
    );
}

const LEMNISCATE: &str =
    "kind = \"lemniscate\"\ncenter = [0.0, 0.0]\nhalf_width = 0.9\nperiod = 90.0";
const LINE: &str =
    "kind = \"line\"\nstart = [-0.8, -0.8]\nheading = 0.7853981633974483\nspeed = 0.07";

/// `geometric`'s fan factor with `p` for `n` centre-hitched paper-tank vehicles on `reference`
/// at time `t`.
fn fan(n: usize, reference: &str, p: Params, t: f64) -> f64 {
    let mut w = support::paper_team(n, 0.0);
    w.reference = toml::from_str(reference).expect("reference");
    let info = PlantInfo::from_world(&w);
    let mut c = Geometric::new(p).expect("params");
    c.reset(&info, 1).expect("reset");
    c.fan_scale(&w.reference.sample(t), info.vehicles[0].load_attach.x)
}

#[test]
fn the_fan_widens_only_where_a_turn_would_bring_the_hulls_together() {
    // Five centre-hitched vehicles (nominal ±35°, 9.1 cm apart) on the suite's lemniscate: as
    // its lobe tightens the hulls, yawed as the turn needs, would come within the margin and
    // the fan widens (measured ×1.18 at t = 10 s, R = 0.31 m), in its 0.19 m turn (t = 12.9 s,
    // 4.2 cm/s) only as far as keeps the outer tow point moving along its cable at 1.5 v_min
    // (×1.25: its outer angle 43.8°); on the straight crossing (t = 0 and 6 s) and on the line,
    // and with slot_margin = 0, it keeps its nominal angles.
    let lem = |p: Params, t: f64| fan(5, LEMNISCATE, p, t);
    let reach = |t: f64| {
        let mut w = support::paper_team(5, 0.0);
        w.reference = toml::from_str(LEMNISCATE).expect("reference");
        let v = w.reference.sample(t).speed;
        (1.5 * Params::default().v_min / v).acos() / 35f64.to_radians()
    };
    let widening = lem(Params::default(), 10.0);
    assert!((1.1..1.25).contains(&widening), "{widening}");
    assert!(widening < reach(10.0) - 0.1, "{widening} {}", reach(10.0));
    let turn = lem(Params::default(), 12.9);
    assert!((turn - reach(12.9)).abs() < 1e-9, "{turn} {}", reach(12.9));
    assert!(turn > 1.2, "{turn}");
    assert_eq!(lem(Params::default(), 0.0), 1.0);
    assert_eq!(lem(Params::default(), 6.0), 1.0);
    assert_eq!(lem(Params::paper(), 12.9), 1.0);
    assert_eq!(fan(5, LINE, Params::default(), 5.0), 1.0);
}

#[test]
fn an_asymmetric_fan_widens_about_its_middle() {
    // Three vehicles at 57.3°, 48.7° and 40.1° (cable_angles 1.0 / 0.85 / 0.7 rad) on a line at
    // 7 cm/s: parallel to the load they are yawed up to 57° across their cables, 4.5 cm apart,
    // and ask ×2.5; the fan widens about its middle (48.7°) until its edge reaches 60°: ×1.31
    // (about the load's axis its edge would have reached 60° at ×1.05).
    let p = Params {
        cable_angles: Some(vec![1.0, 0.85, 0.7]),
        ..Params::default()
    };
    let k = fan(3, LINE, p, 5.0);
    let edge = (60f64.to_radians() - 0.85) / 0.15;
    assert!((k - edge).abs() < 1e-9, "{k} against {edge}");
}
