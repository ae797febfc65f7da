//! The hybrid estimator class (`HybridEstimator`): the analytical
//! candidates ranked by the net.

use super::batch::*;
use crate::errors::value_error;
use crate::task::PyTask;
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_model::SensedSample;
use contact_nn::NetEstimator;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::analytic::analytic_of;
use super::net::PyNet;

type Hybrid = HybridEstimator<AnalyticEstimator, NetEstimator<SensedSample>>;

/// The hybrid estimator: the analytical candidates, ranked by the net.
/// Its candidate sets and configuration sets are the analytical ones; it
/// decides the only candidate, or the one the net scores highest among
/// several, and ``UNDECIDED`` (-1) only when no state is compatible (data
/// the model rules out). It never answers a state the model excludes.
#[pyclass(
    frozen,
    name = "HybridEstimator",
    module = "contact_estimation._native"
)]
pub struct PyHybrid {
    task: Py<PyTask>,
    numbers: Vec<i64>,
    est: Hybrid,
}

impl PyHybrid {
    fn core(&self) -> &Hybrid {
        &self.est
    }
}

estimator_methods!(PyHybrid, core, true, {
    /// The hybrid of ``net``'s task: its analytical estimator and ``net``.
    /// With ``motions_file``, the analytical half allows the file's engine
    /// bounds (as ``AnalyticEstimator(task, motions_file=...)``).
    #[new]
    #[pyo3(signature = (net, *, motions_file = None))]
    fn new(
        py: Python<'_>,
        net: &Bound<'_, PyNet>,
        motions_file: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyHybrid> {
        let net = net.get();
        let task = net.task.clone_ref(py);
        let t = task.get();
        let analytic = analytic_of(py, &t.task, motions_file)?;
        let est = HybridEstimator::new(analytic, net.net.clone(), t.task.states().len())
            .map_err(value_error)?;
        Ok(PyHybrid {
            numbers: t.numbers(),
            task,
            est,
        })
    }

    /// The states compatible with the configuration alone, per row:
    /// ``(n, n_states)`` bool (the analytical ones).
    fn config_candidates<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<bool>>> {
        config_rows(py, self.est.analytic(), &self.numbers, x)
    }

    fn __repr__(&self) -> String {
        format!("HybridEstimator(task={:?})", self.task.get().task.name())
    }
});
