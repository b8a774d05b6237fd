"""A muscle bsolid makes, run by OpenSim 4.6 (PyPI): a soleus sketched as profile curves in the
tibia_r frame of gait2392 (around the model's own soleus origin and insertion, bowed over the
calf) is fitted by bsfit; bsosim turns its cross-section centroid curve into an 11-point path on
tibia_r and calcn_r with the solid's architecture and writes it into a copy of the model. OpenSim
loads the copy, initSystem runs, and it reads back every parameter exactly as written (1e-12
relative: 17 digits), the path points where bsosim placed them (1e-9 m), the length (1e-9 m); its
computeMomentArm about ankle_angle_r agrees with bsosim's -dL/dq within 1% at 9 angles over the
range (the issue's bound; measured ~1e-8); the muscle equilibrates at activation 0.5 (fibre force
along the tendon = tendon force within 1e-6 F_max) and a 50 ms isometric run (coordinates locked,
constant excitation 0.5) ends with finite, positive force. The model's own soleus_r stays as it was.
Then the fibre-set soleus (data/soleus-fibres.json) with soleus_r's own path (--path-from) and placed
along it (--placed): OpenSim reads back its parameters, its moment arms equal soleus_r's, it
equilibrates and runs 50 ms isometrically; the placed solid starts at soleus_r's origin."""
import argparse
import json
import math
import os
import subprocess
import sys

import osimenv
from osimenv import check, run_tool

p = argparse.ArgumentParser()
for name in ("--bin", "--venv", "--shared-data", "--work"):
    p.add_argument(name, required=True)
a = p.parse_args()
os.makedirs(a.work, exist_ok=True)
model = osimenv.gait2392(a.shared_data, "osim_muscle")


def loop(c, n, r1, r2, m):
    """m points on an ellipse (radii r1, r2) about c in the plane normal to n."""
    length = math.sqrt(sum(x * x for x in n))
    n = [x / length for x in n]
    t = [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0]
    e1 = [n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]]
    l1 = math.sqrt(sum(x * x for x in e1))
    e1 = [x / l1 for x in e1]
    e2 = [n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]]
    return [[c[i] + r1 * math.cos(2 * math.pi * j / m) * e1[i] + r2 * math.sin(2 * math.pi * j / m) * e2[i]
             for i in range(3)] for j in range(m)]


# The model's soleus_r points in the tibia_r frame at the default pose, mm (opensim-bones/soleus-path.json).
with open(os.path.join(a.shared_data, "opensim-bones", "soleus-path.json")) as f:
    sp = json.load(f)
o, ins = sp["origin_on_tibia"], sp["insertion_on_calcaneus"]
d = [ins[i] - o[i] for i in range(3)]
at = lambda t, dx: [o[0] + t * d[0] + dx, o[1] + t * d[1], o[2] + t * d[2]]  # dx < 0: posterior
profiles = {"type": "profiles", "units": "mm", "name": "soleus on gait2392 (tibia_r frame, default pose)",
            "origin": loop(o, d, 20, 14, 10), "insertion": loop(ins, d, 9, 6, 8),
            "axial": [o, at(0.2, -14), at(0.45, -22), at(0.75, -16), ins],
            "middle": loop(at(0.45, -22), d, 30, 22, 12)}
prof_path = os.path.join(a.work, "soleus-profiles.json")
with open(prof_path, "w") as f:
    json.dump(profiles, f)
solid = os.path.join(a.work, "soleus.json")
run_tool(os.path.join(a.bin, "bsfit"), prof_path, "-o", solid)
out_model = os.path.join(a.work, "gait2392-soleus_bs.osim")
ours = json.loads(run_tool(os.path.join(a.bin, "bsosim"), model, "--solid", solid, "--bodies", "tibia_r,calcn_r",
                      "--name", "soleus_bs", "--into", out_model, "--muscle", "soleus_bs", "--muscle", "soleus_r",
                      "--moment-arm", "ankle_angle_r", "--sweep", "9", "--json"))
new = ours["new_muscle"]
print("bsosim:", {k: v for k, v in new.items() if k != "section_w"})

OPENSIM = r"""
import json, sys
import opensim as osim
path, geometry = sys.argv[1], sys.argv[2]
sweep = json.loads(sys.argv[3])
name = sys.argv[4]
osim.ModelVisualizer.addDirToGeometrySearchPaths(geometry)
out = {}
m = osim.Model(path)
s = m.initSystem()
mu = osim.Millard2012EquilibriumMuscle.safeDownCast(m.getMuscles().get(name))
out["params"] = {"max_isometric_force": mu.get_max_isometric_force(),
                 "optimal_fiber_length": mu.getOptimalFiberLength(),
                 "tendon_slack_length": mu.getTendonSlackLength(),
                 "pennation_angle_at_optimal": mu.getPennationAngleAtOptimalFiberLength(),
                 "max_contraction_velocity": mu.getMaxContractionVelocity(),
                 "ignore_tendon_compliance": mu.get_ignore_tendon_compliance()}
sol = m.getMuscles().get("soleus_r")
out["soleus_r"] = [sol.getMaxIsometricForce(), sol.getOptimalFiberLength(), sol.getTendonSlackLength()]
m.realizePosition(s)
gp = mu.getGeometryPath()
cp = gp.getCurrentPath(s)
out["path"] = [[cp.get(i).getName(), [cp.get(i).getLocationInGround(s)[k] for k in range(3)]]
               for i in range(cp.getSize())]
out["length"] = gp.getLength(s)
ankle = m.getCoordinateSet().get("ankle_angle_r")
def moment_arms(muscle):
    arms = []
    for q in sweep:
        ankle.setValue(s, q, False)
        m.realizePosition(s)
        arms.append(muscle.computeMomentArm(s, ankle))
    return arms
out["moment_arms"] = moment_arms(mu)
out["soleus_r_moment_arms"] = moment_arms(sol)
# Equilibrium and a short isometric run: every coordinate locked, excitation 0.5.
m = osim.Model(path)
for c in m.getCoordinateSet():
    c.setDefaultLocked(True)
mu = osim.Millard2012EquilibriumMuscle.safeDownCast(m.getMuscles().get(name))
ctrl = osim.PrescribedController()
ctrl.addActuator(mu)
ctrl.prescribeControlForActuator(name, osim.Constant(0.5))
m.addController(ctrl)
s = m.initSystem()
mu.setActivation(s, 0.5)
m.equilibrateMuscles(s)
m.realizeDynamics(s)
out["equilibrium"] = {"fiber_length": mu.getFiberLength(s), "tendon_force": mu.getTendonForce(s),
                      "fiber_force_along_tendon": mu.getFiberForceAlongTendon(s),
                      "pennation": mu.getPennationAngle(s)}
manager = osim.Manager(m)
manager.initialize(s)
s = manager.integrate(0.05)
m.realizeDynamics(s)
out["run"] = {"time": s.getTime(), "tendon_force": mu.getTendonForce(s), "activation": mu.getActivation(s),
              "fiber_length": mu.getFiberLength(s)}
print(json.dumps(out))
"""
sweep = ours["muscles"]["soleus_bs"]["sweep"]["ankle_angle_r"]
ref = json.loads(osimenv.run(a.venv, OPENSIM, out_model, os.path.join(os.path.dirname(model), "Geometry"),
                             json.dumps([row[0] for row in sweep]), "soleus_bs").splitlines()[-1])
print("OpenSim:", {k: v for k, v in ref.items() if k not in ("path", "moment_arms")})

def same_params(mine, theirs, what):
    """Every parameter OpenSim read back is what bsosim wrote (1e-12 relative: 17 digits)."""
    for key, value in theirs.items():
        if isinstance(mine[key], bool):
            check(mine[key] == value, f"{what}{key}: bsosim {mine[key]}, OpenSim {value}")
        else:
            check(abs(mine[key] - value) <= 1e-12 * abs(value), f"{what}{key}: bsosim {mine[key]}, OpenSim {value}")


same_params(new, ref["params"], "")
# The model's soleus_r (3549 N, 0.05 m, 0.25 m in the file) is untouched.
check(ref["soleus_r"] == [ours["muscles"]["soleus_r"]["max_isometric_force"],
                          ours["muscles"]["soleus_r"]["optimal_fiber_length"],
                          ours["muscles"]["soleus_r"]["tendon_slack_length"]], f"soleus_r changed: {ref['soleus_r']}")
mine_path = [(q["name"], q["ground"]) for q in ours["muscles"]["soleus_bs"]["path"]]
check(len(mine_path) == len(ref["path"]) == 11, f"{len(mine_path)} and {len(ref['path'])} path points")
worst_point = max(math.dist(g, t) for (_, g), (_, t) in zip(mine_path, ref["path"]))
check(worst_point <= 1e-9, f"path points off by {worst_point} m")
check(abs(ours["muscles"]["soleus_bs"]["length"] - ref["length"]) <= 1e-9,
      f"length {ours['muscles']['soleus_bs']['length']}, OpenSim {ref['length']}")
worst_arm = 0
for (q, arm, _), theirs in zip(sweep, ref["moment_arms"]):
    rel = abs(arm - theirs) / max(abs(theirs), 1e-3)
    worst_arm = max(worst_arm, rel)
    check(rel <= 0.01, f"moment arm at ankle {math.degrees(q):.1f} deg: {arm} m, OpenSim {theirs} m")
eq, fmax = ref["equilibrium"], new["max_isometric_force"]
check(abs(eq["tendon_force"] - eq["fiber_force_along_tendon"]) <= 1e-6 * fmax, f"not in equilibrium: {eq}")
check(eq["tendon_force"] > 0, f"no force at activation 0.5: {eq}")
run_ = ref["run"]
check(abs(run_["time"] - 0.05) < 1e-12 and math.isfinite(run_["tendon_force"]) and run_["tendon_force"] > 0,
      f"the isometric run: {run_}")
print(f"moment arms at {len(sweep)} ankle angles: largest relative difference {worst_arm:.3g}; "
      f"path points within {worst_point:.3g} m; bsosim at the default pose {ours['muscles']['soleus_bs']['moment_arm']}")

# The fibre-set soleus (data/soleus-fibres.json, three regions digitised as layers of fibres) on
# the model's own soleus_r path: its w runs along the fibres, so the line of action is the model's
# path, copied (--path-from), and the solid is placed along it (--placed) for pictures.
fibres_input = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "soleus-fibres.json")
fs_solid = os.path.join(a.work, "soleus-fibres.json")
run_tool(os.path.join(a.bin, "bsfit"), fibres_input, "-o", fs_solid, "--allow-folds")  # the marginal region folds
fs_model = os.path.join(a.work, "gait2392-soleus_fs.osim")
placed = os.path.join(a.work, "soleus-fibres-placed.json")
fs = json.loads(run_tool(os.path.join(a.bin, "bsosim"), model, "--solid", fs_solid, "--path-from", "soleus_r",
                    "--name", "soleus_fs", "--placed", placed, "--into", fs_model, "--muscle", "soleus_fs",
                    "--muscle", "soleus_r", "--moment-arm", "ankle_angle_r", "--sweep", "9", "--json"))
fnew = fs["new_muscle"]
print("bsosim, fibre set:", {k: v for k, v in fnew.items() if k != "section_w"})
fsweep = fs["muscles"]["soleus_fs"]["sweep"]["ankle_angle_r"]
fref = json.loads(osimenv.run(a.venv, OPENSIM, fs_model, os.path.join(os.path.dirname(model), "Geometry"),
                              json.dumps([row[0] for row in fsweep]), "soleus_fs").splitlines()[-1])
print("OpenSim, fibre set:", {k: v for k, v in fref.items() if k not in ("path", "moment_arms", "soleus_r_moment_arms")})
same_params(fnew, fref["params"], "fibre set ")
# The same path as soleus_r: OpenSim's moment arms of the two agree to rounding (1e-12 m), and
# bsosim's -dL/dq within the 1%.
for (q, arm, _), theirs, sol in zip(fsweep, fref["moment_arms"], fref["soleus_r_moment_arms"]):
    check(abs(theirs - sol) <= 1e-12, f"soleus_fs and soleus_r moment arms at {q}: {theirs}, {sol}")
    check(abs(arm - theirs) <= 0.01 * max(abs(theirs), 1e-3), f"fibre set moment arm at {q}: {arm}, OpenSim {theirs}")
sol_ground = [pt["ground"] for pt in fs["muscles"]["soleus_r"]["path"]]
fs_ground = [pt["ground"] for pt in fs["muscles"]["soleus_fs"]["path"]]
check(sol_ground == fs_ground, f"soleus_fs path {fs_ground} is not soleus_r's {sol_ground}")
check(max(math.dist(g, t) for g, (_, t) in zip(fs_ground, fref["path"])) <= 1e-9, "fibre set path points off")
feq = fref["equilibrium"]
check(abs(feq["tendon_force"] - feq["fiber_force_along_tendon"]) <= 1e-6 * fnew["max_isometric_force"],
      f"fibre set not in equilibrium: {feq}")
check(feq["tendon_force"] > 0, f"fibre set: no force at activation 0.5: {feq}")
frun = fref["run"]
check(abs(frun["time"] - 0.05) < 1e-12 and math.isfinite(frun["tendon_force"]) and frun["tendon_force"] > 0,
      f"the fibre set's isometric run: {frun}")
# The placed solid: every control point at or beyond soleus_r's origin along the path (mm;
# 1e-9 mm of rounding), one on it, and the tendon (path - fibres) what bsosim wrote.
with open(placed) as f:
    placed_solid = json.load(f)
o_mm = [1000 * x for x in sol_ground[0]]
d = [sol_ground[-1][i] - sol_ground[0][i] for i in range(3)]
dl = math.sqrt(sum(x * x for x in d))
d = [x / dl for x in d]
along = [sum((q[i] - o_mm[i]) * d[i] for i in range(3)) for r in placed_solid["regions"] for q in r["control_points"]]
check(abs(min(along)) <= 1e-9 * 1000, f"placed solid starts {min(along)} mm from the origin")
check(abs(max(along) - fs["placed"]["solid_extent"]) <= 1e-6, f"placed extent {max(along)}, {fs['placed']['solid_extent']}")
print(f"fibre-set soleus on soleus_r's path: fibre length {fnew['mean_fibre_length'] * 100:.3g} cm, pennation "
      f"{math.degrees(fnew['mean_pennation']):.3g} deg, PCSA {fnew['pcsa_cm2']:.3g} cm^2, F_max "
      f"{fnew['max_isometric_force']:.4g} N, tendon slack {fnew['tendon_slack_length']:.4g} m, "
      f"isometric force at excitation 0.5 after 50 ms {frun['tendon_force']:.4g} N; belly "
      f"{fs['placed']['solid_extent']:.3g} mm of the {fs['placed']['path_span']:.3g} mm path")

osimenv.finish("osim_muscle")
