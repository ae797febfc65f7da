//! Outcomes of set-valued estimates: correct and unambiguous, ambiguous,
//! wrong, empty; set sizes.

use super::{check_index, check_states};
use crate::error::EvalError;
use contact_model::{StateIndex, StateSet};
use serde::{Deserialize, Serialize};

/// Per-state counts of set-valued estimates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SetCounts {
    /// Samples.
    pub samples: u64,
    /// The set is exactly `{truth}`.
    pub correct_unambiguous: u64,
    /// More than one state, the truth among them.
    pub ambiguous_with_truth: u64,
    /// Non-empty, without the truth.
    pub wrong: u64,
    /// The empty set.
    pub empty: u64,
    /// Sum of the set sizes.
    pub size_sum: u64,
}

impl SetCounts {
    fn add(&mut self, truth: StateIndex, set: &StateSet) {
        self.samples += 1;
        self.size_sum += set.len() as u64;
        if set.is_empty() {
            self.empty += 1;
        } else if !set.contains(truth) {
            self.wrong += 1;
        } else if set.len() == 1 {
            self.correct_unambiguous += 1;
        } else {
            self.ambiguous_with_truth += 1;
        }
    }

    fn merge(&mut self, o: &SetCounts) {
        self.samples += o.samples;
        self.correct_unambiguous += o.correct_unambiguous;
        self.ambiguous_with_truth += o.ambiguous_with_truth;
        self.wrong += o.wrong;
        self.empty += o.empty;
        self.size_sum += o.size_sum;
    }

    /// Samples whose set excludes the truth (wrong or empty).
    pub fn truth_excluded(&self) -> u64 {
        self.wrong + self.empty
    }

    /// As fractions of the samples (all zero without samples).
    pub fn fractions(&self) -> SetFractions {
        let n = self.samples.max(1) as f64;
        SetFractions {
            samples: self.samples,
            correct_unambiguous: self.correct_unambiguous as f64 / n,
            ambiguous_with_truth: self.ambiguous_with_truth as f64 / n,
            wrong: self.wrong as f64 / n,
            empty: self.empty as f64 / n,
            truth_excluded: self.truth_excluded() as f64 / n,
            mean_set_size: self.size_sum as f64 / n,
        }
    }
}

/// [`SetCounts`] as fractions of the samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetFractions {
    /// Samples.
    pub samples: u64,
    /// Fraction whose set is exactly `{truth}`.
    pub correct_unambiguous: f64,
    /// Fraction with several states, the truth among them.
    pub ambiguous_with_truth: f64,
    /// Fraction non-empty without the truth.
    pub wrong: f64,
    /// Fraction empty.
    pub empty: f64,
    /// `wrong + empty`.
    pub truth_excluded: f64,
    /// Mean number of states in the set (empty sets count 0).
    pub mean_set_size: f64,
}

/// Set-valued estimates against true states, per state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SetMetrics {
    per_state: Vec<SetCounts>,
}

impl SetMetrics {
    /// Empty metrics for `n_states` states.
    pub fn new(n_states: usize) -> Result<Self, EvalError> {
        check_states(n_states)?;
        Ok(SetMetrics {
            per_state: vec![SetCounts::default(); n_states],
        })
    }

    /// Record one sample of true state `truth` and its estimated set.
    /// States in the set past the number of states are an error.
    pub fn add(&mut self, truth: StateIndex, set: &StateSet) -> Result<(), EvalError> {
        let n = self.per_state.len();
        check_index(truth, n)?;
        if let Some(bad) = set.iter().find(|s| s.0 >= n) {
            return Err(EvalError::StateOutOfRange {
                index: bad.0,
                n_states: n,
            });
        }
        self.per_state[truth.0].add(truth, set);
        Ok(())
    }

    /// Add another's counts (same number of states).
    pub fn merge(&mut self, other: &SetMetrics) -> Result<(), EvalError> {
        if other.per_state.len() != self.per_state.len() {
            return Err(EvalError::LengthMismatch {
                what: "states of merged set metrics",
                left: self.per_state.len(),
                right: other.per_state.len(),
            });
        }
        for (a, b) in self.per_state.iter_mut().zip(&other.per_state) {
            a.merge(b);
        }
        Ok(())
    }

    /// Counts of one true state.
    pub fn state(&self, truth: StateIndex) -> &SetCounts {
        &self.per_state[truth.0]
    }

    /// Counts over all states.
    pub fn overall(&self) -> SetCounts {
        let mut all = SetCounts::default();
        for c in &self.per_state {
            all.merge(c);
        }
        all
    }

    /// Samples whose set excludes the truth: soundness violations of a
    /// method that promises the truth is always compatible.
    pub fn soundness_violations(&self) -> u64 {
        self.overall().truth_excluded()
    }

    /// A serializable summary.
    pub fn summary(&self) -> SetSummary {
        SetSummary {
            per_state: self.per_state.iter().map(SetCounts::fractions).collect(),
            overall: self.overall().fractions(),
            counts: self.overall(),
            soundness_violations: self.soundness_violations(),
        }
    }
}

/// Set metrics ready for `results.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetSummary {
    /// Per true state.
    pub per_state: Vec<SetFractions>,
    /// Over all samples.
    pub overall: SetFractions,
    /// The overall counts.
    pub counts: SetCounts,
    /// Samples whose set excludes the truth.
    pub soundness_violations: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(i: usize) -> StateIndex {
        StateIndex(i)
    }

    fn set(ix: &[usize]) -> StateSet {
        let mut m = StateSet::EMPTY;
        for &i in ix {
            m.insert(s(i));
        }
        m
    }

    #[test]
    fn set_outcomes_partition_the_samples() {
        let mut m = SetMetrics::new(3).unwrap();
        m.add(s(0), &set(&[0])).unwrap(); // correct, unambiguous
        m.add(s(0), &set(&[0, 1])).unwrap(); // ambiguous with truth
        m.add(s(0), &set(&[1, 2])).unwrap(); // wrong
        m.add(s(1), &set(&[])).unwrap(); // empty
        let c = m.overall();
        assert_eq!(
            (
                c.samples,
                c.correct_unambiguous,
                c.ambiguous_with_truth,
                c.wrong,
                c.empty
            ),
            (4, 1, 1, 1, 1)
        );
        assert_eq!(c.size_sum, 5);
        assert_eq!(m.soundness_violations(), 2);
        let f = m.summary();
        assert_eq!(f.overall.mean_set_size, 1.25);
        assert_eq!(f.per_state[0].correct_unambiguous, 1.0 / 3.0);
        assert_eq!(f.per_state[1].empty, 1.0);
        assert_eq!(f.per_state[2].samples, 0);
    }
}
