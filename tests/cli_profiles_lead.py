"""bsfit's lead (issue 29): an origin loop that the muscle leaves along its bone is seen edge-on from
the axial curve, and the fit folds there; with the lead (the axial curve leaving the loop along the
bone's normal) it is proven fold-free without untangling, the axis still through its axial points.

Geometry (mm). The origin bone is a cylinder of radius R = 15 along x (60 mm long, capped); the
origin loop is the 10 x 6 mm ellipse about its top (0, 0, R), projected onto it, so its normal is
+z. The axial curve runs along the bone, rising slowly: (0, 0, R) -> (40, 0, R + 6) ->
(80, 0, R + 14), so the loop is at about 81 degrees to its normal plane (the muscle leaves its
attachment along the bone, as tibialis anterior does). The insertion loop is square to the axis:
on a sphere of radius 15 about (95 + 15 cos, ...) facing the axis's end, not edge-on, so it gets
no lead. Both meshes face outwards; a third case gives the cylinder with its triangles reversed
(facing inwards): the lead must still go away from the bone.
"""
import json
import math
import os
import re

from clitest import args, check, evaluate_solid, finish, run, uv_sphere, write_json, write_obj

a = args()
w = a.work
R = 15.0


def cylinder(path, reverse=False, segments=360, half=30.0):
    """A closed cylinder of radius R along x about the x axis, capped by fans; outward unless reversed."""
    verts = [(s * half, R * math.cos(2 * math.pi * j / segments), R * math.sin(2 * math.pi * j / segments))
             for s in (-1, 1) for j in range(segments)]
    verts += [(-half, 0.0, 0.0), (half, 0.0, 0.0)]
    lo, hi = 2 * segments, 2 * segments + 1
    tris = []
    for j in range(segments):
        k = (j + 1) % segments
        tris += [(j, k, segments + k), (j, segments + k, segments + j), (lo, k, j), (hi, segments + j, segments + k)]
    if reverse:
        tris = [(i, k, j) for i, j, k in tris]
    return write_obj(path, verts, tris)


def sphere(path, centre, steps=90):
    """A closed UV sphere of radius R about centre, facing outwards."""
    return write_obj(path, *uv_sphere(R, centre, steps))


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


axial = [[0.0, 0.0, R], [40.0, 0.0, R + 6], [80.0, 0.0, R + 14]]
# The origin loop on the cylinder's top: 10 mm across the axis (bent round it), 6 mm along it.
origin = []
for j in range(12):
    t = 2 * math.pi * j / 12
    along, across = 6 * math.cos(t), 10 * math.sin(t)
    origin.append([along, R * math.sin(across / R), R * math.cos(across / R)])
# The insertion loop on a sphere whose surface the axis meets square on: centre beyond the axis's end.
d = unit([axial[2][i] - axial[1][i] for i in range(3)])
centre = [axial[2][i] + R * d[i] for i in range(3)]
e1 = unit([-d[2], 0.0, d[0]])
e2 = [0.0, 1.0, 0.0]
insertion = []
for j in range(12):
    t = 2 * math.pi * j / 12
    q = [axial[2][i] + 5 * math.cos(t) * e1[i] + 5 * math.sin(t) * e2[i] for i in range(3)]
    r = unit([q[i] - centre[i] for i in range(3)])
    insertion.append([centre[i] + R * r[i] for i in range(3)])
bones = {"out": cylinder(os.path.join(w, "cylinder.obj")), "in": cylinder(os.path.join(w, "cylinder-in.obj"), True)}
sphere_obj = sphere(os.path.join(w, "sphere.obj"), centre)


def fit(name, bone, lead, *extra):
    doc = {"type": "profiles", "units": "mm", "name": name, "origin": origin, "insertion": insertion,
           "axial": axial, "bones": [os.path.basename(bone), os.path.basename(sphere_obj)], "fit": {"lead": lead}}
    path = write_json(os.path.join(w, name + ".json"), doc)
    solid = os.path.join(w, name + ".solid.json")
    code, out, err = run(a, "bsfit", path, "-o", solid, "--json", *extra, expect_ok=False)
    return code, (json.loads(out) if code == 0 else None), err, solid


# Without the lead the origin's end section is nearly flat and the fit folds there: refused when
# untangling is off (the certificate proves the fold), and untangling must move the boundary.
code, rep, err, _ = fit("nolead", bones["out"], False, "--no-untangle")
check(code == 1 and "folds (proven)" in err, f"without the lead the edge-on loop folds: exit {code}: {err}")

# With it: proven fold-free as fitted (no untangling at all), a note naming the end and the lead's
# length, the lead at most one equivalent radius of the loop (sqrt(10 * 6) = 7.7 mm, the
# elliptic loop's) and along +z, away from the bone, whichever way the mesh's triangles face.
for side in ("out", "in"):
    code, rep, err, solid_path = fit(f"lead-{side}", bones[side], True, "--no-untangle")
    if not check(code == 0, f"{side}: with the lead the fit is proven fold-free as fitted: exit {code}: {err}"):
        continue
    check(rep["fold_free"] and rep["sign"] == "positive" and rep["detJ_certified_min"] >= 0,
          f"{side}: proven fold-free: {rep}")
    notes = [n for n in rep["notes"] if "lead of" in n]
    m = re.search(r"the origin loop is at (\d+) degrees .*a lead of ([0-9.]+) mm", notes[0]) if notes else None
    check(len(notes) == 1 and m is not None, f"{side}: one lead, at the origin: {rep['notes']}")
    if m:
        check(78 <= int(m.group(1)) <= 84 and 0 < float(m.group(2)) <= 7.75,
              f"{side}: the loop at about 81 degrees, a lead within one radius: {notes[0]}")
    solid = json.load(open(solid_path))
    # The axis leaves along +z: a little way in, it is above the loop's top (away from the bone).
    # 0.02 of the way along (about 1.8 mm of axis) it has risen by more than it has run along x.
    p0, p1 = evaluate_solid(solid, 0.0, 0.0, 0.0), evaluate_solid(solid, 0.0, 0.0, 0.02)
    check(p1[2] - p0[2] > abs(p1[0] - p0[0]), f"{side}: the axis leaves along the bone's normal: {p0} -> {p1}")
    # The axis passes its axial points within 0.5 mm: the fitted solid's axis is a least-squares
    # copy of the axial curve, which passes them exactly; the lead bends it within its last
    # control spans, which the default w count follows to a fraction of a millimetre.
    axis = [evaluate_solid(solid, 0.0, 0.0, k / 2000) for k in range(2001)]
    worst = max(min(math.dist(q, x) for x in axis) for q in axial)
    check(worst <= 0.5, f"{side}: the axis passes its axial points within 0.5 mm (is {worst:.3g})")
finish("cli_profiles_lead")
