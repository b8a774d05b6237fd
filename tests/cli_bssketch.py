"""bssketch end to end under Xvfb: a recorded interaction (vtkInteractorEventRecorder events made
here from known points, replayed with --play) redraws the origin loop of data/profile-example on
its bone, misses once on the background, adds, undoes, redoes, deletes and drags points, saves;
the saved points lie on the bones within depth-buffer precision (measured by bsfit's snapping,
BoneSet's closest point), bsfit fits the saved file, and the screenshot shows bones and solid.
Skipped without Xvfb."""
import json
import math
import os
import re
import shutil
import sys

from clitest import args, check, finish, run
import pngimage

a = args()
w = a.work
if not shutil.which("Xvfb"):
    print("Xvfb is not installed (Debian package xvfb): skipped")
    sys.exit(77)
os.environ.pop("DISPLAY", None)

code, out, _ = run(a, "bssketch", "--help")
check("--play" in out and "origin" in out and "undo" in out and "Xvfb" in out, f"--help:\n{out}")

pe = os.path.join(a.data, "profile-example")
profiles = json.load(open(os.path.join(pe, "profiles.json")))
W, H = 700, 700
# A perspective camera behind the muscle (posterior, -x), looking at the upper bone's origin area.
pos, focal, up = (-600.0, -170.0, 40.0), (-30.0, -170.0, 0.0), (0.0, 1.0, 0.0)
CAMERA = (pos, focal, up)
camera = ",".join(str(c) for c in (*pos, *focal, *up))


def sub(p, q):
    return [x - y for x, y in zip(p, q)]


def dot(p, q):
    return sum(x * y for x, y in zip(p, q))


def cross(p, q):
    return [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]


def unit(p):
    n = math.sqrt(dot(p, p))
    return [x / n for x in p]


def closest_on_triangle(p, a, b, c):
    """The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5)."""
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return a
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        t = d1 / (d1 - d3)
        return [a[i] + t * ab[i] for i in range(3)]
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        t = d2 / (d2 - d6)
        return [a[i] + t * ac[i] for i in range(3)]
    va = d3 * d6 - d5 * d4
    if va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return [b[i] + t * (c[i] - b[i]) for i in range(3)]
    den = 1 / (va + vb + vc)
    v, u = vb * den, vc * den
    return [a[i] + ab[i] * v + ac[i] * u for i in range(3)]


def read_obj(path):
    vs, tris = [], []
    for line in open(path):
        f = line.split()
        if f and f[0] == "v":
            vs.append([float(x) for x in f[1:4]])
        elif f and f[0] == "f":
            ids = [int(x.split("/")[0]) - 1 for x in f[1:]]
            tris += [(ids[0], ids[k], ids[k + 1]) for k in range(1, len(ids) - 1)]
    return vs, tris


def distance_to_mesh(p, mesh):
    vs, tris = mesh
    best = float("inf")
    for i, j, k in tris:
        q = closest_on_triangle(p, vs[i], vs[j], vs[k])
        best = min(best, math.sqrt(dot(sub(p, q), sub(p, q))))
    return best


def pixel(x, cam=None):
    """Window pixel (VTK: from the lower left) of world point x for camera (position, focal point,
    up), by default the one above: view angle 30 degrees vertical, the up vector made orthogonal to
    the view direction as VTK does."""
    pos, focal, up = cam or CAMERA
    back = unit(sub(pos, focal))
    right = unit(cross(up, back))
    upo = cross(back, right)
    e = sub(x, pos)
    ex, ey, ez = dot(e, right), dot(e, upo), dot(e, back)
    t = math.tan(math.radians(15))
    nx, ny = ex / (-ez) / (t * W / H), ey / (-ez) / t
    return int((nx + 1) / 2 * W), int((ny + 1) / 2 * H)


# Stream version 1.1: "EventName x y modifiers keycode repeat keysym".
lines = ["# StreamVersion 1.1"]


def key(k):
    code = ord(k) if len(k) == 1 else 0
    for ev in ("KeyPressEvent", "CharEvent", "KeyReleaseEvent"):
        lines.append(f"{ev} {W // 2} {H // 2} 0 {code} 1 {k}")


def click(x, y, move_to=None):
    lines.append(f"MouseMoveEvent {x} {y} 0 0 0 0")
    lines.append(f"LeftButtonPressEvent {x} {y} 0 0 0 0")
    if move_to:
        for s in range(1, 4):
            mx, my = x + (move_to[0] - x) * s // 3, y + (move_to[1] - y) * s // 3
            lines.append(f"MouseMoveEvent {mx} {my} 0 0 0 0")
        x, y = move_to
    lines.append(f"LeftButtonReleaseEvent {x} {y} 0 0 0 0")


# The file's origin points are 1.5 mm off the upper bone's posterior face: the pixels over them
# show the bone. Clear the origin loop and click it again at those pixels.
targets = [pixel(p) for p in profiles["origin"]]
key("o")
key("n")
for x, y in targets:
    click(x, y)
click(5, H - 5)  # the background, top left: a miss
extra = pixel([-13.0, -80.0, 0.0])
click(*extra)          # a ninth point ...
key("u")               # ... undone,
key("r")               # redone,
lines.append(f"MouseMoveEvent {extra[0]} {extra[1]} 0 0 0 0")
key("x")               # and deleted under the cursor
# Drag the first point 4 pixels down along the bone.
click(*targets[0], move_to=(targets[0][0], targets[0][1] - 4))
key("l")
key("f")
key("s")
events = os.path.join(w, "events.txt")
with open(events, "w") as f:
    f.write("\n".join(lines) + "\n")

saved = os.path.join(w, "sketched.json")
shot = os.path.join(w, "shot.png")
log = os.path.join(w, "picks.log")
recorded = os.path.join(w, "recorded.txt")
code, out, err = run(a, "bssketch", "--profiles", os.path.join(pe, "profiles.json"), "--camera", camera,
                     "--size", f"{W},{H}", "--play", events, "--save", saved, "--screenshot", shot, "--log", log,
                     "--record", recorded)
print(out)
logtext = open(log).read() if os.path.exists(log) else ""
picks = re.findall(r"pick origin: pixel \((\d+), (\d+)\) depth ([0-9.]+) -> .*? differs by ([0-9.e+-]+) mm "
                   r"\(depth precision ([0-9.e+-]+) mm, (\d+) bits", logtext)
print(f"{len(picks)} picks logged; worst exact-pick difference "
      f"{max((float(p[3]) for p in picks), default=0):.3g} mm, depth precision up to "
      f"{max((float(p[4]) for p in picks), default=0):.3g} mm")
# 8 clicks, the extra one, 3 drag moves.
check(len(picks) == 12, f"12 picks on the bone logged, got {len(picks)}:\n{logtext}")
check(logtext.count(f"miss: no bone under pixel (5, {H - 5})") == 1, f"one miss on the background:\n{logtext}")
check("undo" in logtext and "redo" in logtext and "deleted origin point 8" in logtext,
      f"undo, redo, delete:\n{logtext}")
# The depth pick against CGAL's exact ray pick: within 1e-3 mm, far below the 0.05 mm a
# 16-bit buffer with these clipping planes would allow, and above the logged depth precision
# only by the triangle rasterisation's rounding.
check(all(float(p[3]) < 1e-3 for p in picks), "every depth pick within 1e-3 mm of the exact ray pick")
check(os.path.exists(saved), "the profiles were saved")
check(re.search(r"picks +12 on the bones, 1 missed", out), f"summary counts:\n{out}")

if os.path.exists(saved):
    s = json.load(open(saved))
    check(len(s["origin"]) == 8, f"8 origin points saved, got {len(s['origin'])}")
    check(s["bones"] == ["../../../../data/profile-example/upper.obj", "../../../../data/profile-example/lower.obj"]
          or all(os.path.exists(os.path.join(os.path.dirname(saved), b)) for b in s["bones"]),
          f"the bones resolve from the saved file: {s['bones']}")
    # A second algorithm, independent of CGAL: brute-force point-triangle distances to upper.obj.
    # A depth pick lies within its logged distance of the exact ray pick, which is on the surface,
    # so that distance bounds its distance to the surface (1% for the log's 3 digits).
    upper = read_obj(os.path.join(pe, "upper.obj"))
    dist = [distance_to_mesh(p, upper) for p in s["origin"]]
    bound = 1.01 * max(float(p[3]) for p in picks) if picks else 0
    print(f"saved origin points to upper.obj: max {max(dist):.3g} mm (bound {bound:.3g} mm)")
    check(max(dist) <= bound, f"the saved origin points lie on the bone within the pick error: {dist}")
    # bsfit snaps the saved loops to the bones with BoneSet's closest point and says how far each
    # point moved: 0.00 mm (the note rounds to 0.01 mm) means on the surface within that.
    code, fout, _ = run(a, "bsfit", saved, "-o", os.path.join(w, "sketched.vtu"))
    m = re.search(r"snapped the origin points to the bones: moved ([0-9., ]+) mm", fout)
    moved = [float(x) for x in m.group(1).split(",")] if m else []
    check(len(moved) == 8 and max(moved) <= 0.005, f"the saved origin points lie on the bone: {moved}")
    check("no fold (proven)" in fout, f"bsfit fits the saved file without a fold:\n{fout}")
    # The dragged point followed the cursor 4 pixels down the screen (world -y here, ~0.44 mm a
    # pixel at this distance) and stayed on the bone (checked above with the others).
    first = re.search(r"pick origin: pixel \(\d+, \d+\) depth [0-9.]+ -> \(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\)",
                      logtext)
    dy = s["origin"][0][1] - float(first.group(2)) if first else 0
    check(-2.2 < dy < -1.3, f"the drag moved the first point down by {dy:.3f} mm")

# --record wrote what reached the window (VTK's own format); replaying it saves the same file.
again = os.path.join(w, "again.json")
run(a, "bssketch", "--profiles", os.path.join(pe, "profiles.json"), "--camera", camera, "--size", f"{W},{H}",
    "--play", recorded, "--save", again)
check(os.path.exists(again) and open(again).read() == open(saved).read(), "a recorded session replays the same")

img = pngimage.read(shot)
check((img.width, img.height) == (W, H), f"screenshot size {img.width}x{img.height}")
bg = img.rows[2][2]
ivory = sum(1 for _, _, p in img.pixels() if p[0] > 150 and p[2] > 110 and abs(p[0] - p[1]) < 30 and p[0] - p[2] < 70)
red = sum(1 for _, _, p in img.pixels() if p[0] > 110 and p[0] > p[1] + 50 and p[0] > p[2] + 50)
print(f"screenshot: background {bg}, bone pixels {ivory}, muscle pixels {red}")
check(ivory > 0.01 * W * H and red > 0.01 * W * H, "the screenshot shows bones and the solid")

# From scratch on the bare bones: the origin and insertion loops clicked at the example's points
# (seen from farther back, so that both bones show), the axial curve from centroid to centroid.
cam2 = ((-700.0, -200.0, 40.0), (-30.0, -200.0, 0.0), (0.0, 1.0, 0.0))
lines = ["# StreamVersion 1.1"]
key("o")
for p in profiles["origin"]:
    click(*pixel(p, cam2))
key("i")
for p in profiles["insertion"]:
    click(*pixel(p, cam2))
key("s")
scratch_events = os.path.join(w, "scratch.txt")
with open(scratch_events, "w") as f:
    f.write("\n".join(lines) + "\n")
scratch = os.path.join(w, "scratch.json")
code, out, err = run(a, "bssketch", *[os.path.join(pe, b) for b in ("upper.obj", "lower.obj")], "--camera",
                     ",".join(str(c) for c in (*cam2[0], *cam2[1], *cam2[2])), "--size", f"{W},{H}",
                     "--play", scratch_events, "--save", scratch, "--solid", os.path.join(w, "live.json"))
check(re.search(r"picks +16 on the bones, 0 missed", out), f"16 picks from scratch:\n{out}")
if check(os.path.exists(scratch), "the sketch from scratch was saved"):
    s = json.load(open(scratch))
    check(len(s["origin"]) == 8 and len(s["insertion"]) == 8 and len(s["axial"]) == 2,
          f"8 + 8 loop points and a two-point axial curve: {len(s['origin'])}, {len(s['insertion'])}, "
          f"{len(s['axial'])}")
    code, fout, _ = run(a, "bsfit", scratch, "-o", os.path.join(w, "scratch.vtu"), "-o", os.path.join(w, "fit.json"))
    check("no fold (proven)" in fout and "onto lower.obj" in fout, f"bsfit fits the sketch from scratch:\n{fout}")
    # bsfit's solid is the one bssketch drew: bsfit snaps the points again (moving them by the pick
    # error, ~2e-5 mm), so the control points agree to within a few times that; 1e-3 mm allows it.
    live, fit = json.load(open(os.path.join(w, "live.json"))), json.load(open(os.path.join(w, "fit.json")))
    diff = max((max(abs(p - q) for p, q in zip(u, v)) for u, v in zip(live["control_points"], fit["control_points"])),
               default=float("inf"))
    check(len(live["control_points"]) == len(fit["control_points"]) and diff < 1e-3,
          f"bsfit fits the saved file to the solid bssketch showed: control points differ by {diff:.3g} mm")
    print(f"live solid against bsfit's: control points within {diff:.3g} mm")

# Real bones, and bones posed from an OpenSim model (the shared data): shared_bssketch.py.
code, _, err = run(a, "bssketch", "--bodies", "tibia_r", "--save", os.path.join(w, "bad.json"), expect_ok=False)
check(code == 2 and "--osim" in err, f"--bodies without --osim is a usage error: exit {code}\n{err}")

# Bad input: clear errors, nothing saved.
code, _, err = run(a, "bssketch", os.path.join(a.data, "soleus-contours.json"), "--play", events,
                   "--save", os.path.join(w, "bad.json"), expect_ok=False)
check(code != 0 and "soleus-contours.json" in err, f"a non-mesh bone is refused:\n{err}")
code, _, err = run(a, "bssketch", "--profiles", os.path.join(a.data, "soleus-contours.json"), "--play", events,
                   "--save", os.path.join(w, "bad.json"), expect_ok=False)
check(code != 0 and "not a profiles file" in err, f"a non-profiles file is refused:\n{err}")
check(not os.path.exists(os.path.join(w, "bad.json")), "nothing saved on error")
# Paths are checked before the window opens: an event file that is not one (it replayed nothing,
# silently), a screenshot not named .png (a PNG was written under any name), a recording into a
# missing folder (nothing was recorded, silently).
upper_obj = os.path.join(pe, "upper.obj")
not_events = os.path.join(a.data, "soleus-contours.json")
for extra, words in ((["--play", not_events], "not a vtkInteractorEventRecorder file"),
                     (["--play", events, "--screenshot", os.path.join(w, "bad.jpg")], "must be a .png"),
                     (["--play", events, "--record", os.path.join(w, "absent", "r.txt")], "does not exist")):
    code, _, err = run(a, "bssketch", upper_obj, *extra, "--save", os.path.join(w, "bad.json"), expect_ok=False)
    check(code != 0 and words in err, f"{extra}: refused with '{words}':\n{err}")
check(not os.path.exists(os.path.join(w, "bad.json")) and not os.path.exists(os.path.join(w, "bad.jpg")),
      "nothing written on error")
# A --save name longer than the file system holds failed at the first save, after the log and the
# recording were opened: both were left behind. It is refused before anything is opened.
long_save = os.path.join(w, "p" * 295 + ".json")
picks, rec = os.path.join(w, "long-picks.log"), os.path.join(w, "long-record.txt")
code, _, err = run(a, "bssketch", upper_obj, "--play", events, "--save", long_save, "--log", picks, "--record", rec,
                   expect_ok=False)
check(code == 1 and "cannot write: its name is 300 bytes, more than the 243 this folder allows" in err,
      f"a 300-byte --save name refused:\n{err}")
check(not os.path.exists(picks) and not os.path.exists(rec) and not [f for f in os.listdir(w) if ".tmp" in f],
      f"no log, recording or temporary left: {sorted(os.listdir(w))}")
# Empty paths are usage errors (an empty --record recorded nothing, silently).
for option in ("--save", "--record", "--log", "--screenshot"):
    code, _, err = run(a, "bssketch", upper_obj, "--play", events, option, "", expect_ok=False)
    check(code == 2 and option in err and "an empty path names no file" in err, f"{option} '': usage error:\n{err}")

# The overlay's text wraps inside a narrow window: its white glyphs stay off the right edge, on
# more rows than in a wide window (the same lines, broken at spaces).
keys = os.path.join(w, "keys.txt")
with open(keys, "w") as f:
    f.write("# StreamVersion 1.1\nKeyPressEvent 0 0 0 108 1 l\n")
rows = {}
for width in (260, 700):
    narrow = os.path.join(w, f"overlay-{width}.png")
    run(a, "bssketch", "--profiles", os.path.join(pe, "profiles.json"), "--view", "lateral", "--size",
        f"{width},480", "--play", keys, "--save", os.path.join(w, "unused.json"), "--screenshot", narrow)
    shot = pngimage.read(narrow)
    white = [(x, y) for x, y, p in shot.pixels() if tuple(p[:3]) == (255, 255, 255)]
    check(white and max(x for x, _ in white) < width - 4,
          f"{width} px: the text stays inside (rightmost glyph pixel {max(x for x, _ in white) if white else None})")
    rows[width] = len({y for _, y in white})
check(rows[260] > 1.3 * rows[700], f"the narrow window's text wraps onto more rows: {rows}")

# The overlay and the summary carry the fold certificate of the live fit (issue 29). The bundled
# sketch, its loops snapped onto the bones, is proven fold-free.
code, out, _ = run(a, "bssketch", "--profiles", os.path.join(pe, "profiles.json"), "--play", keys, "--size",
                   "300,300", "--save", os.path.join(w, "unused.json"), "--solid", os.path.join(w, "good.json"))
check(code == 0 and re.search(r"solid +fitted; det J in .*: no fold \(proven\)", out)
      and os.path.exists(os.path.join(w, "good.json")), f"the bundled sketch: fold-free, written:\n{out}")
# Its origin loop clicked out of order (a pentagram, 0 3 6 1 4 7 2 5): the loop crosses itself and
# the solid folds. bssketch draws it with the fold (so that the user sees it) and says where; a
# folded solid is never written (--solid), as bsfit refuses it: exit 1.
star = dict(profiles)
star["origin"] = [profiles["origin"][(3 * i) % len(profiles["origin"])] for i in range(len(profiles["origin"]))]
star["bones"] = [os.path.join(pe, b) for b in profiles["bones"]]
star_file = os.path.join(w, "star.json")
with open(star_file, "w") as f:
    json.dump(star, f)
folded_out = os.path.join(w, "folded.json")
code, out, err = run(a, "bssketch", "--profiles", star_file, "--no-untangle", "--play", keys, "--size", "300,300",
                     "--save", os.path.join(w, "unused.json"), "--solid", folded_out, expect_ok=False)
check(code == 1 and re.search(r"solid +fitted; det J in .*FOLDED \(proven\) in \d+ knot-span box.*at \(u, v, w\)", out)
      and "not written: the last solid is not proven fold-free" in err and not os.path.exists(folded_out),
      f"a folded sketch: shown with the fold's place, not written, exit 1: {code}\n{out}\n{err}")

finish("cli_bssketch")
