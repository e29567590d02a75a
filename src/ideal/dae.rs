//! The ideal plant's integrator: the model in full coordinates q = (x, y, θ, x_i, y_i, θ_i, …)
//! with its constraints held by Lagrange multipliers, G q̈ = F + Aᵀλ, A q̈ = −Ȧq̇ (the index-1
//! form of A(q)q̇ = 0: the no-sway rows and the cable rows dC_i/2 of
//! `crate::geometry::chart::constraint_a`), stepped by RK4 on (q, q̇) and projected back onto
//! the cable lengths and onto A q̇ = 0 after every step.
//!
//! Why not the reduced ODE (`TowModel::reduced_dynamics`, which the controllers use): its
//! velocities ν = (v, ω, ω_i) give each vehicle's surge as v_i = (a_i v + d c_i ω − h_i e_i ω_i)/b_i,
//! with b_i the cable's component along the vehicle's axis, which vanishes where the axis turns
//! perpendicular to the cable. Stepping through that pose the reduced plant jumped and did not
//! converge with the step (errors of 2–20 cm after 3 s on a stern-hitched pair, at dt/1 … dt/4
//! against dt/32, `tests/plant/ideal_plant.rs`). In full coordinates nothing divides by b_i: the
//! KKT system stays regular there (the cable row keeps its load part), so the plant converges
//! through every pose.
//!
//! The KKT system is solved through its Schur complement, S λ = −Ȧq̇ − A G⁻¹F with
//! S = A G⁻¹ Aᵀ ((2N + 1)², symmetric positive definite while A has full rank), by Cholesky in
//! buffers allocated once; G is diagonal and each row of A touches the load, one vehicle or
//! both, so S is assembled row pair by row pair.

use nalgebra::{Cholesky, DMatrix, DVector};

use crate::geometry::chart::force_covector_into;
use crate::geometry::kkt::constraint_a_dot_qdot_into;
use crate::geometry::{n as normal, Inputs, TowModel};

/// One row of A(q): its load part (x, y, θ) and its vehicle part (which vehicle, x_i, y_i, θ_i).
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    load: Option<[f64; 3]>,
    vehicle: Option<(usize, [f64; 3])>,
}

fn dot3(a: &[f64; 3], w: &[f64], b: &[f64; 3]) -> f64 {
    a[0] * w[0] * b[0] + a[1] * w[1] * b[1] + a[2] * w[2] * b[2]
}

/// The DAE's buffers for one model (no allocation per step).
pub(super) struct Dae {
    /// diag G⁻¹, chart order.
    ginv: Vec<f64>,
    rows: Vec<Row>,
    s: DMatrix<f64>,
    rhs: DVector<f64>,
    /// Ȧq̇ (one per row).
    adq: DVector<f64>,
    f: DVector<f64>,
    /// The RK4 stages: q̇ and q̈ at each, and the stage state.
    kq: [DVector<f64>; 4],
    kv: [DVector<f64>; 4],
    q_s: DVector<f64>,
    v_s: DVector<f64>,
    qdd: DVector<f64>,
}

impl Dae {
    pub(super) fn new(m: &TowModel) -> Self {
        let nq = m.dim_q();
        let nc = 1 + 2 * m.n();
        let mut ginv = vec![1.0 / m.load_mass, 1.0 / m.load_mass, 1.0 / m.load_inertia];
        for v in &m.vehicles {
            ginv.extend([1.0 / v.mass, 1.0 / v.mass, 1.0 / v.inertia]);
        }
        Dae {
            ginv,
            rows: vec![Row::default(); nc],
            s: DMatrix::zeros(nc, nc),
            rhs: DVector::zeros(nc),
            adq: DVector::zeros(nc),
            f: DVector::zeros(nq),
            kq: std::array::from_fn(|_| DVector::zeros(nq)),
            kv: std::array::from_fn(|_| DVector::zeros(nq)),
            q_s: DVector::zeros(nq),
            v_s: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
        }
    }

    /// The rows of A at `q` (as `constraint_a`).
    fn set_rows(&mut self, m: &TowModel, q: &DVector<f64>) {
        let nv = m.n();
        let th = q[2];
        self.rows[0] = Row {
            load: Some([th.sin(), -th.cos(), 0.0]),
            vehicle: None,
        };
        let pa = m.attach_point(q);
        let nn = normal(th);
        for i in 0..nv {
            let (_, thi) = TowModel::vehicle_pose(q, i);
            self.rows[1 + i] = Row {
                load: None,
                vehicle: Some((i, [thi.sin(), -thi.cos(), 0.0])),
            };
            let r = m.hitch_point(q, i) - pa;
            self.rows[1 + nv + i] = Row {
                load: Some([-r.x, -r.y, -m.tow_offset * r.dot(&nn)]),
                vehicle: Some((i, [r.x, r.y, m.vehicles[i].hitch * r.dot(&normal(thi))])),
            };
        }
    }

    /// S = A G⁻¹ Aᵀ from the rows, factorised; false if it is not positive definite.
    fn factor(&mut self) -> Option<Cholesky<f64, nalgebra::Dyn>> {
        let nc = self.rows.len();
        let (gl, gv) = self.ginv.split_at(3);
        for j in 0..nc {
            for k in j..nc {
                let (a, b) = (&self.rows[j], &self.rows[k]);
                let mut s = 0.0;
                if let (Some(x), Some(y)) = (&a.load, &b.load) {
                    s += dot3(x, gl, y);
                }
                if let (Some((i, x)), Some((l, y))) = (&a.vehicle, &b.vehicle) {
                    if i == l {
                        s += dot3(x, &gv[3 * i..3 * i + 3], y);
                    }
                }
                self.s[(j, k)] = s;
                self.s[(k, j)] = s;
            }
        }
        let s = std::mem::replace(&mut self.s, DMatrix::zeros(0, 0));
        Cholesky::new(s)
    }

    /// Solves S x = `self.rhs` in place; false (and S lost until rebuilt) if S is singular.
    fn solve(&mut self) -> bool {
        match self.factor() {
            Some(ch) => {
                ch.solve_mut(&mut self.rhs);
                self.s = ch.unpack_dirty();
                true
            }
            None => {
                let nc = self.rows.len();
                self.s = DMatrix::zeros(nc, nc);
                false
            }
        }
    }

    /// A x for a chart vector x, into `self.rhs` scaled by `scale`.
    fn rows_times(&mut self, x: &DVector<f64>, scale: f64) {
        for (j, row) in self.rows.iter().enumerate() {
            let mut s = 0.0;
            if let Some(a) = &row.load {
                s += a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
            }
            if let Some((i, a)) = &row.vehicle {
                let k = 3 + 3 * i;
                s += a[0] * x[k] + a[1] * x[k + 1] + a[2] * x[k + 2];
            }
            self.rhs[j] = scale * s;
        }
    }

    /// out += G⁻¹ Aᵀ λ·scale with λ = `self.rhs`.
    fn add_reaction(&self, out: &mut DVector<f64>, scale: f64) {
        for (j, row) in self.rows.iter().enumerate() {
            let l = scale * self.rhs[j];
            if let Some(a) = &row.load {
                for c in 0..3 {
                    out[c] += self.ginv[c] * a[c] * l;
                }
            }
            if let Some((i, a)) = &row.vehicle {
                let k = 3 + 3 * i;
                for c in 0..3 {
                    out[k + c] += self.ginv[k + c] * a[c] * l;
                }
            }
        }
    }

    /// q̈ at (q, q̇) under `inputs` into `self.qdd`, and the multipliers in `self.rhs`; false if
    /// the KKT system is singular.
    fn accelerations(
        &mut self,
        m: &TowModel,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        inputs: &Inputs,
    ) -> bool {
        self.set_rows(m, q);
        force_covector_into(m, q, qd, inputs, &mut self.f);
        // rhs = −Ȧq̇ − A G⁻¹F
        for c in 0..self.f.len() {
            self.qdd[c] = self.ginv[c] * self.f[c];
        }
        let qdd = std::mem::take(&mut self.qdd);
        self.rows_times(&qdd, -1.0);
        self.qdd = qdd;
        constraint_a_dot_qdot_into(m, q, qd, &mut self.adq);
        self.rhs -= &self.adq;
        if !self.solve() {
            return false;
        }
        // q̈ = G⁻¹(F + Aᵀλ)
        let mut qdd = std::mem::take(&mut self.qdd);
        self.add_reaction(&mut qdd, 1.0);
        self.qdd = qdd;
        true
    }

    /// The cable tensions T_i = −λ_{cable i}·|r_i| of the last `accelerations`.
    pub(super) fn tensions(&self, m: &TowModel, q: &DVector<f64>, out: &mut [f64]) {
        let nv = m.n();
        let pa = m.attach_point(q);
        for (i, t) in out.iter_mut().enumerate() {
            *t = -self.rhs[1 + nv + i] * (m.hitch_point(q, i) - pa).norm();
        }
    }

    /// The tensions at (q, q̇) under `inputs` (no step); false if the KKT system is singular.
    pub(super) fn tensions_at(
        &mut self,
        m: &TowModel,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        inputs: &Inputs,
        out: &mut [f64],
    ) -> bool {
        let ok = self.accelerations(m, q, qd, inputs);
        self.tensions(m, q, out);
        ok
    }

    /// One RK4 step `h` of (q, q̇) with `inputs` held, then the projections; false if the KKT
    /// system went singular.
    pub(super) fn step(
        &mut self,
        m: &TowModel,
        q: &mut DVector<f64>,
        qd: &mut DVector<f64>,
        inputs: &Inputs,
        h: f64,
    ) -> bool {
        for stage in 0..4 {
            let frac = [0.0, 0.5, 0.5, 1.0][stage];
            let (mut q_s, mut v_s) = (std::mem::take(&mut self.q_s), std::mem::take(&mut self.v_s));
            q_s.copy_from(q);
            v_s.copy_from(qd);
            if stage > 0 {
                q_s.axpy(frac * h, &self.kq[stage - 1], 1.0);
                v_s.axpy(frac * h, &self.kv[stage - 1], 1.0);
            }
            let ok = self.accelerations(m, &q_s, &v_s, inputs);
            self.kq[stage].copy_from(&v_s);
            self.kv[stage].copy_from(&self.qdd);
            (self.q_s, self.v_s) = (q_s, v_s);
            if !ok {
                return false;
            }
        }
        for s in 0..4 {
            let w = h / 6.0 * if s == 1 || s == 2 { 2.0 } else { 1.0 };
            q.axpy(w, &self.kq[s], 1.0);
            qd.axpy(w, &self.kv[s], 1.0);
        }
        self.project(m, q, qd)
    }

    /// Puts (q, q̇) back on the constraints: one Newton step onto the cable lengths (the
    /// smallest G-weighted change that adds no sway) and q̇ onto A q̇ = 0 (G-orthogonally).
    /// RK4 leaves them O(h⁵) off; without this they drift over a long run.
    pub(super) fn project(
        &mut self,
        m: &TowModel,
        q: &mut DVector<f64>,
        qd: &mut DVector<f64>,
    ) -> bool {
        let nv = m.n();
        self.set_rows(m, q);
        let pa = m.attach_point(q);
        self.rhs[0] = 0.0;
        for i in 0..nv {
            self.rhs[1 + i] = 0.0;
            let l = m.vehicles[i].cable_length;
            self.rhs[1 + nv + i] = 0.5 * ((m.hitch_point(q, i) - pa).norm_squared() - l * l);
        }
        if !self.solve() {
            return false;
        }
        let mut dq = std::mem::take(&mut self.qdd);
        dq.fill(0.0);
        self.add_reaction(&mut dq, -1.0);
        *q += &dq;
        self.qdd = dq;
        self.set_rows(m, q);
        self.rows_times(qd, 1.0);
        if !self.solve() {
            return false;
        }
        self.add_reaction(qd, -1.0);
        true
    }
}
