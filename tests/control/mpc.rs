//! `mpc` (issue 14, item 2): the linear time-varying MPC plans within hard input limits. On the
//! paper tank every request it sends is inside each thruster's box, so no tick saturates, and it
//! tracks to millimetres on both plants; its planned tensions stay in [T_min, T_max] whenever the
//! hard QP solved; a tension box no plan can meet is a flagged soft QP, never a failed run; bad
//! parameters and plants it cannot describe are clear errors; its two QP solvers (the dual
//! active-set default and clarabel's interior point) give the same run; a larger team's
//! defaults (the tension floor shared, the load's yaw-rate weight grown) keep four boats at
//! the sterns and six at the centres on the tan curve, and a floor lowered with a slower tow's
//! drag keeps the slow circle, and rows on the neighbouring hulls' gap keep six boats at the
//! sterns apart.

use crate::support;

use flotilla::control::registry;
use flotilla::world::World;

fn series<'a>(log: &'a flotilla::runlog::RunLog, name: &str) -> &'a [f64] {
    support::diagnostic(log, name).unwrap_or_else(|| panic!("no diagnostic {name}"))
}

/// The largest excess of a request over its thruster box (N; ≤ 0 when every request fits).
fn box_excess(w: &World, log: &flotilla::runlog::RunLog) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (v, spec) in log.vehicles.iter().zip(&w.vehicles) {
        let t = spec.thrusters;
        for (f, tau) in v.f_req.iter().zip(&v.tau_req) {
            for side in [-1.0, 1.0] {
                let thrust = 0.5 * f + side * tau / t.separation;
                worst = worst.max(thrust - t.max).max(t.min - thrust);
            }
        }
    }
    worst
}

fn with_params(w: &mut World, params: &str) {
    let t: toml::Table = toml::from_str(params).expect("params");
    w.controller.params.insert("mpc".into(), t);
}

#[test]
fn mpc_tracks_the_paper_tank_without_a_saturated_tick() {
    let w = support::paper();
    let (m, log) = support::run_logged(&w, false, "mpc");
    // measured: settled RMS 4.3 mm (the default horizon 7 × 2/7 s; 3.7 mm at 8 × 0.25 s), no
    // slack, no saturated tick, every request inside its box, every tick's QP solved with its
    // hard limits
    assert_eq!(m.saturation_fraction, 0.0, "{m:?}");
    let excess = box_excess(&w, &log);
    assert!(excess <= 0.0, "a request {excess:.2e} N outside its box");
    tracks_on_hard_plans(&m, 4.5e-3);
}

/// Settled within `bound` (m), no settled slack, and every tick's QP solved with its hard
/// limits.
fn tracks_on_hard_plans(m: &flotilla::metrics::Metrics, bound: f64) {
    assert!(
        m.tracking_rms_settled_m <= bound,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0, "{m:?}");
    for flag in ["qp_failed", "qp_soft"] {
        let n = m.controller_flags.get(flag).copied().unwrap_or(0);
        assert_eq!(n, 0, "{n} ticks flagged {flag}");
    }
}

#[test]
fn mpc_tracks_the_paper_tank_on_the_ideal_plant() {
    let w = support::paper();
    let (m, log) = support::run_logged(&w, true, "mpc");
    // measured: settled RMS 4.1 mm (3.5 mm at 8 × 0.25 s), no slack, no saturated tick
    assert_eq!(m.saturation_fraction, 0.0);
    assert!(box_excess(&w, &log) <= 0.0);
    assert!(
        m.tracking_rms_settled_m <= 4.5e-3,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
}

#[test]
fn planned_tensions_stay_in_their_box_when_the_hard_qp_solved() {
    let w = support::paper();
    let (_, log) = support::run_logged(&w, true, "mpc");
    let status = series(&log, "qp_status");
    let (t_min, t_max) = (1e-3, 0.05); // the defaults
    let mut checked = 0;
    for i in 0..w.vehicles.len() {
        let plan = series(&log, &format!("T{i}_plan"));
        for (s, t) in status.iter().zip(plan) {
            if *s == 0.0 {
                // the QP's tolerance is 1e-6 of t_max
                assert!(
                    *t >= t_min - 1e-6 && *t <= t_max + 1e-6,
                    "cable {i}: planned {t} N"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 1000, "{checked} planned tensions checked");
}

#[test]
fn the_active_set_and_interior_point_qps_give_the_same_run() {
    // the dual active-set method (the default, issue 31's fast MPC) ends at the exact optimum
    // of each tick's QP, clarabel within its 1e-6 tolerances: the same run to those digits
    let w = support::paper();
    let (m_as, log_as) = support::run_logged(&w, false, "mpc");
    let mut w_ip = w.clone();
    with_params(&mut w_ip, "qp = \"interior_point\"");
    let (m_ip, log_ip) = support::run_logged(&w_ip, false, "mpc");
    let apart = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    // measured: the load's paths 3.6e-9 m apart, the planned tensions 4.1e-8 N
    let path = apart(&log_as.load.x, &log_ip.load.x).max(apart(&log_as.load.y, &log_ip.load.y));
    assert!(path <= 1e-7, "the load's paths {path:.2e} m apart");
    for name in ["T0_plan", "T1_plan"] {
        let d = apart(series(&log_as, name), series(&log_ip, name));
        assert!(d <= 1e-6, "{name} {d:.2e} N apart");
    }
    assert_eq!(m_as.slack_fraction_settled, m_ip.slack_fraction_settled);
}

#[test]
fn a_tension_box_no_plan_can_meet_is_a_flagged_soft_qp() {
    // both cables held at exactly 4 mN: the load's heading loop needs them to differ
    let mut w = support::paper();
    w.simulation.duration = 10.0;
    w.simulation.settle_time = 5.0;
    with_params(&mut w, "t_min = 0.004\nt_max = 0.004");
    let ctrl = registry::build(&w.controller, Some("mpc")).expect("builds");
    let m = support::runner(&w, ctrl)
        .run(None::<&mut Vec<u8>>)
        .expect("run");
    assert_eq!(m.termination.as_str(), "completed", "{m:?}");
    // measured: 25 soft ticks, 37 fallbacks; the run completes (the load lost: 0.53 m)
    let soft = m.controller_flags.get("qp_soft").copied().unwrap_or(0);
    assert!(soft > 0, "{m:?}");
    assert_eq!(m.saturation_fraction, 0.0);
}

#[test]
fn four_stern_hitched_and_six_centre_hitched_boats_no_longer_lose_the_tan_curve() {
    // With the tank pair's 1 mN floor on every cable, four boats' floors alone (3.6 mN along
    // the load's axis) pulled as hard as its drag at the curve's 9 cm/s (3.5 mN), and with the
    // pair's yaw-rate weight the plan yawed the load at 0.8 rad/s off the start's offset: the
    // fan swung off its slots and fouled (four at the sterns 129 mm settled, 51 % of the
    // settled time slack, 3 collisions; six at the centres 35.5 mm, 1 %, 3). Measured with the
    // floor shared and the weight grown as (N/2)³: 0.9 mm, no slack, no collision; 4.3 mm, no
    // slack, one collision.
    for (n, h, bound, collisions) in [(4, -0.06, 1.5e-3, 0), (6, 0.0, 6e-3, 1)] {
        let w = support::paper_team(n, h);
        let (m, _) = support::run_logged(&w, false, "mpc");
        assert!(
            m.tracking_rms_settled_m <= bound,
            "{n} boats: settled rms {} m",
            m.tracking_rms_settled_m
        );
        assert_eq!(m.slack_fraction_settled, 0.0, "{n} boats: {m:?}");
        assert!(m.collisions <= collisions, "{n} boats: {m:?}");
    }
}

#[test]
fn six_stern_hitched_boats_no_longer_put_two_hulls_on_one_spot() {
    // With nothing in the QP keeping hulls apart the plan swung the outer boats behind the
    // load's beam to brake and put boats 0 and 1 on one spot (1 mm apart on the ideal plant):
    // on Rapier they collided and slackened, 36 mm settled, 17 % of the settled time slack.
    // Measured with the hull-gap rows (clearance 1 cm): 6.1 mm, 0.3 % slack, one collision.
    let w = support::paper_team(6, -0.06);
    let (m, _) = support::run_logged(&w, false, "mpc");
    assert!(
        m.tracking_rms_settled_m <= 8e-3,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert!(m.slack_fraction_settled <= 0.01, "{m:?}");
    assert!(m.collisions <= 1, "{m:?}");
}

#[test]
fn a_slow_circle_is_no_longer_outpulled_by_the_tension_floor() {
    // The pair's 1 mN floors pull the tank load 1.73 mN along its axis, more than its drag at
    // 4 cm/s (1.36 mN): with the floor carried by the thrust alone the plan sat at the floor,
    // the hard QP had no solution on 81 ticks, and the r = 0.8 m circle at 4 cm/s settled at
    // 148 mm with 19.5 % slack. Measured with the floor lowered by the load's drag at V
    // (0.40 mN): 1.8 mm, no slack, every tick's QP hard.
    let w = flotilla::world::load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &["reference={kind=\"circle\",center=[0.0,0.0],radius=0.8,speed=0.04}".to_string()],
    )
    .expect("the slow circle");
    let (m, _) = support::run_logged(&w, false, "mpc");
    tracks_on_hard_plans(&m, 2.5e-3);
}

#[test]
fn bad_mpc_parameters_are_clear_errors() {
    let w = support::paper();
    for (params, needle) in [
        ("horizon = 1", "horizon must be in 2..=40"),
        ("horizon = 41", "horizon must be in 2..=40"),
        ("step = 0.0", "step"),
        ("step = 2.0", "step must be ≤ 1 s"),
        ("step = nan", "step"),
        ("r_rate = 0.0\nr_effort = 0.0", "r_rate + r_effort"),
        ("t_min = 0.1\nt_max = 0.05", "t_min must be in [0, t_max"),
        ("max_iter = 0", "max_iter"),
        ("q_position = -1.0", "q_position"),
        ("formation_turn = 2.0", "formation_turn"),
        ("regroup = -0.1", "regroup"),
        ("horizon_steps = 3", "unknown field"),
    ] {
        let mut w = w.clone();
        with_params(&mut w, params);
        let err = match registry::build(&w.controller, Some("mpc")) {
            Ok(_) => panic!("{params}: accepted"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(needle), "{params}: {err}");
    }
}

#[test]
fn mpc_refuses_a_plant_it_cannot_describe() {
    let mut w = support::paper();
    w.vehicles[0].cable.vehicle_attach = [-0.06, 0.01];
    let mut ctrl = registry::build(&w.controller, Some("mpc")).expect("builds");
    let info = flotilla::control::PlantInfo::from_world(&w);
    let err = ctrl.reset(&info, 1).expect_err("a lateral hitch");
    assert!(err.0.contains("vehicle_attach = [h, 0]"), "{err}");
}
