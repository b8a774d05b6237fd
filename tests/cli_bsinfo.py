"""bsinfo end to end: text and --json measures of a solid whose volume is known in closed form."""
import json
import math
import os

from clitest import args, check, finish, run, write_json

a = args()
# A 2 x 3 x 4 mm box as a degree-1 grid: the trilinear solid is the box itself (volume 24 mm^3).
pts = [[2 * i, 3 * j, 4 * k] for k in (0, 1) for j in (0, 1) for i in (0, 1)]
grid = write_json(os.path.join(a.work, "box.json"), {
    "type": "grid", "units": "mm", "degree": [1, 1, 1], "counts": [2, 2, 2], "points": pts})
solid = os.path.join(a.work, "box.solid.json")
run(a, "bsfit", grid, "-o", solid, "--quiet")

code, out, _ = run(a, "bsinfo", solid, "--json")
info = json.loads(out)
for key in ("volume", "mass", "centroid", "bbox", "detJ_min", "detJ_max", "units"):
    check(key in info, f"bsinfo --json lacks {key}")
# Rounding only: the Gauss rule integrates the constant det J exactly.
check(abs(info["volume"] - 24.0) < 1e-9, f"volume {info['volume']} != 24")
check(abs(info["mass"] - 24.0 * 1.056e-3) < 1e-12, f"mass {info['mass']} g != 0.025344 g")
check(all(abs(c - e) < 1e-12 for c, e in zip(info["centroid"], [1, 1.5, 2])), "centroid")
check(abs(info["detJ_min"] - 24.0) < 1e-9 and abs(info["detJ_max"] - 24.0) < 1e-9, "det J of a box")
check(info["units"] == "mm", "units")

code, out, _ = run(a, "bsinfo", solid, "--density", "2")
check("volume      24 mm^3" in out, f"text volume line:\n{out}")
check("0.048 g" in out, f"text mass at 2 g/cm^3:\n{out}")

code, out, _ = run(a, "bsinfo", "--help")
check("--density" in out and "--json" in out, "help lists the options")

# Bad input: a grid file is not a solid file; an absent file; exit non-zero with a message.
code, _, err = run(a, "bsinfo", grid, expect_ok=False)
check(code != 0 and "box.json" in err and "/" in err, f"a non-solid file is refused: {err}")
code, _, err = run(a, "bsinfo", os.path.join(a.work, "absent.json"), expect_ok=False)
check(code != 0, "an absent file is refused")
finish("cli_bsinfo")
