"""Shared by the osim_*.py tests: OpenSim 4.6 from PyPI in a virtual environment under the build
directory (made once, under a lock, since ctest may run these tests in parallel), and a way to run
a script with it. Exits 77 (ctest's skip) only when pip cannot reach the package."""
import fcntl
import os
import subprocess
import sys

SKIP = 77
# Messages pip prints when the index cannot be reached (no network, no proxy), not other failures.
UNREACHABLE = ("Could not find a version that satisfies", "NewConnectionError", "Max retries exceeded",
               "Temporary failure in name resolution", "Network is unreachable", "No matching distribution")


def python(venv):
    """The venv's interpreter with opensim importable; makes the venv when it is missing."""
    exe = os.path.join(venv, "bin", "python")
    done = os.path.join(venv, ".opensim-ready")
    os.makedirs(os.path.dirname(os.path.abspath(venv)), exist_ok=True)
    with open(venv.rstrip("/") + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.exists(done):
            subprocess.run([sys.executable, "-m", "venv", "--clear", venv], check=True)
            r = subprocess.run([exe, "-m", "pip", "install", "-q", "opensim==4.6.*"],
                               capture_output=True, text=True, timeout=1800)
            if r.returncode != 0:
                text = r.stdout + r.stderr
                print(text)
                if any(m in text for m in UNREACHABLE):
                    print("osim: cannot install opensim from PyPI here: skipped")
                    sys.exit(SKIP)
                sys.exit("osim: pip install opensim failed")
            open(done, "w").close()
    return exe


def run(venv, script, *argv):
    """Runs a Python script with OpenSim; returns its stdout (fails the test if it fails)."""
    r = subprocess.run([python(venv), "-c", script, *map(str, argv)], capture_output=True, text=True,
                       timeout=1200)
    if r.returncode != 0:
        sys.exit(f"opensim script failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.stdout
