//! Hydrodynamic drag in body axes, on velocity relative to the water (Fossen's linear +
//! quadratic model). Pure f64; both plants use it.

use nalgebra::Vector2;

use crate::world::Drag;

/// Drag on a body with heading `heading`, world-frame velocity relative to the water `v_rel` and
/// yaw rate `r`: returns the world-frame force (N) at the centre of mass and the yaw torque (N m).
pub fn drag_force(d: &Drag, heading: f64, v_rel: Vector2<f64>, r: f64) -> (Vector2<f64>, f64) {
    let (s, c) = heading.sin_cos();
    // body-frame surge u and sway v
    let u = c * v_rel.x + s * v_rel.y;
    let v = -s * v_rel.x + c * v_rel.y;
    let fx = -(d.xu * u + d.xuu * u.abs() * u);
    let fy = -(d.yv * v + d.yvv * v.abs() * v);
    let n = -(d.nr * r + d.nrr * r.abs() * r);
    (Vector2::new(c * fx - s * fy, s * fx + c * fy), n)
}
