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


# Harder shapes, modelled on the thigh muscles that fold (issue 27): bench/hard_shapes.py --set thigh.
def wrap(a, b, s, L=160.0):
    """A vastus intermedius and lateralis as one: a sheet wrapping up to 270 degrees round a femur
    (radius 14 mm), 5 to 13 mm thick, its arc's middle turning 90 degrees along the length, so
    that the crescent's tips move round the bone from slice to slice."""
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L)
    r = math.hypot(a, b)
    if not 14.5 <= r <= 14.5 + 5.0 + 8.0 * t:
        return False
    middle = math.radians(90.0 * s / L)
    half_arc = math.radians(60 + 75 * t)
    off = (math.atan2(a, b) - middle + math.pi) % (2 * math.pi) - math.pi
    return abs(off) <= half_arc


def strap(a, b, s, L=200.0):
    """A sartorius: a strap 30 x 5 mm that spirals a quarter turn round the thigh (radius 38 mm),
    its width along the thigh's surface, so every section moves and turns from slice to slice."""
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L) ** 0.5
    phi = math.radians(90.0 * s / L)
    ca, cb = 38.0 * math.cos(phi), 38.0 * math.sin(phi)
    # Across the strap: along the circle's tangent (width) and its radius (thickness).
    da, db = a - ca, b - cb
    along = -da * math.sin(phi) + db * math.cos(phi)
    radial = da * math.cos(phi) + db * math.sin(phi)
    width, thick = 30.0 * (0.3 + 0.7 * t), 5.0 * (0.4 + 0.6 * t)
    return (along / (width / 2)) ** 2 + (radial / (thick / 2)) ** 4 <= 1


def glute(a, b, s, L=140.0):
    """A gluteus maximus: a broad, thick fan (40 -> 100 mm wide, 24 mm thick at its middle) whose
    sections slide 0.6 mm sideways per mm along the slicing axis and turn 30 degrees."""
    if not 0 <= s <= L:
        return False
    t = math.sin(math.pi * s / L)
    shift = 0.6 * (s - L / 2)
    turn = math.radians(30.0 * s / L)
    da = a - shift
    u = da * math.cos(turn) + b * math.sin(turn)
    v = -da * math.sin(turn) + b * math.cos(turn)
    width, thick = 40.0 + 60.0 * s / L, 8.0 + 16.0 * t
    return (abs(u) / (width / 2)) ** 3 + (abs(v) / (thick / 2)) ** 2 <= 1


def adductor(a, b, s, L=150.0):
    """An adductor magnus: a triangular section fanning 4:1 (15 -> 60 mm) and bent round a
    radius of 70 mm, its apex towards the bend's centre."""
    if not 0 <= s <= L:
        return False
    width = 15.0 + 45.0 * s / L
    depth = 10.0 + 14.0 * math.sin(math.pi * s / L)
    bend = 70.0 - math.sqrt(max(0.0, 70.0 ** 2 - a * a))
    y = b + bend + depth / 2  # 0 at the apex, depth at the base
    if not 0 <= y <= depth:
        return False
    return abs(a) <= 0.5 * width * (0.25 + 0.75 * y / depth)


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
THIGH = {
    "wrap": (wrap, (0, 0, 1), 29, 160),
    "strap": (strap, (0, 0, 1), 56, 200),
    "glute": (glute, (0, 0, 1), 95, 140),
    "adductor": (adductor, (0, 0, 1), 32, 150),
}


def write_case(path, shape, dz, cut_side):
    inside, axis, half, length = {**SHAPES, **THIGH}[shape]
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


def cases(quick=False, shapes=SHAPES):
    """(shape, slice mm, cut) of every case: each shape at 1 and 5 mm slices, and cut at 1 mm.
    quick (the sanitizer builds, several times slower): the same shapes at 5 mm only, cut too."""
    for shape in shapes:
        for dz in ((5.0,) if quick else (1.0, 5.0)):
            yield shape, dz, False
        yield shape, 5.0 if quick else 1.0, True


def case_file(shape, dz, cut):
    return f"{shape}-{dz:g}mm{'-cut' if cut else ''}.nrrd"


def write_all(folder, quick=False, shapes=SHAPES):
    """Writes every case's NRRD into folder; returns their descriptions (write_case's)."""
    os.makedirs(folder, exist_ok=True)
    return [write_case(os.path.join(folder, case_file(*c)), *c) for c in cases(quick, shapes)]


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


def check_all(a, listing, name):
    """Fits every written case (listing: write_all's) two at a time and checks each as issue 27
    asks; finishes the test `name` (clitest.finish)."""
    import concurrent.futures
    from clitest import check, finish

    bsfit = os.path.join(a.bin, "bsfit")
    # Two fits at a time: bsfit fits one label on one thread, and ctest reserves two processors
    # for these tests (PROCESSORS 2). The 1 mm cases, the slowest, go first.
    listing = sorted(listing, key=lambda c: c["slice_mm"])
    t0 = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda c: (c, *fit(bsfit, c, a.work)), listing))
    print(f"{len(results)} fits in {time.monotonic() - t0:.1f} s, "
          f"{sum(r[5] for r in results):.1f} s CPU")
    for c, code, o, err, seconds, cpu, mb in results:
        case = c["file"]
        if not check(code == 0 and o is not None,
                     f"{case}: bsfit exit code {code}: {err.strip()[-400:]}"):
            continue
        moved = untangling(o)
        print(f"{case}: {seconds:.1f} s ({cpu:.1f} s CPU), {mb:.0f} MB, control "
              f"{o.get('control_points')}, sign {o.get('sign')}, volume "
              f"{100 * o.get('volume_error', float('nan')):+.2f}%, cut "
              f"{o.get('cut_by_field_of_view')} {o.get('cut_faces', '')}"
              f"{', ' + moved if moved else ''}")
        # The certificate is a proof (Bezier bounds of det J over every knot span), not a sample:
        # a proven sign is the only pass. "folded" and "undetermined" fail; so does an untangling
        # that failed.
        check(o.get("sign") in ("positive", "negative") and o.get("fold_free") is True,
              f"{case}: fold certificate {o.get('sign')}, fold_free {o.get('fold_free')}"
              f"{': ' + moved if moved else ''}")
        # volume_error is against the voxels kept (the part in view): the generator's count.
        check(o.get("voxels") == c["voxels"], f"{case}: {o.get('voxels')} voxels, wrote {c['voxels']}")
        # 1%, issue 27's target: the control counts are chosen to keep the contour stack's volume
        # within 0.5%, and these fits measured within 0.7% of the voxels; a fit 1% off has lost
        # the shape.
        err_v = o.get("volume_error")
        check(err_v is not None and abs(err_v) <= 0.01, f"{case}: volume against the voxels {err_v}")
        # The label touches the image's face i = 0 in the cut cases and is two voxels clear of
        # every other face in all of them: the cut is reported exactly there.
        check(o.get("cut_by_field_of_view") is c["cut_side"],
              f"{case}: cut_by_field_of_view {o.get('cut_by_field_of_view')}, expected {c['cut_side']}")
        if "cut_faces" in o:
            faces = ["i=0"] if c["cut_side"] else []
            check(o["cut_faces"] == faces, f"{case}: cut_faces {o['cut_faces']}, expected {faces}")
    finish(name)
