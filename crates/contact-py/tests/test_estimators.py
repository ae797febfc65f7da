"""The three estimators: the answers of `contact estimate`, arrays of any
layout, bad input."""

from __future__ import annotations

import numpy as np
import pytest

import contact_estimation as ce
from conftest import BLOCK_CORNER, read_estimates, read_samples, run, sensed, states


@pytest.fixture(scope="module")
def trained(task, cli_sets, contact_bin, tmp_path_factory):
    """A modern net trained by `contact train` and its model file."""
    model = tmp_path_factory.mktemp("model") / "modern.model"
    run(contact_bin, "train", "--task", BLOCK_CORNER, "--data", cli_sets["train"],
        "--test", cli_sets["test"], "--validation", cli_sets["val"],
        "--preset", "modern", "--seed", 5, "--out", model)
    return model


def estimators(task, model):
    net = ce.NetEstimator.load(task, model)
    return {
        "analytic": ce.AnalyticEstimator(task),
        "net": net,
        "hybrid": ce.HybridEstimator(net),
    }


@pytest.mark.parametrize("method", ["analytic", "net", "hybrid"])
def test_the_answers_are_those_of_contact_estimate(task, cli_sets, contact_bin, trained, method):
    args = ["estimate", "--task", BLOCK_CORNER, "--method", method, "--input", cli_sets["test"]]
    if method != "analytic":
        args += ["--model", trained]
    cli = read_estimates(run(contact_bin, *args).stdout, task)
    X = sensed(read_samples(cli_sets["test"]))
    est = estimators(task, trained)[method]
    decision, candidates, config = est.estimate(X)
    np.testing.assert_array_equal(decision, cli["decision"])
    np.testing.assert_array_equal(candidates, cli["candidates"])
    if method == "net":
        assert config is None
    else:
        np.testing.assert_array_equal(config, cli["config"])
        np.testing.assert_array_equal(est.config_candidates(X), cli["config"])
    np.testing.assert_array_equal(est.predict(X), cli["decision"])
    np.testing.assert_array_equal(est.candidates(X), cli["candidates"])
    assert [est.predict_one(x) for x in X[:20]] == cli["decision"][:20].tolist()


def test_the_analytical_estimator_never_excludes_the_true_state(task):
    X, y, _ = ce.simulate(task, 200, 99)
    cand = ce.AnalyticEstimator(task).candidates(X)
    truth = np.array([task.state_index(s) for s in y])
    assert cand[np.arange(len(y)), truth].all()


def test_undecided_is_minus_one_and_only_where_the_set_is_not_single(task):
    X, _, _ = ce.simulate(task, 50, 3)
    d, c, _ = ce.AnalyticEstimator(task).estimate(X)
    assert ce.UNDECIDED == -1
    single = c.sum(axis=1) == 1
    assert (d[~single] == ce.UNDECIDED).all()
    assert (d[single] == task.state_numbers[c[single].argmax(axis=1)]).all()
    assert (~single).any(), "some samples leave several candidates"


def test_any_layout_gives_the_same_answers(task, trained):
    X, _, _ = ce.simulate(task, 30, 4)
    for est in estimators(task, trained).values():
        want = est.predict(X)
        np.testing.assert_array_equal(est.predict(np.asfortranarray(X)), want)
        wide = np.zeros((X.shape[0] * 2, 12))
        wide[::2, ::2] = X
        np.testing.assert_array_equal(est.predict(wide[::2, ::2]), want)
        np.testing.assert_array_equal(est.predict(X.astype(np.float32).astype(np.float64)),
                                      est.predict(X.astype(np.float32)))
        np.testing.assert_array_equal(est.predict(X.tolist()), want)
        ro = X.copy()
        ro.flags.writeable = False
        np.testing.assert_array_equal(est.predict(ro), want)
        assert est.predict(np.zeros((0, 6))).shape == (0,)


def test_large_batches_run_in_parallel_with_the_same_answers(task, trained):
    X, _, _ = ce.simulate(task, 1000, 8)  # 9000 rows: past the parallel threshold
    for name, est in estimators(task, trained).items():
        whole = est.predict(X)
        parts = np.concatenate([est.predict(X[i : i + 500]) for i in range(0, len(X), 500)])
        np.testing.assert_array_equal(whole, parts, err_msg=name)
        d, c, _ = est.estimate(X)
        np.testing.assert_array_equal(d, whole, err_msg=name)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_value_raises_value_error_naming_row_and_field(task, trained, bad):
    X, _, _ = ce.simulate(task, 2, 1)
    X[5, 2] = bad
    for est in estimators(task, trained).values():
        with pytest.raises(ValueError, match=r"X row 5: sensed value `phi` is not finite"):
            est.predict(X)
        with pytest.raises(ValueError, match="`phi` is not finite"):
            est.predict_one(X[5])
        for f in ("estimate", "candidates"):
            with pytest.raises(ValueError, match="row 5"):
                getattr(est, f)(X)
    with pytest.raises(ValueError, match="row 5"):
        ce.NetEstimator.load(task, trained).scores(X)


def test_bad_shapes_raise_value_error(task):
    an = ce.AnalyticEstimator(task)
    with pytest.raises(ValueError, match="has 5 columns"):
        an.predict(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="2-D"):
        an.predict(np.zeros(6))
    with pytest.raises(ValueError, match="6 numbers"):
        an.predict_one([1.0, 2.0])
    with pytest.raises(ValueError):
        an.predict([["a"] * 6])


def test_net_scores_are_probabilities_for_the_modern_preset(task, trained):
    net = ce.NetEstimator.load(task, trained)
    X, _, _ = ce.simulate(task, 5, 2)
    s = net.scores(X)
    assert s.shape == (45, 9)
    np.testing.assert_allclose(s.sum(axis=1), 1.0, rtol=1e-12)
    np.testing.assert_array_equal(task.state_numbers[s.argmax(axis=1)], net.predict(X))
    assert net.preset == "modern" and net.hidden == 15 and net.history is None


def test_the_hybrid_never_answers_outside_the_analytical_set(task, trained):
    X, _, _ = ce.simulate(task, 100, 6)
    h = ce.HybridEstimator(ce.NetEstimator.load(task, trained))
    d, c, _ = h.estimate(X)
    np.testing.assert_array_equal(c, ce.AnalyticEstimator(task).candidates(X))
    decided = d != ce.UNDECIDED
    cols = np.array([task.state_index(s) for s in d[decided]])
    assert c[decided][np.arange(decided.sum()), cols].all()
    assert (decided == c.any(axis=1)).all()
