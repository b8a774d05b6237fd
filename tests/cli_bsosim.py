"""bsosim end to end on a small model written here (no OpenSim needed; tests/osim/ compares with
OpenSim itself): a PinJoint arm below a ground frame at (0, 1, 0), its pivot 0.5 m above the arm's
origin, and a muscle from the ground at (0.2, 1, 0) to the arm 0.7 m below the pivot, so that at
pin angle q the arm's origin is at (0.5 sin q, 1 - 0.5 cos q, 0) m and the moment arm is
0.14 cos q / sqrt(0.53 - 0.28 sin q) m; --coordinate takes degrees; --sweep spans the range; bad
options and files are refused with messages that say what is wrong, and --into writes nothing
when the muscle cannot be made. bsinfo --moment-arm on a straight block along the muscle: the
moment arm of its centroid line in closed form."""
import json
import math
import os

from clitest import args, check, finish, run, write_json

a = args()
w = a.work
MODEL = """<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="pin">
<Ground name="ground"/>
<BodySet><objects><Body name="arm"><mass>2</mass></Body></objects></BodySet>
<JointSet><objects>
 <PinJoint name="elbow"><socket_parent_frame>ground_offset</socket_parent_frame>
  <socket_child_frame>arm_offset</socket_child_frame>
  <coordinates><Coordinate name="q"><default_value>0</default_value><range>-1 1</range></Coordinate></coordinates>
  <frames>
   <PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent>
    <translation>0 1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
   <PhysicalOffsetFrame name="arm_offset"><socket_parent>/bodyset/arm</socket_parent>
    <translation>0 0.5 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
  </frames></PinJoint>
</objects></JointSet>
<ForceSet><objects>
 <Millard2012EquilibriumMuscle name="flexor"><max_isometric_force>500</max_isometric_force>
  <GeometryPath name="path"><PathPointSet><objects>
   <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 1 0</location></PathPoint>
   <PathPoint name="i"><socket_parent_frame>/bodyset/arm</socket_parent_frame><location>0 -0.2 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath></Millard2012EquilibriumMuscle>
</objects></ForceSet></Model></OpenSimDocument>"""
model = os.path.join(w, "pin.osim")
with open(model, "w") as f:
    f.write(MODEL)

code, out, _ = run(a, "bsosim", "--version")
check(out.startswith("bsosim "), f"--version: {out!r}")
code, out, _ = run(a, "bsosim", model)
check("bodies       2 (ground included), joints 1, coordinates 1" in out, f"summary:\n{out}")

q = math.radians(30)
code, out, _ = run(a, "bsosim", model, "--coordinate", "q=30", "--muscle", "flexor", "--moment-arm", "q", "--json")
j = json.loads(out)
check(abs(j["coordinates"]["q"] - q) < 1e-15, f"q = 30 deg read as {j['coordinates']['q']} rad")
arm = j["bodies"]["arm"]
# 1e-15 m: a few roundings of unit-size numbers.
check(max(abs(x - y) for x, y in zip(arm["translation"], [0.5 * math.sin(q), 1 - 0.5 * math.cos(q), 0])) < 1e-15,
      f"arm origin {arm['translation']}")
check(abs(arm["rotation"][0][1] + math.sin(q)) < 1e-15, f"arm rotation {arm['rotation']}")
L = math.sqrt(0.53 - 0.28 * math.sin(q))
flexor = j["muscles"]["flexor"]
check(abs(flexor["length"] - L) < 1e-15, f"length {flexor['length']} != {L}")
# The central difference (h = 1e-6 rad) errs by ~1e-10 m here.
check(abs(flexor["moment_arm"]["q"] - 0.14 * math.cos(q) / L) < 1e-9, f"moment arm {flexor['moment_arm']}")
check(flexor["max_isometric_force"] == 500 and flexor["path"][1]["body"] == "arm", f"muscle {flexor}")

code, out, _ = run(a, "bsosim", model, "--muscle", "flexor", "--moment-arm", "q", "--sweep", "5", "--json")
rows = json.loads(out)["muscles"]["flexor"]["sweep"]["q"]
check([round(r[0], 12) for r in rows] == [-1.0, -0.5, 0.0, 0.5, 1.0], f"sweep values {rows}")
check(all(abs(r[1] - 0.14 * math.cos(r[0]) / math.sqrt(0.53 - 0.28 * math.sin(r[0]))) < 1e-9 for r in rows),
      f"sweep moment arms {rows}")

# A straight block solid has fibres as long as its path: no room for a tendon, refused.
pts = [[10 * i - 5, -5 - 100 * k, 10 * jj - 5] for k in (0, 1) for jj in (0, 1) for i in (0, 1)]
grid = write_json(os.path.join(w, "block.json"), {"type": "grid", "units": "mm", "degree": [1, 1, 1],
                                                  "counts": [2, 2, 2], "points": pts})
block = os.path.join(w, "block.solid.json")
run(a, "bsfit", grid, "-o", block, "--quiet")
into = os.path.join(w, "with-block.osim")
# Exit 2 where the command line is at fault (malformed, clashing or missing options), 1 where the
# model lacks what it names (README, exit codes).
bad = [
    (["--coordinate", "q=abc"], "'abc' is not a number", 2),
    (["--coordinate", "knee=10"], "no coordinate named 'knee'", 1),
    (["--coordinate", "q"], "expected NAME=VALUE", 2),
    (["--moment-arm", "q"], "--moment-arm needs a --muscle", 2),
    (["--muscle", "biceps"], "no muscle named 'biceps'", 1),
    (["--into", into], "--bodies, --path-from and --into need a --solid", 2),
    (["--solid", block, "--path-from", "biceps"], "no muscle named 'biceps'", 1),
    (["--solid", block, "--path-from", "flexor", "--solid-frame", "arm"], "--solid-frame is the frame of --placed", 2),
    (["--solid", block, "--bodies", "arm"], "--solid needs --bodies ORIGIN,INSERTION", 2),
    (["--solid", block, "--bodies", "ground,leg"], "no body named 'leg'", 1),
    (["--solid", block, "--bodies", "ground,arm", "--into", into], "no tendon", 1),
    (["--solid", block, "--bodies", "ground,arm", "--into", os.path.join(w, "missing", "x.osim")], "missing", 1),
    # A misused option is refused before --into writes (it wrote the model, then exited 2).
    (["--solid", block, "--path-from", "flexor", "--name", "flexor_bs", "--into", into, "--moment-arm", "q"],
     "--moment-arm needs a --muscle", 2),
    (["--solid", block, "--path-from", "flexor", "--name", "flexor_bs", "--into", into, "--muscle", "flexor",
      "--moment-arm", "knee"], "no coordinate named 'knee'", 1),
]
for extra, words, expected in bad:
    code, out, err = run(a, "bsosim", model, *extra, expect_ok=False)
    check(code == expected and words in err and ("usage error" in err) == (expected == 2),
          f"bsosim {' '.join(extra)}: exit {code}, stderr {err!r}; expected {expected}, {words!r}")
check(not os.path.exists(into), "a refused --into wrote a file")
for extra in (["--solid", block, "--path-from", "flexor", "--bodies", "ground,arm"],
              ["--solid", block, "--path-from", "flexor", "--sections", "5"],
              ["--solid", block, "--bodies", "ground,arm", "--placed", os.path.join(w, "p.json")]):
    code, out, err = run(a, "bsosim", model, *extra, expect_ok=False)
    check(code == 2 and "usage error" in err, f"bsosim {' '.join(extra)}: exit {code}, stderr {err!r}")

# --path-from: the block's fibres (100 mm along w) with the flexor's own path, and the block
# placed along it: its axis on the path's line, its near end at the origin (0.2, 1, 0) m.
placed = os.path.join(w, "block-placed.json")
code, out, _ = run(a, "bsosim", model, "--solid", block, "--path-from", "flexor", "--name", "flexor_bs",
                   "--placed", placed, "--muscle", "flexor_bs", "--muscle", "flexor", "--moment-arm", "q", "--json")
j = json.loads(out)
new = j["new_muscle"]
check([p["ground"] for p in j["muscles"]["flexor_bs"]["path"]] == [p["ground"] for p in j["muscles"]["flexor"]["path"]],
      f"the copied path {j['muscles']['flexor_bs']['path']}")
check(j["muscles"]["flexor_bs"]["moment_arm"] == j["muscles"]["flexor"]["moment_arm"], "moment arms differ")
# 1e-12 m: roundings of 0.1 m; the pennation of straight fibres along the axis is 0 to the
# eigensolver's precision.
check(abs(new["optimal_fiber_length"] - 0.1) < 1e-12 and abs(new["pennation_angle_at_optimal"]) < 1e-6,
      f"fibres {new}")
check(abs(new["tendon_slack_length"] - (math.sqrt(0.53) - 0.1)) < 1e-12, f"tendon slack {new['tendon_slack_length']}")
pl = json.loads(open(placed).read())
cps = pl["control_points"]
d = [-0.2 / math.sqrt(0.53), -0.7 / math.sqrt(0.53), 0.0]
along = [sum((q[i] - [200, 1000, 0][i]) * d[i] for i in range(3)) for q in cps]
check(abs(min(along)) < 1e-9 and abs(max(along) - 100) < 1e-9, f"placed block spans {min(along)}..{max(along)} mm")
centre = [sum(q[i] for q in cps) / len(cps) for i in range(3)]
off = [centre[i] - [200, 1000, 0][i] for i in range(3)]
t = sum(off[i] * d[i] for i in range(3))
check(math.dist(off, [t * x for x in d]) < 1e-9, f"placed block's centre {centre} is off the path's line")
# In the arm's frame (its origin at (0, 0.5, 0) m, not turned at q = 0): 500 mm lower in y.
in_arm = os.path.join(w, "block-placed-arm.json")
run(a, "bsosim", model, "--solid", block, "--path-from", "flexor", "--placed", in_arm, "--solid-frame", "arm")
arm_cps = json.loads(open(in_arm).read())["control_points"]
check(max(abs(p[i] - q[i] - [0, 500, 0][i]) for p, q in zip(cps, arm_cps) for i in range(3)) < 1e-9,
      "the block placed in the arm frame")
code, out, _ = run(a, "bsosim", model, "--solid", block, "--path-from", "flexor", "--placed", placed)
check("copied from flexor" in out and "solid placed on the path (100 of 728" in out, f"text:\n{out}")
notxml = os.path.join(w, "broken.osim")
with open(notxml, "w") as f:
    f.write("<OpenSimDocument><Model>")
code, _, err = run(a, "bsosim", notxml, expect_ok=False)
check(code == 1 and "broken.osim" in err and "not readable XML" in err, f"broken model: {err!r}")
# bsinfo --moment-arm: a straight block (mm, in the ground frame) from the muscle's origin
# (0.2, 1, 0) m to its insertion (0, 0.3, 0) m at q = 0. Its 11 section centroids lie on that
# line; the last moves with the arm, so the moment arm is the last segment's, from the fixed
# P10 = O + 0.9 (I - O) to I(q) = (0.7 sin q, 1 - 0.7 cos q, 0): -dL/dq = -(I - P10) . I'(q) / |I - P10|.
O, I = [200.0, 1000.0, 0.0], [0.0, 300.0, 0.0]
axis = [I[i] - O[i] for i in range(3)]
n = math.hypot(axis[0], axis[1])
side = [-axis[1] / n * 8, axis[0] / n * 8, 0.0]  # 16 mm wide in the xy-plane, 10 mm in z
corner = lambda end, s1, s2: [end[i] + s1 * side[i] + s2 * [0, 0, 5][i] for i in range(3)]
pts = [corner(end, s1, s2) for end in (O, I) for s2 in (-1, 1) for s1 in (-1, 1)]
grid = write_json(os.path.join(w, "oblique.json"), {"type": "grid", "units": "mm", "degree": [1, 1, 1],
                                                    "counts": [2, 2, 2], "points": pts})
oblique = os.path.join(w, "oblique.solid.json")
run(a, "bsfit", grid, "-o", oblique, "--quiet")
code, out, _ = run(a, "bsinfo", oblique, "--osim", model, "--bodies", "ground,arm", "--solid-frame", "ground",
                   "--moment-arm", "q", "--sweep", "3", "--json")
loa = json.loads(out)["line_of_action"]
check(abs(loa["length"] - math.hypot(0.2, 0.7)) < 1e-12, f"line of action length {loa['length']}")


def expected_arm(q):
    p10 = [0.02, 0.37, 0.0]
    ins = [0.7 * math.sin(q), 1 - 0.7 * math.cos(q), 0.0]
    d = [ins[i] - p10[i] for i in range(3)]
    dI = [0.7 * math.cos(q), 0.7 * math.sin(q), 0.0]
    return -sum(d[i] * dI[i] for i in range(3)) / math.sqrt(sum(x * x for x in d))


# The central difference (h = 1e-6) errs by ~1e-10 m on this 7 cm segment.
check(abs(loa["moment_arm"]["q"] - expected_arm(0)) < 1e-8, f"bsinfo moment arm {loa['moment_arm']}, "
      f"expected {expected_arm(0)}")
check(all(abs(r[1] - expected_arm(r[0])) < 1e-8 for r in loa["sweep"]["q"]), f"bsinfo sweep {loa['sweep']}")
code, out, _ = run(a, "bsinfo", oblique, "--osim", model, "--bodies", "ground,arm", "--solid-frame", "ground",
                   "--moment-arm", "q")
check("moment arm  about q: " in out, f"bsinfo text:\n{out}")
for extra, words, expected in [
        (["--moment-arm", "q"], "--moment-arm needs --osim", 2),
        (["--osim", model], "--osim and --bodies go with --moment-arm", 2),
        (["--osim", model, "--moment-arm", "q", "--bodies", "arm"], "--bodies ORIGIN,INSERTION", 2),
        (["--osim", model, "--moment-arm", "knee", "--bodies", "ground,arm"], "no coordinate named 'knee'", 1)]:
    code, out, err = run(a, "bsinfo", oblique, *extra, expect_ok=False)
    check(code == expected and words in err,
          f"bsinfo {' '.join(extra)}: exit {code}, stderr {err!r}; expected {expected}, {words!r}")
finish("cli_bsosim")
