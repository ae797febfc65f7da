//! The comparison in brief on every shipped task (`data/tasks/*.toml`):
//! states, the analytical method's soundness and single-answer share, the
//! two nets, the hybrid and the Bayes limit, one row per task.

use super::nets::train_on;
use super::{HarnessError, Plan, simulate};
use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_eval::bayes::{KnnConfig, knn_bayes_samples};
use contact_eval::metrics::evaluate_par;
use contact_eval::results::TaskRow;
use contact_model::{Occurrence, Task};
use contact_nn::Preset;
use contact_sim::Simulator;

/// Samples per drawn state of each task's training and validation sets.
const TRAIN_PER_STATE: usize = 112;

/// One row per task of `tasks` (name, parsed task), in the given order.
pub fn shipped_tasks(
    tasks: &[(String, Task)],
    plan: &Plan,
    seed: u64,
) -> Result<Vec<TaskRow>, HarnessError> {
    tasks
        .iter()
        .enumerate()
        .map(|(k, (file, t))| row(file, t, plan, seed, k as u64))
        .collect()
}

fn row(file: &str, t: &Task, plan: &Plan, seed: u64, k: u64) -> Result<TaskRow, HarnessError> {
    let s = |j: u64| derive_seed(seed, seeds::TASKS + 8 * k + j);
    let n = t.states().len();
    let train = simulate(t, TRAIN_PER_STATE, s(0))?;
    let validation = simulate(t, TRAIN_PER_STATE, s(1))?;
    let test = simulate(t, plan.tasks_test_per_state, s(2))?;
    let bayes_set = simulate(t, plan.tasks_bayes_per_state, s(3))?;
    let paper = train_on(t, Preset::Paper, &train, None, None, s(4))?;
    let modern = train_on(t, Preset::Modern, &train, Some(&validation), None, s(5))?;
    let analytic = AnalyticEstimator::new(t);
    let a = evaluate_par(&analytic, &test, n)?;
    let np = evaluate_par(&paper.net.estimator, &test, n)?;
    let nm = evaluate_par(&modern.net.estimator, &test, n)?;
    let h = HybridEstimator::new(analytic, modern.net.estimator, n)?;
    let hv = evaluate_par(&h, &test, n)?;
    let bayes = knn_bayes_samples(&bayes_set, n, &KnnConfig::default())?;
    let states = t.states();
    Ok(TaskRow {
        file: file.to_string(),
        name: t.name().to_string(),
        states: n,
        marginal_states: states.iter().filter(|(_, s)| s.marginal).count(),
        not_drawn: n - Simulator::new(t).drawn_states().len(),
        edge_vertex_contacts: states
            .basic_contacts()
            .iter()
            .filter(|c| {
                matches!(
                    t.contacts().get(**c),
                    contact_model::BasicContact::EdgeVertex { .. }
                )
            })
            .count(),
        test_samples: test.len(),
        analytic_soundness_violations: a.candidates.soundness_violations(),
        analytic_unambiguous: a.candidates.overall().fractions().correct_unambiguous,
        net_paper_misclassification: np.decision.misclassification(),
        net_modern_misclassification: nm.decision.misclassification(),
        hybrid_misclassification: hv.decision.misclassification(),
        bayes_limit: bayes.misclassification,
        nominal_states: states
            .iter()
            .filter(|(_, s)| s.occurrence == Occurrence::Nominal)
            .count(),
    })
}
