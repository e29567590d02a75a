//! Thrusters between the controller and the plant: a set point inside the deadband gives no
//! thrust; a `min = 0` thruster never pushes backwards; reverse thrust is scaled by
//! `reverse_efficiency`; the onboard speed loop turns a requested force f into the speed set
//! point of the vehicle's own drag balance (Xu·u + Xuu·|u|·u = f) and reaches it in steady
//! state, whatever extra resistance it meets.

use crate::support;

use flotilla::actuation::{steady_speed, Actuators};
use flotilla::control::Wrench;
use flotilla::plant::BodyState;
use flotilla::world::{SpeedLoop, Vehicle};
use nalgebra::Vector2;

fn vehicle() -> Vehicle {
    support::paper().vehicles[0].clone()
}

/// Steps the thrusters `n` times at a constant request; returns the last applied wrench.
fn settle(v: &Vehicle, req: Wrench, n: usize) -> (Wrench, bool) {
    let mut a = Actuators::new(std::slice::from_ref(v), 1.0 / 240.0);
    let (mut applied, mut sat) = ([Wrench::default()], [false]);
    for _ in 0..n {
        a.step(&[req], &[BodyState::default()], &mut applied, &mut sat);
    }
    (applied[0], sat[0])
}

#[test]
fn the_deadband_zeroes_small_requests() {
    let mut v = vehicle();
    v.thrusters.deadband = 0.005;
    let small = Wrench {
        force: 0.008,
        torque: 0.0,
    }; // 4 mN per thruster
    assert_eq!(settle(&v, small, 500).0.force, 0.0);
    let big = Wrench {
        force: 0.012,
        torque: 0.0,
    }; // 6 mN per thruster
    assert!((settle(&v, big, 500).0.force - 0.012).abs() < 1e-9);
}

#[test]
fn a_min_zero_thruster_never_pushes_backwards() {
    let mut v = vehicle();
    v.thrusters.min = 0.0;
    let mut a = Actuators::new(std::slice::from_ref(&v), 1.0 / 240.0);
    let (mut applied, mut sat) = ([Wrench::default()], [false]);
    let mut x = 0.37f64;
    let mut saturated = 0;
    for _ in 0..5000 {
        x = (x * 3.9 * (1.0 - x)).clamp(0.01, 0.99); // chaotic requests in [−0.04, 0.04] N
        let req = Wrench {
            force: 0.08 * (x - 0.5),
            torque: 2e-3 * (0.5 - x) * x,
        };
        a.step(&[req], &[BodyState::default()], &mut applied, &mut sat);
        let [l, r] = a.thruster_forces(0);
        assert!(
            l >= 0.0 && r >= 0.0,
            "pushes backwards: {l}, {r} for {req:?}"
        );
        saturated += sat[0] as u32;
    }
    assert!(saturated > 500, "reverse requests must show as saturated");
}

#[test]
fn reverse_thrust_is_scaled_by_the_reverse_efficiency() {
    let mut v = vehicle();
    v.thrusters.reverse_efficiency = 0.6;
    let back = Wrench {
        force: -0.02,
        torque: 0.0,
    };
    assert!((settle(&v, back, 500).0.force + 0.012).abs() < 1e-9);
    let ahead = Wrench {
        force: 0.02,
        torque: 0.0,
    };
    assert!((settle(&v, ahead, 500).0.force - 0.02).abs() < 1e-9);
}

#[test]
fn the_speed_loop_reaches_the_set_point_speed() {
    let mut v = vehicle();
    v.thrusters.speed_loop = Some(SpeedLoop {
        kp: 0.2,
        ki: 0.4,
        time_constant: 0.2,
    });
    let d = v.drag;
    let m = v.mass;
    let dt = 1.0 / 240.0;
    let f_req = 0.01;
    let u_sp = steady_speed(&d, f_req);
    assert!((d.xu * u_sp + d.xuu * u_sp * u_sp - f_req).abs() < 1e-12);
    // surge-only vehicle, also dragging an extra 4 mN (say, a load): the loop still holds u_sp
    for extra in [0.0, 0.004] {
        let mut a = Actuators::new(std::slice::from_ref(&v), dt);
        let (mut applied, mut sat) = ([Wrench::default()], [false]);
        let mut s = BodyState {
            heading: 0.3,
            ..Default::default()
        };
        let dir = Vector2::new(0.3f64.cos(), 0.3f64.sin());
        let req = Wrench {
            force: f_req,
            torque: 0.0,
        };
        for _ in 0..240 * 30 {
            a.step(&[req], &[s], &mut applied, &mut sat);
            let u = s.velocity.dot(&dir);
            let du = (applied[0].force - d.xu * u - d.xuu * u.abs() * u - extra) / m;
            s.velocity += du * dt * dir;
        }
        let u = s.velocity.dot(&dir);
        assert!(
            (u - u_sp).abs() < 0.01 * u_sp,
            "extra {extra} N: u = {u} vs set point {u_sp}"
        );
        assert!(!sat[0]);
        assert!((applied[0].force - (f_req + extra)).abs() < 1e-3 * f_req);
    }
}
