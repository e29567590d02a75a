//! Steady tow: one vehicle pulling the load in line under constant thrust reaches the speed
//! where thrust equals the drag of both hulls, and the cable then carries the load's drag.

use crate::support;

use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::{CableCondition, Plant};

#[test]
fn steady_tow_speed_and_tension_match_the_force_balance() {
    let w = support::single_tow();
    let (dv, dl) = (w.vehicles[0].drag, w.load.drag);
    let f = 0.01;
    // f = (Xu_v + Xu_L) U + (Xuu_v + Xuu_L) U²
    let (a, b) = (dv.xuu + dl.xuu, dv.xu + dl.xu);
    let u_exp = (-b + (b * b + 4.0 * a * f).sqrt()) / (2.0 * a);
    let t_exp = dl.xu * u_exp + dl.xuu * u_exp * u_exp;

    let mut p = RapierPlant::new(&support::model(&w));
    let cmd = [Wrench {
        force: f,
        torque: 0.0,
    }];
    for _ in 0..(40.0 / w.simulation.dt) as usize {
        p.step(&cmd).expect("step");
    }
    let s = p.state();
    let u_v = s.vehicles[0].velocity.x;
    let u_l = s.load.velocity.x;
    assert!(
        (u_v - u_exp).abs() < 1e-3 * u_exp,
        "vehicle {u_v} vs {u_exp}"
    );
    assert!((u_l - u_exp).abs() < 1e-3 * u_exp, "load {u_l} vs {u_exp}");
    let c = s.cables[0];
    assert_eq!(c.condition, CableCondition::Taut);
    assert!(
        (c.tension - t_exp).abs() < 2e-3 * t_exp,
        "tension {} vs {t_exp}",
        c.tension
    );
    assert!(s.vehicles[0].velocity.y.abs() < 1e-6 && s.load.heading.abs() < 1e-6);
}
