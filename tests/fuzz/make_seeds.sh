#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Remakes the seed corpora of tests/fuzz/corpus/: copies the tree's own configs, calibrations and scenes
# (the text readers' seeds), writes a few hostile texts, and runs fuzz_make_seeds (make_seeds.cpp) for the
# binary seeds. Needs the fuzz build (cmake --preset fuzz && cmake --build --preset fuzz).
#
#   bash tests/fuzz/make_seeds.sh [build folder, default build/fuzz]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build/fuzz}
corpus=$here/corpus

copy() {  # copy TARGET FILE...
  local target=$1
  shift
  mkdir -p "$corpus/$target"
  for f in "$@"; do cp "$root/$f" "$corpus/$target/$(echo "$f" | tr '/' '_')"; done
}
copy camera_calibration tests/unit/camera/data/opencv_fisheye.yml tests/unit/camera/data/opencv_rational.yml \
  tests/unit/camera/data/ros_equidistant.yaml tests/unit/camera/data/ros_plumb_bob.yaml
copy scene tools/sim/scenes/board_poses.yaml tools/sim/scenes/iso9283_dots.yaml tools/sim/scenes/single_markers.yaml \
  tools/sim/scenes/stewart_platform.yaml platform/capture/sim/default_scene.yaml
copy node_config firmware/config/node-lcm.yaml firmware/config/node-libcamera.yaml firmware/config/node-sim.yaml \
  firmware/config/node-v4l2.yaml

# Hostile texts for every YAML reader: deep flow nesting, a huge number, a tab indent, a NUL, no newline.
for target in camera_calibration scene node_config marker_map; do
  mkdir -p "$corpus/$target"
  printf '%s' "$(printf '[%.0s' $(seq 1 300))" >"$corpus/$target/hostile_nesting"
  printf 'image_width: 1e999\nimage_height: -0\nversion: 99999999999999999999\n' >"$corpus/$target/hostile_numbers"
  printf 'a:\n\tb: 1\nc: "unterminated\n' >"$corpus/$target/hostile_tab_quote"
  printf 'key: va\0lue\n- - - x' >"$corpus/$target/hostile_nul_dashes"
done

"$build/tests/fuzz/fuzz_make_seeds" "$corpus"
echo "seeds in $corpus: $(find "$corpus" -type f | wc -l) files"
