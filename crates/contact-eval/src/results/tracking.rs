//! The trackers on the held-out engine motions (`contact-track`): rates
//! per tracker and the traces of a few motions.

use serde::{Deserialize, Serialize};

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
