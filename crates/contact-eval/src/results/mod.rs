//! The machine-readable results (`results.json`): every number in the
//! report. Keys are documented in `docs/results.md`. Rates are fractions
//! in `[0, 1]`, times in the unit their key names (`_s` seconds, `_ns`
//! nanoseconds).
//!
//! [`Results`] is the whole file; its sections live in one module each:
//! * [`methods`]: the nets, the analytical and the hybrid method on the
//!   snapshot test set, and their timings.
//! * [`tasks`]: the comparison on every shipped task and the cost of
//!   changing the task.
//! * [`sweeps`]: the model-selection sweeps with the one-standard-error
//!   rule, and error against uncertainty size.
//! * [`engine`]: the estimators on the rapier engine's motions.
//! * [`tracking`]: the trackers on the engine's held-out motions.

pub mod engine;
pub mod methods;
pub mod sweeps;
pub mod tasks;
pub mod tracking;

pub use engine::{EngineAnalytic, EngineResults, EpisodeTrace, TrainingVariant};
pub use methods::{AnalyticResult, EpochHistory, HybridResult, NetResult, SeedSpread, TimingNs};
pub use sweeps::{OneSeChoice, ScalingPoint, SweepPoint, Sweeps, one_standard_error};
pub use tasks::{TaskChange, TaskRow};
pub use tracking::{TrackRow, TrackTrace, TrackingResults};

use crate::bayes::BayesEstimate;
use crate::error::EvalError;
use crate::paper::{self, PaperNumbers};
use contact_model::Task;
use serde::{Deserialize, Serialize};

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

impl TaskInfo {
    /// The task's name, fingerprint and derived states, with its
    /// contiguity matrix compared with the paper's Figure 6 (the pairs that
    /// differ, when the two have the same number of states).
    pub fn of(task: &Task) -> Result<TaskInfo, EvalError> {
        let st = task.states();
        let contiguity = st.contiguity_matrix();
        let paper = paper::figure6()?.contiguity_bool();
        let numbers: Vec<u32> = st.iter().map(|(_, s)| s.number).collect();
        let mut differences = Vec::new();
        let same_shape = paper.len() == contiguity.len();
        if same_shape {
            for a in 0..contiguity.len() {
                for b in a + 1..contiguity.len() {
                    if contiguity[a][b] != paper[a][b] {
                        differences.push((numbers[a], numbers[b]));
                    }
                }
            }
        }
        Ok(TaskInfo {
            name: task.name().to_string(),
            fingerprint: task.fingerprint().to_string(),
            states: st
                .iter()
                .map(|(_, s)| StateInfo {
                    number: s.number,
                    contacts: s.name.clone(),
                    cell: s.kind.to_string(),
                })
                .collect(),
            contiguity,
            contiguity_matches_paper: same_shape && differences.is_empty(),
            contiguity_differences: differences,
        })
    }
}
