"""Issue 28: running out of memory is an error, not a crash. bsfit fits a 30 x 30 x 30 grid (27,000
points; about 0.7 GB at its peak) into VTK outputs (.bezier.vtu, .vtp, .vtu) under address-space
limits (`sh -c 'ulimit -v ...; exec bsfit ...'`) from well below its need to above it. Each run must
end either with every output written (exit 0) or in the tools' out-of-memory message (exit 1), no
temporary left and the old output kept byte for byte: never killed by a signal. VTK 9.1's XML
writers crashed (SIGSEGV) when the in-memory document could not grow; under 800 MB this grid did.
Skipped (77) under the sanitizers, whose shadow memory needs terabytes of address space."""
import math
import os
import subprocess
import sys

from clitest import SKIP, args, check, finish, write_json

a = args()
w = a.work
if os.environ.get("BSOLID_SANITIZED") or "ASAN_OPTIONS" in os.environ:
    print("skipped: a sanitizer build (ASan reserves more address space than any limit here)")
    sys.exit(SKIP)

N = 30
pts = []
for k in range(N):
    for j in range(N):
        t = 2 * math.pi * j / N
        for i in range(N):
            r = 1 + 0.1 * i
            pts.append([r * math.cos(t), r * math.sin(t), 0.5 * k])
src = write_json(os.path.join(w, "g30.json"),
                 {"type": "grid", "units": "mm", "degree": [2, 2, 2], "periodic": [False, True, False],
                  "counts": [N, N, N], "points": pts})

OOM = "bsfit: error: out of memory"
outcomes = []
for limit_mb in (500, 650, 800, 1000, 4096):
    folder = os.path.join(w, f"limit-{limit_mb}")
    os.makedirs(folder)
    old = os.path.join(folder, "out.vtu")
    with open(old, "wb") as f:
        f.write(b"old output\n")
    outs = [os.path.join(folder, n) for n in ("out.bezier.vtu", "out.vtp", "out.vtu")]
    cmd = f"ulimit -v {limit_mb * 1024}; exec '{os.path.join(a.bin, 'bsfit')}' '{src}' -q"
    for o in outs:
        cmd += f" -o '{o}'"
    r = subprocess.run(["sh", "-c", cmd], capture_output=True, text=True, timeout=600)
    left = [f for f in os.listdir(folder) if ".tmp" in f]
    label = f"ulimit -v {limit_mb} MB"
    check(r.returncode in (0, 1), f"{label}: exit {r.returncode} (a signal?)\n{r.stdout}\n{r.stderr}")
    check(not left, f"{label}: temporaries left: {left}")
    if r.returncode == 0:
        for o in outs:
            check(os.path.getsize(o) > 1000, f"{label}: {os.path.basename(o)} not written")
        outcomes.append("written")
    elif r.returncode == 1:
        # VTK logs the allocation it could not make (a line of its own) before it throws.
        last = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        check(last.startswith(OOM), f"{label}: does not end in the out-of-memory message:\n{r.stderr}")
        with open(old, "rb") as f:
            check(f.read() == b"old output\n", f"{label}: the old out.vtu was changed")
        for o in outs[:2]:
            check(not os.path.exists(o), f"{label}: {os.path.basename(o)} was written")
        outcomes.append("out of memory")
    print(f"{label}: exit {r.returncode}: {r.stderr.strip()[-160:]}")
# The sweep must reach both ends: a limit it fails under and one it fits in.
check("out of memory" in outcomes, f"no limit ran out of memory: {outcomes}")
check(outcomes[-1] == "written", f"4 GB did not suffice: {outcomes}")
finish("cli_memory_limit")
