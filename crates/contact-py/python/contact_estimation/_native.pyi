"""Type stubs of the native half of ``contact_estimation`` (crate ``contact-py``).

Units: a sensed sample is ``x, y`` (mm), ``phi`` (rad), ``fx, fy`` (N),
``tau`` (N mm), in that column order (``FIELDS``).
"""

import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

UNDECIDED: int
"""-1: the decision of an estimate that names no single state."""

MAX_HIDDEN: int
"""100000: the most hidden neurons a net takes (``contact train --hidden``'s bound)."""

FIELDS: Sequence[str]
"""``("x", "y", "phi", "fx", "fy", "tau")``: the columns of ``X``."""

SPATIAL_FIELDS: Sequence[str]
"""The twelve columns of a spatial task's ``X``: ``x, y, z, rx, ry, rz, fx,
fy, fz, tx, ty, tz``."""

_Path = Union[str, os.PathLike[str]]
_Rows = npt.ArrayLike
"""``(n, 6)`` sensed samples, ``(n, 12)`` for a spatial task (float64 read
in place; others converted)."""
_Sample = Union[Sequence[float], npt.NDArray[np.float64]]
"""One sensed sample: 6 numbers (12 for a spatial task)."""

class State:
    """One derived contact state of a task."""

    @property
    def index(self) -> int:
        """Its index: its column in candidate sets and scores."""
    @property
    def number(self) -> int:
        """Its number (the paper's, when the task file labels the states)."""
    @property
    def name(self) -> str:
        """Its contacts written out, e.g. ``"A-floor+B-floor"``."""
    @property
    def contacts(self) -> list[str]:
        """Its basic contacts in the nominal geometry."""
    @property
    def realizations(self) -> list[list[str]]:
        """The contact sets that realize it."""
    @property
    def kind(self) -> str:
        """``"C-face"``, ``"C-edge"`` or ``"C-vertex"``."""
    @property
    def occurrence(self) -> str:
        """``"nominal"``, ``"under-deviations"`` or ``"at-extremes"``."""

class Task:
    """A validated task: part, environment, uncertainty bounds, sampling
    region, and the contact states derived from them."""

    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> Task:
        """Parse and validate TOML text; ``ValueError`` with the library's
        message (naming ``origin``, the key, what is allowed)."""
    @staticmethod
    def from_file(path: _Path) -> Task:
        """Read (UTF-8) and validate a task file; ``OSError`` if unreadable."""
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str:
        """The ``origin`` it was read from."""
    @property
    def fingerprint(self) -> str:
        """SHA-256 (hex) of the validated task; model files record it."""
    @property
    def n_states(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def state_numbers(self) -> npt.NDArray[np.int64]:
        """State numbers in index order (the columns of candidate sets)."""
    @property
    def state_names(self) -> list[str]: ...
    @property
    def states(self) -> list[State]: ...
    @property
    def contacts(self) -> list[str]:
        """The candidate basic contacts by name, e.g. ``"A-floor"``."""
    @property
    def contiguity(self) -> npt.NDArray[np.bool_]:
        """``(n_states, n_states)``: one state's contacts a proper subset of
        the other's."""
    def state_index(self, number: int) -> int:
        """The index of a state number (``ValueError`` if it is none)."""

def simulate(
    task: Task, per_state: int, seed: int
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.int64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    list[str],
]:
    """``(X, y, true_pose, true_wrench, friction, contacts)`` of ``contact
    simulate --per-state N --seed S`` (``contact_estimation.simulate`` wraps
    it in named tuples)."""

class _Estimator:
    """What the three contact-state estimators share."""

    def predict(self, X: _Rows) -> npt.NDArray[np.int64]:
        """The decided state number of each row, or ``UNDECIDED`` (-1)."""
    def predict_one(self, sample: _Sample) -> int:
        """The decided state number of one sample, or ``UNDECIDED``."""
    def candidates(self, X: _Rows) -> npt.NDArray[np.bool_]:
        """``(n, n_states)``: the states each row is compatible with."""
    def estimate(
        self, X: _Rows
    ) -> tuple[
        npt.NDArray[np.int64],
        npt.NDArray[np.bool_],
        Optional[npt.NDArray[np.bool_]],
    ]:
        """``(decision, candidates, config_candidates)``: the columns of
        ``contact estimate``; ``config_candidates`` is ``None`` for the net."""
    @property
    def task(self) -> Task: ...
    @property
    def state_numbers(self) -> npt.NDArray[np.int64]: ...

def motions(
    task: Task, motions_file: _Path, count: int, seed: int
) -> dict[str, Any]:
    """The arrays of ``contact motions --task T --motions M --count N --seed
    S`` by column (``episode``, ``t``, ``X``, ``y``, ``commands``,
    ``strategy``, ``mark``, ``true_pose``, ``true_wrench``, ``friction``,
    ``contacts``, ``penetration``) and ``warning`` (``str`` or ``None``);
    ``contact_estimation.motions`` wraps them in named tuples."""

class AnalyticEstimator(_Estimator):
    """The analytical estimator: never excludes the true state of a sample
    of the task's model; decides only a single remaining candidate. With
    ``motions_file`` (naming the task), built with that file's engine
    bounds, as ``contact estimate --motions``: it then keeps the true state
    of the steps the engine marks quasi-static."""

    def __init__(self, task: Task, *, motions_file: Optional[_Path] = None) -> None: ...
    def config_candidates(self, X: _Rows) -> npt.NDArray[np.bool_]:
        """``(n, n_states)``: compatible with the configuration alone."""

class NetEstimator(_Estimator):
    """A net trained for a task, as ``contact train`` writes it."""

    @staticmethod
    def train(
        task: Task,
        X: _Rows,
        y: npt.ArrayLike,
        *,
        preset: str = "paper",
        hidden: int = 15,
        seed: int = 1,
        validation: Optional[tuple[_Rows, npt.ArrayLike]] = None,
    ) -> NetEstimator:
        """Train as ``contact train --preset P --hidden H --seed S`` on the
        same samples: the same model, bit for bit. ``y``: state numbers."""
    @staticmethod
    def load(task: Task, path: _Path) -> NetEstimator:
        """Read a model file for ``task``."""
    @staticmethod
    def from_bytes(task: Task, data: bytes) -> NetEstimator: ...
    def to_bytes(self) -> bytes:
        """The model file's bytes."""
    def save(self, path: _Path, *, overwrite: bool = False) -> None:
        """Write the model file atomically; ``FileExistsError`` unless
        ``overwrite``."""
    def scores(self, X: _Rows) -> npt.NDArray[np.float64]:
        """``(n, n_states)``: linear outputs (paper) or softmax
        probabilities (modern)."""
    @property
    def preset(self) -> str: ...
    @property
    def hidden(self) -> int: ...
    @property
    def history(self) -> Optional[dict[str, Any]]:
        """The training record of a net trained here, else ``None``."""

class HybridEstimator(_Estimator):
    """The analytical candidates ranked by the net's scores; with
    ``motions_file``, the analytical half has that file's engine bounds."""

    def __init__(
        self, net: NetEstimator, *, motions_file: Optional[_Path] = None
    ) -> None: ...
    def config_candidates(self, X: _Rows) -> npt.NDArray[np.bool_]: ...

class Filter:
    """The hidden-Markov filter of ``contact track``: the modern net's
    calibrated posterior times the analytical candidate set, transitions
    learned from labelled trajectory files or from a mean dwell time. The
    same arguments give the same decisions and posteriors, bit for bit, as
    the command. Posterior columns: ``state_numbers``."""

    def __init__(
        self,
        net: NetEstimator,
        *,
        learn: Sequence[_Path] = (),
        dwell_ms: float = 200.0,
        temperature: float = 1.0,
        calibrate: Optional[_Path] = None,
        motions_file: Optional[_Path] = None,
        mask: bool = True,
    ) -> None:
        """``net``: a modern-preset net; ``learn``: labelled trajectory files
        (``--learn``); ``dwell_ms``: mean dwell, ms, at least 1, when nothing
        is learned (``--dwell-ms``); ``temperature`` (``--temperature``) or
        ``calibrate``, a labelled sample file to fit it on (``--calibrate``);
        ``motions_file``: the mask with that file's engine bounds
        (``--motions``); ``mask=False``: no mask (``--no-mask``)."""
    def reset(self) -> None:
        """Forget the motion; the next step starts a new one."""
    def step(
        self, sample: _Sample, command: Optional[_Sample] = None
    ) -> tuple[int, npt.NDArray[np.float64]]:
        """One step: the decided state number and the ``(n_states,)``
        posterior. ``command``: ``vx, vy`` (mm/s), ``w`` (rad/s), ``fx, fy``
        (N), ``tau`` (N mm), or ``None``."""
    def batch(
        self,
        X: _Rows,
        commands: Optional[npt.ArrayLike] = None,
        episodes: Optional[npt.ArrayLike] = None,
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]:
        """A trajectory from a fresh start, reset where ``episodes`` changes:
        ``(n,)`` decisions and ``(n, n_states)`` posteriors; ``commands`` is
        ``(n, 6)``."""
    @property
    def task(self) -> Task: ...
    @property
    def state_numbers(self) -> npt.NDArray[np.int64]: ...

class NetCore:
    """The task-free net behind ``NetClassifier`` (labels ``0..n_classes``)."""

    @staticmethod
    def fit(
        x: npt.ArrayLike,
        y: npt.ArrayLike,
        n_classes: int,
        preset: str,
        hidden: int,
        seed: int,
        max_iter: Optional[int] = None,
        validation: Optional[tuple[npt.ArrayLike, npt.ArrayLike]] = None,
    ) -> NetCore: ...
    def predict_index(self, x: npt.ArrayLike) -> npt.NDArray[np.int64]: ...
    def outputs_of(self, x: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def proba(self, x: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    @property
    def n_features(self) -> int: ...
    @property
    def n_classes(self) -> int: ...
    @property
    def hidden(self) -> int: ...
    @property
    def preset(self) -> str: ...
    @property
    def epochs(self) -> int: ...
    @property
    def best_epoch(self) -> int: ...
    @property
    def stop(self) -> str: ...

def netcore_from_state(state: tuple[Any, ...]) -> NetCore:
    """Unpickling of ``NetCore``."""

class SpatialTask:
    """A validated spatial task and its derived contact formations."""

    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> SpatialTask: ...
    @staticmethod
    def from_file(path: _Path) -> SpatialTask: ...
    @property
    def name(self) -> str: ...
    @property
    def fingerprint(self) -> str: ...
    @property
    def n_states(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def state_numbers(self) -> npt.NDArray[np.int64]: ...
    @property
    def state_names(self) -> list[str]: ...
    def state_index(self, number: int) -> int:
        """The index of a formation number (its column in candidate sets)."""

def simulate_spatial(
    task: SpatialTask, per_state: int, seed: int
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """``(X, y)``: ``per_state`` samples of every formation, ``X`` ``(n, 12)``."""

class _SpatialEstimator(_Estimator):
    """What the three estimators of a spatial task share: ``X`` is
    ``(n, 12)`` (``SPATIAL_FIELDS``), a sample 12 numbers, states are
    formations, and ``config_candidates`` of ``estimate`` is ``None``
    (``contact estimate`` leaves the column empty for a spatial task)."""

    @property
    def task(self) -> SpatialTask: ...  # type: ignore[override]

class SpatialAnalyticEstimator(_SpatialEstimator):
    """The analytical estimator over a spatial task's formations: never
    excludes the true formation of a sample of the task's model."""

    def __init__(self, task: SpatialTask) -> None: ...

class SpatialNetEstimator(_SpatialEstimator):
    """A 12-H-F net trained for a spatial task's F formations, as ``contact
    train --task SPATIAL`` writes it: the methods of ``NetEstimator``."""

    @staticmethod
    def train(
        task: SpatialTask,
        X: _Rows,
        y: npt.ArrayLike,
        *,
        preset: str = "paper",
        hidden: int = 15,
        seed: int = 1,
        validation: Optional[tuple[_Rows, npt.ArrayLike]] = None,
    ) -> SpatialNetEstimator:
        """Train as ``contact train --preset P --hidden H --seed S`` on the
        same samples: the same model, bit for bit. ``y``: formation numbers."""
    @staticmethod
    def load(task: SpatialTask, path: _Path) -> SpatialNetEstimator:
        """Read a model file for ``task``."""
    @staticmethod
    def from_bytes(task: SpatialTask, data: bytes) -> SpatialNetEstimator: ...
    def to_bytes(self) -> bytes:
        """The model file's bytes."""
    def save(self, path: _Path, *, overwrite: bool = False) -> None:
        """Write the model file atomically; ``FileExistsError`` unless
        ``overwrite``."""
    def scores(self, X: _Rows) -> npt.NDArray[np.float64]:
        """``(n, n_states)``: linear outputs (paper) or softmax
        probabilities (modern)."""
    @property
    def preset(self) -> str: ...
    @property
    def hidden(self) -> int: ...
    @property
    def history(self) -> Optional[dict[str, Any]]:
        """The training record of a net trained here, else ``None``."""

class SpatialHybridEstimator(_SpatialEstimator):
    """``SpatialAnalyticEstimator``'s candidates ranked by the net's scores;
    ``UNDECIDED`` only when no formation is compatible."""

    def __init__(self, net: SpatialNetEstimator) -> None: ...
