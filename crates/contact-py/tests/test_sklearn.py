"""NetClassifier is a scikit-learn estimator: scikit-learn's own checks,
and the protocol on data that has nothing to do with contacts."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.datasets import load_iris
from sklearn.model_selection import GridSearchCV, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import parametrize_with_checks

import contact_estimation as ce


# Every check passes on both presets: no expected-failure tags. The only
# skips are scikit-learn's own: check_array_api_input runs only with
# SCIPY_ARRAY_API=1 and an array library (the net reads numpy float64; it
# does not claim array API support, the default tag).
@parametrize_with_checks(
    [
        ce.NetClassifier(preset="paper", random_state=0),
        ce.NetClassifier(preset="modern", random_state=0),
        ce.NetClassifier(preset="modern", validation_fraction=0.2, random_state=0),
    ]
)
def test_scikit_learn_checks(estimator, check):
    check(estimator)


@pytest.mark.parametrize("preset", ["paper", "modern"])
def test_it_learns_iris_with_string_labels(preset):
    X, y = load_iris(return_X_y=True)
    names = np.array(["setosa", "versicolor", "virginica"])[y]
    clf = ce.NetClassifier(preset=preset, random_state=1).fit(X, names)
    assert clf.classes_.tolist() == ["setosa", "versicolor", "virginica"]
    assert clf.score(X, names) > 0.95
    p = clf.predict_proba(X)
    np.testing.assert_allclose(p.sum(axis=1), 1.0, rtol=1e-12)
    np.testing.assert_array_equal(clf.classes_[p.argmax(axis=1)], clf.predict(X))
    assert clf.n_iter_ >= 1 and clf.n_features_in_ == 4


def test_a_seed_fixes_the_net_and_pickling_keeps_it_exactly():
    X, y = load_iris(return_X_y=True)
    a = ce.NetClassifier(random_state=3).fit(X, y)
    b = ce.NetClassifier(random_state=3).fit(X, y)
    np.testing.assert_array_equal(a.predict_proba(X), b.predict_proba(X))
    c = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(c.predict_proba(X), a.predict_proba(X))
    assert c.net_.epochs == a.net_.epochs


def test_it_works_in_pipelines_and_searches():
    X, y = load_iris(return_X_y=True)
    pipe = make_pipeline(StandardScaler(), ce.NetClassifier(hidden=8, random_state=0))
    assert cross_val_score(pipe, X, y, cv=3).mean() > 0.85
    search = GridSearchCV(ce.NetClassifier(random_state=0), {"hidden": [4, 8]}, cv=3).fit(X, y)
    assert search.best_params_["hidden"] in (4, 8)
    assert clone(search.best_estimator_).get_params()["hidden"] == search.best_params_["hidden"]


def test_early_stopping_holds_out_a_fraction():
    X, y = load_iris(return_X_y=True)
    clf = ce.NetClassifier(preset="modern", validation_fraction=0.25, random_state=0).fit(X, y)
    assert clf.net_.stop in ("validation", "epochs")
    assert clf.net_.best_epoch <= clf.n_iter_ <= 400


def test_on_contact_samples_it_is_the_paper_preset_of_contact_train(task):
    # the task-free paper preset is the task's paper preset: same bits
    X, y, _ = ce.simulate(task, 20, 5)
    clf = ce.NetClassifier(preset="paper", hidden=10, random_state=4).fit(X, y)
    net = ce.NetEstimator.train(task, X, y, preset="paper", hidden=10, seed=4)
    np.testing.assert_array_equal(clf.predict(X), net.predict(X))
    np.testing.assert_array_equal(clf.net_.outputs_of(X), net.scores(X))


@pytest.mark.parametrize(
    "params, message",
    [
        ({"preset": "fancy"}, "preset"),
        ({"hidden": 0}, "hidden"),
        ({"hidden": 2.5}, "hidden"),
        ({"max_iter": 0}, "max_iter"),
        ({"validation_fraction": 1.5}, "validation_fraction"),
        ({"random_state": -1}, "random_state"),
    ],
)
def test_bad_parameters_raise_value_error(params, message):
    X, y = load_iris(return_X_y=True)
    with pytest.raises(ValueError, match=message):
        ce.NetClassifier(**params).fit(X, y)


def test_nan_input_raises_value_error():
    X, y = load_iris(return_X_y=True)
    clf = ce.NetClassifier(random_state=0).fit(X, y)
    X = X.copy()
    X[2, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        clf.predict(X)
    with pytest.raises(ValueError, match="NaN"):
        ce.NetClassifier().fit(X, y)
    # the native core refuses it too, naming row and column
    with pytest.raises(ValueError, match=r"row 2, column 1 is not finite"):
        clf.net_.predict_index(X)
