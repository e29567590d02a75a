//! Pins the reduced dynamics against the independent Lagrange-multiplier DAE (notes §5.1 items
//! 3, 6, 7, 8, 8b): at 200 seeded random consistent states for each N = 1..4, d ∈ {0, 0.05},
//! hitch h ∈ {0, −0.03, −0.06} m (the cable fixed h along the vehicle's axis from its no-sway point;
//! the h = −0.03 m cases with quadratic drag besides the linear),
//! `TowModel::reduced_dynamics` gives the same acceleration and cable tensions as the KKT solve
//! of G q̈ = F + Aᵀλ, A q̈ = −Ȧq̇; the Lewis form q̈ = P G⁻¹F − Ṗ'q̇ agrees with both; the keel
//! reactions equal the DAE's sway multipliers; constraint forces do no work (Bᵀ(Gq̈ − F) = 0,
//! and KE changes only by the applied power along a trajectory); and with d = 0 no vehicle
//! thrust reaches the load's heading (erratum E18).
//!
//! Comparison of accelerations: the reduced ν̇ is mapped to the chart by q̈ = d/dt(Bν), i.e.
//! p̈ = v̇ u + v ω n, θ̈ = ω̇, p̈_i = v̇_i u_i + v_i ω_i n_i (v̇_i = β_i v̇ + γ_i ω̇ + η_i ω̇_i + κ_i), θ̈_i = ω̇_i,
//! and compared in the G-norm ‖x‖_G = √(xᵀGx) (force-like, so metres and radians weigh as the
//! inertias do); the DAE's ν̇ is also read back as (u·p̈, θ̈, θ̈_i) and compared in the norm of the
//! reduced mass matrix BᵀGB.

use crate::support::geometry::{g_norm, sample_state_and_inputs, tow_model, tow_model_hitched};

use flotilla::geometry::chart::constraint_a;
use flotilla::geometry::chart::{
    distribution_b, force_covector, keel_reactions, lewis_acceleration, metric_g,
};
use flotilla::geometry::kkt::{constraint_a_dot_qdot, kkt_solve, rk4_step};
use flotilla::geometry::{n, u, TowModel};
use nalgebra::{DVector, Vector2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const STATES: usize = 200;

/// N = 1..4, d ∈ {0, 0.05} m, hitch h ∈ {0, −0.03, −0.06} m (centre, mid, stern of a 12 cm hull).
fn cases() -> impl Iterator<Item = (usize, f64, f64)> {
    (1..=4).flat_map(|n| {
        [0.0, 0.05]
            .into_iter()
            .flat_map(move |d| [0.0, -0.03, -0.06].into_iter().map(move |h| (n, d, h)))
    })
}

/// The case's model: the mid-hull hitch cases (h = −0.03 m) also carry the paper tank's
/// quadratic surge and yaw drag, so every oracle sees both drag laws.
fn case_model(nv: usize, d: f64, h: f64) -> TowModel {
    let mut m = tow_model_hitched(nv, d, h);
    if h == -0.03 {
        m.load_drag_vv = 0.1;
        m.load_drag_ww = 5e-5;
        for v in &mut m.vehicles {
            v.drag_vv = 0.1;
            v.drag_ww = 1e-4;
        }
    }
    m
}

fn reduced(
    model: &TowModel,
    q: &DVector<f64>,
    nu: &DVector<f64>,
    inp: &[(f64, f64)],
) -> (DVector<f64>, Vec<f64>) {
    let mut nu_dot = DVector::zeros(model.dim_nu());
    let mut t = vec![0.0; model.n()];
    model.reduced_dynamics(q, nu, inp, &mut nu_dot, &mut t);
    (nu_dot, t)
}

/// q̈ = d/dt(B ν) from the reduced ν̇.
fn reduced_qddot(
    model: &TowModel,
    q: &DVector<f64>,
    nu: &DVector<f64>,
    nu_dot: &DVector<f64>,
) -> DVector<f64> {
    let mut a = DVector::zeros(model.dim_q());
    let (v, w) = (nu[0], nu[1]);
    let pl = u(q[2]) * nu_dot[0] + n(q[2]) * (v * w);
    a[0] = pl.x;
    a[1] = pl.y;
    a[2] = nu_dot[1];
    for i in 0..model.n() {
        let k = 3 + 3 * i;
        let t = model.cable_terms(q, nu, i);
        let vdot_i = t.beta * nu_dot[0] + t.gamma * nu_dot[1] + t.eta * nu_dot[2 + i] + t.kappa;
        let pi = u(q[k + 2]) * vdot_i + n(q[k + 2]) * (t.v_i * nu[2 + i]);
        a[k] = pi.x;
        a[k + 1] = pi.y;
        a[k + 2] = nu_dot[2 + i];
    }
    a
}

#[test]
fn reduced_acceleration_matches_lagrange_multiplier_dae() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut worst_q, mut worst_nu) = (0.0f64, 0.0f64);
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        let g = metric_g(&model);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let dae = kkt_solve(&model, &q, &qd, &inp).expect("KKT matrix singular");
            let (nu_dot, _) = reduced(&model, &q, &nu, &inp);
            let red = reduced_qddot(&model, &q, &nu, &nu_dot);
            let eq = g_norm(&g, &(&red - &dae.qddot)) / g_norm(&g, &dae.qddot);
            // ν̇ read back from the DAE: v̇ = u·p̈ (since ṗ = v u), ω̇ = θ̈, ω̇_i = θ̈_i.
            let mut nu_dot_dae = DVector::zeros(model.dim_nu());
            nu_dot_dae[0] = u(q[2]).dot(&Vector2::new(dae.qddot[0], dae.qddot[1]));
            nu_dot_dae[1] = dae.qddot[2];
            for i in 0..nv {
                nu_dot_dae[2 + i] = dae.qddot[5 + 3 * i];
            }
            let b = distribution_b(&model, &q);
            let mr = b.transpose() * &g * &b;
            let enu = g_norm(&mr, &(&nu_dot - &nu_dot_dae)) / g_norm(&mr, &nu_dot_dae);
            assert!(
                eq <= 1e-9 && enu <= 1e-9,
                "N = {nv}, d = {d}, h = {h}: q̈ rel {eq:.2e}, ν̇ rel {enu:.2e}"
            );
            worst_q = worst_q.max(eq);
            worst_nu = worst_nu.max(enu);
        }
    }
    eprintln!("reduced vs DAE: q̈ rel (G-norm) {worst_q:.2e}, ν̇ rel {worst_nu:.2e}");
}

#[test]
fn reduced_tensions_match_dae_cable_multipliers() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let dae = kkt_solve(&model, &q, &qd, &inp).expect("KKT matrix singular");
            let (_, t) = reduced(&model, &q, &nu, &inp);
            let scale = dae.tensions.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for (i, (tr, td)) in t.iter().zip(&dae.tensions).enumerate() {
                let e = (tr - td).abs() / scale;
                assert!(
                    e <= 1e-9,
                    "N = {nv}, d = {d}, h = {h}, cable {i}: T {tr} vs DAE {td}"
                );
                worst = worst.max(e);
            }
        }
    }
    eprintln!("tension rel error (T_i = −λ_i l_i) {worst:.2e}");
}

#[test]
fn lewis_projector_form_matches_dae() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        let g = metric_g(&model);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let dae = kkt_solve(&model, &q, &qd, &inp).expect("KKT matrix singular");
            let lewis = lewis_acceleration(&model, &q, &qd, &inp);
            let e = g_norm(&g, &(&lewis - &dae.qddot)) / g_norm(&g, &dae.qddot);
            assert!(
                e <= 1e-7,
                "N = {nv}, d = {d}, h = {h}: Lewis residual {e:.2e}"
            );
            worst = worst.max(e);
        }
    }
    eprintln!("Lewis-form residual (G-norm, rel) {worst:.2e}");
}

#[test]
fn keel_reactions_match_dae_sway_multipliers() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let dae = kkt_solve(&model, &q, &qd, &inp).expect("KKT matrix singular");
            let (_, t) = reduced(&model, &q, &nu, &inp);
            let keel = keel_reactions(&model, &q, &nu, &t);
            let scale = dae
                .keel_vehicles
                .iter()
                .fold(dae.keel_load.abs(), |a, x| a.max(x.abs()));
            let mut e = (keel.load - dae.keel_load).abs() / scale;
            for i in 0..nv {
                e = e.max((keel.vehicles[i] - dae.keel_vehicles[i]).abs() / scale);
            }
            assert!(
                e <= 1e-9,
                "N = {nv}, d = {d}, h = {h}: keel {keel:?} vs DAE {} {:?}",
                dae.keel_load,
                dae.keel_vehicles
            );
            worst = worst.max(e);
        }
    }
    eprintln!("keel reaction rel error {worst:.2e}");
}

#[test]
fn constraint_forces_do_no_work_on_allowed_velocities() {
    // G q̈ − F = Aᵀλ ∈ ann D: Bᵀ(G q̈ − F) = 0 (E7: the constraint force is not P(Y)).
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        let g = metric_g(&model);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let (nu_dot, _) = reduced(&model, &q, &nu, &inp);
            let gq = &g * reduced_qddot(&model, &q, &nu, &nu_dot);
            let f = force_covector(&model, &q, &qd, &inp);
            let b = distribution_b(&model, &q);
            let e = (b.transpose() * (&gq - &f)).amax()
                / (b.transpose().abs() * (gq.abs() + f.abs())).amax();
            assert!(
                e <= 1e-9,
                "N = {nv}, d = {d}, h = {h}: Bᵀ(Gq̈ − F) rel {e:.2e}"
            );
            worst = worst.max(e);
        }
    }
    eprintln!("constraint-force work on D, rel {worst:.2e}");
}

#[test]
fn analytic_constraint_curvature_matches_finite_differences() {
    // Ȧq̇ = d/ds [A(q + s q̇)] q̇ at s = 0.
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        for _ in 0..50 {
            let (q, nu, _) = sample_state_and_inputs(&model, &mut rng);
            let qd = model.qdot(&q, &nu);
            let h = 1e-6;
            let fd = (constraint_a(&model, &(&q + &qd * h))
                - constraint_a(&model, &(&q - &qd * h)))
                * &qd
                / (2.0 * h);
            let an = constraint_a_dot_qdot(&model, &q, &qd);
            let e = (&fd - &an).amax() / an.amax();
            assert!(e <= 1e-6, "N = {nv}, d = {d}, h = {h}: Ȧq̇ rel {e:.2e}");
            worst = worst.max(e);
        }
    }
    eprintln!("Ȧq̇ analytic vs differences, rel {worst:.2e}");
}

#[test]
fn kinetic_energy_changes_only_by_applied_power() {
    // RK4 on (q, ν, W) with Ẇ = νᵀBᵀF over 0.5 s at dt = 1e-3: KE(t) − KE(0) = W(t), because the
    // constraint forces do no work. Random starts whose run comes within |b_i|/l_i < 0.3 of the
    // singular configuration (vehicle across its cable) are redrawn: there RK4 itself fails.
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut worst = 0.0f64;
    for (nv, d, h) in cases() {
        let model = case_model(nv, d, h);
        let (nq, nn) = (model.dim_q(), model.dim_nu());
        let mut redrawn = 0;
        let e = loop {
            let (q0, nu0, inp) = sample_state_and_inputs(&model, &mut rng);
            let rhs = |_t: f64, z: &DVector<f64>| {
                let q = z.rows(0, nq).into_owned();
                let nu = z.rows(nq, nn).into_owned();
                let (nu_dot, _) = reduced(&model, &q, &nu, &inp);
                let qd = model.qdot(&q, &nu);
                let power = qd.dot(&force_covector(&model, &q, &qd, &inp));
                let mut zd = DVector::zeros(nq + nn + 1);
                zd.rows_mut(0, nq).copy_from(&qd);
                zd.rows_mut(nq, nn).copy_from(&nu_dot);
                zd[nq + nn] = power;
                zd
            };
            let mut z = DVector::zeros(nq + nn + 1);
            z.rows_mut(0, nq).copy_from(&q0);
            z.rows_mut(nq, nn).copy_from(&nu0);
            let ke0 = model.kinetic_energy(&q0, &nu0);
            let dt = 1e-3;
            let mut min_bl = f64::INFINITY;
            for k in 0..500 {
                z = rk4_step(&rhs, k as f64 * dt, &z, dt);
                let q = z.rows(0, nq).into_owned();
                for i in 0..nv {
                    let t = model.cable_terms(&q, &nu0, i);
                    min_bl = min_bl.min(t.b.abs() / t.len);
                }
            }
            if min_bl < 0.3 {
                redrawn += 1;
                assert!(redrawn < 100, "no non-singular run found");
                continue;
            }
            let q = z.rows(0, nq).into_owned();
            let nu = z.rows(nq, nn).into_owned();
            let dke = model.kinetic_energy(&q, &nu) - ke0;
            let w = z[nq + nn];
            let e = (dke - w).abs() / w.abs().max(ke0);
            assert!(
                e <= 1e-8,
                "N = {nv}, d = {d}, h = {h}: ΔKE {dke:.6e} vs ∫P {w:.6e}, rel {e:.2e}"
            );
            break e;
        };
        worst = worst.max(e);
    }
    eprintln!("energy balance rel {worst:.2e}");
}

#[test]
fn load_heading_ignores_vehicle_thrust_without_offset() {
    // d = 0: θ̈ = (τ − c_ω ω)/J with τ = 0 (passive load), whatever the vehicles do (E18).
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let (mut worst_red, mut worst_dae) = (0.0f64, 0.0f64);
    for nv in 1..=4 {
        let model = tow_model(nv, 0.0);
        for _ in 0..STATES {
            let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
            let expect = -model.load_drag_w * nu[1] / model.load_inertia;
            let (nd, _) = reduced(&model, &q, &nu, &inp);
            // Other thrusts and torques: the reduced θ̈ is bit-for-bit the same.
            let other: Vec<(f64, f64)> =
                inp.iter().map(|(f, t)| (5.0 * f + 0.1, -3.0 * t)).collect();
            let (nd2, _) = reduced(&model, &q, &nu, &other);
            assert_eq!(nd[1].to_bits(), nd2[1].to_bits(), "thrust leaked into θ̈");
            let er = (nd[1] - expect).abs() / expect.abs().max(f64::MIN_POSITIVE);
            assert!(er <= 4.0 * f64::EPSILON, "reduced θ̈ {} vs {expect}", nd[1]);
            worst_red = worst_red.max(er);
            let qd = model.qdot(&q, &nu);
            let dae = kkt_solve(&model, &q, &qd, &inp).expect("KKT matrix singular");
            // The DAE mixes the rows in its LU, so it is exact only to rounding of the larger terms.
            let scale = dae.qddot.amax();
            let ed = (dae.qddot[2] - expect).abs() / scale;
            assert!(ed <= 1e-12, "DAE θ̈ {} vs {expect}", dae.qddot[2]);
            worst_dae = worst_dae.max(ed);
        }
        // No drag, no yaw rate: θ̈ is exactly zero.
        let mut m0 = model.clone();
        m0.load_drag_w = 0.0;
        let (q, mut nu, inp) = sample_state_and_inputs(&m0, &mut rng);
        nu[1] = 0.0;
        let (nd, _) = reduced(&m0, &q, &nu, &inp);
        assert_eq!(nd[1], 0.0);
    }
    eprintln!("d = 0 heading: reduced rel {worst_red:.2e}, DAE rel (to max|q̈|) {worst_dae:.2e}");
}
