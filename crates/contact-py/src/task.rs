//! `Task` and `State`: a validated task file and its derived states.

use crate::errors::value_error;
use contact_model::{Occurrence, StateIndex, Task};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A validated task: the part, the environment, every uncertainty bound,
/// the sampling region, and the contact states derived from them.
///
/// Load one with ``Task.from_file(path)`` or ``Task.from_toml(text,
/// origin)``; an invalid file raises ``ValueError`` with the library's
/// message (the file, the key, what is allowed). Deriving the states takes
/// from milliseconds (block-corner) to about a second (peg-in-hole); the
/// GIL is released meanwhile.
#[pyclass(frozen, name = "Task", module = "contact_estimation._native")]
pub struct PyTask {
    pub task: Arc<Task>,
}

impl PyTask {
    /// The task's state numbers in index order, as `i64`.
    pub fn numbers(&self) -> Vec<i64> {
        self.task
            .states()
            .iter()
            .map(|(_, s)| i64::from(s.number))
            .collect()
    }

    /// The state index of a state number, or a `ValueError` naming the
    /// allowed numbers (`what` says where the number came from).
    pub fn index_of(&self, number: i64, what: &dyn Fn() -> String) -> PyResult<StateIndex> {
        u32::try_from(number)
            .ok()
            .and_then(|n| self.task.states().index_of_number(n))
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "{} is {number}, which is not a state number of task `{}` (its states: {})",
                    what(),
                    self.task.name(),
                    self.numbers()
                        .iter()
                        .map(|n| n.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }
}

fn occurrence_name(o: Occurrence) -> &'static str {
    match o {
        Occurrence::Nominal => "nominal",
        Occurrence::UnderDeviations => "under-deviations",
        Occurrence::AtExtremes => "at-extremes",
    }
}

#[pymethods]
impl PyTask {
    /// Parse and validate a task from TOML text. ``origin`` names it in
    /// error messages (the command line uses the file's path).
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, origin: &str) -> PyResult<PyTask> {
        let task = py
            .detach(|| Task::from_toml_str(text, origin))
            .map_err(value_error)?;
        Ok(PyTask {
            task: Arc::new(task),
        })
    }

    /// Read a task file (UTF-8 TOML) and validate it, as ``contact
    /// --task FILE`` does: the same messages, naming the path as given. A
    /// file that cannot be read raises Python's own ``OSError``.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<PyTask> {
        let (name, bytes) = crate::input::read_path(py, path)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            PyValueError::new_err(format!("{name}: the file is not UTF-8 text: {e}"))
        })?;
        PyTask::from_toml(py, &text, &name)
    }

    /// The task's name (``name`` in the file).
    #[getter]
    fn name(&self) -> &str {
        self.task.name()
    }

    /// Where the task was read from (the ``origin`` it was given).
    #[getter]
    fn source(&self) -> &str {
        self.task.source()
    }

    /// SHA-256 (hex) of the validated task: model files record it, and a
    /// model trained for another task is refused.
    #[getter]
    fn fingerprint(&self) -> &str {
        self.task.fingerprint()
    }

    /// Number of derived states.
    #[getter]
    fn n_states(&self) -> usize {
        self.task.states().len()
    }

    fn __len__(&self) -> usize {
        self.task.states().len()
    }

    /// State numbers in index order (the columns of candidate sets and
    /// scores), int64.
    #[getter]
    fn state_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.numbers())
    }

    /// State names in index order, e.g. ``"A-floor+B-floor"``.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.task
            .states()
            .iter()
            .map(|(_, s)| s.name.clone())
            .collect()
    }

    /// The derived states, in index order.
    #[getter]
    fn states(&self) -> Vec<PyState> {
        let t = &self.task;
        let table = t.contacts();
        t.states()
            .iter()
            .map(|(i, s)| PyState {
                index: i.0,
                number: s.number,
                name: s.name.clone(),
                contacts: s
                    .contacts
                    .iter()
                    .map(|c| table.name(c).to_string())
                    .collect(),
                realizations: s
                    .realizations
                    .iter()
                    .map(|r| r.iter().map(|c| table.name(c).to_string()).collect())
                    .collect(),
                kind: s.kind.to_string(),
                occurrence: occurrence_name(s.occurrence).to_string(),
            })
            .collect()
    }

    /// The task's candidate basic contacts, by name (part feature first,
    /// e.g. ``"A-floor"``).
    #[getter]
    fn contacts(&self) -> Vec<String> {
        let table = self.task.contacts();
        table
            .iter()
            .map(|(id, _)| table.name(id).to_string())
            .collect()
    }

    /// The contiguity matrix, ``(n_states, n_states)`` bool:
    /// ``m[a, b]`` when one state's contacts are a proper subset of the
    /// other's (never on the diagonal).
    #[getter]
    fn contiguity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let n = self.task.states().len();
        let flat: Vec<bool> = self
            .task
            .states()
            .contiguity_matrix()
            .into_iter()
            .flatten()
            .collect();
        let a = Array2::from_shape_vec((n, n), flat).map_err(value_error)?;
        Ok(PyArray2::from_owned_array(py, a))
    }

    /// The index of a state number (its column in candidate sets and
    /// scores).
    fn state_index(&self, number: i64) -> PyResult<usize> {
        Ok(self.index_of(number, &|| "the state number".to_string())?.0)
    }

    fn __repr__(&self) -> String {
        format!(
            "Task(name={:?}, n_states={}, source={:?})",
            self.task.name(),
            self.task.states().len(),
            self.task.source()
        )
    }
}

/// One derived contact state of a task.
#[pyclass(frozen, get_all, name = "State", module = "contact_estimation._native")]
pub struct PyState {
    /// Its index (its column in candidate sets and scores).
    index: usize,
    /// Its number (the paper's, when the task file labels the states).
    number: u32,
    /// Its contacts written out, e.g. ``"A-floor+B-floor"``.
    name: String,
    /// Its basic contacts in the nominal geometry.
    contacts: Vec<String>,
    /// The contact sets that realize it (itself, or for a state that
    /// over-constrains the part, the sets that hold under deviations).
    realizations: Vec<Vec<String>>,
    /// Its nominal cell: ``"C-face"``, ``"C-edge"`` or ``"C-vertex"``.
    kind: String,
    /// Where the derivation found it: ``"nominal"``, ``"under-deviations"``
    /// or ``"at-extremes"`` (too rare for balanced sets: ``simulate``
    /// leaves those out).
    occurrence: String,
}

#[pymethods]
impl PyState {
    fn __repr__(&self) -> String {
        format!(
            "State(number={}, name={:?}, kind={:?}, occurrence={:?})",
            self.number, self.name, self.kind, self.occurrence
        )
    }
}
