"""bsfit on label volumes and surface meshes end to end: --label, --save-contours, --json, the
fidelity lines, options that belong to other inputs, and bad files with no output left behind."""
import json
import math
import os
import re

from clitest import write_nrrd, args, check, finish, run, write_json

a = args()
w = a.work


def nrrd(path, dims, spacing, label_at):
    return write_nrrd(path, dims, spacing, label_at)


def two_labels(x, y, z):
    # Label 1: an ellipsoid (semi-axes 6, 5, 14 mm about (10, 10, 18)); label 2: a small block.
    if ((x - 10) / 6) ** 2 + ((y - 10) / 5) ** 2 + ((z - 18) / 14) ** 2 <= 1:
        return 1
    return 2 if x < 2 and y < 2 else 0


vol = nrrd(os.path.join(w, "leg.nrrd"), (21, 21, 19), (1.0, 1.0, 2.0), two_labels)


def refused(name, argv, words, code_expected):
    """bsfit exits `code_expected` (1 data, 2 usage: README), its message has `words`, and no output
    is left."""
    target = os.path.join(w, name + ".vtu")
    code, out, err = run(a, "bsfit", *argv, "-o", target, expect_ok=False)
    check(code == code_expected, f"{name}: exit code {code}, expected {code_expected}: {err}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")
    return err


code, out, _ = run(a, "bsfit", "--help")
for word in (".nrrd", ".stl", "--label", "--slice-axis", "--axis", "--slices", "--save-contours", "--json"):
    check(word in out, f"--help mentions {word}")

refused("no_label", [vol], ["several labels", "--label", "1 (", "2 ("], 1)
refused("absent_label", [vol, "--label", "5"], ["label 5 is not in the volume", "1 ("], 1)
refused("bone_on_volume", [vol, "--label", "1", "--bone", vol], ["--bone applies to a profiles input"], 2)
refused("axis_on_volume", [vol, "--label", "1", "--axis", "0,0,1"], ["--axis applies to a surface mesh"], 2)
# An empty --save-contours names no file: a usage error (the fit ran and saved nothing, exit 0).
code, _, err = run(a, "bsfit", vol, "--label", "1", "-o", os.path.join(w, "empty.json"), "--save-contours", "",
                   expect_ok=False)
check(code == 2 and "--save-contours" in err and "an empty path names no file" in err
      and not os.path.exists(os.path.join(w, "empty.json")), f"--save-contours '' is a usage error:\n{err}")

# The fit, its summary for scripts, and the extracted contours.
contours = os.path.join(w, "leg-contours.json")
outs = [os.path.join(w, "leg.vtu"), os.path.join(w, "leg.json")]
code, out, err = run(a, "bsfit", vol, "--label", "1", "-o", outs[0], "-o", outs[1], "--save-contours", contours,
                     "--json")
s = json.loads(out) if code == 0 else {}
exact = 4 / 3 * math.pi * 6 * 5 * 14
check(s.get("type") == "label volume" and "fold_free" in s, f"--json summary: {out}")
check(abs(s.get("volume", 0) - exact) < 0.06 * exact, f"volume near the ellipsoid's {exact:.1f}: {s.get('volume')}")
check(abs(s.get("volume_error", 1)) < 0.06, f"volume against the voxels: {s.get('volume_error')}")
check(0 < s.get("surface_hausdorff", 0) < 2 * 2.0, f"Hausdorff within two slices: {s.get('surface_hausdorff')}")
check(0 < s.get("surface_rms", 0) < 1.0, f"RMS within a pixel: {s.get('surface_rms')}")
check(s.get("source_volume", 0) > 0 and "voxels" in s.get("source_volume_what", ""), "source volume")
check(any("sliced along k" in n for n in s.get("notes", [])), f"notes say how it was sliced: {s.get('notes')}")
# The ellipsoid (z 4 to 32 mm of 0 to 36) is inside the image: no face of it is cut.
check(s.get("cut_by_field_of_view") is False and s.get("cut_faces") == [],
      f"not cut by the field of view: {s.get('cut_by_field_of_view')} {s.get('cut_faces')}")
for o in outs + [contours]:
    check(os.path.exists(o) and os.path.getsize(o) > 0, f"{o} written")
check(contours in s.get("outputs", []), "the contours file is listed among the outputs")
saved = json.load(open(contours))
check(saved["type"] == "contours" and len(saved["contours"]) == s.get("contours"), "contours file layout")
# The saved contours are the ones fitted: fitting them again gives nearly the same solid. Not the
# same to rounding: a contours file carries no pixel size, so the refit smooths each outline by
# its median edge and takes half the median edge as its tolerance (measured: 0.25% apart), so 1%.
code, out2, _ = run(a, "bsfit", contours, "-o", os.path.join(w, "again.json"), "--json")
again = json.loads(out2) if code == 0 else {}
check(abs(again.get("volume", 0) - s.get("volume", 1)) < 1e-2 * s.get("volume", 1),
      f"refit of the saved contours: {again.get('volume')} vs {s.get('volume')}")
leftovers = [f for f in os.listdir(w) if ".tmp" in f]
check(not leftovers, f"no temporaries left: {leftovers}")
# With --save-contours the outputs are staged with the contours file: a .bezier.vtu is still the
# exact Bezier cells (XML version 2.2, HigherOrderDegrees), not a sampled mesh (it was, when its
# temporary's name "x.bezier.tmpN.vtu" picked the format).
exact_vtu = os.path.join(w, "leg.bezier.vtu")
run(a, "bsfit", vol, "--label", "1", "-o", exact_vtu, "--save-contours", os.path.join(w, "c2.json"), "-q")
with open(exact_vtu, "rb") as f:
    whole = f.read()
check(b'version="2.2"' in whole[:300] and b'Name="HigherOrderDegrees"' in whole,
      f"a .bezier.vtu staged with --save-contours holds Bezier cells: {whole[:300]!r}")

# The text summary has the fidelity and source lines.
code, out, _ = run(a, "bsfit", vol, "--label", "1", "-o", os.path.join(w, "t.json"), "--slice-axis", "k")
for line in ("fidelity    boundary to the label's surface", "source      volume", "(--slice-axis)"):
    check(line in out, f"summary has '{line}':\n{out}")

# Options of volumes and meshes on a JSON input, and --save-contours where there are none.
grid = write_json(os.path.join(w, "grid.json"), {
    "type": "grid", "degree": [1, 1, 1], "counts": [2, 2, 2],
    "points": [[i, j, k] for k in range(2) for j in range(2) for i in range(2)]})
refused("slice_axis_on_json", [contours, "--slice-axis", "i"], ["--slice-axis applies to a label volume"], 2)
refused("slices_on_json", [contours, "--slices", "9"], ["--slices applies to a surface mesh"], 2)
refused("save_contours_on_grid", [grid, "--save-contours", os.path.join(w, "none.json")], ["--save-contours"], 2)
check(not os.path.exists(os.path.join(w, "none.json")), "no contours file from a grid")

# Bad volumes.
refused("empty", [nrrd(os.path.join(w, "empty.nrrd"), (8, 8, 6), (1, 1, 2), lambda x, y, z: 0)],
        ["empty.nrrd", "no labelled voxel"], 1)
refused("one_slice", [nrrd(os.path.join(w, "flat.nrrd"), (8, 8, 1), (1, 1, 2), lambda x, y, z: 1)],
        ["one slice"], 1)
with open(os.path.join(w, "junk.nii"), "wb") as f:
    f.write(b"not a NIfTI image at all" * 20)
refused("unreadable", [os.path.join(w, "junk.nii")], ["junk.nii"], 1)


# Meshes: a closed ellipsoid, and the same with a hole.
def ellipsoid_obj(path, hole=False, rings=12, around=16):
    v = [(0, 0, -12.0)]
    for r in range(1, rings):
        th = math.pi * r / rings
        for q in range(around):
            ph = 2 * math.pi * q / around
            v.append((5 * math.sin(th) * math.cos(ph), 4 * math.sin(th) * math.sin(ph), -12 * math.cos(th)))
    v.append((0, 0, 12.0))
    idx = lambda r, q: 1 + (r - 1) * around + q % around
    f = []
    for q in range(around):
        f.append((0, idx(1, q + 1), idx(1, q)))
        for r in range(1, rings - 1):
            f += [(idx(r, q), idx(r, q + 1), idx(r + 1, q + 1)), (idx(r, q), idx(r + 1, q + 1), idx(r + 1, q))]
        f.append((idx(rings - 1, q), idx(rings - 1, q + 1), len(v) - 1))
    if hole:
        del f[20]
    with open(path, "w") as out:
        out.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v)
        out.writelines(f"f {p + 1} {q + 1} {r + 1}\n" for p, q, r in f)
    return path


mesh = ellipsoid_obj(os.path.join(w, "muscle.obj"))
refused("axis_zero", [mesh, "--axis", "0,0,0"], ["--axis: \"0,0,0\" is not a non-zero direction"], 2)
code, out, _ = run(a, "bsfit", mesh, "-o", os.path.join(w, "muscle.vtu"), "--slices", "16", "--json")
m = json.loads(out) if code == 0 else {}
check(m.get("type") == "surface mesh" and not m.get("folded", True) and m.get("contours") == 16, f"mesh fit: {out}")
check(abs(m.get("volume_error", 1)) < 0.05 and m.get("surface_what") == "the mesh", f"mesh fidelity: {out}")
code, out, _ = run(a, "bsfit", mesh, "-o", os.path.join(w, "muscle2.vtu"), "--axis", "0,0,1")
check("from --axis" in out and "fidelity    boundary to the mesh" in out, f"--axis summary:\n{out}")
refused("holed_mesh", [ellipsoid_obj(os.path.join(w, "holed.obj"), hole=True)], ["holed.obj", "not closed"], 1)
refused("label_on_mesh", [mesh, "--label", "1"], ["--label applies to a label volume"], 2)

# A small noisy label (issue 28: it must not cost more than a clean one ten times its size): a
# blob 15 voxels across whose boundary jitters by up to 1.5 voxels, with 15% of its voxels left
# out as holes. Every w count tried folds and none meets the tolerance; the count kept is then the
# fewest within 5% of the best RMS tried, and the search stops where the RMS levels off. It took
# the most layers tried before (22 of 4-22, RMS 0.919 against 0.956 at 6), and untangling its
# 3,520 control points took 28 s. Untangling is off here: this checks the choice, not the fix.
def jitter(i, j, k):
    """A fixed pseudo-random number in [0, 1) per voxel (the same on every run and platform)."""
    h = (i * 73856093) ^ (j * 19349663) ^ (k * 83492791)
    h = (h ^ (h >> 13)) * 1274126177 & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65536.0


def noisy_blob(x, y, z):
    i, j, k = int(x), int(y), int(z)
    r = math.sqrt((x - 11) ** 2 + (y - 11) ** 2 + (0.8 * (z - 13)) ** 2)
    edge = 7.3 + 3.0 * (jitter(i, j, k) - 0.5)
    return 1 if r <= edge and jitter(k, i, j) >= 0.15 else 0


noisy = nrrd(os.path.join(w, "noisy.nrrd"), (23, 23, 27), (1.0, 1.0, 1.0), noisy_blob)
code, out, err = run(a, "bsfit", noisy, "--label", "1", "-o", os.path.join(w, "noisy.json"), "--json",
                     "--no-untangle", "--allow-folds")
notes = json.loads(out).get("notes", []) if code == 0 else []
choice = next((n for n in notes if n.startswith("control points") and "chosen for" in n), "")
tries = [(int(t[0]), float(t[1]), t[2] == ", folds")
         for t in re.findall(r"(\d+) \(RMS ([0-9.]+), volume [-+0-9.]+%(, folds)?\)", choice)]
if check(len(tries) >= 2 and all(f for _, _, f in tries) and "every count tried folds" in choice,
         f"the noisy blob: every w count tried folds:\n{choice}"):
    best = min(r for _, r, _ in tries)
    fewest = next(n for n, r, _ in tries if 0.95 * r <= best)
    kept = int(re.match(r"control points \d+ x \d+ x (\d+) chosen", choice).group(1))
    check(kept == fewest, f"the noisy blob kept {kept} layers, the fewest within 5% of the best RMS is "
          f"{fewest}:\n{choice}")
    # The search stopped at the first try that gained under 5% on the one before.
    gains = [tries[t][1] > 0.95 * tries[t - 1][1] for t in range(1, len(tries))]
    check(gains[-1] and not any(gains[:-1]), f"the noisy blob's count search went on past the level-off:\n{choice}")

# The real tibialis anterior and anconeus (the shared data): shared_bsfit_volume.py.

finish("cli_bsfit_volume")
