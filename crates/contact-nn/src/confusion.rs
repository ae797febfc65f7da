//! The confusion matrix in the paper's orientation and its rates: the one
//! confusion type of the workspace (the sweeps here, the CLI and
//! `contact-eval`'s metrics all count with it). Contact-facing: it knows
//! the task's states and their contiguity.

use crate::estimator::NetEstimator;
use contact_core::{Labelled, Sensed, StateGraph, StateIndex};
use serde::{Deserialize, Serialize};

/// Largest number of states a confusion matrix accepts: a sanity bound on
/// its size (it counts for any estimator, not only a net, so it is not the
/// net's [`crate::estimator::MAX_STATES`]), not a limit of any type; sets
/// are sized to the task.
pub const MAX_STATES: usize = 4096;

/// Why a confusion matrix cannot be built or combined.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ConfusionError {
    /// A state index at or past the number of states.
    #[error("state index {index} is out of range: the task has {n_states} states")]
    StateOutOfRange {
        /// The index.
        index: usize,
        /// Number of states.
        n_states: usize,
    },
    /// The number of states is not usable (0, or more than [`MAX_STATES`]).
    #[error("{0} states: between 1 and {MAX_STATES} are supported")]
    StateCount(usize),
    /// Two matrices, or a matrix and a task, with different state counts.
    #[error("{what}: {left} and {right} items do not match")]
    LengthMismatch {
        /// What was compared.
        what: &'static str,
        /// First length.
        left: usize,
        /// Second length.
        right: usize,
    },
}

fn check_states(n_states: usize) -> Result<(), ConfusionError> {
    if n_states == 0 || n_states > MAX_STATES {
        Err(ConfusionError::StateCount(n_states))
    } else {
        Ok(())
    }
}

fn check_index(s: StateIndex, n_states: usize) -> Result<(), ConfusionError> {
    if s.0 < n_states {
        Ok(())
    } else {
        Err(ConfusionError::StateOutOfRange {
            index: s.0,
            n_states,
        })
    }
}

/// A rate per state and aggregated, as fractions in `[0, 1]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    /// One rate per state in [`StateIndex`] order; `None` for a state with
    /// no samples.
    pub per_state: Vec<Option<f64>>,
    /// Mean of the per-state rates over the states that have samples.
    pub mean_over_states: f64,
    /// Events over all samples.
    pub overall: f64,
}

impl Rates {
    /// Rates from per-state event and sample counts.
    pub fn from_counts(events: &[u64], samples: &[u64]) -> Rates {
        let per_state: Vec<Option<f64>> = events
            .iter()
            .zip(samples)
            .map(|(&e, &n)| (n > 0).then(|| e as f64 / n as f64))
            .collect();
        let present: Vec<f64> = per_state.iter().flatten().copied().collect();
        let mean_over_states = if present.is_empty() {
            0.0
        } else {
            present.iter().sum::<f64>() / present.len() as f64
        };
        let (e, n): (u64, u64) = (events.iter().sum(), samples.iter().sum());
        Rates {
            per_state,
            mean_over_states,
            overall: if n == 0 { 0.0 } else { e as f64 / n as f64 },
        }
    }
}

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
    /// The decisions of `est` on `samples`: a sample the net refuses (a
    /// non-finite one) is undecided, so it counts as misclassified; a
    /// sample whose true state is not one of the net's is left out.
    pub fn of<S: Sensed>(est: &NetEstimator<S>, samples: &[Labelled<S>]) -> ConfusionMatrix {
        let n = est.model().states.len();
        let mut m = ConfusionMatrix {
            n,
            counts: vec![0; n * n],
            undecided: vec![0; n],
        };
        for s in samples.iter().filter(|s| s.state.0 < n) {
            // in range: the truth is checked above, the net decides one of its n states
            let _ = m.add(s.state, est.decide(&s.sensed).ok());
        }
        m
    }

    /// An empty matrix for `n_states` states.
    pub fn new(n_states: usize) -> Result<Self, ConfusionError> {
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
    ) -> Result<(), ConfusionError> {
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
    pub fn merge(&mut self, other: &ConfusionMatrix) -> Result<(), ConfusionError> {
        if other.n != self.n {
            return Err(ConfusionError::LengthMismatch {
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

    /// Misclassification per state and overall: the decision is not the
    /// true state (undecided counts as misclassified).
    pub fn misclassification_rates(&self) -> Rates {
        let wrong: Vec<u64> = (0..self.n)
            .map(|t| self.column_total(StateIndex(t)) - self.counts[t * self.n + t])
            .collect();
        Rates::from_counts(&wrong, &self.column_totals())
    }

    /// Fraction of all samples misclassified (undecided included): the
    /// `overall` of [`Self::misclassification_rates`]; 0 without samples.
    pub fn misclassification(&self) -> f64 {
        self.misclassification_rates().overall
    }

    /// Samples without a decision, as rates.
    pub fn undecided_rates(&self) -> Rates {
        Rates::from_counts(&self.undecided, &self.column_totals())
    }

    /// Non-contiguous confusion: the decision is a state other than the
    /// truth and not contiguous with it ([`StateGraph::contiguous`]): the
    /// serious errors of the paper's section 3.3. `states` must be the
    /// task's states (same count).
    pub fn non_contiguous_rates<G: StateGraph + ?Sized>(
        &self,
        states: &G,
    ) -> Result<Rates, ConfusionError> {
        if states.n_states() != self.n {
            return Err(ConfusionError::LengthMismatch {
                what: "states of the task and of the confusion matrix",
                left: states.n_states(),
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

    /// Fraction of all samples decided as a state other than the truth and
    /// not contiguous with it, on `task`'s states: the `overall` of
    /// [`Self::non_contiguous_rates`]. A pair with a state the task does
    /// not have counts as no event; 0 without samples.
    pub fn noncontiguous_rate<G: StateGraph + ?Sized>(&self, states: &G) -> f64 {
        let st = states;
        let n = self.n.min(st.n_states());
        let events: u64 = (0..n)
            .flat_map(|t| (0..n).map(move |d| (d, t)))
            .filter(|&(d, t)| d != t && !st.contiguous(StateIndex(d), StateIndex(t)))
            .map(|(d, t)| self.counts[d * self.n + t])
            .sum();
        let total = self.total();
        if total == 0 {
            0.0
        } else {
            events as f64 / total as f64
        }
    }

    /// A serializable summary.
    pub fn summary<G: StateGraph + ?Sized>(
        &self,
        states: &G,
    ) -> Result<ClassificationSummary, ConfusionError> {
        let (n, c) = (self.n, &self.counts);
        Ok(ClassificationSummary {
            samples: self.total(),
            counts: (0..n).map(|d| c[d * n..(d + 1) * n].to_vec()).collect(),
            undecided: self.undecided.clone(),
            percent: self.percent(),
            undecided_percent: self.undecided_percent(),
            misclassification: self.misclassification_rates(),
            non_contiguous: self.non_contiguous_rates(states)?,
            undecided_rate: self.undecided_rates(),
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
    use contact_model::Task;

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
        let r = m.misclassification_rates();
        assert_eq!(r.per_state, vec![Some(0.25), Some(0.0), Some(1.0)]);
        assert_eq!(m.misclassification(), r.overall);
        assert!((r.mean_over_states - 1.25 / 3.0).abs() < 1e-12);
        assert!((r.overall - 2.0 / 7.0).abs() < 1e-12);
        assert_eq!(m.total(), 7);
    }

    #[test]
    fn a_state_without_samples_is_left_out_of_the_mean() {
        let mut m = ConfusionMatrix::new(2).unwrap();
        m.add(s(0), Some(s(1))).unwrap();
        let r = m.misclassification_rates();
        assert_eq!(r.per_state, vec![Some(1.0), None]);
        assert_eq!(r.mean_over_states, 1.0);
    }

    #[test]
    fn out_of_range_states_are_errors_not_panics() {
        let mut m = ConfusionMatrix::new(2).unwrap();
        assert!(matches!(
            m.add(s(2), None),
            Err(ConfusionError::StateOutOfRange { index: 2, .. })
        ));
        assert!(m.add(s(0), Some(s(5))).is_err());
        assert_eq!(m.total(), 0);
        assert!(ConfusionMatrix::new(0).is_err());
        assert!(ConfusionMatrix::new(MAX_STATES + 1).is_err());
        assert!(m.merge(&ConfusionMatrix::new(3).unwrap()).is_err());
    }

    #[test]
    fn the_non_contiguous_rate_on_a_task_is_the_overall_rate() {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        let task = Task::from_toml_str(text, "block-corner.toml").unwrap();
        let st = task.states();
        let mut m = ConfusionMatrix::new(st.len()).unwrap();
        // every decision for every truth once: some pairs are contiguous, some not
        for t in 0..st.len() {
            for d in 0..st.len() {
                m.add(s(t), Some(s(d))).unwrap();
            }
        }
        m.add(s(0), None).unwrap();
        let far = (0..st.len())
            .flat_map(|t| (0..st.len()).map(move |d| (d, t)))
            .filter(|&(d, t)| d != t && !st.contiguous(s(d), s(t)))
            .count();
        assert!(far > 0, "the task has non-contiguous pairs");
        let expected = far as f64 / (st.len() * st.len() + 1) as f64;
        assert!((m.noncontiguous_rate(&task) - expected).abs() < 1e-15);
        let r = m.non_contiguous_rates(st).unwrap();
        assert!((r.overall - expected).abs() < 1e-15);
        assert!(
            ConfusionMatrix::new(2)
                .unwrap()
                .non_contiguous_rates(st)
                .is_err()
        );
    }
}
