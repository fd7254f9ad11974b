#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds and runs every test of fidpose:
#   host-release  all tests
#   sanitize      the tests under AddressSanitizer + UndefinedBehaviorSanitizer (at -O1), all but the
#                 STATISTICAL accuracy runs (tests/CMakeLists.txt); any report fails the test
#                 (ASAN_OPTIONS/UBSAN_OPTIONS are set by the sanitize test preset in CMakePresets.json)
#   aarch64       the core and its unit tests, cross-compiled, run under qemu-aarch64-static
#   tsan          the tests of the threaded parts (node, pipeline, LCM, map uploads, the node end to end)
#                 under ThreadSanitizer; only their programs are built (tests/CMakeLists.txt)
#   fuzz          the libFuzzer targets (clang-15), each run for a short fixed budget (tests/fuzz/run.sh;
#                 tests/fuzz/README.md for long runs)
# Every phase also runs test_hardening where it is built (tests/hardening: PIE, RELRO, -z now, ...).
# Before the phases, the format check (tools/format.sh --check) runs; a file off the format fails the run.
#
#   bash tools/test.sh                 all five phases
#   bash tools/test.sh sanitize ...    only the named presets
#
# Installs the Debian packages first (tools/setup/install-deps.sh). Prints ctest's summary for each phase
# and, last, the combined summary in ctest's format. Exits non-zero if any configure, build or test fails.
# FIDPOSE_JOBS sets the parallelism (default 2).
set -uo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
jobs=${FIDPOSE_JOBS:-2}
presets=("$@")
if [ ${#presets[@]} -eq 0 ]; then presets=(host-release sanitize aarch64 tsan fuzz); fi

if ! bash tools/setup/install-deps.sh; then
  echo "test.sh: installing the dependencies failed" >&2
  exit 1
fi

# Per-test time limits (seconds): qemu runs the cross-built tests several times slower.
timeout_for() {
  case "$1" in
    aarch64) echo 1800 ;;
    sanitize | tsan) echo 1200 ;;
    *) echo 600 ;;
  esac
}

declare -A phase_result phase_time phase_summary
total_tests=0
total_failed=0
total_seconds=0
status=0

run_phase() {
  local preset=$1
  local dir="$root/build/$preset"
  local log="$dir/test-phase.log"
  local start=$SECONDS
  mkdir -p "$dir"
  echo
  echo "=== $preset: configure, build, test ==="
  if ! cmake --preset "$preset" >"$dir/configure.log" 2>&1; then
    tail -n 40 "$dir/configure.log"
    phase_result[$preset]="configure failed"
    return 1
  fi
  if ! cmake --build --preset "$preset" -- -j "$jobs" >"$dir/build.log" 2>&1; then
    grep -E -A 12 'error|FAILED' "$dir/build.log" | head -n 80
    phase_result[$preset]="build failed (see build/$preset/build.log)"
    return 1
  fi
  local built=$SECONDS
  # ThreadSanitizer needs the address-space layout it expects: without address randomisation (setarch -R)
  # it also works on kernels whose vm.mmap_rnd_bits is too high for GCC 12's TSan ("unexpected memory
  # mapping").
  local runner=()
  if [ "$preset" = tsan ] && setarch "$(uname -m)" -R true 2>/dev/null; then runner=(setarch "$(uname -m)" -R); fi
  "${runner[@]}" ctest --preset "$preset" -j "$jobs" --timeout "$(timeout_for "$preset")" >"$log" 2>&1
  local rc=$?
  # The failing tests' output, then ctest's summary lines.
  if [ $rc -ne 0 ]; then
    sed -n '/The following tests FAILED/,$p' "$log"
    grep -E -B 2 -A 40 '\*\*\*Failed|\*\*\*Exception|Subprocess aborted|\*\*\*Timeout' "$log" | head -n 200
    # Catch's failed assertions, which a long test's output can push out of the lines above.
    grep -E -A 8 ': FAILED:$' "$log" | head -n 120
  fi
  local summary
  summary=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1)
  grep -E '^[0-9]+% tests passed|^Total Test time' "$log"
  if [ -z "$summary" ]; then
    grep -E 'No tests were found' "$log"
    phase_result[$preset]="no test ran"
    return 1
  fi
  local failed count
  failed=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$summary")
  count=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$summary")
  total_tests=$((total_tests + count))
  total_failed=$((total_failed + failed))
  phase_summary[$preset]=$summary
  phase_time[$preset]="build $((built - start)) s, tests $((SECONDS - built)) s"
  if [ $rc -ne 0 ]; then
    phase_result[$preset]="tests failed"
    return 1
  fi
  phase_result[$preset]="passed"
  return 0
}

# The format check first (a second, no build): every tracked C++ file as .clang-format has it
# (tools/format.sh formats them). A file off the format fails the run like a failed test.
echo "=== format: the tracked C++ files against .clang-format ==="
if bash tools/format.sh --check; then
  echo "format: every file formatted"
  format_result="passed"
else
  echo "format: the files above need formatting: bash tools/format.sh"
  format_result="files need formatting"
  status=1
  total_tests=$((total_tests + 1))
  total_failed=$((total_failed + 1))
fi

for preset in "${presets[@]}"; do
  start=$SECONDS
  if ! run_phase "$preset"; then
    status=1
    if [ -z "${phase_summary[$preset]:-}" ]; then
      # A phase that did not get to run its tests counts as one failed test in the combined summary.
      total_tests=$((total_tests + 1))
      total_failed=$((total_failed + 1))
    fi
  fi
  elapsed=$((SECONDS - start))
  total_seconds=$((total_seconds + elapsed))
  phase_time[$preset]="${elapsed} s total${phase_time[$preset]:+ (${phase_time[$preset]})}"
done

echo
echo "=== fidpose tests ==="
printf '%-13s %s\n' "format" "$format_result"
for preset in "${presets[@]}"; do
  printf '%-13s %-40s %s\n' "$preset" "${phase_result[$preset]:-not run}" "${phase_time[$preset]:-}"
  if [ -n "${phase_summary[$preset]:-}" ]; then printf '%-13s %s\n' "" "${phase_summary[$preset]}"; fi
done
echo
# The combined summary, in ctest's own format (ctest rounds, and never shows 100% with a failure).
passed=$((total_tests - total_failed))
percent=0
if [ "$total_tests" -gt 0 ]; then percent=$(((passed * 100 + total_tests / 2) / total_tests)); fi
if [ "$total_failed" -gt 0 ] && [ "$percent" -gt 99 ]; then percent=99; fi
echo "Wall time of all phases: ${total_seconds} s"
echo "All phases (${presets[*]}), combined:"
echo "${percent}% tests passed, ${total_failed} tests failed out of ${total_tests}"
exit $status
