#!/usr/bin/env bash
# Runs the whole test suite twice: an optimised build (with benchmarks
# compiled, not run), then the same tests under AddressSanitizer and
# UndefinedBehaviorSanitizer. Build trees: build/ci-release, build/ci-asan.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"

run_suite() {
  local name="$1"; shift
  local dir="$root/build/ci-$name"
  echo "=== $name: configure and build ==="
  cmake -S "$root" -B "$dir" -G Ninja -DVISMO_WARNINGS_AS_ERRORS=ON "$@"
  cmake --build "$dir" -j "$jobs"
  echo "=== $name: tests ==="
  (cd "$dir" && ctest --output-on-failure -j "$jobs" --timeout 600)
}

run_suite release -DCMAKE_BUILD_TYPE=Release
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# -O1 -g1: what the sanitizers need (line tables for their reports) at a third
# of the compile time of -O2 -g on the SIMD kernels.
run_suite asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
  -DVISMO_SANITIZE=address,undefined -DVISMO_BUILD_BENCHMARKS=OFF
echo "=== all suites passed ==="
