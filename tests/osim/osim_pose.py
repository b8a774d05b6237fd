"""io::read_osim and its kinematics against OpenSim 4.6 (PyPI) on the whole gait2392 model: at the
default pose and at three other poses (one with ankle_angle_r = 10 deg as the CLI takes it, two
with every coordinate at seeded random values within its range), every body's transform in ground
equals Frame::getTransformInGround to 1e-9 m (translation) and 1e-12 (rotation entries); every
muscle's active path points equal the ones GeometryPath::getCurrentPath places (1e-9 m) and its
length equals getLength (1e-9 m), so conditional and moving points are on and off and where
OpenSim has them; the moment arms of soleus_r (ankle), rect_fem_r (knee, moving points),
semimem_r (knee, a conditional point) and glut_max1_r (hip) agree with computeMomentArm within 1%
(the acceptance bound of the issue; measured ~1e-8 relative) over 9 values across the range, and so
does the geometric moment arm (r x u) . k about the ankle and hip axes (the knee, which also
translates, has none and says so)."""
import argparse
import json
import math
import os
import random
import subprocess
import sys

import osimenv
from osimenv import check

p = argparse.ArgumentParser()
p.add_argument("--bsosim", required=True)
p.add_argument("--venv", required=True)
p.add_argument("--shared-data", required=True)
p.add_argument("--work", required=True)
a = p.parse_args()
os.makedirs(a.work, exist_ok=True)
model = osimenv.gait2392(a.shared_data, "osim_pose")


OPENSIM = r"""
import json, sys
import opensim as osim
model_path, request = sys.argv[1], json.load(open(sys.argv[2]))
osim.ModelVisualizer.addDirToGeometrySearchPaths(request["geometry"])
m = osim.Model(model_path)
s = m.initSystem()
cs = m.getCoordinateSet()
out = {"coordinates": {c.getName(): {"default": c.getDefaultValue(), "range": [c.getRangeMin(), c.getRangeMax()],
                                     "rotational": c.getMotionType() == 1} for c in cs}, "poses": []}
def at(values):
    for c in cs:
        c.setValue(s, values.get(c.getName(), c.getDefaultValue()), False)
    m.realizePosition(s)
for pose in request["poses"]:
    at(pose)
    bodies = {}
    for b in list(m.getBodySet()) + [m.getGround()]:
        t = b.getTransformInGround(s)
        r = t.R().asMat33()
        bodies[b.getName()] = {"rotation": [[r.get(i, j) for j in range(3)] for i in range(3)],
                               "translation": [t.p()[i] for i in range(3)]}
    muscles = {}
    for mu in m.getMuscles():
        gp = mu.getGeometryPath()
        path = gp.getCurrentPath(s)
        pts = []
        for i in range(path.getSize()):
            g = path.get(i).getLocationInGround(s)
            pts.append([path.get(i).getName(), [g[0], g[1], g[2]]])
        muscles[mu.getName()] = {"length": gp.getLength(s), "path": pts}
    out["poses"].append({"bodies": bodies, "muscles": muscles})
sweeps = []
for muscle, coord in request["sweeps"]:
    mu, c = m.getMuscles().get(muscle), cs.get(coord)
    rows = []
    for v in request["sweep_values"][coord]:
        at({coord: v})
        rows.append([v, mu.computeMomentArm(s, c)])
    sweeps.append(rows)
out["sweeps"] = sweeps
print(json.dumps(out))
"""

# OpenSim first for the coordinates' ranges and kinds, then the poses from them.
def opensim(request):
    path = os.path.join(a.work, "request.json")
    with open(path, "w") as f:
        json.dump(request, f)
    return json.loads(osimenv.run(a.venv, OPENSIM, model, path).splitlines()[-1])


geometry = os.path.join(os.path.dirname(model), "Geometry")
coords = opensim({"geometry": geometry, "poses": [], "sweeps": [], "sweep_values": {}})["coordinates"]
rng = random.Random(2392)
poses = [{}, {"ankle_angle_r": math.radians(10)}]
for _ in range(2):
    # Within the middle 90% of each range: away from the ends, where nothing is special anyway.
    poses.append({n: lo + (hi - lo) * rng.uniform(0.05, 0.95) for n, c in coords.items()
                  for lo, hi in [c["range"]]})
sweeps = [("soleus_r", "ankle_angle_r"), ("rect_fem_r", "knee_angle_r"), ("semimem_r", "knee_angle_r"),
          ("glut_max1_r", "hip_flexion_r")]
# 9 values over each range, each nudged off the even grid so that no central difference straddles
# a conditional point's switch exactly.
sweep_values = {c: [lo + (hi - lo) * (k + 0.5) / 9 for k in range(9)]
                for _, c in sweeps for lo, hi in [coords[c]["range"]]}
ref = opensim({"geometry": geometry, "poses": poses, "sweeps": sweeps, "sweep_values": sweep_values})


def bsosim(values, *extra):
    cmd = [a.bsosim, model, "--json", *extra]
    for n, v in values.items():
        # The CLI takes degrees for rotational coordinates, as OpenSim's GUI shows them.
        cmd += ["--coordinate", f"{n}={math.degrees(v) if coords[n]['rotational'] else v!r}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{r.stderr}")
    return json.loads(r.stdout)


muscle_names = sorted(ref["poses"][0]["muscles"])
worst = {"translation": 0.0, "rotation": 0.0, "point": 0.0, "length": 0.0, "moment_arm_rel": 0.0}
for k, (pose, theirs) in enumerate(zip(poses, ref["poses"])):
    args = [x for n in muscle_names for x in ("--muscle", n)]
    ours = bsosim(pose, *args)
    for n, v in pose.items():
        # 1e-12 rad: the value went through degrees and back.
        check(abs(ours["coordinates"][n] - v) <= 1e-12, f"pose {k}: {n} = {ours['coordinates'][n]}, given {v}")
    check(set(ours["bodies"]) == set(theirs["bodies"]), f"pose {k}: bodies {sorted(ours['bodies'])}")
    for b, t in theirs["bodies"].items():
        o = ours["bodies"][b]
        dt = max(abs(x - y) for x, y in zip(o["translation"], t["translation"]))
        dr = max(abs(x - y) for ro, rt in zip(o["rotation"], t["rotation"]) for x, y in zip(ro, rt))
        worst["translation"] = max(worst["translation"], dt)
        worst["rotation"] = max(worst["rotation"], dr)
        check(dt <= 1e-9, f"pose {k}: body {b} translation off by {dt} m")
        check(dr <= 1e-12, f"pose {k}: body {b} rotation off by {dr}")
    for mname in muscle_names:
        t, o = theirs["muscles"][mname], ours["muscles"][mname]
        active = [(q["name"], q["ground"]) for q in o["path"] if q["active"]]
        if not check([n for n, _ in active] == [n for n, _ in t["path"]],
                     f"pose {k}: {mname} active points {[n for n, _ in active]}, OpenSim {[n for n, _ in t['path']]}"):
            continue
        for (n, g), (_, tg) in zip(active, t["path"]):
            d = math.dist(g, tg)
            worst["point"] = max(worst["point"], d)
            check(d <= 1e-9, f"pose {k}: {mname} point {n} off by {d} m")
        dl = abs(o["length"] - t["length"])
        worst["length"] = max(worst["length"], dl)
        check(dl <= 1e-9, f"pose {k}: {mname} length {o['length']}, OpenSim {t['length']}")

worst["geometric_rel"] = 0.0
for (mname, c), rows in zip(sweeps, ref["sweeps"]):
    for v, theirs in rows:
        j = bsosim({c: v}, "--muscle", mname, "--moment-arm", c)["muscles"][mname]
        ours, geometric = j["moment_arm"][c], j["geometric_moment_arm"][c]
        rel = abs(ours - theirs) / max(abs(theirs), 1e-3)  # relative; 1 mm floor for near-zero arms
        worst["moment_arm_rel"] = max(worst["moment_arm_rel"], rel)
        check(rel <= 0.01, f"{mname} about {c} at {v}: {ours} m, OpenSim {theirs} m")
        if c == "knee_angle_r":  # the knee also translates: no single axis, said so
            check(isinstance(geometric, str) and "translation" in geometric, f"knee geometric: {geometric}")
            continue
        rel = abs(geometric - theirs) / max(abs(theirs), 1e-3)
        worst["geometric_rel"] = max(worst["geometric_rel"], rel)
        check(rel <= 0.01, f"{mname} about {c} at {v}: geometric {geometric} m, OpenSim {theirs} m")
print(f"{len(poses)} poses x {len(ref['poses'][0]['bodies'])} bodies x {len(muscle_names)} muscles; "
      f"{sum(len(r) for r in ref['sweeps'])} moment arms; largest differences {worst}")
osimenv.finish("osim_pose")
