"""Tasks and simulation: the same states and the same samples as the CLI."""

from __future__ import annotations

import numpy as np
import pytest

import contact_estimation as ce
from conftest import BLOCK_CORNER, TASKS, read_samples, run, sensed, states


def test_the_block_corner_task_has_the_papers_nine_states(task):
    assert task.name == "block-corner"
    assert len(task) == task.n_states == 9
    assert task.state_numbers.tolist() == list(range(1, 10))
    assert task.state_numbers.dtype == np.int64
    assert task.state_names[:3] == ["A-floor", "A-floor+B-floor", "B-floor"]
    assert [s.number for s in task.states] == list(range(1, 10))
    s = task.states[1]
    assert (s.index, s.name, s.contacts, s.kind) == (
        1, "A-floor+B-floor", ["A-floor", "B-floor"], "C-edge",
    )
    assert task.state_index(2) == 1
    assert "A-floor" in task.contacts
    assert len(task.fingerprint) == 64


def test_contiguity_is_a_symmetric_bool_matrix_of_proper_subsets(task):
    c = task.contiguity
    assert c.dtype == np.bool_ and c.shape == (9, 9)
    assert (c == c.T).all() and not c.diagonal().any()
    contacts = [set(s.contacts) for s in task.states]
    for a in range(9):
        for b in range(9):
            assert c[a, b] == (contacts[a] < contacts[b] or contacts[b] < contacts[a])
    # the paper's states 1 (A-floor) and 2 (A-floor+B-floor) are contiguous
    assert c[task.state_index(1), task.state_index(2)]


def test_a_task_from_text_is_the_task_from_its_file(task):
    text = BLOCK_CORNER.read_text()
    again = ce.Task.from_toml(text, "block-corner.toml")
    assert again.fingerprint == task.fingerprint
    assert again.source == "block-corner.toml"
    assert ce.load_task(str(BLOCK_CORNER)).fingerprint == task.fingerprint


def test_a_bad_task_raises_value_error_naming_origin_and_key():
    text = BLOCK_CORNER.read_text().replace("[part]", "[part]\nbogus_key = 1", 1)
    with pytest.raises(ValueError, match=r"(?s)mine\.toml.*bogus_key"):
        ce.Task.from_toml(text, "mine.toml")
    with pytest.raises(ValueError, match=r"<string>"):
        ce.Task.from_toml("not = [valid")


def test_an_unreadable_task_file_raises_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        ce.Task.from_file(tmp_path / "missing.toml")
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b"name = \"\xe9\"\n")
    with pytest.raises(ValueError, match="UTF-8"):
        ce.Task.from_file(bad)


def test_an_unknown_state_number_raises_value_error(task):
    with pytest.raises(ValueError, match=r"not a state number.*1, 2, 3"):
        task.state_index(10)


@pytest.mark.parametrize("name", ["block-corner", "block-step"])
def test_simulate_gives_the_samples_of_contact_simulate(contact_bin, tmp_path, name):
    path = TASKS / f"{name}.toml"
    t = ce.Task.from_file(path)
    out = tmp_path / "s.csv"
    run(contact_bin, "simulate", "--task", path, "--per-state", 7, "--seed", 42,
        "--out", out, "--truth")
    cols = read_samples(out)
    X, y, truth = ce.simulate(t, 7, 42)
    assert X.shape == (len(cols["x"]), 6) and X.dtype == np.float64
    # bit for bit: the CSV holds the shortest text that parses back exactly
    np.testing.assert_array_equal(X, sensed(cols))
    np.testing.assert_array_equal(y, states(cols))
    pose = np.array([[float(v) for v in cols[c]] for c in ("true_x", "true_y", "true_phi")]).T
    wrench = np.array([[float(v) for v in cols[c]] for c in ("true_fx", "true_fy", "true_tau")]).T
    np.testing.assert_array_equal(truth.pose, pose)
    np.testing.assert_array_equal(truth.wrench, wrench)
    np.testing.assert_array_equal(truth.friction, [float(v) for v in cols["friction"]])
    assert truth.contacts == cols["contacts"]


def test_simulate_is_balanced_interleaved_and_seeded(task):
    a = ce.simulate(task, 5, 1)
    b = ce.simulate(task, 5, 1)
    np.testing.assert_array_equal(a.X, b.X)
    assert a.y.tolist() == list(range(1, 10)) * 5
    assert not np.array_equal(a.X, ce.simulate(task, 5, 2).X)
    # a big seed is a seed (u64, as the CLI's)
    assert ce.simulate(task, 1, 2**64 - 1).X.shape == (9, 6)


@pytest.mark.parametrize("per_state, seed", [(0, 1), (-3, 1), (1, -1), (1, 2**64)])
def test_simulate_refuses_bad_counts_and_seeds(task, per_state, seed):
    with pytest.raises(ValueError, match="out of range"):
        ce.simulate(task, per_state, seed)
