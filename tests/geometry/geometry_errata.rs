//! Pins the corrections of the paper's geometric model (errata E1–E20 of the model notes, §5.1
//! item 10): each test evaluates the paper's formula where it is testable, asserts that it FAILS
//! (by an O(1) margin, not by rounding), and asserts that the corrected formula used in
//! `geometry::chart` HOLDS. The pair tests use one vehicle with the cable at the load centre
//! (N = 1, d = 0) at 200 seeded random consistent states, as in the paper.

use crate::support::geometry::{g_norm, sample_state_and_inputs, tow_model};

use flotilla::geometry::chart::{
    christoffel_levi_civita, complement_p_rate, consistent_configuration, constraint_a,
    distribution_b, force_covector, frame_to_chart, lie_bracket, metric_g, metric_g_inv,
    pair_connection, pair_force_covector, pair_frames, pair_projection, pair_projection_eform,
    pair_r, pair_required_force, pair_sigma, pair_terms, pair_x1, paper_christoffel,
    paper_frame_to_chart, paper_oblique_projector, paper_projection_eform,
    paper_projection_euclidean, paper_r, paper_sigma_euclidean, paper_x1, projected_force,
    projector_p, PairForce,
};
use flotilla::geometry::kkt::{constraint_a_dot_qdot, kkt_solve};
use flotilla::geometry::TowModel;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const STATES: usize = 200;

fn pair_model() -> TowModel {
    tow_model(1, 0.0)
}

/// A pair force including the paper's virtual load inputs.
fn sample_pair_force(rng: &mut ChaCha8Rng) -> PairForce {
    PairForce {
        f: rng.random_range(-0.05..0.05),
        tau: rng.random_range(-1e-3..1e-3),
        f_i: rng.random_range(0.01..0.05),
        tau_i: rng.random_range(-1e-3..1e-3),
    }
}

/// For each of STATES pair states: (model, q, ν, inputs, pair force).
fn for_pair_states(
    seed: u64,
    mut f: impl FnMut(&TowModel, &DVector<f64>, &DVector<f64>, &[(f64, f64)], &PairForce),
) {
    let model = pair_model();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..STATES {
        let (q, nu, inp) = sample_state_and_inputs(&model, &mut rng);
        let pf = sample_pair_force(&mut rng);
        f(&model, &q, &nu, &inp, &pf);
    }
}

// E1 ---------------------------------------------------------------------------------------

#[test]
fn e1_paper_x1_makes_load_and_vehicle_sway() {
    let (mut worst_fix, mut min_bad) = (0.0f64, f64::INFINITY);
    for_pair_states(101, |m, q, _, _, _| {
        let a = constraint_a(m, q);
        let t = pair_terms(q);
        let s = (q[2] - q[5]).sin();
        let xp = paper_x1(q);
        let lam = (a.row(0) * &xp)[0];
        let lam_i = (a.row(1) * &xp)[0];
        // Λ(X_paper) = (h sin(θ − θ_i), −h_i sin(θ − θ_i)), while it does satisfy dC.
        assert!((lam - t.h * s).abs() <= 1e-12 && (lam_i + t.h_i * s).abs() <= 1e-12);
        assert!((a.row(2) * &xp)[0].abs() <= 1e-12);
        if s.abs() > 0.1 {
            min_bad = min_bad.min(lam.abs().max(lam_i.abs()) / xp.norm());
        }
        // Corrected X1 = h_i e1 + h e3 satisfies all three constraints and equals h_i X_v.
        let x1 = pair_x1(q);
        worst_fix = worst_fix.max((&a * &x1).amax() / x1.norm());
        let xv = distribution_b(m, q).column(0).into_owned();
        worst_fix = worst_fix.max((&x1 - xv * t.h_i).amax() / x1.norm());
    });
    eprintln!("E1: corrected X1 residual {worst_fix:.2e}; paper X1 min |Λ(X)|/|X| {min_bad:.2e} (|sin Δθ| > 0.1)");
    assert!(worst_fix <= 1e-12);
    assert!(min_bad >= 0.03);
}

// E2 ---------------------------------------------------------------------------------------

#[test]
fn e2_paper_r_has_the_wrong_determinant() {
    let (mut worst_fix, mut far) = (0.0f64, 0usize);
    for_pair_states(102, |_, q, _, _, _| {
        let t = pair_terms(q);
        let det = pair_r(q).determinant();
        let det_paper = paper_r(q).determinant();
        worst_fix = worst_fix.max((det - t.h).abs() / 0.3);
        assert!((det_paper - t.h_i * (q[2] - q[5]).cos()).abs() <= 1e-12);
        if (det_paper - t.h).abs() > 0.03 {
            far += 1;
        }
    });
    eprintln!(
        "E2: |det R − h|/l ≤ {worst_fix:.2e}; |det R_paper − h| > 0.1 l in {far}/{STATES} states"
    );
    assert!(worst_fix <= 1e-12);
    assert!(far >= STATES * 8 / 10);
    // The corrected frame degenerates at h = 0 (X4 = e1 ∥ X1) although D itself keeps rank 3.
    let m = pair_model();
    let q = consistent_configuration(
        &m,
        (0.0, 0.0, 0.3),
        &[0.3 + PI / 2.0],
        &[0.3 + PI / 2.0 - 0.4],
    );
    assert!(pair_terms(&q).h.abs() < 1e-15);
    assert!(pair_r(&q).determinant().abs() < 1e-15);
    let sb = distribution_b(&m, &q).singular_values();
    assert!(sb.min() > 1e-3 * sb.max());
}

// E3 ---------------------------------------------------------------------------------------

#[test]
fn e3_paper_change_of_basis_does_not_kill_x1() {
    let mut px_c = DMatrix::zeros(6, 6);
    for a in 3..6 {
        px_c[(a, a)] = 1.0;
    }
    let (mut worst_fix, mut min_bad) = (0.0f64, f64::INFINITY);
    for_pair_states(103, |_, q, _, _, _| {
        let r = pair_r(q);
        let x1 = pair_x1(q);
        let e = pair_frames(q);
        let good = frame_to_chart(&r, &px_c);
        let bad = paper_frame_to_chart(&r, &px_c);
        // [P']_X = diag(0,0,0,1,1,1) must give P'(X1) = 0 and P'(X4) = X4 = e1.
        worst_fix = worst_fix.max((&good * &x1).norm() / x1.norm());
        worst_fix = worst_fix.max((&good * &e[0] - &e[0]).norm());
        min_bad = min_bad.min((&bad * &x1).norm() / x1.norm());
    });
    eprintln!(
        "E3: Rᵀ[P']R⁻ᵀ residual {worst_fix:.2e}; paper R⁻¹[P']R: min |P'(X1)|/|X1| {min_bad:.2e}"
    );
    assert!(worst_fix <= 1e-9);
    assert!(min_bad >= 1e-2);
}

// E4 ---------------------------------------------------------------------------------------

#[test]
fn e4_paper_oblique_projector_discards_the_load_force() {
    let (mut worst_fix, mut min_bad_orth, mut min_lost) = (0.0f64, f64::INFINITY, f64::INFINITY);
    for_pair_states(104, |m, q, _, _, pf| {
        let g = metric_g(m);
        let po = paper_oblique_projector(q);
        let pg = projector_p(m, q);
        let t = pair_terms(q);
        // The paper's P is a projector onto D ...
        worst_fix = worst_fix.max((&po * &po - &po).amax() / po.amax());
        worst_fix = worst_fix.max((constraint_a(m, q) * &po).amax() / po.amax());
        // ... applied to F's components it gives (f_i/h) X1 + τ X2 + τ_i X3: f is thrown away.
        let w = pair_force_covector(q, pf);
        let e = pair_frames(q);
        let expect = pair_x1(q) * (pf.f_i / t.h) + &e[1] * pf.tau + &e[3] * pf.tau_i;
        worst_fix = worst_fix.max((&po * &w - &expect).norm() / expect.norm());
        // ... but it is not G-orthogonal,
        let oblique =
            (po.transpose() * &g * (DMatrix::identity(6, 6) - &po)).amax() / (&g * &po).amax();
        min_bad_orth = min_bad_orth.min(oblique);
        // and it drops a pure load force, which P_G keeps (σ = h_i f/μ).
        let load_only = PairForce {
            f: pf.f,
            ..Default::default()
        };
        let y = metric_g_inv(m) * pair_force_covector(q, &load_only);
        let kept = g_norm(&g, &(&pg * &y));
        min_lost = min_lost.min((g_norm(&g, &(&pg * &y - &po * &y))) / kept);
        assert!((&po * &y).norm() <= 1e-12 * y.norm().max(1.0));
    });
    eprintln!("E4: oblique-P identities {worst_fix:.2e}; min |Pᵀ G (I − P)| {min_bad_orth:.2e}; load force lost: min rel {min_lost:.2}");
    assert!(worst_fix <= 1e-9);
    assert!(min_bad_orth >= 1e-3);
    assert!(min_lost >= 0.999);
}

// E5 ---------------------------------------------------------------------------------------

#[test]
fn e5_paper_euclidean_projection_is_wrong_at_physical_masses() {
    let (mut worst_fix, mut min_bad, mut min_ratio) = (0.0f64, f64::INFINITY, f64::INFINITY);
    for_pair_states(105, |m, q, _, _, pf| {
        let g = metric_g(m);
        let y = metric_g_inv(m) * pair_force_covector(q, pf);
        let pg = projector_p(m, q) * &y;
        let fix = pair_projection(m, q, pf);
        worst_fix = worst_fix.max(g_norm(&g, &(&fix - &pg)) / g_norm(&g, &pg));
        let bad = paper_projection_euclidean(q, pf);
        min_bad = min_bad.min(g_norm(&g, &(&bad - &pg)) / g_norm(&g, &pg));
        // Even without torques, σ_E and σ differ by the factor (h² + h_i²)/(M h_i² + m_i h²) ≥ 10.
        min_ratio = min_ratio.min(pair_sigma(m, q, pf) / paper_sigma_euclidean(q, pf));
    });
    eprintln!("E5: corrected P(Y) vs P_G G⁻¹F {worst_fix:.2e}; paper's: min rel diff {min_bad:.2e}; min σ/σ_E {min_ratio:.1}");
    assert!(worst_fix <= 1e-12);
    assert!(min_bad >= 0.5);
    assert!(min_ratio >= 5.0);
    // With unit masses and inertias the paper's formula is the G-projection (why it looked right).
    let mut unit = pair_model();
    unit.load_mass = 1.0;
    unit.load_inertia = 1.0;
    unit.vehicles[0].mass = 1.0;
    unit.vehicles[0].inertia = 1.0;
    let mut rng = ChaCha8Rng::seed_from_u64(1050);
    for _ in 0..STATES {
        let (q, _, _) = sample_state_and_inputs(&unit, &mut rng);
        let pf = sample_pair_force(&mut rng);
        let pg = projector_p(&unit, &q) * pair_force_covector(&q, &pf);
        assert!((paper_projection_euclidean(&q, &pf) - &pg).norm() <= 1e-12 * pg.norm());
    }
}

// E6 ---------------------------------------------------------------------------------------

#[test]
fn e6_paper_eform_violates_the_cable_constraint() {
    let (mut worst_fix, mut min_bad) = (0.0f64, f64::INFINITY);
    for_pair_states(106, |m, q, _, _, pf| {
        let a = constraint_a(m, q);
        let t = pair_terms(q);
        let e = pair_frames(q);
        let c = pair_projection_eform(m, q, pf);
        let fix = &e[0] * c[0] + &e[1] * c[1] + &e[2] * c[2] + &e[3] * c[3];
        worst_fix = worst_fix.max((&fix - pair_projection(m, q, pf)).norm() / fix.norm());
        worst_fix = worst_fix.max((&a * &fix).amax() / (0.3 * fix.norm()));
        let bad = paper_projection_eform(q, pf);
        let dc = (a.row(2) * &bad)[0];
        // dC/2(paper e-form) = σ_E (h − h_i): the two frame components should be h_i σ and h σ.
        assert!((dc - paper_sigma_euclidean(q, pf) * (t.h - t.h_i)).abs() <= 1e-12 * bad.norm());
        let xy = (bad[0].powi(2) + bad[1].powi(2) + bad[3].powi(2) + bad[4].powi(2)).sqrt();
        if (t.h - t.h_i).abs() > 0.03 {
            min_bad = min_bad.min(dc.abs() / (0.3 * xy));
        }
    });
    eprintln!("E6: corrected e-form residual {worst_fix:.2e}; paper's min |dC/2|/(l|v|) {min_bad:.2e} (|h − h_i| > 0.03)");
    assert!(worst_fix <= 1e-12);
    assert!(min_bad >= 0.01);
}

// E7 ---------------------------------------------------------------------------------------

#[test]
fn e7_force_covector_carries_no_inverse_mass_and_p_of_y_is_not_the_constraint_force() {
    let mut heavy = pair_model();
    heavy.load_mass *= 7.0;
    heavy.vehicles[0].mass *= 3.0;
    heavy.vehicles[0].inertia *= 5.0;
    for_pair_states(107, |m, q, nu, inp, pf| {
        let qd = m.qdot(q, nu);
        // No drag: F(e3) = f_i and F(∂θ_i) = τ_i whatever the masses.
        let mut nodrag = m.clone();
        nodrag.vehicles[0].drag_v = 0.0;
        nodrag.vehicles[0].drag_w = 0.0;
        let mut nodrag_heavy = heavy.clone();
        nodrag_heavy.vehicles[0].drag_v = 0.0;
        nodrag_heavy.vehicles[0].drag_w = 0.0;
        let f1 = force_covector(&nodrag, q, &qd, inp);
        let f2 = force_covector(&nodrag_heavy, q, &qd, inp);
        let e = pair_frames(q);
        assert!((f1.dot(&e[2]) - inp[0].0).abs() <= 1e-15 && f1[5] == inp[0].1);
        assert!((&f1 - &f2).amax() == 0.0);
        // Y = G♯F = (f/M) e1 + (τ/J) e2 + (f_i/m_i) e3 + (τ_i/J_i) e4.
        let y = metric_g_inv(m) * pair_force_covector(q, pf);
        let expect = &e[0] * (pf.f / m.load_mass)
            + &e[1] * (pf.tau / m.load_inertia)
            + &e[2] * (pf.f_i / m.vehicles[0].mass)
            + &e[3] * (pf.tau_i / m.vehicles[0].inertia);
        assert!((&y - &expect).norm() <= 1e-12 * expect.norm());
        // The constraint force G q̈ − F annihilates D; G P(Y) does not (it is the working part of F).
        let dae = kkt_solve(m, q, &qd, inp).unwrap();
        let g = metric_g(m);
        let b = distribution_b(m, q);
        let f = force_covector(m, q, &qd, inp);
        let cf = &g * &dae.qddot - &f;
        assert!((b.transpose() * &cf).amax() <= 1e-12 * (b.transpose().abs() * f.abs()).amax());
        let gpy = &g * projected_force(m, q, &qd, inp);
        assert!(
            (b.transpose() * &gpy - b.transpose() * &f).amax()
                <= 1e-12 * (b.transpose().abs() * f.abs()).amax()
        );
        assert!((&gpy - &cf).norm() >= 0.1 * f.norm());
    });
}

// E8 ---------------------------------------------------------------------------------------

fn polar_metric(x: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, x[0] * x[0]]))
}

#[test]
fn e8_paper_christoffel_formula_fails_on_the_polar_metric() {
    let mut worst = 0.0f64;
    for r in [0.5, 1.0, 2.0, 3.7] {
        let x = DVector::from_vec(vec![r, 0.4]);
        let good = christoffel_levi_civita(&polar_metric, &x);
        let bad = paper_christoffel(&polar_metric, &x);
        // (r, φ) = (0, 1): Γ^r_φφ = −r, Γ^φ_rφ = Γ^φ_φr = 1/r, all others 0.
        let expect_r = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, -r]);
        let expect_phi = DMatrix::from_row_slice(2, 2, &[0.0, 1.0 / r, 1.0 / r, 0.0]);
        worst = worst
            .max((&good[0] - &expect_r).amax())
            .max((&good[1] - &expect_phi).amax());
        assert!(
            (bad[0][(1, 1)] - 2.0 * r).abs() <= 1e-6,
            "paper Γ^r_φφ = {}",
            bad[0][(1, 1)]
        );
        assert!(
            (bad[1][(0, 1)] - 2.0 / r).abs() <= 1e-6,
            "paper Γ^φ_rφ = {}",
            bad[1][(0, 1)]
        );
        // A straight line x = 1, y = t in polar form: r = √(1+t²), φ = atan t.
        let t = r - 1.0;
        let rr = (1.0 + t * t).sqrt();
        let xt = DVector::from_vec(vec![rr, t.atan()]);
        let vel = [t / rr, 1.0 / (rr * rr)];
        let acc = [1.0 / rr.powi(3), -2.0 * t / rr.powi(4)];
        let residual = |gam: &[DMatrix<f64>]| {
            (0..2)
                .map(|k| {
                    (acc[k]
                        + (0..2)
                            .map(|i| {
                                (0..2)
                                    .map(|j| gam[k][(i, j)] * vel[i] * vel[j])
                                    .sum::<f64>()
                            })
                            .sum::<f64>())
                    .abs()
                })
                .fold(0.0, f64::max)
        };
        let g_line = christoffel_levi_civita(&polar_metric, &xt);
        let p_line = paper_christoffel(&polar_metric, &xt);
        assert!(
            residual(&g_line) <= 1e-8,
            "straight line is not a Levi-Civita geodesic?"
        );
        assert!(
            residual(&p_line) >= 0.05,
            "paper's geodesic equation accepts a straight line"
        );
    }
    eprintln!("E8: Levi-Civita polar Γ error {worst:.2e}");
    assert!(worst <= 1e-8);
}

// E9 / E14 ---------------------------------------------------------------------------------

#[test]
fn e9_e14_frames_are_anholonomic_so_frame_connection_coefficients_do_not_vanish() {
    let mut worst = 0.0f64;
    for_pair_states(109, |m, q, _, _, _| {
        // [e2, e1] = ∇^G_{e2} e1 = ∂_θ e1 = −e5 (Γ⁵₂₁ = −1 in the e-frame although G is constant).
        let e1 = |q: &DVector<f64>| pair_frames(q)[0].clone();
        let e2 = |q: &DVector<f64>| pair_frames(q)[1].clone();
        let br = lie_bracket(&e2, &e1, q);
        worst = worst.max((&br + &pair_frames(q)[4]).amax());
        // Neither Δ nor D is involutive: [e2, e1] breaks the load's no-sway constraint, and so
        // does [∂_θ, X_v] (the constraints are nonholonomic).
        let a = constraint_a(m, q);
        assert!(((a.row(0) * &br)[0] + 1.0).abs() <= 1e-9);
        let xv = |q: &DVector<f64>| distribution_b(m, q).column(0).into_owned();
        let bv = lie_bracket(&e2, &xv, q);
        assert!((a.row(0) * &bv)[0].abs() >= 0.5);
    });
    eprintln!("E9: |[e2, e1] + e5| {worst:.2e}");
    assert!(worst <= 1e-9);
}

#[test]
fn e9_pair_poincare_form_with_frame_coefficients_reproduces_reduced_dynamics() {
    // ṡ + Γ^s_ss s² + Γ^s_(sω) s ω + Γ^s_(sω_i) s ω_i = σ (with drag folded into f, f_i), and
    // v = h_i s, so ṡ = (v̇ − ḣ_i s)/h_i from `reduced_dynamics`. The forcing is P(Y), not 0.
    let (mut worst, mut min_gamma) = (0.0f64, f64::INFINITY);
    for_pair_states(1090, |m, q, nu, inp, _| {
        let t = pair_terms(q);
        let veh = m.vehicles[0];
        let (v, w, wi) = (nu[0], nu[1], nu[2]);
        let s = v / t.h_i;
        let vi = t.h * s;
        let pf = PairForce {
            f: -m.load_drag_v * v,
            tau: -m.load_drag_w * w,
            f_i: inp[0].0 - veh.drag_v * vi,
            tau_i: inp[0].1 - veh.drag_w * wi,
        };
        let gam = pair_connection(m, q);
        let s_dot = pair_sigma(m, q, &pf)
            - gam.gamma_ss * s * s
            - gam.gamma_sw * s * w
            - gam.gamma_swi * s * wi;
        let mut nd = DVector::zeros(3);
        let mut tens = [0.0];
        m.reduced_dynamics(q, nu, inp, &mut nd, &mut tens);
        let hi_dot = s * (t.c * t.h_i - t.h) + t.k_i * wi;
        let s_dot_red = (nd[0] - hi_dot * s) / t.h_i;
        worst = worst.max((s_dot - s_dot_red).abs() / s_dot_red.abs().max(1e-3));
        assert!((nd[1] - pf.tau / m.load_inertia).abs() <= 1e-12 * nd[1].abs().max(1.0));
        assert!((nd[2] - pf.tau_i / veh.inertia).abs() <= 1e-12 * nd[2].abs().max(1.0));
        min_gamma = min_gamma.min(
            gam.gamma_ss
                .abs()
                .max(gam.gamma_sw.abs())
                .max(gam.gamma_swi.abs()),
        );
    });
    eprintln!("E9: Poincaré ṡ vs reduced, rel {worst:.2e}; min max|Γ^s| {min_gamma:.2e}");
    assert!(worst <= 1e-9);
    assert!(min_gamma >= 1e-3);
}

// E10 --------------------------------------------------------------------------------------

#[test]
fn e10_transposed_complement_components_break_the_lewis_form() {
    let (mut worst_fix, mut min_bad) = (0.0f64, f64::INFINITY);
    let mut rng = ChaCha8Rng::seed_from_u64(110);
    for n in 1..=2 {
        let m = tow_model(n, 0.05);
        let g = metric_g(&m);
        for _ in 0..STATES / 2 {
            let (q, nu, inp) = sample_state_and_inputs(&m, &mut rng);
            let qd = m.qdot(&q, &nu);
            let dae = kkt_solve(&m, &q, &qd, &inp).unwrap();
            let rate = complement_p_rate(&m, &q, &qd);
            let pf = projected_force(&m, &q, &qd, &inp);
            let good = &pf - &rate * &qd;
            let bad = &pf - rate.transpose() * &qd;
            let scale = g_norm(&g, &dae.qddot);
            worst_fix = worst_fix.max(g_norm(&g, &(&good - &dae.qddot)) / scale);
            // The centripetal part Ṗ'q̇ must be large enough for the test to mean something.
            if g_norm(&g, &(&rate * &qd)) > 0.1 * scale {
                min_bad = min_bad.min(g_norm(&g, &(&bad - &dae.qddot)) / scale);
            }
        }
    }
    eprintln!("E10: Lewis with P'^j_i = dq^j(P'∂_i) rel {worst_fix:.2e}; transposed: min rel {min_bad:.2e}");
    assert!(worst_fix <= 1e-7);
    assert!(min_bad >= 1e-2);
}

// E11 --------------------------------------------------------------------------------------

#[test]
fn e11_constrained_acceleration_is_not_in_d_so_the_paper_system_is_overdetermined() {
    // Correct: P(q̈) = P(Y) with q̇ ∈ D. The paper's ∇^G_v v = P(Y) forces q̈ = P(Y) ∈ D, so
    // A q̈ = 0; but a curve in D has A q̈ = −Ȧq̇, and the cable rows give Ȧq̇ = |ṙ_i|² + d θ̇² a_i,
    // so the paper's q̈ bends every moving cable: d²(C_i/2)/dt² = Ȧ_i q̇ ≠ 0.
    let (mut worst_fix, mut min_bad) = (0.0f64, f64::INFINITY);
    let mut rng = ChaCha8Rng::seed_from_u64(111);
    for n in 1..=3 {
        for d in [0.0, 0.05] {
            let m = tow_model(n, d);
            let g = metric_g(&m);
            for _ in 0..STATES / 4 {
                let (q, nu, inp) = sample_state_and_inputs(&m, &mut rng);
                let qd = m.qdot(&q, &nu);
                let dae = kkt_solve(&m, &q, &qd, &inp).unwrap();
                let a = constraint_a(&m, &q);
                let adq = constraint_a_dot_qdot(&m, &q, &qd);
                let py = projected_force(&m, &q, &qd, &inp);
                let scale = g_norm(&g, &dae.qddot);
                worst_fix =
                    worst_fix.max(g_norm(&g, &(projector_p(&m, &q) * &dae.qddot - &py)) / scale);
                worst_fix = worst_fix
                    .max((&a * &dae.qddot + &adq).amax() / (a.abs() * dae.qddot.abs()).amax());
                let paper_c2 = (&a * &py + &adq).rows(1 + n, n).into_owned();
                for i in 0..n {
                    let t = m.cable_terms(&q, &nu, i);
                    let rdot = t.v_i * flotilla::geometry::u(q[5 + 3 * i])
                        - nu[0] * flotilla::geometry::u(q[2])
                        - d * nu[1] * flotilla::geometry::n(q[2]);
                    let expect = rdot.norm_squared() + d * nu[1] * nu[1] * t.a;
                    assert!((paper_c2[i] - expect).abs() <= 1e-9 * expect.abs().max(1e-6));
                    if rdot.norm() > 0.1 {
                        min_bad = min_bad.min(paper_c2[i].abs());
                    }
                }
            }
        }
    }
    eprintln!("E11: correct system residual {worst_fix:.2e}; paper's q̈ = P(Y): min |d²(C_i/2)/dt²| {min_bad:.2e} m²/s² (|ṙ_i| > 0.1 m/s)");
    assert!(worst_fix <= 1e-9);
    assert!(min_bad >= 5e-3);
}

// E12 --------------------------------------------------------------------------------------

#[test]
fn e12_d_lies_inside_the_unicycle_distribution_not_the_reverse() {
    let mut rng = ChaCha8Rng::seed_from_u64(112);
    for n in 1..=4 {
        let m = tow_model(n, 0.05);
        for _ in 0..STATES / 4 {
            let (q, _, _) = sample_state_and_inputs(&m, &mut rng);
            let a = constraint_a(&m, &q);
            let b = distribution_b(&m, &q);
            // Λ (the first 1 + N rows) annihilates D: D ⊂ Δ = ker Λ, rank N + 2 < 2N + 2.
            assert!((a.rows(0, 1 + n) * &b).amax() <= 1e-12);
            // But the cable rows do not annihilate Δ: the vehicle surge e3-direction breaks dC.
            let k = 3;
            let mut e3 = DVector::zeros(m.dim_q());
            e3[k] = q[k + 2].cos();
            e3[k + 1] = q[k + 2].sin();
            assert!((a.row(1 + n) * &e3)[0].abs() >= 0.3 * 0.3 - 1e-12);
        }
    }
}

// E13 --------------------------------------------------------------------------------------

#[test]
fn e13_rank_drops_where_both_headings_cross_the_cable() {
    let m = pair_model();
    // Cable along n(θ) and vehicle heading θ: h = h_i = 0.
    let q = consistent_configuration(&m, (0.2, -0.1, 0.3), &[0.3 + PI / 2.0], &[0.3]);
    let t = pair_terms(&q);
    assert!(t.h.abs() < 1e-15 && t.h_i.abs() < 1e-15);
    assert!(pair_x1(&q).norm() < 1e-15);
    let sa = constraint_a(&m, &q).singular_values();
    let rank = sa.iter().filter(|s| **s > 1e-12 * sa.max()).count();
    assert_eq!(rank, 2, "singular values {sa}");
    // Away from that set the rank is 3.
    let q2 = consistent_configuration(&m, (0.2, -0.1, 0.3), &[0.3 + PI / 2.0], &[0.5]);
    let sa2 = constraint_a(&m, &q2).singular_values();
    assert!(sa2.min() > 1e-3 * sa2.max());
}

// E17 --------------------------------------------------------------------------------------

#[test]
fn e17_independent_pair_models_double_count_the_load() {
    let mut rng = ChaCha8Rng::seed_from_u64(117);
    let m = tow_model(2, 0.0);
    let mut min_bad = f64::INFINITY;
    for _ in 0..STATES {
        let (q, nu, inp) = sample_state_and_inputs(&m, &mut rng);
        let mut nd = DVector::zeros(4);
        let mut tens = [0.0; 2];
        m.reduced_dynamics(&q, &nu, &inp, &mut nd, &mut tens);
        // The paper's decomposition: pair i = full load + vehicle i alone.
        let worst_pair = (0..2)
            .map(|i| {
                let pm = tow_model(1, 0.0);
                let pq = DVector::from_vec(vec![
                    q[0],
                    q[1],
                    q[2],
                    q[3 + 3 * i],
                    q[4 + 3 * i],
                    q[5 + 3 * i],
                ]);
                let pnu = DVector::from_vec(vec![nu[0], nu[1], nu[2 + i]]);
                let mut pnd = DVector::zeros(3);
                let mut pt = [0.0];
                pm.reduced_dynamics(&pq, &pnu, &inp[i..=i], &mut pnd, &mut pt);
                (pnd[0] - nd[0]).abs() / nd[0].abs().max(1e-3)
            })
            .fold(0.0, f64::max);
        min_bad = min_bad.min(worst_pair);
    }
    eprintln!("E17: pair models vs the shared-load model: min over states of the worst pair's rel v̇ error {min_bad:.2e}");
    assert!(min_bad >= 0.01);
}

// E18 --------------------------------------------------------------------------------------

#[test]
fn e18_offset_attach_point_is_what_gives_the_cables_a_yaw_moment() {
    // Companion of geometry_kkt::load_heading_ignores_vehicle_thrust_without_offset.
    let mut rng = ChaCha8Rng::seed_from_u64(118);
    let m = tow_model(2, 0.05);
    let mut moved = 0;
    for _ in 0..STATES {
        let (q, nu, inp) = sample_state_and_inputs(&m, &mut rng);
        let other: Vec<(f64, f64)> = inp.iter().map(|(f, t)| (2.0 * f, *t)).collect();
        let (mut a, mut b) = (DVector::zeros(4), DVector::zeros(4));
        let mut tens = [0.0; 2];
        m.reduced_dynamics(&q, &nu, &inp, &mut a, &mut tens);
        m.reduced_dynamics(&q, &nu, &other, &mut b, &mut tens);
        if (a[1] - b[1]).abs() > 1e-3 * a[1].abs().max(b[1].abs()) {
            moved += 1;
        }
    }
    assert!(
        moved >= STATES * 9 / 10,
        "thrust changed θ̈ in only {moved} of {STATES} states"
    );
}

// E19 --------------------------------------------------------------------------------------

#[test]
fn e19_pair_force_law_realises_the_requested_s_rate() {
    let mut worst = 0.0f64;
    for_pair_states(119, |m, q, nu, inp, _| {
        let t = pair_terms(q);
        let veh = m.vehicles[0];
        let (v, w, wi) = (nu[0], nu[1], nu[2]);
        let s = v / t.h_i;
        let s_dot_d = 0.3 * s - 0.05;
        let net = pair_required_force(m, q, s, w, wi, s_dot_d, -m.load_drag_v * v);
        let thrust = net + veh.drag_v * t.h * s;
        let mut nd = DVector::zeros(3);
        let mut tens = [0.0];
        m.reduced_dynamics(q, nu, &[(thrust, inp[0].1)], &mut nd, &mut tens);
        let hi_dot = s * (t.c * t.h_i - t.h) + t.k_i * wi;
        let s_dot = (nd[0] - hi_dot * s) / t.h_i;
        worst = worst.max((s_dot - s_dot_d).abs() / s_dot_d.abs().max(1e-2));
    });
    eprintln!("E19: ṡ with the required f_i vs ṡ_d, rel {worst:.2e}");
    assert!(worst <= 1e-9);
}

// E20 --------------------------------------------------------------------------------------

#[test]
fn e20_tangent_reference_has_mild_curvature_in_the_tank() {
    let k = 2.0 / PI;
    let (mut hmin, mut hmax, mut kmax) = (f64::INFINITY, 0.0f64, 0.0f64);
    for j in 0..=30000 {
        let x = -1.5 + 3.0 * j as f64 / 30000.0;
        let sec2 = 1.0 / (k * x).cos().powi(2);
        let y1 = k * sec2;
        let y2 = 2.0 * k * k * sec2 * (k * x).tan();
        let heading = y1.atan().to_degrees();
        hmin = hmin.min(heading);
        hmax = hmax.max(heading);
        kmax = kmax.max(y2.abs() / (1.0 + y1 * y1).powf(1.5));
    }
    eprintln!("E20: heading {hmin:.1}°…{hmax:.1}°, max curvature {kmax:.3} 1/m");
    assert!((hmin - 32.5).abs() < 0.05 && (hmax - 62.3).abs() < 0.05);
    assert!((kmax - 0.384).abs() < 1e-3 && 1.0 / kmax > 2.6);
}
