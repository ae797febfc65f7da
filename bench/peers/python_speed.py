#!/usr/bin/env python3
"""contact_estimation against scikit-learn's MLPClassifier, side by side, in one process.

Usage: python_speed.py [--seed S] [--repeats N] [--big PER_STATE]
(bench/peers/python.sh makes the environment and runs it.)

On the same arrays of data/tasks/block-corner.toml, simulated here with
contact_estimation.simulate (the samples of `contact simulate`):
training 112 per state (1008), validation 28 per state, test 30 per state,
and a big set of --big per state (111,112: 1,000,008 samples).

* predict on the big set: the net (NetEstimator, modern preset), the
  analytical estimator, the hybrid, NetClassifier (through scikit-learn's
  input validation), against MLPClassifier.predict (on inputs already
  scaled to [-1, 1], which favours it: its scaling is not timed);
* fit: the modern preset (NetEstimator.train with the validation set, as
  `contact train --preset modern --validation`; NetClassifier without
  one, 400 epochs) against MLPClassifier(solver="adam") as
  bench/peers/sklearn_mlp.py configures it (15 tanh hidden, step 0.001, up
  to 2000 epochs, its own stopping on the training loss), with each one's
  misclassification on the test set and on the big set;
* one-sample predict: the time of one call (median of 20,000) and, for the
  net and the analytical estimator, the time per sample inside a batch; the
  difference is the per-call overhead.

Every time is the best (fit, batch) or the median (one sample) of wall
times on this machine; both sides use every core they want (rayon's
threads here, BLAS's threads in scikit-learn).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import time
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import MinMaxScaler

import contact_estimation as ce

ROOT = pathlib.Path(__file__).resolve().parents[2]


def best(f, repeats):
    """The smallest wall time of `repeats` calls of f, and f's last result."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def one_call(f, arg, calls=20_000):
    """Median wall time of one call f(arg), seconds."""
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        f(arg)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--big", type=int, default=111_112, help="samples per state of the big set")
    a = ap.parse_args()
    warnings.simplefilter("ignore", ConvergenceWarning)

    task = ce.Task.from_file(ROOT / "data/tasks/block-corner.toml")
    tr = ce.simulate(task, 112, a.seed)
    va = ce.simulate(task, 28, a.seed + 1000)
    te = ce.simulate(task, 30, a.seed + 2000)
    t_sim, big = best(lambda: ce.simulate(task, a.big, a.seed + 3000), 1)
    n_big = len(big.y)
    print(f"task block-corner, seed {a.seed}: train {len(tr.y)}, validation {len(va.y)}, "
          f"test {len(te.y)}, big {n_big} samples (simulated in {t_sim:.2f} s)")
    print(f"machine: {os.cpu_count()} cores, load {' '.join(open('/proc/loadavg').read().split()[:3])}; "
          f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}")

    def misclass(pred, y):
        return float(np.mean(pred != y))

    # ---- fit
    print("\n== fit (best of %d), misclassification on test / big set" % a.repeats)
    fit_net, net = best(lambda: ce.NetEstimator.train(
        task, tr.X, tr.y, preset="modern", seed=a.seed, validation=(va.X, va.y)), a.repeats)
    fit_clf, clf = best(lambda: ce.NetClassifier(preset="modern", random_state=a.seed).fit(tr.X, tr.y),
                        a.repeats)
    scaler = MinMaxScaler(feature_range=(-1, 1)).fit(tr.X)
    xtr, xte, xbig = scaler.transform(tr.X), scaler.transform(te.X), scaler.transform(big.X)
    fit_sk, sk = best(lambda: MLPClassifier(
        hidden_layer_sizes=(15,), activation="tanh", solver="adam", learning_rate_init=0.001,
        max_iter=2000, random_state=a.seed).fit(xtr, tr.y), a.repeats)
    rows = [
        ("NetEstimator.train modern +val", fit_net, net.history["epochs"],
         misclass(net.predict(te.X), te.y), misclass(net.predict(big.X), big.y)),
        ("NetClassifier(modern)", fit_clf, clf.n_iter_,
         misclass(clf.predict(te.X), te.y), misclass(clf.predict(big.X), big.y)),
        ("MLPClassifier(adam)", fit_sk, sk.n_iter_,
         misclass(sk.predict(xte), te.y), misclass(sk.predict(xbig), big.y)),
    ]
    for name, t, ep, e_te, e_big in rows:
        print(f"{name:<32} fit {1e3 * t:8.1f} ms  epochs {ep:5d}  test {100 * e_te:5.2f}%  "
              f"big {100 * e_big:5.2f}%  ({fit_sk / t:5.1f}x sklearn)")

    # ---- predict on the big set
    analytic = ce.AnalyticEstimator(task)
    hybrid = ce.HybridEstimator(net)
    print(f"\n== predict on {n_big} samples (best of {a.repeats})")
    t_sk, _ = best(lambda: sk.predict(xbig), a.repeats)
    for name, f in (
        ("NetEstimator.predict", lambda: net.predict(big.X)),
        ("AnalyticEstimator.predict", lambda: analytic.predict(big.X)),
        ("HybridEstimator.predict", lambda: hybrid.predict(big.X)),
        ("NetClassifier.predict", lambda: clf.predict(big.X)),
    ):
        t, _ = best(f, a.repeats)
        print(f"{name:<32} {1e3 * t:8.1f} ms  {1e9 * t / n_big:7.1f} ns/sample  "
              f"({t_sk / t:5.1f}x sklearn)")
    print(f"{'MLPClassifier.predict (scaled)':<32} {1e3 * t_sk:8.1f} ms  {1e9 * t_sk / n_big:7.1f} ns/sample")

    # ---- one sample
    print("\n== one-sample predict (median of 20,000 calls)")
    s_tuple = tuple(float(v) for v in te.X[0])
    s_row = te.X[:1]
    in_batch = {}
    for name, est in (("net", net), ("analytic", analytic)):
        t, _ = best(lambda: est.predict(te.X), 50)
        in_batch[name] = t / len(te.y)
    for name, f, arg, base in (
        ("NetEstimator.predict_one(tuple)", net.predict_one, s_tuple, "net"),
        ("NetEstimator.predict(X[:1])", net.predict, s_row, "net"),
        ("AnalyticEstimator.predict_one", analytic.predict_one, s_tuple, "analytic"),
        ("AnalyticEstimator.predict(X[:1])", analytic.predict, s_row, "analytic"),
        ("NetClassifier.predict(X[:1])", clf.predict, s_row, None),
        ("MLPClassifier.predict(X[:1])", sk.predict, xte[:1], None),
    ):
        t = one_call(f, arg)
        extra = ""
        if base:
            extra = (f"  (in a batch {1e9 * in_batch[base]:6.0f} ns/sample: "
                     f"overhead {1e6 * (t - in_batch[base]):5.2f} us)")
        print(f"{name:<34} {1e6 * t:8.2f} us{extra}")


if __name__ == "__main__":
    main()
