"""bssketch on the shared real bones (../shared/data) under Xvfb, one section per run (--section, one
ctest test each: tests/CMakeLists.txt); exits 77 (skipped) without the data or without Xvfb.
  opensim_bones: the OpenSim tibia in metres (--bone-scale 1000), a replay that only looks;
  gait2392:      bones from the model posed (--osim --bodies): three meshes drawn, an unknown body
                 refused."""
import os
import shutil
import sys

from clitest import SKIP, args, check, finish, require_shared, run
import pngimage

a = args()
w = a.work


def bone_pixels(png, size):
    """The fraction of the window in the bones' colour (ivory: red and blue high)."""
    return sum(1 for _, _, p in pngimage.read(png).pixels() if p[0] > 150 and p[2] > 110) / size / size


def empty_replay(name):
    path = os.path.join(w, name)
    with open(path, "w") as f:
        f.write("# StreamVersion 1.1\n")
    return path


def opensim_bones():
    tibia = require_shared(a, "opensim-bones", "tibia_r.vtp")
    shot = os.path.join(w, "opensim.png")
    run(a, "bssketch", tibia, "--bone-scale", "1000", "--view", "anterior", "--size", "300,300",
        "--play", empty_replay("empty.txt"), "--screenshot", shot, "--save", os.path.join(w, "unused.json"))
    f = bone_pixels(shot, 300) if os.path.exists(shot) else 0
    check(0.01 < f < 0.8, f"the OpenSim tibia is drawn: {f:.3f} of the window")


def gait2392():
    # gait2392's tibia_r (tibia and fibula) and calcn_r (foot) drawn in mm, 3 meshes.
    model = require_shared(a, "opensim-gait2392", "gait2392_millard2012muscle.osim")
    empty = empty_replay("empty-osim.txt")
    shot = os.path.join(w, "osim.png")
    code, out, err = run(a, "bssketch", "--osim", model, "--bodies", "tibia_r,calcn_r", "--view", "posterior",
                         "--size", "300,300", "--play", empty, "--screenshot", shot,
                         "--save", os.path.join(w, "unused-osim.json"))
    check("3 bone(s)" in err, f"--osim draws the bodies' 3 meshes:\n{err}")
    f = bone_pixels(shot, 300) if os.path.exists(shot) else 0
    check(0.01 < f < 0.8, f"the model's bones are drawn: {f:.3f} of the window")
    code, _, err = run(a, "bssketch", "--osim", model, "--bodies", "tibia_r,humerus", "--play", empty,
                       "--save", os.path.join(w, "unused-osim.json"), expect_ok=False)
    check(code == 1 and "no body \"humerus\"" in err, f"an unknown body (the model's data): exit {code}\n{err}")


if not shutil.which("Xvfb"):
    print("Xvfb is not installed (Debian package xvfb): skipped")
    sys.exit(SKIP)
os.environ.pop("DISPLAY", None)
{"opensim_bones": opensim_bones, "gait2392": gait2392}[a.section]()
finish(f"shared_bssketch {a.section}")
