//! The chart-level objects of the constrained tow model, named after the paper's: the metric
//! G (𝕄), the constraint codistribution A(q) (no-sway rows Λ and cable rows dC_i/2), the
//! constrained distribution D = span B(q), the G-orthogonal projector P onto D and its
//! complement P', the force covector F, and the Lewis (constrained-connection) form of the
//! equations of motion, q̈ = P G⁻¹F − Ṗ'q̇. Also the keel (sway) reactions, and, for the single
//! pair of the paper (N = 1, d = 0), the adapted frames, the corrected X1, R and projection of
//! the applied force, the connection coefficients of ∇^D, and the paper's erroneous versions of
//! these (prefixed `paper_`), kept only so that tests can show they fail.
//!
//! This module is an oracle: it builds dense matrices and differentiates numerically, so it is
//! slow. The simulator integrates `TowModel::reduced_dynamics` instead; the tests check that the
//! two agree. Chart order of q and of every row/column here: (x, y, θ, x_1, y_1, θ_1, …).

use super::{n as normal, u, Inputs, TowModel};
use nalgebra::{DMatrix, DVector, Vector2};

/// Finite-difference step (chart units: m or rad) for Ṗ' and the other numerical derivatives.
pub const FD_STEP: f64 = 1e-6;

/// The kinetic-energy metric G = diag(M, M, J, m_1, m_1, J_1, …), constant in the chart.
pub fn metric_g(model: &TowModel) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(model.dim_q(), model.dim_q());
    g[(0, 0)] = model.load_mass;
    g[(1, 1)] = model.load_mass;
    g[(2, 2)] = model.load_inertia;
    for (i, veh) in model.vehicles.iter().enumerate() {
        let k = 3 + 3 * i;
        g[(k, k)] = veh.mass;
        g[(k + 1, k + 1)] = veh.mass;
        g[(k + 2, k + 2)] = veh.inertia;
    }
    g
}

/// G⁻¹ (the musical map ♯ in the chart).
pub fn metric_g_inv(model: &TowModel) -> DMatrix<f64> {
    DMatrix::from_diagonal(&metric_g(model).diagonal().map(|x| 1.0 / x))
}

/// The constraint codistribution A(q), (1 + 2N) × (3 + 3N), with D = ker A. Row order:
/// * row 0: load no-sway, sinθ dx − cosθ dy (= −n·dp);
/// * rows 1..=N: vehicle i no-sway, sinθ_i dx_i − cosθ_i dy_i;
/// * rows N+1..=2N: cable i, dC_i/2 = d(½|r_i|²) = −r_i·dp − d (r_i·n) dθ + r_i·dp_i
///   + h_i (r_i·n_i) dθ_i, with r_i = p_i + h_i u_i − p_a and p_a = p + d u(θ).
pub fn constraint_a(model: &TowModel, q: &DVector<f64>) -> DMatrix<f64> {
    let nv = model.n();
    let mut a = DMatrix::zeros(1 + 2 * nv, model.dim_q());
    let th = q[2];
    a[(0, 0)] = th.sin();
    a[(0, 1)] = -th.cos();
    let pa = model.attach_point(q);
    let nn = normal(th);
    for i in 0..nv {
        let k = 3 + 3 * i;
        let (_, thi) = TowModel::vehicle_pose(q, i);
        a[(1 + i, k)] = thi.sin();
        a[(1 + i, k + 1)] = -thi.cos();
        let r = model.hitch_point(q, i) - pa;
        let row = 1 + nv + i;
        a[(row, 0)] = -r.x;
        a[(row, 1)] = -r.y;
        a[(row, 2)] = -model.tow_offset * r.dot(&nn);
        a[(row, k)] = r.x;
        a[(row, k + 1)] = r.y;
        a[(row, k + 2)] = model.vehicles[i].hitch * r.dot(&normal(thi));
    }
    a
}

/// The constrained distribution as a (3 + 3N) × (N + 2) matrix B(q) whose columns are
/// X_v = u·∂_p + Σ β_i u_i·∂_{p_i}, X_ω = ∂_θ + Σ γ_i u_i·∂_{p_i}, and X_i = ∂_{θ_i} + η_i u_i·∂_{p_i}
/// (β_i = a_i/b_i, γ_i = d c_i/b_i, η_i = −h_i e_i/b_i), so that `TowModel::qdot(q, ν) = B(q) ν`.
pub fn distribution_b(model: &TowModel, q: &DVector<f64>) -> DMatrix<f64> {
    let nv = model.n();
    let mut b = DMatrix::zeros(model.dim_q(), 2 + nv);
    let th = q[2];
    b[(0, 0)] = th.cos();
    b[(1, 0)] = th.sin();
    b[(2, 1)] = 1.0;
    let zero_nu = DVector::zeros(model.dim_nu());
    for i in 0..nv {
        let k = 3 + 3 * i;
        let t = model.cable_terms(q, &zero_nu, i);
        let ui = u(q[k + 2]);
        b[(k, 0)] = t.beta * ui.x;
        b[(k + 1, 0)] = t.beta * ui.y;
        b[(k, 1)] = t.gamma * ui.x;
        b[(k + 1, 1)] = t.gamma * ui.y;
        b[(k, 2 + i)] = t.eta * ui.x;
        b[(k + 1, 2 + i)] = t.eta * ui.y;
        b[(k + 2, 2 + i)] = 1.0;
    }
    b
}

/// The G-orthogonal projector onto D, P = B (BᵀGB)⁻¹ BᵀG (erratum E4: not the paper's oblique
/// projector). P² = P, GP = PᵀG, AP = 0.
pub fn projector_p(model: &TowModel, q: &DVector<f64>) -> DMatrix<f64> {
    let b = distribution_b(model, q);
    let g = metric_g(model);
    let btg = b.transpose() * &g;
    let mass = &btg * &b;
    let inv = mass
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(model.dim_nu(), model.dim_nu(), f64::NAN));
    b * inv * btg
}

/// The complement P' = I − P, the G-orthogonal projector onto D^⊥G.
pub fn complement_p(model: &TowModel, q: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::identity(model.dim_q(), model.dim_q()) - projector_p(model, q)
}

/// Ṗ' = Σ_k q̇^k ∂_k P', each ∂_k by central differences with step `FD_STEP`.
pub fn complement_p_rate(model: &TowModel, q: &DVector<f64>, qdot: &DVector<f64>) -> DMatrix<f64> {
    let nq = model.dim_q();
    let mut rate = DMatrix::zeros(nq, nq);
    for k in 0..nq {
        if qdot[k] == 0.0 {
            continue;
        }
        let mut qp = q.clone();
        let mut qm = q.clone();
        qp[k] += FD_STEP;
        qm[k] -= FD_STEP;
        let dk = (complement_p(model, &qp) - complement_p(model, &qm)) / (2.0 * FD_STEP);
        rate += dk * qdot[k];
    }
    rate
}

/// The applied force covector F (erratum E7: no 1/mass factors). Vehicle i contributes
/// (f_i − c_{v,i} v_i)(cosθ_i dx_i + sinθ_i dy_i) + (τ_i − c_{ω,i} θ̇_i) dθ_i; the passive load
/// (E18) only its drag, −c_v v (cosθ dx + sinθ dy) − c_ω θ̇ dθ (each drag c x plus, beyond the
/// paper, a quadratic c₂ |x| x). The surge speeds are taken from
/// q̇ (v = u·ṗ, v_i = u_i·ṗ_i); drag acts on surge and yaw only (sway is taken by the keel).
pub fn force_covector(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    inputs: &Inputs,
) -> DVector<f64> {
    let mut f = DVector::zeros(model.dim_q());
    force_covector_into(model, q, qdot, inputs, &mut f);
    f
}

/// [`force_covector`] into a caller's buffer (no allocation: the ideal plant's step).
pub fn force_covector_into(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    inputs: &Inputs,
    f: &mut DVector<f64>,
) {
    let uu = u(q[2]);
    let v = uu.dot(&Vector2::new(qdot[0], qdot[1]));
    let fl = -model.load_surge_drag(v);
    f[0] = fl * uu.x;
    f[1] = fl * uu.y;
    f[2] = -model.load_yaw_drag(qdot[2]);
    for (i, veh) in model.vehicles.iter().enumerate() {
        let k = 3 + 3 * i;
        let ui = u(q[k + 2]);
        let vi = ui.dot(&Vector2::new(qdot[k], qdot[k + 1]));
        let fi = inputs[i].0 - veh.surge_drag(vi);
        f[k] = fi * ui.x;
        f[k + 1] = fi * ui.y;
        f[k + 2] = inputs[i].1 - veh.yaw_drag(qdot[k + 2]);
    }
}

/// P(Y) = P G⁻¹ F: the part of the applied force that does work on D (erratum E7: this is not
/// the constraint force, which is G q̈ − F ∈ ann D).
pub fn projected_force(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    inputs: &Inputs,
) -> DVector<f64> {
    projector_p(model, q) * (metric_g_inv(model) * force_covector(model, q, qdot, inputs))
}

/// The Lewis form of the constrained dynamics (erratum E11), ∇^D_q̇ q̇ = P(Y) in the chart:
/// q̈ = P G⁻¹F − Ṗ' q̇, with Ṗ' from `complement_p_rate`. Needs q̇ ∈ D.
pub fn lewis_acceleration(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    inputs: &Inputs,
) -> DVector<f64> {
    projected_force(model, q, qdot, inputs) - complement_p_rate(model, q, qdot) * qdot
}

/// A configuration on the constraint manifold: load pose (x, y, θ), vehicle i with its hitch at
/// p_a + l_i u(ψ_i) (ψ_i = world cable angle, `cable_angles[i]`) and heading `headings[i]`.
pub fn consistent_configuration(
    model: &TowModel,
    load: (f64, f64, f64),
    cable_angles: &[f64],
    headings: &[f64],
) -> DVector<f64> {
    let mut q = DVector::zeros(model.dim_q());
    q[0] = load.0;
    q[1] = load.1;
    q[2] = load.2;
    let pa = model.attach_point(&q);
    for (i, veh) in model.vehicles.iter().enumerate() {
        let pi = pa + veh.cable_length * u(cable_angles[i]) - veh.hitch * u(headings[i]);
        let k = 3 + 3 * i;
        q[k] = pi.x;
        q[k + 1] = pi.y;
        q[k + 2] = headings[i];
    }
    q
}

/// Keel (sway) reactions along n (load) and n_i (vehicle i), notes §3.2.
#[derive(Debug, Clone, PartialEq)]
pub struct KeelReactions {
    /// λ_L = M v ω − Σ T_i c_i/l_i (N)
    pub load: f64,
    /// λ_i = m_i v_i ω_i + T_i e_i/l_i (N)
    pub vehicles: Vec<f64>,
}

/// The keel reactions implied by the sway balance of each body, given ν and the tensions T_i
/// (e.g. from `TowModel::reduced_dynamics`). l_i is taken as |r_i|.
pub fn keel_reactions(
    model: &TowModel,
    q: &DVector<f64>,
    nu: &DVector<f64>,
    tensions: &[f64],
) -> KeelReactions {
    let (v, w) = (nu[0], nu[1]);
    let mut load = model.load_mass * v * w;
    let mut vehicles = Vec::with_capacity(model.n());
    for (i, veh) in model.vehicles.iter().enumerate() {
        let t = model.cable_terms(q, nu, i);
        load -= tensions[i] * t.c / t.len;
        vehicles.push(veh.mass * t.v_i * nu[2 + i] + tensions[i] * t.e / t.len);
    }
    KeelReactions { load, vehicles }
}

// ------------------------------------------------------------------------------------------
// One vehicle–load pair (N = 1, cable at the load centre d = 0): the paper's own objects.
// ------------------------------------------------------------------------------------------

/// The paper's pair quantities with Δ = p − p_1: h = Δ·u, h_i = Δ·u_1, k = Δ·n, k_i = Δ·n_1,
/// c = cos(θ_1 − θ). Only meaningful for d = 0 (the paper's cable meets the load centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairTerms {
    /// h = Δ·u: the offset Δ = p − p_1 (load centre minus vehicle) along the load's surge axis (m).
    pub h: f64,
    /// h_i = Δ·u_1: the offset along the vehicle's surge axis (m).
    pub h_i: f64,
    /// k = Δ·n: the offset along the load's left normal (m).
    pub k: f64,
    /// k_i = Δ·n_1: the offset along the vehicle's left normal (m).
    pub k_i: f64,
    /// c = cos(θ_1 − θ): the cosine of the vehicle's heading relative to the load's.
    pub c: f64,
}

/// `PairTerms` of vehicle 0 at q (first 6 chart coordinates).
pub fn pair_terms(q: &DVector<f64>) -> PairTerms {
    let (th, thi) = (q[2], q[5]);
    let delta = Vector2::new(q[0] - q[3], q[1] - q[4]);
    PairTerms {
        h: delta.dot(&u(th)),
        h_i: delta.dot(&u(thi)),
        k: delta.dot(&normal(th)),
        k_i: delta.dot(&normal(thi)),
        c: (thi - th).cos(),
    }
}

/// A pair force with the paper's virtual load inputs (f, τ), used only to exercise the paper's
/// formulas in full generality; the physical load is passive (f = τ = 0, erratum E18).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairForce {
    /// The load's virtual surge force f (N; 0 for the physical, passive load).
    pub f: f64,
    /// The load's virtual yaw torque τ (N m; 0 for the physical, passive load).
    pub tau: f64,
    /// The vehicle's surge force f_i (N).
    pub f_i: f64,
    /// The vehicle's yaw torque τ_i (N m, counter-clockwise positive).
    pub tau_i: f64,
}

/// F = f(cosθ dx + sinθ dy) + τ dθ + f_i(cosθ_i dx_i + sinθ_i dy_i) + τ_i dθ_i (erratum E7).
pub fn pair_force_covector(q: &DVector<f64>, force: &PairForce) -> DVector<f64> {
    let (uu, ui) = (u(q[2]), u(q[5]));
    DVector::from_vec(vec![
        force.f * uu.x,
        force.f * uu.y,
        force.tau,
        force.f_i * ui.x,
        force.f_i * ui.y,
        force.tau_i,
    ])
}

fn chart6(c: [f64; 6]) -> DVector<f64> {
    DVector::from_row_slice(&c)
}

/// The frames e1..e6 of the pair (returned as chart components, index 0 = e1): e1 = u·∂_p,
/// e2 = ∂_θ, e3 = u_1·∂_{p_1}, e4 = ∂_{θ_1}, e5 = sinθ ∂_x − cosθ ∂_y, e6 = sinθ_1 ∂_{x_1} − cosθ_1 ∂_{y_1}.
pub fn pair_frames(q: &DVector<f64>) -> [DVector<f64>; 6] {
    let (s, c) = q[2].sin_cos();
    let (si, ci) = q[5].sin_cos();
    [
        chart6([c, s, 0.0, 0.0, 0.0, 0.0]),
        chart6([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
        chart6([0.0, 0.0, 0.0, ci, si, 0.0]),
        chart6([0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
        chart6([s, -c, 0.0, 0.0, 0.0, 0.0]),
        chart6([0.0, 0.0, 0.0, si, -ci, 0.0]),
    ]
}

/// The corrected third generator of D (erratum E1): X1 = h_i e1 + h e3, i.e. v = h_i s, v_i = h s.
pub fn pair_x1(q: &DVector<f64>) -> DVector<f64> {
    let t = pair_terms(q);
    let e = pair_frames(q);
    &e[0] * t.h_i + &e[2] * t.h
}

/// The paper's X1 = h_i cosθ ∂_{x_i} + h_i sinθ ∂_{y_i} + h cosθ_i ∂_x + h sinθ_i ∂_y (wrong, E1).
pub fn paper_x1(q: &DVector<f64>) -> DVector<f64> {
    let t = pair_terms(q);
    let (s, c) = q[2].sin_cos();
    let (si, ci) = q[5].sin_cos();
    chart6([t.h * ci, t.h * si, 0.0, t.h_i * c, t.h_i * s, 0.0])
}

/// The corrected change-of-basis matrix R (erratum E2): rows are the chart components of
/// X1, X2 = ∂_θ, X3 = ∂_{θ_1}, X4 = e1, X5 = e5, X6 = e6. det R = h.
pub fn pair_r(q: &DVector<f64>) -> DMatrix<f64> {
    let e = pair_frames(q);
    let rows = [
        pair_x1(q),
        e[1].clone(),
        e[3].clone(),
        e[0].clone(),
        e[4].clone(),
        e[5].clone(),
    ];
    DMatrix::from_fn(6, 6, |a, m| rows[a][m])
}

/// The paper's R (first row = the paper's X1, E2). det = h_i cos(θ − θ_1).
pub fn paper_r(q: &DVector<f64>) -> DMatrix<f64> {
    let mut r = pair_r(q);
    let x = paper_x1(q);
    for m in 0..6 {
        r[(0, m)] = x[m];
    }
    r
}

/// Chart components of a (1,1) tensor given in the frame whose components are the rows of R
/// (X_a = R_a^μ ∂_μ), corrected (erratum E3): `[T]_∂ = Rᵀ [T]_X R⁻ᵀ`.
pub fn frame_to_chart(r: &DMatrix<f64>, t_x: &DMatrix<f64>) -> DMatrix<f64> {
    let rinv_t = r
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(r.nrows(), r.ncols(), f64::NAN))
        .transpose();
    r.transpose() * t_x * rinv_t
}

/// The paper's change of basis `[T]_∂ = R⁻¹ [T]_X R` (the transpose of the correct one, E3).
pub fn paper_frame_to_chart(r: &DMatrix<f64>, t_x: &DMatrix<f64>) -> DMatrix<f64> {
    let rinv = r
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(r.nrows(), r.ncols(), f64::NAN));
    rinv * t_x * r
}

/// The paper's projector `[P]_X = diag(I3, 0)` (projection along span{X4, X5, X6} = span{e1, e5,
/// e6}), in the chart with the corrected R and change of basis. Oblique, hence wrong (E4).
pub fn paper_oblique_projector(q: &DVector<f64>) -> DMatrix<f64> {
    let mut px = DMatrix::zeros(6, 6);
    for a in 0..3 {
        px[(a, a)] = 1.0;
    }
    frame_to_chart(&pair_r(q), &px)
}

/// σ = F(X1)/G(X1, X1) = (h_i f + h f_i)/μ, μ = M h_i² + m_1 h² (erratum E5).
pub fn pair_sigma(model: &TowModel, q: &DVector<f64>, force: &PairForce) -> f64 {
    let t = pair_terms(q);
    let m_i = model.vehicles[0].mass;
    (t.h_i * force.f + t.h * force.f_i) / (model.load_mass * t.h_i * t.h_i + m_i * t.h * t.h)
}

/// The corrected P(Y) (E5): σ X1 + (τ/J) ∂_θ + (τ_i/J_i) ∂_{θ_i}, in chart components.
pub fn pair_projection(model: &TowModel, q: &DVector<f64>, force: &PairForce) -> DVector<f64> {
    let e = pair_frames(q);
    pair_x1(q) * pair_sigma(model, q, force)
        + &e[1] * (force.tau / model.load_inertia)
        + &e[3] * (force.tau_i / model.vehicles[0].inertia)
}

/// The corrected e-form of P(Y) (E6): coefficients on (e1, e2, e3, e4),
/// (σ h_i, τ/J, σ h, τ_i/J_i).
pub fn pair_projection_eform(model: &TowModel, q: &DVector<f64>, force: &PairForce) -> [f64; 4] {
    let t = pair_terms(q);
    let s = pair_sigma(model, q, force);
    [
        s * t.h_i,
        force.tau / model.load_inertia,
        s * t.h,
        force.tau_i / model.vehicles[0].inertia,
    ]
}

/// The paper's σ_E = (h_i f + h f_i)/(h² + h_i²) (unit masses).
pub fn paper_sigma_euclidean(q: &DVector<f64>, force: &PairForce) -> f64 {
    let t = pair_terms(q);
    (t.h_i * force.f + t.h * force.f_i) / (t.h * t.h + t.h_i * t.h_i)
}

/// The paper's chart form of P(Y): h_i σ_E e1 + τ ∂_θ + h σ_E e3 + τ_i ∂_{θ_i}, the Euclidean
/// projection of F's components onto D (wrong unless all masses and inertias are 1, E5).
pub fn paper_projection_euclidean(q: &DVector<f64>, force: &PairForce) -> DVector<f64> {
    let t = pair_terms(q);
    let s = paper_sigma_euclidean(q, force);
    let e = pair_frames(q);
    &e[0] * (t.h_i * s) + &e[1] * force.tau + &e[2] * (t.h * s) + &e[3] * force.tau_i
}

/// The paper's "more useful" e-form σ_E e1 + τ e2 + σ_E e3 + τ_i e4, in chart components
/// (wrong: not in D, E6).
pub fn paper_projection_eform(q: &DVector<f64>, force: &PairForce) -> DVector<f64> {
    let s = paper_sigma_euclidean(q, force);
    let e = pair_frames(q);
    &e[0] * s + &e[1] * force.tau + &e[2] * s + &e[3] * force.tau_i
}

/// Connection coefficients of ∇^D in the adapted frame (X1, ∂_θ, ∂_{θ_1}) for the pair, in the
/// Poincaré form ṡ + Γ^s_ss s² + Γ^s_(sω) s ω + Γ^s_(sω_i) s ω_i = σ (symmetrised sums; all other
/// coefficients vanish, and ω̇ = τ/J, ω̇_i = τ_i/J_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairConnection {
    /// Γ^s_ss = [c(M h_i² − m_i h²) + (m_i − M) h h_i]/μ
    pub gamma_ss: f64,
    /// Γ^s_(sω) = m_i h k/μ
    pub gamma_sw: f64,
    /// Γ^s_(sω_i) = M h_i k_i/μ
    pub gamma_swi: f64,
}

/// `PairConnection` at q (N = 1, d = 0).
pub fn pair_connection(model: &TowModel, q: &DVector<f64>) -> PairConnection {
    let t = pair_terms(q);
    let (mm, mi) = (model.load_mass, model.vehicles[0].mass);
    let mu = mm * t.h_i * t.h_i + mi * t.h * t.h;
    PairConnection {
        gamma_ss: (t.c * (mm * t.h_i * t.h_i - mi * t.h * t.h) + (mi - mm) * t.h * t.h_i) / mu,
        gamma_sw: mi * t.h * t.k / mu,
        gamma_swi: mm * t.h_i * t.k_i / mu,
    }
}

/// The vehicle force that gives ṡ = ṡ_d in the pair (erratum E19), from the s-equation
/// μṡ + s(M h_i ḣ_i + m_i h ḣ) = h_i f + h f_i, solved for f_i (singular at h = 0). `f` and the
/// returned value are the net surge forces (drag included).
pub fn pair_required_force(
    model: &TowModel,
    q: &DVector<f64>,
    s: f64,
    omega: f64,
    omega_i: f64,
    s_dot_d: f64,
    f: f64,
) -> f64 {
    let t = pair_terms(q);
    let (mm, mi) = (model.load_mass, model.vehicles[0].mass);
    let mu = mm * t.h_i * t.h_i + mi * t.h * t.h;
    let h_dot = s * (t.h_i - t.c * t.h) + t.k * omega;
    let hi_dot = s * (t.c * t.h_i - t.h) + t.k_i * omega_i;
    (mu * s_dot_d + s * (mm * t.h_i * hi_dot + mi * t.h * h_dot) - t.h_i * f) / t.h
}

// ------------------------------------------------------------------------------------------
// Generic differential-geometric helpers (numerical), for the errata tests.
// ------------------------------------------------------------------------------------------

/// ∂_m G_ij by central differences: returns one matrix per coordinate m.
fn metric_derivatives(
    metric: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
) -> Vec<DMatrix<f64>> {
    (0..x.len())
        .map(|m| {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[m] += FD_STEP;
            xm[m] -= FD_STEP;
            (metric(&xp) - metric(&xm)) / (2.0 * FD_STEP)
        })
        .collect()
}

/// Christoffel symbols of the Levi-Civita connection (erratum E8),
/// Γ^q_ij = ½ G^{qm}(∂_i G_mj + ∂_j G_mi − ∂_m G_ij); element q of the result holds Γ^q as an
/// n × n matrix indexed (i, j). Metric derivatives by central differences.
pub fn christoffel_levi_civita(
    metric: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
) -> Vec<DMatrix<f64>> {
    christoffel_generic(metric, x, 0.5, -1.0)
}

/// The paper's formula Γ^q_ij = G^{qm}(∂_i G_mj + ∂_j G_mi + ∂_m G_ij) (no ½, wrong sign; E8).
pub fn paper_christoffel(
    metric: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
) -> Vec<DMatrix<f64>> {
    christoffel_generic(metric, x, 1.0, 1.0)
}

fn christoffel_generic(
    metric: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
    scale: f64,
    last_sign: f64,
) -> Vec<DMatrix<f64>> {
    let n = x.len();
    let ginv = metric(x)
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
    let dg = metric_derivatives(metric, x);
    (0..n)
        .map(|qi| {
            DMatrix::from_fn(n, n, |i, j| {
                scale
                    * (0..n)
                        .map(|m| {
                            ginv[(qi, m)]
                                * (dg[i][(m, j)] + dg[j][(m, i)] + last_sign * dg[m][(i, j)])
                        })
                        .sum::<f64>()
            })
        })
        .collect()
}

/// The Lie bracket [X, Y]^i = X^j ∂_j Y^i − Y^j ∂_j X^i of two chart vector fields, by central
/// differences.
pub fn lie_bracket(
    x: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    y: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    q: &DVector<f64>,
) -> DVector<f64> {
    let (xq, yq) = (x(q), y(q));
    let dir = |field: &dyn Fn(&DVector<f64>) -> DVector<f64>, along: &DVector<f64>| {
        let mut acc = DVector::zeros(q.len());
        for j in 0..q.len() {
            if along[j] == 0.0 {
                continue;
            }
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[j] += FD_STEP;
            qm[j] -= FD_STEP;
            acc += (field(&qp) - field(&qm)) * (along[j] / (2.0 * FD_STEP));
        }
        acc
    };
    dir(y, &xq) - dir(x, &yq)
}
