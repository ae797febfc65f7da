//! `simulate`: the balanced sample set of `contact simulate`.

use crate::errors::value_error;
use crate::input;
use crate::task::PyTask;
use contact_sim::Simulator;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The arrays of a simulated set: `X`, `y`, true pose, true wrench,
/// friction, realized contacts.
type SimArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Vec<String>,
);

/// The balanced sample set of ``contact simulate --per-state N --seed S``
/// as arrays: the same samples, bit for bit, in the same order
/// (``contact_estimation.simulate`` wraps this in named tuples).
///
/// Returns ``(X, y, true_pose, true_wrench, friction, contacts)``: ``X``
/// ``(n, 6)`` float64, the sensed ``x, y`` (mm), ``phi`` (rad), ``fx, fy``
/// (N), ``tau`` (N mm); ``y`` ``(n,)`` int64, the state numbers;
/// ``true_pose`` ``(n, 3)``, the actual block pose ``x, y`` (mm), ``phi``
/// (rad); ``true_wrench`` ``(n, 3)``, the noise-free ``fx, fy`` (N),
/// ``tau`` (N mm); ``friction`` ``(n,)``, the sample's friction
/// coefficient; ``contacts``, the realized contacts joined by ``+``.
/// ``n = per_state`` times the number of drawn states (all but those
/// found only at the extremes of the bounds). The GIL is released while
/// drawing (on every core; the samples do not depend on the thread count).
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    task: &PyTask,
    per_state: i128,
    seed: i128,
) -> PyResult<SimArrays<'py>> {
    let per_state = input::count(per_state, "per_state", 1, usize::MAX)?;
    let seed = input::seed(seed, "seed")?;
    let t = task.task.clone();
    let samples = py
        .detach(|| {
            let sim = Simulator::new(&t);
            if per_state.checked_mul(sim.drawn_states().len()).is_none() {
                return Ok(Err(format!("per_state = {per_state} is too large")));
            }
            sim.balanced(per_state, seed).map(Ok)
        })
        .map_err(value_error)?
        .map_err(PyValueError::new_err)?;
    let n = samples.len();
    let states = t.states();
    let table = t.contacts();
    let mut x = Vec::with_capacity(n * 6);
    let mut y = Vec::with_capacity(n);
    let mut pose = Vec::with_capacity(n * 3);
    let mut wrench = Vec::with_capacity(n * 3);
    let mut friction = Vec::with_capacity(n);
    let mut contacts = Vec::with_capacity(n);
    for s in &samples {
        x.extend_from_slice(&s.sensed.to_array());
        y.push(i64::from(states.get(s.state).number));
        let tr = &s.truth;
        pose.extend_from_slice(&[
            tr.pose.translation.vector.x,
            tr.pose.translation.vector.y,
            tr.pose.rotation.angle(),
        ]);
        wrench.extend_from_slice(&tr.wrench);
        friction.push(tr.deviations.friction);
        contacts.push(table.set_name(&tr.realization));
    }
    let rows = |v: Vec<f64>, w: usize| -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = Array2::from_shape_vec((n, w), v).map_err(value_error)?;
        Ok(PyArray2::from_owned_array(py, a))
    };
    Ok((
        rows(x, 6)?,
        PyArray1::from_vec(py, y),
        rows(pose, 3)?,
        rows(wrench, 3)?,
        PyArray1::from_vec(py, friction),
        contacts,
    ))
}
