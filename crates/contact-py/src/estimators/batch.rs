//! What the three estimator classes share: reading rows, answering a batch
//! in parallel passes (the GIL released), the first error by row, and the
//! `estimator_methods!` macro that gives each class `predict`,
//! `predict_one`, `candidates` and `estimate` (pyo3 takes no generic
//! `#[pymethods]`).

use crate::errors::value_error;
use crate::input::{self, Rows};
use contact_model::{Estimate, EstimateError, Estimator, Sensed, StateIndex, StateSet};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::sync::Mutex;

use super::UNDECIDED;

/// What [`Estimator::estimate_with_config_batch`] answers per sample.
pub(super) type One = Result<(Estimate, Option<StateSet>), EstimateError>;

/// What every batch function below takes: an estimator of any kind of
/// sample, through the protocol alone (the rows are read as its
/// `Sample`).
pub(super) trait Batch: Estimator + Sync {}
impl<E: Estimator + Sync> Batch for E {}

/// The first error of a batch (by row), kept across threads.
pub(super) struct FirstError(Mutex<Option<(usize, EstimateError)>>);

impl FirstError {
    pub(super) fn new() -> Self {
        FirstError(Mutex::new(None))
    }

    pub(super) fn note(&self, row: usize, e: EstimateError) {
        if let Ok(mut g) = self.0.lock()
            && g.as_ref().is_none_or(|(r, _)| row < *r)
        {
            *g = Some((row, e));
        }
    }

    pub(super) fn check(self, what: &str) -> PyResult<()> {
        match self.0.into_inner() {
            Ok(None) => Ok(()),
            Ok(Some((row, e))) => Err(PyValueError::new_err(format!("{what} row {row}: {e}"))),
            Err(_) => Err(PyValueError::new_err("a batch worker panicked")),
        }
    }
}

/// Samples converted per pass (stack buffer).
pub(super) const PASS: usize = 64;

pub(super) fn predict_rows<'py, C: Batch>(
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

pub(super) fn predict_one<C: Batch>(
    core: &C,
    numbers: &[i64],
    sample: &Bound<'_, PyAny>,
) -> PyResult<i64> {
    let s = one_sample::<C::Sample>(sample)?;
    let e = core.estimate(&s).map_err(value_error)?;
    Ok(e.decision.map_or(UNDECIDED, |d| numbers[d.0]))
}

pub(super) fn bool_matrix<'py>(
    py: Python<'py>,
    n: usize,
    k: usize,
    v: Vec<bool>,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let a = Array2::from_shape_vec((n, k), v).map_err(value_error)?;
    Ok(PyArray2::from_owned_array(py, a))
}

pub(super) fn mark(set: &StateSet, row: &mut [bool]) {
    for s in set.iter() {
        if let Some(c) = row.get_mut(s.0) {
            *c = true;
        }
    }
}

/// Which sets `estimate_rows` computes.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Want {
    Candidates,
    Config,
    All,
}

pub(super) type Estimates<'py> = (
    Bound<'py, PyArray1<i64>>,
    Option<Bound<'py, PyArray2<bool>>>,
    Option<Bound<'py, PyArray2<bool>>>,
);

pub(super) fn estimate_rows<'py, C: Batch>(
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
        estimator_methods!($ty, $core, $has_config, PyTask, { $($extra)* });
    };
    ($ty:ty, $core:ident, $has_config:expr, $task:ty, { $($extra:tt)* }) => {
        #[pymethods]
        impl $ty {
            $($extra)*

            /// The decided state number of each row of ``X`` (``(n, 6)``
            /// for a planar task: ``x, y`` mm, ``phi`` rad, ``fx, fy`` N,
            /// ``tau`` N mm; ``(n, 12)`` for a spatial one,
            /// ``SPATIAL_FIELDS``), int64;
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

            /// The decided state number of one sample (its task's 6 or 12
            /// numbers in the column order of ``predict``), or
            /// ``UNDECIDED`` (-1).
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
            fn task(&self, py: Python<'_>) -> Py<$task> {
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

pub(super) use estimator_methods;

/// Shared by the classes that have a configuration-only stage.
pub(super) fn config_rows<'py, C: Batch>(
    py: Python<'py>,
    core: &C,
    numbers: &[i64],
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let (_, _, c) = estimate_rows(py, core, numbers, x, Want::Config, true)?;
    c.ok_or_else(|| PyValueError::new_err("no configuration sets"))
}
