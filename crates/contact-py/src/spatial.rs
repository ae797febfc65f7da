//! The spatial (6-DOF) door: `SpatialTask` (a `kind = "spatial"` task file
//! and its derived formations) and `simulate_spatial` (labelled `(n, 12)`
//! samples); `SpatialAnalyticEstimator` is in `estimators::spatial`,
//! `SpatialNetEstimator` and `SpatialHybridEstimator` in
//! `estimators::spatial_net` (and `NetClassifier` takes any width, `(n,
//! 12)` included).

use crate::errors::value_error;
use crate::input;
use contact_core::{StateGraph, StateIndex, TaskSchema};
use contact_spatial::{Search, SpatialStates, SpatialTask};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A validated spatial task: a convex polyhedral part, the environment's
/// surfaces, every uncertainty bound, the sampling region, and the contact
/// formations derived from them (its states, numbered as ``contact
/// atlas`` lists them). Deriving them takes seconds; the GIL is released
/// meanwhile. An invalid file raises ``ValueError`` naming the field.
#[pyclass(frozen, name = "SpatialTask", module = "contact_estimation._native")]
pub struct PySpatialTask {
    pub task: Arc<SpatialTask>,
    pub states: Arc<SpatialStates>,
}

impl PySpatialTask {
    /// The formation numbers in index order.
    pub fn numbers(&self) -> Vec<i64> {
        (0..self.states.n_states())
            .map(|k| i64::from(self.states.number(StateIndex(k))))
            .collect()
    }

    /// The index of the formation numbered `number`; `ValueError` naming
    /// `what` otherwise.
    pub fn index_of(&self, number: i64, what: &dyn Fn() -> String) -> PyResult<StateIndex> {
        u32::try_from(number)
            .ok()
            .and_then(|n| self.states.index_of_number(n))
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "{} is {number}, which is not a formation number of task `{}` (its formations are numbered 1 to {})",
                    what(),
                    self.task.name(),
                    self.states.n_states()
                ))
            })
    }
}

#[pymethods]
impl PySpatialTask {
    /// Parse and validate a spatial task from TOML text and derive its
    /// formations. ``origin`` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, origin: &str) -> PyResult<PySpatialTask> {
        let (task, states) = py
            .detach(|| {
                SpatialTask::from_toml_str(text, origin).map(|t| {
                    let s = SpatialStates::derive(&t, Search::default());
                    (t, s)
                })
            })
            .map_err(value_error)?;
        Ok(PySpatialTask {
            task: Arc::new(task),
            states: Arc::new(states),
        })
    }

    /// Read a spatial task file (UTF-8 TOML), validate it and derive its
    /// formations, as ``contact atlas --task FILE`` does.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<PySpatialTask> {
        let (name, bytes) = input::read_path(py, path)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            PyValueError::new_err(format!("{name}: the file is not UTF-8 text: {e}"))
        })?;
        PySpatialTask::from_toml(py, &text, &name)
    }

    /// The task's name.
    #[getter]
    fn name(&self) -> &str {
        self.task.name()
    }

    /// SHA-256 (hex) of the task and the formation search: model files
    /// record it.
    #[getter]
    fn fingerprint(&self) -> &str {
        self.states.fingerprint()
    }

    /// Number of formations.
    #[getter]
    fn n_states(&self) -> usize {
        self.states.n_states()
    }

    fn __len__(&self) -> usize {
        self.states.n_states()
    }

    /// Formation numbers in index order (the columns of candidate sets),
    /// int64.
    #[getter]
    fn state_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.numbers())
    }

    /// Each formation's name: its contacts joined by ``+``.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        (0..self.states.n_states())
            .map(|k| self.states.state_name(StateIndex(k)).to_string())
            .collect()
    }

    /// The index of a formation number (its column in candidate sets and
    /// scores).
    fn state_index(&self, number: i64) -> PyResult<usize> {
        Ok(self
            .index_of(number, &|| "the formation number".to_string())?
            .0)
    }

    fn __repr__(&self) -> String {
        format!(
            "SpatialTask({:?}, {} formations)",
            self.task.name(),
            self.states.n_states()
        )
    }
}

/// Sensed rows and their formation numbers.
type Labelled<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// ``per_state`` labelled samples of every formation of ``task``, as
/// ``contact simulate --per-state N --seed S`` writes them: ``(X, y)``
/// with ``X`` ``(n, 12)`` in the columns ``SPATIAL_FIELDS`` (``x, y, z``
/// mm, ``rx, ry, rz`` rad, ``fx, fy, fz`` N, ``tx, ty, tz`` N mm, gripper
/// frame) and ``y`` the formation numbers. The GIL is released while
/// drawing.
#[pyfunction]
pub fn simulate_spatial<'py>(
    py: Python<'py>,
    task: &PySpatialTask,
    per_state: i128,
    seed: i128,
) -> PyResult<Labelled<'py>> {
    let per_state = input::count(per_state, "per_state", 1, 1_000_000)?;
    let seed = input::seed(seed, "seed")?;
    let (t, s) = (task.task.clone(), task.states.clone());
    let samples = py
        .detach(|| contact_spatial_sim::simulate(&t, s.formations(), per_state, seed))
        .map_err(value_error)?;
    let n = samples.len();
    let numbers = task.numbers();
    let mut x = Vec::with_capacity(n * 12);
    let mut y = Vec::with_capacity(n);
    for smp in &samples {
        x.extend_from_slice(&smp.sensed.values);
        y.push(numbers[smp.formation.0]);
    }
    let a = Array2::from_shape_vec((n, 12), x).map_err(value_error)?;
    Ok((PyArray2::from_owned_array(py, a), PyArray1::from_vec(py, y)))
}
