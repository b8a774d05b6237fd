#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs what is missing, builds, and then
#   ./build.sh demo   fits the bundled soleus contours to soleus.vtu (and soleus.json)
#   ./build.sh test   runs the whole ctest suite, then the Python package's pytest suite, then the
#                     ctest suite again built with AddressSanitizer + UndefinedBehaviorSanitizer
#                     (BUILD_DIR-sanitize) and the libFuzzer targets (BUILD_DIR-fuzz, clang):
#                     their kept corpus and a bounded run each; SANITIZE=0 skips these two
#   ./build.sh build  only builds (into ./build)
# Environment: BUILD_DIR (default ./build), JOBS (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-demo}"
case "$mode" in demo|test|build) ;; *) echo "usage: $0 [demo|test|build]" >&2; exit 2 ;; esac

scripts/install-deps.sh

build_dir="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  demo)
    "$build_dir/tools/bsfit" data/soleus-contours.json -o soleus.vtu -o soleus.json
    "$build_dir/tools/bsinfo" soleus.json
    echo "Open soleus.vtu in ParaView; tools are in $build_dir/tools."
    ;;
  test)
    ctest --test-dir "$build_dir" -j "$jobs" --output-on-failure
    # The Python package: pip install . into a venv under the build dir, then pytest against the
    # tools just built.
    venv="$build_dir/pyenv"
    [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
    # pyvista and meshio are optional for users; installed here so that the to_pyvista tests and
    # the meshio check of every VTK output run.
    "$venv/bin/pip" install -q numpy scipy pytest nibabel pyvista meshio nanobind scikit-build-core
    launcher=()
    command -v ccache >/dev/null && launcher=(--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache)
    CMAKE_BUILD_PARALLEL_LEVEL="$jobs" "$venv/bin/pip" install -q --no-build-isolation \
      --config-settings=build-dir="$build_dir/{wheel_tag}" "${launcher[@]}" .
    BSOLID_TOOLS="$build_dir/tools" "$venv/bin/python" -m pytest -q python/tests
    # The same suite again under AddressSanitizer + UndefinedBehaviorSanitizer, in a second build
    # at -O1 with assertions on (a broken contract is an assert). SANITIZE=0 skips this and the
    # fuzzing below (about half of this command's time on 2 cores).
    if [ "${SANITIZE:-1}" = 1 ]; then
      # Leak checking is off: VTK's and Mesa's singletons (the render window, the X connection, the
      # object factories) are never freed and would fail every test that draws; use-after-free,
      # overflows and undefined behaviour still fail the test. The consumer_* tests are left out:
      # they build the examples against the installed static library, which would need the
      # sanitizer runtime at their link. So is workflow_cohort: it tests the Snakemake workflow's
      # glue (the tools it calls are under the sanitizers in their own tests), and a second venv
      # and the instrumented fits would add minutes to CI for nothing new.
      san_dir="${build_dir}-sanitize"
      cmake -S . -B "$san_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" \
        -DBSOLID_SANITIZE=ON
      cmake --build "$san_dir" -j "$jobs"
      ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir "$san_dir" -j "$jobs" --output-on-failure -E '^(consumer_|workflow_)'
      # libFuzzer (clang): the readers' four targets over their seeds and kept corpus once, then a
      # bounded run of each (a fixed number of inputs from seed 1, about 25 s each: CI runs
      # exactly the inputs a local run of this commit does).
      fuzz_dir="${build_dir}-fuzz"
      cmake -S . -B "$fuzz_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
        -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DBSOLID_BUILD_FUZZ=ON \
        -DBSOLID_BUILD_TESTS=OFF
      cmake --build "$fuzz_dir" -j "$jobs" --target fuzz_json fuzz_volume fuzz_mesh fuzz_osim fuzz_labels
      ctest --test-dir "$fuzz_dir" -j "$jobs" --output-on-failure -L 'fuzz'
    fi
    ;;
esac
