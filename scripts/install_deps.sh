#!/usr/bin/env bash
# Installs exactly the Debian 12 packages cylhon's build, tests and scripts need (apt-get only,
# non-interactive). Idempotent: when every package is present it does nothing and says so.
# Usage: scripts/install_deps.sh [--check]   (--check: only report what is missing; exit 1 if any)
set -euo pipefail

PACKAGES=(
  # build
  cmake ninja-build ccache g++ pkg-config git
  # libraries (DESIGN §3)
  libpcl-dev libeigen3-dev libopencv-dev libsvm-dev libceres-dev libhdf5-dev
  libboost-program-options-dev libgtest-dev libgmock-dev libbenchmark-dev libopenni2-dev
  libembree-dev libtinyobjloader-dev libspdlog-dev libfmt-dev nlohmann-json3-dev liblzma-dev
  # tools used by tests and scripts: svm-predict (model check), h5py (a real HDF5 client),
  # matplotlib (ROC plots), unzip + dpkg (asset fetching), gzip, xz (the shipped models)
  libsvm-tools python3 python3-h5py python3-matplotlib python3-numpy unzip gzip xz-utils
  # the Python module (python/)
  pybind11-dev python3-dev
  # the cluster test (a one-node Slurm on localhost)
  slurm-wlm munge
  # libFuzzer targets (scripts/fuzz.sh)
  clang-14 libclang-rt-14-dev
)

missing=()
for package in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$package" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$package")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
if [[ "${1:-}" == "--check" ]]; then
  echo "install_deps: missing: ${missing[*]}"
  exit 1
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install_deps: done"
