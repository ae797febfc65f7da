//! The library's errors as Python exceptions, with the library's messages.
//!
//! Bad input (a task file, an array, a model file, a hyper-parameter) is a
//! `ValueError`; a file that cannot be written is an `OSError`
//! (`FileExistsError` when it exists and overwriting was not asked for).
//! Reading goes through Python's `pathlib`, whose `OSError`s pass through
//! unchanged.

use contact_formats::files::FileError;
use pyo3::PyErr;
use pyo3::exceptions::{PyFileExistsError, PyOSError, PyValueError};
use std::fmt::Display;

/// A `ValueError` with the error's own message.
pub fn value_error(e: impl Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A failed write of `contact_formats::files` as an `OSError`: the
/// writer's message, and for an existing file the argument that replaces
/// it.
pub fn file_error(e: FileError) -> PyErr {
    match e {
        FileError::Exists { .. } => {
            PyFileExistsError::new_err(format!("{e}; pass overwrite=True to replace it"))
        }
        other => PyOSError::new_err(other.to_string()),
    }
}
