//! The heading each vehicle steers to and the loop that steers it there: the cable-angle law
//! ([`CableAngleLaw`], notes §4.3) and the linear heading controller ([`heading_torque`]), which
//! `kinematic`, `tension_allocation` and `geometric_recovery` use too.

use nalgebra::Vector2;

use crate::control::{wrap_angle, BodyMeasurement};

/// Cable-angle regulation (model notes §4.3): the vehicle heading that makes its cable angle φ_i
/// (in the load frame) converge to φ_i* at rate `k_phi`, given the load's surge `v`, yaw rate `w`
/// and tow offset `d`, from ψ̇_i = [(v_a·ρ_i) tan ε_i − v_a·n(ψ_i)]/l_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableAngleLaw {
    /// Convergence rate of the cable angle φ_i towards φ_i* (1/s).
    pub k_phi: f64,
    /// Clip on the vehicle–cable angle ε_i (rad).
    pub eps_max: f64,
    /// Attach-point speed along the cable (m/s) below which the vehicle is held parallel to the
    /// load instead.
    pub v_min: f64,
}

/// What [`CableAngleLaw::heading`] asks of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableHeading {
    /// Desired heading θ_i^d (rad).
    pub heading: f64,
    /// The cable's desired rate ψ̇_i^d (rad/s), fed forward as the heading's rate.
    pub rate: f64,
    /// The attach point moved along the cable slower than `v_min`, so that the cable could not
    /// steer the vehicle and the heading is the load's (the law's blind spot: a vehicle swung
    /// out past acos(v_min/v) stays there).
    pub slow: bool,
    /// The vehicle's speed across its cable (m/s, along the cable's left normal) at which the
    /// cable angle would follow the law: l ψ̇_i^d + v_a·n(ψ_i), v_a the attach point's velocity.
    pub cross: f64,
}

impl CableAngleLaw {
    /// The heading law for the cable vector `r` (attach point → vehicle), towards the nominal
    /// angle φ_i* moving at φ̇_i* (0 for a fixed formation).
    pub fn heading(
        &self,
        r: Vector2<f64>,
        th: f64,
        v: f64,
        w: f64,
        d: f64,
        (phi_star, phi_star_rate): (f64, f64),
    ) -> CableHeading {
        let len = r.norm();
        let psi = r.y.atan2(r.x);
        let phi = wrap_angle(psi - th);
        let psid_d = w + phi_star_rate - self.k_phi * wrap_angle(phi - phi_star);
        let along = v * phi.cos() + d * w * phi.sin();
        let slow = along < self.v_min;
        let cross = len * psid_d - v * phi.sin() + d * w * phi.cos();
        let eps = if slow {
            -phi // too slow to steer by the cable: stay parallel to the load
        } else {
            (cross / along).atan().clamp(-self.eps_max, self.eps_max)
        };
        CableHeading {
            heading: psi + eps,
            rate: psid_d,
            slow,
            cross,
        }
    }
}

/// The linear heading controller (notes §4.3): τ = J[θ̈_d − k_d(ω − θ̇_d) − k_p wrap(θ − θ_d)] + c_ω ω
/// with k_p = ω_n², k_d = 2ζω_n.
pub fn heading_torque(
    inertia: f64,
    drag_w: f64,
    omega_n: f64,
    zeta: f64,
    m: &BodyMeasurement,
    (th_d, thd_d, thdd_d): (f64, f64, f64),
) -> f64 {
    let (kp, kd) = (omega_n * omega_n, 2.0 * zeta * omega_n);
    inertia * (thdd_d - kd * (m.yaw_rate - thd_d) - kp * wrap_angle(m.heading - th_d))
        + drag_w * m.yaw_rate
}
