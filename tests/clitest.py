"""Shared by the cli_*.py end-to-end tests: argument parsing, running tools, checks."""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

FAILURES = []


def args():
    p = argparse.ArgumentParser()
    for name in ("--bin", "--data", "--test-data", "--shared-data", "--work"):
        p.add_argument(name, required=True)
    # The shared_*.py scripts run one section on the shared real data each (tests/CMakeLists.txt).
    p.add_argument("--section")
    a = p.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    return a


def run(a, tool, *argv, expect_ok=True):
    """Runs a tool; returns (exit code, stdout, stderr)."""
    cmd = [os.path.join(a.bin, tool), *map(str, argv)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if expect_ok and r.returncode != 0:
        check(False, f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.returncode, r.stdout, r.stderr


SKIP = 77  # ctest's SKIP_RETURN_CODE (tests/CMakeLists.txt): shown as skipped, not passed


def require_shared(a, *parts):
    """The path of the shared data file a.shared_data/parts...; exits SKIP when it is absent, so
    that a section on the shared data never passes without it."""
    path = os.path.join(a.shared_data, *parts)
    if not os.path.exists(path):
        print(f"skipped: no {path} (the shared data, ../shared/data beside the checkout)")
        sys.exit(SKIP)
    return path


def check(cond, message):
    if not cond:
        FAILURES.append(message)
        print("FAIL:", message)
    return cond


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)
    return path


def write_raw_nrrd(path, dims, spacing, data, origin=(0, 0, 0)):
    """A raw uint8 NRRD (LPS, axis-aligned): `data` holds the voxels, i fastest."""
    nx, ny, nz = dims
    header = (f"NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
              f"sizes: {nx} {ny} {nz}\nspace directions: ({spacing[0]},0,0) (0,{spacing[1]},0) "
              f"(0,0,{spacing[2]})\nkinds: domain domain domain\nendian: little\nencoding: raw\n"
              f"space origin: ({origin[0]},{origin[1]},{origin[2]})\n\n")
    with open(path, "wb") as f:
        f.write(header.encode() + bytes(data))
    return path


def write_nrrd(path, dims, spacing, label_at, origin=(0, 0, 0)):
    """A raw uint8 NRRD (LPS); label_at(x, y, z) in mm from the image origin gives each voxel's
    label."""
    nx, ny, nz = dims
    data = bytearray()
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                data.append(label_at(i * spacing[0], j * spacing[1], k * spacing[2]))
    return write_raw_nrrd(path, dims, spacing, data, origin)


def write_obj(path, verts, tris):
    """A Wavefront OBJ of vertices (x, y, z) and triangles (0-based vertex indices); returns path."""
    with open(path, "w") as f:
        f.writelines(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in verts)
        f.writelines(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in tris)
    return path


def uv_sphere(r, centre, steps):
    """A closed UV sphere of radius r about centre, facing outwards: `steps` latitude bands and
    2 * steps longitudes. Returns (vertices, triangles) for write_obj."""
    m = 2 * steps
    cx, cy, cz = centre
    verts = [(cx, cy, cz + r)]
    for i in range(1, steps):
        th = math.pi * i / steps
        verts += [(cx + r * math.sin(th) * math.cos(2 * math.pi * j / m),
                   cy + r * math.sin(th) * math.sin(2 * math.pi * j / m), cz + r * math.cos(th))
                  for j in range(m)]
    verts.append((cx, cy, cz - r))

    def ring(i, j):
        return 1 + (i - 1) * m + j % m

    tris = [(0, ring(1, j), ring(1, j + 1)) for j in range(m)]
    for i in range(1, steps - 1):
        for j in range(m):
            tris += [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)),
                     (ring(i, j), ring(i + 1, j + 1), ring(i, j + 1))]
    south = len(verts) - 1
    tris += [(ring(steps - 1, j + 1), ring(steps - 1, j), south) for j in range(m)]
    return verts, tris


def finish(passed_checks_name):
    if FAILURES:
        print(f"{passed_checks_name}: {len(FAILURES)} check(s) failed")
        sys.exit(1)
    print(f"{passed_checks_name}: all checks passed")


# ---- an independent evaluator of the solid file (docs/formats/solid.md), for checking claims ----
def _basis(knots, p, t):
    """Index of the first non-zero basis function and the p + 1 values at t (Cox-de Boor)."""
    n = len(knots) - p - 1
    t = min(max(t, knots[p]), knots[n])
    s = p
    while s < n - 1 and knots[s + 1] <= t:
        s += 1
    N = [1.0] + [0.0] * p
    left, right = [0.0] * (p + 1), [0.0] * (p + 1)
    for j in range(1, p + 1):
        left[j] = t - knots[s + 1 - j]
        right[j] = knots[s + j] - t
        saved = 0.0
        for r in range(j):
            tmp = N[r] / (right[r + 1] + left[j - r])
            N[r] = saved + right[r + 1] * tmp
            saved = left[j - r] * tmp
        N[j] = saved
    return s - p, N


def evaluate_solid(region, u, v, w):
    """x(u, v, w) of one solid of a solid file; closed directions wrap into [0, 1)."""
    p, n, K, q = region["degree"], region["counts"], region["knots"], region["control_points"]
    t = [u, v, w]
    for d in range(3):
        if region["periodic"][d]:
            t[d] = t[d] - math.floor(t[d])
    b = [_basis(K[d], p[d], t[d]) for d in range(3)]
    x = [0.0, 0.0, 0.0]
    for c in range(p[2] + 1):
        for bb in range(p[1] + 1):
            for a in range(p[0] + 1):
                wgt = b[0][1][a] * b[1][1][bb] * b[2][1][c]
                idx = ((b[2][0] + c) * n[1] + b[1][0] + bb) * n[0] + b[0][0] + a
                for k in range(3):
                    x[k] += wgt * q[idx][k]
    return x


def det_j(region, u, v, w, h=1e-6):
    """det J by central differences (one-sided at a clamped end)."""
    cols = []
    for d in range(3):
        lo, hi = [u, v, w], [u, v, w]
        lo[d] = max(lo[d] - h, 0.0) if not region["periodic"][d] else lo[d] - h
        hi[d] = min(hi[d] + h, 1.0) if not region["periodic"][d] else hi[d] + h
        a, b = evaluate_solid(region, *lo), evaluate_solid(region, *hi)
        cols.append([(b[k] - a[k]) / (hi[d] - lo[d]) for k in range(3)])
    xu, xv, xw = cols
    cross = [xv[1] * xw[2] - xv[2] * xw[1], xv[2] * xw[0] - xv[0] * xw[2], xv[0] * xw[1] - xv[1] * xw[0]]
    return sum(xu[k] * cross[k] for k in range(3))
