//! The reference paper's geometric model of N unicycle vehicles towing one load on taut cables
//! that meet at one attach point a distance `d` ahead of the load's centre, corrected as in
//! `docs/model.md` (errata E1–E20 of the paper). Pure nalgebra f64, no engine types; names follow
//! the paper and the model notes so the code can be read next to them.
//!
//! Configuration q = (x, y, θ, x_1, y_1, θ_1, …, x_N, y_N, θ_N), where p_i = (x_i, y_i) is the
//! no-sway point of vehicle i (its hull centre); its cable is fixed at the hitch
//! p_i + h_i u(θ_i), a distance h_i along the vehicle's axis (h_i < 0 at the stern; h_i = 0 is
//! the paper's model, cable at the no-sway point). Generalized velocities ν = (v, ω, ω_1, …, ω_N)
//! span the constrained distribution D (rank N + 2, erratum E17).

pub mod chart;
pub mod kkt;

use nalgebra::{DVector, Matrix2, Vector2};

/// Inertia and drag of one vehicle, and its cable length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleModel {
    /// m_i (kg)
    pub mass: f64,
    /// J_i (kg m²)
    pub inertia: f64,
    /// c_{v,i}: linear surge drag (N s/m)
    pub drag_v: f64,
    /// c_{ω,i}: linear yaw drag (N m s)
    pub drag_w: f64,
    /// c_{vv,i}: quadratic surge drag (N s²/m²; 0 in the paper's model)
    pub drag_vv: f64,
    /// c_{ωω,i}: quadratic yaw drag (N m s²; 0 in the paper's model)
    pub drag_ww: f64,
    /// l_i (m)
    pub cable_length: f64,
    /// h_i: the cable's hitch along the vehicle's axis from its no-sway point (m; < 0 at the
    /// stern, 0 in the paper's model)
    pub hitch: f64,
}

/// The towing system: a passive load (f = τ = 0, erratum E18) and N vehicles.
#[derive(Debug, Clone, PartialEq)]
pub struct TowModel {
    /// M (kg)
    pub load_mass: f64,
    /// J (kg m²)
    pub load_inertia: f64,
    /// c_v (N s/m)
    pub load_drag_v: f64,
    /// c_ω (N m s)
    pub load_drag_w: f64,
    /// c_vv: quadratic surge drag (N s²/m²; 0 in the paper's model)
    pub load_drag_vv: f64,
    /// c_ωω: quadratic yaw drag (N m s²; 0 in the paper's model)
    pub load_drag_ww: f64,
    /// d: attach point ahead of the load's centre (m)
    pub tow_offset: f64,
    /// The vehicles' models, in vehicle order.
    pub vehicles: Vec<VehicleModel>,
}

impl VehicleModel {
    /// Surge drag at surge speed `v`: c_v v + c_vv |v| v (N).
    pub fn surge_drag(&self, v: f64) -> f64 {
        (self.drag_v + self.drag_vv * v.abs()) * v
    }

    /// Yaw drag at yaw rate `w`: c_ω w + c_ωω |w| w (N m).
    pub fn yaw_drag(&self, w: f64) -> f64 {
        (self.drag_w + self.drag_ww * w.abs()) * w
    }
}

/// Surge force f_i and yaw torque τ_i of every vehicle.
pub type Inputs = [(f64, f64)];

/// u(φ) = (cos φ, sin φ)
pub fn u(phi: f64) -> Vector2<f64> {
    Vector2::new(phi.cos(), phi.sin())
}

/// n(φ) = (−sin φ, cos φ)
pub fn n(phi: f64) -> Vector2<f64> {
    Vector2::new(-phi.sin(), phi.cos())
}

/// The per-cable quantities of the notes §3.1 at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableTerms {
    /// r_i = p_i + h_i u_i − p_a (load attach point → vehicle hitch)
    pub r: Vector2<f64>,
    /// |r_i|
    pub len: f64,
    /// a_i = r_i·u, c_i = r_i·n, b_i = r_i·u_i, e_i = r_i·n_i
    pub a: f64,
    /// b_i = r_i·u_i: the cable vector along the vehicle's surge axis (m).
    pub b: f64,
    /// c_i = r_i·n: the cable vector along the load's left normal (m).
    pub c: f64,
    /// e_i = r_i·n_i: the cable vector along the vehicle's left normal (m).
    pub e: f64,
    /// β_i = a_i/b_i, γ_i = d c_i/b_i, η_i = −h_i e_i/b_i, so that v_i = β_i v + γ_i ω + η_i ω_i
    pub beta: f64,
    /// γ_i = d c_i/b_i (m): the vehicle's surge speed per unit load yaw rate.
    pub gamma: f64,
    /// η_i = −h_i e_i/b_i (m): the vehicle's surge speed per unit of its own yaw rate.
    pub eta: f64,
    /// v_i: surge speed of the vehicle's no-sway point (m/s)
    pub v_i: f64,
    /// κ_i = (v ȧ_i + d ω ċ_i − h_i ω_i ė_i − v_i ḃ_i)/b_i, so that
    /// v̇_i = β_i v̇ + γ_i ω̇ + η_i ω̇_i + κ_i
    pub kappa: f64,
}

impl TowModel {
    /// The load's surge drag at surge speed `v`: c_v v + c_vv |v| v (N).
    pub fn load_surge_drag(&self, v: f64) -> f64 {
        (self.load_drag_v + self.load_drag_vv * v.abs()) * v
    }

    /// The load's yaw drag at yaw rate `w`: c_ω w + c_ωω |w| w (N m).
    pub fn load_yaw_drag(&self, w: f64) -> f64 {
        (self.load_drag_w + self.load_drag_ww * w.abs()) * w
    }

    /// Number of vehicles N.
    pub fn n(&self) -> usize {
        self.vehicles.len()
    }

    /// Dimension of the chart, 3 + 3N.
    pub fn dim_q(&self) -> usize {
        3 + 3 * self.n()
    }

    /// Dimension of ν, N + 2.
    pub fn dim_nu(&self) -> usize {
        2 + self.n()
    }

    /// Load position p, heading θ.
    pub fn load_pose(q: &DVector<f64>) -> (Vector2<f64>, f64) {
        (Vector2::new(q[0], q[1]), q[2])
    }

    /// Vehicle i's no-sway point p_i and heading θ_i.
    pub fn vehicle_pose(q: &DVector<f64>, i: usize) -> (Vector2<f64>, f64) {
        let k = 3 + 3 * i;
        (Vector2::new(q[k], q[k + 1]), q[k + 2])
    }

    /// Vehicle i's hitch, p_i + h_i u(θ_i), where its cable is fixed.
    pub fn hitch_point(&self, q: &DVector<f64>, i: usize) -> Vector2<f64> {
        let (pi, thi) = Self::vehicle_pose(q, i);
        pi + self.vehicles[i].hitch * u(thi)
    }

    /// Attach point p_a = p + d u.
    pub fn attach_point(&self, q: &DVector<f64>) -> Vector2<f64> {
        let (p, th) = Self::load_pose(q);
        p + self.tow_offset * u(th)
    }

    /// The cable quantities of cable i (needs ν = (v, ω, ω_1..ω_N)).
    pub fn cable_terms(&self, q: &DVector<f64>, nu: &DVector<f64>, i: usize) -> CableTerms {
        let (p, th) = Self::load_pose(q);
        let (pi, thi) = Self::vehicle_pose(q, i);
        let d = self.tow_offset;
        let h = self.vehicles[i].hitch;
        // each angle's sine and cosine once (the same values as `u` and `n` give: this runs
        // several times per model evaluation, and its trigonometry was most of a predictor's
        // cost)
        let (sin_th, cos_th) = th.sin_cos();
        let (sin_i, cos_i) = thi.sin_cos();
        let (uu, nn, ui, ni) = (
            Vector2::new(cos_th, sin_th),
            Vector2::new(-sin_th, cos_th),
            Vector2::new(cos_i, sin_i),
            Vector2::new(-sin_i, cos_i),
        );
        let r = (pi + h * ui) - (p + d * uu);
        let (a, c, b, e) = (r.dot(&uu), r.dot(&nn), r.dot(&ui), r.dot(&ni));
        let (v, w, wi) = (nu[0], nu[1], nu[2 + i]);
        let beta = a / b;
        let gamma = d * c / b;
        let eta = -h * e / b;
        let v_i = beta * v + gamma * w + eta * wi;
        let dth = thi - th;
        let (sd, cd) = dth.sin_cos();
        // ṙ_i = v_i u_i + h_i ω_i n_i − v u − d ω n
        let a_dot = v_i * cd - h * wi * sd - v + w * c;
        let c_dot = v_i * sd + h * wi * cd - d * w - w * a;
        let b_dot = v_i - v * cd - d * w * sd + wi * e;
        let e_dot = h * wi + v * sd - d * w * cd - wi * b;
        let kappa = (v * a_dot + d * w * c_dot - h * wi * e_dot - v_i * b_dot) / b;
        CableTerms {
            r,
            len: r.norm(),
            a,
            b,
            c,
            e,
            beta,
            gamma,
            eta,
            v_i,
            kappa,
        }
    }

    /// q̇ = B(q) ν: load (v cosθ, v sinθ, ω), vehicle i (v_i cosθ_i, v_i sinθ_i, ω_i).
    pub fn qdot(&self, q: &DVector<f64>, nu: &DVector<f64>) -> DVector<f64> {
        let mut qd = DVector::zeros(self.dim_q());
        self.qdot_into(q, nu, &mut qd);
        qd
    }

    /// [`Self::qdot`] into a caller's buffer (no allocation).
    pub fn qdot_into(&self, q: &DVector<f64>, nu: &DVector<f64>, qd: &mut DVector<f64>) {
        let th = q[2];
        qd[0] = nu[0] * th.cos();
        qd[1] = nu[0] * th.sin();
        qd[2] = nu[1];
        for i in 0..self.n() {
            let t = self.cable_terms(q, nu, i);
            let thi = q[5 + 3 * i];
            qd[3 + 3 * i] = t.v_i * thi.cos();
            qd[4 + 3 * i] = t.v_i * thi.sin();
            qd[5 + 3 * i] = nu[2 + i];
        }
    }

    /// The reduced dynamics of the notes §3.3 (with the hitch offsets of `docs/model.md`): ν̇ and
    /// the cable tensions T_i (the multipliers; T_i < 0 means the taut bilateral model no longer
    /// holds). The reduced mass matrix is an arrowhead: (v, ω) couple to every ω_i through the
    /// hitch (η_i), the ω_i not to each other, so the ω̇_i are eliminated first (no allocation).
    pub fn reduced_dynamics(
        &self,
        q: &DVector<f64>,
        nu: &DVector<f64>,
        inputs: &Inputs,
        nu_dot: &mut DVector<f64>,
        tensions: &mut [f64],
    ) {
        self.reduced_dynamics_by(nu, inputs, nu_dot, tensions, |i| self.cable_terms(q, nu, i));
    }

    /// [`Self::reduced_dynamics`] from the cable terms already evaluated at (q, ν), `terms[i]`
    /// for cable i: a caller that varies only the inputs (a Jacobian's input columns) evaluates
    /// the geometry, and its trigonometry, once.
    pub fn reduced_dynamics_from(
        &self,
        terms: &[CableTerms],
        nu: &DVector<f64>,
        inputs: &Inputs,
        nu_dot: &mut DVector<f64>,
        tensions: &mut [f64],
    ) {
        self.reduced_dynamics_by(nu, inputs, nu_dot, tensions, |i| terms[i]);
    }

    fn reduced_dynamics_by(
        &self,
        nu: &DVector<f64>,
        inputs: &Inputs,
        nu_dot: &mut DVector<f64>,
        tensions: &mut [f64],
        terms: impl Fn(usize) -> CableTerms,
    ) {
        let (v, w) = (nu[0], nu[1]);
        // vehicle i: its cable terms, φ_i = f_i − c_{v,i} v_i − m_i κ_i, and its ω_i row
        // (J_i + m_i η_i²) ω̇_i + m_i η_i (β_i v̇ + γ_i ω̇) = R_i, R_i = τ_i − c_{ω,i} ω_i + η_i φ_i
        let vehicle = |i: usize| {
            let veh = &self.vehicles[i];
            let t = terms(i);
            let phi = inputs[i].0 - veh.surge_drag(t.v_i) - veh.mass * t.kappa;
            let jj = veh.inertia + veh.mass * t.eta * t.eta;
            let ri = inputs[i].1 - veh.yaw_drag(nu[2 + i]) + t.eta * phi;
            (t, phi, jj, ri)
        };
        let mut m = Matrix2::new(self.load_mass, 0.0, 0.0, self.load_inertia);
        let mut rhs = Vector2::new(-self.load_surge_drag(v), -self.load_yaw_drag(w));
        for (i, veh) in self.vehicles.iter().enumerate() {
            let (t, phi, jj, ri) = vehicle(i);
            // eliminating ω̇_i: m(1 − m η²/jj) = m J_i/jj is the vehicle's mass as the load
            // feels it through a hitch that lets it yaw
            let me = veh.mass * veh.inertia / jj;
            let s = veh.mass * t.eta / jj;
            m[(0, 0)] += me * t.beta * t.beta;
            m[(0, 1)] += me * t.beta * t.gamma;
            m[(1, 1)] += me * t.gamma * t.gamma;
            rhs[0] += t.beta * (phi - s * ri);
            rhs[1] += t.gamma * (phi - s * ri);
        }
        m[(1, 0)] = m[(0, 1)];
        let acc = m
            .try_inverse()
            .map(|mi| mi * rhs)
            .unwrap_or_else(|| Vector2::new(f64::NAN, f64::NAN));
        nu_dot[0] = acc[0];
        nu_dot[1] = acc[1];
        for (i, veh) in self.vehicles.iter().enumerate() {
            let (t, _, jj, ri) = vehicle(i);
            let lin = t.beta * acc[0] + t.gamma * acc[1];
            nu_dot[2 + i] = (ri - veh.mass * t.eta * lin) / jj;
            let vdot_i = lin + t.eta * nu_dot[2 + i] + t.kappa;
            tensions[i] = (t.len / t.b) * (inputs[i].0 - veh.surge_drag(t.v_i) - veh.mass * vdot_i);
        }
    }

    /// Holonomic cable constraints C_i = |p_i + h_i u_i − p_a|² − l_i².
    pub fn constraints(&self, q: &DVector<f64>) -> DVector<f64> {
        let pa = self.attach_point(q);
        DVector::from_iterator(
            self.n(),
            self.vehicles.iter().enumerate().map(|(i, veh)| {
                (self.hitch_point(q, i) - pa).norm_squared() - veh.cable_length * veh.cable_length
            }),
        )
    }

    /// Kinetic energy ½ q̇ᵀ G q̇ with q̇ = B ν.
    pub fn kinetic_energy(&self, q: &DVector<f64>, nu: &DVector<f64>) -> f64 {
        let mut ke = 0.5 * self.load_mass * nu[0] * nu[0] + 0.5 * self.load_inertia * nu[1] * nu[1];
        for (i, veh) in self.vehicles.iter().enumerate() {
            let t = self.cable_terms(q, nu, i);
            ke += 0.5 * veh.mass * t.v_i * t.v_i + 0.5 * veh.inertia * nu[2 + i] * nu[2 + i];
        }
        ke
    }
}

/// Default cable angles of a formation of `n` vehicles in the load frame: symmetric about the
/// load's axis, 60° apart in total for two (±30°, model notes §4.3), spread over ±35° for more.
pub fn default_cable_angles(n: usize) -> impl Iterator<Item = f64> {
    let spread = if n <= 2 { 30f64 } else { 35f64 }.to_radians();
    (0..n).map(move |i| {
        if n == 1 {
            0.0
        } else {
            spread - 2.0 * spread * i as f64 / (n as f64 - 1.0)
        }
    })
}

/// Angle wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let r = (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if r <= -std::f64::consts::PI {
        r + std::f64::consts::TAU
    } else {
        r
    }
}
