//! The reference governor (`governor`): when the law's demand is out of what taut cables and
//! the thrusters can give, the reference is retimed instead of saturating.
//!
//! The law follows the reference at a governed time τ, with τ̇ = s: position r(τ), velocity
//! s r′(τ), acceleration s² r″(τ), jerk s³ r‴(τ) (ṡ is kept slow, and left out). Each tick the
//! largest rate s in a band around the last one is taken for which the demand is within reach —
//! no cable asked beyond `t_max` for a net force the allocation cannot give, and every
//! vehicle's surge force within what its thrusters give together: the band's top first (one
//! evaluation of the law on a feasible tick), then four lower rates down to its bottom; failing
//! all, the one nearest to reach. A demand out of reach otherwise (a push, which cables cannot
//! give and a slower reference does not remove; a heading loop saturated by compass noise) is
//! not retimed. The band's top is the catch-up rate 1 + (t − τ)/`catch_time`, capped at
//! `speed_max`, approached by at most 1/`govern_time` per second; its bottom falls by at most
//! 4/`govern_time` per second, to `speed_min` (a reference at rest has no heading for the law
//! to steer to, and its cross-track and heading corrections scale with its speed). The load thus runs late where it cannot keep up (a heavy
//! barge starting from rest, a sharp turn) and catches up where it can; the run's tracking error
//! is still measured against the reference at t. Logged: `governor_rate` (s) and
//! `governor_delay` (t − τ, s).

use crate::control::{ReferenceSample, Wrench};
use crate::world::Thrusters;

/// The excess (of the allocation over `t_max`, of the thrusters over their surge range) that
/// still counts as within reach: measurement noise alone leaves a little on some ticks (RTK
/// grade, on `harbour_tow`'s 200 kg barge: governed at 0 / 0.02 / 0.05, 39.8 / 34.4 / 27.7 mm
/// settled, 23.2 mm on time; the 1000 kg barge 66.3 / 66.9 / 68.0 mm).
pub(super) const REACH_TOLERANCE: f64 = 0.05;

/// The rates tried below the band's top, as fractions of the band.
const TRIES: [f64; 4] = [0.75, 0.5, 0.25, 0.0];

/// The governed time and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Governor {
    /// The delay t − τ (s), kept rather than τ so that a reference on time is sampled at t
    /// itself, to the bit; s of the last tick; the last tick's time.
    pub delay: f64,
    pub rate: f64,
    pub last: Option<f64>,
}

impl Default for Governor {
    fn default() -> Self {
        Governor {
            delay: 0.0,
            rate: 1.0,
            last: None,
        }
    }
}

/// The governor's settings (the law's parameters, carried to the world).
#[derive(Debug, Clone, Copy)]
pub(super) struct Settings {
    pub govern_time: f64,
    pub catch_time: f64,
    pub speed_min: f64,
    pub speed_max: f64,
}

impl Governor {
    /// Moves τ to tick time `t` and returns the band of rates [bottom, top] to try.
    pub fn advance(&mut self, t: f64, set: &Settings) -> (f64, f64) {
        let Some(last) = self.last else {
            // the first tick: any rate up to the reference's own
            self.last = Some(t);
            return (set.speed_min, 1.0);
        };
        let h = (t - last).max(0.0);
        self.last = Some(t);
        if self.rate != 1.0 {
            self.delay = (self.delay + (1.0 - self.rate) * h).max(0.0);
        }
        let target = (1.0 + self.delay / set.catch_time).clamp(set.speed_min, set.speed_max);
        let up = h / set.govern_time;
        let top = if target > self.rate {
            (self.rate + up).min(target)
        } else {
            target.max(self.rate - 4.0 * up)
        };
        let bottom = (self.rate - 4.0 * up).max(set.speed_min).min(top);
        (bottom, top)
    }

    /// The candidate rates of a band: its top, then [`TRIES`] of the way down to its bottom.
    pub fn tries(band: (f64, f64)) -> impl Iterator<Item = f64> {
        let (bottom, top) = band;
        std::iter::once(top).chain(TRIES.iter().map(move |f| bottom + f * (top - bottom)))
    }

    /// τ, the governed time of the last [`Governor::advance`]'s tick (s).
    pub fn tau(&self) -> f64 {
        self.last.unwrap_or(0.0) - self.delay
    }
}

/// `r` followed at rate `s` (dτ/dt), stamped `t`: the path and heading unchanged, every
/// derivative by time scaled by its power of `s`.
pub(super) fn retimed(r: &ReferenceSample, t: f64, s: f64) -> ReferenceSample {
    let s2 = s * s;
    ReferenceSample {
        t,
        position: r.position,
        velocity: s * r.velocity,
        acceleration: s2 * r.acceleration,
        jerk: s2 * s * r.jerk,
        heading: r.heading,
        speed: s * r.speed,
        turn_rate: s * r.turn_rate,
        speed_rate: s2 * r.speed_rate,
        turn_accel: s2 * r.turn_accel,
    }
}

/// How far the surge force of the wrench `w` is beyond what the two thrusters give together,
/// over that range (0 within it). The torque is left out: the heading loop's demand is mostly
/// its own (noise on a compass saturates it as often as a turn), and a slower reference
/// relieves it little.
pub(super) fn thrust_excess(th: &Thrusters, w: &Wrench) -> f64 {
    let (lo, hi) = (2.0 * th.min, 2.0 * th.max);
    (w.force - hi).max(lo - w.force).max(0.0) / (hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::ReferenceSpec;
    use nalgebra::Vector2;

    #[test]
    fn a_retimed_sample_keeps_its_path_and_scales_its_rates() {
        let spec = ReferenceSpec::Circle {
            center: [0.0, 0.0],
            radius: 0.8,
            speed: 0.06,
            phase: 0.0,
            clockwise: false,
        };
        let r = spec.sample(3.0);
        let half = retimed(&r, 5.0, 0.5);
        assert_eq!(half.position, r.position);
        assert_eq!(half.heading, r.heading);
        assert_eq!(half.speed, 0.5 * r.speed);
        assert_eq!(half.turn_rate, 0.5 * r.turn_rate);
        // a circle at half the speed: the same curvature, a quarter of the acceleration
        assert!((half.turn_rate / half.speed - r.turn_rate / r.speed).abs() < 1e-15);
        assert_eq!(half.acceleration, 0.25 * r.acceleration);
        let stopped = retimed(&r, 5.0, 0.0);
        assert_eq!(stopped.velocity, Vector2::zeros());
        assert_eq!(stopped.heading, r.heading);
    }

    #[test]
    fn a_late_governor_catches_up_no_faster_than_its_cap() {
        let set = Settings {
            govern_time: 1.0,
            catch_time: 4.0,
            speed_min: 0.0,
            speed_max: 1.5,
        };
        let mut g = Governor::default();
        g.advance(0.0, &set);
        // held at rest for 10 s (ticks of 0.1 s): 10 s late
        for k in 1..=100 {
            g.rate = 0.0;
            g.advance(0.1 * k as f64, &set);
        }
        g.rate = 0.0;
        let mut rates = Vec::new();
        for k in 101..=800 {
            let band = g.advance(0.1 * k as f64, &set);
            g.rate = band.1;
            rates.push(g.rate);
        }
        // up by 0.1 a tick to the cap 1.5 (1 + 10/4 would be 3.5), held there while the delay
        // is above 2 s, then back to 1 as the rest of the delay decays over catch_time
        assert!((rates[14] - 1.5).abs() < 1e-12, "{:?}", &rates[..20]);
        assert!(rates.iter().all(|r| *r <= 1.5 + 1e-12));
        assert!(
            (g.rate - 1.0).abs() < 1e-3 && g.delay < 5e-3,
            "{} {}",
            g.rate,
            g.delay
        );
    }
}
