#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# RSS soak of fidpose-node: runs FRAMES frames (default 200000) of the prerendered sim scene as fast as the
# node takes them, samples the resident set size every second and fails when it grew after warm-up.
# Not part of the default test set (it takes minutes). Runs in a private network namespace (root, or
# unshare with user namespaces), so LCM's multicast stays inside it.
#
#   bash firmware/node/soak_rss.sh build/host-release/firmware/node/fidpose-node [FRAMES]
set -euo pipefail
node=${1:?usage: soak_rss.sh PATH/TO/fidpose-node [FRAMES]}
frames=${2:-200000}
node=$(realpath "$node")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/soak.yaml" <<YAML
camera:
  backend: sim
  sim: {scene: "", paced: false, loop: true, prerender_frames: 64, buffers: 4}
map: {store: $work/map.store, store_provision: auto, key: ""}
lcm: {url: "udpm://239.255.76.67:7667?ttl=0", prefix: SOAK}
pipeline: {ring_frames: 2, health_period_s: 1.0}
YAML

exec unshare -n bash -s "$node" "$work" "$frames" <<'INNER'
set -euo pipefail
node=$1; work=$2; frames=$3
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
"$node" --config "$work/soak.yaml" --frames "$frames" 2> "$work/node.log" &
pid=$!
page=$(getconf PAGESIZE)
samples=()
while kill -0 "$pid" 2>/dev/null; do
  if read -r _ rss _ < "/proc/$pid/statm" 2>/dev/null; then samples+=("$rss"); fi
  sleep 1
done
wait "$pid"
cat "$work/node.log" >&2
n=${#samples[@]}
if (( n < 6 )); then echo "soak: run too short for an RSS trend ($n samples); raise FRAMES" >&2; exit 1; fi
first=${samples[5]}   # after warm-up (the first seconds fault in the prerendered frames and buffers)
last=${samples[n-1]}
max=$first
for s in "${samples[@]:5}"; do (( s > max )) && max=$s; done
growth=$(( (last - first) * page ))
echo "soak: $frames frames, $n RSS samples, after warm-up $(( first * page )) -> $(( last * page )) bytes (max $(( max * page ))), growth $growth bytes"
if (( growth > 1048576 )); then echo "soak: RSS grew by more than 1 MiB" >&2; exit 1; fi
INNER
