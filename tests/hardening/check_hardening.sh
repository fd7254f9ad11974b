#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Checks built programs and libraries for the hardening of the top-level CMakeLists.txt, with readelf
# (binutils' readelf reads the ELF files of every architecture, so it also checks a cross build).
#
#   check_hardening.sh ARCH FORTIFY [--programs PROGRAM...] [--fortified FORTIFIED_PROGRAM...]
#                      [--objects LIBRARY.a...]
#
# Every PROGRAM: an ELF type DYN (PIE) executable; BIND_NOW in FLAGS or NOW in FLAGS_1 (-z now); a
# GNU_RELRO segment (-z relro: full RELRO with -z now); no text relocations; __stack_chk_fail imported
# (-fstack-protector-strong: every one of these programs has functions with local arrays).
# Every FORTIFIED_PROGRAM, when FORTIFY is 1: as a PROGRAM, and at least one fortified __*_chk entry point
# imported (_FORTIFY_SOURCE=2; the node and the CLI both format into fixed buffers).
# Every object of each LIBRARY: the control-flow protection note of ARCH (x86_64: "x86 feature: IBT,
# SHSTK" from -fcf-protection; aarch64: "AArch64 feature: BTI, PAC" from -mbranch-protection=standard).
# The linker keeps that note in a program only when every object linked has it, and Debian 12's crti.o
# and crtn.o (glibc's start files) have none, so the programs themselves cannot carry it: what this
# project controls, its own objects, is what is checked.
# Prints one line per failed check; exits 1 when any failed.
set -uo pipefail

arch=$1
fortify=$2
shift 2
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

check_program() {
  local f=$1
  if [ ! -f "$f" ]; then
    fail "$f: not built"
    return
  fi
  # Each readelf output is read whole first: grep -q would end a pipe early (SIGPIPE under pipefail).
  local header dyn segments symbols
  header=$(readelf -h "$f")
  dyn=$(readelf -d -W "$f")
  segments=$(readelf -l -W "$f")
  symbols=$(readelf --dyn-syms -W "$f")
  grep -Eq 'Type:[[:space:]]+DYN' <<<"$header" || fail "$f: not a position-independent executable (ELF type not DYN)"
  grep -Eq '\(FLAGS\)[[:space:]].*BIND_NOW|\(FLAGS_1\)[[:space:]].*Flags:.* NOW' <<<"$dyn" ||
    fail "$f: no BIND_NOW (link with -z now)"
  grep -Eq '\(FLAGS_1\)[[:space:]].*PIE' <<<"$dyn" || fail "$f: FLAGS_1 lacks PIE"
  grep -q 'TEXTREL' <<<"$dyn" && fail "$f: has text relocations"
  grep -q 'GNU_RELRO' <<<"$segments" || fail "$f: no GNU_RELRO segment (link with -z relro)"
  grep -q '__stack_chk_fail' <<<"$symbols" || fail "$f: no __stack_chk_fail (stack protector)"
}

check_fortified() {
  local f=$1
  check_program "$f"
  [ -f "$f" ] || return
  local symbols
  symbols=$(readelf --dyn-syms -W "$f")
  grep -Eq ' __[a-z0-9_]+_chk(@|$)' <<<"$symbols" ||
    fail "$f: no fortified __*_chk function imported (_FORTIFY_SOURCE)"
}

check_objects() {
  local lib=$1 note
  case "$arch" in
    x86_64) note='x86 feature: IBT, SHSTK' ;;
    aarch64) note='AArch64 feature: BTI, PAC' ;;
    *) return ;;
  esac
  if [ ! -f "$lib" ]; then
    fail "$lib: not built"
    return
  fi
  # readelf -n on an archive prints "File: lib.a(member.o)" before each member's notes.
  local missing
  missing=$(readelf -n -W "$lib" | awk -v note="$note" '
    /^File: / { if (name != "" && !seen) print name; name = $2; seen = 0 }
    index($0, note) { seen = 1 }
    END { if (name != "" && !seen) print name }')
  [ -z "$missing" ] || fail "objects without \"$note\": $missing"
}

mode=programs
checked=0
for arg in "$@"; do
  case "$arg" in
    --programs) mode=programs; continue ;;
    --fortified) mode=fortified; continue ;;
    --objects) mode=objects; continue ;;
  esac
  checked=$((checked + 1))
  case "$mode" in
    programs) check_program "$arg" ;;
    fortified) if [ "$fortify" = 1 ]; then check_fortified "$arg"; else check_program "$arg"; fi ;;
    objects) check_objects "$arg" ;;
  esac
done
[ "$checked" -gt 0 ] || fail "nothing to check"
if [ "$failures" -gt 0 ]; then
  echo "$failures hardening check(s) failed"
  exit 1
fi
echo "hardening: $checked files checked ($arch, fortify $fortify): PIE, BIND_NOW, GNU_RELRO, stack protector, CFI notes of the objects"
