"""bsfit on profile curves picked on curved bone (issue 29): loops on a cylinder and on a sphere of
radius R, tilted by T against the muscle's axis, with Gaussian noise, N points each; every fit must
be proven fold-free and meet its data.

Geometry (mm). Two bones of one kind and radius R, their centres on the z axis at 0 and
D = 2 R + 80 (cylinders along x, 60 mm long, capped). The origin loop lies on the first bone about
p_O = R n, n = (0, sin T, cos T) the bone's normal there; the insertion loop on the second about
p_I = (0, 0, D) + R (0, sin T, -cos T). The muscle's axis p_O -> p_I is along z, so both loops are
tilted by T against it, mirror images of each other: the generated middle section is square to the
axis and the sections turn by 2 T from end to end (harder than parallel loops). Each loop is the
ellipse of semi-axes 10 mm (across the tilt, the bent way on a cylinder) and 6 mm in the tangent
plane, N points, projected onto the bone, then moved by Gaussian noise of sigma mm in each
coordinate (seeded by the case); bsfit snaps them back onto the bone.
The axial curve is the line from the origin loop's centroid to the insertion loop's (as bssketch
draws it), the centroids of the points as they snap.

Meshes (OBJ): a UV sphere of 1.5 degree steps and a cylinder of 360 segments; the largest distance
from a facet to the true surface is R (1 - cos 1.06 deg) = 6.9e-3 mm on the R = 40 sphere and
R (1 - cos 0.5 deg) = 1.5e-3 mm on the R = 40 cylinder, far below the tolerances checked (0.05 mm
and up).

Design: the full sweep, shape {cylinder, sphere} x R {15, 40} x T {0, 30, 60} deg x noise {0, 2} mm
x N {6, 16} = 48 cases.
"""
import itertools
import json
import math
import os
import random
import re
import time

from clitest import args, check, evaluate_solid, finish, run, uv_sphere, write_json, write_obj

a = args()
w = a.work

SHAPES, RADII, TILTS, NOISES, COUNTS = ("cylinder", "sphere"), (15, 40), (0, 30, 60), (0, 2), (6, 16)
GAP = 80  # the muscle's length at T = 0, between the two bones' surfaces
CYL_HALF = 30  # half the cylinder's length along x: the loops reach 6 mm along it


def sphere_mesh(r, cz, steps=120):
    """A closed UV sphere about (0, 0, cz): `steps` latitude bands, 2 * steps longitudes."""
    return uv_sphere(r, (0.0, 0.0, cz), steps)


def cylinder_mesh(r, cz, segments=360):
    """A closed cylinder along x about (0, 0, cz), capped by fans about the axis's ends."""
    verts = [(s * CYL_HALF, r * math.cos(2 * math.pi * j / segments), cz + r * math.sin(2 * math.pi * j / segments))
             for s in (-1, 1) for j in range(segments)]
    verts += [(-CYL_HALF, 0.0, cz), (CYL_HALF, 0.0, cz)]
    lo, hi = 2 * segments, 2 * segments + 1
    tris = []
    for j in range(segments):
        k = (j + 1) % segments
        tris += [(j, k, segments + k), (j, segments + k, segments + j), (lo, k, j), (hi, segments + j, segments + k)]
    return verts, tris


def onto(shape, r, centre, q):
    """The nearest point of the (true) bone surface to q."""
    d = [q[i] - centre[i] for i in range(3)]
    if shape == "cylinder":
        d[0] = 0.0  # radial from the axis
    s = r / math.sqrt(sum(x * x for x in d))
    out = [centre[i] + s * d[i] for i in range(3)]
    if shape == "cylinder":
        out[0] = q[0]
    return out


def loop(shape, r, centre, normal, n, sigma, rng):
    """N points of the 10 x 6 mm ellipse in the tangent plane at centre + r normal, on the bone,
    plus noise; returns (the points as written, the points as they snap onto the true surface)."""
    across = [0.0, normal[2], -normal[1]]  # in the tangent plane, across the cylinder's axis
    along = [1.0, 0.0, 0.0]
    p0 = [centre[i] + r * normal[i] for i in range(3)]
    pts = []
    for j in range(n):
        t = 2 * math.pi * j / n
        q = [p0[i] + 10 * math.cos(t) * across[i] + 6 * math.sin(t) * along[i] for i in range(3)]
        q = onto(shape, r, centre, q)
        pts.append([x + rng.gauss(0.0, sigma) for x in q])
    return pts, [onto(shape, r, centre, q) for q in pts]


def centroid(pts):
    return [sum(p[i] for p in pts) / len(pts) for i in range(3)]


def boundary_distance(solid, pts, wv, samples=360):
    """The largest distance from pts to the solid's boundary loop u = 1 at w = wv (a polyline of
    `samples` points: its chords are within 1e-3 mm of the curve for these loops)."""
    curve = [evaluate_solid(solid, 1.0, k / samples, wv) for k in range(samples)]
    worst = 0.0
    for p in pts:
        best = math.inf
        for k in range(samples):
            a0, b0 = curve[k], curve[(k + 1) % samples]
            d = [b0[i] - a0[i] for i in range(3)]
            e = [p[i] - a0[i] for i in range(3)]
            dd = sum(x * x for x in d)
            t = min(max(sum(d[i] * e[i] for i in range(3)) / dd, 0.0), 1.0) if dd > 0 else 0.0
            best = min(best, math.dist(p, [a0[i] + t * d[i] for i in range(3)]))
        worst = max(worst, best)
    return worst


def line_distance(p, a0, b0):
    d = [b0[i] - a0[i] for i in range(3)]
    t = sum(d[i] * (p[i] - a0[i]) for i in range(3)) / sum(x * x for x in d)
    return math.dist(p, [a0[i] + t * d[i] for i in range(3)])


# The bones, one pair per shape and radius (the tilt only moves the loops on them).
bones = {}
for shape, r in itertools.product(SHAPES, RADII):
    mesh = cylinder_mesh if shape == "cylinder" else sphere_mesh
    bones[shape, r] = [write_obj(os.path.join(w, f"{shape}{r}-{end}.obj"), *mesh(r, cz))
                       for end, cz in (("origin", 0.0), ("insertion", 2 * r + GAP))]

# Tolerances (mm), loop points (snapped onto the true surface) to the final solid's end loops
# u = 1, w = 0 and 1. Without noise the loops are smooth and the fit follows them closely: 0.05
# (measured at most 0.014; faceting adds 0.007), and nothing is untangled. With noise sigma the
# snapped points still carry about sigma * sqrt(2) in the tangent plane, so 16 points 3.2 mm apart
# zigzag and often cross; no fold-free solid passes through such a loop, and untangling straightens
# it by about the noise: 2 sigma, for the distance and for the boundary's movement (measured at
# most 3.13 and 2.58 at sigma = 2). Before untangling (the JSON's data_distance_max, the fit as
# fitted) it is within 1.5 mm, the pick noise issue 29 allows (measured 1.03). The axis (u = 0)
# lies on the axial line and ends exactly at its ends (untangling keeps the attachment points);
# untangling moves its inner control points, so then it is within their largest move (measured
# 0.29 mm at most). The axis stays on the line because no loop here gets a lead (issue 29: the
# axial curve leaving an edge-on loop along the bone's normal): a lead is used only for a loop over
# 70 degrees from the axial curve's normal plane, and these are tilted 60 at most (noise turns a
# loop's plane by a few degrees); tests/cli_profiles_lead.py tests the lead itself.
def tolerance(sigma):
    return 0.05 if sigma == 0 else 2 * sigma


start = time.time()
for shape, r, tilt, sigma, n in itertools.product(SHAPES, RADII, TILTS, NOISES, COUNTS):
    name = f"{shape}-R{r}-T{tilt}-s{sigma}-N{n}"
    rng = random.Random(name)  # deterministic, and different in every case
    t = math.radians(tilt)
    c_o, c_i = [0.0, 0.0, 0.0], [0.0, 0.0, 2.0 * r + GAP]
    origin, origin_snapped = loop(shape, r, c_o, [0.0, math.sin(t), math.cos(t)], n, sigma, rng)
    insertion, insertion_snapped = loop(shape, r, c_i, [0.0, math.sin(t), -math.cos(t)], n, sigma, rng)
    axial = [centroid(origin_snapped), centroid(insertion_snapped)]
    doc = {"type": "profiles", "units": "mm", "name": name, "origin": origin, "insertion": insertion,
           "axial": axial, "bones": [os.path.basename(b) for b in bones[shape, r]]}
    path = write_json(os.path.join(w, name + ".json"), doc)
    out_solid = os.path.join(w, name + ".solid.json")
    code, out, err = run(a, "bsfit", path, "-o", out_solid, "--json", expect_ok=False)
    case = f"{shape:8s} R {r:2d}  T {tilt:2d}  noise {sigma}  N {n:2d}"
    if not check(code == 0, f"{case}: exit {code}: {err.strip()}"):
        continue
    rep = json.loads(out)
    moved = control = None  # the boundary's and the control points' largest movements, when untangled
    for note in rep["notes"]:
        m = re.search(r"untangled by moving control points \(at most ([0-9.e+-]+) mm\); "
                      r"the boundary moved at most ([0-9.e+-]+) mm", note)
        control, moved = (float(m.group(1)), float(m.group(2))) if m else (control, moved)
    solid = json.load(open(out_solid))
    ends = max(boundary_distance(solid, origin_snapped, 0.0), boundary_distance(solid, insertion_snapped, 1.0))
    axis = max(line_distance(evaluate_solid(solid, 0.0, 0.0, k / 20), *axial) for k in range(21))
    axis_ends = max(math.dist(evaluate_solid(solid, 0.0, 0.0, e), axial[e]) for e in (0, 1))
    # The certified bound is 0 exactly on the collapsed axis u = 0 and proven > 0 elsewhere.
    proven = (rep["fold_free"] and not rep["folded"] and rep["sign"] == "positive"
              and rep["detJ_certified_min"] >= 0 and [c["face"] for c in rep.get("collapsed", [])] == ["u=0"])
    print(f"{case}  {'fold-free' if proven else 'NOT PROVEN'}  certified det J >= {rep['detJ_certified_min']:.3g}"
          f"  data {rep['data_distance_max']:.3f}  loops {ends:.3f}  axis {axis:.1e}"
          f"  untangled: {'no' if moved is None else f'boundary moved {moved:.2f} mm'}  ({rep['time']:.2f} s)")
    certificate = {k: rep.get(k) for k in ("sign", "fold", "worst_detJ", "collapsed")}
    check(proven, f"{case}: not proven fold-free: {json.dumps(certificate)}")
    check(rep["data_distance_max"] <= (0.05 if sigma == 0 else 1.5),
          f"{case}: the fit is {rep['data_distance_max']} mm off its loops")
    check(ends <= tolerance(sigma),
          f"{case}: the end loops are {ends} mm off the snapped points (allowed {tolerance(sigma)})")
    check(moved is None if sigma == 0 else moved is None or moved <= tolerance(sigma),
          f"{case}: untangling moved the boundary by {moved} mm (allowed {0 if sigma == 0 else tolerance(sigma)})")
    check(not any("a lead of" in note for note in rep["notes"]), f"{case}: a lead on a loop tilted {tilt}: {rep['notes']}")
    axis_allowed = 1e-6 if control is None else control
    check(axis <= axis_allowed and axis_ends <= 1e-9,
          f"{case}: the axis is {axis} mm off the axial line (allowed {axis_allowed}), its ends {axis_ends} mm")
print(f"{len(SHAPES) * len(RADII) * len(TILTS) * len(NOISES) * len(COUNTS)} cases in {time.time() - start:.1f} s")
finish("cli_profiles_curved")
