//! What the subcommands share: loading the task, the error type, exit
//! codes.

use contact_model::{Task, TaskError};
use std::path::{Path, PathBuf};

/// Exit status when some input lines could not be processed.
pub const EXIT_SOME_FAILED: u8 = 1;
/// Exit status when the command could not run at all.
pub const EXIT_FAILURE: u8 = 2;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The task file is invalid.
    #[error("{0}")]
    Task(#[from] TaskError),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("{0}")]
    File(#[from] contact_sim::files::FileError),
    /// Sample data could not be read or written.
    #[error("{context}: {source}")]
    Format {
        /// Which file or stream.
        context: String,
        /// The problem.
        source: contact_sim::format::FormatError,
    },
    /// A binary sample file could not be written or read.
    #[error("{0}")]
    Codec(#[from] contact_sim::codec::SampleFileError),
    /// The simulator failed.
    #[error("{0}")]
    Sim(#[from] contact_sim::SimError),
    /// An estimation method could not be set up.
    #[error("{0}")]
    Method(String),
    /// Writing to standard output failed.
    #[error("cannot write the output: {0}")]
    Output(std::io::Error),
}

/// Read and validate a task file.
pub fn load_task(path: &Path) -> Result<Task, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(Task::from_toml_str(&text, &path.display().to_string())?)
}

/// A progress bar of `len` steps on a terminal (hidden otherwise), drawn
/// with `template` (indicatif's syntax).
pub fn progress_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Refuse an existing output file before any work unless `force`
/// (`files::write_atomic` checks again when it writes).
pub fn refuse_existing(out: &Path, force: bool) -> Result<(), CliError> {
    if !force && std::fs::symlink_metadata(out).is_ok() {
        return Err(contact_sim::files::FileError::Exists {
            path: out.to_path_buf(),
        }
        .into());
    }
    Ok(())
}
