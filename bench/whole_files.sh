#!/usr/bin/env bash
# Whole segmentations fitted at once (bsfit --labels all), a baseline build against this one, run
# in turn on the same machine: wall and CPU seconds, peak memory, labels written and proven
# fold-free, and the ratios now / baseline (the README's "Whole limbs" tables).
#
#   bench/whole_files.sh BASELINE_BUILD_DIR [BUILD_DIR] [DATA_DIR]
#
# Build a baseline with e.g. `git worktree add ../base COMMIT && cmake -S ../base -B ../base/build
# -G Ninja -DCMAKE_BUILD_TYPE=Release && ninja -C ../base/build tools/bsfit`. BUILD_DIR defaults to
# ./build, DATA_DIR to ../shared/data beside the repository.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 1 ] || { sed -n 2,10p "$0" >&2; exit 2; }
base="$1"
build="${2:-$here/build}"
data="${3:-$here/../shared/data}"
for b in "$base" "$build"; do
  [ -x "$b/tools/bsfit" ] || { echo "no bsfit in $b/tools (build it first)" >&2; exit 1; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
inputs=(musclemap-lumbar/lumbar_dseg.nii.gz totalsegmentator-abdomen/example_seg.nii.gz)
printf '%-28s %-9s %8s %8s %8s %8s %7s\n' file build wall_s cpu_s peak_MB written proven
for input in "${inputs[@]}"; do
  [ -f "$data/$input" ] || { echo "skipped $input: not in $data" >&2; continue; }
  for which in baseline now; do
    b="$base"; [ "$which" = now ] && b="$build"
    /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$b/tools/bsfit" "$data/$input" --labels all \
      --json -o "$tmp/out.json" > "$tmp/$which.json" 2> /dev/null || true
    read -r wall user sys peak < <(tail -n 1 "$tmp/time")  # after "Command exited with ..."
    python3 - "$tmp/$which.json" "$input" "$which" "$wall" "$user" "$sys" "$peak" \
      "$tmp/ratio" <<'PY'
import json, sys
report, name, which, wall, user, sys_, peak, ratio = sys.argv[1:]
labels = json.load(open(report))["labels"]
written = [l for l in labels if l["status"] == "fitted"]
proven = sum(1 for l in written if l.get("fold_free"))
cpu = float(user) + float(sys_)
print(f"{name.split('/')[0]:28s} {which:9s} {float(wall):8.1f} {cpu:8.1f} {int(peak) / 1024:8.0f} "
      f"{len(written):8d} {proven:7d}")
if which == "baseline":
    open(ratio, "w").write(f"{wall} {cpu} {peak}")
else:
    w0, c0, p0 = map(float, open(ratio).read().split())
    print(f"{'':28s} {'ratio':9s} {float(wall) / w0:8.2f} {cpu / c0:8.2f} {int(peak) / p0:8.2f}")
PY
  done
done
