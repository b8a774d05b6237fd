#!/usr/bin/env bash
# The shared real cases (issue 14's targets), each fitted by bsfit at its defaults, as a table:
# volume against the source's own (voxels in view, or the closed mesh's volume), the RMS distance
# of the contour points from the solid's boundary (meshes: the two-sided boundary-to-mesh RMS)
# against the target (half the in-plane pixel for
# a label map, 1% of the mean section diameter for a mesh), the fold certificate (and untangling), wall time and peak
# memory (/usr/bin/time -v), and the control counts chosen.
#
#   bench/real_cases.sh [BUILD_DIR] [DATA_DIR]
#
# BUILD_DIR defaults to ./build (bsfit in BUILD_DIR/tools), DATA_DIR to ../shared/data beside the
# repository. BSFIT_ARGS adds arguments to every fit (e.g. BSFIT_ARGS=--sample-at-maxima, the
# README's comparison of Stage 3 samplings). Needs python3 for the JSON summary; prints nothing but
# the table.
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
vtxt = f"{100 * vol:+.2f}%" if vol is not None else "no source volume"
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
fold = "proven fold-free" if s["fold_free"] else ("FOLDED" if s.get("sign") == "folded" else "not proven")
moved = [n for n in s["notes"] if "untangled by moving" in n or "untangling failed" in n]
if moved:
    import re
    m = re.search(r"boundary moved at most ([0-9.e+-]+) mm, RMS ([0-9.e+-]+)", moved[0])
    fold += f", untangled (boundary moved max {m.group(1)}, RMS {m.group(2)} mm)" if m else ", untangling failed"
print(f"| {name} | {' x '.join(map(str, r['control_points']))} | {vtxt} | {rms:.3f} mm "
      f"({target:.3f}, {ok}) | {fold} | {secs} | {kb / 1024:.0f} MB |")
PY
done
