//! `Filter`: the hidden-Markov filter of `contact track`, built by
//! `contact_eval::filter::build_filter` from the same files.

use crate::errors::value_error;
use crate::estimators::{PyNet, analytic_of, numbers};
use crate::input::{self, Rows};
use crate::task::PyTask;
use contact_domains::AnalyticEstimator;
use contact_eval::filter::{
    DEFAULT_DWELL_MS, DEFAULT_TEMPERATURE, Filter, FilterError, FilterSpec, Run, build_filter,
    runs_of,
};
use contact_model::{Command, Record, SensedSample, Task};
use contact_sim::format::{read_labelled_skipping, sample_reader};
use contact_track::Tracker;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The runs of the labelled trajectory files `paths`, each file a stream
/// of its own.
fn learn_runs(
    py: Python<'_>,
    task: &Task,
    paths: &[Bound<'_, PyAny>],
) -> PyResult<Vec<Run<Command>>> {
    let mut runs = Vec::new();
    for p in paths {
        let (name, bytes) = input::read_path(py, p)?;
        let err = |e: contact_formats::sample_csv::FormatError| value_error(format!("{name}: {e}"));
        let steps = sample_reader(&bytes[..], task)
            .map_err(err)?
            .map(|r| r.map(|r| (r.episode, r.state, r.command)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        runs.extend(runs_of(steps));
    }
    Ok(runs)
}

/// What `Filter.batch` answers: decisions and posteriors.
type Tracked<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray2<f64>>);

/// What a command is, for messages.
const COMMAND: &str = "a command is 6 numbers: vx, vy (mm/s), w (rad/s), fx, fy (N), tau (N mm)";

/// A command from a row `vx, vy` (mm/s), `w` (rad/s), `fx, fy` (N), `tau`
/// (N mm), every value finite (`what` names the row in the error).
fn checked_command(r: &[f64], what: &str) -> PyResult<Command> {
    const NAMES: [&str; 6] = ["vx", "vy", "w", "fx", "fy", "tau"];
    if let Some(k) = r.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: `{}` is {}, a finite number is required",
            NAMES[k], r[k]
        )));
    }
    Ok(Command::from_values(r))
}

/// The hidden-Markov filter along a motion, as ``contact track`` builds
/// it: the modern net's posterior (temperature ``temperature``, or fitted
/// on the labelled sample file ``calibrate``) times the analytical
/// candidate set (``mask=False``: without; with ``motions_file``, the
/// analytical method allows that file's engine bounds, as ``contact track
/// --motions``), and transitions learned from the labelled trajectory
/// files ``learn`` (as ``contact motions`` writes them), or else from a
/// mean dwell time of ``dwell_ms`` (ms; steps are 1 ms). The same
/// arguments and samples give the same decisions and posteriors, bit for
/// bit, as ``contact track --model M [--learn F ...] [--dwell-ms D]
/// [--temperature T | --calibrate F] [--motions M] [--no-mask]``.
///
/// ``step`` runs one step, ``batch`` a whole trajectory array; ``reset``
/// starts a new motion. A sample is ``x, y`` (mm), ``phi`` (rad), ``fx,
/// fy`` (N), ``tau`` (N mm); a command ``vx, vy`` (mm/s), ``w`` (rad/s),
/// ``fx, fy`` (N), ``tau`` (N mm) in the world frame (the trajectory
/// file's ``cmd_*`` columns).
#[pyclass(name = "Filter", module = "contact_estimation._native")]
pub struct PyFilter {
    task: Py<PyTask>,
    numbers: Vec<i64>,
    filter: Filter<SensedSample, AnalyticEstimator>,
}

impl PyFilter {
    /// One step into `post`; the decision's state number.
    fn one(
        &mut self,
        s: &SensedSample,
        c: Option<&Command>,
        post: &mut [f64],
    ) -> Result<i64, contact_model::EstimateError> {
        let d = self.filter.step(s, c, post)?;
        Ok(d.map_or(crate::estimators::UNDECIDED, |i| self.numbers[i.0]))
    }
}

#[pymethods]
impl PyFilter {
    /// Build the filter of ``net``'s task (a ``NetEstimator`` of the
    /// modern preset). ``learn``: labelled trajectory files; ``calibrate``:
    /// a labelled sample file (rows without a state are skipped);
    /// ``motions_file``: a motions file naming the task. ``ValueError``
    /// with the command line's messages on a bad file or value.
    #[new]
    #[pyo3(signature = (
        net, *, learn = Vec::new(), dwell_ms = DEFAULT_DWELL_MS, temperature = DEFAULT_TEMPERATURE,
        calibrate = None,
        motions_file = None, mask = true
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        net: &Bound<'_, PyNet>,
        learn: Vec<Bound<'_, PyAny>>,
        dwell_ms: f64,
        temperature: f64,
        calibrate: Option<&Bound<'_, PyAny>>,
        motions_file: Option<&Bound<'_, PyAny>>,
        mask: bool,
    ) -> PyResult<PyFilter> {
        let net = net.get();
        let task = net.task.clone_ref(py);
        let t: &Task = &task.get().task;
        if motions_file.is_some() && !mask {
            return Err(PyValueError::new_err(
                "motions_file bounds the analytical mask, and mask=False leaves it out: give one or the other",
            ));
        }
        let calibration = match calibrate {
            Some(p) => {
                let (name, bytes) = input::read_path(py, p)?;
                Some(
                    read_labelled_skipping(&bytes[..], t)
                        .map_err(|e| value_error(format!("{name}: {e}")))?
                        .0,
                )
            }
            None => None,
        };
        let runs = if learn.is_empty() {
            None
        } else {
            Some(learn_runs(py, t, &learn)?)
        };
        let mask_est = if mask {
            Some(analytic_of(py, t, motions_file)?)
        } else {
            None
        };
        let preference = match motions_file {
            Some(m) if mask => {
                let q = crate::engine::quasi_static_task(py, t, m)?;
                Some(py.detach(|| AnalyticEstimator::new(&q)))
            }
            _ => None,
        };
        let spec = FilterSpec {
            learn: runs.as_deref(),
            dwell_ms,
            temperature,
            calibrate: calibration.as_deref(),
        };
        let n = net.net.clone();
        let filter = py
            .detach(|| build_filter(t, vec![n], mask_est, preference, &spec))
            .map_err(|e| match e {
                FilterError::Dwell(v) => PyValueError::new_err(format!(
                    "dwell_ms = {v}: a mean dwell of at least 1 ms is required"
                )),
                FilterError::Temperature(v) => PyValueError::new_err(format!(
                    "temperature = {v}: a positive number is required"
                )),
                other => value_error(other),
            })?;
        let numbers = task.get().numbers();
        Ok(PyFilter {
            task,
            numbers,
            filter,
        })
    }

    /// Forget the motion: the next step starts a new one (as ``contact
    /// track`` does where the ``episode`` column changes).
    fn reset(&mut self) {
        self.filter.reset();
    }

    /// One step: ``(decision, posterior)``, the decided state number and
    /// the ``(n_states,)`` float64 posterior (columns
    /// ``Task.state_numbers``). ``command``: the robot's command of the
    /// step (6 numbers), or ``None`` (the command-free transitions). A
    /// NaN or infinite value raises ``ValueError`` and leaves the filter as
    /// it was.
    #[pyo3(signature = (sample, command = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        sample: &Bound<'py, PyAny>,
        command: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(i64, Bound<'py, PyArray1<f64>>)> {
        let s = crate::estimators::one_sample::<SensedSample>(sample)?;
        let c = command
            .map(|c| {
                numbers(c, Command::width(), COMMAND).and_then(|c| checked_command(&c, "command"))
            })
            .transpose()?;
        let mut post = vec![0.0; self.numbers.len()];
        let d = self.one(&s, c.as_ref(), &mut post).map_err(value_error)?;
        Ok((d, PyArray1::from_vec(py, post)))
    }

    /// A whole trajectory from a fresh start: ``(decisions, posteriors)``,
    /// ``(n,)`` int64 and ``(n, n_states)`` float64, for the rows of ``X``
    /// (``(n, 6)``), with the robot's ``commands`` (``(n, 6)``, or
    /// ``None``) and the ``episodes`` (``(n,)`` integers, or ``None``: one
    /// motion): the filter is reset first and wherever the episode
    /// changes, as ``contact track`` runs a trajectory file. A NaN or
    /// infinite value raises ``ValueError`` naming the row. The GIL is
    /// released while filtering.
    #[pyo3(signature = (X, commands = None, episodes = None))]
    #[allow(non_snake_case)]
    fn batch<'py>(
        &mut self,
        py: Python<'py>,
        X: &Bound<'py, PyAny>,
        commands: Option<&Bound<'py, PyAny>>,
        episodes: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Tracked<'py>> {
        let arr = input::float_rows(X, "X")?;
        let rows = Rows::sensed::<SensedSample>(arr.as_array(), "X")?;
        let n = rows.len();
        let cmd_arr: Option<PyReadonlyArray2<'py, f64>> = commands
            .map(|c| input::float_rows(c, "commands"))
            .transpose()?;
        let cmd_rows = cmd_arr
            .as_ref()
            .map(|a| Rows::records::<Command>(a.as_array(), "commands", "commands"))
            .transpose()
            .map_err(|_| PyValueError::new_err(format!("commands: {COMMAND}, one per row")))?;
        // the commands as the filter takes them, checked before it runs
        let cmds: Option<Vec<Command>> = cmd_rows
            .as_ref()
            .map(|c| {
                (0..c.len())
                    .map(|i| {
                        let r = c.record::<Command>(i).values();
                        checked_command(&r, &format!("commands row {i}"))
                    })
                    .collect::<PyResult<Vec<_>>>()
            })
            .transpose()?;
        let ep_arr: Option<PyReadonlyArray1<'py, i64>> = episodes
            .map(|e| input::int_labels(e, "episodes"))
            .transpose()?;
        let eps = ep_arr.as_ref().map(|a| a.as_array());
        for (what, len) in [
            ("commands", cmd_rows.as_ref().map(Rows::len)),
            ("episodes", eps.as_ref().map(|e| e.len())),
        ] {
            if let Some(len) = len
                && len != n
            {
                return Err(PyValueError::new_err(format!(
                    "{n} rows of X but {len} of {what}"
                )));
            }
        }
        let k = self.numbers.len();
        let mut dec = vec![crate::estimators::UNDECIDED; n];
        let mut post = vec![0.0; n * k];
        let result = py.detach(|| {
            self.filter.reset();
            for i in 0..n {
                if let Some(e) = &eps
                    && i > 0
                    && e[i] != e[i - 1]
                {
                    self.filter.reset();
                }
                let c = cmds.as_ref().map(|c| &c[i]);
                dec[i] = self
                    .one(&rows.record(i), c, &mut post[i * k..(i + 1) * k])
                    .map_err(|e| format!("X row {i}: {e}"))?;
            }
            Ok::<(), String>(())
        });
        result.map_err(PyValueError::new_err)?;
        let post = Array2::from_shape_vec((n, k), post).map_err(value_error)?;
        Ok((
            PyArray1::from_vec(py, dec),
            PyArray2::from_owned_array(py, post),
        ))
    }

    /// The task.
    #[getter]
    fn task(&self, py: Python<'_>) -> Py<PyTask> {
        self.task.clone_ref(py)
    }

    /// State numbers in index order (the columns of the posteriors).
    #[getter]
    fn state_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.numbers.clone())
    }

    fn __repr__(&self) -> String {
        format!("Filter(task={:?})", self.task.get().task.name())
    }
}
