//! `contact_estimation`: the project's task, simulator and estimators for
//! Python, from numpy arrays, and a scikit-learn classifier over its net.
//!
//! This crate is the native half of the package (`contact_estimation._native`,
//! built by maturin from `pyproject.toml` beside this file); the Python
//! half (`python/contact_estimation/`) adds the scikit-learn estimator,
//! named tuples for the simulator's arrays, and the type stubs.
//!
//! # Code map
//!
//! * `input`: numpy arrays in (read in place whatever their strides; other
//!   array-likes through `numpy.asarray`), batch work over rows (the GIL
//!   released, rayon's threads from [`input::PARALLEL_FROM`] rows on),
//!   arguments checked into the library's types.
//! * `errors`: the library's typed errors as Python exceptions with the
//!   library's messages (`ValueError`; `OSError` for files).
//! * `task`: `Task` and `State`.
//! * `simulate`: `simulate`, the sample set of `contact simulate`.
//! * `estimators`: `AnalyticEstimator`, `NetEstimator` (a trained net for
//!   a task; model files as `contact train` writes them), `HybridEstimator`;
//!   for spatial tasks `SpatialAnalyticEstimator`, `SpatialNetEstimator`,
//!   `SpatialHybridEstimator`.
//! * `engine`: `motions`, the trajectories of `contact motions`; the
//!   engine bounds of a motions file for the analytical method
//!   (`motions_file=`).
//! * `filter`: `Filter`, the hidden-Markov filter of `contact track`
//!   (built by `contact_eval::filter`).
//! * `classifier`: `NetCore`, the task-free net behind the scikit-learn
//!   estimator `contact_estimation.NetClassifier`.
//!
//! **Architecture invariant:** a thin layer like `contact-cli`: it converts
//! arrays and errors and calls the libraries, which do the science. Its
//! Rust code opens no file: it reads through Python's own `pathlib` (so a
//! missing file is Python's `FileNotFoundError`) and writes through
//! `contact_formats::files`, the workspace's atomic writer.
//!
//! # Units
//! Sensed samples are rows `x, y` (mm), `phi` (rad), `fx, fy` (N), `tau`
//! (N mm), the column order of the sample files
//! (`contact_model::sample::FIELDS`).
//!
//! Everything is behind the `python` feature (on when maturin builds the
//! package), so that the workspace builds and tests without Python.

#![cfg(feature = "python")]

mod classifier;
mod engine;
mod errors;
mod estimators;
mod filter;
mod input;
mod simulate;
mod spatial;
mod task;

use pyo3::prelude::*;

/// The native half of `contact_estimation` (see the package's docstring).
#[pymodule]
mod _native {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::task::{PyState, PyTask};

    #[pymodule_export]
    use crate::simulate::simulate;

    #[pymodule_export]
    use crate::estimators::{
        PyAnalytic, PyHybrid, PyNet, PySpatialAnalytic, PySpatialHybrid, PySpatialNet,
    };

    #[pymodule_export]
    use crate::spatial::{PySpatialTask, simulate_spatial};

    #[pymodule_export]
    use crate::engine::motions;

    #[pymodule_export]
    use crate::filter::PyFilter;

    #[pymodule_export]
    use crate::classifier::{NetCore, netcore_from_state};

    /// The decision of an estimate that names no single state (state
    /// numbers are never negative).
    #[pymodule_export]
    const UNDECIDED: i64 = crate::estimators::UNDECIDED;

    /// The most hidden neurons a net takes (`contact train --hidden`'s
    /// bound, and the model-file reader's).
    #[pymodule_export]
    const MAX_HIDDEN: usize = contact_nn::MAX_HIDDEN;

    /// The names of the six sensed columns, in order: x, y (mm), phi
    /// (rad), fx, fy (N), tau (N mm).
    #[pymodule_export]
    const FIELDS: [&str; 6] = contact_model::sample::FIELDS;

    /// The names of a spatial task's twelve sensed columns, in order: x,
    /// y, z (mm), rx, ry, rz (rad, a rotation vector), fx, fy, fz (N), tx,
    /// ty, tz (N mm).
    #[pymodule_export]
    const SPATIAL_FIELDS: [&str; 12] = contact_spatial::pose::SAMPLE_COLUMNS;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
