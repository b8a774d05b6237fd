"""bsfit --labels on the shared TotalSegmentator segmentation (../shared/data), one section per run
(--section, one ctest test each: tests/CMakeLists.txt); exits 77 (skipped) without the data.
  totalsegmentator: its four trunk muscles (labels 86-89) named by a CSV table, each fold-free,
                    within 1% of its voxels' volume, and cut by the field of view where it is; a
                    vertebra (31) that still folds refused, saying how near untangling came."""
import json
import os

from clitest import args, check, finish, require_shared, run

a = args()
w = a.work


def totalsegmentator():
    seg = require_shared(a, "totalsegmentator-abdomen", "example_seg.nii.gz")
    names = os.path.join(w, "total.csv")
    with open(names, "w") as f:
        f.write("index,name\n86,autochthon_left\n87,autochthon_right\n88,iliopsoas_left\n89,iliopsoas_right\n")
    out_file = os.path.join(w, "trunk.json")
    code, out, err = run(a, "bsfit", seg, "--labels", "86-89", "--label-names", names, "-o", out_file, "--json")
    s = json.loads(out) if code == 0 else {}
    check(s.get("fitted") == 4 and s.get("fold_free") is True, f"all four fitted fold-free: {err}")
    check([o.get("name") for o in s.get("labels", [])]
          == ["autochthon_left", "autochthon_right", "iliopsoas_left", "iliopsoas_right"],
          f"named by the table: {[o.get('name') for o in s.get('labels', [])]}")
    for o in s.get("labels", []):
        check(abs(o.get("volume_error", 1)) < 0.01, f"{o.get('name')}: volume within 1% of the voxels: {o.get('volume_error')}")
    cut = {o["label"]: o.get("cut_faces") for o in s.get("labels", []) if o.get("cut_by_field_of_view")}
    want = {86: ["k=0", "k=29"], 87: ["k=0", "k=29"], 88: ["k=0"], 89: ["k=0"]}
    check(cut == want, f"the field of view cuts all four, 86 and 87 at both ends: {cut}")
    # A vertebra (label 31) that untangling does not make fold-free: refused, naming the fold as
    # fitted, that untangling was tried, and how near it came (the least folded state it reached,
    # which is not what --allow-folds would keep).
    code, out, err = run(a, "bsfit", seg, "--label", "31", "-o", os.path.join(w, "l31.json"), expect_ok=False)
    check(code == 1, f"label 31 refused (exit 1), not {code}: {err}")
    for words in ("the solid folds (proven)", "untangling was tried (", "(at best ", "folded knot-span box"):
        check(words in err, f"label 31's refusal says {words!r}: {err}")
    check(not os.path.exists(os.path.join(w, "l31.json")), "nothing written for label 31")


{"totalsegmentator": totalsegmentator}[a.section]()
finish(f"shared_bsfit_labels {a.section}")
