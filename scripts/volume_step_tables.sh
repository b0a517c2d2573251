#!/bin/sh
# Regenerates the step/accuracy tables of docs/accuracy.md ("Step against
# accuracy" under "Volume rendering"): the translucent bump, VTK's opaque
# shaded bump and the mixed scene, each swept over steps 8 down to 0.5
# voxels with both volume integrations against the trapezoidal rule at
# step 1/16. Times are medians of interleaved rounds (every setting once
# per round), so a shared machine's load falls on all settings alike.
# SPHERES is K, the spheres per axis of a subdomain (1: the tables of K = 1;
# 4: those of the 128 spheres, where the mixed scene is left out).
#
#   scripts/volume_step_tables.sh [BINARY] [ROUNDS] [SPHERES] > tables.md
set -eu
B=${1:-build/rel/apps/synthetic_spheres/synthetic_spheres}
R=${2:-3}
K=${3:-1}
common="--P 2 --n 240 --K $K --width 2048 --height 1024 --view front --threads 2 --sweep --repeat $R"
echo "### --volume"
"$B" $common --volume
echo
echo "### --volume --tf-width 0.05 --tf-opacity 550 --volume-shading"
"$B" $common --volume --tf-width 0.05 --tf-opacity 550 --volume-shading
if [ "$K" = 1 ]; then
  echo
  echo "### --mixed"
  "$B" $common --mixed
fi
