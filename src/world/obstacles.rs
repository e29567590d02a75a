//! Static obstacles in the water (`[[obstacles]]`: buoys, piers, a channel's banks): the spec,
//! its rules, and the geometry the plant, the metrics and the controllers share — each
//! obstacle as a parry shape built once, and a hull's clearance to the nearest one. The plant
//! makes them colliders (`src/physics/build.rs`); the model and checks are in `docs/sea.md`.

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::distance;
use parry2d_f64::shape::SharedShape;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::hull::{hull_radius, with_shape};
use super::{Hull, Pose2};

/// Largest number of obstacles (each is a collider, and a distance per body at the log rate).
pub const MAX_OBSTACLES: usize = 1024;

/// Largest number of corners of a polygon obstacle.
pub const MAX_POLYGON_POINTS: usize = 64;

/// A static obstacle, world frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// A disc (a buoy, a pile).
    Circle {
        /// Centre [x, y] (m).
        #[serde(deserialize_with = "super::exact")]
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
    },
    /// A rectangle (a pier, a pontoon, a bank).
    Box {
        /// Centre [x, y] (m).
        #[serde(deserialize_with = "super::exact")]
        center: [f64; 2],
        /// Size [length along its axis, width] (m).
        #[serde(deserialize_with = "super::exact")]
        size: [f64; 2],
        /// Its axis's angle (rad, counter-clockwise from east); 0 when omitted.
        #[serde(default)]
        angle: f64,
    },
    /// A convex polygon, its corners [[x, y], …] (m) in order (either way round).
    Polygon {
        /// The corners, 3 to 64 of them.
        points: Vec<[f64; 2]>,
    },
}

impl Obstacle {
    /// The `shape` tag.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Circle { .. } => "circle",
            Obstacle::Box { .. } => "box",
            Obstacle::Polygon { .. } => "polygon",
        }
    }

    /// The corners of its outline (a circle's as a 48-gon), for drawings.
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match self {
            Obstacle::Circle { center, radius } => (0..48)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 48.0;
                    [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
                })
                .collect(),
            Obstacle::Box {
                center,
                size,
                angle,
            } => {
                let (s, c) = angle.sin_cos();
                [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
                    .iter()
                    .map(|(a, b)| {
                        let (x, y) = (0.5 * a * size[0], 0.5 * b * size[1]);
                        [center[0] + c * x - s * y, center[1] + s * x + c * y]
                    })
                    .collect()
            }
            Obstacle::Polygon { points } => points.clone(),
        }
    }
}

/// A checked obstacle as parry sees it: its shape and pose, built once.
#[derive(Clone)]
pub struct ObstacleShape {
    shape: SharedShape,
    pose: Pose,
    /// Centre and radius of a disc holding it (a cheap lower bound of distances).
    center: [f64; 2],
    radius: f64,
}

impl std::fmt::Debug for ObstacleShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObstacleShape")
            .field("center", &self.center)
            .field("radius", &self.radius)
            .finish()
    }
}

impl ObstacleShape {
    /// The shape of an obstacle that passed `validate`.
    pub fn new(o: &Obstacle) -> Self {
        let (shape, pose) = match o {
            Obstacle::Circle { center, radius } => (
                SharedShape::ball(*radius),
                Pose::new(Vector::new(center[0], center[1]), 0.0),
            ),
            Obstacle::Box {
                center,
                size,
                angle,
            } => (
                SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0),
                Pose::new(Vector::new(center[0], center[1]), *angle),
            ),
            Obstacle::Polygon { points } => {
                let pts: Vec<Vector> = ccw(points)
                    .iter()
                    .map(|p| Vector::new(p[0], p[1]))
                    .collect();
                let poly = SharedShape::convex_polyline(pts)
                    .expect("a polygon the rules found convex and not degenerate");
                (poly, Pose::new(Vector::new(0.0, 0.0), 0.0))
            }
        };
        let outline = o.outline();
        let n = outline.len() as f64;
        let center = [
            outline.iter().map(|p| p[0]).sum::<f64>() / n,
            outline.iter().map(|p| p[1]).sum::<f64>() / n,
        ];
        let radius = match o {
            Obstacle::Circle { radius, .. } => *radius,
            _ => outline
                .iter()
                .map(|p| (p[0] - center[0]).hypot(p[1] - center[1]))
                .fold(0.0, f64::max),
        };
        ObstacleShape {
            shape,
            pose,
            center,
            radius,
        }
    }

    /// The parry shape and its pose (for the plant's collider).
    pub fn parts(&self) -> (SharedShape, Pose) {
        (self.shape.clone(), self.pose)
    }

    /// Distance (m) from a hull at `pose` to this obstacle; 0 when they touch or overlap.
    pub fn distance(&self, hull: &Hull, pose: &Pose2) -> f64 {
        with_shape(hull, |h| {
            distance(
                &Pose::new(Vector::new(pose.x, pose.y), pose.heading),
                h,
                &self.pose,
                &*self.shape.0,
            )
            .map(|d| d.distance)
            .unwrap_or(0.0)
        })
    }

    /// A lower bound of [`ObstacleShape::distance`] from the discs holding both.
    fn bound(&self, hull_r: f64, pose: &Pose2) -> f64 {
        (pose.x - self.center[0]).hypot(pose.y - self.center[1]) - hull_r - self.radius
    }
}

/// A hull's clearance (m) to the nearest of `obstacles`: infinite with none, 0 on contact.
/// The exact distance is computed only where the discs holding both could beat the best so far.
pub fn clearance(obstacles: &[ObstacleShape], hull: &Hull, pose: &Pose2) -> f64 {
    let r = hull_radius(hull);
    let mut best = f64::INFINITY;
    for o in obstacles {
        if o.bound(r, pose) < best {
            best = best.min(o.distance(hull, pose));
        }
    }
    best
}

/// The points counter-clockwise (reversed when given clockwise).
fn ccw(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    if signed_area(points) < 0.0 {
        p.reverse();
    }
    p
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
}

/// The rules of `[[obstacles]]`: (field path, rule) pairs.
pub(super) fn validate(obstacles: &[Obstacle], o: &mut Vec<(String, String)>) {
    if obstacles.len() > MAX_OBSTACLES {
        o.push((
            "obstacles".into(),
            format!(
                "at most {MAX_OBSTACLES} obstacles (got {})",
                obstacles.len()
            ),
        ));
        return;
    }
    for (i, ob) in obstacles.iter().enumerate() {
        let p = format!("obstacles[{i}]");
        let finite = |o: &mut Vec<(String, String)>, f: &str, v: &[f64]| {
            if v.iter().any(|x| !x.is_finite()) {
                o.push((format!("{p}.{f}"), format!("must be finite (got {v:?})")));
            }
        };
        match ob {
            Obstacle::Circle { center, radius } => {
                finite(o, "center", center);
                if !(radius.is_finite() && *radius > 0.0) {
                    o.push((
                        format!("{p}.radius"),
                        format!("must be a finite number > 0 (got {radius})"),
                    ));
                }
            }
            Obstacle::Box {
                center,
                size,
                angle,
            } => {
                finite(o, "center", center);
                finite(o, "angle", &[*angle]);
                if !size.iter().all(|s| s.is_finite() && *s > 0.0) {
                    o.push((
                        format!("{p}.size"),
                        format!("both sides must be finite numbers > 0 (got {size:?})"),
                    ));
                }
            }
            Obstacle::Polygon { points } => {
                if !(3..=MAX_POLYGON_POINTS).contains(&points.len()) {
                    o.push((
                        format!("{p}.points"),
                        format!(
                            "a polygon needs 3 to {MAX_POLYGON_POINTS} corners (got {})",
                            points.len()
                        ),
                    ));
                    continue;
                }
                if points.iter().flatten().any(|x| !x.is_finite()) {
                    o.push((format!("{p}.points"), "must be finite".into()));
                    continue;
                }
                if let Some(why) = not_convex(points) {
                    o.push((format!("{p}.points"), why));
                }
            }
        }
    }
}

/// Why the corners do not make a convex polygon with area, if they do not.
fn not_convex(p: &[[f64; 2]]) -> Option<String> {
    let n = p.len();
    let area = signed_area(p);
    let scale = p
        .iter()
        .map(|q| q[0].abs().max(q[1].abs()))
        .fold(0.0, f64::max)
        .max(1e-300);
    if area.abs() <= 1e-12 * scale * scale {
        return Some("the corners enclose no area".into());
    }
    for i in 0..n {
        let (a, b, c) = (p[i], p[(i + 1) % n], p[(i + 2) % n]);
        let turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if turn * area.signum() <= 0.0 {
            return Some(format!(
                "must be convex, its corners in order: the turn at corner {} is not the same \
                 way as the polygon's (split a concave outline into convex polygons)",
                (i + 1) % n
            ));
        }
    }
    None
}
