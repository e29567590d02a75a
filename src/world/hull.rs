//! Hull geometry (parry2d, f64) for validation and the separation metric: overlap and distance of
//! two hulls, a hull's bounding box and radius. The plant builds its own colliders from the same
//! [`Hull`] description.

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::{distance, intersection_test};
use parry2d_f64::shape::{Ball, Capsule, Cuboid, Shape};

use super::{Hull, Pose2};

pub(super) fn with_shape<R>(hull: &Hull, f: impl FnOnce(&dyn Shape) -> R) -> R {
    match *hull {
        Hull::Box { length, width } => f(&Cuboid::new(Vector::new(length / 2.0, width / 2.0))),
        Hull::Capsule { length, width } => {
            let r = width / 2.0;
            f(&Capsule::new_x((length / 2.0 - r).max(0.0), r))
        }
        Hull::Circle { radius } => f(&Ball::new(radius)),
    }
}

fn pose(p: &Pose2) -> Pose {
    Pose::new(Vector::new(p.x, p.y), p.heading)
}

/// Whether two hulls at the given poses overlap (touching counts).
pub fn hulls_overlap(a: &Hull, pa: &Pose2, b: &Hull, pb: &Pose2) -> bool {
    with_shape(a, |sa| {
        with_shape(b, |sb| {
            intersection_test(&pose(pa), sa, &pose(pb), sb)
                .map(|r| r.intersecting)
                .unwrap_or(false)
        })
    })
}

/// Distance between two hulls at the given poses (m); 0 when they touch or overlap.
pub fn hull_distance(a: &Hull, pa: &Pose2, b: &Hull, pb: &Pose2) -> f64 {
    with_shape(a, |sa| {
        with_shape(b, |sb| {
            // every hull is convex, which parry's dispatcher always supports
            distance(&pose(pa), sa, &pose(pb), sb)
                .map(|d| d.distance)
                .unwrap_or(0.0)
        })
    })
}

/// Radius of the smallest centred disc holding the hull (m): the centres of two hulls closer
/// than the sum of their radii may have hulls that touch.
pub fn hull_radius(h: &Hull) -> f64 {
    match *h {
        Hull::Box { length, width } => 0.5 * length.hypot(width),
        Hull::Capsule { length, .. } => 0.5 * length,
        Hull::Circle { radius } => radius,
    }
}

/// World-frame bounding box [xmin, ymin, xmax, ymax] of a hull at a pose.
pub fn hull_aabb(h: &Hull, p: &Pose2) -> [f64; 4] {
    with_shape(h, |s| {
        let b = s.compute_aabb(&pose(p));
        [b.mins.x, b.mins.y, b.maxs.x, b.maxs.y]
    })
}
