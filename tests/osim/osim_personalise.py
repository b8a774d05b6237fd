"""Personalised gait2392 models in OpenSim 4.6 (PyPI), one per shipped map (data/maps/): a bsfit
--labels report naming every label of the map on both sides (MuscleMap's left_erector_spinae, ...;
TotalSegmentator's autochthon_left, ...) with made-up volumes, plus a refused label and one the map
lacks, goes through bsosim --personalise --into. OpenSim loads each copy and initSystem runs; it has
the same bodies, joints, coordinates, forces and markers, and every element of the file is still
there with the same attributes and text but for the changed forces (ElementTree, in order). Each
mapped muscle's getMaxIsometricForce equals PCSA x 60 N/cm^2 computed here from OpenSim's own
getOptimalFiberLength and getPennationAngleAtOptimalFiberLength of the original model, a label over
several muscles split by their original getMaxIsometricForce, to 1e-9 relative (17 digits are
written; the bound leaves room for a different order of the operations); every other muscle,
the refused label's included, keeps its force exactly."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import osimenv
from osimenv import check, run_tool

p = argparse.ArgumentParser()
for name in ("--bin", "--venv", "--shared-data", "--work", "--maps"):
    p.add_argument(name, required=True)
a = p.parse_args()
os.makedirs(a.work, exist_ok=True)
model = osimenv.gait2392(a.shared_data, "osim_personalise")


OPENSIM = r"""
import json, sys
import opensim as osim
osim.ModelVisualizer.addDirToGeometrySearchPaths(sys.argv[2])
out = {}
for key, path in (("original", sys.argv[1]),) + tuple(("copy:" + p, p) for p in sys.argv[3:]):
    m = osim.Model(path)
    m.initSystem()
    muscles = {}
    for i in range(m.getMuscles().getSize()):
        mu = m.getMuscles().get(i)
        muscles[mu.getName()] = [mu.getMaxIsometricForce(), mu.getOptimalFiberLength(),
                                 mu.getPennationAngleAtOptimalFiberLength(), mu.getTendonSlackLength()]
    out[key] = {"muscles": muscles,
                "counts": [m.getBodySet().getSize(), m.getJointSet().getSize(),
                           m.getCoordinateSet().getSize(), m.getForceSet().getSize(),
                           m.getMarkerSet().getSize(), m.getConstraintSet().getSize()]}
print(json.dumps(out))
"""

# The label names as each segmentation writes them, from the map's rows: MuscleMap puts the side
# first (left_erector_spinae), TotalSegmentator last (autochthon_left).
SIDED = {"gait2392-musclemap.csv": lambda base, side: f"{side}_{base}",
         "gait2392-totalsegmentator.csv": lambda base, side: f"{base}_{side}"}
outputs, expected = [], {}
for map_name, sided in SIDED.items():
    map_file = os.path.join(a.maps, map_name)
    rows = {}
    with open(map_file) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            rows.setdefault(row["label"], []).append(row["muscle"])
    labels, volumes = [], {}
    for i, base in enumerate(sorted(rows)):
        for side in ("left", "right"):
            name = sided(base, side)
            volume = 50000.0 + 1000 * len(labels)  # mm^3, one per label
            labels.append({"label": len(labels) + 1, "name": name, "status": "fitted", "volume": volume})
            volumes[name] = (volume * 1e-9, [m + "_" + side[0] for m in rows[base]])
    # The first label refused (its muscles keep their forces), and a label the map lacks.
    refused = labels[0]
    refused.update(status="refused", why="folded")
    del refused["volume"]
    del volumes[refused["name"]]
    labels.append({"label": 999, "name": "liver", "status": "fitted", "volume": 1.5e6})
    report = os.path.join(a.work, map_name.replace(".csv", "-fit.json"))
    with open(report, "w") as f:
        json.dump({"units": "mm", "labels": labels}, f)
    out = os.path.join(a.work, map_name.replace(".csv", ".osim"))
    j = json.loads(run_tool(os.path.join(a.bin, "bsosim"), model, "--personalise", report, "--map", map_file,
                       "--into", out, "--json"))
    check(any(u["label"] == "liver" for u in j["unused_labels"]), f"{map_name}: liver reported unused")
    check(all(not m["cut_by_field_of_view"] for m in j["muscles"]), f"{map_name}: nothing cut")
    no_label = [u["muscle"] for u in j["unchanged"] if u["why"] == "no label in the map"]
    print(f"{map_name}: {len(j['muscles'])} muscles personalised, {len(no_label)} without a label: {' '.join(no_label)}")
    outputs.append(out)
    expected[out] = (volumes, j)

ref = json.loads(osimenv.run(a.venv, OPENSIM, model, os.path.join(os.path.dirname(model), "Geometry"),
                             *outputs).splitlines()[-1])
orig = ref["original"]["muscles"]
check(len(orig) == 92, f"gait2392 has 92 muscles in OpenSim: {len(orig)}")
for out in outputs:
    copy = ref["copy:" + out]
    what = os.path.basename(out)
    check(copy["counts"] == ref["original"]["counts"], f"{what}: counts {copy['counts']} != {ref['original']['counts']}")
    check(set(copy["muscles"]) == set(orig), f"{what}: the same muscles")
    volumes, report = expected[out]
    want = {}
    for name, (v, muscles) in volumes.items():
        total = sum(orig[m][0] for m in muscles)
        for m in muscles:
            _, length, pennation, _ = orig[m]
            want[m] = v * orig[m][0] / total * math.cos(pennation) / length * 1e4 * 60
    check(set(want) == {m["muscle"] for m in report["muscles"]}, f"{what}: bsosim changed the mapped muscles")
    worst = 0
    for name, (force, length, pennation, slack) in copy["muscles"].items():
        o = orig[name]
        check([length, pennation, slack] == o[1:], f"{what}: {name}'s other parameters changed")
        if name in want:
            rel = abs(force - want[name]) / want[name]
            worst = max(worst, rel)
            check(rel <= 1e-9, f"{what}: {name}: OpenSim {force} N, the formula {want[name]} N")
        else:
            check(force == o[0], f"{what}: {name} unmapped but {o[0]} -> {force} N")
    changed = sorted(want)
    print(f"{what}: {len(changed)} forces as the formula within {worst:.2g} relative, e.g. "
          + ", ".join(f"{m} {orig[m][0]:.0f} -> {copy['muscles'][m][0]:.0f} N" for m in changed[:4]))
    # Every element kept, in order, with its attributes and text (the forces alone changed).
    x_all, y_all = list(ET.parse(model).getroot().iter()), list(ET.parse(out).getroot().iter())
    check(len(x_all) == len(y_all), f"{what}: {len(x_all)} elements in the model, {len(y_all)} in the copy")
    differ = 0
    for x, y in zip(x_all, y_all):
        if x.tag != y.tag or x.attrib != y.attrib:
            check(False, f"{what}: element {x.tag} {x.attrib} became {y.tag} {y.attrib}")
            break
        if (x.text or "").strip() != (y.text or "").strip():
            differ += 1
            check(x.tag == "max_isometric_force", f"{what}: {x.tag} text changed")
    check(differ <= len(changed), f"{what}: {differ} texts changed for {len(changed)} forces")

osimenv.finish("osim_personalise")
