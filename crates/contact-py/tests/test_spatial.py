"""Spatial tasks from Python: the cube in the corner loads with its
formations, simulate_spatial gives (n, 12) rows, the analytical estimator
keeps every sample's formation and answers the same as `contact estimate`,
and NetClassifier learns the twelve columns."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import contact_estimation as ce
from conftest import TASKS

CUBE = TASKS / "cube-corner.toml"


@pytest.fixture(scope="module")
def cube() -> ce.SpatialTask:
    return ce.SpatialTask.from_file(CUBE)


def test_the_cube_loads_with_its_formations(cube):
    assert cube.name == "cube-corner"
    assert len(cube) == cube.n_states == 206
    assert list(cube.state_numbers[:3]) == [1, 2, 3]
    assert len(cube.state_names) == 206 and all(cube.state_names)
    assert len(ce.SPATIAL_FIELDS) == 12 and ce.SPATIAL_FIELDS[3] == "rx"


def test_a_bad_spatial_file_names_its_field(tmp_path):
    bad = tmp_path / "bad.toml"
    text = CUBE.read_text()
    assert "vertex_radius = 0.1" in text
    bad.write_text(text.replace("vertex_radius = 0.1", "vertex_radius = -0.1", 1))
    with pytest.raises(ValueError, match="vertex_radius"):
        ce.SpatialTask.from_file(bad)


def test_the_analytical_estimator_keeps_every_formation_and_matches_the_cli(
    cube, tmp_path, contact_bin
):
    X, y = ce.simulate_spatial(cube, 1, 4)
    assert X.shape == (206, 12) and X.dtype == np.float64
    assert list(y) == list(cube.state_numbers)
    X2, y2 = ce.simulate_spatial(cube, 1, 4)
    assert np.array_equal(X, X2) and np.array_equal(y, y2)
    est = ce.SpatialAnalyticEstimator(cube)
    decision, candidates, config = est.estimate(X)
    assert candidates.shape == (206, 206) and config is None
    columns = {n: j for j, n in enumerate(cube.state_numbers)}
    assert all(candidates[i, columns[s]] for i, s in enumerate(y)), "a formation excluded"
    assert candidates.sum(axis=1).mean() < 60, "the sets are near everything"
    single = candidates.sum(axis=1) == 1
    assert np.all((decision == ce.UNDECIDED) == ~single)
    # the same answers as `contact estimate` on the same samples
    samples = tmp_path / "s.csv"
    subprocess.run(
        [contact_bin, "simulate", "--task", CUBE, "--per-state", "1", "--seed", "4",
         "--out", samples],
        check=True, capture_output=True,
    )
    out = subprocess.run(
        [contact_bin, "estimate", "--task", CUBE, "--method", "analytic", "--input", samples],
        check=True, capture_output=True, text=True,
    ).stdout.splitlines()[1:]
    for i, line in enumerate(out):
        cli = {int(c) for c in line.split(",")[2].split("|") if c}
        ours = {int(cube.state_numbers[j]) for j in np.flatnonzero(candidates[i])}
        assert cli == ours, f"row {i + 1}"
    with pytest.raises(ValueError):
        est.predict(np.zeros((2, 6)))


def test_net_classifier_learns_the_twelve_columns(cube):
    X, y = ce.simulate_spatial(cube, 3, 5)
    clf = ce.NetClassifier(preset="modern", hidden=8, random_state=1).fit(X, y)
    assert clf.predict(X).shape == (len(y),)
    assert clf.score(X, y) > 1.0 / 206 * 5, "no better than chance"
