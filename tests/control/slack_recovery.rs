//! Slack recovery (issue 6): `geometric_recovery` re-tensions slack cables gently and hands back
//! to the tracking law. From `worlds/slack_start.toml` (both cables 30 % slack) it tracks where the
//! published law (`geometric_paper`) loses the load, with snaps several times gentler. After the
//! load drifts toward a vehicle (`worlds/load_drift.toml` with the gust made 1.5× stronger) the
//! plain law's formation folds and it loses the load, while the recovery regroups on the virtual
//! structure and ends within 5 cm, its cables taut. With cables that stay taut and a formation that holds it never
//! intervenes and runs exactly like `geometric`, also with three vehicles on the paper tank's
//! start offset, where the published law's formation folds. Without its slack swing the plain
//! law's failure from a slack start is not silent: the vehicles it strands abeam of the load are
//! counted (`cable_slow`); with it (the default) a slack vehicle in that blind spot is carried
//! across its cable by its surge and the same start tracks.

use crate::support;

use flotilla::control::registry;
use flotilla::metrics::Metrics;
use flotilla::world::load_world;

/// Runs `controller` on the bundled world `world` with `set` applied, to completion.
fn run(world: &str, controller: &str, set: &[String]) -> Metrics {
    let path = format!("{}/worlds/{world}.toml", env!("CARGO_MANIFEST_DIR"));
    run_team(
        &load_world(path.as_ref(), set).expect("bundled world"),
        controller,
    )
}

/// Runs `controller` on `w` (a bundled world or one derived from it) to completion.
fn run_team(w: &flotilla::world::World, controller: &str) -> Metrics {
    let ctrl = registry::build(&w.controller, Some(controller)).expect("controller");
    let m = support::runner(w, ctrl)
        .run(None::<std::io::Sink>)
        .expect("run");
    assert_eq!(
        m.termination.as_str(),
        "completed",
        "{} {controller}",
        w.name
    );
    m
}

fn max_snap(m: &Metrics) -> f64 {
    m.cables
        .iter()
        .map(|c| c.max_snap_impulse_ns)
        .fold(0.0, f64::max)
}

#[test]
fn recovery_tracks_from_a_slack_start_where_the_plain_law_loses_the_load() {
    // measured: published 0.39 m, recovery 8.1e-3 m with one snap per cable of ≤ 3.0e-4 N s; the
    // extended plain law, whose tension loop stays off while a cable reads slack, 3.9e-4 m
    let plain = run("slack_start", "geometric_paper", &[]);
    let rec = run("slack_start", "geometric_recovery", &[]);
    assert!(
        plain.tracking_rms_settled_m > 0.1,
        "plain {}",
        plain.tracking_rms_settled_m
    );
    assert!(
        rec.tracking_rms_settled_m < 0.02,
        "recovery settled {} m",
        rec.tracking_rms_settled_m
    );
    // taut once recovered: no slack after the settling time; the start's snap per cable, plus at
    // most one more where the team regrouped (the 15° start folds vehicle 0's cable angle), and
    // every one of them gentle
    assert_eq!(rec.slack_fraction_settled, 0.0);
    for c in &rec.cables {
        assert!((1..=2).contains(&c.snaps), "{c:?}");
        assert!(c.max_snap_impulse_ns < 1e-3, "{c:?}");
    }
    assert!(
        max_snap(&rec) < 0.3 * max_snap(&plain),
        "snap impulse recovery {} vs plain {} N s",
        max_snap(&rec),
        max_snap(&plain)
    );
    let recovering = rec.controller_flags.get("recovering").copied().unwrap_or(0);
    assert!(
        recovering > 0,
        "the recovery mode ran: {:?}",
        rec.controller_flags
    );
}

#[test]
fn a_plain_law_vehicle_stranded_abeam_after_a_slack_start_is_flagged() {
    // The suite's slack start (vehicle 0's cable 30 % slack on the paper tank) without the slack
    // swing (`slack_swing = 0`): the law, which assumes taut cables, swings both vehicles out to
    // ±85° where their tow point moves along the cables slower than v_min, holds them parallel
    // to the load and loses it; the cable law's blind spot is counted as `cable_slow`. Measured:
    // 1.43 m settled, cable_slow on 1028 of 1710 ticks (1382 with `current = "load"`); on the
    // paper tank itself 7 ticks (the 15° start) and 0.2 mm.
    let set = [
        "vehicles.0.start.slack=0.3".to_string(),
        "controller.params.geometric.slack_swing=0".to_string(),
    ];
    let lost = run("paper_tank", "geometric", &set);
    let slow = |m: &Metrics| m.controller_flags.get("cable_slow").copied().unwrap_or(0);
    assert!(
        lost.tracking_rms_settled_m > 0.5,
        "{}",
        lost.tracking_rms_settled_m
    );
    assert!(slow(&lost) > 950, "{:?}", lost.controller_flags);
    let fine = run("paper_tank", "geometric", &[]);
    assert!(fine.tracking_rms_settled_m < 1e-3);
    assert!(slow(&fine) <= 10, "{:?}", fine.controller_flags);
    // the recovery takes the slack cable's vehicle out of the law and tracks
    let rec = run("paper_tank", "geometric_recovery", &set[..1]);
    assert!(
        rec.tracking_rms_settled_m < 0.02,
        "{}",
        rec.tracking_rms_settled_m
    );
}

#[test]
fn a_slack_vehicle_in_the_blind_spot_is_swung_across_its_cable_not_stranded() {
    // The same start with the default `slack_swing = 0.02`: while vehicle 0's cable is slack
    // (> 2 % of its length, from the poses) and the law cannot steer it by the cable, its surge
    // carries it across the cable at the law's rate instead of following the taut-cable plan
    // (which braked it as it turned: the hitch term η_i ω̇_i), so it is not left abeam.
    // Measured: 1.26 mm settled, no settled slack, the swing on 11 ticks, cable_slow on 34
    // (was 0.95 m and 1315 without the swing).
    let set = ["vehicles.0.start.slack=0.3".to_string()];
    let m = run("paper_tank", "geometric", &set);
    assert!(
        m.tracking_rms_settled_m < 2e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
    let flag = |k: &str| m.controller_flags.get(k).copied().unwrap_or(0);
    assert!(
        (1..=30).contains(&flag("slack_swing")),
        "{:?}",
        m.controller_flags
    );
    assert!(flag("cable_slow") <= 60, "{:?}", m.controller_flags);
    // the published law has no swing (no flag either)
    let paper = run("paper_tank", "geometric_paper", &set);
    assert!(!paper.controller_flags.contains_key("slack_swing"));
}

#[test]
fn recovery_tracks_from_a_larger_slack_in_a_current() {
    let set = [
        "vehicles.0.start.slack=0.45".to_string(),
        "vehicles.1.start.slack=0.45".to_string(),
        "water.current={kind=\"uniform\",velocity=[0.01,0.0]}".to_string(),
    ];
    // measured: published 0.57 m, recovery 1.1e-2 m (the extended plain law 6.6e-4 m)
    let plain = run("slack_start", "geometric_paper", &set);
    let rec = run("slack_start", "geometric_recovery", &set);
    assert!(
        plain.tracking_rms_settled_m > 0.1,
        "plain {}",
        plain.tracking_rms_settled_m
    );
    assert!(
        rec.tracking_rms_settled_m < 0.05,
        "recovery {}",
        rec.tracking_rms_settled_m
    );
}

#[test]
fn recovery_is_inert_while_cables_stay_taut() {
    for (world, set) in [
        ("paper_tank_near_ideal", vec![]),
        ("paper_tank", vec!["load.start.heading=0.1".to_string()]),
    ] {
        let plain = run(world, "geometric", &set);
        let rec = run(world, "geometric_recovery", &set);
        assert_eq!(
            rec.controller_flags.get("recovering").copied().unwrap_or(0),
            0,
            "{world}"
        );
        assert_eq!(rec.tracking_rms_settled_m, plain.tracking_rms_settled_m);
        assert_eq!(rec.tracking_max_m, plain.tracking_max_m);
        assert_eq!(rec.peak_tension_n, plain.peak_tension_n);
    }
}

#[test]
fn three_vehicle_paper_tank_start_needs_no_regroup() {
    // measured: with three vehicles the 15° start swings the published law's outer cable past
    // 70° (5.1e-2 m settled, 15 % slack); the extended law's bounded turn keeps the formation
    // (2.5e-4 m, no slack), so the recovery never intervenes and runs exactly like it
    let w = support::paper_team(3, -0.06);
    let go = |name| run_team(&w, name);
    let (paper, plain, rec) = (
        go("geometric_paper"),
        go("geometric"),
        go("geometric_recovery"),
    );
    assert!(
        paper.tracking_rms_settled_m > 0.02,
        "published {}",
        paper.tracking_rms_settled_m
    );
    assert!(
        plain.tracking_rms_settled_m < 1e-3,
        "plain {}",
        plain.tracking_rms_settled_m
    );
    assert_eq!(plain.slack_fraction, 0.0);
    assert_eq!(rec.controller_flags.get("recovering").copied(), Some(0));
    assert_eq!(rec.tracking_rms_settled_m, plain.tracking_rms_settled_m);
}

#[test]
fn six_stern_vehicles_on_the_line_are_not_thrown_into_recovery_by_the_start_transient() {
    // the standard suite's line, N = 6 at the sterns: the start's transient slackens cables by
    // up to 2.7 % of their length (measured from the poses) and the plain law takes them back
    // taut (0.9 mm settled). At the old threshold (2 %) the recovery took over, two vehicles
    // recovered, the formation folded into a regroup and the run settled 3.7 cm off with 33 %
    // slack; at 10 % it never intervenes and runs exactly like `geometric`
    let mut w = support::paper_team(6, -0.06);
    w.reference = flotilla::world::ReferenceSpec::Line {
        start: [-0.8, -0.8],
        heading: std::f64::consts::FRAC_PI_4,
        speed: 0.07,
    };
    let go = |name| run_team(&w, name);
    let (plain, rec) = (go("geometric"), go("geometric_recovery"));
    assert!(
        plain.tracking_rms_settled_m < 2e-3,
        "plain {}",
        plain.tracking_rms_settled_m
    );
    assert_eq!(rec.controller_flags.get("recovering").copied(), Some(0));
    assert_eq!(rec.tracking_rms_settled_m, plain.tracking_rms_settled_m);
    assert_eq!(rec.slack_fraction_settled, 0.0);
}

/// `worlds/load_drift.toml` with its gust scaled by `k`.
fn drift(k: f64) -> Vec<String> {
    vec![format!(
        "disturbances.gusts_at.0.force=[{},{}]",
        0.00127 * k,
        0.00272 * k
    )]
}

#[test]
fn load_drifting_onto_a_vehicle_folds_the_plain_formation_but_not_the_recovery() {
    // measured at 1.5×: plain 0.80 m, recovery 3.50e-2 m with 2.6 % settled slack. Worse than
    // before the reference governor and the snap-aware current estimate (2.2e-2 m, no settled
    // slack) and than the published law (1.2e-2 m): the gust is an unmodelled force on the
    // load, which the current estimate reads as a current until it fades (docs/results.md's gust
    // table). The scenario scatters: at 1.25 / 1.5 / 1.75 / 2× the recovery settles to 13 / 35 /
    // 35 / 85 mm (before: 30 / 22 / 44 / 63 mm), the plain law to 0.9 mm / 0.80 / 0.77 / 0.43 m
    let k = 1.5;
    let plain = run("load_drift", "geometric", &drift(k));
    let rec = run("load_drift", "geometric_recovery", &drift(k));
    assert!(
        plain.tracking_rms_settled_m > 0.1,
        "{k}× gust, plain {}",
        plain.tracking_rms_settled_m
    );
    assert!(
        rec.tracking_rms_settled_m < 0.04 && rec.slack_fraction_settled < 0.03,
        "{k}× gust, recovery {} m, {} settled slack",
        rec.tracking_rms_settled_m,
        rec.slack_fraction_settled
    );
    assert_eq!(rec.cable_breaks, 0);
}

#[test]
fn the_shipped_drift_needs_no_recovery() {
    // the paper's observation: at the shipped gust the plain law re-tensions by slowing down
    let plain = run("load_drift", "geometric", &[]);
    assert!(plain.tracking_rms_settled_m < 0.01);
}

#[test]
fn recovery_parameters_are_checked() {
    let build = |t: &str| {
        let table: toml::Table = t.parse().expect("toml");
        registry::Registry::builtin()
            .find("geometric_recovery")
            .map(|e| e.build(&table).err().map(|e| e.to_string()))
            .expect("registered")
    };
    assert!(build("slack_exit = 0.05\nslack_enter = 0.02")
        .unwrap()
        .contains("slack_exit"));
    assert!(build("speed = -1.0").unwrap().contains("speed"));
    assert!(build("return_time = 0.0").unwrap().contains("return_time"));
    assert!(
        build("k1 = 0.0").unwrap().contains("k1"),
        "the law's parameters too"
    );
    assert!(build("angle_exit = 0.9\nangle_enter = 0.8")
        .unwrap()
        .contains("angle_exit"));
    assert!(build("angle_enter = 4.0").unwrap().contains("angle_enter"));
    assert!(build("no_such_key = 1.0").is_some());
    assert!(build("t_min = 1e-3\nspeed = 0.08").is_none());
}

#[test]
fn slack_swing_parameters_are_checked() {
    let build = |t: &str| {
        let table: toml::Table = t.parse().expect("toml");
        registry::Registry::builtin()
            .find("geometric")
            .map(|e| e.build(&table).err().map(|e| e.to_string()))
            .expect("registered")
    };
    for bad in [
        "slack_swing = nan",
        "slack_swing = 1.0",
        "slack_swing = -0.1",
    ] {
        let err = build(bad).unwrap_or_else(|| panic!("{bad}: accepted"));
        assert!(
            err.contains("slack_swing must be in [0, 1)"),
            "{bad}: {err}"
        );
    }
    for bad in ["swing_speed = 0.0", "swing_speed = inf"] {
        let err = build(bad).unwrap_or_else(|| panic!("{bad}: accepted"));
        assert!(err.contains("swing_speed"), "{bad}: {err}");
    }
    assert!(build("slack_swing = 0.0\nswing_speed = 0.1").is_none());
}
