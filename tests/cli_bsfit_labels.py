"""bsfit --labels end to end: many labels of one segmentation into one multi-region solid file, a
label table's names and colours, --skip-labels, each label's outcome in the summary and --json,
exit 3 when some are refused, and what bsinfo and bsfibres make of the file; bad label lists and
tables are usage or data errors with nothing written."""
import json
import math
import os

from clitest import write_nrrd, args, check, finish, run

a = args()
w = a.work


def nrrd(path, dims, spacing, origin, label_at):
    return write_nrrd(path, dims, spacing, label_at, origin)


def labels(x, y, z):
    # 1 and 2: ellipsoids side by side; 3: one slice only (refused); 4: a block (skipped by name).
    if ((x - 9) / 6) ** 2 + ((y - 12) / 5) ** 2 + ((z - 30) / 22) ** 2 <= 1:
        return 1
    if ((x - 23) / 5) ** 2 + ((y - 12) / 6) ** 2 + ((z - 30) / 20) ** 2 <= 1:
        return 2
    if 56 < z < 58 and x < 3 and y < 3:
        return 3
    if x > 26 and y > 21 and 10 < z < 20:
        return 4
    return 0


seg = nrrd(os.path.join(w, "seg.nrrd"), (36, 26, 24), (0.8, 0.9, 2.5), (-700, 400, 250), labels)
table = os.path.join(w, "names.txt")  # 3D Slicer colour table
with open(table, "w") as f:
    f.write("# 3D Slicer colour table\n0 Background 0 0 0 0\n1 lateral_head 255 0 0 255\n"
            "2 medial_head 0 0 255 255\n4 blood_vessel 255 255 0 255\n")


def refused(name, argv, words, code_expected=None):
    """bsfit fails, its message has `words`, and no output is left."""
    target = os.path.join(w, name + ".json")
    code, out, err = run(a, "bsfit", *argv, "-o", target, expect_ok=False)
    check(code != 0 and (code_expected is None or code == code_expected),
          f"{name}: exit code {code}: {err}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")


code, out, _ = run(a, "bsfit", "--help")
for word in ("--labels", "--label-names", "--skip-labels", "exit 3"):
    check(word in out, f"--help mentions {word}")

# ---- every label, named and coloured by the table; the vessel skipped ----
solid = os.path.join(w, "muscles.json")
vtu = os.path.join(w, "muscles.vtu")
code, out, err = run(a, "bsfit", seg, "--labels", "all", "--label-names", table, "--skip-labels",
                     "*vessel*", "-o", solid, "-o", vtu, "--json", expect_ok=False)
check(code == 3, f"exit 3 when a label is refused: {code} {err}")
s = json.loads(out) if out.strip() else {}
outcomes = {o["label"]: o for o in s.get("labels", [])}
check(sorted(outcomes) == [1, 2, 3, 4], f"one outcome per label: {sorted(outcomes)}")
check(s.get("labels_present") == 4 and s.get("fitted") == 2 and s.get("refused") == 1
      and s.get("skipped") == 1 and s.get("all_fitted") is False, f"counts: {s}")
for l, name in ((1, "lateral_head"), (2, "medial_head")):
    o = outcomes.get(l, {})
    check(o.get("status") == "fitted" and o.get("name") == name, f"label {l}: {o.get('status')} {o.get('name')}")
    check(o.get("fold_free") is True, f"label {l} fold-free: {o.get('fold_free')}")
    # Within 2% of its voxels (the single-label tests hold the fit to the shape).
    check(abs(o.get("volume_error", 1)) < 0.02, f"label {l} volume against the voxels: {o.get('volume_error')}")
    check(o.get("cut_by_field_of_view") is False and o.get("cut_faces") == [],
          f"label {l} not cut: {o.get('cut_faces')}")
check(outcomes.get(1, {}).get("color") == [1, 0, 0], f"colour from the table: {outcomes.get(1, {}).get('color')}")
check(outcomes.get(3, {}).get("status") == "refused" and "single slice" in outcomes[3].get("why", ""),
      f"label 3 refused with why: {outcomes.get(3)}")
check(outcomes.get(4, {}).get("status") == "skipped" and "*vessel*" in outcomes[4].get("why", ""),
      f"label 4 skipped by its name: {outcomes.get(4)}")
ellipsoid = 4 / 3 * math.pi * 5 * 6 * 20
check(abs(outcomes.get(2, {}).get("volume", 0) - ellipsoid) < 0.05 * ellipsoid,
      f"label 2 near its ellipsoid's {ellipsoid:.0f} mm^3: {outcomes.get(2, {}).get('volume')}")

f = json.load(open(solid)) if os.path.exists(solid) else {}
check([r["name"] for r in f.get("regions", [])] == ["lateral_head", "medial_head"], "regions named by the table")
check(f.get("separate_muscles") is True, "the regions are muscles of their own")
check(f.get("regions", [{}])[0].get("color") == [1, 0, 0], "the region keeps its colour")
check(os.path.exists(vtu), "the .vtu is written beside")

# The same file from a label list fits the same solids, bit for bit: parallel fitting changes
# nothing, and a label alone (--label) is the same solid again.
again = os.path.join(w, "again.json")
code, out, _ = run(a, "bsfit", seg, "--labels", "2,1", "-o", again, "-q")
g = json.load(open(again)) if os.path.exists(again) else {}
check(code == 0 and [r["name"] for r in g.get("regions", [])] == ["label 2", "label 1"],
      f"--labels 2,1 in that order, named by number: {[r['name'] for r in g.get('regions', [])]}")
alone = os.path.join(w, "alone.json")
run(a, "bsfit", seg, "--label", "2", "-o", alone, "-q")
one = json.load(open(alone)) if os.path.exists(alone) else {}
check(g.get("regions") and one and g["regions"][0]["control_points"] == one["control_points"]
      == f["regions"][1]["control_points"], "label 2 the same solid every way")

# The text summary: one block per label, the totals, the status line.
code, out, _ = run(a, "bsfit", seg, "--labels", "1-4", "--label-names", table, "-o",
                   os.path.join(w, "t.json"), expect_ok=False)
for line in ("label 1     lateral_head: fitted", "label 3     label 3: refused:",
             "labels      3 fitted (3 proven fold-free), 1 refused, 0 skipped",
             "status      1 label(s) refused"):
    check(line in out, f"summary has '{line}':\n{out}")

# bsinfo and bsfibres take each region as a muscle of its own: its own line of action.
code, out, _ = run(a, "bsinfo", solid, "--architecture")
check("muscles of their own" in out and "each muscle against its own line of action" in out,
      f"bsinfo says so:\n{out}")
check(out.count("; line of action") == 2, f"one line of action per muscle:\n{out}")
code, out, _ = run(a, "bsinfo", solid, "--architecture", "--json")
info = json.loads(out) if code == 0 else {}
arch = info.get("architecture", {})
check(arch.get("separate_muscles") is True and "fibre_length" not in arch
      and len(arch.get("regions", [])) == 2, f"no whole-muscle architecture: {list(arch)}")
for r in arch.get("regions", []):
    # Each ellipsoid is long along z: its own axis is z, so its w-curves (along z) are nearly
    # parallel to it (under 10 degrees, the ellipsoid's contour fit bends them a little).
    l = r.get("line_of_action", [0, 0, 0])
    check(abs(abs(l[2]) - 1) < 0.02, f"{r.get('name')}: line of action along z: {l}")
code, out, _ = run(a, "bsfibres", solid, "-o", os.path.join(w, "fibres.vtp"))
check(out.count("a muscle of its own") == 2 and "all: " not in out, f"bsfibres per muscle:\n{out}")

# A branched label (two heads merging into a trunk) is one region per branch, "NAME branch K",
# all in the label's colour; --no-branches keeps the largest piece of each slice instead.
def two_heads(x, y, z):
    if z < 6 or z > 80:
        return 0
    d = 7 * min(1.0, (z - 6) / 34)
    return 1 if any(((x - cx) / 6) ** 2 + ((y - 20) / 5) ** 2 <= 1 for cx in (22 - d, 22 + d)) else 0


heads = nrrd(os.path.join(w, "heads.nrrd"), (44, 40, 44), (0.9, 1.0, 2.0), (-300, 120, 800), two_heads)
heads_out = os.path.join(w, "heads.json")
code, out, _ = run(a, "bsfit", heads, "--labels", "all", "--label-names", table, "-o", heads_out, "--json")
s = json.loads(out) if code == 0 else {}
o = s.get("labels", [{}])[0]
check(o.get("branches") == 3 and abs(o.get("volume_error", 1)) < 0.01 and o.get("fold_free") is True,
      f"three branches within 1% of the voxels, fold-free: {o.get('branches')} {o.get('volume_error')}")
h = json.load(open(heads_out)) if os.path.exists(heads_out) else {}
check([r["name"] for r in h.get("regions", [])] == ["lateral_head branch 1", "lateral_head branch 2",
                                                    "lateral_head branch 3"]
      and all(r.get("color") == [1, 0, 0] for r in h.get("regions", [])), "a region per branch, coloured")
code, out, _ = run(a, "bsfit", heads, "--no-branches", "-o", os.path.join(w, "one.json"), "--json")
s = json.loads(out) if code == 0 else {}
check(len(s.get("regions", [])) == 1 and s.get("volume_error", 0) < -0.25,
      f"--no-branches loses a head: {s.get('volume_error')}")
refused("save_contours_branched", [heads, "--save-contours", os.path.join(w, "hc.json")],
        ["fitted as 3 branches", "--no-branches"], 2)
check(not os.path.exists(os.path.join(w, "hc.json")), "no contours file from a branched fit")
refused("branches_on_json", [os.path.join(a.data, "soleus-contours.json"), "--no-branches"],
        ["--no-branches applies to a label volume or a surface mesh"], 2)

# ---- bad lists, bad tables, options that do not go together ----
refused("list_word", [seg, "--labels", "soleus"], ["--labels", "\"soleus\" is not a label"], 2)
refused("list_range", [seg, "--labels", "5-2"], ["runs backwards"], 2)
refused("with_label", [seg, "--labels", "all", "--label", "1"], ["excludes"], 2)
refused("zero", [seg, "--labels", "0,1"], ["label 0 is the background"], 1)
refused("twice", [seg, "--labels", "1,2,1"], ["label 1 is chosen twice"], 1)
refused("save_contours", [seg, "--labels", "all", "--save-contours", os.path.join(w, "c.json")],
        ["--save-contours takes one label"], 2)
refused("skip_without_labels", [seg, "--label", "1", "--skip-labels", "x"], ["--skip-labels requires --labels"], 2)
bad_table = os.path.join(w, "bad.txt")
with open(bad_table, "w") as f:
    f.write("0 Background 0 0 0 0\n1 lateral 255 0 0 255\n1 again 0 0 0 255\n")
refused("bad_table", [seg, "--labels", "all", "--label-names", bad_table],
        ["bad.txt", "line 3: label 1 is given twice (also on line 2)"], 1)
refused("names_alone", [seg, "--label-names", table], ["--label-names names the labels"], 2)
refused("json_input", [os.path.join(a.data, "soleus-contours.json"), "--labels", "all"],
        ["usage error", "label volume"], 2)  # --labels does not apply to this input
# Nothing fitted: an error, nothing written.
refused("none_fitted", [seg, "--labels", "3"], ["no label was fitted", "label 3"], 1)
leftovers = [n for n in os.listdir(w) if ".tmp" in n]
check(not leftovers, f"no temporaries left: {leftovers}")

# --label with --label-names names the solid.
code, out, _ = run(a, "bsfit", seg, "--label", "2", "--label-names", table, "-o", os.path.join(w, "m.json"), "--json")
check(json.loads(out).get("name") == "medial_head" if code == 0 else False, f"--label named from the table: {out[:200]}")

# ---- a label whose fit folds is refused (issue 27), the others written: exit 3 ----
def wrapped(x, y, z):
    # 1: a crescent 240 degrees around a bone of radius 11 (12 mm thick) twisting 60 degrees over
    # 60 mm, not star-shaped about its centroid: the radial section map folds it (measured: worst
    # det J -1.3e5 mm^3, 14% of the volume) and --no-untangle leaves the fold; 2: an ellipsoid
    # beside it, fold-free (proven) as fitted.
    t = -math.pi / 3 * z / 60
    px = math.cos(t) * (x - 30) - math.sin(t) * (y - 30)
    py = math.sin(t) * (x - 30) + math.cos(t) * (y - 30)
    if 2 < z < 58 and 11 <= math.hypot(px, py) <= 23 and abs(math.atan2(py, px)) <= 2 * math.pi / 3:
        return 1
    if ((x - 70) / 8) ** 2 + ((y - 30) / 6) ** 2 + ((z - 30) / 24) ** 2 <= 1:
        return 2
    return 0


fold_seg = nrrd(os.path.join(w, "wrapped.nrrd"), (84, 60, 16), (1.0, 1.0, 4.0), (0, 0, 0), wrapped)
fold_outs = [os.path.join(w, "wrapped" + e) for e in (".json", ".vtu")]
fold_args = [fold_seg, "--labels", "all", "--section-map", "radial", "--no-untangle"]
code, out, err = run(a, "bsfit", *fold_args, *sum((["-o", o] for o in fold_outs), []), "--json",
                     expect_ok=False)
check(code == 3, f"a folding label makes exit 3: {code} {err}")
s = json.loads(out) if out.strip() else {}
by_label = {o["label"]: o for o in s.get("labels", [])}
why = by_label.get(1, {}).get("why", "")
check(by_label.get(1, {}).get("status") == "refused", f"label 1 refused: {by_label.get(1)}")
for word in ("the solid folds (proven) in ", "worst det J -", "at (u, v, w) = (", "folded volume ",
             "untangling was off (--no-untangle)", "--allow-folds"):
    check(word in why, f"label 1's refusal names '{word}': {why}")
check(by_label.get(2, {}).get("status") == "fitted" and by_label.get(2, {}).get("fold_free") is True,
      f"label 2 fitted, fold-free: {by_label.get(2)}")
if check(all(os.path.exists(o) for o in fold_outs), "the fold-free label is written"):
    names = [r["name"] for r in json.load(open(fold_outs[0]))["regions"]]
    check(names == ["label 2"], f"only label 2 is in the solid file: {names}")
# --allow-folds: both written, the summary's WARNING, exit 0.
code, out, err = run(a, "bsfit", *fold_args, "-o", os.path.join(w, "wrapped-all.json"), "--allow-folds")
check(code == 0 and "WARNING: FOLDED (proven)" in out
      and "WARNING: 1 of 2 fitted labels not proven fold-free" in out,
      f"--allow-folds writes the folded label with the WARNING:\n{out}")
check([r["name"] for r in json.load(open(os.path.join(w, "wrapped-all.json")))["regions"]]
      == ["label 1", "label 2"] if code == 0 else False, "--allow-folds writes both labels")

# The shared TotalSegmentator segmentation: shared_bsfit_labels.py.

finish("cli_bsfit_labels")
