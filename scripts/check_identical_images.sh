#!/usr/bin/env bash
# Renders a fixed list of scenes with two builds of synthetic_spheres and
# checks that every image is bitwise identical: the check that a change meant
# to keep behaviour (a refactor, a move, a new code path for the same maths)
# kept it.
#
#   scripts/check_identical_images.sh REFERENCE_BINARY CANDIDATE_BINARY [WORK_DIR]
#
# The scenes: the paper's Table 1 (K = 1..4 x s = 1, 1/2, 1/4, front view),
# the oblique and inside views, every backend compiled in, awkward batch
# sizes, the refinement, stepping, normal and arithmetic variants, slices,
# volumes (plain, shaded, jittered), the mixed scene, and disjoint ownership
# with ghost layers. Images are 512x256 PPM (raw pixels, so the encoder
# cannot hide or invent a difference). Exit status 0 when all are identical,
# 1 otherwise (the differing scenes are listed).
set -euo pipefail

if [ $# -lt 2 ]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
reference="$1"
candidate="$2"
work="${3:-$(mktemp -d)}"
mkdir -p "$work/reference" "$work/candidate"

scenes=()
for k in 1 2 3 4; do
  for s in 1 0.5 0.25; do scenes+=("--K $k --s $s"); done
done
scenes+=(
  "--K 2 --view oblique"
  "--K 1 --view inside"
  "--K 4 --s 0.25 --backend scalar"
  "--K 4 --s 0.25 --backend highway"
  "--K 2 --batch 1"
  "--K 2 --batch 3"
  "--K 2 --batch 1024"
  "--K 3 --stepping fixed"
  "--K 3 --step 0.5"
  "--K 3 --block 0"
  "--K 2 --refinement exact"
  "--K 2 --refinement bisection"
  "--K 2 --hit-correction none"
  "--K 2 --normals forward"
  "--K 2 --arithmetic double"
  "--K 2 --ownership disjoint --ghost 1"
  "--K 2 --ownership disjoint --ghost 2 --view oblique"
  "--K 1 --slice z=0.5"
  "--K 1 --slice x=1.3 --colormap viridis"
  "--volume"
  "--volume --backend scalar"
  "--volume --volume-shading"
  "--volume --jitter --view oblique"
  "--volume --K 4 --tf-opacity 550 --tf-width 0.05"
  "--mixed"
  "--mixed --K 4 --backend scalar"
  "--mixed --view oblique --stepping fixed"
)

differing=0
index=0
for scene in "${scenes[@]}"; do
  index=$((index + 1))
  name="$(printf 'scene%02d' "$index")"
  # shellcheck disable=SC2086  # each scene is a list of flags
  for side in reference candidate; do
    binary="$reference"
    [ "$side" = candidate ] && binary="$candidate"
    if ! "$binary" --n 96 --width 512 --height 256 --threads 2 $scene \
        --out "$work/$side/$name.ppm" > "$work/$side/$name.log" 2>&1; then
      echo "$name ($scene): the $side binary failed, see $work/$side/$name.log"
      differing=$((differing + 1))
      continue 2
    fi
  done
  if cmp -s "$work/reference/$name.ppm" "$work/candidate/$name.ppm"; then
    echo "identical  $name  $scene"
  else
    echo "DIFFERENT  $name  $scene"
    differing=$((differing + 1))
  fi
done
echo "${#scenes[@]} scenes, $differing differing (images in $work)"
[ "$differing" -eq 0 ]
