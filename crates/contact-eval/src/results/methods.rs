//! The methods on the snapshot test set: the nets (with their training
//! histories and seed spreads), the analytical method, the hybrid, and the
//! median on-line time of one estimate.

use super::sweeps::SweepPoint;
use crate::metrics::{ClassificationSummary, EvaluationSummary, SetFractions};
use crate::timing::Timing;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Misclassification per epoch, fractions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpochHistory {
    /// Epoch numbers (1-based).
    pub epoch: Vec<usize>,
    /// On the training set.
    pub train: Vec<f64>,
    /// On the independent test set.
    pub test: Vec<f64>,
}

/// One trained net.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NetResult {
    /// Preset name (`paper`, `modern`).
    pub preset: String,
    /// Hidden neurons.
    pub hidden: usize,
    /// Epochs trained.
    pub epochs: usize,
    /// Why training stopped.
    pub stop_reason: String,
    /// Wall-clock training time, s.
    pub training_time_s: f64,
    /// Misclassification on the large test set (overall).
    pub misclassification: f64,
    /// Decisions in a state not contiguous with the truth, large test set.
    pub non_contiguous: f64,
    /// Misclassification on the paper-sized test set.
    pub small_test_misclassification: f64,
    /// Fraction of large-test decisions that the analytical method rules
    /// out (outside its candidates).
    pub ruled_out: f64,
    /// Large test set: the confusion matrix and rates.
    pub large_test: ClassificationSummary,
    /// Paper-sized test set: the confusion matrix and rates.
    pub small_test: ClassificationSummary,
    /// Per epoch (Figure 4).
    pub history: EpochHistory,
    /// The same preset trained with other seeds on the same sets.
    #[serde(default)]
    pub seeds: Option<SeedSpread>,
}

/// A preset's spread over training seeds (the same data): the headline
/// net's seed first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeedSpread {
    /// The training seeds.
    pub seeds: Vec<u64>,
    /// Misclassification on the large test set (`x`: the number of seeds).
    pub large_test: SweepPoint,
    /// Misclassification on the paper-sized test set.
    pub small_test: SweepPoint,
    /// Training time of each seed, s.
    pub training_time_s: Vec<f64>,
}

/// The analytical estimator on the large test set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AnalyticResult {
    /// Samples estimated.
    pub samples: u64,
    /// Samples whose candidates exclude the true state (wrong or empty):
    /// zero if the method is sound.
    pub soundness_violations: u64,
    /// Configuration-and-force candidates exactly `{truth}`.
    pub unambiguous_fraction: f64,
    /// Several candidates including the truth.
    pub ambiguous_fraction: f64,
    /// No candidate.
    pub empty_fraction: f64,
    /// Mean number of candidates.
    pub mean_set_size: f64,
    /// The same with the configuration alone.
    pub config_only: SetFractions,
    /// Per state, with force.
    pub per_state: Vec<SetFractions>,
    /// Per state, configuration alone.
    pub config_per_state: Vec<SetFractions>,
    /// Off-line computation of the domains, s.
    pub domains_time_s: f64,
    /// Full evaluation (decision = the single candidate).
    pub evaluation: EvaluationSummary,
}

/// The hybrid estimator on the large test set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HybridResult {
    /// Misclassification (an empty analytical set counts as an error).
    pub misclassification: f64,
    /// Decisions in a state not contiguous with the truth.
    pub non_contiguous: f64,
    /// Samples without a decision (empty analytical set).
    pub undecided: f64,
    /// The confusion matrix and rates.
    pub summary: ClassificationSummary,
    /// Misclassification on the paper-sized test set.
    pub small_test_misclassification: f64,
}

/// Median on-line time of one estimate, ns (machine-dependent: the one
/// part of `results.json` a seed does not fix).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingNs {
    /// The analytical estimator.
    pub analytic: f64,
    /// The paper-preset net.
    pub net: f64,
    /// The modern-preset net.
    pub net_modern: f64,
    /// The hybrid estimator.
    pub hybrid: f64,
    /// Each measurement in full, by method name.
    pub details: BTreeMap<String, Timing>,
}

impl AnalyticResult {
    /// The analytical method's row from its evaluation `summary` on the
    /// large test set and the median time of building its domains, s.
    pub fn from_summary(summary: EvaluationSummary, domains_time_s: f64) -> AnalyticResult {
        AnalyticResult {
            samples: summary.samples,
            soundness_violations: summary.candidates.soundness_violations,
            unambiguous_fraction: summary.candidates.overall.correct_unambiguous,
            ambiguous_fraction: summary.candidates.overall.ambiguous_with_truth,
            empty_fraction: summary.candidates.overall.empty,
            mean_set_size: summary.candidates.overall.mean_set_size,
            config_only: summary.config_candidates.overall,
            per_state: summary.candidates.per_state.clone(),
            config_per_state: summary.config_candidates.per_state.clone(),
            domains_time_s,
            evaluation: summary,
        }
    }
}

impl TimingNs {
    /// The medians of the methods named `analytic`, `net`, `net_modern`
    /// and `hybrid` in `details` (NaN for one not timed), with every
    /// measurement in full.
    pub fn from_details(details: BTreeMap<String, Timing>) -> TimingNs {
        let median = |name: &str| details.get(name).map_or(f64::NAN, |t| t.median_ns);
        TimingNs {
            analytic: median("analytic"),
            net: median("net"),
            net_modern: median("net_modern"),
            hybrid: median("hybrid"),
            details,
        }
    }
}
