#!/usr/bin/env python3
"""Issue 29's random picks: gait2392's muscles sketched as a user picks them, on the bone round each
attachment. For each muscle (--muscles) the origin loop is centred at the bone point nearest the path's
first point, on that point's body, the insertion loop at the bone point nearest its last point, on
that body (bodies posed at the default coordinates, as bsosim reports them); each loop has 12 points
in the bone's tangent plane there (normal: the area-weighted mean normal of the triangles under the
loop), first point along the path, radius per muscle (RADII); each point is then moved by Gaussian
noise of 1.5 mm RMS (a user's imprecise pick), seeds 1 to N. The axial curve is the path with its
ends moved to the loop centres. Each sketch is fitted by bsfit at its defaults (snapped to the two
bodies' bones, untangled, the axis's ends kept); the table counts the fits proven fold-free, the
refusals and their reasons, the boundary movement untangling needed, and the solid's distance (as
written, after untangling) to the snapped loops and to the axial curve's points.

    bench/profile_picks.py [--build BUILD_DIR] [--data DATA_DIR] [--seeds N] [--noise MM]
                           [--muscles A,B,...] [--lead RADII] [--fit-lead on|off] [--keep DIR]

Prints one line per seed, then a summary per muscle. A benchmark, not a test: about 1-3 s a seed."""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

# Loop radii (origin, insertion) in mm, from the attachments' sizes in the anatomy texts, scaled down
# to what a few clicks round the attachment's centre cover: soleus as tests/shared_profiles.py
# (its broad tibial/fibular origin; the calcaneal tendon); tibialis anterior's origin on the upper
# lateral tibia, its tendon on the medial cuneiform; peroneus longus's on the fibular head, its tendon
# under the first metatarsal; the gastrocnemius heads' on the femoral condyles (medial larger), both
# into the calcaneal tendon as soleus; biceps femoris long head's on the ischial tuberosity, into the
# fibular head.
RADII = {"soleus_r": (14, 6), "tib_ant_r": (12, 5), "per_long_r": (10, 4), "med_gas_r": (10, 6),
         "lat_gas_r": (8, 6), "bifemlh_r": (8, 6), "bifemsh_r": (10, 6)}

here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--build", default=os.path.join(here, "build"))
p.add_argument("--data", default=os.path.join(here, "..", "shared", "data"))
p.add_argument("--seeds", type=int, default=100)
p.add_argument("--noise", type=float, default=1.5, help="RMS of each pick's error, mm (default 1.5)")
p.add_argument("--muscles", default="soleus_r,tib_ant_r,per_long_r,med_gas_r,lat_gas_r,bifemlh_r",
               help="gait2392's muscle names, comma-separated")
p.add_argument("--lead", type=float, default=0,
               help="an experiment (issue 29): add an axial point along each loop's normal, this many loop "
                    "radii off the bone, so that the axial curve leaves the attachment across its loop "
                    "(default 0: the path as it is)")
p.add_argument("--fit-lead", choices=("on", "off"), default="on",
               help="bsfit's own lead (fit.lead, issue 29): the axial curve leaves an edge-on loop along the "
                    "bone's normal (default on, bsfit's default; off: the fit as before leads)")
p.add_argument("--keep", help="keep every sketch's profiles file (MUSCLE-SEED.json) in this folder")
a = p.parse_args()
tools = os.path.join(a.build, "tools")
model = os.path.join(a.data, "opensim-gait2392", "gait2392_millard2012muscle.osim")
if not os.path.exists(model):
    sys.exit(f"no {model}: the shared data is not there")
muscles = a.muscles.split(",")
unknown = [m for m in muscles if m not in RADII]
if unknown:
    sys.exit(f"no loop radii for {', '.join(unknown)}: add them to RADII")

sub = lambda u, v: [x - y for x, y in zip(u, v)]
add = lambda u, v: [x + y for x, y in zip(u, v)]
mul = lambda s, u: [s * x for x in u]
dot = lambda u, v: sum(x * y for x, y in zip(u, v))
cross = lambda u, v: [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
unit = lambda u: mul(1 / math.sqrt(dot(u, u)), u)


def closest_on_triangle(q, a_, b, c):
    # Ericson, Real-Time Collision Detection, 5.1.5: the nearest point by the region q projects into.
    ab, ac, aq = sub(b, a_), sub(c, a_), sub(q, a_)
    d1, d2 = dot(ab, aq), dot(ac, aq)
    if d1 <= 0 and d2 <= 0:
        return a_
    bq = sub(q, b)
    d3, d4 = dot(ab, bq), dot(ac, bq)
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return add(a_, mul(d1 / (d1 - d3), ab))
    cq = sub(q, c)
    d5, d6 = dot(ab, cq), dot(ac, cq)
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return add(a_, mul(d2 / (d2 - d6), ac))
    va = d3 * d6 - d5 * d4
    if va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        return add(b, mul((d4 - d3) / ((d4 - d3) + (d5 - d6)), sub(c, b)))
    s = 1 / (va + vb + vc)
    return add(a_, add(mul(vb * s, ab), mul(vc * s, ac)))


def nearest(q, tris):
    """The nearest point of the triangles to q and that triangle's index."""
    best = (math.inf, None, -1)
    for i, t in enumerate(tris):
        x = closest_on_triangle(q, *t)
        d = math.dist(q, x)
        if d < best[0]:
            best = (d, x, i)
    return best[1], best[2]


def posed_triangles(body):
    """A body's meshes as triangles in ground, mm: the .vtp files bsosim found, scaled, rotated (rows)
    and translated as bsosim reports them at the default coordinates."""
    tris = []
    for mesh in body["meshes"]:
        piece = ET.parse(mesh["found"]).getroot().find("PolyData/Piece")
        xyz = [float(x) for x in piece.find("Points/DataArray").text.split()]
        arrays = {d.get("Name"): [int(x) for x in d.text.split()] for d in piece.find("Polys")}
        pts = []
        for k in range(0, len(xyz), 3):
            s = [xyz[k + i] * mesh["scale"][i] for i in range(3)]
            pts.append([1000 * (dot(row, s) + t) for row, t in zip(body["rotation"], body["translation"])])
        start = 0
        for end in arrays["offsets"]:  # polygons as fans (OpenSim's are triangles)
            poly = arrays["connectivity"][start:end]
            tris += [(pts[poly[0]], pts[poly[k]], pts[poly[k + 1]]) for k in range(1, len(poly) - 1)]
            start = end
    return tris


def tangent_frame(c, tri, r, tris):
    """Unit normal n of the bone at c (on triangle tri): the area-weighted mean normal of the triangles
    within r of c, each turned to agree with tri's (a mesh's triangles need not be oriented alike)."""
    face = lambda t: cross(sub(t[1], t[0]), sub(t[2], t[0]))  # length: twice the area
    ref, n = face(tris[tri]), [0, 0, 0]
    for t in tris:
        if math.dist(closest_on_triangle(c, *t), c) <= r:
            f = face(t)
            n = add(n, f if dot(f, ref) >= 0 else mul(-1, f))
    return unit(n)


def loop(c, n, toward, r, rng):
    # The first point towards the path's next point (projected into the tangent plane), so the loops
    # start alike; the noise per coordinate, so that the 3-D error has RMS a.noise.
    e1 = sub(toward, mul(dot(toward, n), n))
    if dot(e1, e1) < 1e-6 * dot(toward, toward):  # the path leaves along the normal: any direction
        e1 = cross(n, [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0])
    e1 = unit(e1)
    e2 = cross(n, e1)
    sd = a.noise / math.sqrt(3)
    return [[c[i] + r * (math.cos(2 * math.pi * j / 12) * e1[i] + math.sin(2 * math.pi * j / 12) * e2[i])
             + rng.gauss(0, sd) for i in range(3)] for j in range(12)]


def de_boor(knots, ctrl, deg, t):
    k = max(i for i in range(deg, len(ctrl)) if knots[i] <= t) if t < knots[len(ctrl)] else len(ctrl) - 1
    d = [ctrl[j + k - deg] for j in range(deg + 1)]
    for rr in range(1, deg + 1):
        for j in range(deg, rr - 1, -1):
            al = (t - knots[j + k - deg]) / (knots[j + 1 + k - rr] - knots[j + k - deg])
            d[j] = add(mul(1 - al, d[j - 1]), mul(al, d[j]))
    return d[deg]


def solid_distances(path, origin, insertion, axial):
    """The written solid's distance to the snapped loops (each point to its end section's boundary
    curve u = 1, w = 0 or 1) and to the axial points (to the axis u = 0), each sampled finely."""
    s = json.load(open(path))
    (nu, nv, nw), (_, pv, pw), (_, kv, kw) = s["counts"], s["degree"], s["knots"]
    cp = s["control_points"]
    at = lambda i, j, k: cp[(k * nv + j) * nu + i]

    def curve(kn, ctrl, deg, count):
        lo, hi = kn[deg], kn[len(ctrl)]
        return [de_boor(kn, ctrl, deg, lo + (hi - lo) * m / count) for m in range(count + 1)]

    ends = [curve(kv, [at(nu - 1, j, k) for j in range(nv)], pv, 3000) for k in (0, nw - 1)]
    axis = curve(kw, [at(0, 0, k) for k in range(nw)], pw, 3000)
    far = lambda pts, samples: max(min(math.dist(q, x) for x in samples) for q in pts)
    return max(far(origin, ends[0]), far(insertion, ends[1])), far(axial, axis)


def median(xs):
    xs = sorted(xs)
    return (xs[(len(xs) - 1) // 2] + xs[len(xs) // 2]) / 2


out = subprocess.run([os.path.join(tools, "bsosim"), model, "--json"] + sum((["--muscle", m] for m in muscles), []),
                     capture_output=True, text=True, check=True).stdout
osim = json.loads(out)
bone_cache = {}
summaries = []
with tempfile.TemporaryDirectory() as w:
    keep = a.keep or w
    os.makedirs(keep, exist_ok=True)
    for muscle in muscles:
        path = [q for q in osim["muscles"][muscle]["path"] if q["active"]]
        pts = [[1000 * c for c in q["ground"]] for q in path]
        bodies = [path[0]["body"], path[-1]["body"]]
        for b in bodies:
            if b not in bone_cache:
                bone_cache[b] = posed_triangles(osim["bodies"][b])
        # Each end's loop lies on its own body's bones (the nearest point of the other could be closer);
        # bsfit then snaps to both bodies' bones, as a user's sketch would be.
        ends = []
        for end, (q, nxt, body, r) in enumerate(zip((pts[0], pts[-1]), (pts[1], pts[-2]), bodies, RADII[muscle])):
            tris = bone_cache[body]
            c, tri = nearest(q, tris)
            n = tangent_frame(c, tri, r, tris)
            ends.append((c, n, sub(nxt, c), r))
            # Near 90 degrees the path runs along the bone: the loop is seen edge-on from the axial curve.
            tilt = math.degrees(math.acos(min(1, abs(dot(n, unit(sub(nxt, c)))))))
            print(f"{muscle} {('origin', 'insertion')[end]}: on {body}, {math.dist(q, c):.2f} mm from path point "
                  f"{path[0 if end == 0 else -1]['name']}, radius {r} mm, normal {', '.join(f'{x:.2f}' for x in n)}, "
                  f"{tilt:.0f} deg to the path's normal plane")
        axial = [ends[0][0]] + pts[1:-1] + [ends[1][0]]
        if a.lead:  # distances to the axial points then include these two, which the axis need not pass
            off = [[c[i] + a.lead * r * n[i] for i in range(3)] for c, n, t, r in ends]
            axial = axial[:1] + [off[0]] + axial[1:-1] + [off[1]] + axial[-1:]
        alltris = bone_cache[bodies[0]] + (bone_cache[bodies[1]] if bodies[1] != bodies[0] else [])
        fold_free, refused, moved, to_loops, to_axis, skipped = 0, {}, [], [], [], None
        leads = {"origin": [], "insertion": []}  # bsfit's lead lengths, mm, where it used one
        for seed in range(1, a.seeds + 1):
            rng = random.Random(seed)
            origin, insertion = (loop(c, n, t, r, rng) for c, n, t, r in ends)
            sketch = os.path.join(keep, f"{muscle}-{seed}.json")
            doc = {"type": "profiles", "units": "mm", "name": muscle, "origin": origin, "insertion": insertion,
                   "axial": axial}
            if a.fit_lead == "off":
                doc["fit"] = {"lead": False}
            with open(sketch, "w") as f:
                json.dump(doc, f)
            solid = os.path.join(w, "s.json")
            r = subprocess.run([os.path.join(tools, "bsfit"), sketch, "--osim", model, "--bodies",
                                ",".join(dict.fromkeys(bodies)), "-o", solid], capture_output=True, text=True)
            for end, length in re.findall(r"the (origin|insertion) loop is at \d+ degrees[^:]*: the axial curve "
                                          r"leaves it along the bone's normal, a lead of ([0-9.]+) mm", r.stdout):
                leads[end].append(float(length))
            if r.returncode == 0 and "no fold (proven)" in r.stdout:
                fold_free += 1
                m = re.search(r"the boundary moved at most ([0-9.e+-]+) mm", r.stdout)
                moved.append(float(m.group(1)) if m else 0.0)
                # bsfit's fidelity line is of the fit before untangling: measure the solid as written,
                # against the loops snapped as bsfit snaps them (the nearest point of the bodies' bones).
                snap = lambda lp: [nearest(q, alltris)[0] for q in lp]
                dl, da = solid_distances(solid, snap(origin), snap(insertion), axial)
                to_loops.append(dl)
                to_axis.append(da)
                print(f"{muscle} seed {seed:3d}: proven fold-free"
                      + (f", untangled (boundary moved {moved[-1]:.3g} mm)" if m else "")
                      + f"; solid to the snapped loops {dl:.3g} mm, to the axial points {da:.3g} mm")
            else:
                why = r.stderr.strip().split(": error: ")[-1] or r.stdout.strip().splitlines()[-1]
                why = why.replace(sketch + ": ", "")
                if "not a manifold surface" in why or "/bones" in why:
                    skipped = why  # the same bone refuses every seed
                    break
                key = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", why.split("; ")[0])[:140]  # its numbers aside
                at = re.search(r"at \(u, v, w\) = \([^,]+, [^,]+, ([^)]+)\)", why)
                if at:  # a fold: at which end, if at one
                    key += {"0": " (worst at the origin, w = 0)", "1": " (worst at the insertion, w = 1)"}.get(
                        at.group(1), " (worst inside, 0 < w < 1)")
                refused[key] = refused.get(key, 0) + 1
                print(f"{muscle} seed {seed:3d}: exit {r.returncode}: {why[:200]}")
        if skipped:
            print(f"{muscle}: skipped, its bones are not available posed: {skipped}")
        summaries.append((muscle, skipped, fold_free, refused, moved, to_loops, to_axis, leads))

print(f"\n{a.seeds} sketches per muscle with {a.noise} mm picks on the bone:")
for muscle, skipped, fold_free, refused, moved, to_loops, to_axis, leads in summaries:
    if skipped:
        print(f"{muscle}: skipped: {skipped}")
        continue
    print(f"{muscle}: {fold_free} proven fold-free, {sum(refused.values())} refused"
          + (f"; untangling moved the boundary median {median(moved):.3g}, max {max(moved):.3g} mm"
             f"; solid to the snapped loops median {median(to_loops):.3g}, max {max(to_loops):.3g} mm"
             f"; to the axial points max {max(to_axis):.3g} mm; within 1 mm of both (issue 29): "
             f"{sum(1 for x, y in zip(to_loops, to_axis) if max(x, y) <= 1)}" if moved else ""))
    for end, ls in leads.items():
        if ls:
            print(f"  bsfit's lead at the {end}: {len(ls)} fits, {min(ls):.3g} to {max(ls):.3g} mm")
    for why, n in sorted(refused.items(), key=lambda x: -x[1]):
        print(f"  refused {n}: {why}")
