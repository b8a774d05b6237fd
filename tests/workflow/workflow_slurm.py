"""The cohort workflow through SLURM (snakemake-executor-plugin-slurm) on a one-node cluster the test
starts on localhost (slurm_cluster.py: munged, slurmctld, slurmd from a generated slurm.conf) and
stops again: the same three-subject cohort and the same checks as workflow_cohort.py (every subject x
label, the scaled copy's volumes s^3 times the original's within 0.5%, rows equal to bsinfo and
bsinfo --architecture, the personalised forces, Parquet, pictures, figures, logs), and every job but
the local ones (the table, the figures)
ran as a SLURM job (its log under .snakemake/slurm_logs/, its id in squeue's list of finished jobs).
Where the daemons cannot start (not installed, not root, a daemon that does not come up) the test
says why and runs the workflow locally instead, with the same checks. Exits 77 (skipped) without the
shared data or PyPI."""
import argparse
import glob
import os
import subprocess
import time

import cohort
import slurm_cluster
from cohort import check

p = argparse.ArgumentParser()
for name in ("--bin", "--workflow", "--maps", "--shared-data", "--venv", "--work"):
    p.add_argument(name, required=True)
a = p.parse_args()
seg, model = cohort.shared_inputs(a.shared_data)
py = cohort.venv_python(a.venv)
parquet = cohort.has_module(py, "pyarrow")
w = os.path.join(a.work, "cohort")
config = cohort.make_cohort(w, seg, model, a.bin, a.maps, parquet)
snakemake = [py, "-m", "snakemake", "-s", os.path.join(a.workflow, "Snakefile"), "--configfile", config]

cluster = slurm_cluster.Cluster(os.path.join(a.work, "slurm"))
env, why = None, ""
if not cohort.has_module(py, "snakemake_executor_plugin_slurm"):
    why = "snakemake-executor-plugin-slurm did not install"
else:
    try:
        env = cluster.start()
    except slurm_cluster.Unavailable as e:
        why = str(e)
        cluster.stop()
try:
    if env is None:
        print(f"workflow_slurm: no SLURM cluster here ({why}): the workflow runs locally instead")
        argv, run_env = ["--cores", "2"], None
    else:
        # The profile a real cluster uses (workflow/profiles/slurm), with this cluster's partition
        # and faster status checks.
        argv = ["--profile", os.path.join(a.workflow, "profiles", "slurm"), "--slurm-no-account",
                "--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "1",
                "--seconds-between-status-checks", "1", "--slurm-keep-successful-logs",
                "--default-resources", "slurm_partition=debug", "mem_mb=1000", "runtime=10",
                "--set-threads", "fit=1"]  # two fits at a time on the 2-CPU node
        run_env = env
    start = time.monotonic()
    r = subprocess.run([*snakemake, *argv], cwd=w, env=run_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=1500)
    wall = time.monotonic() - start
    check(r.returncode == 0, f"snakemake {' '.join(argv)}: exit {r.returncode}:\n{r.stdout[-5000:]}")
    worst = cohort.check_results(w, a.bin, model, py, parquet)
    if env is not None:
        # 3 fits, measures, architectures, fibres and pictures, 2 personalisations: 17 SLURM jobs,
        # each with its log.
        logs = glob.glob(os.path.join(w, ".snakemake", "slurm_logs", "rule_*", "*", "*.log"))
        rules = sorted(os.path.basename(os.path.dirname(os.path.dirname(x))) for x in logs)
        want = sorted(["rule_fit", "rule_measure", "rule_architecture", "rule_fibres", "rule_render"] * 3
                      + ["rule_personalise"] * 2)
        check(rules == want, f"every job ran as a SLURM job: {rules}")
        q = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i %j %T"], env=env, capture_output=True, text=True)
        done = [line for line in q.stdout.splitlines() if line.split()[-1] == "COMPLETED"]
        check(len(done) == len(want), f"squeue lists {len(want)} completed jobs: {q.stdout}")
    if worst is not None:
        where = "on the local SLURM cluster" if env is not None else "locally"
        print(f"workflow_slurm: ran {where} in {wall:.1f} s (not asserted); the scaled copy's volumes are "
              f"s^3 within {worst:.2g}")
finally:
    cluster.stop()
cohort.finish("workflow_slurm")
