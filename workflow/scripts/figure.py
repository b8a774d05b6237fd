"""The cohort figure (PNG, matplotlib, no display): each muscle's volume across subjects, one bar
per subject; under it, where subjects give body mass and height, the volume over mass x height
(Handsfield et al. 2014, cm^3 / (kg m)); labels the fit refused are marked with a cross, and the
title gives the fold-free share of the fitted labels."""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("table")
    p.add_argument("-o", "--output", required=True)
    a = p.parse_args()
    with open(a.table) as f:
        rows = [r for r in csv.DictReader(f) if r["name"]]
    subjects = sorted({r["subject"] for r in rows})
    muscles = sorted({r["name"] for r in rows})
    fitted = [r for r in rows if r["status"] == "fitted"]
    fold_free = sum(r["fold_free"] == "True" for r in fitted)
    normalised = any(number(r["volume_per_mass_height"]) is not None for r in fitted)
    panels = 2 if normalised else 1
    fig, axes = plt.subplots(panels, 1, figsize=(max(8, 0.45 * len(muscles) * max(1, len(subjects)) + 2),
                                                 3.6 * panels), squeeze=False)
    width = 0.8 / max(1, len(subjects))
    for panel, (key, ylabel) in enumerate([("volume", "volume (cm$^3$)"),
                                           ("volume_per_mass_height", "volume / (mass x height)\n(cm$^3$ / (kg m))")][:panels]):
        ax = axes[panel][0]
        for i, s in enumerate(subjects):
            xs, ys, refused = [], [], []
            for j, m in enumerate(muscles):
                r = next((r for r in rows if r["subject"] == s and r["name"] == m), None)
                if r is None:
                    continue
                v = number(r["volume_cm3" if key == "volume" else key])
                if r["status"] == "fitted" and v is not None:
                    xs.append(j + (i - (len(subjects) - 1) / 2) * width)
                    ys.append(v)
                elif r["status"] != "fitted":
                    refused.append(j + (i - (len(subjects) - 1) / 2) * width)
            ax.bar(xs, ys, width, label=s)
            if refused:
                ax.plot(refused, [0] * len(refused), "kx")
        ax.set_xticks(range(len(muscles)))
        ax.set_xticklabels(muscles, rotation=45, ha="right", fontsize=8)
        ax.set_ylabel(ylabel)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=8, ncol=min(4, len(subjects)))
    share = f"{fold_free} of {len(fitted)} fitted labels proven fold-free" if fitted else "no label fitted"
    axes[0][0].set_title(f"Muscle volumes across {len(subjects)} subjects\n({share}; x: refused)", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)


if __name__ == "__main__":
    main()
