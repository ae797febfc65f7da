//! The neural estimator class (`NetEstimator`): train, load, save, and
//! the competitive layer's answer.

use super::batch::*;
use crate::errors::{file_error, value_error};
use crate::input::{self, Rows};
use crate::task::PyTask;
use contact_core::{Labelled, Scorer, Sensed, StateIndex, TaskSchema};
use contact_model::{SensedSample, Task};
use contact_nn::{History, NetEstimator, Preset, model_file, train_net};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// Most hidden neurons `NetEstimator.train` takes (as `contact train`).
use contact_nn::MAX_HIDDEN;

/// The neural estimator: a net trained for one task (``contact train``'s
/// model), with the competitive layer (the state of the largest output).
/// ``predict`` always names a state. Train one with
/// ``NetEstimator.train``, or load a model file with
/// ``NetEstimator.load``; ``save`` writes a file ``contact estimate
/// --model`` reads.
#[pyclass(frozen, name = "NetEstimator", module = "contact_estimation._native")]
pub struct PyNet {
    pub(crate) task: Py<PyTask>,
    numbers: Vec<i64>,
    pub(crate) net: NetEstimator<SensedSample>,
    history: Option<History>,
}

impl PyNet {
    fn core(&self) -> &NetEstimator<SensedSample> {
        &self.net
    }
}

/// A task's state of a number, or the task's own error naming `what`
/// (`PyTask::index_of`, `PySpatialTask::index_of`).
pub(super) type IndexOf<'a> = dyn Fn(i64, &dyn Fn() -> String) -> PyResult<StateIndex> + 'a;

/// Labelled samples of type `S` from rows and state numbers; `index_of`
/// is the task's (a number to its state, or the task's own error).
pub(super) fn labelled<S: Sensed>(
    index_of: &IndexOf<'_>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<Labelled<S>>> {
    let (xn, yn) = (format!("{what} X"), format!("{what} y"));
    let arr = input::float_rows(x, &xn)?;
    let rows = Rows::sensed::<S>(arr.as_array(), &xn)?;
    let labels = input::int_labels(y, &yn)?;
    let labels = labels.as_array();
    if labels.len() != rows.len() {
        return Err(PyValueError::new_err(format!(
            "{what}: {} rows of X but {} labels in y",
            rows.len(),
            labels.len()
        )));
    }
    let mut out = Vec::with_capacity(rows.len());
    for (i, &number) in labels.iter().enumerate() {
        let state = index_of(number, &|| format!("{yn}[{i}]"))?;
        out.push(Labelled {
            state,
            sensed: rows.record(i),
        });
    }
    Ok(out)
}

/// A net trained for `task` as `contact train` trains it (`preset` by
/// name, `hidden` and `seed` checked here), the GIL released meanwhile.
#[allow(clippy::too_many_arguments)]
pub(super) fn train_for<T: TaskSchema + Sync>(
    py: Python<'_>,
    task: &T,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    index_of: &IndexOf<'_>,
    preset: &str,
    hidden: i128,
    seed: i128,
    validation: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
) -> PyResult<(NetEstimator<T::Sample>, History)>
where
    T::Sample: Send + Sync,
{
    let preset = Preset::from_name(preset).ok_or_else(|| {
        PyValueError::new_err(format!(
            "preset {preset:?} is unknown; the presets are \"paper\" and \"modern\""
        ))
    })?;
    let hidden = input::count(hidden, "hidden", 1, MAX_HIDDEN)?;
    let seed = input::seed(seed, "seed")?;
    let train = labelled::<T::Sample>(index_of, x, y, "training")?;
    let val = validation
        .map(|(vx, vy)| labelled::<T::Sample>(index_of, &vx, &vy, "validation"))
        .transpose()?;
    let trained = py
        .detach(|| {
            let cfg = preset.config(task, hidden)?;
            let sets = preset.sample_sets(&train, val.as_deref(), None);
            train_net(task, sets, &cfg, preset.name(), seed, &mut |_| {})
        })
        .map_err(value_error)?;
    Ok((trained.estimator, trained.history))
}

/// The net's outputs per state for each row of `x`: `(n, n_states)`.
pub(super) fn scores_rows<'py, S: Sensed + Sync>(
    py: Python<'py>,
    net: &NetEstimator<S>,
    n_states: usize,
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let arr = input::float_rows(x, "X")?;
    let rows = Rows::sensed::<S>(arr.as_array(), "X")?;
    rows.check_finite::<S>("X")?;
    let (n, k) = (rows.len(), n_states);
    let mut out = vec![0.0; n * k];
    let errors = FirstError::new();
    input::for_rows(py, n, k, &mut out, |start, o| {
        for (j, o) in o.chunks_mut(k).enumerate() {
            if let Err(e) = net.scores(&rows.record::<S>(start + j), o) {
                errors.note(start + j, e);
            }
        }
    });
    errors.check("X")?;
    let a = Array2::from_shape_vec((n, k), out).map_err(value_error)?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// Write a model file's bytes to `path` (atomically; an existing file
/// only with `overwrite`).
pub(super) fn save_model<S: Sensed>(
    net: &NetEstimator<S>,
    path: &std::path::Path,
    overwrite: bool,
) -> PyResult<()> {
    let bytes = model_file::to_bytes(net.model()).map_err(value_error)?;
    contact_formats::files::write_atomic(path, overwrite, &bytes).map_err(file_error)
}

pub(super) fn history_dict<'py>(py: Python<'py>, h: &History) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("epochs", h.epochs.last().map_or(0, |r| r.epoch))?;
    d.set_item("best_epoch", h.best_epoch)?;
    d.set_item("stop", format!("{:?}", h.stop).to_lowercase())?;
    let col = |f: &dyn Fn(&contact_nn::EpochRecord) -> f64| -> Vec<f64> {
        h.epochs.iter().map(f).collect()
    };
    d.set_item("train_error", col(&|r| r.train_error))?;
    d.set_item("train_misclass", col(&|r| r.train_misclass))?;
    let val: Option<Vec<f64>> = h.epochs.iter().map(|r| r.validation_error).collect();
    d.set_item("validation_error", val)?;
    Ok(d)
}

/// A model's net checked against `task` (both the model file's and the
/// estimator's checks), with `context` before the message.
pub(super) fn net_for<T: TaskSchema>(
    task: &T,
    bytes: &[u8],
    context: &str,
) -> PyResult<NetEstimator<T::Sample>> {
    let model = model_file::from_bytes(bytes, task)
        .map_err(|e| PyValueError::new_err(format!("{context}{e}")))?;
    NetEstimator::new(model, task).map_err(|e| PyValueError::new_err(format!("{context}{e}")))
}

/// The methods both net classes (`NetEstimator`, `SpatialNetEstimator`)
/// have beside their own `{ extra }` (training, loading, `__repr__`) and
/// the estimator protocol ([`estimator_methods`]): the model file's bytes,
/// `save`, the outputs per state, the preset, the hidden size and the
/// training history. The class holds `net` (a `NetEstimator`), `numbers`
/// and `history`.
macro_rules! net_methods {
    ($ty:ty, $task:ty, { $($extra:tt)* }) => {
        estimator_methods!($ty, core, false, $task, {
            $($extra)*

            /// The bytes of the model file (what ``save`` writes).
            fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
                let bytes = model_file::to_bytes(self.net.model()).map_err(value_error)?;
                Ok(PyBytes::new(py, &bytes))
            }

            /// Write the model file to ``path`` (under a temporary name in its
            /// folder, renamed when complete). An existing file raises
            /// ``FileExistsError`` unless ``overwrite`` is true.
            #[pyo3(signature = (path, *, overwrite = false))]
            fn save(&self, path: PathBuf, overwrite: bool) -> PyResult<()> {
                save_model(&self.net, &path, overwrite)
            }

            /// The net's outputs per state (formation, for a spatial task)
            /// for each row: ``(n, n_states)`` float64; linear outputs for
            /// the paper preset, softmax probabilities for the modern one.
            /// The decision is the largest.
            fn scores<'py>(
                &self,
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray2<f64>>> {
                scores_rows(py, &self.net, self.numbers.len(), x)
            }

            /// The preset it was trained with (``"paper"``, ``"modern"``, or
            /// ``"custom"``).
            #[getter]
            fn preset(&self) -> &str {
                &self.net.model().preset
            }

            /// Hidden (tanh) neurons.
            #[getter]
            fn hidden(&self) -> usize {
                self.net.model().net.shape().n_hidden
            }

            /// The training history of a net trained here (``None`` for a
            /// loaded one): ``epochs`` run, ``best_epoch`` (whose weights it
            /// holds), ``stop`` (``"epochs"``, ``"goal"``, ``"mingradient"``,
            /// ``"validation"``), and per epoch from 0 ``train_error`` (the
            /// loss's own measure), ``train_misclass`` (0..1) and
            /// ``validation_error`` (``None`` without a validation set).
            #[getter]
            fn history<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
                self.history
                    .as_ref()
                    .map(|h| history_dict(py, h))
                    .transpose()
            }
        });
    };
}

pub(super) use net_methods;

net_methods!(PyNet, PyTask, {
    /// Train a net for ``task`` as ``contact train`` does: the same
    /// preset, hidden size, seed and samples give the same model, bit for
    /// bit. ``X`` is ``(n, 6)`` (``x, y`` mm, ``phi`` rad, ``fx, fy`` N,
    /// ``tau`` N mm), ``y`` the state numbers. ``preset``: ``"paper"``
    /// (trained to its 2000-epoch limit; a validation set is not used) or
    /// ``"modern"`` (stops early on ``validation = (X_val, y_val)`` and
    /// keeps its best weights; without one, its full epoch budget). The
    /// GIL is released while training.
    #[staticmethod]
    #[pyo3(signature = (task, x, y, *, preset = "paper", hidden = 15, seed = 1, validation = None))]
    #[allow(clippy::too_many_arguments)]
    fn train(
        py: Python<'_>,
        task: Bound<'_, PyTask>,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        preset: &str,
        hidden: i128,
        seed: i128,
        validation: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    ) -> PyResult<PyNet> {
        let t = task.get();
        let index_of = |n: i64, what: &dyn Fn() -> String| t.index_of(n, what);
        let task_ref: &Task = &t.task;
        let (net, history) = train_for(
            py, task_ref, x, y, &index_of, preset, hidden, seed, validation,
        )?;
        Ok(PyNet {
            numbers: t.numbers(),
            task: task.unbind(),
            net,
            history: Some(history),
        })
    }

    /// Load a model file (as ``contact train`` writes it) for ``task``;
    /// a model trained for another task, or a damaged file, raises
    /// ``ValueError`` with the command line's message.
    #[staticmethod]
    fn load(py: Python<'_>, task: Bound<'_, PyTask>, path: &Bound<'_, PyAny>) -> PyResult<PyNet> {
        let (name, bytes) = crate::input::read_path(py, path)?;
        let t = task.get();
        let net = net_for(&*t.task, &bytes, &format!("{name}: "))?;
        Ok(PyNet {
            numbers: t.numbers(),
            task: task.unbind(),
            net,
            history: None,
        })
    }

    /// A model from the bytes of a model file, for ``task``.
    #[staticmethod]
    fn from_bytes(task: Bound<'_, PyTask>, data: &[u8]) -> PyResult<PyNet> {
        let t = task.get();
        let net = net_for(&*t.task, data, "")?;
        Ok(PyNet {
            numbers: t.numbers(),
            task: task.unbind(),
            net,
            history: None,
        })
    }

    fn __repr__(&self) -> String {
        let m = self.net.model();
        format!(
            "NetEstimator(task={:?}, preset={:?}, shape=6-{}-{})",
            m.task_name,
            m.preset,
            m.net.shape().n_hidden,
            m.net.shape().n_out
        )
    }
});
