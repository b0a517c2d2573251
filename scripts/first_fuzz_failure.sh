#!/usr/bin/env bash
# Finds the first case of a fuzzer range that fails (a floating-point trap, a
# crash, a NaN pixel, an exception that is no vismo::Error), by bisecting on
# the case count: the fuzzer's cases are independent and seeded, so the
# prefix [SEED, SEED + m) fails exactly when m reaches the first bad case.
#
#   scripts/first_fuzz_failure.sh SEED COUNT [TEST_BINARY]
#
# TEST_BINARY defaults to build/rel/tests/test_fuzz_render. Runs with
# VISMO_TRAP_FP=1. Prints the failing case (replay it with
# VISMO_FUZZ_SEED=<case> VISMO_FUZZ_CASES=1 VISMO_FUZZ_VERBOSE=1) or that
# the whole range passes; exit status 1 when a case fails.
set -euo pipefail

if [ $# -lt 2 ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
seed=$1
count=$2
binary=${3:-build/rel/tests/test_fuzz_render}

passes() {
  VISMO_TRAP_FP=1 VISMO_FUZZ_SEED=$seed VISMO_FUZZ_CASES=$1 \
    "$binary" --gtest_filter='Fuzz.Every*' >/dev/null 2>&1
}

if passes "$count"; then
  echo "cases $seed to $((seed + count - 1)) pass"
  exit 0
fi
good=0      # the first `good` cases pass
bad=$count  # the first `bad` cases do not
while [ $((bad - good)) -gt 1 ]; do
  mid=$(((good + bad) / 2))
  if passes "$mid"; then good=$mid; else bad=$mid; fi
done
echo "first failing case: $((seed + bad - 1))"
exit 1
