//! The machine-readable results (`results.json`): every number in the
//! report. Keys are documented in `docs/results.md`. Rates are fractions
//! in `[0, 1]`, times in the unit their key names (`_s` seconds, `_ns`
//! nanoseconds).

use crate::bayes::BayesEstimate;
use crate::metrics::{ClassificationSummary, EvaluationSummary, SetFractions};
use crate::paper::PaperNumbers;
use crate::timing::Timing;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Version of the `results.json` layout.
pub const SCHEMA_VERSION: u32 = 1;

/// Everything `cargo xtask reproduce-paper` measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// Layout version ([`SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// How the run was made.
    pub run: RunInfo,
    /// The task and its derived states.
    pub task: TaskInfo,
    /// Sizes of the simulated sets.
    pub datasets: Datasets,
    /// The paper's numbers, for comparison.
    pub paper: PaperNumbers,
    /// The paper-preset net (15 tanh hidden, linear outputs, traingdx).
    pub net_paper: NetResult,
    /// The modern-preset net.
    pub net_modern: NetResult,
    /// The analytical estimator.
    pub analytic: AnalyticResult,
    /// The hybrid estimator (analytical set ranked by the paper-preset net).
    pub hybrid: HybridResult,
    /// The hybrid ranked by the modern-preset net instead.
    pub hybrid_modern: HybridResult,
    /// The Bayes-error estimate.
    pub bayes_limit: BayesEstimate,
    /// Median on-line time of one estimate, ns.
    pub timing_ns: TimingNs,
    /// Cost of changing the task.
    pub task_change: TaskChange,
    /// The model-selection sweeps.
    pub sweeps: Sweeps,
    /// Error against uncertainty size.
    pub uncertainty_scaling: Vec<ScalingPoint>,
    /// The comparison in brief on every shipped task.
    #[serde(default)]
    pub shipped_tasks: Vec<TaskRow>,
    /// Motions in the physics engine (when the task has a motions file).
    #[serde(default)]
    pub engine: Option<EngineResults>,
    /// Estimation along the engine's motions (with the engine section).
    #[serde(default)]
    pub tracking: Option<TrackingResults>,
}

/// Trackers on the held-out engine motions (`contact-track`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingResults {
    /// Training samples of the filter's net (every labelled step of the
    /// engine training motions).
    pub net_train_samples: usize,
    /// The net's temperature fitted on the validation motions.
    pub temperature: f64,
    /// The fixed-lag smoother's lag, steps (ms).
    pub lag: usize,
    /// Learned transitions: pseudo-counts of staying and of the
    /// command-free row.
    pub dwell_prior: f64,
    /// Back-off pseudo-counts of each command class's row.
    pub backoff: f64,
    /// One row per method, same streams (the held-out strategy motions).
    pub methods: Vec<TrackRow>,
    /// The plan's own motions (held-out insertions with the true state
    /// deciding), `[train, validation, test]` counts: the first two are in
    /// the filter's training and validation with the strategy motions.
    #[serde(default)]
    pub plan_motions: [usize; 3],
    /// The main methods on the held-out plan motions (empty without a
    /// plan).
    #[serde(default)]
    pub plan_methods: Vec<TrackRow>,
    /// The filter's per-state confusion on the held-out strategy motions,
    /// `percent[decision][truth]` of each true state's labelled steps
    /// (undecided steps left out).
    #[serde(default)]
    pub filter_confusion: Vec<Vec<f64>>,
    /// The same on the held-out plan motions (empty without a plan).
    #[serde(default)]
    pub plan_filter_confusion: Vec<Vec<f64>>,
    /// Median wall-clock time of one filter step with its observation
    /// (the net and the analytical test), s.
    pub filter_step_s: f64,
    /// The closed loop: insertions steered by each decider through the
    /// motions file's plan, from the same starts.
    #[serde(default)]
    pub closed_loop: Vec<crate::closed_loop::LoopSummary>,
    /// One held-out motion as the trackers saw it (the report's figure).
    #[serde(default)]
    pub example: Option<TrackTrace>,
    /// The filter on motions it was not trained on
    /// ([`crate::robustness`]); `None` where the run left it out.
    #[serde(default)]
    pub robustness: Option<crate::robustness::RobustnessTable>,
}

/// One held-out motion as the trackers saw it: the true state, each
/// method's decision and the filter's posterior, every `stride` steps.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackTrace {
    /// The strategy that drove the motion.
    pub strategy: String,
    /// Time of each kept step, s.
    pub t: Vec<f64>,
    /// The true state's number per kept step (`None`: not a state).
    pub truth: Vec<Option<u32>>,
    /// Each method's decided state number per kept step.
    pub decisions: Vec<(String, Vec<Option<u32>>)>,
    /// The state numbers, in the order of the posterior's rows.
    pub states: Vec<u32>,
    /// The filter's posterior: one row per state, one value per kept step.
    pub posterior: Vec<Vec<f64>>,
}

/// One method along the motions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackRow {
    /// The method.
    pub method: String,
    /// Per-step misclassification (labelled steps).
    pub misclassification: f64,
    /// Mean detection delay of a true change, ms (steps).
    pub mean_delay_ms: f64,
    /// Share of true changes never detected before the next.
    pub missed_changes: f64,
    /// Decision changes without a true change in the 50 ms before, per
    /// motion.
    pub spurious_per_motion: f64,
    /// Decisions neither the true state nor contiguous with it, per step.
    pub noncontiguous_rate: f64,
    /// Share of labelled steps where the plan's command of the decision
    /// differs from the true state's (`closed_loop::CommandError`); absent
    /// without a plan.
    #[serde(default)]
    pub command_error: Option<f64>,
}

/// The estimators on motions in the rapier engine (the task's motions
/// file: `--motions`, or the one of `data/motions/` that names the task).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineResults {
    /// The motions file, relative to the workspace root when inside it
    /// (as given otherwise).
    pub motions_file: String,
    /// Its strategies.
    pub strategies: Vec<String>,
    /// Motions of the engine training, validation and held-out test sets.
    pub episodes: [usize; 3],
    /// What the held-out test motions hold.
    pub test: contact_physics::MotionStats,
    /// Simulated (recorded) steps per second of one core, measured on the
    /// test motions.
    pub sim_rate_steps_per_s: f64,
    /// Wall-clock time of the whole engine part, s.
    pub elapsed_s: f64,
    /// The analytical method on the labelled test steps.
    pub analytic: EngineAnalytic,
    /// The estimators trained on snapshots, on the test steps.
    pub transfer: Vec<crate::transfer::TransferRow>,
    /// The modern net trained on other data, on the same test steps.
    pub training: Vec<TrainingVariant>,
    /// The first test motion, every 5 ms, for its figure.
    pub example: EpisodeTrace,
}

/// One motion, sampled for drawing (every few milliseconds).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeTrace {
    /// The strategy.
    pub strategy: String,
    /// Time, s.
    pub t: Vec<f64>,
    /// True state number (`None`: free or unmapped).
    pub state: Vec<Option<u32>>,
    /// The actual reference point, mm.
    pub x: Vec<f64>,
    /// The actual reference point, mm.
    pub y: Vec<f64>,
    /// Sensed force, N.
    pub fx: Vec<f64>,
    /// Sensed force, N.
    pub fy: Vec<f64>,
    /// Sensed torque, N mm.
    pub tau: Vec<f64>,
}

/// The analytical method on engine steps: built from the task as it is
/// (the quasi-static model), from the task with the unbalanced-wrench
/// bound derived from the robot and the part added to the sensor error
/// (`bounded_*`, `contact_physics::engine_task`), and with the
/// labels' quasi-static threshold as that bound (`threshold_*`, what it was
/// given before the bound was derived).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineAnalytic {
    /// Labelled steps (a derived state: marks contact, dynamic, outside).
    pub steps: u64,
    /// Of them quasi-static (mark contact).
    pub quasi_static_steps: u64,
    /// The unbalanced-force bound per component, N (derived from the robot
    /// and the part, `contact_physics::unbalanced_bound`).
    pub unbalanced_force: f64,
    /// The unbalanced-torque bound, N mm.
    pub unbalanced_torque: f64,
    /// The labels' threshold of a quasi-static step (`labels.dynamic_force`,
    /// N, and `dynamic_torque`, N mm).
    #[serde(default)]
    pub dynamic_threshold: [f64; 2],
    /// The contact-compliance bound (`uncertainty.penetration` of the
    /// bounded task), mm.
    #[serde(default)]
    pub penetration: f64,
    /// The task as it is: labelled steps whose true state it excluded.
    pub violations: u64,
    /// Of them quasi-static.
    pub quasi_static_violations: u64,
    /// The task as it is: share of quasi-static steps with exactly the true
    /// state as candidate.
    pub unambiguous: f64,
    /// With the bounds: quasi-static steps whose true state it excluded.
    pub bounded_violations: u64,
    /// With the bounds: labelled steps (dynamic ones included) whose true
    /// state it excluded.
    pub bounded_violations_all: u64,
    /// With the bounds: share of quasi-static steps with exactly the true
    /// state.
    pub bounded_unambiguous: f64,
    /// With the bounds: mean candidate-set size on quasi-static steps.
    pub bounded_mean_set_size: f64,
    /// Share of single answers on the snapshot test set: the task as it is,
    /// and with the bounds (the snapshots drawn from each model).
    pub snapshot_unambiguous: [f64; 2],
    /// With the threshold as the bound: quasi-static steps whose true state
    /// it excluded.
    #[serde(default)]
    pub threshold_violations: u64,
    /// With the threshold as the bound: labelled steps inside the region
    /// (dynamic ones included) whose true state it excluded.
    #[serde(default)]
    pub threshold_violations_all: u64,
    /// With the threshold as the bound: share of quasi-static steps with
    /// exactly the true state.
    #[serde(default)]
    pub threshold_unambiguous: f64,
    /// With the threshold as the bound: share of single answers on
    /// snapshots drawn from that model.
    #[serde(default)]
    pub threshold_snapshot_unambiguous: f64,
}

/// The modern net trained on one kind of data, measured on snapshots and on
/// the held-out engine steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingVariant {
    /// What it was trained on.
    pub data: String,
    /// Training samples.
    pub train_samples: usize,
    /// Misclassification on the snapshot test set.
    pub snapshot_misclassification: f64,
    /// Misclassification on the held-out engine steps.
    pub engine_misclassification: f64,
}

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

/// How the run was made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Master seed; every random process derives its seed from it.
    pub seed: u64,
    /// Whether this was the small `--quick` run.
    pub quick: bool,
    /// Task file used.
    pub task_file: String,
}

/// One derived state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateInfo {
    /// State number.
    pub number: u32,
    /// Its basic contacts, e.g. `A-floor+B-floor`.
    pub contacts: String,
    /// `C-face`, `C-edge` or `C-vertex`.
    pub cell: String,
}

/// The task and its states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskInfo {
    /// Task name.
    pub name: String,
    /// Fingerprint of the task file.
    pub fingerprint: String,
    /// The derived states in number order.
    pub states: Vec<StateInfo>,
    /// Derived contiguity matrix.
    pub contiguity: Vec<Vec<bool>>,
    /// Whether it equals the paper's Figure 6 (left).
    pub contiguity_matches_paper: bool,
    /// State-number pairs `(a, b)`, `a < b`, where the two differ.
    pub contiguity_differences: Vec<(u32, u32)>,
}

/// Sizes of the simulated sets (samples).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Datasets {
    /// Training set (balanced).
    pub train: usize,
    /// Validation set (early stopping).
    pub validation: usize,
    /// The paper-sized test set.
    pub test: usize,
    /// Its samples per state.
    pub test_per_state: usize,
    /// The large test set, for stable figures.
    pub large_test: usize,
    /// Samples of the Bayes-error estimate.
    pub bayes: usize,
}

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

/// One point of a sweep: a setting and the test misclassification over
/// several seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The setting (hidden neurons, or training-set size in samples).
    pub x: f64,
    /// Mean over seeds.
    pub mean: f64,
    /// Sample standard deviation over seeds.
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Every seed's value.
    pub values: Vec<f64>,
}

impl SweepPoint {
    /// Summarize the values of one setting.
    pub fn from_values(x: f64, values: Vec<f64>) -> SweepPoint {
        let n = values.len().max(1) as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = if values.len() > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        SweepPoint {
            x,
            mean,
            sd,
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            values,
        }
    }
}

/// The paper's model selection, measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sweeps {
    /// Seeds per setting.
    pub seeds: usize,
    /// Preset used.
    pub preset: String,
    /// Test misclassification against hidden neurons (training set of the
    /// paper's size).
    pub hidden: Vec<SweepPoint>,
    /// Test misclassification against training-set size (15 hidden).
    pub train_size: Vec<SweepPoint>,
    /// Hidden neurons of least mean error (0 for an empty sweep).
    pub best_hidden: usize,
    /// Hidden counts whose mean is within one standard error of the best.
    pub hidden_near_best: Vec<usize>,
}

impl Sweeps {
    /// The sweeps, with [`Sweeps::best_hidden`] and
    /// [`Sweeps::hidden_near_best`] chosen from `hidden` by
    /// [`one_standard_error`] over `seeds` seeds per point.
    pub fn new(
        seeds: usize,
        preset: &str,
        hidden: Vec<SweepPoint>,
        train_size: Vec<SweepPoint>,
    ) -> Sweeps {
        let choice = one_standard_error(&hidden, seeds);
        let as_count = |x: f64| x as usize;
        Sweeps {
            seeds,
            preset: preset.to_string(),
            best_hidden: choice.as_ref().map_or(0, |c| as_count(c.least_error)),
            hidden_near_best: choice
                .map(|c| c.within_one_se.into_iter().map(as_count).collect())
                .unwrap_or_default(),
            hidden,
            train_size,
        }
    }

    /// The one-standard-error rule's pick: the smallest hidden count whose
    /// mean is within one standard error of the best; `None` for an empty
    /// sweep.
    pub fn hidden_by_one_se_rule(&self) -> Option<usize> {
        self.hidden_near_best.iter().copied().min()
    }
}

/// The one-standard-error rule over the points of a sweep, each the mean
/// of `seeds` runs.
#[derive(Clone, Debug, PartialEq)]
pub struct OneSeChoice {
    /// Setting of least mean error (the first one on a tie).
    pub least_error: f64,
    /// Standard error of that mean: its sample standard deviation over
    /// `sqrt(seeds)`.
    pub standard_error: f64,
    /// Settings whose mean is at most the least mean plus one standard
    /// error, in the sweep's order (the least one among them).
    pub within_one_se: Vec<f64>,
    /// The rule's pick: the smallest setting within one standard error
    /// (the simplest model as good as the best within its noise).
    pub chosen: f64,
}

/// Apply the one-standard-error rule to `points` (means over `seeds`
/// seeds); `None` when there are no points.
pub fn one_standard_error(points: &[SweepPoint], seeds: usize) -> Option<OneSeChoice> {
    let best = points.iter().min_by(|a, b| a.mean.total_cmp(&b.mean))?;
    let standard_error = best.sd / (seeds.max(1) as f64).sqrt();
    let within_one_se: Vec<f64> = points
        .iter()
        .filter(|p| p.mean <= best.mean + standard_error)
        .map(|p| p.x)
        .collect();
    let chosen = within_one_se.iter().copied().fold(best.x, f64::min);
    Some(OneSeChoice {
        least_error: best.x,
        standard_error,
        within_one_se,
        chosen,
    })
}

/// One uncertainty scale: every bound multiplied by `factor`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingPoint {
    /// Scale factor of all uncertainty bounds.
    pub factor: f64,
    /// Analytical: candidates exactly `{truth}`.
    pub analytic_unambiguous: f64,
    /// Analytical: soundness violations (count).
    pub analytic_soundness_violations: u64,
    /// Analytical: mean number of candidates.
    pub analytic_mean_set_size: f64,
    /// Paper-preset net retrained at this scale: misclassification.
    pub net_misclassification: f64,
    /// Hybrid at this scale: misclassification.
    pub hybrid_misclassification: f64,
    /// Test samples.
    pub samples: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point of mean `m` over two seeds with standard error `se`: the
    /// values `m - se`, `m + se` have sample standard deviation
    /// `se * sqrt(2)`, so over two seeds the standard error is `se`.
    fn point(x: f64, m: f64, se: f64) -> SweepPoint {
        SweepPoint::from_values(x, vec![m - se, m + se])
    }

    #[test]
    fn the_rule_picks_a_smaller_net_within_one_standard_error_of_the_least_error() {
        // least mean error at 20 hidden (9.0% +- 1.0%); 10 hidden (9.5%) is
        // within one standard error of it, 5 hidden (12%) is not
        let pts = [
            point(5.0, 0.12, 0.0),
            point(10.0, 0.095, 0.001),
            point(20.0, 0.09, 0.01),
        ];
        let c = one_standard_error(&pts, 2).expect("points");
        assert_eq!(c.least_error, 20.0);
        assert!((c.standard_error - 0.01).abs() < 1e-12);
        assert_eq!(c.within_one_se, vec![10.0, 20.0]);
        assert_eq!(c.chosen, 10.0);
        let s = Sweeps::new(2, "paper", pts.to_vec(), vec![]);
        assert_eq!(s.best_hidden, 20);
        assert_eq!(s.hidden_near_best, vec![10, 20]);
        assert_eq!(s.hidden_by_one_se_rule(), Some(10));
    }

    #[test]
    fn the_rule_picks_the_least_error_when_no_smaller_net_is_that_close() {
        // the same sweep with a tight best point (+- 0.1%): 10 hidden is
        // now 0.5 points, five standard errors, worse
        let pts = [
            point(5.0, 0.12, 0.0),
            point(10.0, 0.095, 0.001),
            point(20.0, 0.09, 0.001),
            point(40.0, 0.0905, 0.004),
        ];
        let c = one_standard_error(&pts, 2).expect("points");
        assert_eq!(c.least_error, 20.0);
        assert_eq!(c.within_one_se, vec![20.0, 40.0]);
        assert_eq!(c.chosen, 20.0);
        let s = Sweeps::new(2, "paper", pts.to_vec(), vec![]);
        assert_eq!(s.hidden_by_one_se_rule(), Some(20));
    }

    #[test]
    fn an_empty_sweep_chooses_nothing() {
        assert_eq!(one_standard_error(&[], 3), None);
        let s = Sweeps::new(3, "paper", vec![], vec![]);
        assert_eq!((s.best_hidden, s.hidden_near_best.len()), (0, 0));
        assert_eq!(s.hidden_by_one_se_rule(), None);
    }
}
