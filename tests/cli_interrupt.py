"""Issue 28: an interrupted tool leaves no temporary behind. bsfit fits a 30 x 30 x 30 grid (27,000
points; a 2 s fit, then about 10 s of writing, 5x that under the sanitizers) into VTK outputs (.bezier.vtu, .vtp, .vtu) that it stages under NAME.tmpDIGITS.EXT; it is
sent SIGTERM once a temporary appears (while it writes) and SIGINT in the middle of the fit. Each
time it must end with exit 128 + the signal, say so, leave no temporary, keep the old output byte
for byte and create none of the others. No times are asserted: the test waits for the tool's state
(its signal handlers installed, a temporary on disk), not for a clock."""
import math
import os
import signal
import subprocess
import time

from clitest import args, check, finish, write_json

a = args()
w = a.work
N = 30


def grid(path, n):
    """An n^3 grid input: a thick tube, v closed (the shape of docs/formats/grid.md)."""
    pts = []
    for k in range(n):
        for j in range(n):
            t = 2 * math.pi * j / n
            for i in range(n):
                r = 1 + 0.1 * i
                pts.append([r * math.cos(t), r * math.sin(t), 0.5 * k])
    return write_json(path, {"type": "grid", "units": "mm", "degree": [2, 2, 2],
                             "periodic": [False, True, False], "counts": [n, n, n], "points": pts})


def temporaries(folder):
    return sorted(f for f in os.listdir(folder) if ".tmp" in f)


def catches(pid, sig):
    """True once process `pid` has a handler for `sig` (the SigCgt mask of /proc/PID/status)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return (int(line.split()[1], 16) >> (sig - 1)) & 1 == 1
    except FileNotFoundError:
        pass
    return False


def cpu_seconds(pid):
    """User + system CPU time of process `pid` so far (/proc/PID/stat), 0 once it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return 0.0


def wait_until(proc, ready, what):
    """Polls until ready() or the process ends; False (and a failure) if it ended first."""
    while proc.poll() is None:
        if ready():
            return True
        time.sleep(0.002)
    check(False, f"bsfit ended (exit {proc.returncode}) before {what}")
    return False


src = grid(os.path.join(w, "g30.json"), N)


def interrupted(label, sig, when):
    """Runs bsfit on the grid in its own folder with an old out.vtu; sends `sig` at `when`."""
    folder = os.path.join(w, label)
    os.makedirs(folder)
    old = os.path.join(folder, "out.vtu")
    with open(old, "wb") as f:
        f.write(b"old output\n")
    outs = [os.path.join(folder, n) for n in ("out.bezier.vtu", "out.vtp", "out.vtu")]
    cmd = [os.path.join(a.bin, "bsfit"), src, "-q"]
    for o in outs:
        cmd += ["-o", o]
    # A shell that starts jobs in the background ignores SIGINT for them, and the tools keep an
    # ignored signal ignored: the test's child gets the default dispositions back.
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: [signal.signal(s, signal.SIG_DFL)
                                                for s in (signal.SIGINT, signal.SIGTERM)])
    sent = wait_until(proc, lambda: catches(proc.pid, sig), "its signal handlers were installed")
    if sent and when == "writing":
        sent = wait_until(proc, lambda: temporaries(folder), "a temporary appeared")
    elif sent:  # in the fit: past reading the 1.2 MB input (under 0.1 s of CPU)
        sent = wait_until(proc, lambda: cpu_seconds(proc.pid) >= 0.5, "it had run 0.5 s of CPU")
    if sent:
        if when == "writing":
            print(f"{label}: temporaries on disk when signalled: {temporaries(folder)}")
        proc.send_signal(sig)
    out, err = proc.communicate(timeout=600)
    name = signal.Signals(sig).name
    check(proc.returncode == 128 + sig,
          f"{label}: exit {proc.returncode}, expected {128 + sig}\n{out}\n{err}")
    check(f"bsfit: stopped by {name}" in err, f"{label}: stderr does not say it stopped:\n{err}")
    check(not temporaries(folder), f"{label}: temporaries left: {temporaries(folder)}")
    with open(old, "rb") as f:
        check(f.read() == b"old output\n", f"{label}: the old out.vtu was changed")
    for o in outs[:2]:
        check(not os.path.exists(o), f"{label}: {os.path.basename(o)} was written")
    print(f"{label}: exit {proc.returncode}: {err.strip()}")


interrupted("sigterm-writing", signal.SIGTERM, "writing")
interrupted("sigint-fitting", signal.SIGINT, "fitting")
interrupted("sigterm-fitting", signal.SIGTERM, "fitting")
interrupted("sigint-writing", signal.SIGINT, "writing")
finish("cli_interrupt")
