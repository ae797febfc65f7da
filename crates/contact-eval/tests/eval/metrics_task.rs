//! Metrics on the paper's task: contiguity from the derived states,
//! evaluation of estimators over simulated samples.

use crate::common;

use contact_eval::metrics::{ConfusionMatrix, evaluate, evaluate_par};
use contact_eval::{EvalError, HybridEstimator};
use contact_model::{
    Estimate, EstimateError, Estimator, Scorer, SensedSample, StateIndex, StateSet,
};
use contact_sim::Simulator;

fn idx(task: &contact_model::Task, number: u32) -> StateIndex {
    task.states().index_of_number(number).unwrap()
}

#[test]
fn non_contiguous_confusions_follow_the_task_contiguity() {
    let task = common::task();
    let st = task.states();
    let mut m = ConfusionMatrix::new(st.len()).unwrap();
    let one = idx(&task, 1);
    // state 1: right, called 2 (contiguous: a is in a+b), called 3 and 5 (not)
    m.add(one, Some(one)).unwrap();
    m.add(one, Some(idx(&task, 2))).unwrap();
    m.add(one, Some(idx(&task, 3))).unwrap();
    m.add(one, Some(idx(&task, 5))).unwrap();
    // state 9 called 4: contiguous (the seated block touches everything)
    m.add(idx(&task, 9), Some(idx(&task, 4))).unwrap();
    let nc = m.non_contiguous_rates(st).unwrap();
    assert_eq!(nc.per_state[one.0], Some(0.5));
    assert_eq!(nc.per_state[idx(&task, 9).0], Some(0.0));
    assert!((nc.overall - 2.0 / 5.0).abs() < 1e-12);
    let mis = m.misclassification_rates();
    assert_eq!(mis.per_state[one.0], Some(0.75));
    // the wrong task size is an error
    let other = ConfusionMatrix::new(3).unwrap();
    assert!(other.non_contiguous_rates(st).is_err());
}

/// Answers the set of all states, undecided: a stand-in for a (useless but
/// sound) analytical estimator.
struct AllStates(usize);
impl Estimator for AllStates {
    type Sample = SensedSample;

    fn name(&self) -> &str {
        "all"
    }
    fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
        s.check_finite()?;
        Ok(Estimate {
            candidates: StateSet::all(self.0),
            decision: None,
        })
    }

    fn config_candidates(&self, _: &SensedSample) -> Option<Result<StateSet, EstimateError>> {
        Some(Ok(StateSet::all(self.0)))
    }
}

/// Scores state k by -|k - round(phi * 100)|: arbitrary but deterministic.
struct PhiScore;
impl Scorer for PhiScore {
    type Sample = SensedSample;

    fn scores(&self, s: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
        for (k, o) in out.iter_mut().enumerate() {
            *o = -(k as f64 - (s.phi * 100.0).round()).abs();
        }
        Ok(())
    }
}

#[test]
fn evaluation_of_simulated_samples_is_the_same_sequential_and_parallel() {
    let task = common::task();
    let n = task.states().len();
    let samples: Vec<_> = Simulator::new(&task)
        .balanced(300, 9)
        .unwrap()
        .iter()
        .map(|s| s.labelled())
        .collect();
    let h = HybridEstimator::new(AllStates(n), PhiScore, n).unwrap();
    let a = evaluate(&h, &samples, n).unwrap();
    let b = evaluate_par(&h, &samples, n).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.decision.total(), samples.len() as u64);
    // a set of all states always contains the truth: no violation, no
    // unambiguous answer
    assert_eq!(a.candidates.soundness_violations(), 0);
    assert_eq!(a.candidates.overall().correct_unambiguous, 0);
    assert_eq!(a.candidates.summary().overall.mean_set_size, n as f64);
}

#[test]
fn a_refused_sample_is_an_error_naming_its_position() {
    let task = common::task();
    let n = task.states().len();
    let mut samples: Vec<_> = Simulator::new(&task)
        .balanced(500, 1)
        .unwrap()
        .iter()
        .map(|s| s.labelled())
        .collect();
    samples[4321].sensed.fx = f64::NAN;
    for r in [
        evaluate(&AllStates(n), &samples, n),
        evaluate_par(&AllStates(n), &samples, n),
    ] {
        match r {
            Err(EvalError::Estimate { index, .. }) => assert_eq!(index, 4321),
            other => panic!("expected an estimate error, got {other:?}"),
        }
    }
}
