#!/usr/bin/env python3
"""Writes data/profile-example/: two capsule-shaped bones as OBJ meshes and a profiles.json that
sketches a muscle from one to the other, for `bsfit data/profile-example/profiles.json -o m.vtu`.

Deterministic, standard library only. Millimetres, y up, x anterior (the posterior side is -x):
- upper.obj: a "tibia", a vertical capsule of radius 12 about the y axis from y = -40 to -300;
- lower.obj: a "calcaneus", a horizontal capsule of radius 15 along x from x = -60 to 30 at
  y = -340, its posterior end cap at x = -60.
The muscle (a soleus-like sketch) starts on the posterior face of the upper bone, bulges behind it
(the middle loop) and inserts on the posterior-upper part of the lower bone's end cap.

The origin and insertion loops are written 1.5 mm off the bone surfaces, as points picked on a
screen or taken from a musculoskeletal model are; bsfit snaps them onto the bones (the summary says
by how much). The axial curve starts and ends at the centroids the loops will have once snapped.

Usage: python3 data/generate_profile_example.py [OUTPUT_DIR]   (default: data/profile-example)
"""
import json
import math
import os
import sys

OFF = 1.5  # how far the sketched loop points sit off the bone surface (mm)


def capsule(radius, length, around=24, along=16, cap_rings=6):
    """A capsule about the z axis from z = 0 to z = length: (vertices, triangles), outward facing."""
    rings = []  # (z, ring radius)
    for k in range(cap_rings, 0, -1):  # bottom cap, from near the pole up to the equator
        a = 0.5 * math.pi * k / cap_rings
        rings.append((-radius * math.sin(a), radius * math.cos(a)))
    for k in range(along + 1):
        rings.append((length * k / along, radius))
    for k in range(1, cap_rings + 1):
        a = 0.5 * math.pi * k / cap_rings
        rings.append((length + radius * math.sin(a), radius * math.cos(a)))
    verts = [(0.0, 0.0, -radius)]
    for z, r in rings:
        if r < 1e-9:
            continue
        for j in range(around):
            t = 2 * math.pi * j / around
            verts.append((r * math.cos(t), r * math.sin(t), z))
    verts.append((0.0, 0.0, length + radius))
    ring_count = (len(verts) - 2) // around
    tris = []
    for j in range(around):  # bottom pole fan, facing -z
        tris.append((0, 1 + (j + 1) % around, 1 + j))
    for k in range(ring_count - 1):
        a, b = 1 + k * around, 1 + (k + 1) * around
        for j in range(around):
            j1 = (j + 1) % around
            tris.append((a + j, a + j1, b + j1))
            tris.append((a + j, b + j1, b + j))
    top, last = len(verts) - 1, 1 + (ring_count - 1) * around
    for j in range(around):
        tris.append((last + j, last + (j + 1) % around, top))
    return verts, tris


def write_obj(path, verts, tris, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        for v in verts:
            f.write("v %.4f %.4f %.4f\n" % v)
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def norm(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def add(a, b, s=1.0):
    return tuple(x + s * y for x, y in zip(a, b))


def mean(pts):
    return tuple(sum(p[i] for p in pts) / len(pts) for i in range(3))


def r3(p):
    return [round(x, 3) for x in p]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "profile-example")
    os.makedirs(out, exist_ok=True)

    # Upper bone: the capsule's (x, y, z) to world (x, -40 - z, y), a rotation, so that it runs
    # from y = -40 down to -300.
    R1, L1 = 12.0, 260.0
    v, t = capsule(R1, L1)
    v1 = [(x, -40.0 - z, y) for x, y, z in v]
    write_obj(os.path.join(out, "upper.obj"), v1, t, "upper bone: capsule r 12 mm, y from -40 to -300 (generate_profile_example.py)")

    # Lower bone: capsule along x, (x, y, z) -> (-60 + z, -340 + x, y): a rotation, faces stay outward.
    R2, L2 = 15.0, 90.0
    v, t = capsule(R2, L2)
    v2 = [(-60.0 + z, -340.0 + x, y) for x, y, z in v]
    write_obj(os.path.join(out, "lower.obj"), v2, t, "lower bone: capsule r 15 mm, along x from -60 to 30 at y = -340 (generate_profile_example.py)")

    # Origin: 8 points around the posterior face of the upper bone at y = -80, spanning 0.6 rad
    # around and 12 mm up and down; written OFF mm outside, snapped to radius R1.
    def on_upper(phi, y, r):
        return (r * math.cos(phi), y, r * math.sin(phi))

    origin, origin_snapped = [], []
    for j in range(8):
        s = 2 * math.pi * j / 8
        phi, y = math.pi + 0.6 * math.cos(s), -80.0 + 12.0 * math.sin(s)
        origin.append(on_upper(phi, y, R1 + OFF))
        origin_snapped.append(on_upper(phi, y, R1))

    # Insertion: 8 points on the lower bone's posterior cap (centre (-60, -340, 0)) around the
    # posterior-upper direction n (mostly up), a cap of half-angle 0.45 rad.
    c2 = (-60.0, -340.0, 0.0)
    n = norm((-0.6, 1.0, 0.0))
    e1 = norm((1.0, 0.6, 0.0))  # in the tangent plane, perpendicular to n
    e2 = (0.0, 0.0, 1.0)
    insertion, insertion_snapped = [], []
    for j in range(8):
        s = 2 * math.pi * j / 8
        a = 0.45
        d = norm(add(add(n, e1, math.tan(a) * math.cos(s)), e2, math.tan(a) * math.sin(s)))
        insertion.append(add(c2, d, R2 + OFF))
        insertion_snapped.append(add(c2, d, R2))

    # Axial: from the snapped origin's centroid, backwards and down behind the upper bone, to the
    # snapped insertion's centroid from above (about 30 degrees off the loop's normal n).
    o, i = mean(origin_snapped), mean(insertion_snapped)
    axial = [o, (-30.0, -130.0, 0.0), (-45.0, -200.0, 0.0), (-55.0, -265.0, 0.0), i]

    # Middle: the belly, an ellipse 22 x 16 mm about the axial point at y = -200, in the plane
    # perpendicular to the axial direction there (close to vertical), the wide axis across (z).
    mc = (-45.0, -200.0, 0.0)
    tdir = norm((-15.0 + -5.0, -135.0, 0.0))
    a1 = (0.0, 0.0, 1.0)
    a2 = norm((tdir[1], -tdir[0], 0.0))
    middle = [add(add(mc, a1, 22.0 * math.cos(2 * math.pi * j / 10)), a2, 16.0 * math.sin(2 * math.pi * j / 10)) for j in range(10)]

    doc = {
        "type": "profiles",
        "units": "mm",
        "name": "profile example (synthetic soleus-like sketch on capsule bones)",
        "origin": [r3(p) for p in origin],
        "insertion": [r3(p) for p in insertion],
        "axial": [r3(p) for p in axial],
        "middle": [r3(p) for p in middle],
        "bones": ["upper.obj", "lower.obj"],
        "fit": {"degree": [1, 2, 2]},
    }
    with open(os.path.join(out, "profiles.json"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
