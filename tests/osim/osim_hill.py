"""hill.hpp against OpenSim 4.6 (PyPI) itself: every default of HillParameters equals what a
default-constructed Thelen2003Muscle reports, and bsolid's active force-length, passive
force-length and force-velocity curves equal the ones Thelen2003Muscle.printCurveToCSVFile writes
(values and slopes), except above 0.95 F_len on the lengthening side, where OpenSim extrapolates
linearly (checked to be so, and that bsolid stays below F_len there)."""
import argparse
import csv
import json
import os
import subprocess
import sys

import osimenv
from osimenv import check

p = argparse.ArgumentParser()
p.add_argument("--probe", required=True)
p.add_argument("--venv", required=True)
p.add_argument("--work", required=True)
a = p.parse_args()
os.makedirs(a.work, exist_ok=True)


reference = json.loads(osimenv.run(a.venv, r"""
import json, sys
import opensim as osim
m = osim.Thelen2003Muscle()
for curve in range(4):  # active FL, passive FL, force-velocity, tendon: CSVs named after the curve
    m.printCurveToCSVFile(curve, sys.argv[1] + "/")
print(json.dumps({"gamma": m.get_KshapeActive(), "k_pe": m.get_KshapePassive(),
                  "e0": m.get_FmaxMuscleStrain(), "a_f": m.get_Af(), "f_len": m.get_Flen(),
                  "v_max": m.get_max_contraction_velocity(),
                  "tau_act": m.get_activation_time_constant(),
                  "tau_deact": m.get_deactivation_time_constant(),
                  "FmaxTendonStrain": m.get_FmaxTendonStrain()}))
""", a.work).splitlines()[-1])
print("OpenSim Thelen2003Muscle defaults:", reference)
ours = json.loads(subprocess.run([a.probe], capture_output=True, text=True, check=True).stdout)
print("bsolid HillParameters defaults:", ours)
for key, value in ours.items():
    # Both are decimal constants typed into source code: equal to the last bit.
    check(value == reference[key], f"{key}: bsolid {value}, OpenSim {reference[key]}")
check(reference["FmaxTendonStrain"] == 0.04, "FmaxTendonStrain (documented in hill.hpp) changed")


def rows(name):
    with open(os.path.join(a.work, f"_{name}.csv")) as f:
        r = list(csv.reader(f))
    return [list(map(float, x)) for x in r[1:]]


fl, fpe, fv = rows("FiberActiveForceLength"), rows("FiberPassiveForceLength"), rows("FiberForceVelocity")
v_max = reference["v_max"]
lines = [f"fl {l!r}" for l, *_ in fl] + [f"fpe {l!r}" for l, *_ in fpe]
# OpenSim's dlceN is the velocity in units of V_max optimal lengths per second.
lines += [f"fv {v * v_max!r} {act!r}" for act, _, v, *_ in fv]
probe_in = os.path.join(a.work, "probe.txt")
with open(probe_in, "w") as f:
    f.write("\n".join(lines) + "\n")
values = [list(map(float, s.split())) for s in
          subprocess.run([a.probe, probe_in], capture_output=True, text=True, check=True).stdout.splitlines()]
check(len(values) == len(lines), f"probe answered {len(values)} of {len(lines)} lines")

# OpenSim prints 6 significant digits, abscissae included: a value differs by up to 5e-6 of itself
# plus the slope times 5e-6 of the abscissa (|x| <= 2.4 here); twice that as the tolerance. Slopes
# likewise, with the curvature (bounded by 20x the slope for these exponentials over 0.05-wide
# steps) standing in for the slope's slope.
def close(ours_v, theirs_v, slope, x):
    return abs(ours_v - theirs_v) <= 2 * (5e-6 * abs(theirs_v) + 5e-6 * max(abs(x), 1) * abs(slope)) + 1e-12


worst = {"fl": 0.0, "fpe": 0.0, "fv": 0.0}
i = 0
for name, table in (("fl", fl), ("fpe", fpe)):
    for x, f, df in table:
        ov, od = values[i]
        i += 1
        check(close(ov, f, df, x), f"{name}({x}): bsolid {ov}, OpenSim {f}")
        check(close(od, df, 20 * max(abs(df), 1), x), f"{name}'({x}): bsolid {od}, OpenSim {df}")
        worst[name] = max(worst[name], abs(ov - f))
extrapolated = 0
for act, fal, v, f, df in fv:
    ov, od = values[i]
    i += 1
    if f > 0.95 * reference["f_len"]:
        # OpenSim's straight continuation lies above bsolid's hyperbola, which stays below F_len.
        extrapolated += 1
        check(ov <= f + 1e-5 and ov < reference["f_len"], f"fv({v}, {act}): bsolid {ov}, OpenSim {f}")
        continue
    # df is per unit dlceN; bsolid's slope is per optimal length per second.
    check(close(ov, f, df, v), f"fv({v}, {act}): bsolid {ov}, OpenSim {f}")
    if abs(v) > 1e-3 and ov > 0:  # the slope jumps at v = 0 and at the maximum shortening velocity
        check(close(od * v_max, df, 20 * max(abs(df), 1), v), f"fv'({v}, {act}): bsolid {od * v_max}, OpenSim {df}")
    worst["fv"] = max(worst["fv"], abs(ov - f))
print(f"curves: {len(fl)} fl, {len(fpe)} fpe, {len(fv) - extrapolated} fv points compared "
      f"({extrapolated} fv points in OpenSim's linear extrapolation); largest value differences {worst}")
osimenv.finish("osim_hill")
