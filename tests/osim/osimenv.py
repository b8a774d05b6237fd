"""Shared by the osim_*.py tests: OpenSim 4.6 from PyPI in a virtual environment under the build
directory (made once, under a lock, since ctest may run these tests in parallel), a way to run a
script with it, the shared gait2392 model, and the tests' checks. Exits 77 (ctest's skip) only when
pip cannot reach the package or the shared data is absent."""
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


def gait2392(shared_data, test):
    """The shared gait2392 model's path; exits 77 (skipped) when the shared data is absent."""
    model = os.path.join(shared_data, "opensim-gait2392", "gait2392_millard2012muscle.osim")
    if not os.path.exists(model):
        print(f"{test}: {model} is absent: skipped")
        sys.exit(SKIP)
    return model


def run_tool(*cmd):
    """Runs one of bsolid's tools; returns its stdout (fails the test if the tool fails)."""
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed:\n{r.stdout}\n{r.stderr}")
    return r.stdout


# The checks of every test script, once (tests/clitest.py).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from clitest import check, finish  # noqa: E402,F401  (re-exported to the osim tests)
