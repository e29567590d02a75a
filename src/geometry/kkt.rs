//! The independent reference for the reduced model: the Lagrange-multiplier DAE
//! G q̈ = F + Aᵀλ, A q̈ = −Ȧq̇ (index-1 form of the constraints A(q)q̇ = 0 of `chart::constraint_a`),
//! solved as the KKT system [G Aᵀ; A 0][q̈; −λ] = [F; −Ȧq̇] with a dense LU, plus a plain RK4
//! integrator on (q, q̇) with no projection onto the constraints. It shares nothing with
//! `TowModel::reduced_dynamics` except the chart and the force covector, so agreement between the
//! two is evidence for both. Oracle only: dense and slow. The ideal plant (`crate::ideal`)
//! integrates the same DAE with its own solver (the Schur complement by Cholesky, projected onto
//! the constraints after each step) and shares only Ȧq̇ and F with this one.
//!
//! Multipliers, with the row order of `constraint_a`: λ_0 (load no-sway), λ_1..λ_N (vehicle
//! no-sway), λ_{N+1}..λ_{2N} (cable rows, scaled as dC_i/2). Since the cable row's load part is
//! −r_i·dp and the cable pulls the load along +r_i/l_i, the tension is T_i = −λ_{N+i} l_i; the
//! sway rows are −n·dp, so the keel reactions along n, n_i are λ_L = −λ_0 and λ_i = −λ_i.

use super::chart::{constraint_a, force_covector, metric_g};
use super::{n as normal, Inputs, TowModel};
use nalgebra::{DMatrix, DVector, Vector2};

/// The solution of the KKT system at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct KktSolution {
    /// q̈ (chart order)
    pub qddot: DVector<f64>,
    /// λ, in the row order of `constraint_a` (G q̈ = F + Aᵀλ)
    pub lambda: DVector<f64>,
    /// T_i = −λ_{N+i} |r_i| (N; > 0 = taut)
    pub tensions: Vec<f64>,
    /// λ_L = −λ_0: keel reaction on the load along n (N)
    pub keel_load: f64,
    /// λ_i = −λ_i: keel reaction on vehicle i along n_i (N)
    pub keel_vehicles: Vec<f64>,
}

/// Ȧ q̇, analytically. Sway rows: θ̇ (u·ṗ) and θ̇_i (u_i·ṗ_i). Cable rows:
/// |ṙ_i|² + d θ̇² a_i − h_i θ̇_i² b_i, with ṙ_i = ṗ_i + h_i θ̇_i n_i − ṗ − d θ̇ n (so that
/// d²/dt² ½|r_i|² = A_i q̈ + Ȧ_i q̇).
pub fn constraint_a_dot_qdot(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> DVector<f64> {
    let mut out = DVector::zeros(1 + 2 * model.n());
    constraint_a_dot_qdot_into(model, q, qdot, &mut out);
    out
}

/// [`constraint_a_dot_qdot`] into a caller's buffer (no allocation: the ideal plant's step).
pub fn constraint_a_dot_qdot_into(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    out: &mut DVector<f64>,
) {
    let nv = model.n();
    let th = q[2];
    let pd = Vector2::new(qdot[0], qdot[1]);
    let thd = qdot[2];
    out[0] = thd * (th.cos() * pd.x + th.sin() * pd.y);
    let d = model.tow_offset;
    let pa = model.attach_point(q);
    for i in 0..nv {
        let k = 3 + 3 * i;
        let (_, thi) = TowModel::vehicle_pose(q, i);
        let pid = Vector2::new(qdot[k], qdot[k + 1]);
        let (thid, h) = (qdot[k + 2], model.vehicles[i].hitch);
        out[1 + i] = thid * (thi.cos() * pid.x + thi.sin() * pid.y);
        let r = model.hitch_point(q, i) - pa;
        let rd = pid + h * thid * normal(thi) - pd - d * thd * normal(th);
        out[1 + nv + i] = rd.norm_squared() + d * thd * thd * r.dot(&super::u(th))
            - h * thid * thid * r.dot(&super::u(thi));
    }
}

/// Solve [G Aᵀ; A 0][q̈; −λ] = [F; −Ȧq̇] at a consistent state (q̇ ∈ D). `None` if the KKT
/// matrix is singular (e.g. rank drop of A, erratum E13).
pub fn kkt_solve(
    model: &TowModel,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    inputs: &Inputs,
) -> Option<KktSolution> {
    let nq = model.dim_q();
    let nv = model.n();
    let nc = 1 + 2 * nv;
    let g = metric_g(model);
    let a = constraint_a(model, q);
    let mut k = DMatrix::zeros(nq + nc, nq + nc);
    k.view_mut((0, 0), (nq, nq)).copy_from(&g);
    k.view_mut((0, nq), (nq, nc)).copy_from(&a.transpose());
    k.view_mut((nq, 0), (nc, nq)).copy_from(&a);
    let mut rhs = DVector::zeros(nq + nc);
    rhs.rows_mut(0, nq)
        .copy_from(&force_covector(model, q, qdot, inputs));
    rhs.rows_mut(nq, nc)
        .copy_from(&(-constraint_a_dot_qdot(model, q, qdot)));
    let sol = k.lu().solve(&rhs)?;
    let qddot = sol.rows(0, nq).into_owned();
    let lambda = -sol.rows(nq, nc).into_owned();
    let pa = model.attach_point(q);
    let tensions = (0..nv)
        .map(|i| -lambda[1 + nv + i] * (model.hitch_point(q, i) - pa).norm())
        .collect();
    let keel_vehicles = (0..nv).map(|i| -lambda[1 + i]).collect();
    Some(KktSolution {
        qddot,
        keel_load: -lambda[0],
        lambda,
        tensions,
        keel_vehicles,
    })
}

/// One classical RK4 step of ż = f(t, z).
pub fn rk4_step(
    f: &dyn Fn(f64, &DVector<f64>) -> DVector<f64>,
    t: f64,
    z: &DVector<f64>,
    dt: f64,
) -> DVector<f64> {
    let k1 = f(t, z);
    let k2 = f(t + 0.5 * dt, &(z + &k1 * (0.5 * dt)));
    let k3 = f(t + 0.5 * dt, &(z + &k2 * (0.5 * dt)));
    let k4 = f(t + dt, &(z + &k3 * dt));
    z + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
}

/// Inputs as a function of (t, q, q̇), so the same feedback can drive the DAE and the reduced ODE.
pub type InputLaw<'a> = dyn Fn(f64, &DVector<f64>, &DVector<f64>) -> Vec<(f64, f64)> + 'a;

/// ż for the DAE on z = (q, q̇): (q̇, q̈_KKT). NaN if the KKT matrix is singular.
pub fn dae_rhs(model: &TowModel, law: &InputLaw, t: f64, z: &DVector<f64>) -> DVector<f64> {
    let nq = model.dim_q();
    let q = z.rows(0, nq).into_owned();
    let qdot = z.rows(nq, nq).into_owned();
    let inputs = law(t, &q, &qdot);
    let qddot = kkt_solve(model, &q, &qdot, &inputs)
        .map(|s| s.qddot)
        .unwrap_or_else(|| DVector::from_element(nq, f64::NAN));
    let mut zd = DVector::zeros(2 * nq);
    zd.rows_mut(0, nq).copy_from(&qdot);
    zd.rows_mut(nq, nq).copy_from(&qddot);
    zd
}

/// One RK4 step of the DAE (index-1 form, no projection): returns (q, q̇) at t + dt.
pub fn dae_rk4_step(
    model: &TowModel,
    law: &InputLaw,
    t: f64,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    dt: f64,
) -> (DVector<f64>, DVector<f64>) {
    let nq = model.dim_q();
    let mut z = DVector::zeros(2 * nq);
    z.rows_mut(0, nq).copy_from(q);
    z.rows_mut(nq, nq).copy_from(qdot);
    let z1 = rk4_step(&|t, z| dae_rhs(model, law, t, z), t, &z, dt);
    (z1.rows(0, nq).into_owned(), z1.rows(nq, nq).into_owned())
}
