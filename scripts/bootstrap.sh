#!/usr/bin/env bash
# All set-up on a fresh Debian 12 machine, as root: installs every Debian package the
# project needs (by name), then configures and builds everything into build/.
# Safe to re-run: packages already installed are not fetched again.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build git   # compiler and build
  libeigen3-dev libceres-dev           # Eigen 3.4, Ceres 2.1
  libgtest-dev libgmock-dev            # GoogleTest
  libbenchmark-dev                     # Google Benchmark
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev   # parameter files, CLI, JSON
  libmatio-dev zlib1g-dev              # MATLAB .mat flight logs (zlib: their layout check)
  libfftw3-dev                         # real FFTs of the oscillation figures
  python3 python3-sympy                # derivation (SymPy 1.11.1, run as /usr/bin/python3)
  python3-jinja2 clang-format          # code generation: templates, clang-format 14 layout
  python3-numpy python3-matplotlib     # plots
  pybind11-dev python3-pybind11 python3-pytest   # the Python module heli and its tests
  libopenmpi-dev openmpi-bin           # heli campaign under mpirun / srun (optional component)
  clang libclang-rt-14-dev             # the sanitizer build and libFuzzer (scripts/sanitize.sh)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib   # the Cortex-M7 firmware image
  qemu-system-arm                      # ... run under QEMU's mps2-an500 (firmware/, docs/flight.md)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Warnings are errors on the supported platform (Debian 12, GCC 12); elsewhere
# HELI_WARNINGS_AS_ERRORS=OFF bash scripts/bootstrap.sh builds with warnings shown only.
# The Python module is built and tested (its packages are installed above): ON, not "where
# pybind11 is found", so that CI cannot skip its tests.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHELI_WARNINGS_AS_ERRORS="${HELI_WARNINGS_AS_ERRORS:-ON}" \
  -DHELI_BUILD_PYTHON=ON
cmake --build build -j "$(nproc)"
