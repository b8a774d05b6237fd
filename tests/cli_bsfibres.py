"""bsfibres end to end: fibres traced in fitted fibre-set solids, the summary's evenness numbers
(Sobol seeds more even than random ones, Fig. 7 of the paper), the .obj and .vtp outputs, seeds that
repeat, and bad input with no output left behind."""
import json
import os
import re

from clitest import args, check, finish, run

a = args()
w = a.work

code, out, _ = run(a, "bsfibres", "--help")
check("--seeds" in out and "sobol" in out and "--line-of-action" in out, f"--help:\n{out}")
code, out, _ = run(a, "bsfibres", "--version")
check(out.startswith("bsfibres "), "--version")

solids = {}
for name in ("fibres-unipennate", "soleus-fibres"):
    solids[name] = os.path.join(w, name + ".solid.json")
    # The fibre soleus's marginal region folds as fitted (cli_bsfit): written with --allow-folds.
    run(a, "bsfit", os.path.join(a.data, name + ".json"), "-o", solids[name], "--quiet", "--allow-folds")

# The soleus: 500 fibres shared out between its three regions, both outputs.
vtp, obj, bez = (os.path.join(w, "soleus" + e) for e in (".vtp", ".obj", ".bezier.vtu"))
code, out, err = run(a, "bsfibres", solids["soleus-fibres"], "-n", "500", "-o", vtp, "-o", obj, "-o", bez)
for line in ("fibres      500, sobol seeds, 64 points each", "evenness    posterior:", "evenness    anterior:",
             "axis        line of action", "length      all:", "pennation   marginal:", "wrote", "time"):
    check(line in out, f"summary has '{line}':\n{out}")
check(os.path.getsize(vtp) > 0 and "<PolyData" in open(vtp, errors="replace").read(2000), "a .vtp is written")
check("<UnstructuredGrid" in open(bez, errors="replace").read(2000), "a .bezier.vtu is written")
t = re.search(r"time        ([0-9.]+) s", out)
check(t and float(t.group(1)) < 30, f"500 fibres in reasonable time: {t and t.group(1)} s")
print("bsfibres, 500 soleus fibres:", t.group(1) if t else "?", "s")

groups, lines, vertices, ok = [], 0, 0, True
with open(obj) as f:
    for line in f:
        if line.startswith("v "):
            vertices += 1
        elif line.startswith("g "):
            groups.append(line[2:].strip())
        elif line.startswith("l "):
            ids = [int(x) for x in line.split()[1:]]
            ok = ok and ids == list(range(vertices - 63, vertices + 1))
            lines += 1
check(lines == 500 and vertices == 500 * 64, f"500 polylines of 64 points: {lines}, {vertices}")
check(ok, "each polyline joins its own 64 vertices in order")
check(groups == ["posterior", "marginal", "anterior"], f"one group per region: {groups}")


def evenness(out):
    """(mean nearest-neighbour ratio, centred discrepancy, random reference ratio, its discrepancy)."""
    m = re.search(r"distance ([0-9.]+) of the hexagonal ideal \(smallest [0-9.]+\), centred L2 discrepancy "
                  r"([0-9.e+-]+); random seeds: ([0-9.]+) \(smallest [0-9.]+\), ([0-9.e+-]+)", out)
    return tuple(float(x) for x in m.groups()) if m else None


# Fig. 7: 50, 100 and 500 fibres in one region, Sobol against random seeds (five seeds each).
uni = solids["fibres-unipennate"]
for n in (50, 100, 500):
    o = os.path.join(w, f"uni{n}.obj")
    code, out, _ = run(a, "bsfibres", uni, "-n", n, "--seeds", "sobol", "-o", o)
    s = evenness(out)
    if not check(s is not None, f"evenness line for n = {n}:\n{out}"):
        continue
    rnd = []
    for seed in range(1, 6):
        code, rout, _ = run(a, "bsfibres", uni, "-n", n, "--seeds", "random", "--seed", seed, "-o", o)
        rnd.append(evenness(rout))
    print(f"n = {n}: sobol ratio {s[0]:.3f} CD {s[1]:.4g}; random ratios "
          f"{[round(r[0], 3) for r in rnd]} CDs {[float('%.3g' % r[1]) for r in rnd]}; "
          f"reference of 16 random sets {s[2]:.3f}, {s[3]:.4g}")
    check(all(s[1] < r[1] for r in rnd), f"n = {n}: Sobol's discrepancy {s[1]} below every random set's")
    check(s[0] > sum(r[0] for r in rnd) / len(rnd), f"n = {n}: Sobol's neighbour ratio {s[0]} above random's mean")
    check(s[0] > s[2] and s[1] < s[3], f"n = {n}: Sobol beats the summary's own random reference")

# Grid seeds: whole grids (22 x 23 for 500).
code, out, _ = run(a, "bsfibres", uni, "-n", 500, "--seeds", "grid", "-o", os.path.join(w, "grid.obj"))
check("fibres      506, grid seeds (whole grids: at least -n)" in out, f"grid of 22 x 23:\n{out}")

# A seed repeats its fibres; another seed moves them.
def traced(seed):
    p = os.path.join(w, f"r{seed}.obj")
    run(a, "bsfibres", uni, "-n", 40, "--seeds", "random", "--seed", seed, "-o", p, "--quiet")
    return open(p).read()


check(traced(3) == traced(3), "the same --seed gives the same fibres")
check(traced(3) != traced(4), "another --seed gives other fibres")

# The tendon as the line of action: the unipennate's truth, 20 degrees (within the 1).
truth = json.load(open(os.path.join(a.data, "fibres-unipennate.json")))["truth"]
code, out, _ = run(a, "bsfibres", uni, "-n", 500, "--line-of-action", "0,0,1", "-o", os.path.join(w, "t.obj"))
m = re.search(r"pennation   mean ([0-9.]+) deg", out)
check(m and abs(float(m.group(1)) - truth["pennation_deg_to_tendon"]["mean"]) < 1.0, f"pennation to z:\n{out}")
check("(given)" in out, "the line of action is reported as given")


def refused(name, *argv, words=()):
    target = os.path.join(w, name + ".vtp")
    code, out, err = run(a, "bsfibres", *argv, "-o", target, expect_ok=False)
    check(code != 0, f"{name}: exit code {code}")
    for word in words:
        check(word in err, f"{name}: message lacks '{word}': {err}")
    check(not os.path.exists(target), f"{name}: no output left")


refused("zero_line", uni, "--line-of-action", "0,0,0", words=["--line-of-action"])
refused("bad_line", uni, "--line-of-action", "up", words=["--line-of-action"])
refused("not_a_solid", os.path.join(a.data, "fibres-unipennate.json"), words=["fibres-unipennate.json", "a \"fibres\" input, not a solid file: fit it first"])
refused("bad_seeds", uni, "--seeds", "halton")
code, _, err = run(a, "bsfibres", uni, "-o", os.path.join(w, "ok.vtp"), "-o", os.path.join(w, "f.vtu"), expect_ok=False)
check(code != 0 and ".vtu" in err and not os.path.exists(os.path.join(w, "ok.vtp")), f"bad extension: {err}")
# Fewer fibres than regions: a region -n shared out by volume leaves none has no statistics. Its
# summary printed "mean nan mm"; it now says so, and no NaN or infinity is printed.
code, out, err = run(a, "bsfibres", solids["soleus-fibres"], "-n", "1", "-o", os.path.join(w, "one.vtp"))
check("nan" not in out.lower() and "inf" not in out.lower(), f"-n 1 over three regions prints no NaN:\n{out}")
check(out.count("no fibres (its share of -n 1 by volume rounds to none)") == 2
      and out.count("no seeds") == 2, f"the two regions without a fibre are said to have none:\n{out}")
leftovers = [f for f in os.listdir(w) if ".tmp" in f]
check(not leftovers, f"no temporaries left: {leftovers}")
finish("cli_bsfibres")
