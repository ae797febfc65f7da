//! Metrics of a contact-state estimator on labelled samples.
//!
//! * [`ConfusionMatrix`]: in the paper's orientation (Figure 6): columns are
//!   the true state, rows the decision, entries in percent of each column.
//!   A sample without a decision (an ambiguous or empty analytical answer)
//!   goes to a separate *undecided* row and counts as misclassified.
//! * [`SetMetrics`]: for a set-valued estimate, each sample is exactly one
//!   of *correct and unambiguous* (the set is `{truth}`), *ambiguous* (more
//!   than one state, the truth among them), *wrong* (non-empty, the truth
//!   not in it) or *empty*; plus the mean set size. A sample whose set
//!   excludes the truth (wrong or empty) is a *soundness violation* for the
//!   analytical method, whose promise is that the truth is always compatible.
//! * [`Evaluation`]: both, for the decision, the candidates (configuration
//!   and force) and the configuration-only candidates of each [`Estimate`].
//!
//! Rates are fractions in `[0, 1]`. "Mean over states" averages the
//! per-state rates of the states that have samples; "overall" divides by
//! all samples (equal for a balanced set).

use crate::error::EvalError;
use contact_model::{Estimate, Estimator, LabelledSample, StateIndex, StateSet, States};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest number of states ([`StateSet`] is a 32-bit mask).
pub const MAX_STATES: usize = 32;

fn check_states(n_states: usize) -> Result<(), EvalError> {
    if n_states == 0 || n_states > MAX_STATES {
        Err(EvalError::StateCount(n_states))
    } else {
        Ok(())
    }
}

fn check_index(s: StateIndex, n_states: usize) -> Result<(), EvalError> {
    if s.0 < n_states {
        Ok(())
    } else {
        Err(EvalError::StateOutOfRange {
            index: s.0,
            n_states,
        })
    }
}

/// A rate per state and aggregated, as fractions.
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
    fn add(&mut self, truth: StateIndex, set: StateSet) {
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
    pub fn add(&mut self, truth: StateIndex, set: StateSet) -> Result<(), EvalError> {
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

/// Everything measured of one estimator on one labelled set: its decision
/// ([`ConfusionMatrix`]), its candidates and its configuration-only
/// candidates ([`SetMetrics`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Evaluation {
    /// Decisions against truths.
    pub decision: ConfusionMatrix,
    /// `Estimate::candidates` against truths.
    pub candidates: SetMetrics,
    /// `Estimate::config_candidates` against truths.
    pub config_candidates: SetMetrics,
}

impl Evaluation {
    /// Empty, for `n_states` states.
    pub fn new(n_states: usize) -> Result<Self, EvalError> {
        Ok(Evaluation {
            decision: ConfusionMatrix::new(n_states)?,
            candidates: SetMetrics::new(n_states)?,
            config_candidates: SetMetrics::new(n_states)?,
        })
    }

    /// Record one estimate of a sample of true state `truth`.
    pub fn add(&mut self, truth: StateIndex, e: &Estimate) -> Result<(), EvalError> {
        self.decision.add(truth, e.decision)?;
        self.candidates.add(truth, e.candidates)?;
        self.config_candidates.add(truth, e.config_candidates)
    }

    /// Add another evaluation's counts.
    pub fn merge(&mut self, o: &Evaluation) -> Result<(), EvalError> {
        self.decision.merge(&o.decision)?;
        self.candidates.merge(&o.candidates)?;
        self.config_candidates.merge(&o.config_candidates)
    }

    /// A serializable summary, named after the method.
    pub fn summary(&self, method: &str, states: &States) -> Result<EvaluationSummary, EvalError> {
        Ok(EvaluationSummary {
            method: method.to_string(),
            samples: self.decision.total(),
            decision: self.decision.summary(states)?,
            candidates: self.candidates.summary(),
            config_candidates: self.config_candidates.summary(),
        })
    }
}

/// An [`Evaluation`] ready for `results.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluationSummary {
    /// The estimator's name.
    pub method: String,
    /// Number of samples.
    pub samples: u64,
    /// Its decisions.
    pub decision: ClassificationSummary,
    /// Its candidate sets (configuration and force).
    pub candidates: SetSummary,
    /// Its configuration-only candidate sets.
    pub config_candidates: SetSummary,
}

/// Estimate every sample and evaluate, sequentially. The first sample the
/// estimator refuses is an error naming its position.
pub fn evaluate<E: Estimator + ?Sized>(
    est: &E,
    samples: &[LabelledSample],
    n_states: usize,
) -> Result<Evaluation, EvalError> {
    let mut ev = Evaluation::new(n_states)?;
    for (index, s) in samples.iter().enumerate() {
        let e = est
            .estimate(&s.sensed)
            .map_err(|source| EvalError::Estimate { index, source })?;
        ev.add(s.state, &e)?;
    }
    Ok(ev)
}

/// Samples per parallel piece of [`evaluate_par`].
const PAR_CHUNK: usize = 4096;

/// As [`evaluate`], on rayon's threads: the counts are sums, so the result
/// is the same on any number of threads. The error, if any, is the one of
/// the first refused sample.
pub fn evaluate_par<E: Estimator + Sync + ?Sized>(
    est: &E,
    samples: &[LabelledSample],
    n_states: usize,
) -> Result<Evaluation, EvalError> {
    let parts: Vec<Result<Evaluation, EvalError>> = samples
        .par_chunks(PAR_CHUNK)
        .enumerate()
        .map(|(c, chunk)| {
            evaluate(est, chunk, n_states).map_err(|e| match e {
                EvalError::Estimate { index, source } => EvalError::Estimate {
                    index: index + c * PAR_CHUNK,
                    source,
                },
                other => other,
            })
        })
        .collect();
    let mut ev = Evaluation::new(n_states)?;
    for p in parts {
        ev.merge(&p?)?;
    }
    Ok(ev)
}

/// Among samples, the fraction whose `decision` lies outside the set the
/// model allows (`allowed`): how often an unconstrained estimator (the net)
/// answers a state that the analytical method rules out. Samples without a
/// decision do not count as outside.
pub fn ruled_out_fraction(
    decisions: &[Option<StateIndex>],
    allowed: &[StateSet],
) -> Result<f64, EvalError> {
    if decisions.len() != allowed.len() {
        return Err(EvalError::LengthMismatch {
            what: "decisions and allowed sets",
            left: decisions.len(),
            right: allowed.len(),
        });
    }
    if decisions.is_empty() {
        return Ok(0.0);
    }
    let outside = decisions
        .iter()
        .zip(allowed)
        .filter(|(d, a)| d.is_some_and(|d| !a.contains(d)))
        .count();
    Ok(outside as f64 / decisions.len() as f64)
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

    #[test]
    fn out_of_range_states_are_errors_not_panics() {
        let mut m = ConfusionMatrix::new(2).unwrap();
        assert!(matches!(
            m.add(s(2), None),
            Err(EvalError::StateOutOfRange { index: 2, .. })
        ));
        assert!(m.add(s(0), Some(s(5))).is_err());
        let mut sm = SetMetrics::new(2).unwrap();
        assert!(sm.add(s(0), set(&[0, 3])).is_err());
        assert!(ConfusionMatrix::new(0).is_err());
        assert!(ConfusionMatrix::new(33).is_err());
    }

    #[test]
    fn set_outcomes_partition_the_samples() {
        let mut m = SetMetrics::new(3).unwrap();
        m.add(s(0), set(&[0])).unwrap(); // correct, unambiguous
        m.add(s(0), set(&[0, 1])).unwrap(); // ambiguous with truth
        m.add(s(0), set(&[1, 2])).unwrap(); // wrong
        m.add(s(1), set(&[])).unwrap(); // empty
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

    #[test]
    fn merge_adds_counts() {
        let mut a = Evaluation::new(2).unwrap();
        let mut b = Evaluation::new(2).unwrap();
        a.add(s(0), &Estimate::single(s(0))).unwrap();
        b.add(s(1), &Estimate::single(s(0))).unwrap();
        a.merge(&b).unwrap();
        assert_eq!(a.decision.total(), 2);
        assert_eq!(a.candidates.soundness_violations(), 1);
        assert!(a.merge(&Evaluation::new(3).unwrap()).is_err());
    }

    #[test]
    fn ruled_out_counts_decisions_outside_the_allowed_sets() {
        let d = [Some(s(0)), Some(s(1)), None, Some(s(2))];
        let a = [set(&[0]), set(&[0]), set(&[]), set(&[1, 2])];
        assert_eq!(ruled_out_fraction(&d, &a).unwrap(), 0.25);
        assert!(ruled_out_fraction(&d, &a[..2]).is_err());
    }
}
