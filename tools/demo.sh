#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The demo: installs the Debian packages, builds the `fidpose` and `fidpose-node` programs (host-release
# preset) and runs the onboard program on the software test bench, a satellite mock-up turning on a
# rotation stage carried by a slide (tools/sim/scenes/mockup_rotation.yaml):
#   fidpose-node    the onboard program with the sim camera rendering the scene, publishing over LCM,
#   lcm-logger      records everything the node publishes to out/demo/run.lcmlog,
#   fidpose monitor prints the live poses and health and, at the end, the accuracy against the truth,
#   fidpose eval    reads the recorded log and writes the metrology report (out/demo/report/report.md).
# All of it runs in a private network namespace (LCM multicast stays on its own loopback).
#
# With --files (or when the node is not built, or no network namespace can be made) the file-based bench
# runs instead: fidpose sim renders the frames with their truth, fidpose detect estimates the poses,
# fidpose eval writes the report.
#
#   bash tools/demo.sh [--out DIR] [--scene FILE] [--poses N] [--files]
#
# --out DIR (default out/demo), --scene FILE (the scene the sim camera renders), --poses N (poses the
# monitor waits for before stopping the node; default two passes of the scene).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=${FIDPOSE_JOBS:-2}
out=out/demo
scene=tools/sim/scenes/mockup_rotation.yaml
poses=
mode=node
inside=0
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    --poses) poses=$2; shift 2 ;;
    --files) mode=files; shift ;;
    --inside-netns) inside=1; shift ;;  # internal: the second stage, already in the namespace
    *) echo "demo.sh: unknown argument '$1' (use --out DIR, --scene FILE, --poses N, --files)" >&2; exit 2 ;;
  esac
done
fidpose=build/host-release/tools/fidpose
node=${FIDPOSE_DEMO_NODE:-build/host-release/firmware/node/fidpose-node}

run_files_demo() {
  rm -rf "$out/frames" "$out/report"
  mkdir -p "$out"
  "$fidpose" sim "$scene" --out "$out/frames"
  local target dictionaries
  target=$(sed -n '1s/.*"targets": \[{"name": "\([^"]*\)".*/\1/p' "$out/frames/truth.jsonl")
  dictionaries=$(grep -o 'DICT_[A-Z0-9_]*' "$out/frames/$target.map.yaml" | sort -u | paste -sd, - || true)
  local detect_args=()
  if [ -n "$dictionaries" ]; then detect_args+=(--dictionary "$dictionaries"); fi
  if grep -q 'dots:' "$out/frames/$target.map.yaml"; then detect_args+=(--dots); fi
  echo "demo.sh: fidpose detect ${detect_args[*]} --camera camera.yaml --map $target.map.yaml on the frames"
  "$fidpose" detect "$out/frames" "${detect_args[@]}" --camera "$out/frames/camera.yaml" \
    --map "$out/frames/$target.map.yaml" --json >"$out/poses.jsonl"
  "$fidpose" eval --truth "$out/frames/truth.jsonl" --poses "$out/poses.jsonl" --target "$target" \
    --out "$out/report"
}

# The node demo, inside the namespace: logger, node and monitor, then the report from the log.
run_node_demo() {
  local url="udpm://239.255.76.67:7667?ttl=0"
  local scene_abs dictionaries scene_frames
  scene_abs=$(realpath "$scene")
  dictionaries=$(grep -o 'DICT_[A-Z0-9_]*' "$scene" | sort -u | paste -sd, - || true)
  dictionaries=${dictionaries:-DICT_6X6_250}
  scene_frames=$(sed -n 's/^ *frames: *\([0-9]*\).*/\1/p' "$scene" | sort -n | tail -n 1)
  poses=${poses:-$((2 * ${scene_frames:-60}))}
  rm -rf "$out/report" "$out/run.lcmlog" "$out/map.store" "$out/map.store.a" "$out/map.store.b"
  mkdir -p "$out"
  cat >"$out/node.yaml" <<CONFIG
# fidpose-node configuration written by tools/demo.sh: the sim camera on $scene
camera:
  backend: sim
  sim: {scene: "$scene_abs", paced: true, loop: true, prerender_frames: ${scene_frames:-60}, buffers: 4}
detector: {dictionaries: [${dictionaries//,/, }], dots: false, max_candidates: 1024, max_markers: 64}
map: {store: "$(realpath "$out")/map.store", store_provision: auto, max_markers: 1024}
lcm: {url: "$url", prefix: ""}
tracking: {window_frames: 8}
pipeline: {ring_frames: 2, health_period_s: 1.0}
CONFIG
  local logger_pid node_pid status=0
  lcm-logger --quiet --force --lcm-url="$url" "$out/run.lcmlog" &
  logger_pid=$!
  sleep 0.5
  echo "demo.sh: fidpose-node --config $out/node.yaml (log in $out/node.log)"
  "$node" --config "$out/node.yaml" >"$out/node.log" 2>&1 &
  node_pid=$!
  "$fidpose" monitor --url "$url" --scene "$scene" --frames "$poses" --timeout 180 || status=$?
  kill -INT "$node_pid" 2>/dev/null || true
  wait "$node_pid" 2>/dev/null || true
  sleep 0.5
  kill -INT "$logger_pid" 2>/dev/null || true
  wait "$logger_pid" 2>/dev/null || true
  if [ "$status" -ne 0 ]; then
    echo "demo.sh: the monitor received no pose; the node's output:" >&2
    tail -n 20 "$out/node.log" >&2
    exit 1
  fi
  "$fidpose" eval --lcm-log "$out/run.lcmlog" --scene "$scene" --out "$out/report"
}

if [ "$inside" = 1 ]; then
  run_node_demo
  exit 0
fi

bash tools/setup/install-deps.sh
echo "demo.sh: building host-release (log in build/host-release/build.log)"
mkdir -p build/host-release
if ! cmake --preset host-release >build/host-release/build.log 2>&1; then
  tail -n 40 build/host-release/build.log
  echo "demo.sh: the configuration failed" >&2
  exit 1
fi
targets=(fidpose)
if [ "$mode" = node ]; then targets+=(fidpose-node); fi
if ! cmake --build --preset host-release --target "${targets[@]}" -- -j "$jobs" >>build/host-release/build.log 2>&1; then
  tail -n 40 build/host-release/build.log
  echo "demo.sh: the build failed" >&2
  exit 1
fi

if [ "$mode" = node ]; then
  if [ ! -x "$node" ]; then node=$(find build/host-release -name fidpose-node -type f -perm -u+x | head -n 1); fi
  args=(--inside-netns --out "$out" --scene "$scene")
  if [ -n "$poses" ]; then args+=(--poses "$poses"); fi
  set +e
  FIDPOSE_DEMO_NODE=$node bash tests/support/netns_run.sh bash "$(pwd)/tools/demo.sh" "${args[@]}"
  status=$?
  set -e
  if [ "$status" -ne 77 ]; then exit "$status"; fi
  echo "demo.sh: no network namespace here: running the file-based bench instead"
fi
run_files_demo
