//! The net and hybrid estimator classes of spatial tasks
//! (`SpatialNetEstimator`, `SpatialHybridEstimator`): the planar classes'
//! methods over the formations and rows of 12, so that the analytical,
//! net and hybrid estimators of a spatial task answer side by side.

use super::batch::*;
use super::net::{history_dict, net_for, net_methods, save_model, scores_rows, train_for};
use crate::errors::value_error;
use crate::spatial::PySpatialTask;
use contact_eval::HybridEstimator;
use contact_nn::{History, NetEstimator, model_file};
use contact_spatial::SpatialSample;
use contact_spatial_domains::SpatialAnalytic;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// The neural estimator of a spatial task: a net of 12 inputs and one
/// output per formation (``contact train``'s model of a spatial task),
/// with the competitive layer. ``predict`` always names a formation.
/// Train one with ``SpatialNetEstimator.train`` or load a model file
/// with ``SpatialNetEstimator.load``; ``save`` writes a file ``contact
/// estimate --model`` reads.
#[pyclass(
    frozen,
    name = "SpatialNetEstimator",
    module = "contact_estimation._native"
)]
pub struct PySpatialNet {
    pub(crate) task: Py<PySpatialTask>,
    numbers: Vec<i64>,
    pub(crate) net: NetEstimator<SpatialSample>,
    history: Option<History>,
}

impl PySpatialNet {
    fn core(&self) -> &NetEstimator<SpatialSample> {
        &self.net
    }

    fn of(task: Bound<'_, PySpatialTask>, net: NetEstimator<SpatialSample>) -> PySpatialNet {
        PySpatialNet {
            numbers: task.get().numbers(),
            task: task.unbind(),
            net,
            history: None,
        }
    }
}

net_methods!(PySpatialNet, PySpatialTask, {
    /// Train a net for ``task`` as ``contact train`` does: the same
    /// preset, hidden size, seed and samples give the same model, bit for
    /// bit. ``X`` is ``(n, 12)`` (``SPATIAL_FIELDS``), ``y`` the formation
    /// numbers; ``preset`` and ``validation`` as ``NetEstimator.train``.
    /// The GIL is released while training.
    #[staticmethod]
    #[pyo3(signature = (task, x, y, *, preset = "paper", hidden = 15, seed = 1, validation = None))]
    #[allow(clippy::too_many_arguments)]
    fn train(
        py: Python<'_>,
        task: Bound<'_, PySpatialTask>,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        preset: &str,
        hidden: i128,
        seed: i128,
        validation: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    ) -> PyResult<PySpatialNet> {
        let t = task.get();
        let index_of = |n: i64, what: &dyn Fn() -> String| t.index_of(n, what);
        let (net, history) = train_for(
            py,
            t.states.as_ref(),
            x,
            y,
            &index_of,
            preset,
            hidden,
            seed,
            validation,
        )?;
        let mut out = PySpatialNet::of(task, net);
        out.history = Some(history);
        Ok(out)
    }

    /// Load a model file (as ``contact train --task SPATIAL`` writes it)
    /// for ``task``; a model of another task (or of the same task's
    /// formations derived otherwise), or a damaged file, raises
    /// ``ValueError`` with the command line's message.
    #[staticmethod]
    fn load(
        py: Python<'_>,
        task: Bound<'_, PySpatialTask>,
        path: &Bound<'_, PyAny>,
    ) -> PyResult<PySpatialNet> {
        let (name, bytes) = crate::input::read_path(py, path)?;
        let net = net_for(task.get().states.as_ref(), &bytes, &format!("{name}: "))?;
        Ok(PySpatialNet::of(task, net))
    }

    /// A model from the bytes of a model file, for ``task``.
    #[staticmethod]
    fn from_bytes(task: Bound<'_, PySpatialTask>, data: &[u8]) -> PyResult<PySpatialNet> {
        let net = net_for(task.get().states.as_ref(), data, "")?;
        Ok(PySpatialNet::of(task, net))
    }

    fn __repr__(&self) -> String {
        let m = self.net.model();
        format!(
            "SpatialNetEstimator(task={:?}, preset={:?}, shape=12-{}-{})",
            m.task_name,
            m.preset,
            m.net.shape().n_hidden,
            m.net.shape().n_out
        )
    }
});

type Hybrid = HybridEstimator<SpatialAnalytic, NetEstimator<SpatialSample>>;

/// The hybrid estimator of a spatial task: the analytical candidates
/// (``SpatialAnalyticEstimator``'s), ranked by the net. It decides the
/// only candidate, or the one the net scores highest among several, and
/// ``UNDECIDED`` (-1) only when no formation is compatible; it never
/// answers a formation the analytical method excludes.
#[pyclass(
    frozen,
    name = "SpatialHybridEstimator",
    module = "contact_estimation._native"
)]
pub struct PySpatialHybrid {
    task: Py<PySpatialTask>,
    numbers: Vec<i64>,
    est: Hybrid,
}

impl PySpatialHybrid {
    fn core(&self) -> &Hybrid {
        &self.est
    }
}

estimator_methods!(PySpatialHybrid, core, false, PySpatialTask, {
    /// The hybrid of ``net``'s task: its analytical estimator and ``net``.
    #[new]
    fn new(py: Python<'_>, net: &Bound<'_, PySpatialNet>) -> PyResult<PySpatialHybrid> {
        let net = net.get();
        let task = net.task.clone_ref(py);
        let t = task.get();
        let (tk, st) = (t.task.clone(), t.states.clone());
        let analytic = py.detach(|| SpatialAnalytic::new(&tk, st.formations()));
        let est = HybridEstimator::new(analytic, net.net.clone(), t.numbers().len())
            .map_err(value_error)?;
        Ok(PySpatialHybrid {
            numbers: t.numbers(),
            task,
            est,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "SpatialHybridEstimator(task={:?})",
            self.task.get().task.name()
        )
    }
});
