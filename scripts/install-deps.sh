#!/usr/bin/env bash
# Installs every Debian package sphv needs to build, test, benchmark and report,
# skipping what is already there. Idempotent; run as root (or with sudo) on
# Debian 12. `apt-get update` runs only when something is missing.
#
# libopenblas0-openmp becomes the system's libblas.so.3 and liblapack.so.3
# (update-alternatives): with the reference BLAS that libsuitesparse-dev
# brings, SPQR spent 55 % of a 3D projection case in its dgemm, and the
# default study took 92-97 s instead of 56-61 s (README, "Performance"). The OpenMP
# build, not the pthreads one, so that it shares sphv's OpenMP runtime;
# sphv runs it on one thread (lib/include/sphv/blas.hpp says why).
set -euo pipefail

packages=(
  cmake g++ make git time
  libeigen3-dev libsuitesparse-dev
  libopenblas0-openmp
  libgtest-dev googletest libbenchmark-dev libbenchmark-tools
  libcli11-dev nlohmann-json3-dev libfmt-dev libginac-dev libnanoflann-dev
  python3-matplotlib python3-numpy python3-scipy
  petsc-dev libpetsc-real3.18-dev openmpi-bin libopenmpi-dev pkg-config
  chromium
  clang libclang-rt-14-dev libomp-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
