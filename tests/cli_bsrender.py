"""bsrender end to end: each kind of input (solid, volume mesh, fibres, bones) drawn off screen,
pictures that are not blank and that match the view asked for, colour by a field with a colour bar,
and bad input with a clear error and no picture. Runs without a display: bsrender starts Xvfb
itself (skipped when Xvfb is not installed)."""
import json
import os
import shutil
import sys

from clitest import args, check, finish, run
import pngimage

a = args()
w = a.work
if not shutil.which("Xvfb"):
    print("Xvfb is not installed (Debian package xvfb): skipped")
    sys.exit(77)
os.environ.pop("DISPLAY", None)  # bsrender must find a display of its own

WHITE = (255, 255, 255)
SIZE = 240  # square pictures without a colour bar: pixels map to model lengths alike both ways


def render(out, *argv, expect_ok=True):
    return run(a, "bsrender", *argv, "-o", out, expect_ok=expect_ok)


def fraction(img):
    n = sum(1 for _, _, p in img.pixels() if p != WHITE)
    return n / (img.width * img.height)


code, out, _ = run(a, "bsrender", "--help")
check("Xvfb" in out and "superior" in out and "--color" in out and "anterior" in out, f"--help:\n{out}")
check(all(o in out for o in ("--no-legend", "--striations", "--up", "viridis", "cool-warm")), f"--help:\n{out}")

# The contour soleus: 80 mm wide (x), 28 thick (y), 240 long (z).
solid = os.path.join(w, "soleus.json")
vtu = os.path.join(w, "soleus.vtu")
run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "-o", solid, "-o", vtu, "--quiet")
_, info, _ = run(a, "bsinfo", solid, "--json")
lo, hi = json.loads(info)["bbox"]
ext = [h - l for l, h in zip(lo, hi)]

# Named views look along an axis with a parallel projection, so the silhouette's width : height is
# the model's extents across the view: anterior (x) shows z across and y up, lateral (z) x across
# and y up, superior (y) z across and x up. Tolerance 6%: the thinnest silhouette is ~22 pixels high
# (1 pixel is 4.5%), and bsinfo's box comes from a 33^3 sample grid.
expect = {"anterior": (2, 1), "lateral": (0, 1), "superior": (2, 0)}
for view, (across, up) in expect.items():
    png = os.path.join(w, f"solid-{view}.png")
    _, out, _ = render(png, solid, "--view", view, "--size", f"{SIZE},{SIZE}")
    check("(solid)" in out, f"{view}: the input is a solid:\n{out}")
    img = pngimage.read(png)
    check((img.width, img.height) == (SIZE, SIZE), f"{view}: picture size {img.width}x{img.height}")
    f = fraction(img)
    check(0.02 < f < 0.8, f"{view}: object pixels cover {f:.3f} of the picture")
    x0, y0, x1, y1 = pngimage.bbox(img, lambda x, y, p: p != WHITE)
    got = (x1 - x0 + 1) / (y1 - y0 + 1)
    want = ext[across] / ext[up]
    print(f"{view}: silhouette {x1 - x0 + 1} x {y1 - y0 + 1} px, width/height {got:.3f}, model {want:.3f}, "
          f"covers {f:.3f}")
    check(abs(got / want - 1) < 0.06, f"{view}: silhouette width/height {got:.3f}, model extents give {want:.3f}")
    # The longest extent fills the picture but for the 4% margins on each side.
    check(abs(max(x1 - x0 + 1, y1 - y0 + 1) / SIZE - 0.92) < 0.03, f"{view}: framed tightly")

# A DISPLAY that names no server is no display either: bsrender starts Xvfb all the same.
os.environ["DISPLAY"] = ":987"
png = os.path.join(w, "unreachable.png")
render(png, solid, "--size", "64,64")
check(os.path.exists(png), "drawn with DISPLAY naming no server")
os.environ.pop("DISPLAY")

# The volume mesh draws the same outer surface as the solid file.
png = os.path.join(w, "vtu.png")
_, out, _ = render(png, vtu, "--view", "superior", "--size", f"{SIZE},{SIZE}")
check("(volume mesh)" in out, f"a .vtu is a volume mesh:\n{out}")
b_vtu = pngimage.bbox(pngimage.read(png), lambda x, y, p: p != WHITE)
b_solid = pngimage.bbox(pngimage.read(os.path.join(w, "solid-superior.png")), lambda x, y, p: p != WHITE)
check(all(abs(p - q) <= 2 for p, q in zip(b_vtu, b_solid)), f".vtu and .json silhouettes: {b_vtu} {b_solid}")


def bluish(p):
    return p[2] > p[0] + 60 and p[2] > p[1] - 20


def reddish(p):
    return p[0] > p[2] + 60 and p[0] > p[1] + 60


def near(p, want, tol=12):
    return all(abs(a - b) <= tol for a, b in zip(p, want))


def bar_colours(img):
    """The colour bar's pixels top to bottom: the longest run of non-white pixels down the column
    through the middle of the bar (the bar strip is the right 16%, the bar 0.05..0.32 of it)."""
    x = int(0.84 * img.width + 0.185 * 0.16 * img.width)
    best, run = [], []
    for y in range(img.height):
        p = img.rows[y][x]
        if p != WHITE:
            run.append(p)
            if len(run) > len(best):
                best = list(run)
        else:
            run = []
    return best


# Colour by a field, with a bar on the right. Without --color the muscle is one reddish colour,
# shaded: no blue anywhere.
plain = pngimage.read(os.path.join(w, "solid-superior.png"))
check(not any(bluish(p) for _, _, p in plain.pixels()), "no blue without --color")
# det J: cool-warm centred on 0 (bar -max .. max), so an unfolded solid (det J >= 0) shows no blue,
# and det J is exactly 0 on the collapsed axis u = 0 (the centres of the end caps), not noise.
png = os.path.join(w, "jacobian.png")
_, out, _ = render(png, solid, "--view", "superior", "--color", "JacobianDeterminant", "--size", "400,240")
check("color       JacobianDeterminant 0 .. " in out and "cool-warm -" in out,
      f"det J from exactly 0, on a symmetric cool-warm bar:\n{out}")
img = pngimage.read(png)
model = [p for x, y, p in img.pixels() if x < 0.84 * img.width and p != WHITE]
check(len(set(model)) > 50, f"the field varies over the muscle: {len(set(model))} colours")
check(not any(bluish(p) for p in model), "det J >= 0: nothing below the map's white centre (blue)")
check(any(near(p, (221, 221, 221), 30) for p in model), "det J near 0 at the axis ends shows the map's grey-white")
# The bar is drawn unlit, so its pixels are the table's colours: Moreland's cool-warm ends and centre
# (0.230, 0.299, 0.754), (0.865, 0.865, 0.865), (0.706, 0.016, 0.150); tolerance 12/255 per channel.
bar = bar_colours(img)
check(len(bar) > 100, f"the colour bar is {len(bar)} pixels tall")
# The red end is VTK's Msh interpolation's (185, 22, 41), 18/255 from the published red: tolerance 20
# there.
check(near(bar[0], (180, 4, 38), 20) and near(bar[-1], (59, 76, 192)) and near(bar[len(bar) // 2], (221, 221, 221)),
      f"cool-warm bar: top {bar[0]}, middle {bar[len(bar) // 2]}, bottom {bar[-1]}")
# Other scalars: viridis. w of MaterialCoordinates runs from one end (0, purple) to the other (1,
# yellow); the bar's ends and middle are viridis' published entries 255, 0 and 128 ((253, 231, 37),
# (68, 1, 84), (33, 145, 140)), tolerance 12/255.
png = os.path.join(w, "w-bar.png")
_, out, _ = render(png, solid, "--view", "superior", "--color", "MaterialCoordinates:2", "--size", "400,240")
check("MaterialCoordinates[2] 0 .. 1" in out and "viridis" in out, f"the bar names the component:\n{out}")
bar = bar_colours(pngimage.read(png))
check(len(bar) > 100 and near(bar[0], (253, 231, 37)) and near(bar[-1], (68, 1, 84))
      and near(bar[len(bar) // 2], (33, 145, 140)),
      f"viridis bar: top {bar[0]}, middle {bar[len(bar) // 2]}, bottom {bar[-1]}")
png = os.path.join(w, "w.png")
render(png, solid, "--view", "anterior", "--color", "MaterialCoordinates:2", "--no-color-bar",
       "--size", f"{SIZE},{SIZE}")
img = pngimage.read(png)
cols = {}
for x, y, p in img.pixels():
    if p != WHITE:
        cols.setdefault(x, []).append(p)
xs = sorted(cols)
left, right = cols[xs[2]], cols[xs[-3]]


def yellowish(p):  # viridis' top, by hue (red about green, little blue): shading only darkens it
    return p[1] > 40 and p[0] > 0.7 * p[1] and p[2] < 0.3 * p[1]


def purplish(p):
    return p[2] > p[1] + 25 and p[0] > p[1]


# Anterior view: +z (w increases with z in this stack) points to the picture's left (right = -z).
# (most: the silhouette's edge pixels are shaded almost black).
print(f"w: {sum(map(yellowish, left))} of {len(left)} yellow on the left, {sum(map(purplish, right))} of {len(right)} purple on the right")
check(sum(map(yellowish, left)) > 0.8 * len(left) and sum(map(purplish, right)) > 0.8 * len(right),
      f"w = 1 (yellow) on the left, w = 0 (purple) on the right in the anterior view: {left[:2]} {right[:2]}")

# Fibres (bsfibres' .vtp) as tubes, coloured by their pennation, inside the solid.
fsolid = os.path.join(w, "uni.json")
fibres = os.path.join(w, "fibres.vtp")
run(a, "bsfit", os.path.join(a.data, "fibres-unipennate.json"), "-o", fsolid, "--quiet")
run(a, "bsfibres", fsolid, "-n", "100", "-o", fibres)
png = os.path.join(w, "fibres.png")
_, out, _ = render(png, fibres, "--view", "lateral", "--size", f"{SIZE},{SIZE}")
check("(fibres)" in out, f"a .vtp of polylines is fibres:\n{out}")
f = fraction(pngimage.read(png))
check(0.02 < f < 0.8, f"fibres cover {f:.3f} of the picture")
png = os.path.join(w, "fibres-pennation.png")
_, out, _ = render(png, fsolid, fibres, "--view", "lateral", "--color", "PennationAngle:1")
check("color       PennationAngle[1] " in out and "on 1 of 2 input(s)" in out,
      f"only the fibres have PennationAngle; the bar names the component:\n{out}")
# A vector field is coloured by one component, never by its norm: without :K it is an error that
# lists the components by name.
code, _, err = render(os.path.join(w, "norm.png"), fibres, "--color", "PennationAngle", expect_ok=False)
check(code != 0 and "PennationAngle:0 (origin), PennationAngle:1 (insertion)" in err,
      f"a vector field without a component:\n{err}")
check(not os.path.exists(os.path.join(w, "norm.png")), "no picture for a vector field without :K")

# Bones and a solid sketched on them (data/profile-example): the muscle lies posterior (-x) of the
# bones, so on the picture's left in the lateral view (right = +x) and on its right in the medial.
pe = os.path.join(a.data, "profile-example")
bones = [os.path.join(pe, "upper.obj"), os.path.join(pe, "lower.obj")]
psolid = os.path.join(w, "sketched.json")
run(a, "bsfit", os.path.join(pe, "profiles.json"), "-o", psolid, "--quiet")


def ivory(p):
    return p[0] > 150 and p[2] > 120 and abs(p[0] - p[1]) < 30 and p[0] - p[2] < 60


def centre_x(img, keep):
    xs = [x for x, y, p in img.pixels() if keep(p)]
    return sum(xs) / len(xs) if xs else None


for view, muscle_left in (("lateral", True), ("medial", False)):
    png = os.path.join(w, f"bones-{view}.png")
    _, out, _ = render(png, *bones, psolid, "--view", view, "--size", f"{SIZE},{SIZE}", "--no-legend")
    check(out.count("(mesh)") == 2, f"the .obj files are meshes:\n{out}")
    img = pngimage.read(png)
    f = fraction(img)
    check(0.02 < f < 0.8, f"{view}: bones and muscle cover {f:.3f}")
    m, b = centre_x(img, reddish), centre_x(img, ivory)
    check(m is not None and b is not None and (m < b) == muscle_left,
          f"{view}: muscle centre x {m}, bone centre x {b}")

# A perspective camera from the front and above.
png = os.path.join(w, "camera.png")
render(png, *bones, "--camera", "400,100,0,0,-160,0,0,1,0", "--size", "200,200")
f = fraction(pngimage.read(png))
check(0.02 < f < 0.8, f"camera view covers {f:.3f}")

# Real bones (OpenSim, metres) drawn in millimetres with --mesh-scale: shared_bsrender.py.

# Region colours and the legend. A two-region solid file: the soleus and a copy 100 mm further
# anterior (+x), coloured red and blue in the file ("color"). The superior view (x up) shows them
# one above the other.
with open(solid) as f:
    single = json.load(f)
keys = {k: v for k, v in single.items() if k not in ("format", "version", "units", "name", "source")}
moved = dict(keys, control_points=[[p[0] + 100, p[1], p[2]] for p in keys["control_points"]])
two = os.path.join(w, "two.json")
with open(two, "w") as f:
    json.dump({"format": "bsolid", "version": 1, "units": "mm",
               "regions": [dict(keys, name="red_head", color=[1, 0, 0]),
                           dict(moved, name="blue_head", color=[0, 0, 1])]}, f)


def pure_red(p):
    return p[0] > 120 and p[1] < 40 and p[2] < 40


def pure_blue(p):
    return p[2] > 120 and p[0] < 40 and p[1] < 40


png = os.path.join(w, "regions.png")
_, out, _ = render(png, two, "--view", "superior", "--size", "400,300")
check("legend      red_head  1.000 0.000 0.000" in out and "legend      blue_head  0.000 0.000 1.000" in out,
      f"the regions in their own colours, in the legend:\n{out}")
img = pngimage.read(png)
model = [p for x, y, p in img.pixels() if x < 0.8 * img.width]
strip = [p for x, y, p in img.pixels() if x >= 0.8 * img.width]
check(sum(map(pure_red, model)) > 500 and sum(map(pure_blue, model)) > 500,
      f"red and blue regions: {sum(map(pure_red, model))} red, {sum(map(pure_blue, model))} blue pixels")
# The legend strip (right 20%) holds the swatches, drawn unlit in the entries' colours (tolerance
# 12/255), and the names' dark text.
check(any(near(p, (255, 0, 0)) for p in strip) and any(near(p, (0, 0, 255)) for p in strip),
      "the legend's red and blue swatches")
check(sum(1 for p in strip if max(p) < 100) > 20, "the legend's text")
b = pngimage.bbox(img, lambda x, y, p: x < 0.8 * img.width and (pure_red(p) or pure_blue(p)))
png = os.path.join(w, "regions-no-legend.png")
_, out, _ = render(png, two, "--view", "superior", "--size", "400,300", "--no-legend")
check(not any(l.startswith("legend") for l in out.splitlines()) and "colour      red_head  1.000" in out,
      f"--no-legend:\n{out}")
img = pngimage.read(png)
nb = pngimage.bbox(img, lambda x, y, p: pure_red(p) or pure_blue(p))
# The scene is centred in the model's viewport: the left 80% with the legend, the whole width
# without (tolerance 3 pixels).
check(b[2] < 0.8 * img.width and abs((b[0] + b[2]) / 2 - 0.4 * img.width) <= 3
      and abs((nb[0] + nb[2]) / 2 - 0.5 * img.width) <= 3,
      f"--no-legend: no strip, the model centred on the whole width: with legend {b}, without {nb}")
# Regions without a colour and separate inputs: distinct palette colours, none repeating a colour a
# file gives (the first region's is the palette's first, the muscle red, which is then skipped).
with open(two) as f:
    two_plain = json.load(f)
two_plain["regions"][0]["color"] = [0.8, 0.33, 0.3]
del two_plain["regions"][1]["color"]
mixed = os.path.join(w, "mixed.json")
with open(mixed, "w") as f:
    json.dump(two_plain, f)
_, out, _ = render(os.path.join(w, "mixed.png"), mixed, solid, vtu, *bones, "--size", "200,200")
cols = [tuple(map(float, line.split()[-3:])) for line in out.splitlines() if line.startswith("legend")]
check(len(cols) == 6 and len(set(cols)) == 6, f"six things, six colours:\n{out}")
check(all(max(abs(a - b) for a, b in zip(c, (0.8, 0.33, 0.3))) >= 0.12 for c in cols[1:]),
      f"no palette colour repeats the file's own:\n{out}")
# The camera frames every input: two solids 100 mm apart in x fill the superior view's height.
_, out, _ = render(os.path.join(w, "frame.png"), solid, mixed, "--view", "superior", "--size", "300,300", "--no-legend")
b = pngimage.bbox(pngimage.read(os.path.join(w, "frame.png")), lambda x, y, p: p != WHITE)
check(abs(max(b[2] - b[0] + 1, b[3] - b[1] + 1) / 300 - 0.92) < 0.03, f"both inputs framed: {b}")

# Striations: stripes along the fibres (w) on the solid, so down a column across the muscle (the
# superior view: w across, x up) the brightness rises and falls once per stripe; smooth shading
# alone rises and falls at most twice. 32 stripes around, about 15 across the visible half.


def column_peaks(img):
    x = img.width // 2
    ys = [y for y in range(img.height) if img.rows[y][x] != WHITE]
    g = [sum(img.rows[y][x]) for y in range(ys[0] + 2, ys[-1] - 1)]
    # Peaks of at least 30 (of 765) above both neighbouring troughs: shading noise is smaller.
    peaks, lo, hi, rising = 0, g[0], g[0], True
    for v in g[1:]:
        if rising:
            hi = max(hi, v)
            if hi - v > 30:
                peaks, rising, lo = peaks + 1, False, v
        else:
            lo = min(lo, v)
            if v - lo > 30:
                rising, hi = True, v
    return peaks


png = os.path.join(w, "striations.png")
_, out, _ = render(png, solid, "--view", "superior", "--size", "600,600", "--striations")
check("striations  on 1 of 1 input(s)" in out, f"the solid is striated:\n{out}")
striped = column_peaks(pngimage.read(png))
render(os.path.join(w, "smooth.png"), solid, "--view", "superior", "--size", "600,600")
smooth = column_peaks(pngimage.read(os.path.join(w, "smooth.png")))
print(f"striations: {striped} brightness peaks across the muscle, {smooth} without")
check(10 <= striped <= 20 and smooth <= 2, f"striations: {striped} peaks, {smooth} without")
# bsfit's .vtp surface carries TCoords and is striated too; the fibres are not.
surf = os.path.join(w, "soleus.vtp")
run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "-o", surf, "--quiet")
_, out, _ = render(os.path.join(w, "striated-vtp.png"), surf, fibres, "--striations", "--size", "100,100")
check("striations  on 1 of 2 input(s)" in out, f"the .vtp surface is striated, the fibres not:\n{out}")

# --up: the anterior view with +z up shows the soleus standing (y across, z up).
png = os.path.join(w, "up.png")
render(png, solid, "--view", "anterior", "--up", "0,0,1", "--size", f"{SIZE},{SIZE}")
x0, y0, x1, y1 = pngimage.bbox(pngimage.read(png), lambda x, y, p: p != WHITE)
got, want = (x1 - x0 + 1) / (y1 - y0 + 1), ext[1] / ext[2]
# Tolerance 10%: the silhouette is ~26 pixels wide (1 pixel is 4%).
check(abs(got / want - 1) < 0.1, f"--up 0,0,1: width/height {got:.3f}, model {want:.3f}")

# A solid file that declares an image frame (bsfit from a label volume: "frame": "RAS", +z
# superior, +y anterior): the named views follow it. The soleus lies along z, so seen from the
# front (camera at +y, up +z) it stands: x across, z up; from the right (camera at +x) y across.
# Far from the origin too (the box once kept 1 in every range, framing the model off centre).
ras = json.load(open(solid))
ras["frame"] = "RAS"
shift = [300.0, -200.0, 900.0]
ras["control_points"] = [[c + d for c, d in zip(q, shift)] for q in ras["control_points"]]
ras_file = os.path.join(w, "soleus-ras.json")
with open(ras_file, "w") as f:
    json.dump(ras, f)
for view, (across, up) in {"anterior": (0, 2), "right": (1, 2), "superior": (0, 1)}.items():
    png = os.path.join(w, f"ras-{view}.png")
    _, out, _ = render(png, ras_file, "--view", view, "--size", f"{SIZE},{SIZE}")
    check("frame       RAS (declared by the solid files)" in out, f"{view}: the frame is said:\n{out}")
    x0, y0, x1, y1 = pngimage.bbox(pngimage.read(png), lambda x, y, p: p != WHITE)
    got, want = (x1 - x0 + 1) / (y1 - y0 + 1), ext[across] / ext[up]
    # Tolerance 10%, as for --up above; and centred within 3 pixels both ways.
    check(abs(got / want - 1) < 0.1, f"RAS {view}: width/height {got:.3f}, model {want:.3f}")
    check(abs((x0 + x1) / 2 - SIZE / 2) <= 3 and abs((y0 + y1) / 2 - SIZE / 2) <= 3,
          f"RAS {view}: centred: {(x0, y0, x1, y1)}")
code, _, err = render(os.path.join(w, "ras-lateral.png"), ras_file, "--view", "lateral", expect_ok=False)
check(code == 2 and "use --view left or --view right" in err, f"lateral refused in an image frame: {err}")
code, _, err = render(os.path.join(w, "mixed.png"), ras_file, solid, expect_ok=False)
check(code == 1 and "declare different frames" in err, f"mixed frames refused: {err}")

# Bad input: a clear error, non-zero exit, no picture.
junk = os.path.join(w, "junk.vtp")
with open(junk, "w") as f:
    f.write("not xml at all\n")
txt = os.path.join(w, "notes.txt")
with open(txt, "w") as f:
    f.write("hello\n")
bad = [
    ((solid, "--color", "Nope"), "no input has a field Nope"),
    ((solid, "--color", "JacobianDeterminant:1"), "has 1 component(s), no component 1"),
    ((solid, "--view", "sideways"), "unknown view \"sideways\""),
    ((junk,), "junk.vtp: not a VTK XML PolyData file"),
    ((txt,), "notes.txt: unknown input kind"),
    ((solid, "--size", "100"), "--size takes W,H"),
    ((solid, "--size", "0,600"), "in 16..8192"),
    ((solid, "--size", "1e12,600"), "in 16..8192"),
    ((solid, "--camera", "1,2,3,1,2,3,0,1,0"), "--camera: the position must differ"),
    ((solid, "--view", "superior", "--up", "0,2,0"), "--up: zero or along the direction of the superior view"),
    ((solid, "--up", "0,1"), "--up takes"),
    ((os.path.join(a.data, "soleus-contours.json"),), "soleus-contours.json"),
]
for argv, message in bad:
    png = os.path.join(w, "bad.png")
    code, out, err = render(png, *argv, expect_ok=False)
    check(code != 0 and message in err, f"{argv}: exit {code}, error names '{message}':\n{err}")
    check(not os.path.exists(png), f"{argv}: no picture left behind")
code, _, err = render(os.path.join(w, "picture.jpg"), solid, expect_ok=False)
check(code != 0 and "must be a .png" in err, f"a .jpg output is refused:\n{err}")
_, out, _ = render(os.path.join(w, "quiet.png"), solid, "--size", "64,64", "-q")
check(out == "" and os.path.exists(os.path.join(w, "quiet.png")), f"-q prints nothing:\n{out}")
leftovers = [n for n in os.listdir(w) if n.startswith("bad") or ".tmp" in n]
check(not leftovers, f"no temporaries: {leftovers}")

finish("cli_bsrender")
