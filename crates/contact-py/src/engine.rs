//! `motions`: insertion motions in the rapier engine, the trajectories of
//! `contact motions`; and the engine bounds of a motions file for the
//! analytical method (`motions_file=`).

use crate::errors::value_error;
use crate::input;
use crate::task::PyTask;
use contact_model::Task;
use contact_physics::{Motions, check_task, engine_steps, engine_task, simulate};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Most motions one call runs (as `contact motions --count`).
const MAX_COUNT: usize = 1_000_000;

/// The motions file at `path` (read through Python's `pathlib`), checked
/// to name `task`; its name as given, for messages.
pub fn load_motions(
    py: Python<'_>,
    task: &Task,
    path: &Bound<'_, PyAny>,
) -> PyResult<(String, Motions)> {
    let (name, bytes) = input::read_path(py, path)?;
    let text = String::from_utf8(bytes)
        .map_err(|e| value_error(format!("{name}: the motions file is not UTF-8 text: {e}")))?;
    let motions = Motions::from_toml_str(&text, &name).map_err(value_error)?;
    check_task(task, &motions, &name).map_err(value_error)?;
    Ok((name, motions))
}

/// `task` with the engine bounds of the motions file at `path`
/// (`contact_physics::engine_task`), as `contact estimate --motions`
/// builds the analytical method.
pub fn bounded_task(py: Python<'_>, task: &Task, path: &Bound<'_, PyAny>) -> PyResult<Task> {
    let (_, motions) = load_motions(py, task, path)?;
    py.detach(|| engine_task(task, &motions))
        .map_err(value_error)
}

/// `task` with the quasi-static threshold of the motions file at `path`
/// (`contact_physics::quasi_static_task`): the filter's preferred set on
/// engine data, as `contact track --motions` builds it.
pub fn quasi_static_task(py: Python<'_>, task: &Task, path: &Bound<'_, PyAny>) -> PyResult<Task> {
    let (_, motions) = load_motions(py, task, path)?;
    py.detach(|| contact_physics::quasi_static_task(task, &motions))
        .map_err(value_error)
}

fn rows<'py>(py: Python<'py>, v: Vec<f64>, w: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((v.len() / w, w), v).map_err(value_error)?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// The motions of ``contact motions --task T --motions M --count N --seed
/// S`` as arrays, one row per recorded millisecond of every motion in
/// order: the same values, bit for bit, as the command's trajectory file
/// (``contact_estimation.motions`` wraps them in named tuples).
///
/// Returns a dict: ``episode`` ``(n,)`` int64 (the motion, from 0); ``t``
/// ``(n,)`` float64 (s since its start); ``X`` ``(n, 6)`` the sensed ``x,
/// y`` (mm), ``phi`` (rad), ``fx, fy`` (N), ``tau`` (N mm); ``y`` ``(n,)``
/// int64, the state number (``-1`` where the step has no derived state);
/// ``commands`` ``(n, 6)`` the commanded ``vx, vy`` (mm/s), ``w`` (rad/s),
/// ``fx, fy`` (N), ``tau`` (N mm) in the world frame; ``strategy`` and
/// ``mark`` (``contact``, ``dynamic``, ``free``, ``unmapped``,
/// ``outside``), lists of names; ``true_pose`` ``(n, 3)``, ``true_wrench``
/// ``(n, 3)`` (the engine's contact wrench in the actual gripper frame),
/// ``friction`` ``(n,)``, ``contacts`` (names joined by ``+``),
/// ``penetration`` ``(n,)`` (mm); ``warning``, the engine's warning about
/// the motions file, or ``None``. A motion whose engine blew up raises
/// ``ValueError`` (as the command exits with an error). The GIL is
/// released while the engine runs (on every core; the motions do not
/// depend on the thread count).
#[pyfunction]
pub fn motions<'py>(
    py: Python<'py>,
    task: &PyTask,
    motions_file: &Bound<'py, PyAny>,
    count: i128,
    seed: i128,
) -> PyResult<Bound<'py, PyDict>> {
    let count = input::count(count, "count", 1, MAX_COUNT)?;
    let seed = input::seed(seed, "seed")?;
    let t = task.task.clone();
    let (name, m) = load_motions(py, &t, motions_file)?;
    let steps = engine_steps(&t, &m).map_err(|e| value_error(format!("{name}: {e}")))?;
    let episodes = py
        .detach(|| simulate(&t, &m, count, seed))
        .map_err(|e| value_error(format!("{name}: {e}")))?;
    let n: usize = episodes.iter().map(|e| e.steps.len()).sum();
    let states = t.states();
    let table = t.contacts();
    let mut episode = Vec::with_capacity(n);
    let mut time = Vec::with_capacity(n);
    let mut x = Vec::with_capacity(n * 6);
    let mut y = Vec::with_capacity(n);
    let mut cmd = Vec::with_capacity(n * 6);
    let mut strategy = Vec::with_capacity(n);
    let mut mark = Vec::with_capacity(n);
    let mut pose = Vec::with_capacity(n * 3);
    let mut wrench = Vec::with_capacity(n * 3);
    let mut friction = Vec::with_capacity(n);
    let mut contacts = Vec::with_capacity(n);
    let mut penetration = Vec::with_capacity(n);
    for (k, e) in episodes.iter().enumerate() {
        let strategy_name = &m.strategies[e.strategy].name;
        for s in &e.steps {
            episode.push(k as i64);
            time.push(s.t);
            x.extend_from_slice(&s.sensed.to_array());
            y.push(s.state.map_or(-1, |i| i64::from(states.get(i).number)));
            let c = &s.command;
            cmd.extend_from_slice(&[c.vx, c.vy, c.w, c.fx, c.fy, c.tau]);
            strategy.push(strategy_name.clone());
            mark.push(s.mark.name());
            let p = &s.pose;
            pose.extend_from_slice(&[
                p.translation.vector.x,
                p.translation.vector.y,
                p.rotation.angle(),
            ]);
            wrench.extend_from_slice(&s.wrench);
            friction.push(e.deviations.friction);
            contacts.push(table.set_name(&s.contacts));
            penetration.push(s.penetration);
        }
    }
    let d = PyDict::new(py);
    d.set_item("episode", PyArray1::from_vec(py, episode))?;
    d.set_item("t", PyArray1::from_vec(py, time))?;
    d.set_item("X", rows(py, x, 6)?)?;
    d.set_item("y", PyArray1::from_vec(py, y))?;
    d.set_item("commands", rows(py, cmd, 6)?)?;
    d.set_item("strategy", strategy)?;
    d.set_item("mark", mark)?;
    d.set_item("true_pose", rows(py, pose, 3)?)?;
    d.set_item("true_wrench", rows(py, wrench, 3)?)?;
    d.set_item("friction", PyArray1::from_vec(py, friction))?;
    d.set_item("contacts", contacts)?;
    d.set_item("penetration", PyArray1::from_vec(py, penetration))?;
    d.set_item("warning", steps.warning.map(|w| format!("{name}: {w}")))?;
    Ok(d)
}
