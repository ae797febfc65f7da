//! The crate's one error type.

use contact_model::EstimateError;

/// Why an evaluation could not be made, or the paper's data not read.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A state index at or past the number of states.
    #[error("state index {index} is out of range: the task has {n_states} states")]
    StateOutOfRange {
        /// The index.
        index: usize,
        /// Number of states.
        n_states: usize,
    },
    /// The number of states is not usable (0, or more than [`crate::metrics::MAX_STATES`]).
    #[error("{0} states: between 1 and {max} are supported", max = crate::metrics::MAX_STATES)]
    StateCount(usize),
    /// An estimator refused a sample.
    #[error("sample {index}: {source}")]
    Estimate {
        /// 0-based position of the sample in its set.
        index: usize,
        /// The estimator's reason.
        source: EstimateError,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what}: {left} and {right} items do not match")]
    LengthMismatch {
        /// What was compared.
        what: &'static str,
        /// First length.
        left: usize,
        /// Second length.
        right: usize,
    },
    /// A confusion matrix could not be built or combined.
    #[error(transparent)]
    Confusion(#[from] contact_nn::ConfusionError),
    /// An input is too small or otherwise unusable.
    #[error("{0}")]
    Input(String),
    /// A net could not be trained.
    #[error(transparent)]
    Net(#[from] contact_nn::NetError),
    /// A net's temperature could not be fitted.
    #[error("calibration: {0}")]
    Calibrate(EstimateError),
    /// An engine motion (an insertion of the closed loop) failed.
    #[error(transparent)]
    Episode(#[from] contact_physics::EpisodeError),
    /// Motions in a changed engine could not be run at all.
    #[error(transparent)]
    Perturbed(#[from] contact_physics::perturb::PerturbedError),
    /// The paper's data (Figure 6 CSV) could not be read.
    #[error("paper data {file}: {message}")]
    PaperData {
        /// Which file.
        file: &'static str,
        /// What is wrong, with the line.
        message: String,
    },
}
