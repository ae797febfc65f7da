//! The analytical estimator class of spatial tasks
//! (`SpatialAnalyticEstimator`).

use super::batch::*;
use crate::spatial::PySpatialTask;
use contact_spatial_domains::SpatialAnalytic;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The analytical estimator of a spatial task: the formations compatible
/// with a sensed pose and wrench under every uncertainty bound (a sound
/// outer test of each contact's reach, then a conic test of the wrench).
/// It never excludes the true formation of a sample of the task's model;
/// ``predict`` names one only when exactly one remains.
#[pyclass(
    frozen,
    name = "SpatialAnalyticEstimator",
    module = "contact_estimation._native"
)]
pub struct PySpatialAnalytic {
    task: Py<PySpatialTask>,
    numbers: Vec<i64>,
    est: SpatialAnalytic,
}

impl PySpatialAnalytic {
    fn core(&self) -> &SpatialAnalytic {
        &self.est
    }
}

estimator_methods!(PySpatialAnalytic, core, false, PySpatialTask, {
    /// The analytical estimator over ``task``'s formations.
    #[new]
    fn new(py: Python<'_>, task: Bound<'_, PySpatialTask>) -> PySpatialAnalytic {
        let t = task.get();
        let (tk, st) = (t.task.clone(), t.states.clone());
        let est = py.detach(|| SpatialAnalytic::new(&tk, st.formations()));
        PySpatialAnalytic {
            numbers: t.numbers(),
            task: task.unbind(),
            est,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "SpatialAnalyticEstimator(task={:?})",
            self.task.get().task.name()
        )
    }
});
