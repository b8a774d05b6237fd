#!/usr/bin/env python3
"""Optional: bsolid's tensor fit and evaluation against Python peers on the same grids, same machine,
same run. Needs `pip install scipy splipy` and a build with -DBSOLID_BUILD_BENCH=ON.

    python3 bench/peers.py build/bench/bsolid_bench [--sizes 16,32,64,128] [--skip-scipy-above 64]

Fits the 3-vector field of bench/bench_common.hpp (a wavy elliptic tube, degree 2, v closed where the
peer supports it) and evaluates 1e6 random points; prints a markdown table of times and ratios.
"""
import argparse
import json
import subprocess
import sys
import time

import numpy as np


def tube_samples(n):
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    u, t, w = (i + 1.0) / n, 2 * np.pi * j / n, k / (n - 1)
    return np.stack([u * (3 + np.sin(5 * w)) * np.cos(t), u * 2 * np.sin(t), 10 * w + 0.2 * np.cos(3 * t)], -1)


def best_of(f, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def splipy_fit(x, n):
    from splipy import BSplineBasis
    from splipy import volume_factory as vf
    p = 3  # splipy counts order = degree + 1
    open_basis = BSplineBasis(p, [0] * p + list(np.linspace(0, 1, n - p + 2)[1:-1]) + [1] * p)
    per = BSplineBasis(p, list(np.arange(-p + 1, n + p) / n), periodic=p - 2)
    bases = [open_basis, per, open_basis]
    params = [b.greville() for b in bases]
    return vf.interpolate(x.reshape(-1, 3, order="F"), bases, params)


def scipy_fit(x, n):
    from scipy.interpolate._ndbspline import make_ndbspl
    g = np.linspace(0, 1, n)
    return make_ndbspl((g, g, g), x, k=2)


def bench_json(binary, filt):
    r = subprocess.run([binary, f"--benchmark_filter={filt}", "--benchmark_format=json"],
                       capture_output=True, text=True, check=True)
    return {b["name"]: b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
            for b in json.loads(r.stdout)["benchmarks"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench")
    ap.add_argument("--sizes", default="16,32,64,128")
    ap.add_argument("--skip-scipy-above", type=int, default=64)
    a = ap.parse_args()
    sizes = [int(s) for s in a.sizes.split(",")]
    ours = bench_json(a.bench, "BM_FitTensor/(" + "|".join(map(str, sizes)) + ")/|BM_EvaluatePoints(SSE2)?/")
    print("| N^3 | bsolid TensorFit | splipy interpolate | ratio | scipy make_ndbspl | ratio |")
    print("|---|---|---|---|---|---|")
    for n in sizes:
        x = tube_samples(n)
        t_ours = ours[f"BM_FitTensor/{n}/real_time"]
        t_spl, _ = best_of(lambda: splipy_fit(x, n), 3 if n <= 64 else 1)
        if n <= a.skip_scipy_above:
            t_sci, _ = best_of(lambda: scipy_fit(x, n), 1)
            sci = f"{t_sci:.3g} s | {t_sci / t_ours:.0f}x"
        else:
            sci = "skipped | "
        print(f"| {n}^3 | {t_ours * 1e3:.3g} ms | {t_spl:.3g} s | {t_spl / t_ours:.0f}x | {sci} |")
    # Evaluation of 1e6 random points with scipy's NdBSpline on a 64^3 degree-2 spline.
    from scipy.interpolate import NdBSpline
    n, k = 64, 2
    t = np.r_[[0.0] * k, np.linspace(0, 1, n - k + 1), [1.0] * k]
    c = np.random.default_rng(1).random((n, n, n, 3))
    spl = NdBSpline((t, t, t), c, k)
    pts = np.random.default_rng(2).random((1000000, 3))
    t_nd, _ = best_of(lambda: spl(pts), 3)
    t_ev, t_sse2 = ours["BM_EvaluatePoints/real_time"], ours["BM_EvaluatePointsSSE2/real_time"]
    print(f"\n1e6 random points: bsolid {t_ev * 1e3:.3g} ms (SSE2 kernel {t_sse2 * 1e3:.3g} ms, "
          f"{t_sse2 / t_ev:.2f}x), scipy NdBSpline {t_nd * 1e3:.3g} ms: {t_nd / t_ev:.1f}x "
          f"(SSE2: {t_nd / t_sse2:.1f}x)")


if __name__ == "__main__":
    sys.exit(main())
