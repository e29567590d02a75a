//! The paper's reduced model for the geometry tests: the paper tank's tow model and random
//! states on its constraint manifold (seeded ChaCha8 streams, so every test sees fixed samples).

use std::f64::consts::PI;

use flotilla::geometry::chart::consistent_configuration;
use flotilla::geometry::{TowModel, VehicleModel};
use nalgebra::{DMatrix, DVector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The paper tank's masses and drag with `n` vehicles on 0.3 m cables and tow offset `d`,
/// cables at the vehicles' no-sway points.
pub fn tow_model(n: usize, d: f64) -> TowModel {
    tow_model_hitched(n, d, 0.0)
}

/// [`tow_model`] with every cable hitched `h` along its vehicle's axis (< 0: at the stern).
pub fn tow_model_hitched(n: usize, d: f64, h: f64) -> TowModel {
    TowModel {
        load_mass: 0.1,
        load_inertia: 1e-4,
        load_drag_v: 0.03,
        load_drag_w: 2e-5,
        load_drag_vv: 0.0,
        load_drag_ww: 0.0,
        tow_offset: d,
        vehicles: vec![
            VehicleModel {
                mass: 0.045,
                inertia: 5.4e-5,
                drag_v: 0.02,
                drag_w: 1e-5,
                drag_vv: 0.0,
                drag_ww: 0.0,
                cable_length: 0.3,
                hitch: h,
            };
            n
        ],
    }
}

/// A random state on the constraint manifold with |b_i|/l_i ≥ 0.3, and a random ν.
pub fn sample_state(model: &TowModel, rng: &mut ChaCha8Rng) -> (DVector<f64>, DVector<f64>) {
    let load = (
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-PI..PI),
    );
    let psi: Vec<f64> = (0..model.n()).map(|_| rng.random_range(-PI..PI)).collect();
    let headings: Vec<f64> = psi
        .iter()
        .map(|&p| loop {
            let eps: f64 = rng.random_range(-PI..PI);
            if eps.cos().abs() >= 0.3 {
                break p + eps;
            }
        })
        .collect();
    let q = consistent_configuration(model, load, &psi, &headings);
    let mut nu = DVector::zeros(model.dim_nu());
    nu[0] = rng.random_range(-0.2..0.2);
    nu[1] = rng.random_range(-0.5..0.5);
    for i in 0..model.n() {
        nu[2 + i] = rng.random_range(-1.0..1.0);
    }
    (q, nu)
}

/// [`sample_state`] followed by random inputs (f_i ∈ [0.01, 0.05] N, |τ_i| ≤ 1e-3 N m), drawn
/// from the same stream in that order.
pub fn sample_state_and_inputs(
    model: &TowModel,
    rng: &mut ChaCha8Rng,
) -> (DVector<f64>, DVector<f64>, Vec<(f64, f64)>) {
    let (q, nu) = sample_state(model, rng);
    let inputs = (0..model.n())
        .map(|_| (rng.random_range(0.01..0.05), rng.random_range(-1e-3..1e-3)))
        .collect();
    (q, nu, inputs)
}

/// The norm of `x` in the metric `g`.
pub fn g_norm(g: &DMatrix<f64>, x: &DVector<f64>) -> f64 {
    (x.transpose() * g * x)[(0, 0)].sqrt()
}
