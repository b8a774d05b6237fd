"""bsfit on profile curves (Sect. 6): the bundled example on its generated bones, --bone and
--end-tolerance, bad inputs refused with the file and JSON path and no output left behind."""
import json
import math
import os
import re

from clitest import args, check, finish, run, write_json

a = args()
w = a.work

code, out, _ = run(a, "bsfit", "--help")
check("profiles" in out and "--bone" in out and "--end-tolerance" in out, f"--help names profiles and --bone:\n{out}")

example = os.path.join(a.data, "profile-example", "profiles.json")
if check(os.path.exists(example), "data/profile-example/profiles.json is bundled"):
    outs = [os.path.join(w, "muscle" + e) for e in (".vtu", ".json", ".vtp", ".obj")]
    code, out, err = run(a, "bsfit", example, *sum((["-o", o] for o in outs), []))
    for o in outs:
        check(os.path.exists(o) and os.path.getsize(o) > 0, f"{o} written")
    check("no fold (proven)" in out, f"bundled profile example fits without folds:\n{out}")
    check("snapped the origin points to the bones" in out and "onto upper.obj" in out, f"snapping reported:\n{out}")
    check("fidelity    loop points to the boundary" in out, f"fidelity line:\n{out}")
    solid = json.load(open(outs[1]))
    check(solid["format"] == "bsolid", "solid file written")

    # The same sketch without "bones" in the file, the bones given with --bone instead.
    doc = json.load(open(example))
    del doc["bones"]
    src = os.path.dirname(example)
    nobones = write_json(os.path.join(w, "nobones.json"), doc)
    # Without its bones the sketch folds at the origin end as fitted (issue 29): with untangling off
    # it is refused and nothing written; untangling (profile fits are untangled, their attachment
    # points kept) removes the fold, moving the boundary by at most 0.5 mm (measured 0.28: the loops
    # are 10 mm across, a pick is good to a millimetre).
    code, out, err = run(a, "bsfit", nobones, "-o", os.path.join(w, "refused.json"), "--no-untangle",
                         expect_ok=False)
    check(code == 1 and "folds (proven)" in err and not os.path.exists(os.path.join(w, "refused.json")),
          f"a folded sketch is refused, nothing written: {code} {err}")
    code, out, err = run(a, "bsfit", nobones, "-o", os.path.join(w, "plain.json"))
    check("snapped" not in out, f"no bones, no snapping:\n{out}")
    moved = re.search(r"untangled by moving control points .*; the boundary moved at most ([0-9.e+-]+) mm", out)
    check("no fold (proven)" in out and moved is not None and float(moved.group(1)) <= 0.5,
          f"the sketch without bones is untangled, the boundary moved at most 0.5 mm:\n{out}")
    code, out, err = run(a, "bsfit", nobones, "-o", os.path.join(w, "snapped.json"),
                         "--bone", os.path.join(src, "upper.obj"), "--bone", os.path.join(src, "lower.obj"))
    check("onto upper.obj" in out and "onto lower.obj" in out and "no fold (proven)" in out, f"--bone snaps:\n{out}")


def refused(name, doc, words, *extra):
    path = write_json(os.path.join(w, name + ".json"), doc)
    target = os.path.join(w, name + ".out.vtu")
    code, out, err = run(a, "bsfit", path, "-o", target, *extra, expect_ok=False)
    check(code != 0, f"{name}: exit code {code}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")
    return err


def ring(cx, cy, cz, r, m):
    import math
    return [[cx + r * math.cos(2 * math.pi * j / m), cy + r * math.sin(2 * math.pi * j / m), cz] for j in range(m)]


good = {"type": "profiles", "units": "mm", "origin": ring(0, 0, 0, 4, 8), "insertion": ring(0, 0, 40, 3, 8),
        "axial": [[0, 0, 0], [0, 0, 40]]}
code, out, err = run(a, "bsfit", write_json(os.path.join(w, "good.json"), good), "-o", os.path.join(w, "good.vtu"))
check("no fold (proven)" in out and "middle loop generated" in out, f"a plain tube fits:\n{out}")

bad = dict(good, origin=good["origin"][:2])
refused("two_points", bad, ["two_points.json", "/origin", "at least 3"])
bad = dict(good, axial=[[5, 0, 0], [0, 0, 40]])
refused("axial_off", bad, ["axial_off.json", "/axial/0", "does not start near the origin loop"])
code, out, err = run(a, "bsfit", os.path.join(w, "axial_off.json"), "-o", os.path.join(w, "loose.vtu"),
                     "--end-tolerance", "2", "--allow-folds")  # an axial curve off its loop folds
check(code == 0 and os.path.exists(os.path.join(w, "loose.vtu")), f"--end-tolerance 2 accepts it: {err}")
pts = [p[:] for p in good["insertion"]]
pts[3] = pts[1]
refused("coincident", dict(good, insertion=pts), ["/insertion/3", "coincide"])
with open(os.path.join(w, "book.obj"), "w") as f:
    f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")
refused("nonmanifold", dict(good, bones=["book.obj"]), ["nonmanifold.json", "/bones/0", "book.obj", "not a manifold"])
refused("missing_bone", dict(good, bones=["nowhere.stl"]), ["/bones/0", "nowhere.stl"])
code, _, err = run(a, "bsfit", os.path.join(w, "good.json"), "-o", os.path.join(w, "x.vtu"),
                   "--bone", os.path.join(w, "nowhere.obj"), expect_ok=False)
check(code != 0 and "nowhere.obj" in err and not os.path.exists(os.path.join(w, "x.vtu")), f"--bone missing file: {err}")
# Bones and the axial curve from an OpenSim model (the shared gait2392): shared_profiles.py.
code, _, err = run(a, "bsfit", os.path.join(w, "good.json"), "--bodies", "tibia_r", "-o",
                   os.path.join(w, "x.json"), expect_ok=False)
check(code == 2 and "--osim" in err, f"--bodies without --osim is a usage error: exit {code}\n{err}")
finish("cli_profiles")
