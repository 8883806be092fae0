#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Format every C++ file of the repository with the pinned clang-format (14, Debian 12).
#   tools/format.sh          rewrite the files in place
#   tools/format.sh --check  change nothing; exit 1 and list the files that are not formatted, or
#                            any line over 110 characters in them or in the CMake, Python and
#                            shell files (JSON is exempt: its strings cannot be broken)
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format-14 || true)
if [ -z "$cf" ]; then
  echo "tools/format.sh: clang-format-14 not found (Debian: apt-get install clang-format-14)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.hpp' '*.cpp')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do
    "$cf" --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -gt 0 ]; then
    echo "not formatted with clang-format-14 (run tools/format.sh):"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format: ${#files[@]} files formatted (clang-format-14)"
  # what the formatter cannot break (long string literals, URLs), and the build and tool
  # scripts, which it does not format: at most 110 characters too
  mapfile -t scripts < <(git ls-files '*.cmake' '*CMakeLists.txt' '*.py' '*.sh' '.ci/run')
  long=$(perl -CSD -ne 'print "$ARGV: $.\n" if length($_) > 111; close ARGV if eof' \
           "${files[@]}" "${scripts[@]}" | head -n 20)
  if [ -n "$long" ]; then
    echo "lines over 110 characters:"
    echo "$long"
    exit 1
  fi
  exit 0
fi
"$cf" -i "${files[@]}"
