#!/usr/bin/env bash
# The shared real cases (issue 14's targets), each fitted by bsfit at its defaults, as a table:
# volume against the source's own (voxels in view, or the closed mesh's volume; "ok" within issue
# 27's 1%), the RMS distance of the contour points from the solid's boundary (meshes: the two-sided
# boundary-to-mesh RMS) against the target (half the in-plane pixel for a label map, 1% of the mean
# section diameter for a mesh), the fold certificate (and untangling), wall time and peak memory
# (/usr/bin/time -v), and the control counts chosen. Then (issue 27) every label of the MuscleMap
# lumbar and the TotalSegmentator segmentations with 1,000 voxels or more, each fitted alone
# (--label N); a second table of each whole file fitted at once (--labels all); and a third of the
# synthetic hard shapes (bench/hard_shapes.py).
#
#   bench/real_cases.sh [BUILD_DIR] [DATA_DIR]
#
# BUILD_DIR defaults to ./build (bsfit in BUILD_DIR/tools), DATA_DIR to ../shared/data beside the
# repository. BSFIT_ARGS adds arguments to every fit (e.g. BSFIT_ARGS=--sample-at-maxima, the
# README's comparison of Stage 3 samplings). Needs python3 for the JSON summary; prints nothing but
# the tables.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
data="${2:-$here/../shared/data}"
bsfit="$build/tools/bsfit"
[ -x "$bsfit" ] || { echo "no bsfit at $bsfit (build it first)" >&2; exit 1; }
[ -d "$data" ] || { echo "no data folder at $data" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# name | input | extra arguments | pixel (mm; 0 for a mesh)
cases=(
  "TA mask.nrrd|tibialis-anterior/mask.nrrd||1"
  "TA contours.json|tibialis-anterior/contours.json||1"
  "anconeus.obj|anconeus/anconeus.obj||0"
  "TotalSeg 86|totalsegmentator-abdomen/example_seg.nii.gz|--label 86|3"
  "TotalSeg 87|totalsegmentator-abdomen/example_seg.nii.gz|--label 87|3"
  "TotalSeg 88|totalsegmentator-abdomen/example_seg.nii.gz|--label 88|3"
  "TotalSeg 89|totalsegmentator-abdomen/example_seg.nii.gz|--label 89|3"
)
lumbar=musclemap-lumbar/lumbar_dseg.nii.gz
total=totalsegmentator-abdomen/example_seg.nii.gz

# "label voxels" of every label of a segmentation with at least 1,000 voxels, from bsfit's own count:
# without --label it refuses a volume of several labels and lists them, "5101 (87680 voxels), ...".
big_labels() {
  "$bsfit" "$data/$1" -o "$tmp/none.json" 2>&1 >/dev/null | tr ',' '\n' |
    sed -n 's/.*[ :]\([0-9-]*\) (\([0-9]*\) voxels).*/\1 \2/p' | awk '$2 >= 1000'
}
if [ -f "$data/$lumbar" ]; then
  while read -r label voxels; do
    name=$(awk -F, -v l="$label" '$1 == l {print $2}' "$data/musclemap-lumbar/labels.csv")
    cases+=("Lumbar $label ${name:-}|$lumbar|--label $label|0.3125")
  done < <(big_labels "$lumbar")
fi
if [ -f "$data/$total" ]; then
  while read -r label voxels; do
    case "$label" in 86|87|88|89) continue ;; esac  # already above
    cases+=("TotalSeg $label|$total|--label $label|3")
  done < <(big_labels "$total")
fi
printf "| case | control | volume vs source | RMS (target) | fold certificate | time | memory |\n"
printf "|---|---|---|---|---|---|---|\n"
for c in "${cases[@]}"; do
  IFS='|' read -r name input extra pixel <<<"$c"
  [ -f "$data/$input" ] || { printf "| %s | missing | | | | | |\n" "$name"; continue; }
  # shellcheck disable=SC2086
  if ! /usr/bin/time -v -o "$tmp/time" "$bsfit" "$data/$input" $extra ${BSFIT_ARGS:-} --json \
      -o "$tmp/out.json" >"$tmp/summary.json" 2>"$tmp/err"; then
    printf "| %s | FAILED: %s | | | | | |\n" "$name" "$(tail -1 "$tmp/err")"
    continue
  fi
  secs=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$tmp/time")
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tmp/time")
  python3 - "$tmp/summary.json" "$tmp/out.json" "$name" "$pixel" "$secs" "$kb" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
name, pixel, secs, kb = sys.argv[3], float(sys.argv[4]), sys.argv[5], int(sys.argv[6])
r = s["regions"][0]
vol = s.get("volume_error")
# Issue 27's target: within 1% of the source (for a label map, the voxels kept in view).
vtxt = f"{100 * vol:+.2f}% ({'ok' if abs(vol) <= 0.01 else 'over 1%'})" if vol is not None else "no source volume"
# Label maps: the contour points (the outlines in view) to the boundary; meshes: the two-sided
# boundary-to-mesh RMS.
rms = s["data_distance_rms"] if pixel > 0 else s["surface_rms"]
if pixel > 0:
    target = 0.5 * pixel
else:
    # 1% of the mean section diameter: 2 sqrt(A / pi) of the mean area, A = V / length, estimated
    # from the contours bsfit fitted (their count spans the length).
    target = None
if target is None:
    notes = " ".join(s["notes"])
    import re
    m = re.search(r"([0-9.]+) mm long", notes)
    length = float(m.group(1)) if m else float("nan")
    area = s["source_volume"] / length
    target = 0.01 * 2 * math.sqrt(area / math.pi)
ok = "ok" if rms <= target else "MISSED"
regions = s["regions"]
if s["fold_free"]:
    fold = "proven fold-free"
elif len(regions) > 1:  # a label split into branches, one solid each: say which fold
    bad = [f"{g['name']} {g['sign']}" for g in regions if not g["fold_free"]]
    fold = f"NOT PROVEN: {', '.join(bad)} (of {len(regions)} branches)"
else:
    fold = "FOLDED" if s.get("sign") == "folded" else f"not proven ({s.get('sign')})"
if any("left as fitted" in n for n in s["notes"]):
    fold += ", not untangled"
moved = [n for n in s["notes"] if "untangled by moving" in n or "untangling failed" in n]
if moved:
    import re
    m = re.search(r"boundary moved at most ([0-9.e+-]+) mm, RMS ([0-9.e+-]+)", moved[0])
    fold += f", untangled (boundary moved max {m.group(1)}, RMS {m.group(2)} mm)" if m else ", untangling failed"
control = " x ".join(map(str, r["control_points"])) if len(regions) == 1 else f"{len(regions)} branches"
print(f"| {name} | {control} | {vtxt} | {rms:.3f} mm "
      f"({target:.3f}, {ok}) | {fold} | {secs} | {kb / 1024:.0f} MB |")
PY
done

# Each segmentation fitted whole, every label at once (TBB, several at a time): the labels fitted of
# those present, how many are proven fold-free and how many within 1% of their voxels, total time and
# peak memory. Exit 3 (some label refused, the others written) is a result, not a failure.
whole=(
  "MuscleMap lumbar, --labels all|$lumbar|--label-names $data/musclemap-lumbar/labels.csv"
  "TotalSegmentator abdomen, --labels all|$total|"
)
printf "\n| whole file | labels fitted | proven fold-free | volume within 1%% | time | memory |\n"
printf "|---|---|---|---|---|---|\n"
for c in "${whole[@]}"; do
  IFS='|' read -r name input extra <<<"$c"
  [ -f "$data/$input" ] || { printf "| %s | missing | | | | |\n" "$name"; continue; }
  code=0
  # shellcheck disable=SC2086
  /usr/bin/time -v -o "$tmp/time" "$bsfit" "$data/$input" --labels all $extra ${BSFIT_ARGS:-} --json \
    -o "$tmp/out.json" >"$tmp/summary.json" 2>"$tmp/err" || code=$?
  if [ "$code" != 0 ] && [ "$code" != 3 ]; then
    printf "| %s | FAILED: %s | | | | |\n" "$name" "$(tail -1 "$tmp/err")"
    continue
  fi
  secs=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$tmp/time")
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tmp/time")
  python3 - "$tmp/summary.json" "$name" "$secs" "$kb" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
name, secs, kb = sys.argv[2], sys.argv[3], int(sys.argv[4])
fitted = [o for o in s["labels"] if o["status"] == "fitted"]
refused = [str(o["label"]) for o in s["labels"] if o["status"] == "refused"]
proven = [o for o in fitted if o.get("sign") in ("positive", "negative")]
within = [o for o in fitted if abs(o.get("volume_error", 1)) <= 0.01]
not_proven = ", ".join(str(o["label"]) for o in fitted if o not in proven)
over = ", ".join(f"{o['label']} ({100 * o['volume_error']:+.1f}%)" for o in fitted if o not in within)
print(f"| {name} | {len(fitted)} of {s['labels_present']}"
      f"{' (refused: ' + ', '.join(refused) + ')' if refused else ''} | {len(proven)}"
      f"{' (not: ' + not_proven + ')' if not_proven else ''} | {len(within)}"
      f"{' (over: ' + over + ')' if over else ''} | {secs} | {kb / 1024:.0f} MB |")
PY
done

# The synthetic hard shapes (issue 27; tests/cli_hard_shapes.py checks the same cases).
printf "\n"
python3 "$here/bench/hard_shapes.py" "$build"
