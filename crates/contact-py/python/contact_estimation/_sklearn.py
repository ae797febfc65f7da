"""``NetClassifier``: the project's net as a scikit-learn classifier."""

from __future__ import annotations

import numbers
from typing import Optional

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils import check_random_state
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from . import _native

_PRESETS = ("paper", "modern")
_MAX_HIDDEN = _native.MAX_HIDDEN


def _seed(random_state) -> int:
    """The net's 64-bit seed: an int is used as it is (as ``contact train
    --seed``); ``None`` or a ``RandomState`` draws one."""
    if isinstance(random_state, (numbers.Integral, np.integer)) and not isinstance(
        random_state, bool
    ):
        seed = int(random_state)
        if not 0 <= seed < 2**64:
            raise ValueError(f"random_state = {seed} is out of range: 0..2**64-1")
        return seed
    rs = check_random_state(random_state)
    return int(rs.randint(0, 2**63 - 1, dtype=np.int64))


class NetClassifier(ClassifierMixin, BaseEstimator):
    """The project's multilayer perceptron as a scikit-learn classifier.

    One hidden layer of ``hidden`` tanh neurons, inputs scaled to [-1, 1]
    over the training set, trained by ``contact-nn``'s task-free core (the
    net knows nothing of contacts, so any ``X`` and labels work):

    * ``preset="paper"``: linear outputs, sum of squared errors, MATLAB's
      ``traingdx`` (full batch, momentum, adaptive learning rate), 2000
      epochs, the paper's net. Its outputs are least-squares fits of
      one-hot targets, not probabilities: ``predict_proba`` gives their
      softmax, which ranks the classes as the outputs do (its largest is
      the prediction) but is not calibrated.
    * ``preset="modern"``: softmax outputs, cross-entropy, mini-batch Adam
      (batch 32, step 0.01, L2 1e-4), 400 epochs, or early stopping
      (patience 40) on a held-out ``validation_fraction`` keeping the best
      weights. Unlike ``NetEstimator.train``'s modern preset it has no
      contiguity cost, which needs a task's states.

    Parameters
    ----------
    preset : {"paper", "modern"}, default="modern"
    hidden : int, default=15
        Hidden (tanh) neurons, 1 to ``MAX_HIDDEN`` (100000).
    max_iter : int or None, default=None
        Epoch limit; ``None`` for the preset's (2000 paper, 400 modern).
    validation_fraction : float in (0, 1) or None, default=None
        Modern preset only: hold out this fraction of the training rows
        (a seeded random choice) to stop on. The paper preset trains to its
        limit on all rows (its policy: MATLAB's validation stop ends it
        early and poorly).
    random_state : int, RandomState or None, default=None
        An int is the net's seed as is (initial weights and batch order; a
        given seed gives the same net on any machine); ``None`` draws one.

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
    n_features_in_ : int
    feature_names_in_ : ndarray of str, only when ``X`` had column names
    n_iter_ : int
        Epochs run.
    net_ : NetCore
        The trained net.
    """

    def __init__(
        self,
        preset: str = "modern",
        hidden: int = 15,
        max_iter: Optional[int] = None,
        validation_fraction: Optional[float] = None,
        random_state=None,
    ):
        self.preset = preset
        self.hidden = hidden
        self.max_iter = max_iter
        self.validation_fraction = validation_fraction
        self.random_state = random_state

    def _check_params(self) -> None:
        if self.preset not in _PRESETS:
            raise ValueError(
                f"preset must be one of {_PRESETS}; got {self.preset!r}"
            )
        if (
            not isinstance(self.hidden, (numbers.Integral, np.integer))
            or isinstance(self.hidden, bool)
            or not 1 <= self.hidden <= _MAX_HIDDEN
        ):
            raise ValueError(
                f"hidden must be an integer in 1..{_MAX_HIDDEN}; got {self.hidden!r}"
            )
        if self.max_iter is not None and (
            not isinstance(self.max_iter, (numbers.Integral, np.integer))
            or isinstance(self.max_iter, bool)
            or self.max_iter < 1
        ):
            raise ValueError(
                f"max_iter must be None or an integer >= 1; got {self.max_iter!r}"
            )
        f = self.validation_fraction
        if f is not None and (
            not isinstance(f, numbers.Real) or isinstance(f, bool) or not 0.0 < f < 1.0
        ):
            raise ValueError(
                f"validation_fraction must be None or a number in (0, 1); got {f!r}"
            )

    def fit(self, X, y):
        """Train on ``X`` (``(n, n_features)``) and labels ``y`` (any
        labels; at least two classes). Returns ``self``."""
        self._check_params()
        X, y = validate_data(self, X, y, dtype=np.float64)
        check_classification_targets(y)
        classes, y_idx = np.unique(y, return_inverse=True)
        if classes.shape[0] < 2:
            raise ValueError(
                "NetClassifier needs samples of at least two classes; "
                f"got one class ({classes[0]!r})"
            )
        y_idx = y_idx.astype(np.int64, copy=False)
        seed = _seed(self.random_state)
        validation = None
        if self.validation_fraction is not None and self.preset == "modern":
            n = X.shape[0]
            n_val = int(round(self.validation_fraction * n))
            if n_val < 1 or n - n_val < 1:
                raise ValueError(
                    f"validation_fraction = {self.validation_fraction} of {n} "
                    "samples leaves no training or no validation sample"
                )
            order = np.random.default_rng(seed).permutation(n)
            val, train = order[:n_val], order[n_val:]
            validation = (X[val], y_idx[val])
            X, y_idx = X[train], y_idx[train]
        self.net_ = _native.NetCore.fit(
            X,
            y_idx,
            classes.shape[0],
            self.preset,
            int(self.hidden),
            seed,
            None if self.max_iter is None else int(self.max_iter),
            validation,
        )
        self.classes_ = classes
        self.n_iter_ = self.net_.epochs
        return self

    def predict(self, X):
        """The predicted label of each row of ``X``."""
        check_is_fitted(self)
        X = validate_data(self, X, reset=False, dtype=np.float64)
        return self.classes_[self.net_.predict_index(X)]

    def predict_proba(self, X):
        """Class probabilities, ``(n, n_classes)`` in the order of
        ``classes_`` (see the class docs for the paper preset)."""
        check_is_fitted(self)
        X = validate_data(self, X, reset=False, dtype=np.float64)
        return self.net_.proba(X)

    def predict_log_proba(self, X):
        """The logarithm of ``predict_proba``."""
        p = self.predict_proba(X)
        with np.errstate(divide="ignore"):
            return np.log(p)
