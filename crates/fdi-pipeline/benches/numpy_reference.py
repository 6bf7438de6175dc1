"""A straightforward numpy/scipy implementation of the fdi pipeline, for timing comparisons.

It performs the computation `fdi diagnose --healthy H --current C` performs, with the same
settings: OKID (least squares on the explicit regressor), system Markov parameters by the
exact recursion, the reference realization by ERA of the averaged healthy Markov parameters,
ERA of every test at the reference's order, alignment T = Q1 pinv(Q2), modes paired with the
reference's by the Hungarian method, Ledoit-Wolf covariances with leave-one-out healthy
discordances, and the coefficients. The tests are read from CSV before the clock starts.

usage: python3 numpy_reference.py HEALTHY_DIR CURRENT_DIR ORDER OBSERVER_ORDER [REPEATS
       [ALPHA BETA STRIDE]]
(block (i, j) of the Hankel matrix is Y(1 + (i + j) STRIDE); 20 20 1 by default)
prints one line: "median_seconds <s> a_dis_chg <v> ... f_chg <v>"
"""

import glob
import math
import os
import statistics
import sys
import time

import numpy as np
import scipy.linalg as sla
from scipy.optimize import linear_sum_assignment


def read_dir(path):
    tests = []
    for name in sorted(glob.glob(os.path.join(path, "*.csv"))):
        data = np.loadtxt(name, delimiter=",", skiprows=1)
        with open(name) as f:
            header = f.readline().strip().split(",")
        u = data[:, [i for i, h in enumerate(header) if h.startswith("u")]]
        y = data[:, [i for i, h in enumerate(header) if h.startswith("y")]]
        dt = data[1, 0] - data[0, 0]
        tests.append((dt, u, y))
    return tests


def okid(u, y, p, count):
    n, r = u.shape
    m = y.shape[1]
    v = np.hstack([u, y])
    phi = np.hstack([u[p:]] + [v[p - i : n - i] for i in range(1, p + 1)])
    coef, *_ = np.linalg.lstsq(phi, y[p:], rcond=None)
    ybar = coef.T
    d = ybar[:, :r]
    w = r + m
    obs = [(ybar[:, r + i * w : r + i * w + r], ybar[:, r + i * w + r : r + (i + 1) * w]) for i in range(p)]
    markov = [d]
    for k in range(1, count):
        yk = obs[k - 1][0].copy() if k <= p else np.zeros((m, r))
        for i in range(1, min(k, p) + 1):
            yk = yk + obs[i - 1][1] @ markov[k - i]
        markov.append(yk)
    return np.array(markov)


def era(markov, alpha, beta, order, stride):
    m, r = markov.shape[1:]
    h0 = np.block([[markov[1 + (i + j) * stride] for j in range(beta)] for i in range(alpha)])
    h1 = np.block([[markov[2 + (i + j) * stride] for j in range(beta)] for i in range(alpha)])
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    u, s, vt = u[:, :order], s[:order], vt[:order]
    inv = np.diag(s ** -0.5)
    a = inv @ u.T @ h1 @ vt.T @ inv
    b = (np.diag(s ** 0.5) @ vt)[:, :r]
    c = (u @ np.diag(s ** 0.5))[:m]
    return a, b, c


def controllability(a, b, blocks, stride):
    step = np.linalg.matrix_power(a, stride)
    cols = [b]
    for _ in range(blocks - 1):
        cols.append(step @ cols[-1])
    return np.hstack(cols)


def modes(a, c, dt):
    lam, psi = np.linalg.eig(a)
    keep = lam.imag > 1e-12 * np.abs(lam)
    lam, psi = lam[keep], psi[:, keep]
    s = np.log(lam) / dt
    freq = np.abs(s.imag) / (2 * math.pi)
    shapes = c @ psi
    order = np.argsort(freq)
    return freq[order], shapes[:, order]


def mac(x, y):
    return abs(np.vdot(x, y)) ** 2 / (np.vdot(x, x).real * np.vdot(y, y).real)


def pair(ref_f, ref_shapes, f, shapes):
    cost = np.zeros((len(ref_f), len(f)))
    for i in range(len(ref_f)):
        for j in range(len(f)):
            cost[i, j] = abs(math.log(f[j] / ref_f[i])) / 0.1 + 1.0 - mac(ref_shapes[:, i], shapes[:, j])
    rows, cols = linear_sum_assignment(np.minimum(cost, 1e6))
    out = [None] * len(ref_f)
    for i, j in zip(rows, cols):
        if cost[i, j] <= 3.5:
            out[i] = f[j]
    return out


def ledoit_wolf(x):
    """Mean and Ledoit-Wolf covariance (1 - delta) S + delta diag(S) of the rows of x."""
    n, p = x.shape
    mean = x.mean(axis=0)
    xc = x - mean
    s = xc.T @ xc / (n - 1)
    z = xc / np.sqrt(np.diag(s))
    r = z.T @ z / n
    off = ~np.eye(p, dtype=bool)
    d2 = np.sum(r[off] ** 2)
    b2 = np.sum((np.einsum("ki,kj->kij", z, z) - r)[:, off] ** 2) / (n * n)
    delta = min(1.0, b2 / d2) if d2 > 0 else 0.0
    return mean, (1 - delta) * s + delta * np.diag(np.diag(s))


def slot_fit(x):
    """The slot's model, and each healthy row scored against a fit of the others alone."""
    n, _ = x.shape
    mean, sigma = ledoit_wolf(x)
    factor = sla.cho_factor(sigma, lower=True)
    healthy = []
    for k in range(n):
        others = np.delete(x, k, axis=0)
        var = others.var(axis=0, ddof=1)
        kept = (var > 1e-24 * var.max()) & (var > 0)
        m_k, sigma_k = ledoit_wolf(others[:, kept])
        u = x[k, kept] - m_k
        healthy.append(u @ sla.cho_solve(sla.cho_factor(sigma_k, lower=True), u))
    return mean, factor, np.array(healthy)


def discordance(model, x):
    mean, factor, _ = model
    u = x - mean
    return u @ sla.cho_solve(factor, u)


def run(healthy, current, order, p, alpha, beta, stride):
    count = (alpha + beta - 2) * stride + 3
    dt = healthy[0][0]
    hm = [okid(u, y, p, count) for _, u, y in healthy]
    cm = [okid(u, y, p, count) for _, u, y in current]
    a1, b1, c1 = era(np.mean(hm, axis=0), alpha, beta, order, stride)
    r = b1.shape[1]
    blocks = max(order, -(-2 * order // r))
    q1 = controllability(a1, b1, blocks, stride)
    q1_pinv = np.linalg.pinv(q1)
    ref_f, ref_shapes = modes(a1, c1, dt)

    def observe(markov):
        a2, b2, c2 = era(markov, alpha, beta, order, stride)
        q2 = controllability(a2, b2, blocks, stride)
        t = q1 @ np.linalg.pinv(q2)
        t_inv = np.linalg.inv(t)
        np.linalg.cond(t)
        a, b, c = t @ a2 @ t_inv, t @ b2, c2 @ t_inv
        c_norm = np.linalg.norm(c2 @ q2 @ q1_pinv @ q1)
        f, shapes = modes(a, c, dt)
        return a, b, c, pair(ref_f, ref_shapes, f, shapes), c_norm

    ho = [observe(mk) for mk in hm]
    co = [observe(mk) for mk in cm]
    groups = [
        lambda o: [o[0][i] for i in range(order)],
        lambda o: [o[1][:, j] for j in range(r)],
        lambda o: [o[2][i] for i in range(o[2].shape[0])],
    ]
    coeffs = {}
    for name, g in zip(["a_dis_chg", "b_dis_chg", "c_dis_chg"], groups):
        slots_h = [np.array(s) for s in zip(*[g(o) for o in ho])]
        slots_c = [np.array(s) for s in zip(*[g(o) for o in co])]
        total_h, total_c = 0.0, 0.0
        rows = []
        for sh, sc in zip(slots_h, slots_c):
            model = slot_fit(sh)
            total_h += model[2].mean()
            dc = np.array([discordance(model, x) for x in sc])
            total_c += dc.mean()
            rows.append(dc.mean())
        coeffs[name] = total_c / total_h
        if name == "c_dis_chg":
            srt = sorted(rows)
            coeffs["c_disrow_peak"] = srt[-1] / srt[-2]
    fh, fc = 0.0, 0.0
    for i in range(len(ref_f)):
        h = np.array([[o[3][i]] for o in ho if o[3][i] is not None])
        c = np.array([[o[3][i]] for o in co if o[3][i] is not None])
        if len(h) < 3 or len(c) < 2:
            continue
        model = slot_fit(h)
        fh += model[2].mean()
        fc += np.mean([discordance(model, x) for x in c])
    coeffs["f_chg"] = fc / fh if fh > 0 else 1.0
    coeffs["n_cc"] = np.mean([o[4] for o in co]) / np.mean([o[4] for o in ho])
    return coeffs


def main():
    healthy_dir, current_dir, order, p = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    repeats = int(sys.argv[5]) if len(sys.argv) > 5 else 5
    alpha, beta, stride = (int(x) for x in sys.argv[6:9]) if len(sys.argv) > 8 else (20, 20, 1)
    healthy, current = read_dir(healthy_dir), read_dir(current_dir)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        coeffs = run(healthy, current, order, p, alpha, beta, stride)
        times.append(time.perf_counter() - start)
    fields = " ".join(f"{k} {v:.6e}" for k, v in sorted(coeffs.items()))
    print(f"median_seconds {statistics.median(times):.6f} {fields}")


if __name__ == "__main__":
    main()
