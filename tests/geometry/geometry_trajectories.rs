//! Pins the reduced ODE against the DAE along whole trajectories (notes §5.1 items 4–5): RK4 of
//! (q, ν) with q̇ = B(q)ν, ν̇ from `TowModel::reduced_dynamics`, and RK4 of the index-1 KKT DAE on
//! (q, q̇), both without any projection, from the same start under the same inputs (constant
//! thrust; heading torque tracking a weaving reference), stay within 1e-8 m (and 1e-8 rad) of
//! each other over 3 s at dt = 0.01 (0.005 with a hitch), for N = 1..4, d ∈ {0, 0.05} and hitch
//! h ∈ {0, −0.03, −0.06} m; and the reduced ODE keeps the cable constraints |C_i| = ||p_i + h_i u_i − p_a|² − l_i²|
//! ≤ 1e-10 m² over those 3 s.

use crate::support::geometry::tow_model_hitched;

use flotilla::geometry::chart::consistent_configuration;
use flotilla::geometry::kkt::{dae_rk4_step, rk4_step};
use flotilla::geometry::TowModel;
use nalgebra::DVector;

/// Vehicles fanned ahead of the load (cable angles spread over ±30°), each heading 0.1 rad off
/// its cable; initial ν = (0.05 m/s, 0.02 rad/s, 0, …).
fn start(model: &TowModel) -> (DVector<f64>, DVector<f64>) {
    let nv = model.n();
    let th0 = 0.3;
    let psi: Vec<f64> = (0..nv)
        .map(|i| {
            if nv == 1 {
                th0 + 0.2
            } else {
                th0 + (i as f64 / (nv - 1) as f64 - 0.5) * 60f64.to_radians()
            }
        })
        .collect();
    let headings: Vec<f64> = psi
        .iter()
        .enumerate()
        .map(|(i, p)| p + 0.1 * (-1f64).powi(i as i32))
        .collect();
    let q = consistent_configuration(model, (-0.5, 0.1, th0), &psi, &headings);
    let mut nu = DVector::zeros(model.dim_nu());
    nu[0] = 0.05;
    nu[1] = 0.02;
    (q, nu)
}

/// Constant thrust f_i = 0.01 N; PD torque (ω_n = 4 rad/s, ζ = 1, drag compensated)
/// steering each vehicle to weave about its current cable direction ψ_i:
/// θ_d,i = ψ_i + 0.1 (−1)^i + 0.2 sin(1.2 t + i), feedforward of the weave only. Uses only q, q̇.
fn law(model: &TowModel) -> impl Fn(f64, &DVector<f64>, &DVector<f64>) -> Vec<(f64, f64)> + '_ {
    move |t, q, qd| {
        let pa = model.attach_point(q);
        model
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, veh)| {
                let (pi, th) = TowModel::vehicle_pose(q, i);
                let r = pi - pa;
                let psi = r.y.atan2(r.x);
                let ph = 1.2 * t + i as f64;
                let thd = psi + 0.1 * (-1f64).powi(i as i32) + 0.2 * ph.sin();
                let (wd, ad) = (0.24 * ph.cos(), -0.288 * ph.sin());
                let w = qd[5 + 3 * i];
                let err = (th - thd).sin().atan2((th - thd).cos());
                let tau = veh.inertia * (ad - 8.0 * (w - wd) - 16.0 * err) + veh.drag_w * w;
                (0.01, tau)
            })
            .collect()
    }
}

struct Run {
    max_pos: f64,
    max_ang: f64,
    max_c: f64,
    max_c_dae: f64,
    min_bl: f64,
}

/// Integrates both models for 3 s at dt = 0.01 / `refine`.
fn run(nv: usize, d: f64, h: f64, refine: usize) -> Run {
    let dt = 0.01 / refine as f64;
    let steps = 300 * refine;
    let mut vmax: f64 = 0.0;
    let model = tow_model_hitched(nv, d, h);
    let (nq, nn) = (model.dim_q(), model.dim_nu());
    let (q0, nu0) = start(&model);
    let law = law(&model);
    let rhs = |t: f64, z: &DVector<f64>| {
        let q = z.rows(0, nq).into_owned();
        let nu = z.rows(nq, nn).into_owned();
        let qd = model.qdot(&q, &nu);
        let inp = law(t, &q, &qd);
        let mut nu_dot = DVector::zeros(nn);
        let mut tens = vec![0.0; nv];
        model.reduced_dynamics(&q, &nu, &inp, &mut nu_dot, &mut tens);
        let mut zd = DVector::zeros(nq + nn);
        zd.rows_mut(0, nq).copy_from(&qd);
        zd.rows_mut(nq, nn).copy_from(&nu_dot);
        zd
    };
    let mut z = DVector::zeros(nq + nn);
    z.rows_mut(0, nq).copy_from(&q0);
    z.rows_mut(nq, nn).copy_from(&nu0);
    let (mut qa, mut qda) = (q0.clone(), model.qdot(&q0, &nu0));
    let mut r = Run {
        max_pos: 0.0,
        max_ang: 0.0,
        max_c: 0.0,
        max_c_dae: 0.0,
        min_bl: f64::INFINITY,
    };
    for k in 0..steps {
        let t = k as f64 * dt;
        z = rk4_step(&rhs, t, &z, dt);
        (qa, qda) = dae_rk4_step(&model, &law, t, &qa, &qda, dt);
        let q = z.rows(0, nq).into_owned();
        let nu = z.rows(nq, nn).into_owned();
        for j in 0..nq {
            let e = (q[j] - qa[j]).abs();
            if j % 3 == 2 {
                r.max_ang = r.max_ang.max(e);
            } else {
                r.max_pos = r.max_pos.max(e);
            }
        }
        r.max_c = r.max_c.max(model.constraints(&q).amax());
        r.max_c_dae = r.max_c_dae.max(model.constraints(&qa).amax());
        vmax = vmax.max(nu[0].abs());
        for i in 0..nv {
            let t = model.cable_terms(&q, &nu, i);
            r.min_bl = r.min_bl.min(t.b.abs() / t.len);
        }
    }
    eprintln!(
        "N = {nv}, d = {d}, h = {h}, dt = {dt}: |q_red − q_DAE| {:.2e} m, {:.2e} rad; |C| reduced {:.2e} m², DAE {:.2e} m²; min |b|/l {:.2}, max |v| {vmax:.2} m/s",
        r.max_pos, r.max_ang, r.max_c, r.max_c_dae, r.min_bl
    );
    r
}

/// N = 1..4, d ∈ {0, 0.05} m, hitch h ∈ {0, −0.03, −0.06} m (centre, mid, stern of a 12 cm hull).
fn cases() -> impl Iterator<Item = (usize, f64, f64)> {
    (1..=4).flat_map(|n| {
        [0.0, 0.05]
            .into_iter()
            .flat_map(move |d| [0.0, -0.03, -0.06].into_iter().map(move |h| (n, d, h)))
    })
}

#[test]
fn reduced_and_dae_trajectories_do_not_diverge_over_three_seconds() {
    for (nv, d, h) in cases() {
        // a hitch couples each vehicle's yaw into its cable, a faster mode: RK4 at dt = 0.01
        // leaves 1.6e-8 rad there (N = 2, h = −0.06), at dt = 0.005 ≤ 16× less, and the gap is
        // truncation (`trajectory_gap_is_rk4_truncation_not_a_model_mismatch` at h = −0.06)
        let r = run(nv, d, h, if h == 0.0 { 1 } else { 2 });
        assert!(
            r.min_bl >= 0.3,
            "scenario left the well-conditioned region: min |b|/l = {}",
            r.min_bl
        );
        assert!(
            r.max_pos <= 1e-8,
            "N = {nv}, d = {d}, h = {h}: |q_red − q_DAE| = {:.2e} m",
            r.max_pos
        );
        assert!(
            r.max_ang <= 1e-8,
            "N = {nv}, d = {d}, h = {h}: heading gap = {:.2e} rad",
            r.max_ang
        );
    }
}

#[test]
fn cable_lengths_do_not_drift_without_projection() {
    for (nv, d, h) in cases() {
        let r = run(nv, d, h, 1);
        assert!(
            r.max_c <= 1e-10,
            "N = {nv}, d = {d}, h = {h}: |C_i| = {:.2e} m²",
            r.max_c
        );
    }
}

#[test]
fn trajectory_gap_is_rk4_truncation_not_a_model_mismatch() {
    // A model mismatch would not shrink with dt; RK4 truncation shrinks by 10⁴ per decade.
    for nv in [2, 4] {
        let coarse = run(nv, 0.05, -0.06, 1);
        let fine = run(nv, 0.05, -0.06, 10);
        let ratio = coarse.max_pos / fine.max_pos;
        eprintln!("N = {nv}: gap ratio dt 0.01 → 0.001: {ratio:.0}");
        assert!(
            fine.max_pos <= 1e-12,
            "N = {nv}: gap at dt = 1e-3 is {:.2e} m",
            fine.max_pos
        );
        assert!(
            ratio >= 3e3,
            "N = {nv}: gap ratio {ratio:.0}, not 4th order"
        );
    }
}
