"""Engine motions, the analytical method with a motions file's engine
bounds, and the filter: the values of `contact motions`, `contact estimate
--motions` and `contact track`, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import contact_estimation as ce
from conftest import BLOCK_CORNER, ROOT, read_estimates, read_samples, run, sensed

MOTIONS = ROOT / "data" / "motions" / "block-corner.toml"
PEG_MOTIONS = ROOT / "data" / "motions" / "peg-in-hole.toml"
COMMANDS = ["cmd_vx", "cmd_vy", "cmd_w", "cmd_fx", "cmd_fy", "cmd_tau"]


def floats(cols, names) -> np.ndarray:
    """Columns as an (n, k) float64 array, parsed exactly."""
    return np.array([[float(v) for v in cols[c]] for c in names], dtype=np.float64).T.copy()


def same_bits(a, b):
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    assert a.shape == b.shape
    np.testing.assert_array_equal(a.view(np.uint64), b.view(np.uint64))


@pytest.fixture(scope="module")
def traj(contact_bin, tmp_path_factory):
    """Three block-corner motions (seed 5) written by `contact motions`."""
    p = tmp_path_factory.mktemp("engine") / "traj.csv"
    run(contact_bin, "motions", "--task", BLOCK_CORNER, "--motions", MOTIONS,
        "--count", 3, "--seed", 5, "--out", p)
    return p


@pytest.fixture(scope="module")
def modern(traj, contact_bin):
    """A modern net trained by `contact train` on the trajectory's labelled
    steps."""
    model = traj.parent / "modern.model"
    run(contact_bin, "train", "--task", BLOCK_CORNER, "--data", traj, "--test", traj,
        "--preset", "modern", "--skip-unlabelled", "--seed", 3, "--out", model)
    return model


def test_motions_are_those_of_contact_motions(task, traj):
    cols = read_samples(traj)
    m = ce.motions(task, MOTIONS, 3, 5)
    np.testing.assert_array_equal(m.episode, [int(v) for v in cols["episode"]])
    same_bits(m.t, floats(cols, ["t"])[:, 0])
    same_bits(m.X, sensed(cols))
    np.testing.assert_array_equal(m.y, [int(v) if v else -1 for v in cols["state"]])
    same_bits(m.commands, floats(cols, COMMANDS))
    assert m.strategy.tolist() == cols["strategy"]
    assert m.mark.tolist() == cols["mark"]
    same_bits(m.truth.pose, floats(cols, ["true_x", "true_y", "true_phi"]))
    same_bits(m.truth.wrench, floats(cols, ["true_fx", "true_fy", "true_tau"]))
    same_bits(m.truth.friction, floats(cols, ["friction"])[:, 0])
    assert m.truth.contacts == cols["contacts"]
    same_bits(m.truth.penetration, floats(cols, ["penetration"])[:, 0])
    assert (m.y == -1).any() and (m.mark == "contact").any()


def test_a_motions_file_for_another_task_is_refused(task):
    with pytest.raises(ValueError, match="`task`"):
        ce.motions(task, PEG_MOTIONS, 1, 1)
    with pytest.raises(ValueError, match="`task`"):
        ce.AnalyticEstimator(task, motions_file=PEG_MOTIONS)
    with pytest.raises(ValueError, match="count = 0"):
        ce.motions(task, MOTIONS, 0, 1)


def test_the_engine_bounds_are_those_of_contact_estimate(task, traj, modern, contact_bin):
    X = sensed(read_samples(traj))
    net = ce.NetEstimator.load(task, modern)
    bare = ce.AnalyticEstimator(task)
    for method, est in (
        ("analytic", ce.AnalyticEstimator(task, motions_file=MOTIONS)),
        ("hybrid", ce.HybridEstimator(net, motions_file=MOTIONS)),
    ):
        args = ["estimate", "--task", BLOCK_CORNER, "--method", method, "--input", traj,
                "--motions", MOTIONS]
        if method == "hybrid":
            args += ["--model", modern]
        cli = read_estimates(run(contact_bin, *args).stdout, task)
        decision, candidates, config = est.estimate(X)
        np.testing.assert_array_equal(decision, cli["decision"])
        np.testing.assert_array_equal(candidates, cli["candidates"])
        np.testing.assert_array_equal(config, cli["config"])
    # the bounds widen the sets: the answers are not the bare task's
    assert (candidates.sum(axis=1) >= bare.candidates(X).sum(axis=1)).all()
    assert (candidates != bare.candidates(X)).any()
    assert "engine bounds" in repr(ce.AnalyticEstimator(task, motions_file=MOTIONS))


def read_track(text: str, task):
    import csv

    rows = list(csv.reader(text.splitlines()))
    header, body = rows[0], rows[1:]
    assert header[:3] == ["row", "episode", "state"] and header[-1] == "error"
    assert all(r[-1] == "" for r in body)
    k = task.n_states
    decision = np.array([int(r[2]) if r[2] else ce.UNDECIDED for r in body], dtype=np.int64)
    post = np.array([[float(v) for v in r[3 : 3 + k]] for r in body], dtype=np.float64)
    return decision, post


@pytest.mark.parametrize(
    "flags, kwargs",
    [
        (["--learn", "{traj}"], {"learn": ["{traj}"]}),
        (["--dwell-ms", "50", "--calibrate", "{traj}", "--motions", str(MOTIONS)],
         {"dwell_ms": 50.0, "calibrate": "{traj}", "motions_file": MOTIONS}),
        (["--temperature", "2", "--no-mask"], {"temperature": 2.0, "mask": False}),
    ],
    ids=["learned", "calibrated-bounded", "no-mask"],
)
def test_the_filter_is_that_of_contact_track(task, traj, modern, contact_bin, flags, kwargs):
    flags = [f.replace("{traj}", str(traj)) for f in flags]
    kwargs = {
        k: ([str(traj)] if v == ["{traj}"] else traj if v == "{traj}" else v)
        for k, v in kwargs.items()
    }
    out = run(contact_bin, "track", "--task", BLOCK_CORNER, "--model", modern,
              "--input", traj, *flags).stdout
    want_d, want_p = read_track(out, task)
    cols = read_samples(traj)
    X, commands = sensed(cols), floats(cols, COMMANDS)
    episodes = np.array([int(v) for v in cols["episode"]])
    f = ce.Filter(ce.NetEstimator.load(task, modern), **kwargs)
    d, p = f.batch(X, commands, episodes)
    np.testing.assert_array_equal(d, want_d)
    same_bits(p, want_p)
    # again, after the batch: it starts afresh
    d2, _ = f.batch(X, commands, episodes)
    np.testing.assert_array_equal(d2, want_d)
    # step by step over the first motion's first steps, then a reset
    f.reset()
    for i in range(40):
        di, pi = f.step(X[i], commands[i])
        assert di == want_d[i]
        same_bits(pi, want_p[i])
    np.testing.assert_array_equal(f.state_numbers, task.state_numbers)


def test_bad_filters_and_steps_are_refused(task, traj, modern, cli_sets, contact_bin, tmp_path):
    net = ce.NetEstimator.load(task, modern)
    with pytest.raises(ValueError, match="dwell_ms = 0"):
        ce.Filter(net, dwell_ms=0.0)
    with pytest.raises(ValueError, match="temperature = -1"):
        ce.Filter(net, temperature=-1.0)
    with pytest.raises(ValueError, match="`task`"):
        ce.Filter(net, motions_file=PEG_MOTIONS)
    with pytest.raises(FileNotFoundError):
        ce.Filter(net, learn=[tmp_path / "missing.csv"])
    paper = tmp_path / "paper.model"
    run(contact_bin, "train", "--task", BLOCK_CORNER, "--data", cli_sets["train"],
        "--preset", "paper", "--seed", 1, "--out", paper)
    with pytest.raises(ValueError, match="modern preset"):
        ce.Filter(ce.NetEstimator.load(task, paper))
    f = ce.Filter(net)
    X = sensed(read_samples(traj))[:10].copy()
    X[4, 1] = np.nan
    with pytest.raises(ValueError, match="X row 4"):
        f.batch(X)
    with pytest.raises(ValueError, match="10 rows of X but 3 of episodes"):
        f.batch(X[:10], episodes=[0, 0, 1])
    with pytest.raises(ValueError, match="commands row 0"):
        f.batch(X[:2], commands=np.full((2, 6), np.inf))
    d, p = f.step(X[0])
    assert p.shape == (task.n_states,) and abs(p.sum() - 1.0) < 1e-12
    with pytest.raises(ValueError, match="a command is 6 numbers"):
        f.step(X[0], [1.0, 2.0])
