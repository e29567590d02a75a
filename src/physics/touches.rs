//! Which colliders touch after a step, and how many pairs started touching (the collisions),
//! read from Rapier's narrow phase into bitsets allocated once.

use rapier2d_f64::prelude::*;

/// Which colliders touch, and collisions: a pair touches when one of its contact points is at or
/// inside contact (distance ≤ 0) or the solver pushed on it this step. Pairs merely inside
/// Rapier's prediction distance (2 cm; speculative contacts with no impulse) do not, so hulls
/// that pass close are no collision. A collision starts with a touch and lasts until the pair
/// leaves the prediction distance, so a hull's rebounds off what it hit are the same collision.
/// Bitsets over collider indices, allocated once.
pub(super) struct Touches {
    /// Collider index bound (arena indices are below it).
    n: usize,
    now: Vec<u64>,
    before: Vec<u64>,
    /// Per collider: whether it touches anything this step.
    collider: Vec<bool>,
    /// Per collider: whether it is an obstacle.
    obstacle: Vec<bool>,
}

impl Touches {
    /// Over collider indices below `n`, of which `obstacles` are the obstacles'.
    pub(super) fn new(n: usize, obstacles: &[ColliderHandle]) -> Self {
        let words = (n * n).div_ceil(64);
        let mut obstacle = vec![false; n];
        for &o in obstacles {
            obstacle[index(o)] = true;
        }
        Touches {
            n,
            now: vec![0; words],
            before: vec![0; words],
            collider: vec![false; n],
            obstacle,
        }
    }

    /// Reads the narrow phase after a step; returns the number of pairs that started touching,
    /// and of those the pairs with an obstacle.
    pub(super) fn update(&mut self, narrow: &NarrowPhase) -> (u32, u32) {
        let mut obstacle_onsets = 0;
        std::mem::swap(&mut self.now, &mut self.before);
        self.now.fill(0);
        self.collider.fill(false);
        for pair in narrow.contact_pairs() {
            let (a, b) = (index(pair.collider1), index(pair.collider2));
            if a >= self.n || b >= self.n {
                continue;
            }
            let bit = a.min(b) * self.n + a.max(b);
            let (word, mask) = (bit / 64, 1 << (bit % 64));
            let touching = pair.total_impulse_magnitude() > 0.0
                || pair
                    .manifolds()
                    .iter()
                    .any(|m| m.points.iter().any(|c| c.dist <= 0.0));
            let in_reach = pair.manifolds().iter().any(|m| !m.points.is_empty());
            if touching {
                self.collider[a] = true;
                self.collider[b] = true;
            }
            if touching || (in_reach && self.before[word] & mask != 0) {
                self.now[word] |= mask;
                if self.before[word] & mask == 0 && (self.obstacle[a] || self.obstacle[b]) {
                    obstacle_onsets += 1;
                }
            }
        }
        let all = self
            .now
            .iter()
            .zip(&self.before)
            .map(|(n, b)| (n & !b).count_ones())
            .sum();
        (all, obstacle_onsets)
    }

    pub(super) fn touching(&self, c: ColliderHandle) -> bool {
        self.collider.get(index(c)).copied().unwrap_or(false)
    }
}

fn index(c: ColliderHandle) -> usize {
    c.into_raw_parts().0 as usize
}
