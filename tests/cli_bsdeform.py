"""bsdeform end to end: a solid embedded by bsembed in a box envelope is re-evaluated in a bent copy
of the envelope (one control point moved: not an affine change, which cli_bsembed.py covers), and
every deformed control point is x'(u, v, w) of the new envelope at its embedded material coordinates,
evaluated independently (clitest.evaluate_solid, de Boor in Python); the summary reports the
envelope's fold certificate (a folded envelope is said, not hidden); --quiet; usage errors exit 2 and
data errors 1, with no output left (README, exit codes)."""
import json
import math
import os

from clitest import args, check, evaluate_solid, finish, run, write_json

a = args()
w = a.work


def box(counts, degree, corner, size, name):
    """A solid file of the box corner + size * (u, v, w): control points at the Greville abscissae
    of clamped uniform knots reproduce it exactly."""
    knots, g = [], []
    for n, p in zip(counts, degree):
        spans = n - p
        kv = [min(max(i - p, 0), spans) / spans for i in range(n + p + 1)]
        knots.append(kv)
        g.append([sum(kv[i + 1:i + p + 1]) / p for i in range(n)])
    q = [[corner[0] + size[0] * u, corner[1] + size[1] * v, corner[2] + size[2] * t]
         for t in g[2] for v in g[1] for u in g[0]]
    return {"format": "bsolid", "version": 1, "units": "mm", "name": name, "degree": degree,
            "counts": counts, "periodic": [False] * 3, "knots": knots, "control_points": q}


# The envelope: a 20 x 20 x 40 mm box, 4 x 4 x 5 control points of degree 2; inside it a smaller box.
env = box([4, 4, 5], [2, 2, 2], [0, 0, 0], [20, 20, 40], "envelope")
inner = box([2, 2, 3], [1, 1, 2], [6, 6, 10], [8, 8, 20], "inner")
env_json, inner_json = write_json(os.path.join(w, "env.json"), env), write_json(os.path.join(w, "inner.json"), inner)
nested = os.path.join(w, "nested.json")
run(a, "bsembed", inner_json, "--in", env_json, "-o", nested, "--quiet")
material = json.load(open(nested))["material_coordinates"] if os.path.exists(nested) else []
check(len(material) == 12, f"one material point per inner control point: {len(material)}")


def idx(i, j, k, n=env["counts"]):
    return (k * n[1] + j) * n[0] + i


# Bent: an interior control point moved 3 mm across x (well short of a fold).
bent = json.loads(json.dumps(env))
bent["control_points"][idx(1, 1, 2)][0] += 3.0
bent_json = write_json(os.path.join(w, "bent.json"), bent)
out_json, out_vtu = os.path.join(w, "inner-bent.json"), os.path.join(w, "inner-bent.vtu")
code, out, err = run(a, "bsdeform", nested, "--outer", bent_json, "-o", out_json, "-o", out_vtu)
for line in ("model       " + nested + " (12 points", "envelope    " + bent_json, "no fold (proven)",
             "wrote       " + out_json, "wrote       " + out_vtu, "time        "):
    check(line in out, f"the summary has '{line}':\n{out}")
got = json.load(open(out_json))["control_points"] if code == 0 else []
# 1e-9 mm: the embedding inverts to ~1e-14 of the 40 mm envelope and JSON keeps 17 digits; the two
# evaluations (C++ and Python) differ by rounding alone, ~1e-14 mm.
err_max = max((math.dist(q, evaluate_solid(bent, *m)) for q, m in zip(got, material)), default=1e9)
check(len(got) == 12 and err_max < 1e-9, f"each point is the bent envelope at its (u, v, w): {err_max:.3g} mm")
# The bend moved the points it reaches: the check above compares a real change, not the identity.
moved = max((math.dist(q, p) for q, p in zip(got, inner["control_points"])), default=0)
check(moved > 0.1, f"the bend moves the inner solid: {moved:.3g} mm")
check("<UnstructuredGrid" in open(out_vtu, errors="replace").read(2000) if os.path.exists(out_vtu) else False,
      "the .vtu is written")
code, out, _ = run(a, "bsdeform", nested, "--outer", bent_json, "-o", os.path.join(w, "q.json"), "--quiet")
check(code == 0 and out == "", f"--quiet prints nothing: {out!r}")

# A folded envelope: the deformation is done, and the summary says the envelope folds (its nested
# model is then mapped non-injectively) rather than hiding it.
folded = json.loads(json.dumps(env))
folded["control_points"][idx(1, 1, 2)][0] += 30.0  # past its +x neighbours: x_u < 0
folded_json = write_json(os.path.join(w, "folded.json"), folded)
code, out, err = run(a, "bsdeform", nested, "--outer", folded_json, "-o", os.path.join(w, "f.json"))
check(code == 0 and "WARNING: FOLDED (proven)" in out, f"a folded envelope is reported:\n{out}{err}")


def refused(name, argv, code_expected, words):
    """bsdeform exits `code_expected`, its stderr has `words`, and none of its outputs exist."""
    targets = [os.path.join(w, name + e) for e in (".json", ".vtu")]
    code, _, err = run(a, "bsdeform", *argv, "-o", targets[0], "-o", targets[1], expect_ok=False)
    check(code == code_expected, f"{name}: exit {code}, expected {code_expected}: {err}")
    for word in words:
        check(word in err, f"{name}: stderr lacks '{word}': {err}")
    check(not any(os.path.exists(t) for t in targets), f"{name}: an output was left")


# Usage (2): no --outer, an output a solid cannot be written as (all outputs or none).
refused("no_outer", [nested], 2, ["bsdeform: usage error:", "--outer"])
refused("bad_output", [nested, "--outer", bent_json, "-o", os.path.join(w, "x.xyz")], 2,
        ["bsdeform: usage error:", "x.xyz", "the deformed solid can be written as"])
check(not os.path.exists(os.path.join(w, "x.xyz")), "no .xyz written")
# Data (1): an envelope of another lattice, a file that is not a nested file.
other = write_json(os.path.join(w, "other.json"), box([5, 4, 5], [2, 2, 2], [0, 0, 0], [20, 20, 40], "other"))
refused("other_lattice", [nested, "--outer", other], 1, ["bsdeform: error:", "lattice differs"])
refused("not_nested", [env_json, "--outer", bent_json], 1, ["bsdeform: error:", "env.json"])
finish("cli_bsdeform")
