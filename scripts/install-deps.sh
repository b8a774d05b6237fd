#!/usr/bin/env bash
# Installs the Debian 12 packages bsolid needs, only those missing (apt-get as root, sudo otherwise).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config python3
  libeigen3-dev libglm-dev libtbb-dev           # bsolid::core
  libvtk9-dev libcgal-dev libopenmesh-dev libceres-dev nlohmann-json3-dev libboost-dev  # bsolid::io
  zlib1g-dev                                    # bsolid::io: length of compressed volumes
  libcli11-dev                                  # tools
  libtinyxml2-dev                               # bsolid::io: OpenSim .osim models
  python3-venv                                  # osim_* tests: OpenSim from PyPI in a venv
  xvfb libgl1-mesa-dri                          # bsrender, bssketch: drawing without a display
  libgtest-dev libbenchmark-dev                 # tests and benchmarks
  clang libclang-rt-14-dev                      # build.sh test: the libFuzzer targets in fuzz/
  python3-dev python3-venv                      # the Python package (pip install ., build.sh test)
  slurm-wlm munge                               # workflow_slurm: a one-node SLURM cluster on localhost
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
