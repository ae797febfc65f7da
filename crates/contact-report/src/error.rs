//! The crate's one error type.

use contact_eval::EvalError;
use std::path::PathBuf;

/// Why a figure or a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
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
    /// The science behind a figure failed (e.g. the paper's Figure 6 data
    /// could not be read).
    #[error(transparent)]
    Eval(#[from] EvalError),
}
