#!/usr/bin/env bash
# Compile cost of the library as a downstream program meets it (issue 16): for each
# public header of include/bsolid/ alone, and for the umbrella <bsolid/bsolid.hpp>, the wall time
# and peak memory of compiling one file that includes only it (g++ -std=c++20 -O2, the flags a
# user's Release build would pass; no precompiled headers, no ccache). A report, not a test:
# the times depend on the machine and its load, so compare rows of one run, and run it on a quiet
# machine. Usage: bench/compile_cost.sh [CXX] (default c++).
set -euo pipefail
cd "$(dirname "$0")/.."
cxx="${1:-c++}"
# Compiled to an object, not -fsyntax-only, as a user's build does; code generation is little of it
# (g++ -ftime-report: about 1% for the umbrella, which emits no unused inline function). What costs is
# the front end: parsing, and the templates (Eigen's solvers above all) that the headers' non-template
# inline functions instantiate in every file. Without BSOLID_USE_TBB, as with include paths alone
# (TBB's headers add a little to every header that includes detail/parallel.hpp).
flags=(-std=c++20 -O2 -DNDEBUG -Iinclude -isystem /usr/include/eigen3 -DGLM_ENABLE_EXPERIMENTAL
       -DGLM_FORCE_XYZW_ONLY)
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# One compile of a file including only <$1>, with the extra flags $2...; prints "seconds MB".
measure() {
  local header="$1"
  shift
  printf '#include <%s>\nint main() { return 0; }\n' "$header" > "$tmp/unit.cpp"
  /usr/bin/time -f '%e %M' -o "$tmp/time" "$cxx" "${flags[@]}" "$@" -c "$tmp/unit.cpp" \
    -o "$tmp/unit.o"
  read -r seconds kb < "$tmp/time"
  printf '%8.2f %9.0f' "$seconds" "$((kb / 1024))"
}
# Two forms: header-only (bsolid::core) and with the compiled core (bsolid::core_compiled defines
# BSOLID_COMPILED_CORE, so the headers declare the solvers and kernels it defines).
printf '%-28s %21s   %21s\n' '' 'bsolid::core' 'bsolid::core_compiled'
printf '%-28s %8s %9s     %8s %9s\n' header seconds 'peak MB' seconds 'peak MB'
for h in include/bsolid/*.hpp; do
  name="${h#include/}"
  printf '%-28s ' "${name#bsolid/}"
  measure "$name"
  printf '     '
  measure "$name" -DBSOLID_COMPILED_CORE
  printf '\n'
done
