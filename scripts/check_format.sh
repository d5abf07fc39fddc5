#!/usr/bin/env bash
# Fails (exit 1) when a tracked C/C++ source differs from clang-format's output (.clang-format).
# Fix with: git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.cc' '*.hpp')
if clang-format --dry-run -Werror "${files[@]}"; then
  echo "format: ${#files[@]} files match .clang-format"
else
  echo "format: the files above differ from clang-format (run: git ls-files '*.cpp' '*.h' | xargs clang-format -i)" >&2
  exit 1
fi
