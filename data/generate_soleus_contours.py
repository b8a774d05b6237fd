#!/usr/bin/env python3
"""Writes data/soleus-contours.json: a soleus-like stack of transverse contours for bsfit.

The shape is made up, not measured: a flattened, tapering, slightly curved muscle belly of the
size of an adult soleus (240 mm long, up to 80 mm wide and 28 mm thick, some 250 cm^3), cut by 25
parallel transverse slices 10 mm apart, as an MRI or CT series would be. It is meant to exercise
what real contour stacks need of the "contours" input:

- point counts that differ from slice to slice (40 to 80);
- some slices written clockwise (every fifth from slice 2) and some with their sample order
  rotated (every third from slice 1), so that the plug-in must re-orient and re-index them;
- a repeated closing point on every fourth slice (tolerated, and said in a note);
- deterministic pixel-like noise: each point moves along the section's normal by up to 0.3 mm (a
  hash of its indices, so the file is the same on every run) and is rounded to 0.1 mm.

Section i at height z_i = 10 i mm, t = i / 24, is the curve
    x = a(t) cos(th),  y = b(t) (sin(th) - 0.3 cos(th)^2),  th in [0, 2 pi),
a flattened ellipse whose sides droop backwards like the soleus' wrapping of the deep flexors,
rotated by 0.25 t rad about its centre and moved along a gently bent centre line. Its area is
pi a b exactly (the cos^2 term adds none), so the ideal volume is known: it is printed.

Usage: python3 data/generate_soleus_contours.py [output.json]   (standard library only)
"""
import json
import math
import os
import sys

SLICES = 25
SPACING = 10.0  # mm between slices
NOISE = 0.3  # mm, largest normal displacement of a point
ROUND = 1  # decimals kept (0.1 mm)


def semi_axes(t):
    """Half-width and half-thickness (mm) at height fraction t: thickest a little below the middle,
    tapering to tendon-like ends."""
    s = math.sin(math.pi * t ** 0.8)
    return 8.0 + 32.0 * s, 4.0 + 10.0 * s


def centre(t):
    """The centre line: a slight bend (8 mm sideways, 5 mm backwards over the length)."""
    return 8.0 * math.sin(math.pi * t), -5.0 * t * t


def unit_noise(i, j):
    """A deterministic value in [-1, 1] from the slice and point indices (an integer hash)."""
    h = (i * 73856093) ^ (j * 19349663) ^ 0x5BD1E995
    h = (h * 2654435761) & 0xFFFFFFFF
    h ^= h >> 15
    return (h % 20001) / 10000.0 - 1.0


def section(i):
    t = i / (SLICES - 1)
    a, b = semi_axes(t)
    cx, cy = centre(t)
    rot = 0.25 * t
    n = 40 + int(round(30 * math.sin(math.pi * t))) + (i * 7) % 11
    start = 2 * math.pi * ((i * 0.618034) % 1.0) if i % 3 == 1 else 0.0
    clockwise = i % 5 == 2
    pts = []
    for j in range(n):
        th = start + 2 * math.pi * j / n
        if clockwise:
            th = start - 2 * math.pi * j / n
        x = a * math.cos(th)
        y = b * (math.sin(th) - 0.3 * math.cos(th) ** 2)
        # outward normal from the tangent (dx, dy) of the counter-clockwise curve
        dx = -a * math.sin(th)
        dy = b * (math.cos(th) + 0.6 * math.cos(th) * math.sin(th))
        norm = math.hypot(dx, dy)
        d = NOISE * unit_noise(i, j)
        x += d * dy / norm
        y -= d * dx / norm
        xr = cx + x * math.cos(rot) - y * math.sin(rot)
        yr = cy + x * math.sin(rot) + y * math.cos(rot)
        pts.append([round(xr, ROUND), round(yr, ROUND), round(SPACING * i, ROUND)])
    if i % 4 == 0:
        pts.append(list(pts[0]))
    return pts, math.pi * a * b


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "soleus-contours.json")
    contours, areas = [], []
    for i in range(SLICES):
        pts, area = section(i)
        contours.append({"points": pts})
        areas.append(area)
    doc = {
        "type": "contours",
        "units": "mm",
        "name": "soleus (synthetic)",
        "source": "data/generate_soleus_contours.py",
        "contours": contours,
    }
    text = json.dumps(doc, separators=(",", ":"))
    # One contour per line keeps the file readable and its diffs small.
    text = text.replace('{"points":', '\n{"points":')
    with open(out, "w") as f:
        f.write(text + "\n")
    # Trapezoid rule over the exact section areas: the volume between the first and last slice.
    trapezoid = SPACING * (sum(areas) - 0.5 * (areas[0] + areas[-1]))
    print(f"wrote {out}: {SLICES} contours, {sum(len(c['points']) for c in contours)} points, "
          f"ideal volume about {trapezoid:.0f} mm^3 (trapezoid rule on the exact areas)")


if __name__ == "__main__":
    main()
