"""The cohort table: one row per subject x label, from each subject's bsfit --labels --json report
(status, why, fidelity, fold certificate), bsinfo --json (volume, mass, centroid of the label's
regions, a branched label's branches summed), bsosim --personalise --json (the model muscles its
volume set, their old and new forces) and the jobs' benchmarks (wall time and peak memory). A
subject whose fit failed as a whole is one row, status "failed", with the tool's message.
Columns: docs/cohorts.md (README "Many subjects")."""
import argparse
import csv
import json
import math
import os
import sys

COLUMNS = [
    "subject", "label", "name", "status", "why", "units", "voxels", "volume", "volume_cm3", "mass", "centroid_x",
    "centroid_y", "centroid_z", "source_volume", "volume_error", "surface_hausdorff", "surface_rms",
    "data_distance_max", "data_distance_rms", "fold_free", "sign", "detJ_certified_min", "branches",
    "control_points", "cut_by_field_of_view", "cut_faces", "body_mass", "height",
    "volume_per_mass_height", "model_muscles", "old_max_isometric_force", "max_isometric_force",
    "pcsa_cm2", "fit_seconds", "fit_max_rss_mb", "measure_seconds", "measure_max_rss_mb",
]


def load(path):
    if not path or not os.path.exists(path):
        return None
    with open(path) as f:
        text = f.read()
    return json.loads(text) if text.strip() else None


def benchmark(path):
    """Snakemake's benchmark file: (seconds, max RSS MB) of the job, or blanks."""
    if not path or not os.path.exists(path):
        return "", ""
    with open(path) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        return "", ""
    r = rows[-1]
    return float(r["s"]), (float(r["max_rss"]) if r.get("max_rss") not in (None, "", "NA", "-") else "")


def regions_of(info, name):
    """The bsinfo regions of label `name`: the region itself or its branches ("NAME branch K")."""
    if not info or info.get("failed"):
        return []
    regions = info.get("regions")
    if regions is None:  # one region: the file is the label
        return [info]
    return [r for r in regions if r.get("name") == name or r.get("name", "").startswith(name + " branch ")]


def rows_for(subject, files):
    fit, info, personal = load(files["fit"]), load(files["measure"]), load(files.get("personalise"))
    fit_s, fit_rss = benchmark(files.get("fit_benchmark"))
    measure_s, measure_rss = benchmark(files.get("measure_benchmark"))
    mass, height = subject.get("body_mass"), subject.get("height")
    common = {"subject": subject["subject"], "body_mass": mass if mass is not None else "",
              "height": height if height is not None else "", "fit_seconds": fit_s,
              "fit_max_rss_mb": fit_rss, "measure_seconds": measure_s, "measure_max_rss_mb": measure_rss}
    if fit is None or fit.get("failed"):
        why = (fit or {}).get("error", "no fit report")
        return [dict(common, status="failed", why=why)]
    muscles = {}
    if personal and not personal.get("failed"):
        for m in personal.get("muscles", []):
            muscles.setdefault(m["label"], []).append(m)
    out = []
    for lab in fit["labels"]:
        row = dict(common, label=lab["label"], name=lab["name"], status=lab["status"], why=lab.get("why", ""),
                   units=fit.get("units", ""), voxels=lab.get("voxels", ""))
        if lab["status"] == "fitted":
            for key in ("source_volume", "volume_error", "surface_hausdorff", "surface_rms", "data_distance_max",
                        "data_distance_rms", "fold_free", "sign", "detJ_certified_min", "branches",
                        "cut_by_field_of_view"):
                row[key] = lab.get(key, "")
            row["control_points"] = "x".join(map(str, lab.get("control_points", [])))
            row["cut_faces"] = " ".join(lab.get("cut_faces", []))
            regions = regions_of(info, lab["name"])
            if regions:
                v = sum(r["volume"] for r in regions)
                row["volume"] = v
                row["mass"] = sum(r["mass"] for r in regions)
                for k, axis in enumerate("xyz"):
                    row["centroid_" + axis] = sum(r["volume"] * r["centroid"][k] for r in regions) / v
            else:  # bsinfo failed: the fit's own volume, and why
                row["volume"] = lab.get("volume", "")
                if info and info.get("failed"):
                    row["why"] = info.get("error", "")
            scale = {"mm": 0.1, "cm": 1.0, "m": 100.0}.get(fit.get("units"))  # cm per unit
            if scale and row["volume"] != "":
                row["volume_cm3"] = row["volume"] * scale**3
                if mass and height:
                    row["volume_per_mass_height"] = row["volume_cm3"] / (mass * height)  # cm^3 / (kg m)
            m = muscles.get(lab["name"], [])
            if m:
                row["model_muscles"] = " ".join(x["muscle"] for x in m)
                row["old_max_isometric_force"] = sum(x["old_max_isometric_force"] for x in m)
                row["max_isometric_force"] = sum(x["max_isometric_force"] for x in m)
                row["pcsa_cm2"] = sum(x["pcsa_cm2"] for x in m)
        out.append(row)
    if personal and personal.get("failed"):
        for row in out:
            row["why"] = (row["why"] + "; " if row["why"] else "") + personal.get("error", "")
    return out


def write_parquet(rows, path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    def column(name):
        values = [r.get(name, "") for r in rows]
        if all(isinstance(v, (int, float, bool)) or v == "" for v in values) and any(v != "" for v in values):
            if all(isinstance(v, bool) or v == "" for v in values):
                return pa.array([None if v == "" else v for v in values], pa.bool_())
            return pa.array([None if v == "" else float(v) for v in values], pa.float64())
        return pa.array(["" if v is None else str(v) for v in values], pa.string())

    pq.write_table(pa.table({name: column(name) for name in COLUMNS}), path)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--subjects", required=True, help="JSON: the subjects table's rows, as the Snakefile read it")
    p.add_argument("--results", required=True)
    p.add_argument("--csv", required=True)
    p.add_argument("--parquet")
    a = p.parse_args()
    with open(a.subjects) as f:
        subjects = json.load(f)
    rows = []
    for s in subjects:
        d = os.path.join(a.results, s["subject"])
        files = {"fit": os.path.join(d, "fit.json"), "measure": os.path.join(d, "measures.json"),
                 "fit_benchmark": os.path.join(a.results, "benchmarks", s["subject"], "fit.tsv"),
                 "measure_benchmark": os.path.join(a.results, "benchmarks", s["subject"], "measure.tsv")}
        if s.get("model"):
            files["personalise"] = os.path.join(d, "personalise.json")
        rows.extend(rows_for(s, files))
    with open(a.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in COLUMNS})
    if a.parquet:
        write_parquet(rows, a.parquet)
    failed = sum(r["status"] != "fitted" for r in rows)
    print(f"gather: {len(rows)} rows ({len(subjects)} subjects), {failed} not fitted", file=sys.stderr)


if __name__ == "__main__":
    main()
