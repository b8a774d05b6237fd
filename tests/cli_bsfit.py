"""bsfit end to end: help, a grid fit, every output kind, bad inputs with no output left behind."""
import json
import math
import os

from clitest import args, check, det_j, finish, run, write_json

a = args()
w = a.work

code, out, _ = run(a, "bsfit", "--help")
check("grid" in out and "contours" in out and ".vtu" in out and ".bezier.vtu" in out,
      f"--help names types and outputs:\n{out}")
code, out, _ = run(a, "bsfit", "--version")
check(out.startswith("bsfit "), "--version")

# An elliptic tube as a grid: u radial (3), v around (8, closed), w along (5).
nu, nv, nw = 3, 8, 5
pts = [[3 * (1 + i) * math.cos(2 * math.pi * j / nv), 2 * (1 + i) * math.sin(2 * math.pi * j / nv), 4.0 * k]
       for k in range(nw) for j in range(nv) for i in range(nu)]
good = {"type": "grid", "units": "mm", "degree": [1, 2, 2], "periodic": [False, True, False],
        "counts": [nu, nv, nw], "points": pts}
grid = write_json(os.path.join(w, "tube.json"), good)
outs = [os.path.join(w, "tube" + e) for e in (".solid.json", ".vtu", ".bezier.vtu", ".vtp", ".obj", ".vts")]
code, out, err = run(a, "bsfit", grid, *sum((["-o", o] for o in outs), []))
for o in outs:
    check(os.path.exists(o) and os.path.getsize(o) > 0, f"{o} written")
for line in ("control     3 x 8 x 5", "degree      1, 2, 2", "volume", "det J", "fidelity", "time"):
    check(line in out, f"summary has '{line}':\n{out}")
check('version="2.2"' in open(outs[2], errors="replace").read(400), "the .bezier.vtu is VTK XML 2.2")
solid = json.load(open(outs[0]))
check(solid["format"] == "bsolid" and len(solid["control_points"]) == 3 * 10 * 5, "solid file layout")
leftovers = [f for f in os.listdir(w) if ".tmp" in f]
check(not leftovers, f"no temporaries left: {leftovers}")
code, out, _ = run(a, "bsfit", grid, "-o", os.path.join(w, "q.json"), "--quiet")
check(out == "", "--quiet prints nothing")


def refused(name, doc_or_path, words, *extra):
    """The input is refused as bad data: exit 1 with "bsfit: error:", the message has `words`, no
    output file exists."""
    path = doc_or_path if isinstance(doc_or_path, str) else write_json(os.path.join(w, name + ".json"), doc_or_path)
    target = os.path.join(w, name + ".out.json")
    code, out, err = run(a, "bsfit", path, "-o", target, *extra, expect_ok=False)
    check(code == 1 and err.startswith("bsfit: error: "), f"{name}: exit code {code}: {err}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")


# --smoothing and --end-tolerance are >= 0: a negative value or NaN is refused, not ignored.
for option, value in (("--smoothing", "-1"), ("--smoothing", "nan"), ("--end-tolerance", "-0.5")):
    code, _, err = run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "-o", os.path.join(w, "s.vtu"),
                       option, value, expect_ok=False)
    check(code != 0 and option in err and "expected a number >= 0" in err, f"{option} {value} refused: {err}")

bad = dict(good); bad["counts"] = [3, 8, 6]
refused("wrong_count", bad, ["wrong_count.json", "/points", "144"])
bad = dict(good); bad["points"] = [p[:] for p in pts]; bad["points"][7][1] = None
refused("null_coordinate", bad, ["/points/7/1", "number"])
bad = dict(good); bad["degree"] = [1, 2, 5]
refused("degree_too_high", bad, ["/counts/2", "degree 5"])
bad = dict(good); bad["periodic"] = "no"
refused("wrong_type", bad, ["/periodic"])
bad = dict(good); del bad["type"]
refused("no_type", bad, ["type"])
with open(os.path.join(w, "nan.json"), "w") as f:
    f.write(json.dumps(good).replace("[3.0, 0.0, 0.0]", "[NaN, 0.0, 0.0]", 1))
refused("nan", os.path.join(w, "nan.json"), ["nan.json", "JSON"])

# Outputs: an unknown extension and a missing folder are refused before any work.
code, _, err = run(a, "bsfit", grid, "-o", os.path.join(w, "x.stl"), expect_ok=False)
check(code != 0 and ".stl" in err and not os.path.exists(os.path.join(w, "x.stl")), f"unknown extension: {err}")
code, _, err = run(a, "bsfit", grid, "-o", os.path.join(w, "ok.json"), "-o", os.path.join(w, "no", "x.vtu"),
                   expect_ok=False)
check(code == 1 and not os.path.exists(os.path.join(w, "ok.json")), f"no output at all when one is bad: {err}")
code, _, err = run(a, "bsfit", grid, "-o", os.path.join(w, "c.json"), "--control", "3,x,2", expect_ok=False)
check(code != 0 and "--control" in err, f"bad --control: {err}")

# ---- exit codes, one rule (README, "Exit codes and limits"): the command line's fault is 2 ----
def usage_error(name, argv, words):
    """bsfit exits 2 with "bsfit: usage error:", names `words`, and writes nothing."""
    target = os.path.join(w, name + ".out.json")
    code, _, err = run(a, "bsfit", *argv, "-o", target, expect_ok=False)
    check(code == 2 and err.startswith("bsfit: usage error: ") and "(see bsfit --help)" in err,
          f"{name}: exit {code}, expected 2 (usage): {err}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")


contours_in = os.path.join(a.data, "soleus-contours.json")
# A trailing comma, refused as --camera's and --size's parser refuses it (it was taken as 4,8,4).
usage_error("control_trailing_comma", [grid, "--control", "4,8,4,"], ["--control", "\"4,8,4,\""])
usage_error("degree_trailing_comma", [contours_in, "--degree", "1,2,2,"], ["--degree"])
usage_error("resolution_trailing_comma", [grid, "--resolution", "5,5,5,"], ["--resolution"])
# An option that does not apply to the input: the library's OptionError, exit 2 like CLI11's own
# (these were exit 1 through the library's check). --bone belongs to profiles inputs: elsewhere it
# is refused, not silently ignored.
usage_error("label_on_grid", [grid, "--label", "1"], ["--label applies to a label volume"])
usage_error("bone_on_grid", [grid, "--bone", grid], ["--bone applies to a profiles input"])
usage_error("smoothing_on_grid", [grid, "--smoothing", "1"], ["--smoothing applies to a contours input"])
usage_error("end_tolerance_on_contours", [contours_in, "--end-tolerance", "1"],
            ["--end-tolerance applies to a profiles input"])
usage_error("control_on_grid", [grid, "--control", "4,4,4"], ["fixes its control counts", "--control"])
usage_error("save_contours_on_grid", [grid, "--save-contours", os.path.join(w, "none.json")], ["--save-contours"])
usage_error("labels_on_json", [grid, "--labels", "all"], ["several labels are fitted from a label volume"])
usage_error("unknown_output", [grid, "-o", os.path.join(w, "x.stl")], ["x.stl", "unknown output extension"])
check(not os.path.exists(os.path.join(w, "none.json")), "no contours file from a grid")
# Every tool's --help ends with the rule.
for tool in ("bsfit", "bsinfo", "bsfibres", "bsrender", "bssketch", "bsembed", "bsdeform", "bssim", "bsosim"):
    code, out, err = run(a, tool, "--help")
    check(code == 0 and out.rstrip().endswith(
        "Exit codes: 0 success, 1 bad data or a failed run, 2 usage error (a flag misused, malformed or "
        "not applying to this input)"), f"{tool} --help ends with the exit codes:\n{out[-300:]}")

# The bundled example of the README.
soleus = os.path.join(a.data, "soleus-contours.json")
if check(os.path.exists(soleus), "data/soleus-contours.json is bundled"):
    code, out, err = run(a, "bsfit", soleus, "-o", os.path.join(w, "soleus.vtu"), "-o", os.path.join(w, "soleus.json"))
    check("no fold (proven)" in out, f"bundled soleus fits without folds:\n{out}")

# ---- the fibres input: several regions in every output, bad fibre sets refused ----
fib = os.path.join(a.data, "soleus-fibres.json")
outs = [os.path.join(w, "soleus-fibres" + e) for e in (".json", ".vtu", ".vtp", ".obj")]
# Its marginal region folds as fitted, and a fibre set is not untangled (issue 27): refused, exit 1,
# the message naming the fold, nothing written; --allow-folds writes it with the WARNING.
code, out, err = run(a, "bsfit", fib, *sum((["-o", o] for o in outs), []), expect_ok=False)
check(code == 1, f"a folded fit is exit 1: {code} {err}")
for word in ("bsfit: error:", "soleus-fibres.json: region marginal folds (proven) in ", "worst det J -",
             "at (u, v, w) = (", "folded volume ", "untangling does not apply", "--allow-folds"):
    check(word in err, f"the refusal names '{word}': {err}")
check("posterior" not in err and "anterior" not in err, f"only the folded region is named: {err}")
check(not any(os.path.exists(o) for o in outs), "a refused fit writes nothing")
code, out, err = run(a, "bsfit", fib, *sum((["-o", o] for o in outs), []), "--allow-folds")
for line in ("(fibres, soleus (synthetic))", "reversed 3 fibres digitised insertion to origin",
             "regions     3: posterior, marginal, anterior", "region      marginal: control",
             "WARNING: 1 of 3 regions not proven fold-free", "region marginal folded (worst det J",
             "left as fitted",
             "fidelity    fibre points to the solid"):
    check(line in out, f"fibres summary has '{line}':\n{out}")
check(all(os.path.getsize(o) > 0 for o in outs), "every output of a fibre fit is written")
check([r["name"] for r in json.load(open(outs[0]))["regions"]] == ["posterior", "marginal", "anterior"],
      "the solid file holds the three regions")

# The fold certificate against an independent evaluation (clitest.det_j: de Boor and central
# differences in Python): the fibre soleus's marginal region folds as fitted, and the worst point the
# certificate reports has det J < 0 there (1e-6 differences of a ~100 mm model: ~1e-4 relative);
# the regions proven fold-free have det J > 0 at every one of 9^3 samples.
raw = os.path.join(w, "raw-fibres.json")
code, out, err = run(a, "bsfit", fib, "-o", raw, "--no-untangle", "--json", "--allow-folds")
summary = json.loads(out) if code == 0 else {"regions": []}
regions = {r["name"]: r for r in json.load(open(raw))["regions"]} if code == 0 else {}
for rs in summary["regions"]:
    reg = regions[rs["name"]]
    if rs["folded"]:
        box = rs["fold"]["boxes"][0]
        pt = [x + 1e-7 * (0.5 * (r0 + r1) - x) for x, (r0, r1) in zip(box["point"], (box["u"], box["v"], box["w"]))]
        value = det_j(reg, *pt)
        check(value < 0 and abs(value - box["detJ"]) < 1e-3 * abs(rs["detJ_certified_max"]),
              f"{rs['name']}: certified fold det J {box['detJ']} at {box['point']}, independent {value}")
    else:
        samples = [det_j(reg, (i + 0.5) / 9, (j + 0.5) / 9, (k + 0.5) / 9) for i in range(9) for j in range(9) for k in range(9)]
        check(min(samples) > 0 and rs["detJ_certified_min"] <= min(samples) and max(samples) <= rs["detJ_certified_max"],
              f"{rs['name']}: proven fold-free, samples {min(samples)}..{max(samples)} within "
              f"[{rs['detJ_certified_min']}, {rs['detJ_certified_max']}]")
check([r["name"] for r in summary["regions"] if r["folded"]] == ["marginal"],
      f"the certificate finds the marginal region's fold and no other: {[r['folded'] for r in summary['regions']]}")
code, _, err = run(a, "bsfit", fib, "-o", os.path.join(w, "lat.json"), "-o", os.path.join(w, "lat.vts"),
                   "--allow-folds", expect_ok=False)
check(code != 0 and ".vts" in err and "3 regions" in err, f"a .vts of three regions is refused: {err}")
check(not os.path.exists(os.path.join(w, "lat.json")), "and nothing else is written")


# ---- a contour fit that folds (issue 27): a crescent wrapping a bone of radius 11 (240 degrees,
# 12 mm thick) and twisting 60 degrees over 100 mm; its sections are not star-shaped about their
# centroid, so the radial section map folds it (measured: worst det J -2.6e5 mm^3, 17% of the
# volume folded), and with --no-untangle nothing removes the fold ----
def crescent(r1, r2, a0, a1, h):
    rm, rho, pts = (r1 + r2) / 2, (r2 - r1) / 2, []
    def arc(cx, cy, r, b0, b1):
        m = max(2, math.ceil(abs(b1 - b0) * r / h))
        pts.extend((cx + r * math.cos(b0 + (b1 - b0) * j / m), cy + r * math.sin(b0 + (b1 - b0) * j / m))
                   for j in range(m))
    arc(0, 0, r2, a0, a1)
    arc(rm * math.cos(a1), rm * math.sin(a1), rho, a1, a1 + math.pi)
    arc(0, 0, r1, a1, a0)
    arc(rm * math.cos(a0), rm * math.sin(a0), rho, a0 + math.pi, a0 + 2 * math.pi)
    return pts


shape = crescent(11, 23, -2 * math.pi / 3, 2 * math.pi / 3, 2.0)
twisted = [[[math.cos(t) * x - math.sin(t) * y, math.sin(t) * x + math.cos(t) * y, 100 * i / 10]
            for x, y in shape] for i, t in ((i, math.pi / 3 * i / 10) for i in range(11))]
cres = write_json(os.path.join(w, "crescent.json"),
                  {"type": "contours", "units": "mm", "contours": [{"points": c} for c in twisted]})
cres_outs = [os.path.join(w, "crescent-fit" + e) for e in (".json", ".vtu")]
fold_args = ["--section-map", "radial", "--no-untangle"]
code, out, err = run(a, "bsfit", cres, *sum((["-o", o] for o in cres_outs), []), *fold_args, expect_ok=False)
check(code == 1, f"the folded crescent is exit 1: {code} {err}")
for word in ("crescent.json: the solid folds (proven) in ", "worst det J -", "at (u, v, w) = (",
             "folded volume ", "untangling was off (--no-untangle)", "kept only with --allow-folds"):
    check(word in err, f"the crescent's refusal names '{word}': {err}")
check(not any(os.path.exists(o) for o in cres_outs), "the refused crescent writes nothing")
code, out, err = run(a, "bsfit", cres, *sum((["-o", o] for o in cres_outs), []), *fold_args, "--allow-folds")
check("WARNING: FOLDED (proven)" in out and all(os.path.getsize(o) > 0 for o in cres_outs),
      f"--allow-folds writes the folded crescent with the WARNING:\n{out}")
code, out, err = run(a, "bsfit", cres, "-o", os.path.join(w, "crescent-j.json"), *fold_args, "--allow-folds",
                     "--json")
cj = json.loads(out) if code == 0 else {}
check(cj.get("folded") is True and cj.get("fold", {}).get("worst_detJ", 0) < 0,
      f"--json says folded: {cj.get('folded')} {cj.get('fold', {}).get('worst_detJ')}")

good = json.load(open(os.path.join(a.data, "fibres-bipennate.json")))
bad = json.loads(json.dumps(good)); bad["regions"][1]["name"] = "lateral"
refused("fibres_duplicate", bad, ["/regions/1/name", "duplicate region name"])
bad = json.loads(json.dumps(good)); bad["regions"][0]["layers"][3] = []
refused("fibres_empty_layer", bad, ["/regions/0/layers/3", "a layer without fibres"])
bad = json.loads(json.dumps(good)); bad["regions"][1]["layers"] = []
refused("fibres_no_layers", bad, ["/regions/1/layers", "a region without layers"])
bad = json.loads(json.dumps(good)); bad["regions"][0]["layers"][2][1] = [[1, 2, 3]]
refused("fibres_one_point", bad, ["/regions/0/layers/2/1", "two distinct points"])
bad = json.loads(json.dumps(good)); bad["regions"][0]["layers"][2][1][0][2] = "1e999"
refused("fibres_string", bad, ["/regions/0/layers/2/1/0/2", "number"])
# Layer 4 of the medial half moved 15 mm down the tendon, 6.3 mm along the layers' normal where
# they are 3.8 mm apart: it crosses layer 3.
bad = json.loads(json.dumps(good))
for f in bad["regions"][1]["layers"][4]:
    for p in f:
        p[2] -= 15.0
refused("fibres_crossing", bad, ["/regions/1/layers/4", "crosses layer 3"])
finish("cli_bsfit")
