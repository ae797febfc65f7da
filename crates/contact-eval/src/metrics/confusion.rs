//! The confusion matrix in the paper's orientation and its rates.

use super::{Rates, check_index, check_states};
use crate::error::EvalError;
use contact_model::{StateIndex, States};
use serde::{Deserialize, Serialize};

/// Counts of decisions against true states.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfusionMatrix {
    n: usize,
    /// `counts[decision * n + truth]`.
    counts: Vec<u64>,
    /// Samples of each true state without a decision.
    undecided: Vec<u64>,
}

impl ConfusionMatrix {
    /// An empty matrix for `n_states` states.
    pub fn new(n_states: usize) -> Result<Self, EvalError> {
        check_states(n_states)?;
        Ok(ConfusionMatrix {
            n: n_states,
            counts: vec![0; n_states * n_states],
            undecided: vec![0; n_states],
        })
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// Record one sample of true state `truth` and its decision.
    pub fn add(
        &mut self,
        truth: StateIndex,
        decision: Option<StateIndex>,
    ) -> Result<(), EvalError> {
        check_index(truth, self.n)?;
        match decision {
            Some(d) => {
                check_index(d, self.n)?;
                self.counts[d.0 * self.n + truth.0] += 1;
            }
            None => self.undecided[truth.0] += 1,
        }
        Ok(())
    }

    /// Add another matrix's counts (same number of states).
    pub fn merge(&mut self, other: &ConfusionMatrix) -> Result<(), EvalError> {
        if other.n != self.n {
            return Err(EvalError::LengthMismatch {
                what: "states of merged confusion matrices",
                left: self.n,
                right: other.n,
            });
        }
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a += b;
        }
        for (a, b) in self.undecided.iter_mut().zip(&other.undecided) {
            *a += b;
        }
        Ok(())
    }

    /// Samples of true state `truth` decided as `decision`.
    pub fn count(&self, decision: StateIndex, truth: StateIndex) -> u64 {
        self.counts[decision.0 * self.n + truth.0]
    }

    /// Samples of true state `truth` without a decision.
    pub fn undecided(&self, truth: StateIndex) -> u64 {
        self.undecided[truth.0]
    }

    /// Samples of true state `truth`.
    pub fn column_total(&self, truth: StateIndex) -> u64 {
        (0..self.n)
            .map(|d| self.counts[d * self.n + truth.0])
            .sum::<u64>()
            + self.undecided[truth.0]
    }

    /// All samples.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.undecided.iter().sum::<u64>()
    }

    /// Percent of each column: `m[decision][truth]`, the paper's layout. A
    /// column without samples is all zeros.
    pub fn percent(&self) -> Vec<Vec<f64>> {
        let totals: Vec<u64> = (0..self.n)
            .map(|t| self.column_total(StateIndex(t)))
            .collect();
        (0..self.n)
            .map(|d| {
                (0..self.n)
                    .map(|t| {
                        if totals[t] == 0 {
                            0.0
                        } else {
                            100.0 * self.counts[d * self.n + t] as f64 / totals[t] as f64
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Percent of each column without a decision.
    pub fn undecided_percent(&self) -> Vec<f64> {
        (0..self.n)
            .map(|t| {
                let total = self.column_total(StateIndex(t));
                if total == 0 {
                    0.0
                } else {
                    100.0 * self.undecided[t] as f64 / total as f64
                }
            })
            .collect()
    }

    fn column_totals(&self) -> Vec<u64> {
        (0..self.n)
            .map(|t| self.column_total(StateIndex(t)))
            .collect()
    }

    /// Misclassification: the decision is not the true state (undecided
    /// counts as misclassified).
    pub fn misclassification(&self) -> Rates {
        let wrong: Vec<u64> = (0..self.n)
            .map(|t| self.column_total(StateIndex(t)) - self.counts[t * self.n + t])
            .collect();
        Rates::from_counts(&wrong, &self.column_totals())
    }

    /// Samples without a decision, as a rate.
    pub fn undecided_rate(&self) -> Rates {
        Rates::from_counts(&self.undecided, &self.column_totals())
    }

    /// Non-contiguous confusion: the decision is a state other than the
    /// truth and not contiguous with it ([`States::contiguous`]): the
    /// serious errors of the paper's section 3.3. `states` must be the
    /// task's states (same count).
    pub fn non_contiguous(&self, states: &States) -> Result<Rates, EvalError> {
        if states.len() != self.n {
            return Err(EvalError::LengthMismatch {
                what: "states of the task and of the confusion matrix",
                left: states.len(),
                right: self.n,
            });
        }
        let events: Vec<u64> = (0..self.n)
            .map(|t| {
                (0..self.n)
                    .filter(|&d| d != t && !states.contiguous(StateIndex(d), StateIndex(t)))
                    .map(|d| self.counts[d * self.n + t])
                    .sum()
            })
            .collect();
        Ok(Rates::from_counts(&events, &self.column_totals()))
    }

    /// A serializable summary.
    pub fn summary(&self, states: &States) -> Result<ClassificationSummary, EvalError> {
        let (n, c) = (self.n, &self.counts);
        Ok(ClassificationSummary {
            samples: self.total(),
            counts: (0..n).map(|d| c[d * n..(d + 1) * n].to_vec()).collect(),
            undecided: self.undecided.clone(),
            percent: self.percent(),
            undecided_percent: self.undecided_percent(),
            misclassification: self.misclassification(),
            non_contiguous: self.non_contiguous(states)?,
            undecided_rate: self.undecided_rate(),
        })
    }
}

/// A confusion matrix and its rates, ready for `results.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClassificationSummary {
    /// Number of samples.
    pub samples: u64,
    /// `counts[decision][truth]`.
    pub counts: Vec<Vec<u64>>,
    /// Samples of each true state without a decision.
    pub undecided: Vec<u64>,
    /// `percent[decision][truth]`, percent of each column (the paper's Figure 6 layout).
    pub percent: Vec<Vec<f64>>,
    /// Percent of each column without a decision.
    pub undecided_percent: Vec<f64>,
    /// Decision differs from the truth (undecided included).
    pub misclassification: Rates,
    /// Decision is a state not contiguous with the truth.
    pub non_contiguous: Rates,
    /// No decision.
    pub undecided_rate: Rates,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(i: usize) -> StateIndex {
        StateIndex(i)
    }

    #[test]
    fn confusion_columns_are_true_states_in_percent() {
        // 3 states: state 0 has 4 samples (3 right, 1 called state 1);
        // state 1 has 2 samples (both right); state 2 has 1 undecided.
        let mut m = ConfusionMatrix::new(3).unwrap();
        for _ in 0..3 {
            m.add(s(0), Some(s(0))).unwrap();
        }
        m.add(s(0), Some(s(1))).unwrap();
        m.add(s(1), Some(s(1))).unwrap();
        m.add(s(1), Some(s(1))).unwrap();
        m.add(s(2), None).unwrap();
        let p = m.percent();
        assert_eq!(p[0][0], 75.0);
        assert_eq!(p[1][0], 25.0); // row = decision 1, column = truth 0
        assert_eq!(p[1][1], 100.0);
        assert_eq!(p[2][2], 0.0);
        assert_eq!(m.undecided_percent(), vec![0.0, 0.0, 100.0]);
        let r = m.misclassification();
        assert_eq!(r.per_state, vec![Some(0.25), Some(0.0), Some(1.0)]);
        assert!((r.mean_over_states - 1.25 / 3.0).abs() < 1e-12);
        assert!((r.overall - 2.0 / 7.0).abs() < 1e-12);
        assert_eq!(m.total(), 7);
    }

    #[test]
    fn a_state_without_samples_is_left_out_of_the_mean() {
        let mut m = ConfusionMatrix::new(2).unwrap();
        m.add(s(0), Some(s(1))).unwrap();
        let r = m.misclassification();
        assert_eq!(r.per_state, vec![Some(1.0), None]);
        assert_eq!(r.mean_over_states, 1.0);
    }
}
