#!/bin/sh
# Regenerates the step/accuracy tables of docs/accuracy.md ("Step against
# accuracy" under "Volume rendering"): the translucent bump, VTK's opaque
# shaded bump and the mixed scene, each swept over steps 8 down to 0.5
# voxels with both volume integrations against the trapezoidal rule at
# step 1/16. Times are medians of interleaved rounds (every setting once
# per round), so a shared machine's load falls on all settings alike.
#
#   scripts/volume_step_tables.sh [BINARY] [ROUNDS] > tables.md
set -eu
B=${1:-build/rel/apps/synthetic_spheres/synthetic_spheres}
R=${2:-3}
common="--P 2 --n 240 --K 1 --width 2048 --height 1024 --view front --threads 2 --sweep --repeat $R"
echo "### --volume"
"$B" $common --volume
echo
echo "### --volume --tf-width 0.05 --tf-opacity 550 --volume-shading"
"$B" $common --volume --tf-width 0.05 --tf-opacity 550 --volume-shading
echo
echo "### --mixed"
"$B" $common --mixed
