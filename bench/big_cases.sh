#!/usr/bin/env bash
# Issue 28's big cases, each timed with /usr/bin/time -v: bsinfo on a 100^3 multi-region solid,
# bsembed of a small solid into a 100^3 envelope, bssim of 10,001 frames (and of the most frames
# it runs by default, 2,000). Written by bench/big_cases.py. Run it with two builds for a before
# and after, e.g.
#
#   bench/big_cases.sh /work/main/build; bench/big_cases.sh build
#
# BUILD_DIR (default ./build) holds the tools in BUILD_DIR/tools; N sets the lattice (default 100).
# Prints one line per run: exit code, wall and CPU seconds, peak memory, the first line of stderr.
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
n="${N:-100}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 "$here/bench/big_cases.py" "$tmp" --n "$n" --frames 10001
python3 "$here/bench/big_cases.py" "$tmp/limit" --n 3 --frames 2000

timed() {
  local name="$1"
  shift
  /usr/bin/time -v "$@" >"$tmp/out" 2>"$tmp/err"
  local code=$?
  awk -v name="$name" -v code="$code" -v first="$(grep -v '^\s' "$tmp/err" | head -1)" '
    /Elapsed \(wall clock\)/ { n = split($NF, t, ":"); wall = (n == 3 ? t[1] * 3600 + t[2] * 60 + t[3] : t[1] * 60 + t[2]) }
    /User time/ { user = $NF } /System time/ { sys = $NF }
    /Maximum resident/ { rss = $NF / 1024 }
    END { printf "%-28s exit %d  wall %7.2f s  cpu %7.2f s  peak %6.0f MB  %s\n", name, code, wall, user + sys, rss, first }' \
    "$tmp/err"
}
tools="$build/tools"
timed "bsinfo ${n}^3 two regions" "$tools/bsinfo" -q "$tmp/regions.json"
timed "bsembed into ${n}^3" "$tools/bsembed" -q "$tmp/inner.json" --in "$tmp/envelope.json" -o "$tmp/nested.json"
timed "bssim 10,001 frames" "$tools/bssim" -q "$here/data/block-muscle.json" --sim "$tmp/frames.json" -o "$tmp/run.pvd"
timed "bssim 2,000 frames" "$tools/bssim" -q "$here/data/block-muscle.json" --sim "$tmp/limit/frames.json" -o "$tmp/limit/run.pvd"
