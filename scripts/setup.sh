#!/usr/bin/env bash
# Installs every Debian package gmaponet needs (skipping those already present), then configures
# and builds in Release. Idempotent: a second run installs nothing and rebuilds only what changed.
#
#   scripts/setup.sh [BUILD_DIR]        (default BUILD_DIR: build)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-${here}/build}"

packages=(
  build-essential cmake pkg-config git
  # cpack -G DEB (scripts/package.sh): dpkg-shlibdeps computes the package's dependencies.
  dpkg-dev
  libeigen3-dev nlohmann-json3-dev libcli11-dev libgeographiclib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # ompl_benchmark_statistics: OMPL's own reader of the benchmark logs `gmaponet bench --ompl-log` writes.
  ompl-demos
  coinor-libipopt-dev libnlopt-cxx-dev
  liboctomap-dev libdynamicedt3d-dev
  libtorch-dev
  # Debian's libtorch calls the system BLAS (libblas.so.3); the reference BLAS makes its matrix
  # products ~15x slower than OpenBLAS. The OpenMP build honours torch::set_num_threads.
  libopenblas0-openmp
  python3 python3-matplotlib
  # The Python module (python/, docs/python.md): pybind11 and the headers it builds against, NumPy
  # for its arrays, pytest for tests/python/.
  python3-dev python3-pybind11 python3-numpy python3-pytest
  # bench/peers/peers.sh: networkx's A*, one of the peers of the planner comparison.
  python3-networkx
  # The libFuzzer targets of fuzz/ (fuzz/run.sh, scripts/sanitize.sh): clang with its runtime.
  clang-14 libclang-rt-14-dev
  # Sharded sweeps (scripts/slurm/, scripts/parallel/): a single-node Slurm on localhost for the
  # Slurm end-to-end test (tests/scripts/slurm_test.sh), and GNU parallel for the local recipe.
  slurm-wlm munge parallel
  # scripts/measure/scaling.sh: /usr/bin/time for the peak resident memory of each command.
  time
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
# The Python module is on by default when pybind11 is found; said here too, so that a build folder
# configured before that default builds it as well (its tests are part of the suite).
cmake -S "${here}" -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release -DGMAPONET_BUILD_PYTHON=ON
cmake --build "${build_dir}" --parallel "${jobs}"
