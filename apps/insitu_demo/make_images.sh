#!/bin/sh
# Runs the demo as README.md shows it (mpirun -np 2, the defaults: 48^3
# nodes, steps 0..40) in a scratch folder and copies two of its images of
# the last step into docs/images/ (insitu_demo_surface.png,
# insitu_demo_slices.png and insitu_demo_volume.png); prints the demo's
# output.
#
#   apps/insitu_demo/make_images.sh [BUILD_DIR]    (default build/release)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mpirun -np 2 --oversubscribe --allow-run-as-root "$build/apps/insitu_demo/insitu_demo" \
  --config "$root/apps/insitu_demo/insitu_demo.yaml" --output "$scratch/images"
cp "$scratch/images/surface_orbit_0_0040.png" "$root/docs/images/insitu_demo_surface.png"
cp "$scratch/images/slices_orbit_0_0040.png" "$root/docs/images/insitu_demo_slices.png"
cp "$scratch/images/volume_top_0040.png" "$root/docs/images/insitu_demo_volume.png"
echo "wrote docs/images/insitu_demo_{surface,slices,volume}.png"
