//! Pins the chart-level algebra of the constrained model (notes §5.1 items 1–2): the allowed
//! velocities B(q)ν satisfy every no-sway and cable constraint (A B = 0), `TowModel::qdot` is
//! exactly B ν, and P = B(BᵀGB)⁻¹BᵀG is a G-orthogonal (not oblique) projector onto D
//! (P² = P, Pᵀ G (I − P) = 0, A P = 0), with rank A = 1 + 2N and rank D = N + 2 (erratum E17).
//! Checked at 200 seeded random consistent states for each N = 1..4, d ∈ {0, 0.05} and hitch
//! h ∈ {0, −0.03, −0.06} m.

use crate::support::geometry::{sample_state, tow_model, tow_model_hitched};

use flotilla::geometry::chart::{
    complement_p, constraint_a, distribution_b, metric_g, projector_p,
};
use flotilla::geometry::TowModel;
use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const STATES: usize = 200;
const TOL: f64 = 1e-9;

/// Runs `check` at STATES random states for every N = 1..4, d ∈ {0, 0.05}; returns the worst value.
fn worst_over_states(
    seed: u64,
    check: impl Fn(&TowModel, &DVector<f64>, &DVector<f64>) -> f64,
) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: f64 = 0.0;
    for n in 1..=4 {
        for d in [0.0, 0.05] {
            for h in [0.0, -0.03, -0.06] {
                let model = tow_model_hitched(n, d, h);
                for _ in 0..STATES {
                    let (q, nu) = sample_state(&model, &mut rng);
                    let e = check(&model, &q, &nu);
                    assert!(
                        e.is_finite(),
                        "non-finite check value at N = {n}, d = {d}, h = {h}, q = {q}"
                    );
                    worst = worst.max(e);
                }
            }
        }
    }
    worst
}

#[test]
fn allowed_velocities_never_break_a_sway_or_cable_constraint() {
    let worst = worst_over_states(1, |m, q, _| {
        (constraint_a(m, q) * distribution_b(m, q)).amax()
    });
    eprintln!("max |A B| = {worst:.2e}");
    assert!(worst <= TOL, "max |A B| = {worst:.2e}");
}

#[test]
fn qdot_is_exactly_the_distribution_applied_to_nu() {
    let worst = worst_over_states(2, |m, q, nu| {
        (m.qdot(q, nu) - distribution_b(m, q) * nu).amax()
    });
    eprintln!("max |qdot − B ν| = {worst:.2e}");
    assert!(worst <= 1e-14, "max |qdot − B ν| = {worst:.2e}");
}

#[test]
fn projecting_twice_changes_nothing() {
    let worst = worst_over_states(3, |m, q, _| {
        let p = projector_p(m, q);
        (&p * &p - &p).amax() / p.amax()
    });
    eprintln!("max |P² − P|/|P| = {worst:.2e}");
    assert!(worst <= TOL, "max |P² − P|/|P| = {worst:.2e}");
}

#[test]
fn projection_is_g_orthogonal_not_oblique() {
    let worst = worst_over_states(4, |m, q, _| {
        let g = metric_g(m);
        let p = projector_p(m, q);
        let pc = complement_p(m, q);
        // Pᵀ G (I − P), scaled by the largest entry of G P.
        (p.transpose() * &g * pc).amax() / (&g * &p).amax()
    });
    eprintln!("max |Pᵀ G (I − P)|/|G P| = {worst:.2e}");
    assert!(worst <= TOL, "max |Pᵀ G (I − P)|/|G P| = {worst:.2e}");
}

#[test]
fn projected_vectors_satisfy_every_constraint() {
    let worst = worst_over_states(5, |m, q, _| {
        let p = projector_p(m, q);
        (constraint_a(m, q) * &p).amax() / p.amax()
    });
    eprintln!("max |A P|/|P| = {worst:.2e}");
    assert!(worst <= TOL, "max |A P|/|P| = {worst:.2e}");
}

#[test]
fn constraint_rows_are_independent_and_d_has_rank_n_plus_2() {
    // rank A = 1 + 2N and rank B = N + 2, so dim ker A = 3 + 3N − (1 + 2N) = N + 2 = rank B and,
    // with A B = 0, span B = ker A = D (E17: one shared load velocity, not N pair models).
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for n in 1..=4 {
        for (d, h) in [(0.0, 0.0), (0.05, 0.0), (0.05, -0.06)] {
            let model = tow_model_hitched(n, d, h);
            for _ in 0..STATES {
                let (q, _) = sample_state(&model, &mut rng);
                let sa = constraint_a(&model, &q).singular_values();
                let sb = distribution_b(&model, &q).singular_values();
                assert_eq!(sa.len(), 1 + 2 * n);
                assert_eq!(sb.len(), 2 + n);
                assert!(sa.min() > 1e-3 * sa.max(), "A rank-deficient: {sa}");
                assert!(sb.min() > 1e-3 * sb.max(), "B rank-deficient: {sb}");
            }
        }
    }
}

#[test]
fn metric_is_mass_and_inertia_in_chart_order() {
    let model = tow_model(2, 0.05);
    let g = metric_g(&model);
    let expect = [0.1, 0.1, 1e-4, 0.045, 0.045, 5.4e-5, 0.045, 0.045, 5.4e-5];
    for (k, e) in expect.iter().enumerate() {
        assert_eq!(g[(k, k)], *e);
    }
    assert_eq!(g.iter().filter(|x| **x != 0.0).count(), 9);
}
