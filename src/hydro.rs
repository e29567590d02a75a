//! Hydrodynamic drag in body axes, on velocity relative to the water (Fossen's linear +
//! quadratic model), and the anisotropic remainder of the added mass. Pure f64; both plants use
//! the drag.

use nalgebra::Vector2;

use crate::world::{AddedMass, Drag};

/// A world-frame vector in the body frame of a hull with heading `heading` (surge, sway).
pub fn to_body(heading: f64, w: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = heading.sin_cos();
    Vector2::new(c * w.x + s * w.y, -s * w.x + c * w.y)
}

/// A body-frame vector of a hull with heading `heading` in the world frame.
pub fn to_world(heading: f64, b: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = heading.sin_cos();
    Vector2::new(c * b.x - s * b.y, s * b.x + c * b.y)
}

/// Drag on a body with heading `heading`, world-frame velocity relative to the water `v_rel` and
/// yaw rate `r`: returns the world-frame force (N) at the centre of mass and the yaw torque (N m).
pub fn drag_force(d: &Drag, heading: f64, v_rel: Vector2<f64>, r: f64) -> (Vector2<f64>, f64) {
    // body-frame surge u and sway v
    let b = to_body(heading, v_rel);
    let (u, v) = (b.x, b.y);
    let fx = -(d.xu * u + d.xuu * u.abs() * u);
    let fy = -(d.yv * v + d.yvv * v.abs() * v);
    let n = -(d.nr * r + d.nrr * r.abs() * r);
    (to_world(heading, Vector2::new(fx, fy)), n)
}

/// The anisotropic remainder of the added mass (see [`AddedMass`]): with Δ = (surge − sway)/2,
/// the body velocity `uv` = (u, v) relative to the water, its rate `uv_dot` = (u̇, v̇) and the
/// yaw rate r, X = −Δ(u̇ + v r), Y = Δ(v̇ − u r) and the Munk moment N = 2Δ·u·v (Fossen's
/// C_A(ν) with X_u̇ = −surge, Y_v̇ = −sway; the mean m_a is in the rigid mass, whose Coriolis
/// terms the engine integrates). Returns the world force and the torque; zero when off.
pub fn added_mass_force(
    a: &AddedMass,
    heading: f64,
    uv: Vector2<f64>,
    uv_dot: Vector2<f64>,
    r: f64,
) -> (Vector2<f64>, f64) {
    let d = a.delta();
    let fb = Vector2::new(-d * (uv_dot.x + uv.y * r), d * (uv_dot.y - uv.x * r));
    (to_world(heading, fb), 2.0 * d * uv.x * uv.y)
}
