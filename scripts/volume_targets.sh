#!/bin/sh
# The rows of the targets table of docs/performance.md ("Volumes, slices and
# mixed scenes"): the translucent bump and the mixed scene at K = 1 and 4,
# at the default step and at fixed steps 1 and 4, with PNG output, every
# row once per round so that a shared machine's load falls on all alike.
# Prints per run: the row's flags, total_s, the ray queue and ray casting
# stages (s), samples, the step marched and the gradient pass (s).
#
#   scripts/volume_targets.sh [BINARY] [ROUNDS]
set -eu
B=${1:-build/rel/apps/synthetic_spheres/synthetic_spheres}
R=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
round=0
while [ "$round" -lt "$R" ]; do
  round=$((round + 1))
  for row in "--K 1 --volume" "--K 1 --volume --volume-step 1" "--K 1 --volume --volume-step 4" \
             "--K 4 --volume" "--K 4 --volume --volume-step 1" "--K 4 --volume --volume-step 4" \
             "--K 1 --mixed" "--K 4 --mixed"; do
    # shellcheck disable=SC2086  # row is a list of flags
    "$B" --P 2 --n 240 $row --s 1 --threads 2 --repeat 3 --out "$out/image.png" --json 2>/dev/null |
      python3 -c 'import json, sys
d = json.load(sys.stdin); s = d["stages_s"]
print(sys.argv[1], "|", d["total_s"], s["ray_queue"], s["ray_casting"], d["samples"], d["march_step"],
      s["volume_gradient"])' "$row"
  done
done
