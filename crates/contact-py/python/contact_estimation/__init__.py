"""Contact-state estimation for robotic assembly, from numpy.

The project's Rust crates as a native package: a planar assembly task and
its derived contact states, the simulator of labelled samples, insertion
motions in the rapier physics engine (:func:`motions`), the analytical,
neural and hybrid contact-state estimators, the hidden-Markov filter along
a motion (:class:`Filter`), and :class:`NetClassifier`, a scikit-learn
estimator over the project's net.

Units and columns. A sensed sample is a row of six float64 values in the
column order of the sample files (``FIELDS``): the configuration ``x, y``
(mm) and ``phi`` (rad), and the wrench ``fx, fy`` (N) and ``tau`` (N mm)
in the gripper frame. Estimators take ``X`` of shape ``(n, 6)``.

Spatial tasks. A ``kind = "spatial"`` task file loads as
:class:`SpatialTask` (its states are its contact formations);
:func:`simulate_spatial` draws ``(X, y)`` with ``X`` of shape ``(n, 12)``
in the columns ``SPATIAL_FIELDS`` (``x, y, z`` mm, ``rx, ry, rz`` rad, a
rotation vector, ``fx, fy, fz`` N, ``tx, ty, tz`` N mm);
:class:`SpatialAnalyticEstimator`, :class:`SpatialNetEstimator` and
:class:`SpatialHybridEstimator` are the three estimators over the
formations, with the methods of the planar ones (the answers of ``contact
estimate --method analytic|net|hybrid`` on a spatial task, row by row), and
:class:`NetClassifier` learns ``(n, 12)`` as it learns ``(n, 6)``.

States. Labels are the task's state numbers (``Task.state_numbers``);
candidate sets are ``(n, n_states)`` bool arrays whose column ``j`` is the
state of index ``j``. A ``predict`` that names no single state answers
``UNDECIDED`` (-1): the analytical estimator with several candidates (or
none), the hybrid only when no state is compatible.

Conventions. Bad input raises ``ValueError`` with the library's message
(NaN or infinite values included: never a guess); files that cannot be
read or written raise ``OSError``. Seeds give the same results as the
``contact`` command with the same seed: ``simulate(task, n, s)`` is
``contact simulate --per-state n --seed s``, ``motions(task, m, n, s)`` is
``contact motions --motions m --count n --seed s``, and
``NetEstimator.train`` writes the model ``contact train`` writes. Batch work releases the GIL;
float64 arrays are read in place.
"""

from __future__ import annotations

import os
import warnings
from typing import NamedTuple, Union

import numpy as np

from . import _native
from ._native import (
    FIELDS,
    SPATIAL_FIELDS,
    UNDECIDED,
    AnalyticEstimator,
    Filter,
    HybridEstimator,
    NetCore,
    NetEstimator,
    SpatialAnalyticEstimator,
    SpatialHybridEstimator,
    SpatialNetEstimator,
    SpatialTask,
    State,
    Task,
    simulate_spatial,
)
from ._sklearn import NetClassifier

__version__ = _native.__version__

__all__ = [
    "FIELDS",
    "SPATIAL_FIELDS",
    "UNDECIDED",
    "AnalyticEstimator",
    "EngineTruth",
    "Filter",
    "HybridEstimator",
    "NetClassifier",
    "NetCore",
    "NetEstimator",
    "Samples",
    "SpatialAnalyticEstimator",
    "SpatialHybridEstimator",
    "SpatialNetEstimator",
    "SpatialTask",
    "State",
    "Task",
    "Trajectories",
    "Truth",
    "load_task",
    "motions",
    "simulate",
    "simulate_spatial",
]


class Truth(NamedTuple):
    """What the sensors of simulated samples did not see, one row each."""

    pose: np.ndarray
    """``(n, 3)`` float64: the actual block pose ``x, y`` (mm), ``phi`` (rad)."""
    wrench: np.ndarray
    """``(n, 3)`` float64: the noise-free wrench ``fx, fy`` (N), ``tau`` (N mm)
    in the actual gripper frame."""
    friction: np.ndarray
    """``(n,)`` float64: the sample's friction coefficient."""
    contacts: list[str]
    """The realized contacts of each sample, joined by ``+``."""


class Samples(NamedTuple):
    """A simulated sample set: ``X, y, truth = simulate(...)``."""

    X: np.ndarray
    """``(n, 6)`` float64: ``x, y`` (mm), ``phi`` (rad), ``fx, fy`` (N),
    ``tau`` (N mm)."""
    y: np.ndarray
    """``(n,)`` int64: the true state numbers."""
    truth: Truth
    """The truth behind each sample."""


def simulate(task: Task, per_state: int, seed: int) -> Samples:
    """The balanced sample set of ``contact simulate --per-state N --seed S``.

    ``per_state`` samples of every drawn state (all but those found only at
    the extremes of the bounds), interleaved: sample ``k`` is of the
    ``k mod n_drawn``-th drawn state. The same task, count and seed give the
    same samples, bit for bit, as the command (and on any thread count).
    The GIL is released while drawing.
    """
    x, y, pose, wrench, friction, contacts = _native.simulate(task, per_state, seed)
    return Samples(x, y, Truth(pose, wrench, friction, contacts))


def load_task(path: Union[str, os.PathLike]) -> Task:
    """``Task.from_file(path)``: read and validate a task file."""
    return Task.from_file(path)


class EngineTruth(NamedTuple):
    """What the robot's sensors did not see along engine motions, one row
    per step."""

    pose: np.ndarray
    """``(n, 3)`` float64: the actual part pose ``x, y`` (mm), ``phi`` (rad)."""
    wrench: np.ndarray
    """``(n, 3)`` float64: the engine's contact wrench ``fx, fy`` (N), ``tau``
    (N mm) in the actual gripper frame."""
    friction: np.ndarray
    """``(n,)`` float64: the motion's friction coefficient."""
    contacts: list[str]
    """The touching contacts of each step, joined by ``+`` (empty: none)."""
    penetration: np.ndarray
    """``(n,)`` float64: the deepest penetration of the step, mm."""


class Trajectories(NamedTuple):
    """Engine motions, one row per recorded millisecond of every motion in
    order: the columns of the trajectory file of ``contact motions``."""

    episode: np.ndarray
    """``(n,)`` int64: the motion, from 0 (motion ``k`` uses strategy
    ``k mod`` the number of strategies)."""
    t: np.ndarray
    """``(n,)`` float64: time since the motion's start, s."""
    X: np.ndarray
    """``(n, 6)`` float64: the sensed ``x, y`` (mm), ``phi`` (rad), ``fx, fy``
    (N), ``tau`` (N mm)."""
    y: np.ndarray
    """``(n,)`` int64: the derived state the engine labels, ``-1`` on steps
    without one (free, unmapped)."""
    commands: np.ndarray
    """``(n, 6)`` float64: the commanded ``vx, vy`` (mm/s), ``w`` (rad/s),
    ``fx, fy`` (N), ``tau`` (N mm) in the world frame."""
    strategy: np.ndarray
    """``(n,)`` str: the motion's strategy."""
    mark: np.ndarray
    """``(n,)`` str: ``contact`` (quasi-static), ``dynamic``, ``free``,
    ``unmapped`` or ``outside`` (docs/physics.md)."""
    truth: EngineTruth
    """The truth behind each step."""


def motions(
    task: Task, motions_file: Union[str, os.PathLike], count: int, seed: int
) -> Trajectories:
    """Insertion motions of ``task`` in the rapier engine: the trajectories
    of ``contact motions --task T --motions M --count N --seed S``, the same
    values bit for bit (and on any thread count).

    ``motions_file`` must name the task. A warning of the engine about the
    file (e.g. its steps per millisecond near the stability limit) is a
    ``UserWarning``; a motion whose engine blew up raises ``ValueError``.
    The GIL is released while the engine runs.
    """
    d = _native.motions(task, motions_file, count, seed)
    if d["warning"] is not None:
        warnings.warn(d["warning"], stacklevel=2)
    return Trajectories(
        d["episode"],
        d["t"],
        d["X"],
        d["y"],
        d["commands"],
        np.asarray(d["strategy"], dtype=str),
        np.asarray(d["mark"], dtype=str),
        EngineTruth(
            d["true_pose"],
            d["true_wrench"],
            d["friction"],
            d["contacts"],
            d["penetration"],
        ),
    )
