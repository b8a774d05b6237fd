"""Synthetic label volumes as hard as real ones (issue 27): the shapes that fold on real limbs.

- crescent: a sheet wrapping 180 degrees round a bone (a cylinder of radius 12 mm), 8 mm thick at
  its middle, its arc and thickness tapering towards the ends (a vastus intermedius);
- fan:      a section widening 4:1 along its length (10 -> 40 mm wide, 8 mm thick; an adductor);
- sheet:    a thin curved sheet 48 x 6 mm (width 8x its thickness; a latissimus dorsi);
- oblique:  a spindle whose axis makes 55 degrees with every image axis ((1, 1, 1) / sqrt 3).

Each at 1 mm and at 5 mm slices (in-plane 1 mm), the image origin far from the world's
(x ~ -1200, y ~ 800, z ~ 1500 mm), and each once more cut by the field of view on a side face of
the image (the image's first column, the face i = 0, lies inside the muscle). Every other face is
two voxels clear of the label. Pure Python (no numpy): a case is a few hundred thousand voxels.

One copy for both users: tests/cli_hard_shapes.py checks every case, bench/hard_shapes.py prints
them as a table.
"""
import json
import math
import os
import subprocess
import tempfile
import time

from clitest import write_raw_nrrd

ORIGIN = (-1200.0, 800.0, 1500.0)


def crescent(a, b, s, L=100.0):
    """a, b across, s along (mm, s in [0, L]); the bone's axis is b = a = 0."""
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L)
    r = math.hypot(a, b)
    thick = 8.0 * (0.35 + 0.65 * t)
    if not 12.5 <= r <= 12.5 + thick:
        return False
    half_arc = math.radians(50 + 40 * t)  # 180 degrees in the middle, 100 at the ends
    return abs(math.atan2(a, b)) <= half_arc


def fan(a, b, s, L=100.0):
    if not 0 <= s <= L:
        return False
    width = 10.0 + 30.0 * s / L
    thick = 8.0 * (0.6 + 0.4 * math.sin(math.pi * s / L))
    return (a / (width / 2)) ** 2 + (b / (thick / 2)) ** 2 <= 1


def sheet(a, b, s, L=120.0):
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L)
    width, thick = 48.0 * (0.5 + 0.5 * t), 6.0 * (0.5 + 0.5 * t)
    bend = a * a / (2 * 60.0)  # curved round a radius of 60 mm, as the back is
    return (abs(a) / (width / 2)) ** 4 + (abs(b - bend) / (thick / 2)) ** 4 <= 1


def spindle(a, b, s, L=120.0):
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L) ** 0.7
    return (a / (10.0 * t + 1e-9)) ** 2 + (b / (6.0 * t + 1e-9)) ** 2 <= 1


def normalise(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def frame_along(axis):
    """An orthonormal (e_a, e_b, e_s) with e_s along axis."""
    s = normalise(axis)
    helper = [1.0, 0.0, 0.0] if abs(s[0]) < 0.9 else [0.0, 1.0, 0.0]
    a = normalise([helper[1] * s[2] - helper[2] * s[1], helper[2] * s[0] - helper[0] * s[2],
                   helper[0] * s[1] - helper[1] * s[0]])
    b = [s[1] * a[2] - s[2] * a[1], s[2] * a[0] - s[0] * a[2], s[0] * a[1] - s[1] * a[0]]
    return a, b, s


SHAPES = {
    # name: (inside(a, b, s), axis in the image, half-extent across, length)
    "crescent": (crescent, (0, 0, 1), 22, 100),
    "fan": (fan, (0, 0, 1), 21, 100),
    "sheet": (sheet, (0, 0, 1), 26, 120),
    "oblique": (spindle, (1, 1, 1), 11, 120),
}


def write_case(path, shape, dz, cut_side):
    inside, axis, half, length = SHAPES[shape]
    ea, eb, es = frame_along(axis)
    # The muscle's own bounding box in the image frame, padded by 2 voxels.
    corners = []
    for ca in (-half, half):
        for cb in (-half, half):
            for cs in (0, length):
                corners.append([ca * ea[i] + cb * eb[i] + cs * es[i] for i in range(3)])
    spacing = (1.0, 1.0, dz)
    lo = [min(c[i] for c in corners) - 2 * spacing[i] for i in range(3)]
    hi = [max(c[i] for c in corners) + 2 * spacing[i] for i in range(3)]
    dims = [int(math.ceil((hi[i] - lo[i]) / spacing[i])) + 1 for i in range(3)]
    data = bytearray(dims[0] * dims[1] * dims[2])
    n = 0
    for k in range(dims[2]):
        z = lo[2] + k * spacing[2]
        for j in range(dims[1]):
            y = lo[1] + j * spacing[1]
            row = (k * dims[1] + j) * dims[0]
            for i in range(dims[0]):
                x = lo[0] + i * spacing[0]
                a = x * ea[0] + y * ea[1] + z * ea[2]
                b = x * eb[0] + y * eb[1] + z * eb[2]
                s = x * es[0] + y * es[1] + z * es[2]
                if inside(a, b, s):
                    data[row + i] = 1
                    n += 1
    if cut_side:
        # The image starts a third of the way into the muscle along x: its first column of voxels
        # lies inside the muscle, as where a scan's field of view ends at the side of a limb.
        cols = [i for i in range(dims[0]) if any(data[(k * dims[1] + j) * dims[0] + i]
                                                  for k in range(dims[2]) for j in range(dims[1]))]
        first = cols[0] + (cols[-1] - cols[0]) // 3
        kept = bytearray()
        for k in range(dims[2]):
            for j in range(dims[1]):
                row = (k * dims[1] + j) * dims[0]
                kept += data[row + first:row + dims[0]]
        data, n = kept, sum(kept)
        lo[0] += first * spacing[0]
        dims[0] -= first
    origin = [ORIGIN[i] + lo[i] for i in range(3)]
    write_raw_nrrd(path, dims, spacing, data, origin)
    return {"file": os.path.basename(path), "shape": shape, "slice_mm": dz, "cut_side": cut_side,
            "voxels": n, "voxel_volume": spacing[0] * spacing[1] * spacing[2]}


def cases(quick=False):
    """(shape, slice mm, cut) of every case: each shape at 1 and 5 mm slices, and cut at 1 mm.
    quick (the sanitizer builds, several times slower): the same shapes at 5 mm only, cut too."""
    for shape in SHAPES:
        for dz in ((5.0,) if quick else (1.0, 5.0)):
            yield shape, dz, False
        yield shape, 5.0 if quick else 1.0, True


def case_file(shape, dz, cut):
    return f"{shape}-{dz:g}mm{'-cut' if cut else ''}.nrrd"


def write_all(folder, quick=False):
    """Writes every case's NRRD into folder; returns their descriptions (write_case's)."""
    os.makedirs(folder, exist_ok=True)
    return [write_case(os.path.join(folder, case_file(*c)), *c) for c in cases(quick)]


def fit(bsfit, case, folder, extra=()):
    """Fits a written case with `bsfit --labels 1 --json` (its label outcome carries
    cut_by_field_of_view, which the single-label summary does not; the fit is --label 1's, bit for
    bit). Returns (exit code, the label's outcome or None, stderr, wall seconds, CPU seconds, peak
    memory MB)."""
    path = os.path.join(folder, case["file"])
    cmd = [bsfit, path, "--labels", "1", "--json", "-o", path[:-len(".nrrd")] + ".json", *extra]
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.monotonic()
        p = subprocess.Popen(cmd, stdout=out, stderr=err)
        # wait4, not wait: this child's own CPU time and peak memory (ru_maxrss, KB on Linux).
        _, status, usage = os.wait4(p.pid, 0)
        seconds = time.monotonic() - t0
        p.returncode = code = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read().decode(), err.read().decode()
    outcome = None
    if code in (0, 3):
        labels = json.loads(stdout).get("labels", [])
        outcome = labels[0] if labels else None
    return code, outcome, stderr, seconds, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024


def untangling(outcome):
    """The note saying how far untangling moved control points (or that it failed), else None."""
    for n in outcome.get("notes", []):
        if "untangled by moving" in n or "untangling failed" in n:
            return n[n.index("untangl"):]
    return None
