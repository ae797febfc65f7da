//! The crate's one error type.

use contact_model::EstimateError;
use std::path::PathBuf;

/// Why an evaluation, a figure or a report could not be made.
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
    /// The paper's data (Figure 6 CSV) could not be read.
    #[error("paper data {file}: {message}")]
    PaperData {
        /// Which file.
        file: &'static str,
        /// What is wrong, with the line.
        message: String,
    },
    /// Drawing a figure failed.
    #[error("figure `{figure}`: {message}")]
    Plot {
        /// The figure's name.
        figure: String,
        /// The backend's message.
        message: String,
    },
    /// Writing an output file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Encoding results as JSON failed.
    #[error("encoding results.json: {0}")]
    Json(#[from] serde_json::Error),
}
