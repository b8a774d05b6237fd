"""bsinfo end to end: text and --json measures of a solid whose volume is known in closed form;
--architecture against the truth of the synthetic fibre sets (data/generate_fibre_sets.py), with and
without digitiser noise; a muscle of several regions."""
import json
import math
import os
import subprocess
import sys

from clitest import args, check, finish, run, write_json

a = args()
# A 2 x 3 x 4 mm box as a degree-1 grid: the trilinear solid is the box itself (volume 24 mm^3).
pts = [[2 * i, 3 * j, 4 * k] for k in (0, 1) for j in (0, 1) for i in (0, 1)]
grid = write_json(os.path.join(a.work, "box.json"), {
    "type": "grid", "units": "mm", "degree": [1, 1, 1], "counts": [2, 2, 2], "points": pts})
solid = os.path.join(a.work, "box.solid.json")
run(a, "bsfit", grid, "-o", solid, "--quiet")

code, out, _ = run(a, "bsinfo", solid, "--json")
info = json.loads(out)
for key in ("volume", "mass", "centroid", "bbox", "detJ_min", "detJ_max", "detJ_certified_min",
            "detJ_certified_max", "fold_free", "units"):
    check(key in info, f"bsinfo --json lacks {key}")
# Rounding only: the Gauss rule integrates the constant det J exactly.
check(abs(info["volume"] - 24.0) < 1e-9, f"volume {info['volume']} != 24")
check(abs(info["mass"] - 24.0 * 1.056e-3) < 1e-12, f"mass {info['mass']} g != 0.025344 g")
check(all(abs(c - e) < 1e-12 for c, e in zip(info["centroid"], [1, 1.5, 2])), "centroid")
check(abs(info["detJ_min"] - 24.0) < 1e-9 and abs(info["detJ_max"] - 24.0) < 1e-9, "det J of a box")
# The certificate of an affine box: every Bernstein coefficient is det J = 24 (rounding margin ~1e-14).
check(abs(info["detJ_certified_min"] - 24.0) < 1e-9 and abs(info["detJ_certified_max"] - 24.0) < 1e-9
      and info["fold_free"] and info["sign"] == "positive", f"certified det J of a box: {info}")
check(info["units"] == "mm", "units")

code, out, _ = run(a, "bsinfo", solid, "--density", "2")
check("volume      24 mm^3" in out, f"text volume line:\n{out}")
check("0.048 g" in out, f"text mass at 2 g/cm^3:\n{out}")

code, out, _ = run(a, "bsinfo", "--help")
check("--density" in out and "--json" in out, "help lists the options")

# Bad input: a grid file is not a solid file; an absent file; exit non-zero with a message.
code, _, err = run(a, "bsinfo", grid, expect_ok=False)
check(code != 0 and "box.json" in err and "/" in err, f"a non-solid file is refused: {err}")
code, _, err = run(a, "bsinfo", os.path.join(a.work, "absent.json"), expect_ok=False)
check(code != 0, "an absent file is refused")
# Numbers that must be positive: NaN and 0 are refused with a short message naming the option.
for value in ("nan", "0", "-1"):
    code, _, err = run(a, "bsinfo", grid, "--density", value, expect_ok=False)
    check(code != 0 and "--density" in err and "expected a number > 0" in err and len(err) < 200,
          f"--density {value} refused clearly: {err}")

# ---- --architecture on the bundled synthetic fibre sets (truth: data/generate_fibre_sets.py) ----
def fitted(name, folder=None):
    src = os.path.join(folder or a.data, name + ".json")
    out = os.path.join(a.work, (os.path.basename(folder) + "-" if folder else "") + name + ".solid.json")
    # --allow-folds: the fibre soleus's marginal region folds as fitted (cli_bsfit).
    run(a, "bsfit", src, "-o", out, "--quiet", "--allow-folds")
    return src, out


src, uni = fitted("fibres-unipennate")
truth = json.load(open(src))["truth"]
code, out, _ = run(a, "bsinfo", uni, "--architecture", "--json", "--fibres", 500)
arch = json.loads(out)["architecture"]
for key in ("fibre_length_mean", "fibre_length_sd", "pennation_angle_mean_deg", "pcsa", "max_isometric_force",
            "line_of_action", "opensim"):
    check(key in arch, f"architecture lacks {key}")
L = truth["fibre_length"]
# The tolerances: 1% in length, 1 degree in pennation; here to the principal long axis,
# whose truth the generator computed for the ideal parallelepiped.
check(abs(arch["fibre_length_mean"] - L) < 0.01 * L, f"fibre length {arch['fibre_length_mean']} vs {L}")
check(abs(arch["pennation_angle_mean_deg"] - truth["pennation_deg_to_principal_axis"]) < 1.0,
      f"pennation {arch['pennation_angle_mean_deg']} vs {truth['pennation_deg_to_principal_axis']}")
check(arch["line_of_action_from"] == "principal long axis", "default line of action")
# PCSA and force follow from the reported numbers (to the printing of doubles).
pen = math.radians(arch["pennation_angle_mean_deg"])
check(abs(arch["pcsa"] - arch["volume"] * math.cos(pen) / arch["fibre_length_mean"]) < 1e-9 * arch["pcsa"], "PCSA")
check(abs(arch["max_isometric_force"] - 0.6 * arch["pcsa"]) < 1e-9 * arch["pcsa"], "force at 60 N/cm^2 = 0.6 N/mm^2")
osim = arch["opensim"]
check(abs(osim["optimal_fiber_length"] - arch["fibre_length_mean"] / 1000) < 1e-12, "OpenSim length in metres")
check(abs(osim["pennation_angle_at_optimal"] - pen) < 1e-12, "OpenSim pennation in radians")
check(osim["max_isometric_force"] == arch["max_isometric_force"], "OpenSim force in newtons")

code, out, _ = run(a, "bsinfo", uni, "--architecture", "--json", "--fibres", 500, "--line-of-action", "0,0,1",
                   "--specific-tension", 30, "--sarcomere-length", 3.0)
t = json.loads(out)["architecture"]
check(abs(t["pennation_angle_mean_deg"] - truth["pennation_deg_to_tendon"]["mean"]) < 1.0,
      f"pennation to the tendon {t['pennation_angle_mean_deg']}")
check(abs(t["attachment_angle_origin_mean_deg"] - truth["attachment_deg"]["origin"]) < 2.0, "attachment angle")
check(abs(t["optimal_fibre_length"] - t["fibre_length_mean"] * 2.7 / 3.0) < 1e-9 * L, "optimal fibre length")
check(abs(t["pcsa"] - t["volume"] * math.cos(math.radians(t["pennation_angle_mean_deg"])) / t["optimal_fibre_length"])
      < 1e-9 * t["pcsa"], "PCSA with the optimal fibre length")
check(abs(t["max_isometric_force"] - 0.3 * t["pcsa"]) < 1e-9 * t["pcsa"], "--specific-tension 30")
sin_opt = t["fibre_length_mean"] * math.sin(math.radians(t["pennation_angle_mean_deg"])) / t["optimal_fibre_length"]
check(abs(t["opensim"]["pennation_angle_at_optimal"] - math.asin(sin_opt)) < 1e-12, "constant-thickness pennation")

code, out, _ = run(a, "bsinfo", uni, "--architecture")
for line in ("architecture 200 fibres (sobol seeds)", "fibre length", "pennation", "attachment", "PCSA",
             "max force", "<max_isometric_force>"):
    check(line in out, f"text architecture has '{line}':\n{out}")

# Several regions: the whole muscle at the top level, each region under "regions".
src, sol = fitted("soleus-fibres")
code, out, _ = run(a, "bsinfo", sol, "--json", "--architecture", "--fibres", 600, "--line-of-action", "0,0,1")
info = json.loads(out)
names = [r["name"] for r in info["regions"]]
check(names == ["posterior", "marginal", "anterior"], f"regions {names}")
check(abs(info["volume"] - sum(r["volume"] for r in info["regions"])) < 1e-9 * info["volume"], "volumes add up")
check(abs(info["mass"] - sum(r["mass"] for r in info["regions"])) < 1e-9 * info["mass"], "masses add up")
ar = info["architecture"]
check([r["name"] for r in ar["regions"]] == names, "architecture per region")
check(abs(ar["pcsa"] - sum(r["pcsa"] for r in ar["regions"])) < 1e-9 * ar["pcsa"], "regions' PCSAs add up")
check(sum(r["fibres"] for r in ar["regions"]) == 600, "fibres shared out")
st = json.load(open(src))["truth"]["regions"]
for r in ar["regions"]:
    tr = st[r["name"]]
    check(abs(r["fibre_length_mean"] - tr["fibre_length"]) < 0.01 * tr["fibre_length"], f"{r['name']} length")
    check(abs(r["pennation_angle_mean_deg"] - tr["pennation_deg_to_tendon"]["mean"]) < 1.0,
          f"{r['name']} pennation {r['pennation_angle_mean_deg']} vs {tr['pennation_deg_to_tendon']['mean']}")
code, out, _ = run(a, "bsinfo", sol)
check("regions     3" in out and "region      marginal:" in out, f"text lists the regions:\n{out}")

# The same muscles without digitiser noise: the ends' angles too are the truth, to the quadratic
# interpolation of the soleus' arcs (0.3 degrees), and lengths to 0.1%.
clean = os.path.join(a.work, "clean")
os.makedirs(clean, exist_ok=True)
subprocess.run([sys.executable, os.path.join(a.data, "generate_fibre_sets.py"), "--noise", "0", "--out", clean],
               check=True, capture_output=True)
src, sol = fitted("soleus-fibres", clean)
code, out, _ = run(a, "bsinfo", sol, "--json", "--architecture", "--fibres", 600, "--line-of-action", "0,0,1")
st = json.load(open(src))["truth"]["regions"]
for r in json.loads(out)["architecture"]["regions"]:
    tr = st[r["name"]]
    p = tr["pennation_deg_to_tendon"]
    check(abs(r["fibre_length_mean"] - tr["fibre_length"]) < 1e-3 * tr["fibre_length"], f"clean {r['name']} length")
    for key, end in (("pennation_angle_origin_mean_deg", "origin"), ("pennation_angle_insertion_mean_deg", "insertion")):
        check(abs(r[key] - p[end]) < 0.5, f"clean {r['name']} {end}: {r[key]} vs {p[end]}")
    for key, end in (("attachment_angle_origin_mean_deg", "origin"), ("attachment_angle_insertion_mean_deg", "insertion")):
        check(abs(r[key] - tr["attachment_deg"][end]) < 0.5, f"clean {r['name']} attachment {end}")

code, _, err = run(a, "bsinfo", uni, "--architecture", "--line-of-action", "0,0", expect_ok=False)
check(code != 0 and "--line-of-action" in err, f"a bad --line-of-action is refused: {err}")
finish("cli_bsinfo")
