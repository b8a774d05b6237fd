"""The cohort's figures (PNG, matplotlib, no display). -o: each muscle's volume across subjects, one
bar per subject; under it, where subjects give body mass and height, the volume over mass x height
(Handsfield et al. 2014, cm^3 / (kg m)); labels the fit refused are marked with a cross, and the
title gives the fold-free share of the fitted labels. --fold-free: the fold-free share per subject,
one stacked bar each: the fraction of its labels proven fold-free (bsfit's certificate), fitted
but not proven, and refused, with the count proven over the labels; a subject whose fit failed
as a whole is marked "failed"."""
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


def fold_free_figure(all_rows, path):
    subjects = sorted({r["subject"] for r in all_rows})
    fig, ax = plt.subplots(figsize=(max(5, 0.8 * len(subjects) + 2), 3.6))
    shares = {"proven fold-free": [], "fitted, not proven": [], "refused": []}
    for i, s in enumerate(subjects):
        labels = [r for r in all_rows if r["subject"] == s and r["name"]]
        n = len(labels)
        proven = sum(r["status"] == "fitted" and r["fold_free"] == "True" for r in labels)
        fitted = sum(r["status"] == "fitted" for r in labels)
        shares["proven fold-free"].append(proven / n if n else 0)
        shares["fitted, not proven"].append((fitted - proven) / n if n else 0)
        shares["refused"].append((n - fitted) / n if n else 0)
        ax.text(i, 1.02, f"{proven}/{n}" if n else "failed", ha="center", va="bottom", fontsize=8)
    bottom = [0.0] * len(subjects)
    for (name, values), colour in zip(shares.items(), ("tab:green", "tab:orange", "lightgrey")):
        ax.bar(range(len(subjects)), values, 0.7, bottom=bottom, label=name, color=colour)
        bottom = [b + v for b, v in zip(bottom, values)]
    ax.set_xticks(range(len(subjects)))
    ax.set_xticklabels(subjects, rotation=45, ha="right", fontsize=8)
    ax.set_ylim(0, 1.15)
    ax.set_ylabel("share of the subject's labels")
    ax.set_title(f"Fold-free share across {len(subjects)} subjects (proven / labels)", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("table")
    p.add_argument("-o", "--output", required=True, help="the volumes figure")
    p.add_argument("--fold-free", help="the fold-free share figure")
    a = p.parse_args()
    with open(a.table) as f:
        all_rows = list(csv.DictReader(f))
    if a.fold_free:
        fold_free_figure(all_rows, a.fold_free)
    rows = [r for r in all_rows if r["name"]]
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
