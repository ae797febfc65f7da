//! How a tracker does on labelled motions.
//!
//! * per-step misclassification over the steps with a true state (a step
//!   without a decision counts as wrong);
//! * detection delay: for each true change between two labelled steps,
//!   the steps until the decision first equals the new state (a change
//!   undetected before the truth changes again is *missed*);
//! * spurious switches: changes of the decision with no true change in the
//!   [`SWITCH_WINDOW`] steps before, per motion;
//! * non-contiguous confusions: decisions neither the true state nor
//!   contiguous with it.

use contact_core::{StateGraph, StateIndex};
use serde::{Deserialize, Serialize};

/// A decision change within this many steps after a true change is not
/// spurious.
pub const SWITCH_WINDOW: usize = 50;

/// The counts of [`TrackMetrics`], summed over motions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackMetrics {
    /// Motions.
    pub motions: usize,
    /// Steps with a true state.
    pub steps: usize,
    /// Of them misclassified.
    pub wrong: usize,
    /// True changes.
    pub changes: usize,
    /// Of them detected, and the sum of their delays in steps.
    pub detected: usize,
    /// Sum of the detection delays, steps.
    pub delay_sum: usize,
    /// Spurious switches.
    pub spurious: usize,
    /// Non-contiguous confusions.
    pub noncontiguous: usize,
}

impl TrackMetrics {
    /// Add one motion: `truth` and `decision` per step.
    pub fn add<G: StateGraph + ?Sized>(
        &mut self,
        states: &G,
        truth: &[Option<StateIndex>],
        decision: &[Option<StateIndex>],
    ) {
        self.motions += 1;
        let t_len = truth.len().min(decision.len());
        let mut last_change: Option<usize> = None;
        for t in 0..t_len {
            if let Some(s) = truth[t] {
                self.steps += 1;
                if decision[t] != Some(s) {
                    self.wrong += 1;
                    if let Some(d) = decision[t]
                        && !states.contiguous(s, d)
                    {
                        self.noncontiguous += 1;
                    }
                }
                if t > 0
                    && let Some(p) = truth[t - 1]
                    && p != s
                {
                    self.changes += 1;
                    last_change = Some(t);
                    // the delay until the decision first names the new state
                    let mut k = t;
                    while k < t_len && truth[k] == Some(s) {
                        if decision[k] == Some(s) {
                            self.detected += 1;
                            self.delay_sum += k - t;
                            break;
                        }
                        k += 1;
                    }
                }
            }
            if t > 0 && decision[t] != decision[t - 1] {
                let recent = last_change.is_some_and(|c| t - c <= SWITCH_WINDOW);
                if !recent {
                    self.spurious += 1;
                }
            }
        }
    }

    /// Misclassification per labelled step.
    pub fn misclassification(&self) -> f64 {
        self.wrong as f64 / self.steps.max(1) as f64
    }

    /// Mean detection delay of the detected changes, steps.
    pub fn mean_delay(&self) -> f64 {
        self.delay_sum as f64 / self.detected.max(1) as f64
    }

    /// Share of true changes never detected before the next.
    pub fn missed(&self) -> f64 {
        (self.changes - self.detected) as f64 / self.changes.max(1) as f64
    }

    /// Spurious switches per motion.
    pub fn spurious_per_motion(&self) -> f64 {
        self.spurious as f64 / self.motions.max(1) as f64
    }

    /// Non-contiguous confusions per labelled step.
    pub fn noncontiguous_rate(&self) -> f64 {
        self.noncontiguous as f64 / self.steps.max(1) as f64
    }
}
