//! The geometric controller on the ideal plant (model notes §5.2): from an on-reference start
//! the load tracks to ≤ 1e-9 m with the law evaluated at every RK4 stage and ≤ 1e-5 m with a
//! 100 Hz zero-order hold; from 5 cm lateral and 15° off at rest (N = 2 and N = 3) the error is
//! ≤ 1e-3 m after 15 s, the Lyapunov value never increases, every planned tension is in the box
//! and no allocation is infeasible; outside the envelope the infeasibility is flagged (all with
//! the published law on the paper's model: cables at the centres, linear drag). With the cables
//! at the sterns (h = −0.06 m) and the paper tank's drag the extended law (the default: hitch,
//! full drag, bounded turn) tracks an on-reference start to ≤ 1e-8 m for N = 2..4 and converges
//! from 5 cm / 15° to ≤ 1e-3 m for N = 2..4 with every cable pulling (N = 3 fails without the
//! bounded turn).

use crate::support;

use flotilla::control::geometric::{Geometric, Params};
use flotilla::control::{BodyMeasurement, Controller, PlantInfo, Wrench};
use flotilla::geometry::{u, TowModel};
use flotilla::ideal::IdealPlant;
use flotilla::runner::Runner;
use flotilla::world::{LoadStart, VehicleStart, World};
use nalgebra::DVector;

/// The paper's model: the paper tank with the cables at the vehicles' centres (the model's
/// vehicle point) and linear drag only.
fn world(n: usize) -> World {
    let mut w = world_hitched(n, 0.0);
    w.load.drag.xuu = 0.0;
    w.load.drag.nrr = 0.0;
    for v in &mut w.vehicles {
        v.drag.xuu = 0.0;
        v.drag.nrr = 0.0;
    }
    w
}

/// [`world`] with every cable hitched `h` along its vehicle's axis (−0.06 m: the stern), and
/// the paper tank's drag.
fn world_hitched(n: usize, h: f64) -> World {
    let mut w = support::paper_team(n, h);
    w.controller.kind = "geometric".into();
    w
}

/// Starts the load on the reference, moving with it, and the vehicles in formation at the
/// cable-angle law's equilibrium.
fn on_reference(w: &mut World) {
    let r = w.reference.sample(0.0);
    w.load.start = LoadStart::Reference {
        along: 0.0,
        lateral: 0.0,
        heading: 0.0,
    };
    w.load.initial_velocity = [r.speed, 0.0, r.turn_rate];
    let d = w.load.tow_point[0];
    let (v, om) = (r.speed, r.turn_rate);
    for veh in &mut w.vehicles {
        let VehicleStart::Cable { angle: phi, .. } = veh.start else {
            unreachable!()
        };
        let l = veh.cable.length;
        let eps = ((l * om - v * phi.sin() + d * om * phi.cos())
            / (v * phi.cos() + d * om * phi.sin()))
        .atan();
        veh.start = VehicleStart::Cable {
            angle: phi,
            heading: phi + eps,
            slack: 0.0,
        };
        veh.initial_velocity = [0.0, 0.0, om];
    }
}

fn controller(w: &World, p: Params) -> Geometric {
    let mut c = Geometric::new(p).expect("params");
    c.reset(&PlantInfo::from_world(w), 1).expect("reset");
    c
}

fn measurements(
    q: &DVector<f64>,
    nu: &DVector<f64>,
    m: &TowModel,
) -> (BodyMeasurement, Vec<BodyMeasurement>) {
    let load = BodyMeasurement {
        position: nalgebra::Vector2::new(q[0], q[1]),
        heading: q[2],
        velocity: nu[0] * u(q[2]),
        yaw_rate: nu[1],
        stamp: 0.0,
    };
    let veh = (0..m.n())
        .map(|i| {
            let t = m.cable_terms(q, nu, i);
            let (p, th) = TowModel::vehicle_pose(q, i);
            BodyMeasurement {
                position: p,
                heading: th,
                velocity: t.v_i * u(th),
                yaw_rate: nu[2 + i],
                stamp: 0.0,
            }
        })
        .collect();
    (load, veh)
}

struct Trace {
    t: Vec<f64>,
    err: Vec<f64>,
    lyapunov: Vec<f64>,
    min_planned: f64,
    min_plant_tension: f64,
    infeasible: usize,
}

impl Trace {
    /// The largest tracking error at t ≥ `t0`.
    fn worst_after(&self, t0: f64) -> f64 {
        self.t
            .iter()
            .zip(&self.err)
            .filter(|(t, _)| **t >= t0)
            .map(|(_, e)| *e)
            .fold(0.0, f64::max)
    }
}

/// RK4 of the reduced model with the paper's law evaluated at every stage.
fn continuous(w: &World, t_end: f64, dt: f64) -> Trace {
    continuous_with(w, t_end, dt, Params::paper())
}

/// [`continuous`] with the law's parameters.
fn continuous_with(w: &World, t_end: f64, dt: f64, p: Params) -> Trace {
    let plant = IdealPlant::new(&support::model(w)).expect("ideal");
    let (q0, nu0) = plant.coordinates();
    let (mut q, mut nu) = (q0.clone(), nu0.clone());
    let m = plant.model().clone();
    let mut c = controller(w, p);
    let nv = m.n();
    let mut inputs = vec![(0.0, 0.0); nv];
    let mut cmd = vec![Wrench::default(); nv];
    let mut tens = vec![0.0; nv];
    let mut tr = Trace {
        t: vec![],
        err: vec![],
        lyapunov: vec![],
        min_planned: f64::INFINITY,
        min_plant_tension: f64::INFINITY,
        infeasible: 0,
    };
    let mut eval = |q: &DVector<f64>,
                    nu: &DVector<f64>,
                    t: f64,
                    c: &mut Geometric,
                    record: bool,
                    tr: &mut Trace| {
        let (load, veh) = measurements(q, nu, &m);
        let r = w.reference.sample(t);
        let rep = c.law(&load, &veh, &r, &mut cmd).expect("law");
        for (i, w) in cmd.iter().enumerate() {
            inputs[i] = (w.force, w.torque);
        }
        let mut nd = DVector::zeros(m.dim_nu());
        m.reduced_dynamics(q, nu, &inputs, &mut nd, &mut tens);
        if record {
            tr.t.push(t);
            tr.err.push((load.position - r.position).norm());
            tr.lyapunov.push(rep.lyapunov);
            tr.infeasible += rep.infeasible as usize;
            tr.min_planned = c
                .planned_tensions()
                .iter()
                .copied()
                .fold(tr.min_planned, f64::min);
            tr.min_plant_tension = tens.iter().copied().fold(tr.min_plant_tension, f64::min);
        }
        (m.qdot(q, nu), nd)
    };
    let steps = (t_end / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        let (k1q, k1n) = eval(&q, &nu, t, &mut c, true, &mut tr);
        let (k2q, k2n) = eval(
            &(&q + &k1q * (dt / 2.0)),
            &(&nu + &k1n * (dt / 2.0)),
            t + dt / 2.0,
            &mut c,
            false,
            &mut tr,
        );
        let (k3q, k3n) = eval(
            &(&q + &k2q * (dt / 2.0)),
            &(&nu + &k2n * (dt / 2.0)),
            t + dt / 2.0,
            &mut c,
            false,
            &mut tr,
        );
        let (k4q, k4n) = eval(
            &(&q + &k3q * dt),
            &(&nu + &k3n * dt),
            t + dt,
            &mut c,
            false,
            &mut tr,
        );
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        nu += (k1n + k2n * 2.0 + k3n * 2.0 + k4n) * (dt / 6.0);
    }
    tr
}

#[test]
fn on_reference_start_tracks_to_1e_9_with_continuous_law() {
    for n in [2, 3] {
        let mut w = world(n);
        on_reference(&mut w);
        let tr = continuous(&w, 28.0, 0.01);
        let worst = tr.worst_after(0.0);
        assert!(worst <= 1e-9, "N = {n}: max error {worst:.3e} m");
        assert_eq!(tr.infeasible, 0);
        assert!(
            tr.min_plant_tension >= 2e-4 - 1e-12,
            "N = {n}: plant tension {:.3e}",
            tr.min_plant_tension
        );
    }
}

#[test]
fn on_reference_start_tracks_to_1e_5_with_100_hz_zero_order_hold() {
    let mut w = world(2);
    on_reference(&mut w);
    w.simulation.dt = 0.005;
    w.simulation.control_rate = 100.0;
    w.simulation.log_rate = 20.0;
    w.simulation.duration = 28.0;
    for v in &mut w.vehicles {
        v.thrusters.lag = 0.0; // the hold is the only difference to the continuous law
    }
    let plant = Box::new(IdealPlant::new(&support::model(&w)).expect("ideal"));
    let ctrl = Box::new(controller(&w, Params::paper()));
    let mut r = Runner::with_plant(&support::model(&w), plant, ctrl);
    let mut worst: f64 = 0.0;
    while r.step() {
        let s = r.plant().state();
        worst = worst.max((s.load.position - w.reference.sample(s.t).position).norm());
    }
    let m = r.finish(1.0);
    assert_eq!(m.termination.as_str(), "completed", "{m:?}");
    assert!(worst <= 1e-5, "max error {worst:.3e} m");
    assert_eq!(m.controller_flags["infeasible"], 0);
}

#[test]
fn converges_from_5_cm_and_15_degrees_at_rest() {
    for n in [2, 3] {
        let w = world(n); // the paper tank's start: 5 cm lateral, 15° off, at rest
        let tr = continuous(&w, 28.0, 0.01);
        let late = tr.worst_after(15.0);
        assert!(late <= 1e-3, "N = {n}: error after 15 s {late:.3e} m");
        for k in 1..tr.lyapunov.len() {
            assert!(
                tr.lyapunov[k] <= tr.lyapunov[k - 1] * (1.0 + 1e-9) + 1e-15,
                "N = {n}: V rose at t = {}: {} -> {}",
                tr.t[k],
                tr.lyapunov[k - 1],
                tr.lyapunov[k]
            );
        }
        assert_eq!(tr.infeasible, 0, "N = {n}");
        assert!(
            tr.min_planned >= 2e-4,
            "N = {n}: planned tension {:.3e}",
            tr.min_planned
        );
        assert!(
            tr.min_plant_tension > 0.0,
            "N = {n}: plant tension {:.3e}",
            tr.min_plant_tension
        );
    }
}

#[test]
fn outside_the_envelope_infeasibility_is_flagged_not_hidden() {
    let mut w = world(2);
    w.load.start = LoadStart::Reference {
        along: 0.05,
        lateral: 0.10,
        heading: 30f64.to_radians(),
    };
    support::assert_valid(&w);
    let tr = continuous(&w, 28.0, 0.01);
    assert!(
        tr.infeasible > 0 || tr.min_plant_tension < 0.0,
        "nothing flagged: infeasible {}, min plant tension {}",
        tr.infeasible,
        tr.min_plant_tension
    );
    assert!(
        tr.infeasible > 100,
        "infeasible allocations flagged: {}",
        tr.infeasible
    );
}

#[test]
fn hitch_aware_law_converges_from_5_cm_and_15_degrees_with_stern_hitches() {
    // measured (h = −0.06 m, the paper tank's drag): error after 15 s 6.1e-4 m for N = 2, 3, 4,
    // every cable pulling (plant tensions ≥ 1.5e-3 / 7.4e-4 / 3.9e-4 N), no allocation
    // infeasible. Without the bounded turn (turn_max = 0) N = 3 ends 0.21 m off: the outer
    // vehicles swing past 90° from their cables in the first second (docs/controllers.md)
    for (n, floor) in [(2, 1.5e-3), (3, 7e-4), (4, 3.5e-4)] {
        let w = world_hitched(n, -0.06);
        let tr = continuous_with(&w, 28.0, 0.01, Params::default());
        let late = tr.worst_after(15.0);
        assert!(late <= 1e-3, "N = {n}: error after 15 s {late:.3e} m");
        assert_eq!(tr.infeasible, 0, "N = {n}");
        assert!(
            tr.min_plant_tension > floor,
            "N = {n}: plant tension {:.3e}",
            tr.min_plant_tension
        );
    }
    let w = world_hitched(3, -0.06);
    let unbounded = continuous_with(
        &w,
        28.0,
        0.01,
        Params {
            turn_max: 0.0,
            ..Params::default()
        },
    );
    assert!(unbounded.worst_after(15.0) > 0.1);
}

#[test]
fn hitch_aware_law_tracks_an_on_reference_start_to_1e_8_with_stern_hitches() {
    // measured (h = −0.06 m): 1.4e-12 m at N = 2, 3, 4, the planned tensions the plant's; the
    // published law, which ignores the hitch and the quadratic drag, drifts to 3.5e-3 / 3.8e-3 / 4.0e-3 m
    for n in [2, 3, 4] {
        let mut w = world_hitched(n, -0.06);
        on_reference(&mut w);
        let tr = continuous_with(&w, 28.0, 0.01, Params::default());
        let worst = tr.worst_after(0.0);
        assert!(worst <= 1e-8, "N = {n}: max error {worst:.3e} m");
        assert_eq!(tr.infeasible, 0);
        assert!(
            tr.min_plant_tension >= 2e-4,
            "N = {n}: plant tension {:.3e}",
            tr.min_plant_tension
        );
        let paper = continuous_with(&w, 28.0, 0.01, Params::paper()).worst_after(0.0);
        assert!(
            paper >= 1e-3,
            "N = {n}: the published law tracked to {paper:.3e} m"
        );
    }
}
