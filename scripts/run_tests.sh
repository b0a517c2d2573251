#!/usr/bin/env bash
# The test suite. By default: an optimised build (Release, warnings as errors) of the
# library, apps and tests, and every test registered with CTest, in build/ci-release.
# --benchmarks: compile the benchmark programs too (not run). CI passes it.
# --sanitize: then the same tests again under AddressSanitizer and UndefinedBehaviorSanitizer
# in build/ci-asan, but for the packaging tests (label "install": installing, subprojects),
# which compiler instrumentation cannot change. CI passes it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
sanitize=0
benchmarks=OFF
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    --benchmarks) benchmarks=ON ;;
    -h|--help) sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_tests.sh: unknown argument $arg (try --help)" >&2; exit 2 ;;
  esac
done

# run_suite NAME "CTEST ARGS" CMAKE ARGS...: configure, build and test one tree, and say how
# long each part took (docs/performance.md, "The test suite").
run_suite() {
  local name="$1" ctest_args="$2"; shift 2
  local dir="$root/build/ci-$name"
  local start=$SECONDS configured built
  echo "=== $name: configure and build ==="
  cmake -S "$root" -B "$dir" -G Ninja -DVISMO_WARNINGS_AS_ERRORS=ON "$@"
  configured=$SECONDS
  cmake --build "$dir" -j "$jobs"
  built=$SECONDS
  echo "=== $name: tests ==="
  # shellcheck disable=SC2086  # ctest_args is a list of words
  (cd "$dir" && ctest --output-on-failure -j "$jobs" --timeout 600 $ctest_args)
  echo "=== $name: configure $((configured - start)) s, build $((built - configured)) s, tests $((SECONDS - built)) s ==="
}

SECONDS=0
run_suite release "" -DCMAKE_BUILD_TYPE=Release -DVISMO_BUILD_BENCHMARKS="$benchmarks"
echo "=== release: ${SECONDS} s ==="
if [ "$sanitize" -eq 1 ]; then
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  # -O1 -g1: what the sanitizers need (line tables for their reports) at a third
  # of the compile time of -O2 -g on the SIMD kernels.
  run_suite asan "-LE install" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
    -DVISMO_SANITIZE=address,undefined -DVISMO_BUILD_BENCHMARKS=OFF
  echo "=== release and sanitizers: ${SECONDS} s ==="
fi
echo "=== all suites passed ==="
