"""Spatial tasks from Python: the cube in the corner loads with its
formations, simulate_spatial gives (n, 12) rows, the analytical, net and
hybrid estimators answer the same as `contact estimate --method
analytic|net|hybrid` (the net trained here is `contact train`'s, bit for
bit), and NetClassifier learns the twelve columns."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import contact_estimation as ce
from conftest import TASKS, read_estimates, read_samples, run, states

CUBE = TASKS / "cube-corner.toml"


@pytest.fixture(scope="module")
def cube() -> ce.SpatialTask:
    return ce.SpatialTask.from_file(CUBE)


def test_the_cube_loads_with_its_formations(cube):
    assert cube.name == "cube-corner"
    assert len(cube) == cube.n_states == 252
    assert list(cube.state_numbers[:3]) == [1, 2, 3]
    assert len(cube.state_names) == 252 and all(cube.state_names)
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
    assert X.shape == (252, 12) and X.dtype == np.float64
    assert list(y) == list(cube.state_numbers)
    X2, y2 = ce.simulate_spatial(cube, 1, 4)
    assert np.array_equal(X, X2) and np.array_equal(y, y2)
    est = ce.SpatialAnalyticEstimator(cube)
    decision, candidates, config = est.estimate(X)
    assert candidates.shape == (252, 252) and config is None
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
    assert clf.score(X, y) > 1.0 / 252 * 5, "no better than chance"


def spatial_rows(cols) -> np.ndarray:
    """The (n, 12) sensed columns of a spatial sample CSV, parsed exactly."""
    return np.array(
        [[float(v) for v in cols[f]] for f in ce.SPATIAL_FIELDS], dtype=np.float64
    ).T.copy()


def write_samples(path, X, y) -> None:
    """A spatial sample CSV of ``(X, y)``, every value exactly (``repr``
    round-trips a float64 and the reader parses it exactly)."""
    lines = ["state," + ",".join(ce.SPATIAL_FIELDS)]
    lines += [f"{s}," + ",".join(repr(float(v)) for v in row) for s, row in zip(y, X)]
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="module")
def cube_cli(cube, contact_bin, tmp_path_factory):
    """Cube samples (train: 2 per formation, seed 11; test: 1 per
    formation, seed 12; `simulate_spatial`'s, which are `contact
    simulate`'s, bit for bit) as CSV files, and a modern 12-8-252 net that
    `contact train` trained on the first (seed 5). Every `contact` run
    derives the formations again (seconds), so the samples are drawn
    here."""
    d = tmp_path_factory.mktemp("cube")
    paths = {"train": d / "train.csv", "test": d / "test.csv", "model": d / "net.model"}
    for name, per_state, seed in (("train", 2, 11), ("test", 1, 12)):
        write_samples(paths[name], *ce.simulate_spatial(cube, per_state, seed))
    run(contact_bin, "train", "--task", CUBE, "--data", paths["train"], "--preset",
        "modern", "--hidden", 8, "--seed", 5, "--out", paths["model"])
    return paths


def test_training_here_writes_the_spatial_model_of_contact_train(cube, cube_cli):
    train = read_samples(cube_cli["train"])
    net = ce.SpatialNetEstimator.train(
        cube, spatial_rows(train), states(train), preset="modern", hidden=8, seed=5
    )
    assert net.to_bytes() == cube_cli["model"].read_bytes()
    assert (net.preset, net.hidden) == ("modern", 8)
    assert net.history["epochs"] >= net.history["best_epoch"] > 0
    assert repr(net) == (
        'SpatialNetEstimator(task="cube-corner", preset="modern", shape=12-8-252)'
    )


@pytest.mark.parametrize("method", ["analytic", "net", "hybrid"])
def test_the_three_spatial_estimators_answer_as_contact_estimate(
    cube, cube_cli, contact_bin, method
):
    args = ["estimate", "--task", CUBE, "--method", method, "--input", cube_cli["test"]]
    if method != "analytic":
        args += ["--model", cube_cli["model"]]
    cli = read_estimates(run(contact_bin, *args).stdout, cube)
    X = spatial_rows(read_samples(cube_cli["test"]))
    net = ce.SpatialNetEstimator.load(cube, cube_cli["model"])
    est = {
        "analytic": ce.SpatialAnalyticEstimator(cube),
        "net": net,
        "hybrid": ce.SpatialHybridEstimator(net),
    }[method]
    decision, candidates, config = est.estimate(X)
    assert X.shape == (252, 12) and config is None and not cli["config"].any()
    np.testing.assert_array_equal(decision, cli["decision"])
    np.testing.assert_array_equal(candidates, cli["candidates"])
    np.testing.assert_array_equal(est.predict(X), cli["decision"])
    np.testing.assert_array_equal(est.candidates(X), cli["candidates"])
    assert [est.predict_one(x) for x in X[:10]] == cli["decision"][:10].tolist()
    assert est.task.name == "cube-corner"


def test_analytic_net_and_hybrid_compare_line_by_line(cube, cube_cli, tmp_path):
    X, y = ce.simulate_spatial(cube, 1, 31)
    net = ce.SpatialNetEstimator.load(cube, cube_cli["model"])
    analytic, hybrid = ce.SpatialAnalyticEstimator(cube), ce.SpatialHybridEstimator(net)
    a_dec, a_sets, _ = analytic.estimate(X)
    h_dec, h_sets, _ = hybrid.estimate(X)
    n_dec = net.predict(X)
    scores = net.scores(X)
    assert scores.shape == (252, 252)
    np.testing.assert_allclose(scores.sum(axis=1), 1.0, rtol=1e-12)  # modern: softmax
    np.testing.assert_array_equal(cube.state_numbers[scores.argmax(axis=1)], n_dec)
    np.testing.assert_array_equal(h_sets, a_sets)  # the hybrid's sets are the analytical ones
    cols = {n: j for j, n in enumerate(cube.state_numbers)}
    assert all(a_sets[i, cols[s]] for i, s in enumerate(y)), "a formation excluded"
    for i in range(len(y)):
        kept = np.flatnonzero(a_sets[i])
        assert h_dec[i] in cube.state_numbers[kept], f"row {i}: outside the analytical set"
        # the net's best among the kept formations, the only one if single
        assert h_dec[i] == cube.state_numbers[kept[scores[i, kept].argmax()]]
        if a_dec[i] != ce.UNDECIDED:
            assert h_dec[i] == a_dec[i]
    # the hybrid errs no more than the net here: it only removes excluded answers
    assert np.mean(h_dec != y) <= np.mean(n_dec != y)
    path = tmp_path / "again.model"
    net.save(path)
    assert ce.SpatialNetEstimator.load(cube, path).to_bytes() == net.to_bytes()
    with pytest.raises(FileExistsError):
        net.save(path)


def test_a_planar_model_or_bad_rows_are_refused(cube, cube_cli, task, tmp_path):
    X, y, _ = ce.simulate(task, 5, 1)
    planar = ce.NetEstimator.train(task, X, y, preset="modern", seed=1)
    with pytest.raises(ValueError, match="task"):
        ce.SpatialNetEstimator.from_bytes(cube, planar.to_bytes())
    with pytest.raises(ValueError, match="task"):
        ce.NetEstimator.from_bytes(task, cube_cli["model"].read_bytes())
    net = ce.SpatialNetEstimator.load(cube, cube_cli["model"])
    for est in (net, ce.SpatialHybridEstimator(net)):
        with pytest.raises(ValueError, match="12 columns|columns"):
            est.predict(np.zeros((2, 6)))
        bad = np.zeros((3, 12))
        bad[1, 8] = np.nan
        with pytest.raises(ValueError, match="row 1"):
            est.predict(bad)
    Xs, ys = ce.simulate_spatial(cube, 1, 2)
    with pytest.raises(ValueError, match="formation number"):
        ce.SpatialNetEstimator.train(cube, Xs, np.where(ys == 3, 999, ys), seed=1)
