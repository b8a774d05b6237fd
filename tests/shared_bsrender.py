"""bsrender on the shared real bones (../shared/data), one section per run (--section, one ctest test
each: tests/CMakeLists.txt); exits 77 (skipped) without the data or without Xvfb.
  opensim_bones: the OpenSim tibia (metres) drawn in millimetres with --mesh-scale."""
import os
import shutil
import sys

from clitest import SKIP, args, check, finish, require_shared, run
import pngimage

a = args()
w = a.work
WHITE = (255, 255, 255)


def opensim_bones():
    tibia = require_shared(a, "opensim-bones", "tibia_r.vtp")
    png = os.path.join(w, "tibia.png")
    run(a, "bsrender", tibia, "--mesh-scale", "1000", "--view", "anterior", "--size", "160,240", "-o", png)
    img = pngimage.read(png) if os.path.exists(png) else None
    # The bone in view: neither a speck (a scale missed, metres drawn as mm) nor the whole frame.
    f = sum(1 for _, _, p in img.pixels() if p != WHITE) / (img.width * img.height) if img else 0
    check(0.02 < f < 0.8, f"the OpenSim tibia covers {f:.3f}")


if not shutil.which("Xvfb"):
    print("Xvfb is not installed (Debian package xvfb): skipped")
    sys.exit(SKIP)
os.environ.pop("DISPLAY", None)  # bsrender must find a display of its own
{"opensim_bones": opensim_bones}[a.section]()
finish(f"shared_bsrender {a.section}")
