#!/usr/bin/env python3
"""scikit-learn's MLPClassifier on the same sample CSV files as `contact train`.

Usage: sklearn_mlp.py TRAIN.csv TEST.csv [--seed S] [--repeats N]
                        [--ours NAME=TEST_MISCLASS,FIT_S ...]

Columns: state,x,y,phi,fx,fy,tau (mm, rad, N, N mm); extra columns are
ignored. Inputs are scaled to [-1, 1] from the training set's ranges, as
contact-nn does. The net has the same topology as the paper's: 15 tanh
hidden neurons, one output per state. Two solvers: SGD with momentum 0.9 and
an adaptive learning rate (the closest to the paper's traingdx), and Adam.
Prints one line per solver: test misclassification, fit time (best of
--repeats), one-sample predict time (median of 2000 calls) and the time of
one predict call on the whole test set. Three solvers: SGD with momentum,
Adam, and L-BFGS (often the fastest on small sets).

With --ours (contact-nn's presets, measured by bench/peers/run.sh on the
same files), it ends with the verdict the project's speed issue asks for:
for each preset, the fastest scikit-learn solver whose test error is equal
or lower, and how many times slower its fit is.
"""

import argparse
import csv
import statistics
import sys
import time
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import MinMaxScaler

INPUTS = ["x", "y", "phi", "fx", "fy", "tau"]


def read(path):
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        missing = [c for c in ["state"] + INPUTS if c not in (rows.fieldnames or [])]
        if missing:
            sys.exit(f"{path}: missing columns {missing}")
        x, y = [], []
        for r in rows:
            x.append([float(r[c]) for c in INPUTS])
            y.append(int(r["state"]))
    return np.asarray(x), np.asarray(y)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("train")
    ap.add_argument("test")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ours", action="append", default=[],
                    help="NAME=TEST_MISCLASS,FIT_S of one of our presets")
    a = ap.parse_args()
    xtr, ytr = read(a.train)
    xte, yte = read(a.test)
    scaler = MinMaxScaler(feature_range=(-1, 1)).fit(xtr)
    xtr, xte = scaler.transform(xtr), scaler.transform(xte)
    solvers = {
        "sklearn-sgd": dict(solver="sgd", momentum=0.9, learning_rate="adaptive",
                            learning_rate_init=0.01, max_iter=2000),
        "sklearn-adam": dict(solver="adam", learning_rate_init=0.001, max_iter=2000),
        "sklearn-lbfgs": dict(solver="lbfgs", max_iter=2000),
    }
    peers = []
    warnings.simplefilter("ignore", ConvergenceWarning)
    for name, kw in solvers.items():
        fits = []
        for _ in range(a.repeats):
            clf = MLPClassifier(hidden_layer_sizes=(15,), activation="tanh",
                                random_state=a.seed, **kw)
            t0 = time.perf_counter()
            clf.fit(xtr, ytr)
            fits.append(time.perf_counter() - t0)
        mis = float(np.mean(clf.predict(xte) != yte))
        times = []
        for i in range(2000):
            row = xte[i % len(xte): i % len(xte) + 1]
            t0 = time.perf_counter()
            clf.predict(row)
            times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        clf.predict(xte)
        batch = time.perf_counter() - t0
        print(f"{name:<14} test_misclass {mis:.4f}  fit_s {min(fits):.4f}  epochs {clf.n_iter_:5d}  "
              f"predict_one_us {1e6 * statistics.median(times):.1f}  "
              f"predict_{len(xte)}_ms {1e3 * batch:.3f}")
        peers.append((name, mis, min(fits)))
    if a.ours:
        print()
        print("== verdict: each preset against the fastest scikit-learn solver at equal or lower test error")
    for spec in a.ours:
        name, _, vals = spec.partition("=")
        err, fit = (float(v) for v in vals.split(","))
        ok = [p for p in peers if p[1] <= err]
        if not ok:
            best = min(peers, key=lambda p: p[1])
            print(f"{name:<14} {100 * err:.2f}% in {fit:.4f} s: no scikit-learn solver reaches it "
                  f"(best {best[0]} {100 * best[1]:.2f}% in {best[2]:.4f} s, {best[2] / fit:.1f}x our time)")
            continue
        peer = min(ok, key=lambda p: p[2])
        ratio = peer[2] / fit
        print(f"{name:<14} {100 * err:.2f}% in {fit:.4f} s; {peer[0]} {100 * peer[1]:.2f}% in "
              f"{peer[2]:.4f} s: {ratio:.1f}x faster ({'meets' if ratio >= 10 else 'misses'} 10x)")


if __name__ == "__main__":
    main()
