"""The cohort workflow (workflow/Snakefile) run by Snakemake 9 (PyPI, in a venv under the build tree,
made once) on a cohort of three subjects made from the shared data: the TotalSegmentator
segmentation (labels 86-89), a copy of it moved by (12, -7, 25) mm and scaled by s = 1.1 through
its NIfTI affine (qform and sform), and a broken file; the two good ones with gait2392 to
personalise. Checks: every job ran (exit 0 with --keep-going, the broken subject recorded rather
than failing the run); the table has every subject x label, the broken one as one "failed" row
naming its file; the copy's volumes are s^3 = 1.331 times the original's within 0.5% (the issue's
bound: the fit samples the surface at slice positions that scale with it, so it is equivariant up
to the slicing); each row's volume and mass equal bsinfo --json on that subject's solid (1e-12
relative: the same computation); each personalised muscle's force in the written model is
V share cos(alpha) / L_opt x 60 N/cm^2 from the table's volume and gait2392's own parameters (1e-9
relative); the Parquet table has the CSV's rows; the figure is a PNG; per-job logs and benchmarks
exist. Then a dry run after touching the copy's segmentation schedules only that subject's jobs (and
the table and figure); record_failures=false makes the broken subject fail its job, as Snakemake
jobs fail; a bad config and a bad subjects row are refused before any job, naming what is wrong.
Exits 77 (skipped) without the shared data or when pip cannot reach PyPI."""
import argparse
import csv
import fcntl
import gzip
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import time

SKIP = 77
UNREACHABLE = ("Could not find a version that satisfies", "NewConnectionError", "Max retries exceeded",
               "Temporary failure in name resolution", "Network is unreachable", "No matching distribution")

p = argparse.ArgumentParser()
for name in ("--bin", "--workflow", "--maps", "--shared-data", "--venv", "--work"):
    p.add_argument(name, required=True)
a = p.parse_args()
seg = os.path.join(a.shared_data, "totalsegmentator-abdomen", "example_seg.nii.gz")
model = os.path.join(a.shared_data, "opensim-gait2392", "gait2392_millard2012muscle.osim")
for path in (seg, model):
    if not os.path.exists(path):
        print(f"workflow_cohort: no {path} (the shared data): skipped")
        sys.exit(SKIP)
failures = []


def check(cond, message):
    if not cond:
        failures.append(message)
        print("FAIL:", message)
    return cond


def venv_python():
    """The venv's interpreter with snakemake 9, matplotlib and (if it installs) pyarrow."""
    exe = os.path.join(a.venv, "bin", "python")
    done = os.path.join(a.venv, ".workflow-ready")
    os.makedirs(os.path.dirname(os.path.abspath(a.venv)), exist_ok=True)
    with open(a.venv.rstrip("/") + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.exists(done):
            subprocess.run([sys.executable, "-m", "venv", "--clear", a.venv], check=True)
            r = subprocess.run([exe, "-m", "pip", "install", "-q", "snakemake>=9,<10", "matplotlib"],
                               capture_output=True, text=True, timeout=1800)
            if r.returncode != 0:
                text = r.stdout + r.stderr
                print(text)
                if any(m in text for m in UNREACHABLE):
                    print("workflow_cohort: cannot install snakemake from PyPI here: skipped")
                    sys.exit(SKIP)
                sys.exit("workflow_cohort: pip install snakemake failed")
            # Optional: Parquet and the SLURM executor; the workflow runs without them.
            for extra in ("pyarrow", "snakemake-executor-plugin-slurm"):
                r = subprocess.run([exe, "-m", "pip", "install", "-q", extra], capture_output=True, text=True,
                                   timeout=1800)
                print(f"workflow_cohort: pip install {extra}: {'ok' if r.returncode == 0 else 'failed'}")
            open(done, "w").close()
    return exe


def has_module(py, name):
    return subprocess.run([py, "-c", f"import {name}"], capture_output=True).returncode == 0


def scaled_copy(src, dst, s, t):
    """The NIfTI-1 file `src` with its affine scaled by s about the origin and moved by t (mm):
    pixdim, the qform's offset and the sform's rows; the voxels unchanged."""
    with gzip.open(src, "rb") as f:
        data = bytearray(f.read())
    assert struct.unpack_from("<i", data, 0)[0] == 348, "a little-endian NIfTI-1 header"
    for i in (1, 2, 3):  # pixdim[1..3]
        (v,) = struct.unpack_from("<f", data, 76 + 4 * i)
        struct.pack_into("<f", data, 76 + 4 * i, v * s)
    for k in range(3):  # qoffset_x, y, z
        (v,) = struct.unpack_from("<f", data, 268 + 4 * k)
        struct.pack_into("<f", data, 268 + 4 * k, v * s + t[k])
    for r in range(3):  # srow_x, y, z: [a, b, c, offset]
        row = list(struct.unpack_from("<4f", data, 280 + 16 * r))
        struct.pack_into("<4f", data, 280 + 16 * r, row[0] * s, row[1] * s, row[2] * s, row[3] * s + t[r])
    with gzip.open(dst, "wb") as f:
        f.write(bytes(data))


py = venv_python()
parquet = has_module(py, "pyarrow")
snakemake = [py, "-m", "snakemake", "-s", os.path.join(a.workflow, "Snakefile")]
shutil.rmtree(a.work, ignore_errors=True)
os.makedirs(a.work)
w = a.work
S = 1.1
scaled_copy(seg, os.path.join(w, "scaled.nii.gz"), S, (12.0, -7.0, 25.0))
with gzip.open(os.path.join(w, "broken.nii.gz"), "wb") as f:
    f.write(b"not a NIfTI file" * 40)
with open(os.path.join(w, "total.csv"), "w") as f:
    f.write("index,name\n86,autochthon_left\n87,autochthon_right\n88,iliopsoas_left\n89,iliopsoas_right\n")
shutil.copy(seg, os.path.join(w, "original.nii.gz"))  # a copy, so that touching it is harmless
with open(os.path.join(w, "subjects.csv"), "w") as f:
    f.write("subject,segmentation,label_table,model,body_mass,height,labels\n"
            f"s1,original.nii.gz,total.csv,{model},70,1.75,86-89\n"
            f"s2,scaled.nii.gz,total.csv,{model},,,86-89\n"
            "broken,broken.nii.gz,total.csv,,,,\n")
config = os.path.join(w, "config.yaml")
with open(config, "w") as f:
    f.write(f"subjects: subjects.csv\nbin: {a.bin}\nmap: {os.path.join(a.maps, 'gait2392-totalsegmentator.csv')}\n"
            f"parquet: {'true' if parquet else 'false'}\n")


def snake(*argv, expect=0):
    r = subprocess.run([*snakemake, "--configfile", config, *argv], cwd=w, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=1200)
    if expect is not None and r.returncode != expect:
        check(False, f"snakemake {' '.join(argv)}: exit {r.returncode}, expected {expect}:\n{r.stdout[-5000:]}")
    return r


start = time.monotonic()
snake("--cores", "2", "--keep-going")
wall = time.monotonic() - start
results = os.path.join(w, "results")
table_path = os.path.join(results, "cohort.csv")
if not check(os.path.exists(table_path), "the cohort table was written"):
    sys.exit(f"workflow_cohort: {len(failures)} check(s) failed")
with open(table_path) as f:
    rows = list(csv.DictReader(f))
by = {(r["subject"], r["name"]): r for r in rows}
names = ["autochthon_left", "autochthon_right", "iliopsoas_left", "iliopsoas_right"]
check(sorted(by) == sorted([(s, n) for s in ("s1", "s2") for n in names] + [("broken", "")]),
      f"every subject x label: {sorted(by)}")
broken = by.get(("broken", ""), {})
check(broken.get("status") == "failed" and "broken.nii.gz" in broken.get("why", ""),
      f"the broken subject failed, naming its file: {broken}")
worst_ratio = 0
for n in names:
    r1, r2 = by.get(("s1", n), {}), by.get(("s2", n), {})
    check(r1.get("status") == "fitted" and r2.get("status") == "fitted", f"{n} fitted in both")
    if r1.get("volume") and r2.get("volume"):
        ratio = float(r2["volume"]) / float(r1["volume"])
        worst_ratio = max(worst_ratio, abs(ratio / S**3 - 1))
        check(abs(ratio / S**3 - 1) <= 0.005, f"{n}: the scaled copy's volume is {ratio:.5f} x, s^3 = {S**3:.5f}")
    check(r1.get("fold_free") == "True", f"s1 {n} fold-free: {r1.get('fold_free')}")
    check(r1.get("fit_seconds") not in ("", None) and r1.get("fit_max_rss_mb") not in ("", None),
          f"s1 {n}: the fit's benchmark in the row")
check(by.get(("s1", "autochthon_left"), {}).get("volume_per_mass_height") not in ("", None),
      "s1 normalised by mass x height")
check(by.get(("s2", "autochthon_left"), {}).get("volume_per_mass_height") == "", "s2 gives no mass: blank")

# Each row equals bsinfo --json on the subject's solid.
for s in ("s1", "s2"):
    info = json.loads(subprocess.run([os.path.join(a.bin, "bsinfo"), os.path.join(results, s, "muscles.json"),
                                      "--json"], capture_output=True, text=True, check=True).stdout)
    regions = {r["name"]: r for r in info["regions"]}
    for n in names:
        row = by.get((s, n), {})
        for key in ("volume", "mass"):
            mine, theirs = float(row.get(key) or "nan"), regions[n][key]
            check(abs(mine - theirs) <= 1e-12 * abs(theirs), f"{s} {n} {key}: table {mine}, bsinfo {theirs}")

# The personalised models: each force from the table's volume and gait2392's own parameters.
base = json.loads(subprocess.run([os.path.join(a.bin, "bsosim"), model, "--json", *sum(
    (["--muscle", m] for m in ("ercspn_l", "ercspn_r", "iliacus_l", "psoas_l", "iliacus_r", "psoas_r")), [])],
    capture_output=True, text=True, check=True).stdout)["muscles"]
for s in ("s1", "s2"):
    out = os.path.join(results, s, "model.osim")
    mine = json.loads(subprocess.run([os.path.join(a.bin, "bsosim"), out, "--json", *sum(
        (["--muscle", m] for m in base), [])], capture_output=True, text=True, check=True).stdout)["muscles"]
    for n in names:
        row = by.get((s, n), {})
        muscles = row.get("model_muscles", "").split()
        check(len(muscles) == (1 if n.startswith("autochthon") else 2), f"{s} {n}: muscles {muscles}")
        total = sum(base[m]["max_isometric_force"] for m in muscles)
        for m in muscles:
            b = base[m]
            v = float(row["volume_cm3"]) * 1e-6 * b["max_isometric_force"] / total
            want = v * math.cos(b["pennation_angle_at_optimal"]) / b["optimal_fiber_length"] * 1e4 * 60
            got = mine[m]["max_isometric_force"]
            check(abs(got - want) <= 1e-9 * want, f"{s} {m}: {got} N in the model, the formula {want} N")
        check(abs(float(row["max_isometric_force"]) - sum(mine[m]["max_isometric_force"] for m in muscles))
              <= 1e-9 * float(row["max_isometric_force"]), f"{s} {n}: the table's force is the model's")

if parquet:
    r = subprocess.run([py, "-c", "import sys, pyarrow.parquet as pq; t = pq.read_table(sys.argv[1]); "
                        "print(t.num_rows, sum(v for v in t.column('volume').to_pylist() if v))",
                        os.path.join(results, "cohort.parquet")], capture_output=True, text=True)
    n_rows, volume_sum = r.stdout.split() if r.returncode == 0 else ("0", "0")
    check(int(n_rows) == len(rows), f"Parquet rows {n_rows}, CSV {len(rows)}: {r.stderr}")
    check(abs(float(volume_sum) - sum(float(x["volume"]) for x in rows if x["volume"])) < 1e-6,
          "Parquet volumes are the CSV's")
else:
    print("workflow_cohort: pyarrow did not install here: no Parquet table checked")
with open(os.path.join(results, "volumes.png"), "rb") as f:
    check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the figure is a PNG")
for s in ("s1", "s2", "broken"):
    check(os.path.exists(os.path.join(results, "logs", s, "fit.log")), f"{s}: a fit log")
with open(os.path.join(results, "logs", "broken", "fit.log")) as f:
    check("exit 1" in f.read(), "the broken fit's log has bsfit's exit 1")

# A re-run after changing s2's segmentation (moved 1 mm more; Snakemake compares the contents of a
# file whose time alone changed) redoes s2 alone, and the table and figure.
scaled_copy(seg, os.path.join(w, "scaled.nii.gz"), S, (13.0, -7.0, 25.0))
r = snake("--dry-run", "--cores", "2")
jobs = [line.split("subject=")[1].split(",")[0].strip() for line in r.stdout.splitlines() if "wildcards: subject=" in line]
rules = sorted({line.split()[1].rstrip(":") for line in r.stdout.splitlines()
                if line.startswith(("rule ", "localrule "))})
check(sorted(jobs) == ["s2", "s2", "s2"], f"the dry run after touching s2 runs s2's fit, measure, personalise: {jobs}")
check(rules == ["all", "figure", "fit", "gather", "measure", "personalise"], f"and the table and figure: {rules}")

# record_failures=false: the broken subject's job fails as Snakemake jobs do; --keep-going goes on.
r = snake("--cores", "1", os.path.join("strict", "broken", "fit.json"), "--keep-going", "--config",
          "record_failures=False", "results=strict", expect=None)
check(r.returncode != 0 and "bsfit failed (exit 1)" in r.stdout, f"record_failures=false fails the job: {r.stdout[-800:]}")

# Bad settings are refused before any job.
r = snake("--dry-run", "--config", "specific_tension=-1", expect=None)
check(r.returncode != 0 and "specific_tension" in r.stdout, f"a negative specific tension refused: {r.stdout[-500:]}")
with open(os.path.join(w, "bad-subjects.csv"), "w") as f:
    f.write("subject,segmentation,height\ns1,original.nii.gz,175\n")
r = snake("--dry-run", "--config", "subjects=bad-subjects.csv", expect=None)
check(r.returncode != 0 and "bad-subjects.csv: row 1 (s1)" in r.stdout and "175" in r.stdout,
      f"a height of 175 m refused naming the row: {r.stdout[-800:]}")

print(f"workflow_cohort: {len(rows)} rows; scaled copy's volumes s^3 within {worst_ratio:.2g}; "
      f"the first run took {wall:.1f} s (2 cores, loaded or not: not asserted)")
if failures:
    sys.exit(f"workflow_cohort: {len(failures)} check(s) failed")
print("workflow_cohort: all checks passed")
