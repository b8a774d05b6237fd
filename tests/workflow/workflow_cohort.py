"""The cohort workflow (workflow/Snakefile) run by Snakemake 9 (PyPI, in a venv under the build tree,
made once) on a cohort of three subjects made from the shared data: the TotalSegmentator
segmentation (labels 86-89), a copy of it moved by (12, -7, 25) mm and scaled by s = 1.1 through
its NIfTI affine (qform and sform), and a broken file; the two good ones with gait2392 to
personalise. Checks: every job ran (exit 0 with --keep-going, the broken subject recorded rather
than failing the run); the table has every subject x label, the broken one as one "failed" row
naming its file; the copy's volumes are s^3 = 1.331 times the original's within 0.5% (the issue's
bound: the fit samples the surface at slice positions that scale with it, so it is equivariant up
to the slicing); each row's volume and mass equal bsinfo --json on that subject's solid (1e-12
relative: the same computation); each row's fibre architecture (fibres, fibre length, pennation,
PCSA, force) equals bsinfo --json --architecture on that solid with the same 40 fibres (1e-12
relative); each personalised muscle's force in the written model is V share cos(alpha) / L_opt x
60 N/cm^2 from the table's volume and gait2392's own parameters (1e-9 relative); the Parquet table
has the CSV's rows; the good subjects' pictures are 320 x 240 PNGs and the broken one's row names
none; both figures (volumes, fold-free share) are PNGs; per-job logs and benchmarks exist. A failed
architecture (its report replaced by a failure record, the table gathered again) empties those
fields of that subject's rows alone and says why, the others unchanged. Then a dry run after
touching the copy's segmentation schedules only that subject's jobs (and the table and figures);
record_failures=false makes the broken subject fail its job, as Snakemake jobs fail; a bad config
and a bad subjects row are refused before any job, naming what is wrong.
Exits 77 (skipped) without the shared data or when pip cannot reach PyPI."""
import argparse
import csv
import json
import os
import shutil
import subprocess
import time

import cohort
from cohort import S, check

p = argparse.ArgumentParser()
for name in ("--bin", "--workflow", "--maps", "--shared-data", "--venv", "--work"):
    p.add_argument(name, required=True)
a = p.parse_args()
seg, model = cohort.shared_inputs(a.shared_data)
py = cohort.venv_python(a.venv)
parquet = cohort.has_module(py, "pyarrow")
w = a.work
config = cohort.make_cohort(w, seg, model, a.bin, a.maps, parquet)
snakemake = [py, "-m", "snakemake", "-s", os.path.join(a.workflow, "Snakefile")]


def snake(*argv, expect=0):
    r = subprocess.run([*snakemake, "--configfile", config, *argv], cwd=w, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=1200)
    if expect is not None and r.returncode != expect:
        check(False, f"snakemake {' '.join(argv)}: exit {r.returncode}, expected {expect}:\n{r.stdout[-5000:]}")
    return r


start = time.monotonic()
snake("--cores", "2", "--keep-going")
wall = time.monotonic() - start
worst_ratio = cohort.check_results(w, a.bin, model, py, parquet)
if worst_ratio is None:
    cohort.finish("workflow_cohort")

# A failed architecture step: s2's report a failure record (as run_tool.py writes it), the table
# gathered again from a copy of the results: s2's rows have empty architecture fields and say why,
# s1's are unchanged, and every row is still there.
copy = os.path.join(w, "results-failed-architecture")
shutil.rmtree(copy, ignore_errors=True)
shutil.copytree(os.path.join(w, "results"), copy)
with open(os.path.join(copy, "s2", "architecture.json"), "w") as f:
    json.dump({"failed": True, "tool": "bsinfo", "exit": 1, "error": "bsinfo: error: no fibre could be traced"}, f)
r = subprocess.run([py, os.path.join(a.workflow, "scripts", "gather.py"), "--subjects", os.path.join(copy, "subjects.json"),
                    "--results", copy, "--csv", os.path.join(copy, "cohort.csv")], capture_output=True, text=True)
check(r.returncode == 0, f"gather with a failed architecture: {r.stderr}")
with open(os.path.join(w, "results", "cohort.csv")) as f:
    before = {(x["subject"], x["name"]): x for x in csv.DictReader(f)}
with open(os.path.join(copy, "cohort.csv")) as f:
    after = {(x["subject"], x["name"]): x for x in csv.DictReader(f)}
check(sorted(after) == sorted(before), f"a failed architecture keeps every row: {sorted(after)}")
for key, row in after.items():
    if key[0] == "s2":
        check(all(row[c] == "" for c in [*cohort.ARCHITECTURE, "fibre_pcsa_cm2"]) and row["volume"] == before[key]["volume"]
              and row["why"] == "architecture: bsinfo: error: no fibre could be traced",
              f"s2 {key[1]}: the architecture fields empty, the others kept, and why: {row}")
    else:
        check(row == before[key], f"{key}: unchanged by s2's failed architecture")

# A re-run after changing s2's segmentation (moved 1 mm more; Snakemake compares the contents of a
# file whose time alone changed) redoes s2 alone, and the table and figures.
cohort.scaled_copy(seg, os.path.join(w, "scaled.nii.gz"), S, (13.0, -7.0, 25.0))
r = snake("--dry-run", "--cores", "2")
jobs = [line.split("subject=")[1].split(",")[0].strip() for line in r.stdout.splitlines() if "wildcards: subject=" in line]
rules = sorted({line.split()[1].rstrip(":") for line in r.stdout.splitlines()
                if line.startswith(("rule ", "localrule "))})
check(sorted(jobs) == ["s2"] * 6, f"the dry run after touching s2 runs s2's fit, measure, architecture, fibres, "
      f"render, personalise: {jobs}")
check(rules == ["all", "architecture", "fibres", "figure", "fit", "gather", "measure", "personalise", "render"],
      f"and the table and figures: {rules}")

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

print(f"workflow_cohort: the scaled copy's volumes are s^3 within {worst_ratio:.2g}; the first run took "
      f"{wall:.1f} s (2 cores; not asserted)")
cohort.finish("workflow_cohort")
