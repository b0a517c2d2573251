#!/usr/bin/env bash
# Installs the dependencies, builds vismo (Release) and renders the paper's
# 2-sphere front view (P=2, n=240, 2048x1024) to spheres.png, printing the
# time of each stage. Extra arguments go to synthetic_spheres (see --help).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_deps.sh"
cmake -S "$root" -B "$root/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DVISMO_BUILD_TESTS=OFF -DVISMO_BUILD_BENCHMARKS=OFF
cmake --build "$root/build/release" --target synthetic_spheres
out="${VISMO_QUICKSTART_OUT:-$PWD/spheres.png}"
"$root/build/release/apps/synthetic_spheres/synthetic_spheres" \
  --P 2 --n 240 --K 1 --s 1 --view front --width 2048 --height 1024 --out "$out" "$@"
