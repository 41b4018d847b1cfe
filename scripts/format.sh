#!/usr/bin/env bash
# Formats every tracked C++ file with the tree's .clang-format (Google at 120 columns).
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh --check   change nothing; list the files that differ, exit 1 if any
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tool="$(command -v clang-format-14 || command -v clang-format || true)"
if [[ -z "$tool" ]]; then
  echo "format.sh: clang-format not found (Debian package clang-format-14, in deps/debian-packages.txt)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cc' '*.hpp')
if [[ "${1:-}" == "--check" ]]; then
  # One process for the whole tree; names every file and line that differs.
  if ! "$tool" --style=file --dry-run -Werror "${files[@]}"; then
    echo "format.sh: the files above are not formatted (run scripts/format.sh)" >&2
    exit 1
  fi
  exit 0
fi
"$tool" --style=file -i "${files[@]}"
