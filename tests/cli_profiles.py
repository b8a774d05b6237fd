"""bsfit on profile curves (Sect. 6): the bundled example on its generated bones, --bone and
--end-tolerance, bad inputs refused with the file and JSON path and no output left behind."""
import json
import math
import os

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
    # Without its bones the sketch folds at the origin end (issue 29: profile fits are not yet
    # fold-free by construction): refused unless --allow-folds, which writes it with the WARNING.
    code, out, err = run(a, "bsfit", nobones, "-o", os.path.join(w, "refused.json"), expect_ok=False)
    check(code == 1 and "folds (proven)" in err and not os.path.exists(os.path.join(w, "refused.json")),
          f"a folded sketch is refused, nothing written: {code} {err}")
    code, out, err = run(a, "bsfit", nobones, "-o", os.path.join(w, "plain.json"), "--allow-folds")
    check("snapped" not in out, f"no bones, no snapping:\n{out}")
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
# ---- bones and the axial curve from an OpenSim model (--osim --bodies --path) ----
# gait2392's soleus_r: origin and insertion loops (radius 14 and 6 mm, 12 points) about its two path
# points, across the path, snapped to the model's tibia_r and calcn_r posed at the default
# coordinates; the path is the axial curve. Checks: the notes name the path and the posed bones;
# the solid's axis (u = 0) starts and ends at the path points bsosim reports, to 1e-9 mm (the
# profile CVSF interpolates its axial curve at w = 0 and 1; measured 1.2e-13 mm).
model = os.path.join(a.shared_data, "opensim-gait2392", "gait2392_millard2012muscle.osim")
if os.path.exists(model):
    _, out, _ = run(a, "bsosim", model, "--muscle", "soleus_r", "--json")
    ends = [[1000 * c for c in p["ground"]] for p in json.loads(out)["muscles"]["soleus_r"]["path"]]
    d = [q - p for p, q in zip(*ends)]
    t = [x / math.sqrt(sum(y * y for y in d)) for x in d]
    e1 = [0 - t[2] * t[0], 0 - t[2] * t[1], 1 - t[2] * t[2]]
    e1 = [x / math.sqrt(sum(y * y for y in e1)) for x in e1]
    e2 = [t[1] * e1[2] - t[2] * e1[1], t[2] * e1[0] - t[0] * e1[2], t[0] * e1[1] - t[1] * e1[0]]
    loop = lambda c, r: [[c[i] + r * (math.cos(2 * math.pi * j / 12) * e1[i] + math.sin(2 * math.pi * j / 12) * e2[i])
                          for i in range(3)] for j in range(12)]
    sol_profiles = write_json(os.path.join(w, "soleus-osim.json"), {
        "type": "profiles", "units": "mm", "origin": loop(ends[0], 14), "insertion": loop(ends[1], 6)})
    out_json = os.path.join(w, "soleus-osim-solid.json")
    code, out, err = run(a, "bsfit", sol_profiles, "--osim", model, "--bodies", "tibia_r,calcn_r",
                         "--path", "soleus_r", "--end-tolerance", "1", "-o", out_json,
                         "--allow-folds")  # folds where the loops lie on curved bone (issue 29)
    check("the axial curve is the path of soleus_r in gait2392_millard2012muscle.osim" in out
          and "onto tibia_r/tibia_r.vtp" in out and "onto calcn_r/foot.vtp" in out, f"--osim notes:\n{out}")
    if code == 0:
        s = json.load(open(out_json))
        nu, nv, nw = s["counts"]
        cp = s["control_points"]
        worst = max(max(math.dist(cp[j * nu], ends[0]), math.dist(cp[((nw - 1) * nv + j) * nu], ends[1]))
                    for j in range(nv))
        check(worst < 1e-9, f"the solid's axis ends at soleus_r's path points: off by {worst} mm")
    # The file's own axial curve is optional with --path, required without.
    code, _, err = run(a, "bsfit", sol_profiles, "-o", os.path.join(w, "no-axial.json"), expect_ok=False)
    check(code == 1 and "missing key \"axial\"" in err, f"no axial curve and no --path: exit {code}\n{err}")
    code, _, err = run(a, "bsfit", sol_profiles, "--osim", model, "--bodies", "tibia_r,femur",
                       "-o", os.path.join(w, "x.json"), expect_ok=False)
    check(code == 1 and "no body \"femur\"" in err, f"--bodies with an unknown body: exit {code}\n{err}")
    code, _, err = run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "--osim", model,
                       "--path", "soleus_r", "-o", os.path.join(w, "x.json"), expect_ok=False)
    check(code == 2 and "usage error" in err and "applies to a profiles input" in err,
          f"--path on contours is a usage error: exit {code}\n{err}")
else:
    print("gait2392 not found: --osim checks skipped")
code, _, err = run(a, "bsfit", os.path.join(w, "good.json"), "--bodies", "tibia_r", "-o",
                   os.path.join(w, "x.json"), expect_ok=False)
check(code == 2 and "--osim" in err, f"--bodies without --osim is a usage error: exit {code}\n{err}")
finish("cli_profiles")
