"""bsfit on profiles with an OpenSim model from the shared data (../shared/data), one section per
run (--section, one ctest test each: tests/CMakeLists.txt); exits 77 (skipped) without the data.
  gait2392: bones and the axial curve from gait2392 (--osim --bodies --path)."""
import json
import math
import os
import re

from clitest import args, check, finish, require_shared, run, write_json

a = args()
w = a.work


def gait2392():
    # gait2392's soleus_r: origin and insertion loops (radius 14 and 6 mm, 12 points) about its two path
    # points, across the path, snapped to the model's tibia_r and calcn_r posed at the default
    # coordinates; the path is the axial curve. Checks: the notes name the path and the posed bones;
    # the solid's axis (u = 0) starts and ends at the path points bsosim reports, to 1e-9 mm (the
    # profile CVSF interpolates its axial curve at w = 0 and 1; measured 1.2e-13 mm).
    model = require_shared(a, "opensim-gait2392", "gait2392_millard2012muscle.osim")
    _, out, _ = run(a, "bsosim", model, "--muscle", "soleus_r", "--json")
    ends = [[1000 * c for c in p["ground"]] for p in json.loads(out)["muscles"]["soleus_r"]["path"]]
    d = [q - p for p, q in zip(*ends)]
    t = [x / math.sqrt(sum(y * y for y in d)) for x in d]
    e1 = [0 - t[2] * t[0], 0 - t[2] * t[1], 1 - t[2] * t[2]]
    e1 = [x / math.sqrt(sum(y * y for y in e1)) for x in e1]
    e2 = [t[1] * e1[2] - t[2] * e1[1], t[2] * e1[0] - t[0] * e1[2], t[0] * e1[1] - t[1] * e1[0]]
    loop = lambda c, r: [[c[i] + r * (math.cos(2 * math.pi * j / 12) * e1[i] + math.sin(2 * math.pi * j / 12) * e2[i])
                          for i in range(3)] for j in range(12)]
    sol_profiles = write_json(os.path.join(w, "soleus-osim.json"), {
        "type": "profiles", "units": "mm", "origin": loop(ends[0], 14), "insertion": loop(ends[1], 6)})
    out_json = os.path.join(w, "soleus-osim-solid.json")
    # It folds as fitted where the loops lie on curved bone (issue 29, det J -1.1e4); untangling,
    # the attachment points kept, proves it fold-free. The boundary moves by at most 1.5 mm, the
    # noise of a user's pick (issue 29 lifts its picks 1.5 mm off the bone); measured 1.21 mm at the
    # same (u, v, w), 0.81 if the axis's ends were free to move, and they must not: they are
    # soleus_r's path points.
    code, out, err = run(a, "bsfit", sol_profiles, "--osim", model, "--bodies", "tibia_r,calcn_r",
                         "--path", "soleus_r", "--end-tolerance", "1", "-o", out_json)
    check("the axial curve is the path of soleus_r in gait2392_millard2012muscle.osim" in out
          and "onto tibia_r/tibia_r.vtp" in out and "onto calcn_r/foot.vtp" in out, f"--osim notes:\n{out}")
    moved = re.search(r"untangled by moving control points .*; the boundary moved at most ([0-9.e+-]+) mm", out)
    check(code == 0 and "no fold (proven)" in out and moved is not None and float(moved.group(1)) <= 1.5,
          f"soleus_r on gait2392's bones: proven fold-free, boundary moved at most 1.5 mm:\n{out}")
    if code == 0:
        s = json.load(open(out_json))
        nu, nv, nw = s["counts"]
        cp = s["control_points"]
        worst = max(max(math.dist(cp[j * nu], ends[0]), math.dist(cp[((nw - 1) * nv + j) * nu], ends[1]))
                    for j in range(nv))
        check(worst < 1e-9, f"the solid's axis ends at soleus_r's path points: off by {worst} mm")
    # The file's own axial curve is optional with --path, required without.
    code, _, err = run(a, "bsfit", sol_profiles, "-o", os.path.join(w, "no-axial.json"), expect_ok=False)
    check(code == 1 and "missing key \"axial\"" in err, f"no axial curve and no --path: exit {code}\n{err}")
    code, _, err = run(a, "bsfit", sol_profiles, "--osim", model, "--bodies", "tibia_r,femur",
                       "-o", os.path.join(w, "x.json"), expect_ok=False)
    check(code == 1 and "no body \"femur\"" in err, f"--bodies with an unknown body: exit {code}\n{err}")
    code, _, err = run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "--osim", model,
                       "--path", "soleus_r", "-o", os.path.join(w, "x.json"), expect_ok=False)
    check(code == 2 and "usage error" in err and "applies to a profiles input" in err,
          f"--path on contours is a usage error: exit {code}\n{err}")


{"gait2392": gait2392}[a.section]()
finish(f"shared_profiles {a.section}")
