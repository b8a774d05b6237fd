"""Writes the three big cases of issue 28 into a folder, for timing the tools on them
(bench/big_cases.sh) and, at a smaller size, for the correctness tests:

  envelope.json   a single-region solid of N x N x N control points (degree 2), a bent, tapered box
  regions.json    a multi-region file: that solid as "deep" plus a small "superficial" one
  inner.json      a small solid well inside the envelope, the model bsembed embeds
  frames.json     a simulation of FRAMES frames (frame_every = dt) for data/block-muscle.json

    python3 bench/big_cases.py OUT_FOLDER [--n 100] [--frames 10001]
"""
import argparse
import json
import math
import os


def clamped(n, p):
    spans = n - p
    return [min(max(i - p, 0), spans) / spans for i in range(n + p + 1)]


def greville(kv, p):
    return [sum(kv[i + 1:i + p + 1]) / p for i in range(len(kv) - p - 1)]


def solid(counts, degree, f, name):
    knots = [clamped(n, p) for n, p in zip(counts, degree)]
    g = [greville(k, p) for k, p in zip(knots, degree)]
    q = [f(u, v, w) for w in g[2] for v in g[1] for u in g[0]]
    return {"name": name, "degree": degree, "periodic": [False] * 3, "knots": knots,
            "control_points": q}


def bent_box(u, v, w):
    # 20 x 16 x 60 mm, tapering to 70% at w = 1 and bowed along x: fold-free, not affine.
    s = 1 - 0.3 * w
    return [round(s * (20 * u - 10) + 4 * math.sin(3 * w), 12), round(s * (16 * v - 8), 12),
            round(60 * w + 2 * u * v, 12)]


def inner_box(u, v, w):
    return [6 * u - 3 + w, 6 * v - 3, 10 + 40 * w + u * v]


def write(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--n", type=int, default=100, help="control points per direction")
    p.add_argument("--frames", type=int, default=10001, help="frames of the simulation")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    head = {"format": "bsolid", "version": 1, "units": "mm"}
    big = solid([a.n] * 3, [2, 2, 2], bent_box, "deep")
    write(os.path.join(a.out, "envelope.json"), {**head, **big})
    small = solid([6, 6, 8], [2, 2, 2], lambda u, v, w: [x + 30 for x in bent_box(u, v, w)],
                  "superficial")
    write(os.path.join(a.out, "regions.json"), {**head, "name": "two regions",
                                                "regions": [big, small]})
    write(os.path.join(a.out, "inner.json"),
          {**head, **solid([3, 3, 5], [2, 2, 2], inner_box, "inner")})
    # Frames at every step: FRAMES - 1 steps of 1 ms after the first frame.
    dt = 0.001
    write(os.path.join(a.out, "frames.json"),
          {"type": "simulation", "duration": round((a.frames - 1) * dt, 9), "dt": dt,
           "frame_every": dt, "mode": "isometric", "excitation": [[0, 0], [0.01, 1]]})


if __name__ == "__main__":
    main()
