#!/usr/bin/env bash
# Installs vismo's build and test dependencies from Debian 12 packages.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libhwy-dev              # Highway SIMD
  libopenmpi-dev openmpi-bin  # MPI (with its Fortran bindings)
  gfortran                # the Fortran module and its tests
  libopenimageio-dev      # image output
  libgtest-dev libgmock-dev   # tests
  libbenchmark-dev        # benchmarks
  libyaml-cpp-dev         # scene files
)
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
