//! Error against uncertainty size: every bound of the task scaled, the
//! analytical method rebuilt and the paper net retrained at each scale.

use super::nets::train_on;
use super::{HarnessError, Plan, simulate};
use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_eval::metrics::evaluate_par;
use contact_eval::results::ScalingPoint;
use contact_model::Task;
use contact_nn::Preset;
use rayon::prelude::*;

/// Error against uncertainty size: every bound scaled by each factor; at
/// each, new sets, new domains and a retrained paper-preset net.
pub fn scaling(task: &Task, plan: &Plan, seed: u64) -> Result<Vec<ScalingPoint>, HarnessError> {
    plan.scale_factors
        .par_iter()
        .enumerate()
        .map(|(k, &factor)| {
            let t = task.with_uncertainty_scaled(factor)?;
            // larger bounds may derive more states
            let n = t.states().len();
            let s = |j: u64| derive_seed(seed, seeds::SCALING + 4 * k as u64 + j);
            let train = simulate(&t, 112, s(0))?;
            let test = simulate(&t, plan.side_test_per_state, s(1))?;
            let analytic = AnalyticEstimator::new(&t);
            let net = train_on(&t, Preset::Paper, &train, None, None, s(2))?;
            let a = evaluate_par(&analytic, &test, n)?;
            let nv = evaluate_par(&net.net.estimator, &test, n)?;
            let h = HybridEstimator::new(analytic, net.net.estimator, n)?;
            let hv = evaluate_par(&h, &test, n)?;
            let af = a.candidates.overall().fractions();
            Ok(ScalingPoint {
                factor,
                analytic_unambiguous: af.correct_unambiguous,
                analytic_soundness_violations: a.candidates.soundness_violations(),
                analytic_mean_set_size: af.mean_set_size,
                net_misclassification: nv.decision.misclassification(),
                hybrid_misclassification: hv.decision.misclassification(),
                samples: test.len(),
            })
        })
        .collect()
}
