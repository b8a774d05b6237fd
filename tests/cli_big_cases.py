"""The big cases of issue 28 (bench/big_cases.py), at a size a test can run, for correctness only
(their times are in bench/big_cases.sh): bsinfo on a multi-region solid, bsembed into a lattice
whose inversion grid is bucketed (over 4096 samples), and bssim past its frame and frame-point
limits, refused before any work with the limit and its variable named, and accepted when the
variable raises the limit."""
import json
import math
import os
import subprocess
import sys

from clitest import args, check, finish, run

a = args()
w = a.work
root = os.path.dirname(os.path.abspath(a.data))
N = 14  # control points per direction: 12^3 knot-span boxes, 37^3 inversion samples
subprocess.run([sys.executable, os.path.join(root, "bench", "big_cases.py"), w, "--n", str(N),
                "--frames", "2001"], check=True)
envelope, regions, inner = (os.path.join(w, n) for n in ("envelope.json", "regions.json", "inner.json"))
block = os.path.join(a.data, "block-muscle.json")

# bsinfo: the two regions, each proven fold-free; the big one's measures are those of the same
# solid on its own (the same certificate, not a sum or a bound over the file).
code, out, _ = run(a, "bsinfo", regions, "--json")
info = json.loads(out)
single = json.loads(run(a, "bsinfo", envelope, "--json")[1])
deep = info["regions"][0]
check([r["name"] for r in info["regions"]] == ["deep", "superficial"], f"regions {info['regions']}")
keys = ("volume", "detJ_certified_min", "detJ_certified_max", "detJ_min", "detJ_max", "sign")
check(all(deep[k] == single[k] for k in keys),
      f"the region alone measures the same: {[(deep[k], single[k]) for k in keys]}")
# The bent box's volume in closed form, 14016 - 192 * integral (1 - 0.3 w) cos 3w dw (bench/
# big_cases.py): 0.05% covers the quadratic spline's error on sin 3w over 12 spans (~2e-4 here).
closed_form = 14016 - 192 * (math.sin(3) / 3 - 0.3 * (math.sin(3) / 3 + (math.cos(3) - 1) / 9))
check(abs(deep["volume"] - closed_form) < 5e-4 * closed_form,
      f"volume {deep['volume']} against {closed_form:.6g} mm^3")
check("no fold (proven)" in run(a, "bsinfo", regions)[1], "both regions proven fold-free")

# bsembed into the 14^3 envelope and back through bsdeform: the unchanged envelope reproduces the
# model to 1e-9 mm (the inversion solves to rounding; JSON keeps 17 digits), every point inside.
nested, back = os.path.join(w, "nested.json"), os.path.join(w, "back.json")
code, out, _ = run(a, "bsembed", inner, "--in", envelope, "-o", nested)
check("solid, 45 points" in out and "outside" not in out, f"bsembed summary:\n{out}")
run(a, "bsdeform", nested, "--outer", envelope, "-o", back)
q0 = json.load(open(inner))["control_points"]
q1 = json.load(open(back))["control_points"]
err = max(math.dist(p, q) for p, q in zip(q0, q1))
check(len(q0) == len(q1) and err < 1e-9, f"the model comes back through its envelope: {err:.3g} mm")

# bssim: 2001 frames pass the default limit of 2000 frames: refused at /frame_every, exit 1,
# before any step, nothing written.
pvd = os.path.join(w, "run.pvd")
code, _, err = run(a, "bssim", block, "--sim", os.path.join(w, "frames.json"), "-o", pvd, expect_ok=False)
check(code == 1 and "at /frame_every" in err and "2001 frames exceed the limit of 2000" in err
      and "BSOLID_MAX_FRAMES" in err and not os.path.exists(pvd)
      and not os.path.exists(os.path.join(w, "run_0000.vtu")), f"2001 frames refused:\n{err}")


def bssim_with(env, frames, name):
    sim = os.path.join(w, name + ".json")
    with open(sim, "w") as f:
        json.dump({"type": "simulation", "duration": 0.001 * (frames - 1), "dt": 0.001,
                   "frame_every": 0.001, "excitation": 1}, f)
    target = os.path.join(w, name + ".pvd")
    cmd = [os.path.join(a.bin, "bssim"), block, "--sim", sim, "-o", target, "-q"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env={**os.environ, **env})
    return r.returncode, r.stderr, target


# The variable moves the limit either way: 21 frames under a limit of 20 refused, of 21 run.
code, err, target = bssim_with({"BSOLID_MAX_FRAMES": "20"}, 21, "lowered")
check(code == 1 and "21 frames exceed the limit of 20 (set BSOLID_MAX_FRAMES" in err
      and not os.path.exists(target), f"21 frames under a limit of 20:\n{err}")
code, err, target = bssim_with({"BSOLID_MAX_FRAMES": "21"}, 21, "raised")
listed = open(target).read().count("<DataSet") if os.path.exists(target) else 0
check(code == 0 and listed == 21, f"21 frames under a limit of 21: exit {code}, {listed} listed\n{err}")

# The frame-point limit counts each frame's volume mesh: the block's 1 x 1 x 4 spans give
# 5 x 5 x 17 = 425 points a frame, so 21 frames are 8925 points.
code, err, target = bssim_with({"BSOLID_MAX_FRAME_POINTS": "8924"}, 21, "points")
check(code == 1 and "8925 mesh points over all frames exceed the limit of 8924" in err
      and "BSOLID_MAX_FRAME_POINTS" in err and not os.path.exists(target),
      f"8925 frame points under a limit of 8924:\n{err}")
code, err, target = bssim_with({"BSOLID_MAX_FRAME_POINTS": "8925"}, 21, "points-ok")
check(code == 0, f"8925 frame points under a limit of 8925:\n{err}")

finish("cli_big_cases")
