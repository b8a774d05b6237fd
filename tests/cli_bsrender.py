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


# Colour by a field: the lookup runs blue (low) to red (high) with a bar on the right. Without
# --color the muscle is one reddish colour, shaded: no blue anywhere.
plain = pngimage.read(os.path.join(w, "solid-superior.png"))
check(not any(bluish(p) for _, _, p in plain.pixels()), "no blue without --color")
png = os.path.join(w, "jacobian.png")
_, out, _ = render(png, solid, "--view", "superior", "--color", "JacobianDeterminant", "--size", "400,240")
check("color       JacobianDeterminant" in out, f"the colour range is reported:\n{out}")
img = pngimage.read(png)
model = [p for x, y, p in img.pixels() if x < 0.84 * img.width and p != WHITE]
bar = [p for x, y, p in img.pixels() if x >= 0.84 * img.width and p != WHITE]
check(len(set(model)) > 50, f"the field varies over the muscle: {len(set(model))} colours")
check(any(bluish(p) for p in bar) and any(reddish(p) for p in bar), "the colour bar runs blue to red")
check(any(bluish(p) for p in model), "det J near 0 at the axis ends shows blue")
# A vector field's component: w of MaterialCoordinates runs from one end (0, blue) to the other.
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
# Anterior view: +z (w increases with z in this stack) points to the picture's left (right = -z).
# (most: the silhouette's edge pixels are shaded almost black).
check(sum(map(reddish, left)) > 0.8 * len(left) and sum(map(bluish, right)) > 0.8 * len(right),
      f"w = 1 (red) on the left, w = 0 (blue) on the right in the anterior view: {left[:2]} {right[:2]}")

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
_, out, _ = render(png, fsolid, fibres, "--view", "lateral", "--color", "PennationAngle")
check("on 1 of 2 input(s)" in out, f"only the fibres have PennationAngle:\n{out}")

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
    _, out, _ = render(png, *bones, psolid, "--view", view, "--size", f"{SIZE},{SIZE}")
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

# Real bones (OpenSim, metres): drawn in millimetres with --mesh-scale.
tibia = os.path.join(a.shared_data, "opensim-bones", "tibia_r.vtp")
if os.path.exists(tibia):
    png = os.path.join(w, "tibia.png")
    render(png, tibia, "--mesh-scale", "1000", "--view", "anterior", "--size", "160,240")
    f = fraction(pngimage.read(png))
    check(0.02 < f < 0.8, f"the OpenSim tibia covers {f:.3f}")
else:
    print("no OpenSim bones in the shared data: that part skipped")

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
