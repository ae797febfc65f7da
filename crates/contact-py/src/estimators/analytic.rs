//! The analytical estimator class (`AnalyticEstimator`): the states
//! compatible with a sample under every uncertainty bound.

use super::batch::*;
use crate::task::PyTask;
use contact_domains::AnalyticEstimator;
use contact_model::Task;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The analytical estimator of a task (the paper's section 2): the states
/// compatible with the sensed configuration and wrench under every
/// uncertainty bound, from domains built in closed form. It never
/// excludes the true state of a sample drawn from the task's model;
/// ``predict`` names a state only when exactly one candidate remains
/// (``UNDECIDED``, -1, otherwise).
#[pyclass(
    frozen,
    name = "AnalyticEstimator",
    module = "contact_estimation._native"
)]
pub struct PyAnalytic {
    task: Py<PyTask>,
    numbers: Vec<i64>,
    est: AnalyticEstimator,
    bounded: bool,
}

/// The analytical estimator of `task`, with the engine bounds of
/// `motions_file` when given (GIL released while building).
pub(crate) fn analytic_of(
    py: Python<'_>,
    task: &Task,
    motions_file: Option<&Bound<'_, PyAny>>,
) -> PyResult<AnalyticEstimator> {
    match motions_file {
        Some(m) => {
            let bounded = crate::engine::bounded_task(py, task, m)?;
            Ok(py.detach(|| AnalyticEstimator::new(&bounded)))
        }
        None => Ok(py.detach(|| AnalyticEstimator::new(task))),
    }
}

impl PyAnalytic {
    fn core(&self) -> &AnalyticEstimator {
        &self.est
    }
}

estimator_methods!(PyAnalytic, core, true, {
    /// Build the domains of ``task`` (off-line; microseconds to
    /// milliseconds). With ``motions_file`` (a motions file naming the
    /// task), they allow its engine bounds (the unbalanced-wrench bound
    /// derived from its robot and the part, its labels' contact
    /// penetration), as ``contact estimate --motions``: the model of every
    /// labelled engine step inside the task's region.
    #[new]
    #[pyo3(signature = (task, *, motions_file = None))]
    fn new(
        py: Python<'_>,
        task: Bound<'_, PyTask>,
        motions_file: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyAnalytic> {
        let t = task.get();
        let est = analytic_of(py, &t.task, motions_file)?;
        Ok(PyAnalytic {
            numbers: t.numbers(),
            task: task.unbind(),
            est,
            bounded: motions_file.is_some(),
        })
    }

    /// The states compatible with the configuration alone, per row:
    /// ``(n, n_states)`` bool.
    fn config_candidates<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<bool>>> {
        config_rows(py, &self.est, &self.numbers, x)
    }

    fn __repr__(&self) -> String {
        format!(
            "AnalyticEstimator(task={:?}{})",
            self.task.get().task.name(),
            if self.bounded { ", engine bounds" } else { "" }
        )
    }
});
