"""bsembed and bsdeform end to end (nesting as free-form deformation, Sect. 7): a solid, a mesh and
fibres embedded in an envelope; the unchanged envelope reproduces them to 1e-9 and an affine change
of its lattice moves them by the same affine map to 1e-9 (B-splines are affine invariant: the basis
sums to one); points outside are refused (or, asked for, noted); bad files leave no output."""
import json
import math
import os

from clitest import args, check, finish, run, write_json

a = args()
w = a.work


def clamped(n, p):
    spans = n - p
    return [min(max(i - p, 0), spans) / spans for i in range(n + p + 1)]


def greville(kv, p):
    return [sum(kv[i + 1:i + p + 1]) / p for i in range(len(kv) - p - 1)]


def solid(counts, degree, f, name):
    knots = [clamped(n, p) for n, p in zip(counts, degree)]
    g = [greville(k, p) for k, p in zip(knots, degree)]
    q = [f(u, v, ww) for ww in g[2] for v in g[1] for u in g[0]]
    return {"format": "bsolid", "version": 1, "units": "mm", "name": name, "degree": degree,
            "periodic": [False] * 3, "knots": knots, "control_points": q}


# The envelope: a bent box 20 x 16 x 60; the inner solid: a smaller twisted box well inside it.
outer = solid([5, 4, 7], [2, 2, 3], lambda u, v, ww: [20 * u - 10 + 2 * math.sin(3 * ww), 16 * v - 8, 60 * ww], "box")
inner = solid([3, 3, 5], [2, 2, 2], lambda u, v, ww: [6 * u - 3 + ww, 6 * v - 3, 10 + 40 * ww + u * v], "inner")
outer_json, inner_json = write_json(os.path.join(w, "outer.json"), outer), write_json(os.path.join(w, "inner.json"), inner)

A = [[1.1, 0.2, 0.0], [-0.1, 0.9, 0.2], [0.05, 0.1, 1.3]]
b = [5.0, -3.0, 12.0]


def affine(p):
    return [sum(A[r][c] * p[c] for c in range(3)) + b[r] for r in range(3)]


moved = dict(outer, control_points=[affine(p) for p in outer["control_points"]])
moved_json = write_json(os.path.join(w, "moved.json"), moved)


def dist(p, q):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(p, q)))


code, out, _ = run(a, "bsembed", "--help")
check("--in" in out and "--allow-outside" in out, f"bsembed --help:\n{out}")
code, out, _ = run(a, "bsdeform", "--help")
check("--outer" in out, f"bsdeform --help:\n{out}")

# A solid: its control points are embedded.
nested = os.path.join(w, "nested.json")
code, out, _ = run(a, "bsembed", inner_json, "--in", outer_json, "-o", nested)
check("solid, 45 points" in out and "residual" in out, f"bsembed summary:\n{out}")
nf = json.load(open(nested))
check(nf["format"] == "bsolid-nested" and nf["kind"] == "solid" and len(nf["material_coordinates"]) == 45,
      "the nested file holds one material point per control point")
same, moved_out = os.path.join(w, "same.json"), os.path.join(w, "moved-inner.json")
run(a, "bsdeform", nested, "--outer", outer_json, "-o", same, "-o", os.path.join(w, "same.vtu"))
run(a, "bsdeform", nested, "--outer", moved_json, "-o", moved_out)
q0, q1, q2 = inner["control_points"], json.load(open(same))["control_points"], json.load(open(moved_out))["control_points"]
# 1e-9 mm: the inversion solves to rounding (~1e-14 of the 60 mm envelope) and JSON keeps 17 digits.
e_id = max(dist(p, q) for p, q in zip(q0, q1))
e_aff = max(dist(affine(p), q) for p, q in zip(q0, q2))
check(e_id < 1e-9, f"identity deformation reproduces the inner solid: {e_id:.3g} mm")
check(e_aff < 1e-9, f"an affine change of the envelope moves the inner solid by it: {e_aff:.3g} mm")
print(f"solid: identity {e_id:.2g} mm, affine {e_aff:.2g} mm")

# A mesh: an octahedron inside the envelope, written as OBJ.
oct_obj = os.path.join(w, "octa.obj")
verts = [[4, 0, 30], [-4, 0, 30], [0, 4, 30], [0, -4, 30], [0, 0, 40], [0, 0, 20]]
faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
with open(oct_obj, "w") as f:
    f.writelines(f"v {x} {y} {z}\n" for x, y, z in verts)
    f.writelines(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in faces)
nested_mesh, mesh_out, mesh_vtp = os.path.join(w, "nm.json"), os.path.join(w, "octa-moved.obj"), os.path.join(w, "octa-moved.vtp")
code, out, _ = run(a, "bsembed", oct_obj, "--in", outer_json, "-o", nested_mesh)
check("mesh, 6 points" in out, f"mesh embedded:\n{out}")
run(a, "bsdeform", nested_mesh, "--outer", moved_json, "-o", mesh_out, "-o", mesh_vtp)
code, _, err = run(a, "bsdeform", nested_mesh, "--outer", moved_json, "-o", os.path.join(w, "mesh.json"),
                   expect_ok=False)
check(code != 0 and "the deformed mesh can be written as .obj .vtp" in err
      and not os.path.exists(os.path.join(w, "mesh.json")), f"a mesh is not written as a solid file:\n{err}")
mv = [[float(x) for x in l.split()[1:]] for l in open(mesh_out) if l.startswith("v ")]
mf = [[int(x) - 1 for x in l.split()[1:]] for l in open(mesh_out) if l.startswith("f ")]
e_mesh = max(dist(affine(p), q) for p, q in zip(verts, mv)) if len(mv) == 6 else 1e9
check(e_mesh < 1e-9 and mf == faces, f"the mesh moves by the affine map: {e_mesh:.3g} mm, faces kept")
check("<PolyData" in open(mesh_vtp, errors="replace").read(3000), "a .vtp mesh is written")

# Fibres: bsfibres' polylines in the inner solid, embedded from .obj and from .vtp.
fib_obj, fib_vtp = os.path.join(w, "fibres.obj"), os.path.join(w, "fibres.vtp")
run(a, "bsfibres", inner_json, "-n", "20", "--samples", "8", "-o", fib_obj, "-o", fib_vtp, "--quiet")
fv = [[float(x) for x in l.split()[1:]] for l in open(fib_obj) if l.startswith("v ")]
# Compared with the .obj's vertices: bsfibres writes them to about 10 significant digits, so the
# fibres read from the (full-precision) .vtp differ from them by up to ~1e-8 mm.
for src, tol in ((fib_obj, 1e-9), (fib_vtp, 1e-7)):
    nested_f, fib_out = os.path.join(w, "nf.json"), os.path.join(w, "fibres-moved.obj")
    code, out, _ = run(a, "bsembed", src, "--in", outer_json, "-o", nested_f)
    check("fibres, 160 points" in out, f"fibres from {os.path.basename(src)}:\n{out}")
    run(a, "bsdeform", nested_f, "--outer", moved_json, "-o", fib_out)
    gv = [[float(x) for x in l.split()[1:]] for l in open(fib_out) if l.startswith("v ")]
    lines = [l for l in open(fib_out) if l.startswith("l ")]
    e_f = max(dist(affine(p), q) for p, q in zip(fv, gv)) if len(gv) == len(fv) else 1e9
    check(e_f < tol and len(lines) == 20, f"fibres from {os.path.basename(src)} move by the map: {e_f:.3g} mm")

# Fibres embedded in the solid they were traced in (the bundled contour soleus, whose u = 0 face
# collapses to an axis): every point is inside, and the unchanged solid reproduces them.
sol, sol_fib = os.path.join(w, "soleus.json"), os.path.join(w, "soleus-fibres.obj")
run(a, "bsfit", os.path.join(a.data, "soleus-contours.json"), "-o", sol, "--quiet")
run(a, "bsfibres", sol, "-n", "300", "--samples", "32", "-o", sol_fib, "--quiet")
nested_sol, back = os.path.join(w, "ns.json"), os.path.join(w, "soleus-fibres-back.obj")
code, out, err = run(a, "bsembed", sol_fib, "--in", sol, "-o", nested_sol)
check(code == 0 and "fibres, 9600 points" in out, f"all 9600 soleus fibre points inside:\n{out}{err}")
run(a, "bsdeform", nested_sol, "--outer", sol, "-o", back)
sv = [[float(x) for x in l.split()[1:]] for l in open(sol_fib) if l.startswith("v ")]
bv = [[float(x) for x in l.split()[1:]] for l in open(back) if l.startswith("v ")]
e_s = max(dist(p, q) for p, q in zip(sv, bv)) if len(sv) == len(bv) == 9600 else 1e9
# 1e-7 mm: the .obj's ~10 digits on a 250 mm muscle; the inversion itself residual ~1e-13 mm.
check(e_s < 1e-7, f"the soleus reproduces its own fibres: {e_s:.3g} mm")

# Outside: the inner solid shifted out of the envelope is refused, with nothing written.
out_inner = write_json(os.path.join(w, "out-inner.json"),
                       dict(inner, control_points=[[x, y + 12, z] for x, y, z in q0]))
refused = os.path.join(w, "refused.json")
code, out, err = run(a, "bsembed", out_inner, "--in", outer_json, "-o", refused, expect_ok=False)
check(code != 0 and "outside the envelope" in err and not os.path.exists(refused), f"outside refused:\n{err}")
code, out, err = run(a, "bsembed", out_inner, "--in", outer_json, "-o", refused, "--allow-outside")
check(code == 0 and "note" in out and "outside the envelope" in out, f"--allow-outside notes them:\n{out}")

# A fibre point that is not finite is refused (it was embedded with an infinite residual).
nan_vtp = os.path.join(w, "nan-fibre.vtp")
with open(nan_vtp, "w") as f:
    f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">'
            '<PolyData><Piece NumberOfPoints="2" NumberOfVerts="0" NumberOfLines="1" NumberOfStrips="0" '
            'NumberOfPolys="0"><Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">'
            'nan 0 20 0 0 30</DataArray></Points><Lines><DataArray type="Int64" Name="connectivity" '
            'format="ascii">0 1</DataArray><DataArray type="Int64" Name="offsets" format="ascii">2'
            '</DataArray></Lines></Piece></PolyData></VTKFile>\n')
nan_out = os.path.join(w, "nan-nested.json")
code, _, err = run(a, "bsembed", nan_vtp, "--in", outer_json, "-o", nan_out, "--allow-outside", expect_ok=False)
check(code != 0 and "point 0 is not a finite point" in err and not os.path.exists(nan_out),
      f"a NaN fibre point refused:\n{err}")

# The nested file is JSON: another extension is refused before any work.
code, _, err = run(a, "bsembed", inner_json, "--outer", outer_json, "-o", os.path.join(w, "n.xyz"), expect_ok=False)
check(code != 0 and "name it .json" in err and not os.path.exists(os.path.join(w, "n.xyz")),
      f"a nested file not named .json refused:\n{err}")

# Bad inputs: a nested file of the wrong format, a broken entry, an envelope of another lattice.
bad = write_json(os.path.join(w, "bad.json"), dict(nf, format="bsolid"))
code, _, err = run(a, "bsdeform", bad, "--outer", outer_json, "-o", os.path.join(w, "x.json"), expect_ok=False)
check(code != 0 and "bad.json" in err and "/format" in err and not os.path.exists(os.path.join(w, "x.json")),
      f"wrong format named:\n{err}")
broken = dict(nf)
broken["material_coordinates"] = nf["material_coordinates"][:-1]
bad2 = write_json(os.path.join(w, "bad2.json"), broken)
code, _, err = run(a, "bsdeform", bad2, "--outer", outer_json, "-o", os.path.join(w, "x.json"), expect_ok=False)
check(code != 0 and "/material_coordinates" in err, f"a short material_coordinates named:\n{err}")
other = write_json(os.path.join(w, "other.json"), solid([4, 4, 7], [2, 2, 3], lambda u, v, ww: [u, v, ww], "o"))
code, _, err = run(a, "bsdeform", nested, "--outer", other, "-o", os.path.join(w, "x.json"), expect_ok=False)
check(code != 0 and "lattice differs" in err, f"another lattice refused:\n{err}")
code, _, err = run(a, "bsdeform", nested_mesh, "--outer", outer_json, "-o", os.path.join(w, "x.vtu"), expect_ok=False)
check(code != 0 and ".obj .vtp" in err, f"a mesh cannot become a .vtu:\n{err}")

# Issue 28's silent answers. A fibres .obj with a garbage line or token is refused naming the line
# (it was embedded as if the line were not there).
for name, text, words in (("garbage-line", "v 0 0 20\nv 0 0 30\nthis is garbage\nl 1 2\n",
                           'line 3: "this" is not an OBJ statement'),
                          ("garbage-token", "v 0 0 20\nv 0 0 30\nl 1 x 2\n",
                           'line 3: line corner "x" is not a vertex index')):
    obj = os.path.join(w, name + ".obj")
    with open(obj, "w") as f:
        f.write(text)
    target = os.path.join(w, name + "-nested.json")
    code, _, err = run(a, "bsembed", obj, "--in", outer_json, "-o", target, expect_ok=False)
    check(code == 1 and name + ".obj" in err and words in err and not os.path.exists(target),
          f"{name} refused:\n{err}")
# A point too far for its distance to be a double (1e200 mm) wrote null residuals (NaN and
# infinity have no JSON): refused, naming the point, with nothing written. The solid file's reader
# now refuses coordinates beyond 1e100 (where a volume, a product of three, would overflow), so
# both are refused there, at the JSON path.
far = dict(inner, control_points=[[1e200, 0, 0]] + inner["control_points"][1:])
far_json = write_json(os.path.join(w, "far.json"), far)
target = os.path.join(w, "far-nested.json")
code, out, err = run(a, "bsembed", far_json, "--in", outer_json, "-o", target, "--allow-outside",
                     expect_ok=False)
check(code == 1 and "far.json: at /control_points/0: coordinate 1e+200 is beyond 1e100" in err
      and not os.path.exists(target), f"a point at 1e200 refused:\n{err}")
huge = dict(outer, control_points=[[c * 1e300 for c in p] for p in outer["control_points"]])
huge_json = write_json(os.path.join(w, "huge.json"), huge)
code, _, err = run(a, "bsembed", inner_json, "--in", huge_json, "-o", target, expect_ok=False)
check(code == 1 and "huge.json: at /control_points/0: coordinate" in err and "is beyond 1e100" in err
      and not os.path.exists(target), f"an envelope of 1e300 refused:\n{err}")
# Not a regular file: /dev/zero was answered "out of memory".
code, _, err = run(a, "bsembed", "/dev/zero", "--in", outer_json, "-o", target, expect_ok=False)
check(code == 1 and "/dev/zero: not a regular file (a character device)" in err, f"/dev/zero refused:\n{err}")
os.mkfifo(os.path.join(w, "pipe.json"))
code, _, err = run(a, "bsembed", os.path.join(w, "pipe.json"), "--in", outer_json, "-o", target, expect_ok=False)
check(code == 1 and "pipe.json: not a regular file (a FIFO or pipe)" in err, f"a FIFO refused:\n{err}")

finish("cli_bsembed")
