#!/usr/bin/env bash
# check-format.sh: fails, naming each place, where a C++ source differs from the style of
# .clang-format (run `git ls-files '*.cpp' '*.h' | xargs clang-format -i` to apply it).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-packages.sh clang-format
mapfile -t files < <(git ls-files '*.cpp' '*.h')
clang-format --dry-run -Werror "${files[@]}"
echo "clang-format: ${#files[@]} files in style"
