"""bssim end to end on a small block muscle (10 x 10 x 40 mm, 3 x 3 x 6 control points): an isometric
contraction reaches the maximum isometric force, a free one shortens at constant volume (< 0.5%), no
excitation stays at rest; the .pvd lists its .vtu frames, which carry Activation, FibreStretch and
FibreForce; the CSV has its columns; bad simulation files are refused with nothing written."""
import csv
import os

from clitest import args, check, finish, run, write_json

a = args()
w = a.work


def clamped(n, p):
    s = n - p
    return [min(max(i - p, 0), s) / s for i in range(n + p + 1)]


def greville(k, p):
    return [sum(k[i + 1:i + p + 1]) / p for i in range(len(k) - p - 1)]


counts, degree = [3, 3, 6], [2, 2, 2]
knots = [clamped(n, p) for n, p in zip(counts, degree)]
g = [greville(k, p) for k, p in zip(knots, degree)]
block = write_json(os.path.join(w, "block.json"), {
    "format": "bsolid", "version": 1, "units": "mm", "degree": degree, "periodic": [False] * 3, "knots": knots,
    "control_points": [[10 * u - 5, 10 * v - 5, 40 * t] for t in g[2] for v in g[1] for u in g[0]]})

code, out, _ = run(a, "bssim", "--help")
check("--sim" in out and ".pvd" in out, f"--help:\n{out}")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


# Isometric, full excitation for 100 ms: the tendon force approaches F_max = 60 N (0.6 MPa x 4000 mm^3 / 40 mm).
iso = write_json(os.path.join(w, "iso.json"), {"type": "simulation", "duration": 0.1, "dt": 0.001, "mode": "isometric"})
pvd = os.path.join(w, "iso.pvd")
code, out, _ = run(a, "bssim", block, "--sim", iso, "-o", pvd)
r = rows(os.path.join(w, "iso.csv"))
# A left-handed lattice (z mirrored) has the same volume; the summary printed -4000 for it.
mirrored = write_json(os.path.join(w, "mirrored.json"), {
    "format": "bsolid", "version": 1, "units": "mm", "degree": degree, "periodic": [False] * 3, "knots": knots,
    "control_points": [[10 * u - 5, 10 * v - 5, -40 * t] for t in g[2] for v in g[1] for u in g[0]]})
short = write_json(os.path.join(w, "short.json"), {"type": "simulation", "duration": 0.002, "dt": 0.001})
code, out_m, _ = run(a, "bssim", mirrored, "--sim", short, "-o", os.path.join(w, "mirrored.pvd"))
check("volume      4000 mm^3" in out_m, f"a left-handed solid's volume is positive:\n{out_m}")
check(list(r[0].keys()) == ["time_s", "activation", "length_mm", "tendon_force_N", "fibre_force_N", "volume_mm3"],
      f"CSV columns: {list(r[0].keys())}")
F, act = float(r[-1]["tendon_force_N"]), float(r[-1]["activation"])
# 2%: activation is 0.997 after 100 ms and the links stay at their optimal length.
check(abs(F - 60 * act) < 0.02 * 60, f"isometric force {F:.3f} N at activation {act:.4f} (60 N maximum)")
text = open(pvd).read()
frames = [l.split('file="')[1].split('"')[0] for l in text.splitlines() if "<DataSet" in l]
check(len(frames) == 11 and all(os.path.exists(os.path.join(w, f)) for f in frames), f"11 frames listed: {frames}")
head = open(os.path.join(w, frames[-1]), errors="replace").read()
check(all(f'Name="{n}"' in head for n in ("Activation", "FibreStretch", "FibreForce")), "frames carry the point data")

# Free insertion: shortens, bulges, the volume holds.
free = write_json(os.path.join(w, "free.json"), {"type": "simulation", "duration": 0.04, "dt": 0.001, "mode": "free",
                                                 "excitation": [[0, 0], [0.005, 1]]})
run(a, "bssim", block, "--sim", free, "-o", os.path.join(w, "free.pvd"), "--csv", os.path.join(w, "free-table.csv"))
r = rows(os.path.join(w, "free-table.csv"))
L0, L1 = float(r[0]["length_mm"]), float(r[-1]["length_mm"])
dV = max(abs(float(x["volume_mm3"]) / 4000 - 1) for x in r)
check(L1 < 0.85 * L0, f"a free contraction shortens: {L0} -> {L1} mm")
check(dV < 0.005, f"volume within 0.5%: {100 * dV:.3g}%")
print(f"free: {L0} -> {L1:.2f} mm in 40 ms, volume within {100 * dV:.2g}%")

# No excitation: nothing moves.
rest = write_json(os.path.join(w, "rest.json"), {"type": "simulation", "duration": 0.02, "mode": "free", "excitation": 0})
run(a, "bssim", block, "--sim", rest, "-o", os.path.join(w, "rest.pvd"))
r = rows(os.path.join(w, "rest.csv"))
check(all(abs(float(x["length_mm"]) - 40) < 1e-9 for x in r), "zero excitation stays at rest")

# A regional excitation: only the origin half (w < 0.45) is excited; its frames' Activation shows it
# and the muscle still shortens (less than when excited whole).
reg = write_json(os.path.join(w, "reg.json"), {"type": "simulation", "duration": 0.04, "mode": "free",
                                               "excitation": [[0, 0], [0.005, 1]], "region": {"w": [0, 0.45]}})
run(a, "bssim", block, "--sim", reg, "-o", os.path.join(w, "reg.pvd"))
r = rows(os.path.join(w, "reg.csv"))
Lr = float(r[-1]["length_mm"])
check(L1 < Lr < L0, f"a regional excitation shortens less: {Lr:.2f} mm (whole: {L1:.2f})")
act = float(r[-1]["activation"])
check(0.2 < act < 0.8, f"about half the fibre links are active: mean activation {act:.3f}")

# Bad simulation files: named, nothing written.
for name, sim, what in (("bad-mode", {"type": "simulation", "mode": "sideways"}, "/mode"),
                        ("bad-dt", {"type": "simulation", "duration": 0.01, "dt": 0.1}, "/dt"),
                        ("bad-exc", {"type": "simulation", "excitation": [[0, 0], [0, 1]]}, "/excitation/1/0"),
                        ("bad-type", {"type": "contours"}, "/type"),
                        ("bad-region", {"type": "simulation", "region": {"w": [0.6, 0.2]}}, "/region/w"),
                        # Unknown names were ignored: the whole muscle excited, or a default kept.
                        ("unknown-direction", {"type": "simulation", "region": {"x": [0, 0.5]}},
                         'at /region/x: unknown direction "x" (known: u, v, w)'),
                        ("unknown-key", {"type": "simulation", "durration": 0.05},
                         'at /durration: unknown key "durration" (known: type, duration, dt,'),
                        ("unknown-material", {"type": "simulation", "material": {"stifness": 1e4}},
                         'at /material/stifness: unknown key "stifness" (known: density,')):
    path = write_json(os.path.join(w, name + ".json"), sim)
    target = os.path.join(w, name + "-out.pvd")
    code, _, err = run(a, "bssim", block, "--sim", path, "-o", target, expect_ok=False)
    check(code != 0 and what in err and name in err and not os.path.exists(target)
          and not os.path.exists(os.path.join(w, name + "-out_0000.vtu")), f"{name} refused at {what}:\n{err}")

# An empty --csv names no file: a usage error (it was taken for "not given", the default written).
target = os.path.join(w, "empty-csv.pvd")
code, _, err = run(a, "bssim", block, "--sim", os.path.join(a.data, "simulation-free.json"), "-o", target,
                   "--csv", "", expect_ok=False)
check(code == 2 and "--csv" in err and "an empty path names no file" in err and not os.path.exists(target),
      f"--csv '' is a usage error:\n{err}")

# The inputs docs/tools.md runs ship in data/: the same block, the isometric run reaches F_max within
# 2% (59 N of 60 after 100 ms, activation still rising), the free one shortens below 30 mm (29.373)
# with the volume held to 0.05% (printed 0.0092%).
shipped = os.path.join(a.data, "block-muscle.json")
code, out, _ = run(a, "bssim", shipped, "--sim", os.path.join(a.data, "simulation-isometric.json"),
                   "-o", os.path.join(w, "data-iso.pvd"))
r = rows(os.path.join(w, "data-iso.csv"))
check(abs(float(r[-1]["tendon_force_N"]) - 60) < 1.2, f"data/ isometric run: {r[-1]}")
code, out, _ = run(a, "bssim", shipped, "--sim", os.path.join(a.data, "simulation-free.json"),
                   "-o", os.path.join(w, "data-free.pvd"))
r = rows(os.path.join(w, "data-free.csv"))
vol = [float(x["volume_mm3"]) for x in r]
check(float(r[-1]["length_mm"]) < 30 and max(abs(v - 4000) for v in vol) < 2,
      f"data/ free run: length {r[-1]['length_mm']}, volumes {min(vol)}..{max(vol)}")

finish("cli_bssim")
