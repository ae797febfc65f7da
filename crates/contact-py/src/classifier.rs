//! `NetCore`: the project's net as a classifier of any data, behind the
//! scikit-learn estimator `contact_estimation.NetClassifier`.
//!
//! It is `contact-nn`'s task-free core (scaling, Nguyen-Widrow
//! initialization, `traingdx` or Adam) on rows of any width and labels
//! `0..n_classes`: the net knows nothing of contacts. The Python class maps
//! arbitrary labels to those indices (`classes_`).

use crate::errors::value_error;
use crate::input::{self, Rows};
use contact_nn::mlp::{Mlp, OutputKind, Shape, softmax_in_place};
use contact_nn::packed::PackedMlp;
use contact_nn::train::{self, Algorithm, Dataset, Sets};
use contact_nn::{Preset, Scaling, Stopping};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Most hidden neurons a `NetCore` takes (the workspace's one bound).
use contact_nn::MAX_HIDDEN;
/// Most classes a `NetCore` takes.
const MAX_CLASSES: usize = 100_000;
/// The pickled state's layout version.
const STATE_VERSION: u32 = 1;

/// A trained net for rows of ``n_features`` values and ``n_classes``
/// classes (indices). Use ``contact_estimation.NetClassifier``, the
/// scikit-learn estimator over it.
#[pyclass(frozen, name = "NetCore", module = "contact_estimation._native")]
pub struct NetCore {
    net: Mlp,
    /// `None` for more outputs than the packed pass holds.
    packed: Option<PackedMlp>,
    scaling: Scaling,
    preset: Preset,
    epochs: usize,
    best_epoch: usize,
    stop: String,
}

/// Rows of `x` (row-major, copied: training scales them anyway) and their
/// width.
fn raw_rows(x: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<f64>, usize)> {
    let arr = input::float_rows(x, what)?;
    let rows = Rows::any(arr.as_array(), what)?;
    let w = rows.width();
    let mut v = vec![0.0; rows.len() * w];
    for (i, r) in v.chunks_mut(w).enumerate() {
        rows.row_into(i, r);
    }
    Ok((v, w))
}

fn class_labels(y: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<usize>> {
    let labels = input::int_labels(y, what)?;
    let labels = labels.as_array();
    if labels.len() != n {
        return Err(PyValueError::new_err(format!(
            "{n} rows of X but {} labels in {what}",
            labels.len()
        )));
    }
    labels
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            usize::try_from(l).map_err(|_| {
                PyValueError::new_err(format!("{what}[{i}] is {l}; class indices are >= 0"))
            })
        })
        .collect()
}

impl NetCore {
    fn new(
        net: Mlp,
        scaling: Scaling,
        preset: Preset,
        epochs: usize,
        best_epoch: usize,
        stop: String,
    ) -> PyResult<NetCore> {
        let packed = PackedMlp::new(&net).ok();
        if scaling.len() != net.shape().n_in {
            return Err(PyValueError::new_err(format!(
                "{} input ranges for a net of {} inputs",
                scaling.len(),
                net.shape().n_in
            )));
        }
        Ok(NetCore {
            net,
            packed,
            scaling,
            preset,
            epochs,
            best_epoch,
            stop,
        })
    }

    /// The rows of `x`, checked: the net's width, finite values.
    fn rows<'a>(&self, view: numpy::ndarray::ArrayView2<'a, f64>) -> PyResult<Rows<'a>> {
        let rows = Rows::any(view, "X")?;
        let n_in = self.net.shape().n_in;
        if rows.width() != n_in {
            return Err(PyValueError::new_err(format!(
                "X has {} features, but the net was trained on {n_in}",
                rows.width()
            )));
        }
        let mut buf = vec![0.0; n_in];
        for i in 0..rows.len() {
            rows.row_into(i, &mut buf);
            if let Some((j, v)) = buf.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "X row {i}, column {j} is not finite ({v})"
                )));
            }
        }
        Ok(rows)
    }

    /// Outputs of rows `start..`, `n_out` per row into `out`, as `forward`
    /// gives them, then softmaxed for linear outputs when `proba`.
    fn outputs_into(&self, rows: &Rows<'_>, start: usize, out: &mut [f64], proba: bool) {
        let s = self.net.shape();
        let mut x = vec![0.0; s.n_in];
        let mut u = vec![0.0; s.n_in];
        for (j, o) in out.chunks_mut(s.n_out).enumerate() {
            rows.row_into(start + j, &mut x);
            self.scaling.apply(&x, &mut u);
            match &self.packed {
                Some(p) => p.forward(&u, o),
                None => self.net.forward(&u, o),
            }
            if proba && self.net.output() == OutputKind::Linear {
                softmax_in_place(o);
            }
        }
    }

    fn outputs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        proba: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let arr = input::float_rows(x, "X")?;
        let rows = self.rows(arr.as_array())?;
        let (n, k) = (rows.len(), self.net.shape().n_out);
        let mut out = vec![0.0; n * k];
        input::for_rows(py, n, k, &mut out, |start, o| {
            self.outputs_into(&rows, start, o, proba)
        });
        let a = Array2::from_shape_vec((n, k), out).map_err(value_error)?;
        Ok(PyArray2::from_owned_array(py, a))
    }
}

#[pymethods]
impl NetCore {
    /// Train a net on rows ``x`` (``(n, n_features)``) and class indices
    /// ``y`` in ``0..n_classes`` with a preset of ``contact-nn``:
    /// ``"paper"`` (tanh hidden layer, linear outputs, sum of squares,
    /// MATLAB's traingdx, 2000 epochs) or ``"modern"`` (softmax outputs,
    /// cross-entropy, mini-batch Adam, 400 epochs, early stopping on
    /// ``validation = (x_val, y_val)`` when given). ``max_iter`` replaces
    /// the epoch limit. The seed fixes the initial weights and the batch
    /// order. The GIL is released while training.
    #[staticmethod]
    #[pyo3(signature = (x, y, n_classes, preset, hidden, seed, max_iter = None, validation = None))]
    #[allow(clippy::too_many_arguments)]
    fn fit(
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        n_classes: i128,
        preset: &str,
        hidden: i128,
        seed: i128,
        max_iter: Option<i128>,
        validation: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    ) -> PyResult<NetCore> {
        let preset = Preset::from_name(preset).ok_or_else(|| {
            PyValueError::new_err(format!(
                "preset {preset:?} is unknown; the presets are \"paper\" and \"modern\""
            ))
        })?;
        let n_classes = input::count(n_classes, "n_classes", 1, MAX_CLASSES)?;
        let hidden = input::count(hidden, "hidden", 1, MAX_HIDDEN)?;
        let seed = input::seed(seed, "seed")?;
        let max_iter = max_iter
            .map(|m| input::count(m, "max_iter", 1, 10_000_000))
            .transpose()?;
        let (raw, w) = raw_rows(x, "X")?;
        let labels = class_labels(y, raw.len() / w, "y")?;
        let val = match validation {
            Some((vx, vy)) => {
                let (v, vw) = raw_rows(&vx, "validation X")?;
                if vw != w {
                    return Err(PyValueError::new_err(format!(
                        "validation X has {vw} features, X has {w}"
                    )));
                }
                let vl = class_labels(&vy, v.len() / vw, "validation y")?;
                Some((v, vl))
            }
            None => None,
        };
        let mut cfg = preset.task_free_config(hidden);
        if let Some(m) = max_iter {
            match &mut cfg.algorithm {
                Algorithm::Gdx(g) => g.epochs = m,
                Algorithm::Adam(a) => a.epochs = m,
            }
        }
        let (net, scaling, history) = py
            .detach(|| -> Result<_, String> {
                let scaling = Scaling::fit(&raw, w).map_err(|e| e.to_string())?;
                let train_set = Dataset::new(scaling.apply_rows(&raw), labels, w, n_classes)
                    .map_err(|e| e.to_string())?;
                let val_set = match (&val, preset.stopping()) {
                    (Some((v, vl)), Stopping::Validation) => Some(
                        Dataset::new(scaling.apply_rows(v), vl.clone(), w, n_classes)
                            .map_err(|e| format!("validation set: {e}"))?,
                    ),
                    _ => None,
                };
                let sets = Sets {
                    train: &train_set,
                    validation: val_set.as_ref(),
                    test: None,
                };
                let (net, history) = train::fit(sets, &scaling.active(), &cfg, seed, &mut |_| {})
                    .map_err(|e| e.to_string())?;
                Ok((net, scaling, history))
            })
            .map_err(PyValueError::new_err)?;
        NetCore::new(
            net,
            scaling,
            preset,
            history.epochs.last().map_or(0, |r| r.epoch),
            history.best_epoch,
            format!("{:?}", history.stop).to_lowercase(),
        )
    }

    /// The class index of each row (the largest output; the first on
    /// ties), int64.
    fn predict_index<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let arr = input::float_rows(x, "X")?;
        let rows = self.rows(arr.as_array())?;
        let n = rows.len();
        let s = self.net.shape();
        let mut out = vec![0i64; n];
        input::for_rows(py, n, 1, &mut out, |start, o| {
            const PASS: usize = 64;
            let mut raw = vec![0.0; s.n_in];
            let mut u = vec![0.0; PASS * s.n_in];
            let mut idx = [0usize; PASS];
            let mut z = vec![0.0; s.n_out];
            for (c, oc) in o.chunks_mut(PASS).enumerate() {
                let k = oc.len();
                for (j, uj) in u.chunks_mut(s.n_in).take(k).enumerate() {
                    rows.row_into(start + c * PASS + j, &mut raw);
                    self.scaling.apply(&raw, uj);
                }
                match &self.packed {
                    Some(p) => p.argmax_batch(&u[..k * s.n_in], &mut idx[..k]),
                    None => {
                        for (j, i) in idx[..k].iter_mut().enumerate() {
                            *i = self.net.argmax(&u[j * s.n_in..(j + 1) * s.n_in], &mut z);
                        }
                    }
                }
                for (o, &i) in oc.iter_mut().zip(&idx[..k]) {
                    *o = i as i64;
                }
            }
        });
        Ok(PyArray1::from_vec(py, out))
    }

    /// The net's outputs per class, ``(n, n_classes)`` float64: softmax
    /// probabilities (modern) or linear outputs (paper).
    fn outputs_of<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.outputs(py, x, false)
    }

    /// Probabilities per class, ``(n, n_classes)``: the modern preset's
    /// softmax outputs; for the paper preset, whose linear outputs are
    /// least-squares fits of one-hot targets and not probabilities, their
    /// softmax (it orders the classes as the outputs do, so its largest is
    /// the decision, but it is not calibrated).
    fn proba<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.outputs(py, x, true)
    }

    /// Features per row.
    #[getter]
    fn n_features(&self) -> usize {
        self.net.shape().n_in
    }

    /// Classes (outputs).
    #[getter]
    fn n_classes(&self) -> usize {
        self.net.shape().n_out
    }

    /// Hidden (tanh) neurons.
    #[getter]
    fn hidden(&self) -> usize {
        self.net.shape().n_hidden
    }

    /// The preset (``"paper"`` or ``"modern"``).
    #[getter]
    fn preset(&self) -> &'static str {
        self.preset.name()
    }

    /// Epochs run.
    #[getter]
    fn epochs(&self) -> usize {
        self.epochs
    }

    /// The epoch whose weights it holds (the best validation epoch when
    /// it stopped on a validation set, else the last).
    #[getter]
    fn best_epoch(&self) -> usize {
        self.best_epoch
    }

    /// Why training stopped: ``"epochs"``, ``"goal"``, ``"mingradient"``
    /// or ``"validation"``.
    #[getter]
    fn stop(&self) -> &str {
        &self.stop
    }

    /// Pickling: the parameters and input ranges, exactly.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let s = self.net.shape();
        let f = py
            .import("contact_estimation._native")?
            .getattr("netcore_from_state")?;
        let state = (
            STATE_VERSION,
            self.preset.name(),
            (s.n_in, s.n_hidden, s.n_out),
            self.net.params().to_vec(),
            self.scaling.min().to_vec(),
            self.scaling.max().to_vec(),
            (self.epochs, self.best_epoch, self.stop.clone()),
        );
        Ok((f, PyTuple::new(py, [state.into_pyobject(py)?])?))
    }

    fn __repr__(&self) -> String {
        let s = self.net.shape();
        format!(
            "NetCore(preset={:?}, shape={}-{}-{}, epochs={})",
            self.preset.name(),
            s.n_in,
            s.n_hidden,
            s.n_out,
            self.epochs
        )
    }
}

/// The pickled state of a `NetCore`.
type State = (
    u32,
    String,
    (usize, usize, usize),
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    (usize, usize, String),
);

/// A `NetCore` from its pickled state (``NetCore.__reduce__``).
#[pyfunction]
pub fn netcore_from_state(state: State) -> PyResult<NetCore> {
    let (version, preset, (n_in, n_hidden, n_out), params, min, max, (epochs, best, stop)) = state;
    if version != STATE_VERSION {
        return Err(PyValueError::new_err(format!(
            "a NetCore state of version {version}; this package reads version {STATE_VERSION}"
        )));
    }
    let preset = Preset::from_name(&preset)
        .ok_or_else(|| PyValueError::new_err(format!("preset {preset:?} is unknown")))?;
    let output = preset.task_free_config(n_hidden).loss.output_kind();
    let shape = Shape {
        n_in,
        n_hidden,
        n_out,
    };
    let net = Mlp::from_params(shape, output, params).map_err(value_error)?;
    let scaling = Scaling::from_ranges(min, max).map_err(value_error)?;
    NetCore::new(net, scaling, preset, epochs, best, stop)
}
