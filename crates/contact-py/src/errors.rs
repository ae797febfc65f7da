//! The library's errors as Python exceptions, with the library's messages.
//!
//! Bad input (a task file, an array, a model file, a hyper-parameter) is a
//! `ValueError`; a file that cannot be written is an `OSError`
//! (`FileExistsError` when it exists and overwriting was not asked for).
//! Reading goes through Python's `pathlib`, whose `OSError`s pass through
//! unchanged.

use contact_sim::files::FileError;
use pyo3::PyErr;
use pyo3::exceptions::{PyFileExistsError, PyOSError, PyValueError};
use std::fmt::Display;

/// A `ValueError` with the error's own message.
pub fn value_error(e: impl Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A failed write of `contact_sim::files` as an `OSError`.
pub fn file_error(e: FileError) -> PyErr {
    match e {
        // the library's message speaks of the command line's --force
        FileError::Exists { path } => PyFileExistsError::new_err(format!(
            "{} already exists; pass overwrite=True to replace it",
            path.display()
        )),
        other => PyOSError::new_err(other.to_string()),
    }
}
