#!/usr/bin/env python3
"""Synthetic digitised fibre sets (the "fibres" input of bsfit, docs/formats/fibres.md) whose fibre
length and pennation angle are known exactly, for testing the fibre CVSF (Sect. 5.2 of
Ng-Thow-Hing & Fiume 2002) and the architecture measures of `bsinfo --architecture`.

Python 3 standard library only; deterministic (random.Random(SEED)); run from anywhere:

    python3 data/generate_fibre_sets.py          # rewrites the three files beside this script
    python3 data/generate_fibre_sets.py --noise 0 --out /tmp   # the same muscles, noise-free

Writes
  fibres-unipennate.json  one region: a unipennate muscle, parallel straight fibres between two
                          parallel aponeuroses;
  fibres-bipennate.json   two regions, "lateral" and "medial": the mirror-image halves of a
                          bipennate muscle either side of a central tendon;
  soleus-fibres.json      three regions, "posterior", "marginal" and "anterior", after the human
                          soleus (Fig. 3-4 of the paper): curved and straight fibres of different
                          lengths and pennations, one of them fanned deep.

How the muscles are made. Every region is a sweep of one fibre curve c(s) (s the arclength, from
origin to insertion) translated across a parallelogram of attachment points:

    fibre (i, j) = O + (i / (L - 1)) A + (j / (F_i - 1)) B + c(s),   s in [0, length]

i the layer (superficial to deep along A), j the fibre in the layer (side to side along B). So every
fibre of a region is the same curve moved: all have the same length and the same end tangents, and
so does every streamline of a solid that reproduces the sweep, wherever it is seeded. The truth is
therefore a property of the region, not of the seeds, and it is exact:
  - fibre length: the length of c (a line segment or a circular arc: R times its turning angle);
  - pennation angle to the tendon (the z axis, "tendon_direction"): the angle between c'(0), c'(1)
    and z; c turns in the x-z plane from phi_start to phi_end (degrees from z);
  - attachment angle: between c'(0) (c'(1)) and the face w = 0 (w = 1), the plane spanned by A and
    B: |phi - gamma| with gamma the tilt of A from z in the x-z plane, B along y;
  - the unipennate muscle's pennation to its principal long axis of inertia: the ideal solid is a
    parallelepiped of edges A, B and length * c'(0), whose covariance is (A A^T + B B^T + E E^T) / 12
    (E = length * c'(0)); its largest eigenvector is the longest axis (computed below in closed
    form), and the angle to it is the truth for bsinfo's default line of action. For the bipennate
    muscle the mirror symmetry puts that axis on z exactly.

Each file carries this under "truth" (the reader ignores keys it does not know).

Digitiser noise: every coordinate gets Gaussian noise of NOISE_MM (0.15 mm, the accuracy of a
digitising arm at the bench), then rounding to 0.01 mm. Each fibre is digitised at 4 to 8 points,
stratified along its length (ends included, inner points jittered within their share), layers hold
different numbers of fibres (7 to 12, as serial dissections sample a region densely), and a few
fibres are written insertion to origin (listed in truth.reversed_fibres as [region, layer, fibre]),
as happens at the bench.

What the noise does to the measures (the fibre CVSF interpolates the noisy points, as the paper
does): an interpolating quadratic's end tangent takes about 2.5 times the noise over the last point
spacing, so a single fibre's end angle is off by several degrees, and a region's mean by that over
the square root of its fibre count. Over generator seeds 1 to 12 (this file's geometry and noise)
the worst errors of bsinfo --architecture against the truth were 0.35% in mean fibre length, 0.8
degrees in mean pennation angle (both ends averaged) and 1.7 degrees at a single end (the marginal
region, whose 30 mm fibres have the closest points). The files as written (SEED) measure, with
2000 fibres and the tendon as the line of action (tests/io_fibres_input.cpp prints them): lengths
within 0.2%, mean pennation within 0.9 degrees (the soleus' anterior region; 0.1 to 0.4 elsewhere),
single ends within 1.1 degrees. The noise biases angles upward: an error out of a fibre's plane
always adds to its angle. With NOISE_MM = 0 the fibres are exact up to the quadratic interpolation of
the soleus' arcs (0.3 degrees at their ends).

Overrides for tests: --noise MM, --seed N and --out FOLDER (default: beside this script).
"""
import argparse
import json
import math
import os
import random

SEED = 20020527
NOISE_MM = 0.15
HERE = os.path.dirname(os.path.abspath(__file__))


def arc(phi_start_deg, phi_end_deg, length, sign_x=1.0):
    """c(s) turning in the x-z plane from phi_start to phi_end (degrees from +z, toward sign_x * x)."""
    p0, p1 = math.radians(phi_start_deg), math.radians(phi_end_deg)

    def point(s):
        if abs(p1 - p0) < 1e-12:
            return (sign_x * s * math.sin(p0), 0.0, s * math.cos(p0))
        k = (p1 - p0) / length  # turning rate, rad per mm
        phi = p0 + k * s
        # integral of (sin phi, cos phi) ds with phi linear in s
        x = (math.cos(p0) - math.cos(phi)) / k
        z = (math.sin(phi) - math.sin(p0)) / k
        return (sign_x * x, 0.0, z)

    def tangent(s):
        phi = p0 + (p1 - p0) * s / length
        return (sign_x * math.sin(phi), 0.0, math.cos(phi))

    return point, tangent


def add(*vs):
    return tuple(sum(c) for c in zip(*vs))


def scale(a, v):
    return tuple(a * c for c in v)


def angle_deg(a, b):
    """Angle between two lines, degrees in [0, 90]."""
    dot = abs(sum(x * y for x, y in zip(a, b)))
    na = math.sqrt(sum(x * x for x in a))
    nb = math.sqrt(sum(x * x for x in b))
    return math.degrees(math.acos(min(1.0, dot / (na * nb))))


def region(rng, name, origin, A, B, fibre, length, layers, fibres_per_layer, reversed_at=()):
    """Digitised layers of one region; `fibre` = (point(s), tangent(s))."""
    point, _ = fibre
    out = []
    flipped = []
    for i in range(layers):
        F = rng.randint(*fibres_per_layer)
        layer = []
        for j in range(F):
            base = add(origin, scale(i / (layers - 1), A), scale(j / (F - 1), B))
            m = rng.randint(4, 8)
            pts = []
            for k in range(m):
                f = k / (m - 1)
                if 0 < k < m - 1:
                    f += rng.uniform(-0.3, 0.3) / (m - 1)
                p = add(base, point(f * length))
                pts.append([round(c + rng.gauss(0.0, NOISE_MM), 2) for c in p])
            if (i, j) in reversed_at:
                pts.reverse()
                flipped.append([name, i, j])
            layer.append(pts)
        out.append(layer)
    return {"name": name, "layers": out}, flipped


def region_truth(phi0, phi1, length, gamma_deg):
    return {"fibre_length": length,
            "pennation_deg_to_tendon": {"origin": phi0, "insertion": phi1, "mean": 0.5 * (phi0 + phi1)},
            "attachment_deg": {"origin": abs(phi0 - gamma_deg), "insertion": abs(phi1 - gamma_deg)}}


def principal_xz(cov_xx, cov_xz, cov_zz):
    """Unit eigenvector of the largest eigenvalue of [[xx, xz], [xz, zz]] (x, z components)."""
    tr, det = cov_xx + cov_zz, cov_xx * cov_zz - cov_xz * cov_xz
    lam = 0.5 * tr + math.sqrt(max(0.25 * tr * tr - det, 0.0))
    v = (cov_xz, lam - cov_xx) if abs(cov_xz) > 1e-15 else ((1.0, 0.0) if cov_xx >= cov_zz else (0.0, 1.0))
    n = math.hypot(*v)
    return (v[0] / n, v[1] / n), lam


def unipennate(rng):
    theta, length, layers, dz, width = 20.0, 60.0, 10, 70.0 / 9, 40.0
    fib = arc(theta, theta, length)
    A, B = (0.0, 0.0, (layers - 1) * dz), (0.0, width, 0.0)
    reg, flipped = region(rng, "unipennate", (0.0, 0.0, 0.0), A, B, fib, length, layers, (7, 9),
                          reversed_at={(1, 2), (4, 0), (6, 3)})
    # The ideal parallelepiped's longest axis (see the module comment): edges A, B, E.
    E = scale(length, fib[1](0.0))
    cxx = (A[0] ** 2 + E[0] ** 2) / 12
    cxz = (A[0] * A[2] + E[0] * E[2]) / 12
    czz = (A[2] ** 2 + E[2] ** 2) / 12
    (ax, az), lam = principal_xz(cxx, cxz, czz)
    assert lam > width ** 2 / 12, "the longest axis must lie in the x-z plane"
    axis = (ax, 0.0, az) if az > 0 else (-ax, 0.0, -az)
    pen_axis = angle_deg(fib[1](0.0), axis)
    volume = length * width * A[2] * math.sin(math.radians(theta))
    truth = region_truth(theta, theta, length, 0.0)
    truth.update({"tendon_direction": [0, 0, 1], "principal_axis": [round(c, 12) for c in axis],
                  "pennation_deg_to_principal_axis": pen_axis, "volume": volume,
                  "reversed_fibres": flipped, "noise_mm": NOISE_MM, "seed": SEED})
    return {"type": "fibres", "units": "mm", "name": "unipennate (synthetic)",
            "regions": [reg], "fit": {"degree": [2, 2, 2]}, "truth": truth}


def bipennate(rng):
    theta, length, layers, dz, width = 25.0, 50.0, 9, 9.0, 35.0
    T = length * math.sin(math.radians(theta))
    A, B = (0.0, 0.0, (layers - 1) * dz), (0.0, width, 0.0)
    lat, f1 = region(rng, "lateral", (-T, 0.0, 0.0), A, B, arc(theta, theta, length, +1.0), length, layers,
                     (7, 9), reversed_at={(2, 1)})
    med, f2 = region(rng, "medial", (T, 0.0, 0.0), A, B, arc(theta, theta, length, -1.0), length, layers,
                     (7, 9), reversed_at={(5, 4)})
    truth = region_truth(theta, theta, length, 0.0)
    # Mirror symmetry in x and the uniform extent in y make x, y, z the principal axes; z is the
    # longest (variance (A_z^2 + E_z^2) / 12 against E_x^2 / 12 + (T/2)^2 and width^2 / 12).
    ez, ex = length * math.cos(math.radians(theta)), length * math.sin(math.radians(theta))
    assert (A[2] ** 2 + ez ** 2) / 12 > max(ex ** 2 / 12 + (T / 2) ** 2, width ** 2 / 12)
    volume_half = length * width * A[2] * math.sin(math.radians(theta))
    truth.update({"tendon_direction": [0, 0, 1], "principal_axis": [0, 0, 1],
                  "pennation_deg_to_principal_axis": theta, "volume": 2 * volume_half,
                  "regions": {"lateral": dict(truth), "medial": dict(truth)},
                  "reversed_fibres": f1 + f2, "noise_mm": NOISE_MM, "seed": SEED})
    return {"type": "fibres", "units": "mm", "name": "bipennate (synthetic)",
            "regions": [lat, med], "fit": {"degree": [2, 2, 2]}, "truth": truth}


def soleus(rng):
    regions, truth_regions, flipped = [], {}, []
    # name, origin, layers, A's length and tilt gamma (deg from z in x-z), width B, fibre turning
    # phi_start -> phi_end (deg from z), its length, x sense, fibres per layer, reversed fibres
    spec = [
        ("posterior", (0.0, 0.0, 0.0), 8, 80.0, 4.0, 50.0, 30.0, 16.0, 40.0, +1.0, (9, 12), {(3, 2)}),
        ("marginal", (10.0, 53.0, 20.0), 6, 60.0, 0.0, 14.0, 12.0, 12.0, 30.0, +1.0, (6, 8), set()),
        ("anterior", (-4.0, 5.0, 10.0), 7, 70.0, -3.0, 40.0, 22.0, 30.0, 28.0, -1.0, (8, 10), {(0, 0), (4, 1)}),
    ]
    for name, origin, layers, alen, gamma, width, p0, p1, length, sx, per_layer, rev in spec:
        g = math.radians(gamma)
        A = (sx * alen * math.sin(g), 0.0, alen * math.cos(g))
        B = (0.0, width, 0.0)
        reg, f = region(rng, name, origin, A, B, arc(p0, p1, length, sx), length, layers, per_layer, rev)
        regions.append(reg)
        flipped += f
        truth_regions[name] = region_truth(p0, p1, length, gamma)
    truth = {"tendon_direction": [0, 0, 1], "regions": truth_regions, "reversed_fibres": flipped,
             "noise_mm": NOISE_MM, "seed": SEED}
    return {"type": "fibres", "units": "mm", "name": "soleus (synthetic)", "regions": regions,
            "fit": {"degree": [2, 2, 2]}, "truth": truth}


def write(folder, name, doc):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        # One fibre per line keeps the files small and diffable.
        f.write("{\n")
        keys = [k for k in doc if k != "regions"]
        for k in keys:
            f.write(f'  {json.dumps(k)}: {json.dumps(doc[k])},\n')
        f.write('  "regions": [\n')
        for r, reg in enumerate(doc["regions"]):
            f.write(f'    {{"name": {json.dumps(reg["name"])}, "layers": [\n')
            for i, layer in enumerate(reg["layers"]):
                f.write("      [\n")
                for j, fib in enumerate(layer):
                    f.write("        " + json.dumps(fib) + (",\n" if j + 1 < len(layer) else "\n"))
                f.write("      ]" + (",\n" if i + 1 < len(reg["layers"]) else "\n"))
            f.write("    ]}" + (",\n" if r + 1 < len(doc["regions"]) else "\n"))
        f.write("  ]\n}\n")
    print(f"wrote {path} ({os.path.getsize(path)} bytes)")


def main():
    global NOISE_MM, SEED
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--noise", type=float, default=NOISE_MM, help="digitiser noise, mm (sd)")
    p.add_argument("--seed", type=int, default=SEED)
    p.add_argument("--out", default=HERE, help="folder to write to")
    a = p.parse_args()
    NOISE_MM, SEED = a.noise, a.seed
    rng = random.Random(SEED)
    write(a.out, "fibres-unipennate.json", unipennate(rng))
    write(a.out, "fibres-bipennate.json", bipennate(rng))
    write(a.out, "soleus-fibres.json", soleus(rng))


if __name__ == "__main__":
    main()
