#!/bin/sh
# The table of docs/performance.md, "The macro cells of a volume": volume
# scenes at macro cells of 4, 8 and 16 cells and the automatic choice, with
# PNG output, every setting once per round (interleaved, so that a shared
# machine's load falls on all alike). Prints per run: the scene's flags,
# --block, total_s, the ray queue and ray casting stages (s), samples, the
# step marched and the block size the frame took.
#
#   scripts/volume_block_sizes.sh [BINARY] [ROUNDS]
set -eu
B=${1:-build/rel/apps/synthetic_spheres/synthetic_spheres}
R=${2:-2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
round=0
while [ "$round" -lt "$R" ]; do
  round=$((round + 1))
  for row in "--K 1 --volume" "--K 4 --volume" "--K 4 --volume --volume-step 4" "--K 2 --s 0.5 --volume" \
             "--K 8 --s 0.5 --volume" "--K 8 --s 0.5 --volume --volume-step 2" "--K 4 --volume --tf-opacity 60" \
             "--K 1 --volume --tf-width 0.05 --tf-opacity 550 --volume-shading --volume-step 2"; do
    for block in 4 8 16 auto; do
      # shellcheck disable=SC2086  # row is a list of flags
      "$B" --P 2 --n 240 --s 1 $row --block "$block" --threads 2 --repeat 3 --out "$out/image.png" --json 2>/dev/null |
        python3 -c 'import json, sys
d = json.load(sys.stdin); s = d["stages_s"]
print(sys.argv[1], "|", sys.argv[2], "|", d["total_s"], s["ray_queue"], s["ray_casting"], d["samples"],
      d["march_step"], d["block_size"])' "$row" "$block"
    done
  done
done
