#!/usr/bin/env python3
"""Fit the rational tanh of src/tanh.rs (needs numpy).

tanh(x) ~ x P(u) / Q(u), u = x^2, P and Q of degree 6, Q(0) = 1, on
0 <= x <= XMAX: Lawson-reweighted linear least squares on a Chebyshev basis
(an approximation of the minimax fit), then converted to monomials in u.
Prints the coefficients and the max abs error on a dense grid.

    python3 tools/fit_tanh.py [XMAX]   (src/tanh.rs uses XMAX = 13)
"""
import sys
import numpy as np

XMAX = float(sys.argv[1]) if len(sys.argv) > 1 else 13.0
UMAX = XMAX * XMAX
NP = NQ = 6


def fit(iters=60):
    x = XMAX * (1 - np.cos(np.linspace(0, np.pi / 2, 6000)))
    x = np.unique(np.concatenate([x, np.linspace(0, XMAX, 6000)]))
    t = x * x / UMAX
    f = np.tanh(x)
    w = np.ones_like(x)
    q = np.ones_like(x)
    tp = np.polynomial.chebyshev.chebvander(2 * t - 1, NP)
    tq = np.polynomial.chebyshev.chebvander(2 * t - 1, NQ)
    best = None
    for _ in range(iters):
        a_mat = np.hstack([x[:, None] * tp, -(f[:, None] * tq[:, 1:])])
        rhs = f * tq[:, 0]
        wt = (w / np.abs(q))[:, None]
        sol, *_ = np.linalg.lstsq(a_mat * wt, rhs * wt[:, 0], rcond=None)
        a = sol[: NP + 1]
        b = np.concatenate([[1.0], sol[NP + 1:]])
        p = tp @ a
        q = tq @ b
        err = x * p / q - f
        m = np.max(np.abs(err))
        if best is None or m < best[0]:
            best = (m, a.copy(), b.copy())
        w = w * (np.abs(err) / m + 1e-2)
        w /= w.max()
    _, a, b = best
    s_to_t = np.polynomial.Polynomial([-1, 2])
    pt = np.polynomial.Polynomial(np.polynomial.chebyshev.cheb2poly(a))(s_to_t)
    qt = np.polynomial.Polynomial(np.polynomial.chebyshev.cheb2poly(b))(s_to_t)
    q0 = qt.coef[0]
    pc = pt.coef / q0 / UMAX ** np.arange(len(pt.coef))
    qc = qt.coef / q0 / UMAX ** np.arange(len(qt.coef))
    return pc, qc


pc, qc = fit()
xs = np.linspace(0, XMAX, 3_000_001)
u = xs * xs
approx = xs * np.polyval(pc[::-1], u) / np.polyval(qc[::-1], u)
print(f"XMAX {XMAX}: max abs error {np.max(np.abs(approx - np.tanh(xs))):.3e} on [0, XMAX], "
      f"1 - tanh(XMAX) = {1 - np.tanh(XMAX):.1e}")
for k, c in enumerate(pc):
    print(f"const P{k}: f64 = {float(c)!r};")
for k, c in enumerate(qc[1:], start=1):
    print(f"const Q{k}: f64 = {float(c)!r};")
