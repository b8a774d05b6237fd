"""examples/python/segmentation_to_muscle.py end to end on the real TotalSegmentator NIfTI: it
fits, refits when the fit folds, writes its outputs and (with pyvista) a picture."""
import os
import subprocess
import sys

import pytest

import bsolid
from conftest import REPO, shared


def test_segmentation_example(tmp_path):
    pytest.importorskip("nibabel")
    seg = shared("totalsegmentator-abdomen", "example_seg.nii.gz")
    try:
        import pyvista  # noqa: F401
        picture = True
    except ImportError:
        picture = False
    args = [sys.executable, str(REPO / "examples" / "python" / "segmentation_to_muscle.py"), str(seg),
            "--label", "86", "-o", str(tmp_path)] + ([] if picture else ["--no-picture"])
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}  # off screen, as in CI
    p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    # Label 86 is cut by the field of view at both ends, and fits fold-free at once (proven).
    assert "WARNING: label 86 touches the image's face k = 0" in p.stdout
    assert "no fold (proven)" in p.stdout and "refit" not in p.stdout
    for name in ("muscle.vtu", "muscle.json", "muscle.bezier.vtu", "fibres.vtp"):
        assert (tmp_path / name).stat().st_size > 0, name
    # The written solid is fold-free by the certificate.
    assert bsolid.Solid.load(tmp_path / "muscle.json").certify()["sign"] == "positive"
    if picture:
        png = (tmp_path / "muscle.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000  # a drawn picture, not blank
