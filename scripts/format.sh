#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Applies .clang-format to every tracked C++ file; --check lists the files it would change, and
# the files over 600 lines (the house limit), and exits 1 (CI runs it through ctest's format_check).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "clang-format missing: skipped"; exit 77; }
mapfile -t files < <(git ls-files '*.cpp' '*.h' 2>/dev/null || find engine ui app tests -name '*.cpp' -o -name '*.h')
if [ "${1:-}" = "--check" ]; then
  bad=()
  long=()
  for f in "${files[@]}"; do
    [ -f "$f" ] || continue
    clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
    [ "$(wc -l < "$f")" -le 600 ] || long+=("$f ($(wc -l < "$f") lines)")
  done
  [ ${#bad[@]} -eq 0 ] && [ ${#long[@]} -eq 0 ] && { echo "format: ${#files[@]} files clean, none over 600 lines"; exit 0; }
  [ ${#bad[@]} -eq 0 ] || printf 'format: not clang-formatted: %s\n' "${bad[@]}" >&2
  [ ${#long[@]} -eq 0 ] || printf 'format: over 600 lines: %s\n' "${long[@]}" >&2
  exit 1
fi
clang-format -i "${files[@]}"
