"""bsosim --personalise end to end on a toy model written here (tests/osim/osim_personalise.py checks
gait2392 and the shipped maps in OpenSim itself): bsfit --labels fits a two-label segmentation
(gluteus_maximus_right, autochthon_left), bsosim sets the mapped muscles' max_isometric_force from
that report by PCSA = V cos(alpha) / L_opt x sigma, the gluteus split 100 : 300 over glut_max1_r
and glut_max2_r by their original forces; the copy holds every element of the model with only
those forces changed; the text report names the muscles without a label; a bad map or report is
exit 1 naming the file and line (or JSON path), misused options exit 2, and nothing is written."""
import json
import math
import os
import xml.etree.ElementTree as ET

from clitest import args, check, finish, run, write_nrrd

a = args()
w = a.work


def muscle(name, force, length, pennation):
    return f"""<Millard2012EquilibriumMuscle name="{name}">
  <max_isometric_force>{force}</max_isometric_force>
  <optimal_fiber_length>{length}</optimal_fiber_length>
  <tendon_slack_length>0.2</tendon_slack_length>
  <pennation_angle_at_optimal>{pennation!r}</pennation_angle_at_optimal>
  <GeometryPath name="path"><PathPointSet><objects>
   <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0 1 0</location></PathPoint>
   <PathPoint name="i"><socket_parent_frame>/bodyset/arm</socket_parent_frame><location>0 0 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath></Millard2012EquilibriumMuscle>
"""


MUSCLES = {"glut_max1_r": (100, 0.1, 0.0), "glut_max2_r": (300, 0.2, math.pi / 3),
           "ercspn_l": (500, 0.05, 0.2), "soleus_r": (1000, 0.05, 0.3)}
MODEL = ("""<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="toy">
<!-- kept -->
<Ground name="ground"/>
<BodySet><objects><Body name="arm"><mass>2</mass></Body></objects></BodySet>
<JointSet><objects><WeldJoint name="w"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/arm</socket_child_frame></WeldJoint></objects></JointSet>
<ForceSet><objects>
""" + "".join(muscle(n, *v) for n, v in MUSCLES.items()) + """<CoordinateActuator name="reserve"><optimal_force>10</optimal_force></CoordinateActuator>
</objects></ForceSet>
<MarkerSet><objects><Marker name="m1"><location>0 0 0</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>
""")
model = os.path.join(w, "toy.osim")
with open(model, "w") as f:
    f.write(MODEL)
mapping = os.path.join(w, "map.csv")
with open(mapping, "w") as f:
    f.write("# toy map\nlabel,muscle\ngluteus_maximus,glut_max1\ngluteus_maximus,glut_max2\n"
            "autochthon,ercspn\n")


def labels(x, y, z):
    # Two ellipsoids, 1 mm voxels: about 4/3 pi 8 x 6 x 20 = 4,021 mm^3 and 4/3 pi 6 x 6 x 16.
    if ((x - 10) / 8) ** 2 + ((y - 10) / 6) ** 2 + ((z - 24) / 20) ** 2 <= 1:
        return 1
    if ((x - 28) / 6) ** 2 + ((y - 10) / 6) ** 2 + ((z - 24) / 16) ** 2 <= 1:
        return 2
    return 0


seg = write_nrrd(os.path.join(w, "seg.nrrd"), (36, 20, 48), (1, 1, 1), labels)
names = os.path.join(w, "names.csv")
with open(names, "w") as f:
    f.write("index,name\n1,gluteus_maximus_right\n2,autochthon_left\n")
code, out, err = run(a, "bsfit", seg, "--labels", "all", "--label-names", names, "--json", "-o",
                     os.path.join(w, "fit.json"))
report = os.path.join(w, "report.json")
with open(report, "w") as f:
    f.write(out)
fit = json.loads(out)
volume = {l["name"]: l["volume"] * 1e-9 for l in fit["labels"]}  # mm^3 -> m^3
check(len(volume) == 2 and all(v > 2e-6 for v in volume.values()), f"two labels fitted: {volume}")


def expected(name, v, sigma=60.0):
    _, length, pennation = MUSCLES[name]
    return v * math.cos(pennation) / length * 1e4 * sigma


want = {"glut_max1_r": expected("glut_max1_r", 0.25 * volume["gluteus_maximus_right"]),
        "glut_max2_r": expected("glut_max2_r", 0.75 * volume["gluteus_maximus_right"]),
        "ercspn_l": expected("ercspn_l", volume["autochthon_left"])}

out_model = os.path.join(w, "toy-subject.osim")
code, out, err = run(a, "bsosim", model, "--personalise", report, "--map", mapping, "--into", out_model,
                     "--json")
j = json.loads(out) if code == 0 else {"muscles": [], "unchanged": []}
got = {m["muscle"]: m for m in j["muscles"]}
check(set(got) == set(want), f"the mapped muscles changed: {sorted(got)}")
for name, f in want.items():
    m = got.get(name, {})
    # 1e-12 relative: the same formula in doubles, in another order.
    check(abs(m.get("max_isometric_force", 0) - f) <= 1e-12 * f, f"{name}: {m.get('max_isometric_force')} != {f}")
    check(m.get("old_max_isometric_force") == MUSCLES[name][0], f"{name}: old force {m.get('old_max_isometric_force')}")
check(abs(got.get("glut_max2_r", {}).get("share", 0) - 0.75) < 1e-15, "glut_max2_r takes 3/4 of the gluteus")
check(j.get("unchanged") == [{"muscle": "soleus_r", "why": "no label in the map"}], f"unchanged: {j.get('unchanged')}")
check(j.get("specific_tension_n_per_cm2") == 60, "default specific tension 60 N/cm^2")

# The copy: every element of the model, in order, with the same attributes and text, but for the
# three forces (17 significant digits, so read back exactly).
orig, copy = ET.parse(model).getroot(), ET.parse(out_model).getroot()
a_elems, b_elems = list(orig.iter()), list(copy.iter())
check(len(a_elems) == len(b_elems), f"{len(a_elems)} elements in the model, {len(b_elems)} in the copy")
changed_text = 0
for x, y in zip(a_elems, b_elems):
    check(x.tag == y.tag and x.attrib == y.attrib, f"element {x.tag} {x.attrib} became {y.tag} {y.attrib}")
    if (x.text or "").strip() != (y.text or "").strip():
        changed_text += 1
        check(x.tag == "max_isometric_force", f"{x.tag} changed: {x.text!r} -> {y.text!r}")
check(changed_text == 3, f"three texts changed: {changed_text}")
with open(out_model) as f:
    text = f.read()
check("<!-- kept -->" in text or "<!--kept-->" in text, "the comment is kept")
for name, f in want.items():
    code, out, _ = run(a, "bsosim", out_model, "--muscle", name, "--json")
    back = json.loads(out)["muscles"][name]["max_isometric_force"] if code == 0 else None
    check(back == got[name]["max_isometric_force"], f"{name}: read back {back}")

# Text report; --specific-tension scales every force; without --into nothing is written.
code, out, err = run(a, "bsosim", model, "--personalise", report, "--map", mapping, "--specific-tension", "30")
for words in ("personalised 3 of 4 muscles", "unchanged    1 muscles, no label in the map: soleus_r", "glut_max2_r",
              "gluteus_maximus_right", "30 N/cm^2"):
    check(words in out, f"text report lacks {words!r}:\n{out}")
check("written" not in out, "nothing written without --into")
code, out, _ = run(a, "bsosim", model, "--personalise", report, "--map", mapping, "--specific-tension", "30", "--json")
half = {m["muscle"]: m["max_isometric_force"] for m in json.loads(out)["muscles"]} if code == 0 else {}
for name, f in want.items():
    check(abs(half.get(name, 0) - f / 2) <= 1e-12 * f, f"{name} at 30 N/cm^2: {half.get(name)}")


# ---- refusals: exit 1 for bad data (file, line, what), 2 for usage; nothing written ----
def refused(name, argv, code_expected, words):
    target = os.path.join(w, name + ".osim")
    code, out, err = run(a, "bsosim", model, *argv, "--into", target, expect_ok=False)
    check(code == code_expected, f"{name}: exit {code}, expected {code_expected}: {err}")
    for word in words:
        check(word in err, f"{name}: message lacks {word!r}: {err}")
    check(not os.path.exists(target), f"{name}: nothing written")


def bad_map(name, text):
    path = os.path.join(w, name + ".csv")
    with open(path, "w") as f:
        f.write(text)
    return path


p = bad_map("three-fields", "label,muscle\nsoleus,soleus\ngluteus_maximus,glut_max1,x\n")
refused("three-fields", ["--personalise", report, "--map", p], 1,
        [f"bsosim: error: {p}: at line 3: expected 2 fields (label,muscle), got 3"])
p = bad_map("no-header", "gluteus_maximus,glut_max1\n")
refused("no-header", ["--personalise", report, "--map", p], 1, [f"{p}: at line 1: expected the header"])
p = bad_map("unknown-muscle", "label,muscle\nautochthon,ercspn\n\ngluteus_maximus,glut_maxx\n")
refused("unknown-muscle", ["--personalise", report, "--map", p], 1,
        [f"{p}: at line 4: muscle glut_maxx (nor glut_maxx_r, glut_maxx_l) is not a muscle of {model}"])
p = bad_map("twice", "label,muscle\nautochthon,ercspn\niliopsoas,ercspn\n")
refused("twice", ["--personalise", report, "--map", p], 1, ["at line 3: muscle ercspn is already mapped"])
refused("missing-map", ["--personalise", report, "--map", os.path.join(w, "none.csv")], 1, ["no such file"])
refused("solid-not-report", ["--personalise", os.path.join(w, "fit.json"), "--map", mapping], 1,
        ["expected the report of bsfit --labels"])
refused("no-map", ["--personalise", report], 2, ["--map"])
refused("map-alone", ["--map", mapping], 2, ["--personalise"])
refused("with-solid", ["--personalise", report, "--map", mapping, "--solid", os.path.join(w, "fit.json")], 2,
        ["excludes"])
refused("with-coordinate", ["--personalise", report, "--map", mapping, "--coordinate", "q=1"], 2,
        ["--personalise takes only"])
refused("zero-tension", ["--personalise", report, "--map", mapping, "--specific-tension", "0"], 2,
        ["--specific-tension"])

finish("cli_bsosim_personalise")
