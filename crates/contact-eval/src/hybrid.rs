//! The hybrid estimator: the analytical candidate set, ranked by the net.
//!
//! The paper (section 4.1) says the analytical method "cannot decide" when
//! several states remain and "it would be necessary to apply some
//! heuristics". This is that heuristic: among the states compatible with
//! configuration and force, answer the one the scorer (the net) grades
//! highest. So the hybrid never answers a state the model rules out, and
//! an empty analytical set (data inconsistent with the model) stays empty
//! and undecided: it is reported, never papered over.

use crate::error::EvalError;
use crate::metrics::MAX_STATES;
use contact_model::{Estimate, EstimateError, Estimator, Scorer, StateIndex, StateSet};

/// Analytical candidates ranked by a scorer's grades.
#[derive(Clone, Debug)]
pub struct HybridEstimator<A: Estimator, S: Scorer<Sample = A::Sample>> {
    analytic: A,
    scorer: S,
    n_states: usize,
}

impl<A: Estimator, S: Scorer<Sample = A::Sample>> HybridEstimator<A, S> {
    /// Combine an analytical (set-valued) estimator and a scorer of the
    /// same task, which has `n_states` states (1 to [`MAX_STATES`]).
    pub fn new(analytic: A, scorer: S, n_states: usize) -> Result<Self, EvalError> {
        if n_states == 0 || n_states > MAX_STATES {
            return Err(EvalError::StateCount(n_states));
        }
        Ok(HybridEstimator {
            analytic,
            scorer,
            n_states,
        })
    }

    /// The analytical estimator.
    pub fn analytic(&self) -> &A {
        &self.analytic
    }

    /// The scorer.
    pub fn scorer(&self) -> &S {
        &self.scorer
    }

    /// The hybrid's answer from the analytical one `a` of `sample`.
    fn rank(&self, sample: &A::Sample, a: Estimate) -> Result<Estimate, EstimateError> {
        let decision = match a.candidates.len() {
            0 => None,
            1 => a.candidates.single_state(),
            _ => {
                let mut buf = [0.0f64; 64];
                let mut heap;
                let scores: &mut [f64] = if self.n_states <= buf.len() {
                    &mut buf[..self.n_states]
                } else {
                    heap = vec![0.0; self.n_states];
                    &mut heap
                };
                self.scorer.scores(sample, scores)?;
                best_in(&a.candidates, scores)
            }
        };
        Ok(Estimate {
            candidates: a.candidates,
            decision,
        })
    }
}

/// The best-scored state of `set`: the largest score, ties and NaN scores
/// resolved to the lowest state index (a NaN never beats a number). `None`
/// only for the empty set.
pub fn best_in(set: &StateSet, scores: &[f64]) -> Option<StateIndex> {
    let mut best: Option<(StateIndex, f64)> = None;
    for s in set.iter() {
        let v = scores.get(s.0).copied().unwrap_or(f64::NAN);
        best = match best {
            None => Some((s, v)),
            Some((_, bv)) if v > bv || (bv.is_nan() && !v.is_nan()) => Some((s, v)),
            keep => keep,
        };
    }
    best.map(|(s, _)| s)
}

impl<A: Estimator, S: Scorer<Sample = A::Sample>> Estimator for HybridEstimator<A, S> {
    type Sample = A::Sample;

    fn name(&self) -> &str {
        "hybrid"
    }

    /// `candidates` and `config_candidates` are the analytical ones; the
    /// decision is the only candidate, the best-scored one among several,
    /// or none when the set is empty. The scorer runs only when needed.
    fn estimate(&self, sample: &A::Sample) -> Result<Estimate, EstimateError> {
        let a = self.analytic.estimate(sample)?;
        self.rank(sample, a)
    }

    /// The analytical stage through its batch form, then the scorer where
    /// several candidates remain: the same answers as one at a time.
    fn estimate_batch(&self, samples: &[A::Sample], out: &mut [Result<Estimate, EstimateError>]) {
        self.analytic.estimate_batch(samples, out);
        for (s, o) in samples.iter().zip(out.iter_mut()) {
            if let Ok(a) = o {
                let a = std::mem::replace(a, Estimate::single(StateIndex(0)));
                *o = self.rank(s, a);
            }
        }
    }

    fn config_candidates(&self, sample: &A::Sample) -> Option<Result<StateSet, EstimateError>> {
        self.analytic.config_candidates(sample)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::SensedSample;
    use proptest::prelude::*;

    /// An "analytical" estimator answering a fixed set.
    struct Fixed(StateSet);
    impl Estimator for Fixed {
        type Sample = SensedSample;

        fn name(&self) -> &str {
            "fixed"
        }
        fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
            s.check_finite()?;
            Ok(Estimate {
                candidates: self.0.clone(),
                decision: self.0.single_state(),
            })
        }

        fn config_candidates(&self, _: &SensedSample) -> Option<Result<StateSet, EstimateError>> {
            let mut c = self.0.clone();
            c.insert(StateIndex(0));
            Some(Ok(c))
        }
    }

    /// A scorer with fixed grades.
    struct Grades(Vec<f64>);
    impl Scorer for Grades {
        type Sample = SensedSample;

        fn scores(&self, _: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
            out.copy_from_slice(&self.0[..out.len()]);
            Ok(())
        }
    }

    #[test]
    fn picks_the_best_scored_compatible_state_not_the_global_best() {
        // the scorer prefers state 0, which the model rules out
        let h = HybridEstimator::new(
            Fixed(StateSet::from_bits(0b110)),
            Grades(vec![9.0, 0.1, 0.5]),
            3,
        )
        .unwrap();
        let e = h.estimate(&SensedSample::default()).unwrap();
        assert_eq!(e.decision, Some(StateIndex(2)));
        assert_eq!(e.candidates, StateSet::from_bits(0b110));
        assert_eq!(
            h.config_candidates(&SensedSample::default()),
            Some(Ok(StateSet::from_bits(0b111)))
        );
        assert_eq!(h.name(), "hybrid");
    }

    #[test]
    fn empty_stays_empty_and_undecided() {
        let h = HybridEstimator::new(Fixed(StateSet::EMPTY), Grades(vec![1.0, 2.0]), 2).unwrap();
        let e = h.estimate(&SensedSample::default()).unwrap();
        assert_eq!(e.decision, None);
        assert!(e.candidates.is_empty());
    }

    #[test]
    fn non_finite_input_is_the_analytic_error() {
        let h = HybridEstimator::new(Fixed(StateSet::from_bits(1)), Grades(vec![1.0]), 1).unwrap();
        let bad = SensedSample {
            tau: f64::NAN,
            ..Default::default()
        };
        assert!(h.estimate(&bad).is_err());
    }

    #[test]
    fn ties_and_nan_go_to_the_lowest_index() {
        assert_eq!(
            best_in(&StateSet::from_bits(0b1010), &[0.0, 1.0, 0.0, 1.0]),
            Some(StateIndex(1))
        );
        assert_eq!(
            best_in(&StateSet::from_bits(0b0110), &[0.0, f64::NAN, 0.3]),
            Some(StateIndex(2))
        );
        assert_eq!(
            best_in(&StateSet::from_bits(0b0110), &[0.0, f64::NAN, f64::NAN]),
            Some(StateIndex(1))
        );
        assert_eq!(best_in(&StateSet::EMPTY, &[1.0]), None);
    }

    #[test]
    fn the_batch_answers_as_one_at_a_time() {
        for set in [0b110, 0b1, 0] {
            let h = HybridEstimator::new(
                Fixed(StateSet::from_bits(set)),
                Grades(vec![9.0, 0.1, 0.5]),
                3,
            )
            .unwrap();
            let ss = [
                SensedSample::default(),
                SensedSample {
                    tau: f64::NAN,
                    ..Default::default()
                },
                SensedSample::default(),
            ];
            let mut out = vec![Ok(Estimate::single(StateIndex(0))); 3];
            h.estimate_batch(&ss, &mut out);
            for (s, o) in ss.iter().zip(&out) {
                assert_eq!(format!("{o:?}"), format!("{:?}", h.estimate(s)));
            }
        }
    }

    #[test]
    fn bad_state_count_is_an_error() {
        assert!(HybridEstimator::new(Fixed(StateSet::from_bits(1)), Grades(vec![]), 0).is_err());
        assert!(
            HybridEstimator::new(
                Fixed(StateSet::from_bits(1)),
                Grades(vec![]),
                MAX_STATES + 1
            )
            .is_err()
        );
    }

    proptest! {
        /// The hybrid never answers outside the analytical set, answers
        /// whenever the set is non-empty, and takes the set's best score.
        #[test]
        fn never_outside_the_analytic_set(
            n in 1usize..=12,
            mask in any::<u32>(),
            scores in proptest::collection::vec(prop_oneof![-10.0f64..10.0, Just(f64::NAN), Just(f64::INFINITY)], 12),
        ) {
            let set = StateSet::from_bits(u128::from(mask) & ((1u128 << n) - 1));
            let h = HybridEstimator::new(Fixed(set.clone()), Grades(scores.clone()), n).unwrap();
            let e = h.estimate(&SensedSample::default()).unwrap();
            prop_assert_eq!(&e.candidates, &set);
            match e.decision {
                None => prop_assert!(set.is_empty()),
                Some(d) => {
                    prop_assert!(set.contains(d));
                    for s in set.iter() {
                        prop_assert!(scores[s.0].partial_cmp(&scores[d.0]) != Some(std::cmp::Ordering::Greater), "state {} scores higher than the decision {}", s.0, d.0);
                    }
                }
            }
        }
    }
}
