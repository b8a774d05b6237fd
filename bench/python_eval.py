#!/usr/bin/env python3
"""Evaluating 1e6 random points from Python (bsolid.Solid.evaluate) against the C++ benchmark
(BM_EvaluatePoints of bench/bench_evaluate.cpp, run in the same invocation), scipy's NdBSpline
and splipy, all on a 64^3 degree-2 lattice with v closed (the C++ benchmark's tube shape; the
cost does not depend on the control point values). Also a 100^3 grid: bsolid.evaluate_grid
against splipy's tensor-grid evaluation and the C++ BM_EvaluateGrid.

    python bench/python_eval.py build/bench/bsolid_bench     # prints a markdown table

The bsolid package must be importable (pip install . or PYTHONPATH=build/python)."""
import argparse
import json
import subprocess
import sys
import time

import numpy as np

import bsolid


def best_of(f, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_json(binary, filt):
    """The best of 5 repetitions of each benchmark, seconds."""
    r = subprocess.run([binary, f"--benchmark_filter={filt}", "--benchmark_format=json",
                        "--benchmark_repetitions=5"], capture_output=True, text=True, check=True)
    scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}
    best = {}
    for b in json.loads(r.stdout)["benchmarks"]:
        if b.get("run_type") == "iteration":
            t = b["real_time"] * scale[b["time_unit"]]
            best[b["run_name"]] = min(best.get(b["run_name"], t), t)
    return best


def tube_lattice(n, p=2):
    """Knots and a random control lattice of the C++ benchmark's shape: n distinct control points
    per direction, degree p, u and w clamped uniform, v periodic (n + p stored, wrapped)."""
    rng = np.random.default_rng(1)
    clamped = np.r_[[0.0] * p, np.linspace(0, 1, n - p + 1), [1.0] * p]
    periodic = (np.arange(-p, n + p + 1)) / n
    q = rng.random((n, n + p, n, 3))
    q[:, n:] = q[:, :p]  # the wrapped copies
    return [clamped, periodic, clamped], q


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench", nargs="?", help="build/bench/bsolid_bench (omit to skip C++)")
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    n, p = 64, 2
    knots, q = tube_lattice(n, p)
    solid = bsolid.Solid(knots, (p, p, p), (False, True, False), q)
    pts = np.random.default_rng(2).random((1000000, 3))
    solid.evaluate(pts[:1000])  # warm up
    t_py = best_of(lambda: solid.evaluate(pts), a.repeats)

    from scipy.interpolate import NdBSpline
    spl = NdBSpline(tuple(knots), q, p)
    x_ref = spl(pts[:20000])
    err = np.abs(solid.evaluate(pts[:20000]) - x_ref).max()
    t_nd = best_of(lambda: spl(pts), max(1, a.repeats // 2))

    g = np.linspace(0, 1, 100)
    gv = np.linspace(0, 1, 100, endpoint=False)
    t_grid = best_of(lambda: solid.evaluate_grid(g, gv, g), a.repeats)
    t_splipy = None
    try:
        import splipy
        bases = [splipy.BSplineBasis(p + 1, knots[0]), splipy.BSplineBasis(p + 1, knots[1], p - 1),
                 splipy.BSplineBasis(p + 1, knots[2])]
        # splipy takes the distinct control points, u fastest (a periodic basis wraps itself).
        vol = splipy.Volume(*bases, q[:, :n].transpose(2, 1, 0, 3).reshape(-1, 3))
        few = (g[::9], gv[::9], g[::9])
        grid_err = np.abs(vol(*few) - solid.evaluate_grid(*few)).max()
        t_splipy = best_of(lambda: vol(g, gv, g), max(1, a.repeats // 2))
    except ImportError:
        pass

    cpp = bench_json(a.bench, "BM_EvaluatePoints/|BM_EvaluateGrid/") if a.bench else {}
    print(f"1e6 random points, 64^3 degree 2 (max |bsolid - scipy| {err:.2g})")
    print("| evaluation | time | vs bsolid from Python |")
    print("|---|---|---|")
    print(f"| bsolid `Solid.evaluate` from Python | {t_py * 1e3:.3g} ms | 1 |")
    if "BM_EvaluatePoints/real_time" in cpp:
        c = cpp["BM_EvaluatePoints/real_time"]
        print(f"| C++ `evaluate_points` (BM_EvaluatePoints) | {c * 1e3:.3g} ms | Python/C++ = {t_py / c:.2f} |")
    print(f"| scipy `NdBSpline` | {t_nd * 1e3:.4g} ms | {t_nd / t_py:.1f}x slower |")
    print(f"| bsolid `evaluate_grid` 100^3 | {t_grid * 1e3:.3g} ms | |")
    if "BM_EvaluateGrid/real_time" in cpp:
        c = cpp["BM_EvaluateGrid/real_time"]
        print(f"| C++ `evaluate_grid` 100^3 (BM_EvaluateGrid) | {c * 1e3:.3g} ms | Python/C++ = {t_grid / c:.2f} |")
    if t_splipy is not None:
        print(f"| splipy `Volume` on the 100^3 grid (max diff {grid_err:.2g}) | {t_splipy * 1e3:.4g} ms | {t_splipy / t_grid:.1f}x slower than evaluate_grid |")
    else:
        print("| splipy | not installed | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
