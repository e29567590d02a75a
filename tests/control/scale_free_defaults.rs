//! A controller's dimensional defaults carry no tank units (`flotilla::control::scale`): a
//! parameter the world file does not state is its tank value carried by its dimension to the
//! world's scales, so a field-scale tow (Heron-class boats, a 300 kg barge, 10 m lines, 0.5 m/s:
//! `worlds/harbour_tow.toml`, and variants of it) and a tank load that coasts five times longer
//! than the tank's run with the defaults and no retuning, while
//! a value the user states, or a controller built in code, is used as it is.

use crate::support;

use flotilla::control::geometric::{Geometric, Params};
use flotilla::control::registry;
use flotilla::metrics::Metrics;
use flotilla::world::{load_world, World};

fn harbour(overrides: &[&str]) -> World {
    let sets: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/harbour_tow.toml").as_ref(),
        &sets,
    )
    .expect("bundled world")
}

fn settled(w: &World, controller: &str) -> f64 {
    let m: Metrics = support::run_logged(w, false, controller).0;
    m.tracking_rms_settled_m
}

#[test]
fn a_field_scale_barge_tow_settles_with_every_default() {
    // measured: geometric and geometric_recovery 70.9 mm settled (tank units: 58.1 m and
    // 8.7 m), tension_allocation 70.0 mm (69.5 m) on 10 m lines
    let w = harbour(&[]);
    for (c, bound) in [
        ("geometric", 0.08),
        ("geometric_recovery", 0.08),
        ("tension_allocation", 0.08),
    ] {
        let e = settled(&w, c);
        assert!(e < bound, "{c}: settled RMS {e} m");
    }
}

#[test]
fn the_mpc_plans_a_field_barge_tow_as_far_ahead_as_the_tanks() {
    // mpc's step is carried by the faster of the tow's surge time T (1.7× the tank's on
    // harbour_tow) and the reference's L/V (5.8×), its look-ahead by the slower: 24 steps of
    // 0.48 s (25 before the default's cap of 24). measured: 47.3 mm settled (48.6 mm at 25 steps;
    // at 7 steps, a 3.4 s look-ahead, the barge lost, 65.2 m)
    let w = harbour(&[]);
    let e = settled(&w, "mpc");
    assert!(e < 0.06, "mpc: settled RMS {e} m");
}

#[test]
fn heavier_and_lighter_field_tows_settle_with_the_same_defaults() {
    // measured (geometric): a 1000 kg barge on 15 m lines at 0.4 m/s round r = 60 m, 85.4 mm
    // (146 mm before the reference governor); a 200 kg one on 5 m lines at 0.6 m/s round
    // r = 25 m, 27.7 mm (27.3 mm before: the governor's cost under RTK noise, results.md)
    let heavy = harbour(&[
        "load.mass=1000",
        "load.inertia=1700",
        "vehicles.0.cable.length=15",
        "vehicles.1.cable.length=15",
        "reference.speed=0.4",
        "reference.radius=60",
    ]);
    let e = settled(&heavy, "geometric");
    assert!(e < 0.1, "heavy: settled RMS {e} m");
    let light = harbour(&[
        "load.mass=200",
        "vehicles.0.cable.length=5",
        "vehicles.1.cable.length=5",
        "reference.speed=0.6",
        "reference.radius=25",
    ]);
    let e = settled(&light, "geometric");
    assert!(e < 0.03, "light: settled RMS {e} m");
}

#[test]
fn three_boats_tow_a_pontoon_round_a_marina_with_slack_recovery_at_its_defaults() {
    // measured: geometric_recovery 33.1 mm settled on worlds/harbour_tow_three.toml (plain
    // geometric fails there, 53 m: the spline's tangent turns 1.8 rad in the first 2 s while
    // the pontoon is still, and the law, its allocation infeasible, never pulls it round)
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/harbour_tow_three.toml").as_ref(),
        &[],
    )
    .expect("bundled world");
    let e = settled(&w, "geometric_recovery");
    assert!(e < 0.04, "settled RMS {e} m");
}

#[test]
fn a_tank_load_that_coasts_five_times_longer_is_tracked_at_the_defaults() {
    // a 0.5 kg load with the tank load's drag (M/x_u 16.7 s): the tow's time T is 3.1× the
    // tank's. Measured (geometric, tan curve): 5.4 mm settled with the tank load's inertia,
    // 5.0 mm with five times it; with the load's yaw loop carried by T as well (λ2 a ninth, k5
    // a third of the tank's) 102 mm and 34 mm
    for inertia in ["1.0e-4", "5.0e-4"] {
        let w = load_world(
            concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
            &[
                "load.mass=0.5".to_string(),
                format!("load.inertia={inertia}"),
            ],
        )
        .expect("bundled world");
        let e = settled(&w, "geometric");
        assert!(e < 0.007, "inertia {inertia}: settled RMS {e} m");
    }
}

#[test]
fn the_mpc_s_prediction_no_longer_blows_up_on_a_load_that_coasts() {
    // a 0.5 kg load with five times the tank load's inertia (T 3.1× the tank's): with the step
    // carried by T (0.89 s), RK4 over the boats' swing on their lines (|λ| ≈ 6 rad/s) ran the
    // prediction to non-finite values on 254 of 571 logged ticks, the tick idled and the load
    // was lost (0.20 m settled, 44 % slack). With the step carried by the faster of T and L/V,
    // RK4 steps enough to resolve the fastest mode, and a plan that still strays dropped for one
    // from nothing in the same tick: 11.0 mm settled, no tick without a plan
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[
            "load.mass=0.5".to_string(),
            "load.inertia=5.0e-4".to_string(),
        ],
    )
    .expect("bundled world");
    let m: Metrics = support::run_logged(&w, false, "mpc").0;
    assert!(
        m.tracking_rms_settled_m < 0.013,
        "settled RMS {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(
        m.controller_flags.get("qp_failed"),
        Some(&0),
        "{:?}",
        m.controller_flags
    );
}

#[test]
fn a_controller_built_in_code_takes_its_tank_values_as_meant_and_loses_the_barge() {
    // measured: Params::default() stated whole (t_max = 0.05 N against 34 N of barge drag, a
    // 4 rad/s heading loop): the load ends tens of metres off (58 m settled)
    let w = harbour(&[]);
    let m = support::model(&w);
    let ctrl = Box::new(Geometric::new(Params::default()).expect("defaults"));
    let runner = flotilla::runner::Runner::new(&m, flotilla::runner::PlantKind::Rapier, ctrl)
        .expect("runner");
    let metrics = runner.run(None::<std::io::Sink>).expect("run");
    assert!(
        metrics.tracking_rms_settled_m > 30.0,
        "{}",
        metrics.tracking_rms_settled_m
    );
}

#[test]
fn a_stated_t_max_is_kept_and_a_carried_t_min_above_it_is_refused_by_name() {
    // t_max = 0.05 N stated, t_min carried to 0.2 N on the barge: the world is refused at
    // compile, naming the table
    let mut w = harbour(&[]);
    w.controller
        .params
        .entry("geometric".to_string())
        .or_default()
        .insert("t_max".into(), toml::Value::Float(0.05));
    let err = flotilla::world::Model::compile(&w, &registry::Registry::builtin())
        .expect_err("a t_min above t_max");
    let text = format!("{err:?}");
    assert!(
        text.contains("controller.params.geometric")
            && text.contains("t_min must be in [0, t_max = 0.05] (got 0.2")
            && text.contains("state them"),
        "{text}"
    );
}
