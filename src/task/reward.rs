//! The task's reward: its five terms ([`RewardTerms`]), their [`Weights`], and the length
//! scale that makes the tracking term mean the same at every size of world
//! ([`tracking_scale`]).
//!
//! Per step `r = w_tracking · b − (w_effort u + w_slack s + w_snap k + w_collision c)`, with the
//! tracking bonus `b = 1 / (1 + (e/ℓ)²)` in (0, 1] (e the load's distance from its reference,
//! ℓ the world's tracking scale), so a step is worth at most `w_tracking` and an episode that
//! ends early forfeits the bonus of the steps it did not run: a learner is never paid to end
//! an episode (a reward ≤ 0 everywhere pays a policy that leaves the tank at once). The bonus
//! is heavy-tailed (it falls as ℓ²/e², not as a Gaussian), so a policy far from the reference
//! still sees which way is better.

use super::TaskError;
use crate::world::Model;

/// The weights of the reward's five terms (see this module's docs); each a finite
/// number ≥ 0. [`Weights::default`] is the task's own reward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Of the tracking bonus b = 1/(1 + (e/ℓ)²); default 1.
    pub tracking: f64,
    /// Of the mean squared normalised thrust u; default 0.05.
    pub effort: f64,
    /// Of the fraction of cables slack; default 0.1.
    pub slack: f64,
    /// Of each snap (a slack cable coming taut) in the step; default 0.1.
    pub snap: f64,
    /// Of each contact onset in the step; default 1.
    pub collision: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            tracking: 1.0,
            effort: 0.05,
            slack: 0.1,
            snap: 0.1,
            collision: 1.0,
        }
    }
}

impl Weights {
    /// The weights' names, as [`Weights::set`] (and Python's `reward_weights`) take them.
    pub const KEYS: [&'static str; 5] = ["tracking", "effort", "slack", "snap", "collision"];

    /// Sets the weight named `key` to `value`: [`TaskError::Weight`] unless `value` is finite
    /// and ≥ 0 (checked first), [`TaskError::UnknownWeight`] for a name not in
    /// [`Weights::KEYS`].
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), TaskError> {
        if !value.is_finite() || value < 0.0 {
            return Err(TaskError::Weight {
                key: key.to_string(),
                value,
            });
        }
        let w = match key {
            "tracking" => &mut self.tracking,
            "effort" => &mut self.effort,
            "slack" => &mut self.slack,
            "snap" => &mut self.snap,
            "collision" => &mut self.collision,
            _ => return Err(TaskError::UnknownWeight(key.to_string())),
        };
        *w = value;
        Ok(())
    }

    /// The reward of a step with terms `t` (see this module's docs).
    pub fn reward(&self, t: &RewardTerms) -> f64 {
        self.tracking * t.tracking
            - (self.effort * t.effort
                + self.slack * t.slack
                + self.snap * t.snap
                + self.collision * t.collision)
    }
}

/// The terms of a step's reward, unweighted (see this module's docs): what a learner's
/// logs show beside the reward, and what a reward of one's own is built from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RewardTerms {
    /// b = 1/(1 + (e/ℓ)²): the tracking bonus, 1 on the reference, ½ at e = ℓ, 0 when e is not
    /// finite.
    pub tracking: f64,
    /// u: the mean over thrusters of (set point / largest |limit|)² (1 when not finite).
    pub effort: f64,
    /// s: the fraction of cables slack.
    pub slack: f64,
    /// k: the snaps during the step.
    pub snap: f64,
    /// c: the contact onsets during the step.
    pub collision: f64,
}

/// The tracking bonus of a load `error` m from its reference at tracking scale `scale` m.
pub fn tracking_bonus(error: f64, scale: f64) -> f64 {
    if error.is_finite() {
        let q = error / scale;
        1.0 / (1.0 + q * q)
    } else {
        0.0
    }
}

/// The world's tracking scale ℓ (m): a tenth of the mean cable length (3 cm on the paper tank,
/// 1 m on the harbour tow), the distance at which the tracking bonus is halved. Cables set the
/// size of a formation, so the bonus asks the same precision, relative to the formation, of a
/// tank and of a harbour.
pub fn tracking_scale(model: &Model) -> f64 {
    let v = &model.plant_info().vehicles;
    let mean = v.iter().map(|v| v.cable_length).sum::<f64>() / v.len().max(1) as f64;
    0.1 * mean
}
