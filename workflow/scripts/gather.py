"""The cohort table: one row per subject x label, from each subject's bsfit --labels --json report
(status, why, fidelity, fold certificate), bsinfo --json (volume, mass, centroid of the label's
regions, a branched label's branches summed), bsinfo --json --architecture (fibre length,
pennation, PCSA and force of the label's region, as bsinfo gives them; a branched label's branches
pooled as bsinfo pools the regions of one muscle), the picture bsrender drew, bsosim --personalise
--json (the model muscles its volume set, their old and new forces) and the jobs' benchmarks (wall
time and peak memory). A subject whose fit failed as a whole is one row, status "failed", with the
tool's message; a failed architecture or picture leaves those fields empty and says why in `why`.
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
    "volume_per_mass_height", "architecture_fibres", "fibre_length_mean", "fibre_length_sd",
    "pennation_angle_mean_deg", "pennation_angle_sd_deg", "fibre_pcsa", "fibre_pcsa_cm2",
    "fibre_max_isometric_force", "picture", "model_muscles", "old_max_isometric_force", "max_isometric_force",
    "pcsa_cm2", "fit_seconds", "fit_max_rss_mb", "measure_seconds", "measure_max_rss_mb",
    "architecture_seconds", "architecture_max_rss_mb", "render_seconds", "render_max_rss_mb",
]
ARCHITECTURE = ["architecture_fibres", "fibre_length_mean", "fibre_length_sd", "pennation_angle_mean_deg",
                "pennation_angle_sd_deg", "fibre_pcsa", "fibre_pcsa_cm2", "fibre_max_isometric_force"]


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


def architecture_regions(arch, name):
    """The bsinfo --architecture regions of label `name` (the region itself or its branches)."""
    if not arch or arch.get("failed") or not isinstance(arch.get("architecture"), dict):
        return []
    a = arch["architecture"]
    regions = a.get("regions")
    if regions is None:  # one region: the file is the label
        return [a]
    return [r for r in regions if r.get("name") == name or r.get("name", "").startswith(name + " branch ")]


def architecture_fields(regions, scale):
    """The table's architecture fields of one label from its bsinfo --architecture regions, as bsinfo
    gives them for one region; several (a branched label) pooled as bsinfo pools the regions of one
    muscle: fibres, PCSA and force summed, the means over all their fibres, the sds of the pooled
    fibres. Returns (fields, why): why is non-empty when a field could not be given."""
    keys = ("fibres", "fibre_length_mean", "fibre_length_sd", "pennation_angle_mean_deg", "pennation_angle_sd_deg",
            "pcsa", "max_isometric_force")
    if any(r.get(k) is None for r in regions for k in keys) or any(r["fibres"] < 1 for r in regions):
        return {}, "architecture: no fibre traced in this label (architecture_fibres below the number of labels?)"
    if len(regions) == 1:
        r = regions[0]
        out = {"architecture_fibres": r["fibres"], "fibre_length_mean": r["fibre_length_mean"],
               "fibre_length_sd": r["fibre_length_sd"], "pennation_angle_mean_deg": r["pennation_angle_mean_deg"],
               "pennation_angle_sd_deg": r["pennation_angle_sd_deg"], "fibre_pcsa": r["pcsa"],
               "fibre_max_isometric_force": r["max_isometric_force"]}
    else:
        n = sum(r["fibres"] for r in regions)

        def pooled(mean, sd):
            m = sum(r["fibres"] * r[mean] for r in regions) / n
            ss = sum((r["fibres"] - 1) * r[sd] ** 2 + r["fibres"] * (r[mean] - m) ** 2 for r in regions)
            return m, math.sqrt(ss / (n - 1)) if n > 1 else 0.0

        length, length_sd = pooled("fibre_length_mean", "fibre_length_sd")
        angle, angle_sd = pooled("pennation_angle_mean_deg", "pennation_angle_sd_deg")
        out = {"architecture_fibres": n, "fibre_length_mean": length, "fibre_length_sd": length_sd,
               "pennation_angle_mean_deg": angle, "pennation_angle_sd_deg": angle_sd,
               "fibre_pcsa": sum(r["pcsa"] for r in regions),
               "fibre_max_isometric_force": sum(r["max_isometric_force"] for r in regions)}
    if scale:
        out["fibre_pcsa_cm2"] = out["fibre_pcsa"] * scale**2
    return out, ""


def rows_for(subject, files):
    fit, info, personal = load(files["fit"]), load(files["measure"]), load(files.get("personalise"))
    arch, picture = load(files.get("architecture")), load(files.get("picture_status"))
    fit_s, fit_rss = benchmark(files.get("fit_benchmark"))
    measure_s, measure_rss = benchmark(files.get("measure_benchmark"))
    arch_s, arch_rss = benchmark(files.get("architecture_benchmark"))
    render_s, render_rss = benchmark(files.get("render_benchmark"))
    mass, height = subject.get("body_mass"), subject.get("height")
    common = {"subject": subject["subject"], "body_mass": mass if mass is not None else "",
              "height": height if height is not None else "", "fit_seconds": fit_s,
              "fit_max_rss_mb": fit_rss, "measure_seconds": measure_s, "measure_max_rss_mb": measure_rss,
              "architecture_seconds": arch_s, "architecture_max_rss_mb": arch_rss, "render_seconds": render_s,
              "render_max_rss_mb": render_rss}
    if picture is not None and not picture.get("failed") and files.get("picture"):
        common["picture"] = files["picture_name"]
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
            why = []
            if arch is None:
                why.append("architecture: no bsinfo --architecture report")
            elif arch.get("failed"):
                why.append("architecture: " + arch.get("error", "failed"))
            else:
                regions = architecture_regions(arch, lab["name"])
                fields, problem = architecture_fields(regions, scale) if regions else \
                    ({}, f"architecture: no region {lab['name']} in bsinfo --architecture's report")
                row.update(fields)
                if problem:
                    why.append(problem)
            if picture is None or picture.get("failed"):
                why.append("picture: " + ((picture or {}).get("error") or "not drawn"))
            if why:
                row["why"] = "; ".join(([row["why"]] if row["why"] else []) + why)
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
        bench = os.path.join(a.results, "benchmarks", s["subject"])
        files = {"fit": os.path.join(d, "fit.json"), "measure": os.path.join(d, "measures.json"),
                 "architecture": os.path.join(d, "architecture.json"),
                 "picture": os.path.join(d, "picture.png"), "picture_name": os.path.join(s["subject"], "picture.png"),
                 "picture_status": os.path.join(d, "picture.status.json"),
                 "fit_benchmark": os.path.join(bench, "fit.tsv"), "measure_benchmark": os.path.join(bench, "measure.tsv"),
                 "architecture_benchmark": os.path.join(bench, "architecture.tsv"),
                 "render_benchmark": os.path.join(bench, "render.tsv")}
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
