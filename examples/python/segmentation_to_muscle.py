#!/usr/bin/env python3
"""A muscle from a segmentation, in Python: load a label map with nibabel, fit a B-spline solid to
one label, measure it, trace fibres, write the outputs and render a picture off screen (pyvista).

    python examples/python/segmentation_to_muscle.py SEG.nii.gz --label 88 -o out/

With no arguments it uses ../shared/data/totalsegmentator-abdomen/example_seg.nii.gz (label 86, the
left autochthon muscle) when present. Needs: bsolid (pip install .), nibabel; pyvista for the picture."""
import argparse
import os
import pathlib
import sys

import nibabel as nib
import numpy as np

import bsolid

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT = HERE.parents[1].parent / "shared" / "data" / "totalsegmentator-abdomen" / "example_seg.nii.gz"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("segmentation", nargs="?", default=str(DEFAULT))
    ap.add_argument("--label", type=int, default=86)
    ap.add_argument("-o", "--out", default="muscle-out")
    ap.add_argument("--no-picture", action="store_true")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    img = nib.load(a.segmentation)
    labels = np.asanyarray(img.dataobj)  # (i, j, k) voxels, as stored
    print(f"{a.segmentation}: {labels.shape} voxels, voxel size {img.header.get_zooms()[:3]} mm")

    name = os.path.basename(a.segmentation)
    # allow_folds: a fit the certificate does not prove fold-free is returned (by default it raises
    # DataError), so that this script can refit it below.
    fit = bsolid.fit_labels(labels, img.affine, label=a.label, name=name, allow_folds=True)
    for note in fit.notes:
        print("note   ", note)
    cert = fit.solid.certify()
    for warning in fit.warnings:
        # Warnings come back instead of being printed: here the field of view cutting the muscle.
        print("WARNING", warning)
    if not cert["fold_free"]:
        # The fit certifies and untangles its own result; should a fold remain, say where, and try
        # fewer control points, which follow the voxels' jaggedness less.
        print("WARNING", cert["description"])
        control = tuple(max(c - 2, d + 1) for c, d in zip(fit.solid.distinct, fit.solid.degrees))
        print(f"refit   with {control[0]} x {control[1]} x {control[2]} control points")
        # Without allow_folds: should this one fold too, it raises DataError saying where.
        fit = bsolid.fit_labels(labels, img.affine, label=a.label, name=name, control=control)
        cert = fit.solid.certify()
    s = fit.solid
    m = s.mass_properties(density=1.056e-3)  # g/mm^3
    r = fit.report
    print(f"solid   {s.distinct} control points, degrees {s.degrees}, {len(fit.contours)} contours")
    print(f"volume  {abs(m['volume']):.0f} mm^3 (voxels {r['source_volume']:.0f} mm^3), "
          f"mass {m['mass']:.1f} g, centroid {np.round(m['centroid'], 1)} mm")
    print(f"surface Hausdorff {r['surface_hausdorff']:.2f} mm, RMS {r['surface_rms']:.2f} mm "
          f"to {r['surface_what']}")
    print(f"fold    {cert['description']}")

    fibres = s.fibres(count=300)
    arch = fibres.architecture()
    print(f"fibres  {fibres.count}, length {arch['fibre_length']['mean']:.1f} mm, "
          f"pennation {arch['pennation_deg']['mean']:.1f} deg, PCSA {arch['pcsa']:.0f} mm^2")

    s.write(out / "muscle.vtu", out / "muscle.json", out / "muscle.bezier.vtu")
    fibres.write([out / "fibres.vtp"])
    print(f"wrote   {out}/muscle.vtu muscle.json muscle.bezier.vtu fibres.vtp")

    if a.no_picture:
        return 0
    if not os.environ.get("DISPLAY"):
        # PyPI's VTK renders without a display through EGL; asking for it first skips a warning
        # about the missing X server.
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    try:
        import pyvista as pv
    except ImportError:
        print("picture skipped: pyvista is not installed (pip install pyvista)")
        return 0
    pv.OFF_SCREEN = True
    p = pv.Plotter(off_screen=True, window_size=(900, 900))
    p.add_mesh(s.to_pyvista().extract_surface(algorithm="dataset_surface"), scalars="JacobianDeterminant", opacity=0.35,
               cmap="viridis", scalar_bar_args={"title": "det J (mm^3)"})
    p.add_mesh(fibres.to_pyvista(), scalars="PennationAngle", cmap="plasma", line_width=2,
               scalar_bar_args={"title": "pennation (deg)"})
    p.view_isometric()
    p.screenshot(str(out / "muscle.png"))
    print(f"picture {out}/muscle.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
