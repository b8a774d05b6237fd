"""Shared by the workflow_*.py tests: Snakemake 9 in a venv under the build tree (made once, under a
lock), the three-subject cohort made from the shared data, and the checks of its results."""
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

SKIP = 77
UNREACHABLE = ("Could not find a version that satisfies", "NewConnectionError", "Max retries exceeded",
               "Temporary failure in name resolution", "Network is unreachable", "No matching distribution")
S = 1.1  # the scaled copy's factor
FIBRES = 40  # architecture_fibres and picture_fibres: few, to keep the test short
PNG = b"\x89PNG\r\n\x1a\n"
ARCHITECTURE = {"architecture_fibres": "fibres", "fibre_length_mean": "fibre_length_mean",
                "fibre_length_sd": "fibre_length_sd", "pennation_angle_mean_deg": "pennation_angle_mean_deg",
                "pennation_angle_sd_deg": "pennation_angle_sd_deg", "fibre_pcsa": "pcsa",
                "fibre_max_isometric_force": "max_isometric_force"}  # the table's column: bsinfo's key
NAMES = ["autochthon_left", "autochthon_right", "iliopsoas_left", "iliopsoas_right"]
# The checks of every test script, once (tests/clitest.py).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from clitest import check, finish  # noqa: E402,F401  (re-exported to the workflow tests)


def shared_inputs(shared):
    """The TotalSegmentator segmentation and gait2392; exits SKIP when the shared data is absent."""
    seg = os.path.join(shared, "totalsegmentator-abdomen", "example_seg.nii.gz")
    model = os.path.join(shared, "opensim-gait2392", "gait2392_millard2012muscle.osim")
    for path in (seg, model):
        if not os.path.exists(path):
            print(f"no {path} (the shared data): skipped")
            sys.exit(SKIP)
    return seg, model


def venv_python(venv):
    """The venv's interpreter with snakemake 9, matplotlib and (if it installs) pyarrow."""
    venv = os.path.abspath(venv)
    exe = os.path.join(venv, "bin", "python")
    done = os.path.join(venv, ".workflow-ready")
    os.makedirs(os.path.dirname(os.path.abspath(venv)), exist_ok=True)
    with open(venv.rstrip("/") + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.exists(done):
            subprocess.run([sys.executable, "-m", "venv", "--clear", venv], check=True)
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


def make_cohort(w, seg, model, tools, maps, parquet):
    """Three subjects in the folder w: s1 the segmentation (labels 86-89, gait2392, 70 kg, 1.75 m), s2
    a copy moved by (12, -7, 25) mm and scaled by S through its affine (gait2392, no mass), and a
    broken file; FIBRES fibres for the architecture and the pictures, and small pictures; returns
    the config file."""
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    scaled_copy(seg, os.path.join(w, "scaled.nii.gz"), S, (12.0, -7.0, 25.0))
    with gzip.open(os.path.join(w, "broken.nii.gz"), "wb") as f:
        f.write(b"not a NIfTI file" * 40)
    with open(os.path.join(w, "total.csv"), "w") as f:
        f.write("index,name\n86,autochthon_left\n87,autochthon_right\n88,iliopsoas_left\n89,iliopsoas_right\n")
    shutil.copy(seg, os.path.join(w, "original.nii.gz"))  # a copy, so that changing it is harmless
    with open(os.path.join(w, "subjects.csv"), "w") as f:
        f.write("subject,segmentation,label_table,model,body_mass,height,labels\n"
                f"s1,original.nii.gz,total.csv,{model},70,1.75,86-89\n"
                f"s2,scaled.nii.gz,total.csv,{model},,,86-89\n"
                "broken,broken.nii.gz,total.csv,,,,\n")
    config = os.path.join(w, "config.yaml")
    with open(config, "w") as f:
        f.write(f"subjects: subjects.csv\nbin: {tools}\nmap: {os.path.join(maps, 'gait2392-totalsegmentator.csv')}\n"
                f"parquet: {'true' if parquet else 'false'}\narchitecture_fibres: {FIBRES}\n"
                f"picture_fibres: {FIBRES}\npicture_size: \"320,240\"\n")
    return config


def check_results(w, tools, model, py, parquet):
    """The cohort's table, models, architecture, pictures, figures and logs (the checks the tests'
    docstrings list); returns the largest relative deviation of the scaled copy's volume ratios from
    S^3."""
    results = os.path.join(w, "results")
    table_path = os.path.join(results, "cohort.csv")
    if not check(os.path.exists(table_path), "the cohort table was written"):
        return None
    with open(table_path) as f:
        rows = list(csv.DictReader(f))
    by = {(r["subject"], r["name"]): r for r in rows}
    names = NAMES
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
        info = json.loads(subprocess.run([os.path.join(tools, "bsinfo"), os.path.join(results, s, "muscles.json"),
                                          "--json"], capture_output=True, text=True, check=True).stdout)
        regions = {r["name"]: r for r in info["regions"]}
        for n in names:
            row = by.get((s, n), {})
            for key in ("volume", "mass"):
                mine, theirs = float(row.get(key) or "nan"), regions[n][key]
                check(abs(mine - theirs) <= 1e-12 * abs(theirs), f"{s} {n} {key}: table {mine}, bsinfo {theirs}")

    # The architecture columns equal bsinfo --json --architecture on the subject's solid (the same
    # fibres: Sobol seeds, deterministic), to 1e-12 relative; PCSA in cm^2 from mm^2.
    for s in ("s1", "s2"):
        arch = json.loads(subprocess.run([os.path.join(tools, "bsinfo"), os.path.join(results, s, "muscles.json"),
                                          "--json", "--architecture", "--fibres", str(FIBRES)],
                                         capture_output=True, text=True, check=True).stdout)["architecture"]
        regions = {r["name"]: r for r in arch["regions"]}
        for n in names:
            row = by.get((s, n), {})
            for column, key in ARCHITECTURE.items():
                mine, theirs = float(row.get(column) or "nan"), regions[n][key]
                check(abs(mine - theirs) <= 1e-12 * abs(theirs), f"{s} {n} {column}: table {mine}, bsinfo {key} {theirs}")
            mine, theirs = float(row.get("fibre_pcsa_cm2") or "nan"), regions[n]["pcsa"] * 0.01
            check(abs(mine - theirs) <= 1e-12 * abs(theirs), f"{s} {n} fibre_pcsa_cm2: table {mine}, bsinfo {theirs}")
            check(row.get("picture") == f"{s}/picture.png", f"{s} {n}: the picture in the row: {row.get('picture')}")
            check(not row.get("why"), f"{s} {n}: nothing failed: {row.get('why')}")
        check(sum(r["fibres"] for r in arch["regions"]) == FIBRES, f"{s}: {FIBRES} fibres shared out")
    check(broken.get("picture") == "" and broken.get("fibre_length_mean") == "", f"the broken subject: no picture: {broken}")

    # The personalised models: each force from the table's volume and gait2392's own parameters.
    base = json.loads(subprocess.run([os.path.join(tools, "bsosim"), model, "--json", *sum(
        (["--muscle", m] for m in ("ercspn_l", "ercspn_r", "iliacus_l", "psoas_l", "iliacus_r", "psoas_r")), [])],
        capture_output=True, text=True, check=True).stdout)["muscles"]
    for s in ("s1", "s2"):
        out = os.path.join(results, s, "model.osim")
        mine = json.loads(subprocess.run([os.path.join(tools, "bsosim"), out, "--json", *sum(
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
        print("pyarrow did not install here: no Parquet table checked")
    for figure in ("volumes.png", "fold_free.png"):
        path = os.path.join(results, figure)
        if check(os.path.exists(path), f"the figure {figure} was drawn"):
            with open(path, "rb") as f:
                check(f.read(8) == PNG, f"the figure {figure} is a PNG")
    for s in ("s1", "s2"):  # the subjects' pictures, bsrender's PNGs of --size 320,240
        path = os.path.join(results, s, "picture.png")
        if check(os.path.exists(path), f"{s}: a picture"):
            with open(path, "rb") as f:
                head = f.read(24)
            check(head[:8] == PNG and struct.unpack(">II", head[16:24]) == (320, 240),
                  f"{s}: the picture is a 320 x 240 PNG: {head!r}")
        check(os.path.getsize(os.path.join(results, s, "fibres.vtp")) > 0, f"{s}: bsfibres wrote the fibres")
    for s in ("s1", "s2", "broken"):
        for rule in ("fit", "measure", "architecture", "fibres", "render"):
            check(os.path.exists(os.path.join(results, "logs", s, f"{rule}.log")), f"{s}: a {rule} log")
    with open(os.path.join(results, "logs", "broken", "fit.log")) as f:
        check("exit 1" in f.read(), "the broken fit's log has bsfit's exit 1")


    return worst_ratio
