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
use contact_model::{
    Estimate, EstimateError, Estimator, Labelled, StateGraph, StateIndex, StateSet,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest number of states a metric accepts: a sanity bound on the size
/// of a confusion matrix, not a limit of any type (the bound of
/// `contact-nn`'s confusion matrix, so both refuse the same counts).
pub const MAX_STATES: usize = contact_nn::confusion::MAX_STATES;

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

mod sets;

/// The confusion matrix and its rates are `contact-nn`'s (the one
/// confusion type of the workspace, shared with the net's sweeps).
pub use contact_nn::confusion::{ClassificationSummary, ConfusionMatrix, Rates};
pub use sets::{SetCounts, SetFractions, SetMetrics, SetSummary};

/// Everything measured of one estimator on one labelled set: its decision
/// ([`ConfusionMatrix`]), its candidates and its configuration-only
/// candidates ([`SetMetrics`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Evaluation {
    /// Decisions against truths.
    pub decision: ConfusionMatrix,
    /// `Estimate::candidates` against truths.
    pub candidates: SetMetrics,
    /// [`Estimator::config_candidates`] against truths, for estimators that
    /// have a configuration stage (empty otherwise).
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

    /// Record one estimate of a sample of true state `truth`, with the
    /// configuration-only candidates when the estimator has them.
    pub fn add(
        &mut self,
        truth: StateIndex,
        e: &Estimate,
        config: Option<&StateSet>,
    ) -> Result<(), EvalError> {
        self.decision.add(truth, e.decision)?;
        self.candidates.add(truth, &e.candidates)?;
        match config {
            Some(c) => self.config_candidates.add(truth, c),
            None => Ok(()),
        }
    }

    /// Add another evaluation's counts.
    pub fn merge(&mut self, o: &Evaluation) -> Result<(), EvalError> {
        self.decision.merge(&o.decision)?;
        self.candidates.merge(&o.candidates)?;
        self.config_candidates.merge(&o.config_candidates)
    }

    /// A serializable summary, named after the method.
    pub fn summary<G: StateGraph + ?Sized>(
        &self,
        method: &str,
        states: &G,
    ) -> Result<EvaluationSummary, EvalError> {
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
    samples: &[Labelled<E::Sample>],
    n_states: usize,
) -> Result<Evaluation, EvalError> {
    let mut ev = Evaluation::new(n_states)?;
    // both stages through the estimator's batch form, a block at a time
    const BLOCK: usize = 256;
    let mut sensed = Vec::with_capacity(BLOCK.min(samples.len()));
    let mut out: Vec<Result<(Estimate, Option<StateSet>), EstimateError>> =
        Vec::with_capacity(sensed.capacity());
    for (b, block) in samples.chunks(BLOCK).enumerate() {
        sensed.clear();
        sensed.extend(block.iter().map(|s| s.sensed));
        out.clear();
        out.resize(block.len(), Ok((Estimate::single(StateIndex(0)), None)));
        est.estimate_with_config_batch(&sensed, true, &mut out);
        for (j, (s, r)) in block.iter().zip(&out).enumerate() {
            let index = b * BLOCK + j;
            let (e, config) = r.as_ref().map_err(|source| EvalError::Estimate {
                index,
                source: source.clone(),
            })?;
            ev.add(s.state, e, config.as_ref())?;
        }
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
    samples: &[Labelled<E::Sample>],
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
    fn out_of_range_states_are_errors_not_panics() {
        let mut m = ConfusionMatrix::new(2).unwrap();
        assert!(matches!(
            m.add(s(2), None),
            Err(contact_nn::ConfusionError::StateOutOfRange { index: 2, .. })
        ));
        assert!(m.add(s(0), Some(s(5))).is_err());
        let mut sm = SetMetrics::new(2).unwrap();
        assert!(sm.add(s(0), &set(&[0, 3])).is_err());
        assert!(ConfusionMatrix::new(0).is_err());
        assert!(ConfusionMatrix::new(MAX_STATES + 1).is_err());
        assert!(
            ConfusionMatrix::new(33).is_ok(),
            "sized to the task, not to a mask"
        );
    }

    #[test]
    fn merge_adds_counts() {
        let mut a = Evaluation::new(2).unwrap();
        let mut b = Evaluation::new(2).unwrap();
        a.add(s(0), &Estimate::single(s(0)), None).unwrap();
        b.add(s(1), &Estimate::single(s(0)), None).unwrap();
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
