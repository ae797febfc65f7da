//! The three contact-state estimators of a task: analytical, net, hybrid.
//!
//! All three take sensed samples as rows of an `(n, width)` array (six
//! columns for a planar task: `x, y, phi, fx, fy, tau`) and answer
//! with state numbers (`predict`, [`UNDECIDED`] where there is no single
//! answer) and candidate sets as `(n, n_states)` bool arrays whose columns
//! are the task's states in index order (`Task.state_numbers`): the same
//! answers as `contact estimate` line by line.

use crate::errors::{file_error, value_error};
use crate::input::{self, Rows};
use crate::task::PyTask;
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_model::{
    Estimate, EstimateError, Estimator, LabelledSample, Scorer, Sensed, SensedSample, StateIndex,
    StateSet, Task,
};
use contact_nn::{History, NetEstimator, Preset, model_file, train_net};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};
use std::path::PathBuf;
use std::sync::Mutex;

/// The decision of an estimate without a single answer (the analytical
/// method with several or no candidates, the hybrid with none).
pub const UNDECIDED: i64 = -1;

/// Most hidden neurons `NetEstimator.train` takes (as `contact train`).
use contact_nn::MAX_HIDDEN;

/// What [`Estimator::estimate_with_config_batch`] answers per sample.
type One = Result<(Estimate, Option<StateSet>), EstimateError>;

/// What every batch function below takes: an estimator of any kind of
/// sample, through the protocol alone (the rows are read as its
/// `Sample`).
trait Batch: Estimator + Sync {}
impl<E: Estimator + Sync> Batch for E {}

type Hybrid = HybridEstimator<AnalyticEstimator, NetEstimator<SensedSample>>;

/// The first error of a batch (by row), kept across threads.
struct FirstError(Mutex<Option<(usize, EstimateError)>>);

impl FirstError {
    fn new() -> Self {
        FirstError(Mutex::new(None))
    }

    fn note(&self, row: usize, e: EstimateError) {
        if let Ok(mut g) = self.0.lock()
            && g.as_ref().is_none_or(|(r, _)| row < *r)
        {
            *g = Some((row, e));
        }
    }

    fn check(self, what: &str) -> PyResult<()> {
        match self.0.into_inner() {
            Ok(None) => Ok(()),
            Ok(Some((row, e))) => Err(PyValueError::new_err(format!("{what} row {row}: {e}"))),
            Err(_) => Err(PyValueError::new_err("a batch worker panicked")),
        }
    }
}

/// Samples converted per pass (stack buffer).
const PASS: usize = 64;

fn predict_rows<'py, C: Batch>(
    py: Python<'py>,
    core: &C,
    numbers: &[i64],
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let arr = input::float_rows(x, "X")?;
    let rows = Rows::sensed::<C::Sample>(arr.as_array(), "X")?;
    // no serial pass for non-finite values first: every estimator's batch
    // answers a non-finite row with its error, and the first by row is
    // raised below (the same message)
    let n = rows.len();
    let mut out = vec![UNDECIDED; n];
    let errors = FirstError::new();
    input::for_rows(py, n, 1, &mut out, |start, o| {
        let mut ss = [C::Sample::default(); PASS];
        let mut d: [Result<Option<StateIndex>, EstimateError>; PASS] =
            std::array::from_fn(|_| Ok(None));
        for (c, oc) in o.chunks_mut(PASS).enumerate() {
            let first = start + c * PASS;
            let k = oc.len();
            rows.records_into(first, &mut ss[..k]);
            core.decision_batch(&ss[..k], &mut d[..k]);
            for (j, (o, r)) in oc.iter_mut().zip(&d[..k]).enumerate() {
                match r {
                    Ok(Some(i)) => *o = numbers[i.0],
                    Ok(None) => *o = UNDECIDED,
                    Err(e) => errors.note(first + j, e.clone()),
                }
            }
        }
    });
    errors.check("X")?;
    Ok(PyArray1::from_vec(py, out))
}

/// One sensed sample of type `S` from a sequence of its width (tuple,
/// list, 1-D array).
pub(crate) fn one_sample<S: Sensed>(sample: &Bound<'_, PyAny>) -> PyResult<S> {
    let what = format!(
        "a sample is {} numbers: {}",
        S::width(),
        input::columns::<S>()
    );
    numbers(sample, S::width(), &what).map(|v| S::from_values(&v))
}

/// `n` numbers from a sequence of `n` (tuple, list, 1-D array);
/// `ValueError` `what` otherwise.
pub(crate) fn numbers(v: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let bad = || PyValueError::new_err(what.to_string());
    let values: Vec<f64> = if let Ok(t) = v.cast::<PyTuple>() {
        t.extract().map_err(|_| bad())?
    } else if let Ok(l) = v.cast::<PyList>() {
        l.extract().map_err(|_| bad())?
    } else {
        let np = v.py().import("numpy")?;
        let a = np.call_method1("asarray", (v, np.getattr("float64")?))?;
        let a: PyReadonlyArray1<'_, f64> = a.extract().map_err(|_| bad())?;
        a.as_array().to_vec()
    };
    if values.len() != n {
        return Err(bad());
    }
    Ok(values)
}

fn predict_one<C: Batch>(core: &C, numbers: &[i64], sample: &Bound<'_, PyAny>) -> PyResult<i64> {
    let s = one_sample::<C::Sample>(sample)?;
    let e = core.estimate(&s).map_err(value_error)?;
    Ok(e.decision.map_or(UNDECIDED, |d| numbers[d.0]))
}

fn bool_matrix<'py>(
    py: Python<'py>,
    n: usize,
    k: usize,
    v: Vec<bool>,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let a = Array2::from_shape_vec((n, k), v).map_err(value_error)?;
    Ok(PyArray2::from_owned_array(py, a))
}

fn mark(set: &StateSet, row: &mut [bool]) {
    for s in set.iter() {
        if let Some(c) = row.get_mut(s.0) {
            *c = true;
        }
    }
}

/// Which sets `estimate_rows` computes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Want {
    Candidates,
    Config,
    All,
}

type Estimates<'py> = (
    Bound<'py, PyArray1<i64>>,
    Option<Bound<'py, PyArray2<bool>>>,
    Option<Bound<'py, PyArray2<bool>>>,
);

fn estimate_rows<'py, C: Batch>(
    py: Python<'py>,
    core: &C,
    numbers: &[i64],
    x: &Bound<'py, PyAny>,
    want: Want,
    has_config: bool,
) -> PyResult<Estimates<'py>> {
    let arr = input::float_rows(x, "X")?;
    let rows = Rows::sensed::<C::Sample>(arr.as_array(), "X")?;
    rows.check_finite::<C::Sample>("X")?;
    let (n, k) = (rows.len(), numbers.len());
    let config = has_config && want != Want::Candidates;
    let mut dec = vec![UNDECIDED; n];
    // one row of n_states flags per sample: candidates, then the config set
    let w = if config { 2 * k } else { k };
    let mut sets = vec![false; n * w];
    let errors = FirstError::new();
    input::for_rows2(py, n, (&mut dec, 1), (&mut sets, w), |start, d, s| {
        let mut ss = [C::Sample::default(); PASS];
        let mut answers: Vec<One> =
            vec![Ok((Estimate::single(contact_model::StateIndex(0)), None)); PASS];
        for (c, (d, s)) in d.chunks_mut(PASS).zip(s.chunks_mut(PASS * w)).enumerate() {
            let first = start + c * PASS;
            let m = d.len();
            rows.records_into(first, &mut ss[..m]);
            core.estimate_with_config_batch(&ss[..m], config, &mut answers[..m]);
            for (j, ((d, s), a)) in d.iter_mut().zip(s.chunks_mut(w)).zip(&answers).enumerate() {
                match a {
                    Ok((e, c)) => {
                        *d = e.decision.map_or(UNDECIDED, |i| numbers[i.0]);
                        let (cand, conf) = s.split_at_mut(k);
                        mark(&e.candidates, cand);
                        if let Some(c) = c {
                            mark(c, conf);
                        }
                    }
                    Err(e) => errors.note(first + j, e.clone()),
                }
            }
        }
    });
    errors.check("X")?;
    let (cand, conf) = if config {
        let mut a = Vec::with_capacity(n * k);
        let mut b = Vec::with_capacity(n * k);
        for r in sets.chunks(w) {
            a.extend_from_slice(&r[..k]);
            b.extend_from_slice(&r[k..]);
        }
        (a, Some(b))
    } else {
        (sets, None)
    };
    let conf = conf.map(|b| bool_matrix(py, n, k, b)).transpose()?;
    let cand = match want {
        Want::Config => None,
        _ => Some(bool_matrix(py, n, k, cand)?),
    };
    Ok((PyArray1::from_vec(py, dec), cand, conf))
}

/// Shared methods of the three estimator classes (pyo3 takes no generic
/// `#[pymethods]`): `predict`, `predict_one`, `candidates`, `estimate`.
macro_rules! estimator_methods {
    ($ty:ty, $core:ident, $has_config:expr, { $($extra:tt)* }) => {
        #[pymethods]
        impl $ty {
            $($extra)*

            /// The decided state number of each row of ``X`` (``(n, 6)``:
            /// ``x, y`` mm, ``phi`` rad, ``fx, fy`` N, ``tau`` N mm), int64;
            /// ``UNDECIDED`` (-1) where the estimator names no single state.
            /// A NaN or infinite value raises ``ValueError`` naming the row
            /// and the field. The GIL is released for large batches.
            fn predict<'py>(
                &self,
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray1<i64>>> {
                predict_rows(py, self.$core(), &self.numbers, x)
            }

            /// The decided state number of one sample (6 numbers in the
            /// column order of ``predict``), or ``UNDECIDED`` (-1).
            fn predict_one(&self, sample: &Bound<'_, PyAny>) -> PyResult<i64> {
                predict_one(self.$core(), &self.numbers, sample)
            }

            /// The candidate set of each row: ``(n, n_states)`` bool, column
            /// ``j`` for the task's state of index ``j``
            /// (``Task.state_numbers[j]``).
            fn candidates<'py>(
                &self,
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray2<bool>>> {
                let (_, c, _) = estimate_rows(
                    py,
                    self.$core(),
                    &self.numbers,
                    x,
                    Want::Candidates,
                    $has_config,
                )?;
                c.ok_or_else(|| PyValueError::new_err("no candidate sets"))
            }

            /// ``(decision, candidates, config_candidates)`` of every row in
            /// one pass: the columns of ``contact estimate``'s output.
            /// ``config_candidates`` is ``None`` for an estimator without a
            /// configuration-only stage (the net).
            fn estimate<'py>(
                &self,
                py: Python<'py>,
                x: &Bound<'py, PyAny>,
            ) -> PyResult<(
                Bound<'py, PyArray1<i64>>,
                Bound<'py, PyArray2<bool>>,
                Option<Bound<'py, PyArray2<bool>>>,
            )> {
                let (d, c, conf) =
                    estimate_rows(py, self.$core(), &self.numbers, x, Want::All, $has_config)?;
                let c = c.ok_or_else(|| PyValueError::new_err("no candidate sets"))?;
                Ok((d, c, conf))
            }

            /// The task.
            #[getter]
            fn task(&self, py: Python<'_>) -> Py<PyTask> {
                self.task.clone_ref(py)
            }

            /// State numbers in index order (the columns of candidate sets).
            #[getter]
            fn state_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
                PyArray1::from_vec(py, self.numbers.clone())
            }
        }
    };
}

/// Shared by the classes that have a configuration-only stage.
fn config_rows<'py, C: Batch>(
    py: Python<'py>,
    core: &C,
    numbers: &[i64],
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let (_, _, c) = estimate_rows(py, core, numbers, x, Want::Config, true)?;
    c.ok_or_else(|| PyValueError::new_err("no configuration sets"))
}

// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------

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

/// Labelled samples from rows and state numbers.
fn labelled(
    task: &PyTask,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<LabelledSample>> {
    let (xn, yn) = (format!("{what} X"), format!("{what} y"));
    let arr = input::float_rows(x, &xn)?;
    let rows = Rows::sensed::<SensedSample>(arr.as_array(), &xn)?;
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
        let state = task.index_of(number, &|| format!("{yn}[{i}]"))?;
        out.push(LabelledSample {
            state,
            sensed: rows.record(i),
        });
    }
    Ok(out)
}

fn history_dict<'py>(py: Python<'py>, h: &History) -> PyResult<Bound<'py, PyDict>> {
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
fn net_for(task: &Task, bytes: &[u8], context: &str) -> PyResult<NetEstimator<SensedSample>> {
    let model = model_file::from_bytes(bytes, task)
        .map_err(|e| PyValueError::new_err(format!("{context}{e}")))?;
    NetEstimator::new(model, task).map_err(|e| PyValueError::new_err(format!("{context}{e}")))
}

estimator_methods!(PyNet, core, false, {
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
        let preset = Preset::from_name(preset).ok_or_else(|| {
            PyValueError::new_err(format!(
                "preset {preset:?} is unknown; the presets are \"paper\" and \"modern\""
            ))
        })?;
        let hidden = input::count(hidden, "hidden", 1, MAX_HIDDEN)?;
        let seed = input::seed(seed, "seed")?;
        let train = labelled(t, x, y, "training")?;
        let val = validation
            .map(|(vx, vy)| labelled(t, &vx, &vy, "validation"))
            .transpose()?;
        let task_ref: &Task = &t.task;
        let trained = py
            .detach(|| {
                let cfg = preset.config(task_ref, hidden)?;
                let sets = preset.sample_sets(&train, val.as_deref(), None);
                train_net(task_ref, sets, &cfg, preset.name(), seed, &mut |_| {})
            })
            .map_err(value_error)?;
        Ok(PyNet {
            numbers: t.numbers(),
            task: task.unbind(),
            net: trained.estimator,
            history: Some(trained.history),
        })
    }

    /// Load a model file (as ``contact train`` writes it) for ``task``;
    /// a model trained for another task, or a damaged file, raises
    /// ``ValueError`` with the command line's message.
    #[staticmethod]
    fn load(py: Python<'_>, task: Bound<'_, PyTask>, path: &Bound<'_, PyAny>) -> PyResult<PyNet> {
        let (name, bytes) = crate::input::read_path(py, path)?;
        let t = task.get();
        let net = net_for(&t.task, &bytes, &format!("{name}: "))?;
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
        let net = net_for(&t.task, data, "")?;
        Ok(PyNet {
            numbers: t.numbers(),
            task: task.unbind(),
            net,
            history: None,
        })
    }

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
        let bytes = model_file::to_bytes(self.net.model()).map_err(value_error)?;
        contact_formats::files::write_atomic(&path, overwrite, &bytes).map_err(file_error)
    }

    /// The net's outputs per state for each row: ``(n, n_states)``
    /// float64; linear outputs for the paper preset, softmax probabilities
    /// for the modern one. The decision is the largest.
    fn scores<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let arr = input::float_rows(x, "X")?;
        let rows = Rows::sensed::<SensedSample>(arr.as_array(), "X")?;
        rows.check_finite::<SensedSample>("X")?;
        let (n, k) = (rows.len(), self.numbers.len());
        let mut out = vec![0.0; n * k];
        let errors = FirstError::new();
        input::for_rows(py, n, k, &mut out, |start, o| {
            for (j, o) in o.chunks_mut(k).enumerate() {
                if let Err(e) = self.net.scores(&rows.record(start + j), o) {
                    errors.note(start + j, e);
                }
            }
        });
        errors.check("X")?;
        let a = Array2::from_shape_vec((n, k), out).map_err(value_error)?;
        Ok(PyArray2::from_owned_array(py, a))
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

    /// The training history of a net trained here (``None`` for a loaded
    /// one): ``epochs`` run, ``best_epoch`` (whose weights it holds),
    /// ``stop`` (``"epochs"``, ``"goal"``, ``"mingradient"``,
    /// ``"validation"``), and per epoch from 0 ``train_error`` (the loss's
    /// own measure), ``train_misclass`` (0..1) and ``validation_error``
    /// (``None`` without a validation set).
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.history
            .as_ref()
            .map(|h| history_dict(py, h))
            .transpose()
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

// ---------------------------------------------------------------------------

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
