#!/usr/bin/env bash
# The test suite. By default: an optimised build (Release, warnings as errors) of the
# library, apps and tests, and every test registered with CTest, in build/ci-release
# (each gtest executable one test, all its cases).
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
    -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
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
# Each gtest executable runs as one CTest test with all its cases (VISMO_TEST_EACH_CASE=OFF): the
# same cases in a third of the test time (docs/performance.md, "The test suite"). A failure's
# output names its case; a developer's tree lists the cases one by one (the option's default).
run_suite release "" -DCMAKE_BUILD_TYPE=Release -DVISMO_BUILD_BENCHMARKS="$benchmarks" -DVISMO_TEST_EACH_CASE=OFF
echo "=== release: ${SECONDS} s ==="
if [ "$sanitize" -eq 1 ]; then
  # intercept_tls_get_addr=0: GCC 12's sanitizer runtime guesses the bounds of a dynamic TLS
  # block (the image writer module's and OpenImageIO's, loaded with dlopen) from a header that
  # glibc 2.25 and later no longer write (google/sanitizers#1409), so once in a while, by where
  # a block lands, the leak check's tracer dies of SIGSEGV at exit after every case passed.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  # -O1 -g1: what the sanitizers need (line tables for their reports) at a third
  # of the compile time of -O2 -g on the SIMD kernels.
  run_suite asan "-LE install" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
    -DVISMO_SANITIZE=address,undefined -DVISMO_BUILD_BENCHMARKS=OFF -DVISMO_TEST_EACH_CASE=OFF
  echo "=== release and sanitizers: ${SECONDS} s ==="
fi
echo "=== all suites passed ==="
