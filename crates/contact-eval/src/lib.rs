//! The science of the comparison: metrics of contact-state estimators,
//! the hybrid estimator, an estimate of the Bayes error, timing, the
//! transfer to engine motions, and the results of `cargo xtask
//! reproduce-paper` as data (`contact-report` draws them and writes the
//! report).
//!
//! * [`metrics`]: confusion matrices in the paper's orientation,
//!   misclassification and non-contiguous confusion rates, set-valued
//!   outcomes (correct and unambiguous, ambiguous, wrong, empty).
//! * [`hybrid`]: [`HybridEstimator`], the analytical candidates ranked by
//!   the net: the heuristic the paper says the analytical method needs.
//! * [`bayes`]: the best error any classifier could reach, by k-NN on a
//!   large simulated sample.
//! * [`timing`]: median on-line time of one estimate.
//! * [`claim`]: the paper's closing claim measured on any task, planar or
//!   spatial (analytical method, nets, hybrid, Bayes limit, learning curve).
//! * [`transfer`]: the estimators on engine motions.
//! * [`engine_soundness`]: the analytical method on engine steps, as the
//!   quasi-static model, with the unbalanced-wrench bound and with the
//!   labels' threshold.
//! * [`filter`]: the hidden-Markov filter as `contact track` builds it.
//! * [`robustness`]: the filter on motions it was not trained on (held-out
//!   strategies, a changed engine, training seeds).
//! * [`results`]: the schema of `results.json` ([`results::Results`]).
//! * [`paper`]: the paper's numbers, each with where it comes from.
//!
//! Architecture invariant: estimators and metrics never read or write
//! files, and nothing here draws.
//!
//! # Example
//!
//! A confusion matrix in the paper's orientation, then the hybrid of the
//! analytical estimator and a scorer (here a toy one that prefers the
//! highest state number; in the harness, the net):
//!
//! ```
//! use contact_domains::AnalyticEstimator;
//! use contact_eval::metrics::{ConfusionMatrix, evaluate};
//! use contact_eval::HybridEstimator;
//! use contact_model::{EstimateError, Scorer, SensedSample, StateIndex, Task};
//!
//! let mut m = ConfusionMatrix::new(2).unwrap();
//! m.add(StateIndex(0), Some(StateIndex(0))).unwrap();
//! m.add(StateIndex(0), Some(StateIndex(1))).unwrap();
//! m.add(StateIndex(1), Some(StateIndex(1))).unwrap();
//! assert_eq!(m.percent()[1][0], 50.0); // row: decision 2; column: true state 1
//! assert!((m.misclassification() - 1.0 / 3.0).abs() < 1e-12);
//!
//! struct Highest;
//! impl Scorer for Highest {
//!     type Sample = SensedSample;
//!     fn scores(&self, _: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
//!         for (k, o) in out.iter_mut().enumerate() {
//!             *o = k as f64;
//!         }
//!         Ok(())
//!     }
//! }
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml");
//! let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let n = task.states().len();
//! let hybrid = HybridEstimator::new(AnalyticEstimator::new(&task), Highest, n).unwrap();
//! let sim = contact_sim::Simulator::new(&task);
//! let samples: Vec<_> = sim.balanced(50, 3).unwrap().iter().map(|s| s.labelled()).collect();
//! let ev = evaluate(&hybrid, &samples, n).unwrap();
//! // never a state the model rules out: no truth excluded from the candidates
//! assert_eq!(ev.candidates.soundness_violations(), 0);
//! let summary = ev.decision.summary(task.states()).unwrap();
//! println!("hybrid misclassification {:.1}%", 100.0 * summary.misclassification.overall);
//! ```

pub mod bayes;
pub mod claim;
pub mod closed_loop;
pub mod engine_soundness;
pub mod error;
pub mod filter;
pub mod hybrid;
pub mod metrics;
pub mod paper;
pub mod results;
pub mod robustness;
pub mod timing;
pub mod tracking;
pub mod transfer;

pub use error::EvalError;
pub use hybrid::HybridEstimator;
pub use metrics::{
    ConfusionMatrix, Evaluation, EvaluationSummary, Rates, SetMetrics, evaluate, evaluate_par,
};
