//! The comparison in brief on every shipped task, and the cost of
//! changing the task (recomputing the domains against resimulating and
//! retraining).

use serde::{Deserialize, Serialize};

/// The comparison in brief on one task (test error rates are fractions).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskRow {
    /// Task file, relative to `data/tasks/`.
    pub file: String,
    /// The task's name.
    pub name: String,
    /// Derived states.
    pub states: usize,
    /// States found in the nominal geometry.
    pub nominal_states: usize,
    /// States found only under deviations.
    pub marginal_states: usize,
    /// States left out of the simulated sets (found only at the extremes).
    pub not_drawn: usize,
    /// Basic contacts of the part-edge-on-vertex kind among the states'.
    pub edge_vertex_contacts: usize,
    /// Samples of the test set.
    pub test_samples: usize,
    /// Test samples whose true state the analytical method excluded.
    pub analytic_soundness_violations: u64,
    /// Share of test samples with exactly the true state as candidate.
    pub analytic_unambiguous: f64,
    /// Misclassification of the paper-preset net.
    pub net_paper_misclassification: f64,
    /// Misclassification of the modern-preset net.
    pub net_modern_misclassification: f64,
    /// Misclassification of the hybrid (analytical set ranked by the modern net).
    pub hybrid_misclassification: f64,
    /// The k-NN estimate of the Bayes error.
    pub bayes_limit: f64,
}

/// Cost of changing the task: the analytical method recomputes its
/// domains; the learning method resimulates and retrains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskChange {
    /// The second task file (empty for a variant of the first task).
    pub task_file: String,
    /// Its name.
    pub task_name: String,
    /// What the second task is, in words (another task file, or the
    /// variant of the first task the harness derived).
    #[serde(default)]
    pub variant: String,
    /// Recomputing the analytical domains, s.
    pub domains_s: f64,
    /// Simulating the training, validation and test sets, s.
    pub simulate_s: f64,
    /// Training the paper-preset net, s.
    pub train_paper_s: f64,
    /// Training the modern-preset net, s.
    pub train_modern_s: f64,
    /// Analytical soundness violations on the second task's test set.
    pub analytic_soundness_violations: u64,
    /// Analytical unambiguous fraction on the second task.
    pub analytic_unambiguous_fraction: f64,
    /// Paper-preset net misclassification on the second task.
    pub net_paper_misclassification: f64,
    /// The first task's paper net applied unchanged to the second task.
    pub stale_net_misclassification: f64,
    /// Test samples of the second task.
    pub test_samples: usize,
}
