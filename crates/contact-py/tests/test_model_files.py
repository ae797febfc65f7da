"""Model files: the same bytes as `contact train`, read by either side."""

from __future__ import annotations

import numpy as np
import pytest

import contact_estimation as ce
from conftest import BLOCK_CORNER, TASKS, read_estimates, read_samples, run, sensed, states


@pytest.mark.parametrize("preset, validation", [("paper", False), ("modern", True), ("modern", False)])
def test_training_here_writes_the_model_of_contact_train(
    task, cli_sets, contact_bin, tmp_path, preset, validation
):
    cli_model = tmp_path / "cli.model"
    args = ["train", "--task", BLOCK_CORNER, "--data", cli_sets["train"], "--test",
            cli_sets["test"], "--preset", preset, "--hidden", 12, "--seed", 7,
            "--out", cli_model]
    if validation:
        args += ["--validation", cli_sets["val"]]
    run(contact_bin, *args)
    train = read_samples(cli_sets["train"])
    val = read_samples(cli_sets["val"])
    net = ce.NetEstimator.train(
        task, sensed(train), states(train), preset=preset, hidden=12, seed=7,
        validation=(sensed(val), states(val)) if validation else None,
    )
    assert net.to_bytes() == cli_model.read_bytes()
    h = net.history
    assert h["epochs"] >= h["best_epoch"] > 0
    assert len(h["train_misclass"]) == h["epochs"] + 1
    assert (h["validation_error"] is not None) == validation


def test_a_model_saved_here_is_read_by_contact_estimate(task, cli_sets, contact_bin, tmp_path):
    X, y, _ = ce.simulate(task, 40, 21)
    net = ce.NetEstimator.train(task, X, y, preset="modern", seed=2)
    path = tmp_path / "py.model"
    net.save(path)
    out = run(contact_bin, "estimate", "--task", BLOCK_CORNER, "--method", "net",
              "--model", path, "--input", cli_sets["test"]).stdout
    cli = read_estimates(out, task)
    np.testing.assert_array_equal(net.predict(sensed(read_samples(cli_sets["test"]))), cli["decision"])
    again = ce.NetEstimator.load(task, path)
    assert again.to_bytes() == net.to_bytes()
    assert ce.NetEstimator.from_bytes(task, path.read_bytes()).to_bytes() == net.to_bytes()


def test_save_never_replaces_a_file_unasked(task, tmp_path):
    X, y, _ = ce.simulate(task, 10, 1)
    net = ce.NetEstimator.train(task, X, y, preset="modern", seed=1)
    path = tmp_path / "m.model"
    path.write_bytes(b"keep me")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        net.save(path)
    assert path.read_bytes() == b"keep me"
    net.save(path, overwrite=True)
    assert path.read_bytes() == net.to_bytes()
    assert [p.name for p in tmp_path.iterdir()] == ["m.model"], "no temporary file left"
    with pytest.raises(OSError):
        net.save(tmp_path / "no" / "such" / "folder.model")


def test_a_model_of_another_task_is_refused_with_the_clis_message(task, tmp_path):
    X, y, _ = ce.simulate(task, 10, 1)
    net = ce.NetEstimator.train(task, X, y, preset="modern", seed=1)
    path = tmp_path / "m.model"
    net.save(path)
    big = ce.Task.from_file(TASKS / "big-block.toml")
    with pytest.raises(ValueError, match=r"m\.model: the model was trained for task `block-corner`"):
        ce.NetEstimator.load(big, path)


def test_damaged_and_missing_model_files_raise(task, tmp_path):
    X, y, _ = ce.simulate(task, 10, 1)
    data = bytearray(ce.NetEstimator.train(task, X, y, preset="modern", seed=1).to_bytes())
    data[40] ^= 1
    with pytest.raises(ValueError, match="model file"):
        ce.NetEstimator.from_bytes(task, bytes(data))
    with pytest.raises(ValueError):
        ce.NetEstimator.from_bytes(task, b"state,x,y\n")
    with pytest.raises(FileNotFoundError):
        ce.NetEstimator.load(task, tmp_path / "missing.model")


def test_training_refuses_bad_input(task):
    X, y, _ = ce.simulate(task, 5, 1)
    with pytest.raises(ValueError, match=r"training y\[0\] is 42, which is not a state number"):
        ce.NetEstimator.train(task, X, np.full(len(y), 42))
    with pytest.raises(ValueError, match="rows of X but"):
        ce.NetEstimator.train(task, X, y[:-1])
    with pytest.raises(ValueError, match="integers"):
        ce.NetEstimator.train(task, X, y.astype(float))
    with pytest.raises(ValueError, match="unknown"):
        ce.NetEstimator.train(task, X, y, preset="fancy")
    with pytest.raises(ValueError, match="hidden = 0"):
        ce.NetEstimator.train(task, X, y, hidden=0)
    with pytest.raises(ValueError, match="no training rows"):
        ce.NetEstimator.train(task, np.zeros((0, 6)), [])
    bad = X.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"sample 3: sensed value `fy` is not finite"):
        ce.NetEstimator.train(task, bad, y)
