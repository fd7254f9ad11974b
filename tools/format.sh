#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Applies .clang-format to every tracked C++ file (or to the files given).
#
#   bash tools/format.sh            format in place
#   bash tools/format.sh --check    list the files that need formatting, and the source files without the
#                                   licence line (SPDX-License-Identifier: Apache-2.0); exit 1 if any
#   bash tools/format.sh FILE...    only these files
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi
clang_format=${CLANG_FORMAT:-clang-format}
if ! command -v "$clang_format" >/dev/null; then
  echo "format.sh: $clang_format not found (bash tools/setup/install-deps.sh installs it)" >&2
  exit 2
fi

files=()
if [ $# -gt 0 ]; then
  files=("$@")
else
  while IFS= read -r -d '' f; do files+=("$f"); done < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.cc')
fi
if [ ${#files[@]} -eq 0 ]; then exit 0; fi

if [ $check -eq 1 ]; then
  bad=0
  for f in "${files[@]}"; do
    if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then
      echo "needs formatting: $f"
      bad=1
    fi
  done
  # Every tracked source file carries the licence line in its first lines (CONTRIBUTING.md).
  while IFS= read -r -d '' f; do
    case "$f" in tests/fuzz/corpus/* | tests/fuzz/regressions/* | tests/data/*) continue ;; esac
    if ! head -n 3 "$f" | grep -q 'SPDX-License-Identifier: Apache-2.0'; then
      echo "no licence line: $f"
      bad=1
    fi
  done < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.cc' '*.lcm' '*.py' '*.sh' '*.cmake' '*.cmake.in' \
    '*.service' '*CMakeLists.txt' .ci/run)
  exit $bad
fi
"$clang_format" --style=file -i "${files[@]}"
echo "format.sh: formatted ${#files[@]} files"
