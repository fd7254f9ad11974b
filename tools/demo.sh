#!/usr/bin/env bash
# The demo: installs the Debian packages, builds the `fidpose` program (host-release preset) and runs the
# software test bench end to end on a satellite mock-up turning on a rotation stage carried by a slide
# (tools/sim/scenes/mockup_rotation.yaml):
#   fidpose sim     renders the frames with their exact truth,
#   fidpose detect  detects the markers and estimates the target's pose with its covariance in every frame,
#   fidpose eval    compares the poses with the truth (errors, propagated and Monte Carlo uncertainty,
#                   coverage, influencing parameters) and writes the report.
# Everything goes to out/demo/ unless `--out DIR` is given; `--scene FILE` renders another scene.
#
#   bash tools/demo.sh [--out DIR] [--scene FILE]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=${FIDPOSE_JOBS:-2}
out=out/demo
scene=tools/sim/scenes/mockup_rotation.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    *) echo "demo.sh: unknown argument '$1' (use --out DIR, --scene FILE)" >&2; exit 2 ;;
  esac
done

bash tools/setup/install-deps.sh
echo "demo.sh: building host-release (log in build/host-release/build.log)"
mkdir -p build/host-release
if ! { cmake --preset host-release && cmake --build --preset host-release --target fidpose -- -j "$jobs"; } \
    >build/host-release/build.log 2>&1; then
  tail -n 40 build/host-release/build.log
  echo "demo.sh: the build failed" >&2
  exit 1
fi
fidpose=build/host-release/tools/fidpose
rm -rf "$out/frames" "$out/report"
mkdir -p "$out"

"$fidpose" sim "$scene" --out "$out/frames"
target=$(sed -n '1s/.*"targets": \[{"name": "\([^"]*\)".*/\1/p' "$out/frames/truth.jsonl")
dictionaries=$(grep -o 'DICT_[A-Z0-9_]*' "$out/frames/$target.map.yaml" | sort -u | paste -sd, - || true)
detect_args=()
if [ -n "$dictionaries" ]; then detect_args+=(--dictionary "$dictionaries"); fi
if grep -q 'dots:' "$out/frames/$target.map.yaml"; then detect_args+=(--dots); fi
echo "demo.sh: fidpose detect ${detect_args[*]} --camera camera.yaml --map $target.map.yaml on the frames"
"$fidpose" detect "$out/frames" "${detect_args[@]}" --camera "$out/frames/camera.yaml" \
  --map "$out/frames/$target.map.yaml" --json >"$out/poses.jsonl"
"$fidpose" eval --truth "$out/frames/truth.jsonl" --poses "$out/poses.jsonl" --target "$target" \
  --out "$out/report"
