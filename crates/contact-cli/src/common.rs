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
    /// An output file could not be written (an existing one with the
    /// command line's remedy).
    #[error("{}", file_message(.0))]
    File(#[from] contact_formats::files::FileError),
    /// Sample data could not be read or written.
    #[error("{context}: {source}")]
    Format {
        /// Which file or stream.
        context: String,
        /// The problem.
        source: contact_formats::sample_csv::FormatError,
    },
    /// A binary sample file could not be written or read.
    #[error("{0}")]
    Codec(#[from] contact_formats::sample_binary::SampleFileError),
    /// The simulator failed.
    #[error("{0}")]
    Sim(#[from] contact_sim::SimError),
    /// The spatial task file is invalid.
    #[error("{0}")]
    SpatialTask(#[from] contact_spatial::SpatialTaskError),
    /// The spatial simulator failed.
    #[error("{0}")]
    SpatialSim(#[from] contact_spatial_sim::SimError),
    /// An estimation method could not be set up.
    #[error("{0}")]
    Method(String),
    /// Writing to standard output failed (closed by its reader, full
    /// disk, ...).
    #[error("{}", output_message(.0))]
    Output(std::io::Error),
}

/// The message of [`CliError::File`]: the writer's, and for an existing
/// file the flag that replaces it.
fn file_message(e: &contact_formats::files::FileError) -> String {
    match e {
        contact_formats::files::FileError::Exists { .. } => {
            format!("{e}; pass --force to overwrite it")
        }
        _ => e.to_string(),
    }
}

/// The message of [`CliError::Output`]: a closed pipe said in words.
fn output_message(e: &std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        "cannot write to standard output: it was closed (broken pipe) before everything was \
         written; the output is incomplete"
            .to_string()
    } else {
        format!("cannot write to standard output: {e}")
    }
}

/// Write `line` and a line end to standard output, flushed: a closed
/// output is an error ([`CliError::Output`]), never a panic as `println!`
/// gives.
pub fn print_line(line: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")
        .and_then(|()| out.flush())
        .map_err(CliError::Output)
}

/// Write `line` and a line end to standard error, ignoring a failure: a
/// note must not stop a command, and `eprintln!` panics on a closed
/// standard error.
pub fn note(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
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
        return Err(contact_formats::files::FileError::Exists {
            path: out.to_path_buf(),
        }
        .into());
    }
    Ok(())
}

/// Make the output folder `dir` and refuse, before any is written, every
/// file of `names` in it that exists unless `force`: a refusal leaves no
/// mix of old and new files.
pub fn prepare_folder<'a>(
    dir: &Path,
    names: impl IntoIterator<Item = &'a str>,
    force: bool,
) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Read {
        path: dir.to_path_buf(),
        source,
    })?;
    for name in names {
        refuse_existing(&dir.join(name), force)?;
    }
    Ok(())
}
