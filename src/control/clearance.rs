//! Keeping hulls apart: how far a vehicle may turn towards the heading its law asks for before
//! its hull comes within a margin of another vehicle's. Six boats on one tow point sit a few
//! centimetres apart, and a hull yawed across its cable sweeps its bow into its neighbour's
//! (the standard suite's six-vehicle turns); the heading loop is given the last heading on the
//! way that stays clear. Each hull is the stadium of [`HullOutline`], turning about its hitch
//! (which its cable holds), against the others where they were measured.

use nalgebra::Vector2;

use super::{wrap_angle, HullOutline};
use crate::geometry::u;

/// A hull at a pose: its stadium's segment and radius in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Placed {
    /// One end of the stadium's centre segment (m, world frame).
    pub a: Vector2<f64>,
    /// The other end of the stadium's centre segment (m, world frame).
    pub b: Vector2<f64>,
    /// The stadium's radius about its segment (m).
    pub radius: f64,
}

impl Placed {
    /// `outline` with its centre at `centre`, heading `heading`.
    pub fn new(outline: &HullOutline, centre: Vector2<f64>, heading: f64) -> Self {
        let half = outline.half_length * u(heading);
        Placed {
            a: centre - half,
            b: centre + half,
            radius: outline.radius,
        }
    }

    /// The distance between the two hulls' outlines (m; negative where they overlap).
    pub fn gap(&self, other: &Placed) -> f64 {
        segment_distance(self.a, self.b, other.a, other.b) - self.radius - other.radius
    }
}

fn point_segment(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - a - t * ab).norm()
}

/// The distance between segments [a0, a1] and [b0, b1].
pub fn segment_distance(
    a0: Vector2<f64>,
    a1: Vector2<f64>,
    b0: Vector2<f64>,
    b1: Vector2<f64>,
) -> f64 {
    let (da, db) = (a1 - a0, b1 - b0);
    let cross = |p: Vector2<f64>, q: Vector2<f64>| p.x * q.y - p.y * q.x;
    let den = cross(da, db);
    if den != 0.0 {
        let w = b0 - a0;
        let (s, t) = (cross(w, db) / den, cross(w, da) / den);
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            return 0.0; // they cross
        }
    }
    point_segment(a0, b0, b1)
        .min(point_segment(a1, b0, b1))
        .min(point_segment(b0, a0, a1))
        .min(point_segment(b1, a0, a1))
}

/// Whether hull `o` lies within `margin` of a hull with `outline` turning about its `hitch`
/// (`hitch_offset` along its axis), whatever its heading: such a hull stays within
/// |h| + half length + radius of its hitch. The cheap test that spares a spread-out team the
/// sweep.
pub fn within_reach(
    outline: &HullOutline,
    hitch: Vector2<f64>,
    hitch_offset: f64,
    o: &Placed,
    margin: f64,
) -> bool {
    let reach = hitch_offset.abs() + outline.half_length + outline.radius;
    let other = 0.5 * (o.b - o.a).norm() + o.radius;
    let r = reach + other + margin;
    (0.5 * (o.a + o.b) - hitch).norm_squared() < r * r
}

/// A vehicle's hull turning about its hitch, against the other hulls within its reach.
pub struct Turning<'a> {
    /// The turning vehicle's hull outline.
    pub outline: HullOutline,
    /// The hitch in the world frame (m), and where it sits on the vehicle's axis (m, + ahead).
    pub hitch: Vector2<f64>,
    /// The hitch's position on the vehicle's axis from the hull centre (m, + ahead).
    pub hitch_offset: f64,
    /// The other vehicles' hulls within reach ([`within_reach`]), where they were measured.
    pub others: &'a [Placed],
    /// The gap to keep (m).
    pub margin: f64,
}

impl Turning<'_> {
    /// The smallest gap to another hull with the vehicle at `heading` (infinite when there is
    /// none).
    pub fn gap(&self, heading: f64) -> f64 {
        let mut me = Placed::new(
            &self.outline,
            self.hitch - self.hitch_offset * u(heading),
            heading,
        );
        // only the part ahead of the hitch, which leads the turn (all of it for a stern
        // hitch): checking a centre-hitched hull's stern too held its turn whenever either
        // neighbour was near, and six such vehicles lost their fan (docs/controllers.md)
        if self.hitch_offset > -self.outline.half_length {
            me.a = self.hitch;
        }
        self.others
            .iter()
            .map(|o| me.gap(o))
            .fold(f64::INFINITY, f64::min)
    }

    /// The heading to steer to instead of `target`, and whether it differs: turning from
    /// the measured heading `now` towards `target` in steps of at most `step` (rad), the last heading before the
    /// hull would come within `margin` of another. Already within the margin, it turns
    /// `step` away from the nearer hull (the side that opens the gap).
    pub fn heading(&self, now: f64, target: f64, step: f64) -> (f64, bool) {
        if self.others.is_empty() {
            return (target, false);
        }
        if self.gap(now) < self.margin {
            let away = if self.gap(now + step) >= self.gap(now - step) {
                step
            } else {
                -step
            };
            return (now + away, true);
        }
        let delta = wrap_angle(target - now);
        let k = (delta.abs() / step).ceil().max(1.0) as usize;
        let mut last = now;
        for s in 1..=k {
            let h = now + delta * s as f64 / k as f64;
            if self.gap(h) < self.margin {
                return (last, true);
            }
            last = h;
        }
        (target, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_crossing_touching_and_apart() {
        let v = Vector2::new;
        assert_eq!(
            segment_distance(v(-1.0, 0.0), v(1.0, 0.0), v(0.0, -1.0), v(0.0, 1.0)),
            0.0
        );
        assert!(
            (segment_distance(v(0.0, 0.0), v(1.0, 0.0), v(0.0, 0.5), v(1.0, 0.5)) - 0.5).abs()
                < 1e-15
        );
        assert!(
            (segment_distance(v(0.0, 0.0), v(1.0, 0.0), v(2.0, 1.0), v(3.0, 1.0)) - 2f64.sqrt())
                .abs()
                < 1e-15
        );
    }

    #[test]
    fn a_hull_turning_towards_its_neighbour_stops_short_of_it() {
        // two 12 × 4 cm boats side by side, 7 cm apart, hitched at their sterns; the first asked
        // to turn 60° towards the second
        let o = HullOutline {
            half_length: 0.06,
            radius: 0.02,
        };
        let (hitch, far) = (
            Vector2::new(0.0, 0.0),
            Placed::new(&o, Vector2::new(0.0, 1.0), 0.0),
        );
        let others = [Placed::new(&o, Vector2::new(0.06, -0.07), 0.0)];
        assert!(within_reach(&o, hitch, -0.06, &others[0], 0.01));
        assert!(!within_reach(&o, hitch, -0.06, &far, 0.01));
        let t = Turning {
            outline: o,
            hitch: Vector2::new(0.0, 0.0),
            hitch_offset: -0.06,
            others: &others,
            margin: 0.01,
        };
        let (h, clipped) = t.heading(0.0, -60f64.to_radians(), 2f64.to_radians());
        assert!(clipped);
        assert!(h < 0.0 && h > -60f64.to_radians(), "{h}");
        assert!(t.gap(h) >= 0.01 && t.gap(h - 2f64.to_radians()) < 0.01 + 1e-3);
        // turning away is free
        assert_eq!(t.heading(0.0, 0.5, 2f64.to_radians()), (0.5, false));
    }
}
