#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the libFuzzer targets of the fuzz preset (tests/fuzz/README.md), one after another.
#
#   bash tests/fuzz/run.sh                    every target, the short budget CI gives each (15 s)
#   bash tests/fuzz/run.sh --long [TARGET...] every (or each named) target to 10^7 executions
#   bash tests/fuzz/run.sh --time S | --runs N [TARGET...]   a budget of your own (both: whichever ends first)
#   --build DIR   the fuzz build to use (default build/fuzz; cmake --preset fuzz && cmake --build --preset fuzz)
#   --nice        run at nice 10 (a long run beside other work)
#
# TARGET is a name under tests/fuzz/corpus/ (image_wire, map_upload, ...). Each target starts from its
# seeds (tests/fuzz/corpus/<target>/, read only) and the inputs of tests/fuzz/regressions/<target>/;
# what it finds goes to <build>/fuzz-work/<target>/ (corpus/ for new inputs, artifacts/ for a crash,
# leak, timeout or out-of-memory input, log for libFuzzer's output). Prints one line per target with the
# executions done; exits 1 when any target found something (commit the artifact under
# tests/fuzz/regressions/<target>/ once it is fixed).
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$root/build/fuzz
runs=()
time_limit=()
niceness=()
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --long) runs=(-runs=10000000) ;;
    --time) time_limit=(-max_total_time="$2"); shift ;;
    --runs) runs=(-runs="$2"); shift ;;
    --build) build=$2; shift ;;
    --nice) niceness=(nice -n 10) ;;
    -h | --help) sed -n '2,16p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
budget=("${runs[@]}" "${time_limit[@]}")
if [ ${#budget[@]} -eq 0 ]; then budget=(-max_total_time=15); fi
if [ ${#targets[@]} -eq 0 ]; then
  for dir in "$here"/corpus/*/; do targets+=("$(basename "$dir")"); done
fi

# Any sanitizer report ends the run with the input saved; leaks are findings too.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=0
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/fuzz_$t
  work=$build/fuzz-work/$t
  if [ ! -x "$bin" ] || [ ! -d "$here/corpus/$t" ]; then
    echo "fuzz_$t: no such target (program $bin, seeds $here/corpus/$t)"
    failed=1
    continue
  fi
  mkdir -p "$work/corpus" "$work/artifacts"
  inputs=("$work/corpus" "$here/corpus/$t")
  if [ -d "$here/regressions/$t" ]; then inputs+=("$here/regressions/$t"); fi
  start=$SECONDS
  "${niceness[@]}" "$bin" "${budget[@]}" -seed=1 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "${inputs[@]}" >"$work/log" 2>&1
  rc=$?
  runs=$(grep -Eo 'stat::number_of_executed_units: [0-9]+' "$work/log" | tail -n 1 | grep -Eo '[0-9]+$')
  if [ $rc -eq 0 ]; then
    echo "fuzz_$t: ${runs:-?} executions in $((SECONDS - start)) s: nothing found"
  elif [ $rc -eq 72 ] && [ -z "$(ls -A "$work/artifacts")" ]; then
    # libFuzzer's exit code when it is stopped (SIGINT, SIGTERM), with no input saved.
    failed=1
    echo "fuzz_$t: stopped after ${runs:-?} executions in $((SECONDS - start)) s: nothing found until then"
  else
    failed=1
    echo "fuzz_$t: FOUND SOMETHING after ${runs:-?} executions (exit $rc); input in $work/artifacts/, log $work/log:"
    grep -E -m 1 -A 30 'ERROR: |runtime error|fuzz check failed|==ERROR|deadly signal' "$work/log" | head -n 40
  fi
done
exit $failed
