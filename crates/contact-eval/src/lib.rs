//! The comparison harness: metrics of contact-state estimators, the hybrid
//! estimator, an estimate of the Bayes error, the figures and the report of
//! `cargo xtask reproduce-paper`.
//!
//! * [`metrics`]: confusion matrices in the paper's orientation,
//!   misclassification and non-contiguous confusion rates, set-valued
//!   outcomes (correct and unambiguous, ambiguous, wrong, empty).
//! * [`hybrid`]: [`HybridEstimator`], the analytical candidates ranked by
//!   the net: the heuristic the paper says the analytical method needs.
//! * [`bayes`]: the best error any classifier could reach, by k-NN on a
//!   large simulated sample.
//! * [`timing`]: median on-line time of one estimate.
//! * [`figures`]: the figures as SVG strings (plotters).
//! * [`report`]: `report.md`, `results.json` and the figures from a
//!   [`report::Results`]; the paper's numbers in [`report::paper`].
//!
//! Architecture invariant: estimators and metrics never read or write
//! files; the only file I/O is the documented `write_*` helper of
//! [`report`], which takes a directory from its caller.

pub mod bayes;
pub mod error;
pub mod figures;
pub mod hybrid;
pub mod metrics;
pub mod report;
pub mod timing;

pub use error::EvalError;
pub use hybrid::HybridEstimator;
pub use metrics::{
    ConfusionMatrix, Evaluation, EvaluationSummary, Rates, SetMetrics, evaluate, evaluate_par,
};
