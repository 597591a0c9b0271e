#!/usr/bin/env bash
# Every C++ source and header of the project is formatted as .clang-format
# says (CONTRIBUTING.md, "Code style"): fails listing each file that
# clang-format would change, with the command that fixes them.
#   format_test.sh SOURCE_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
format=$(command -v clang-format || command -v clang-format-14 || true)
[ -n "$format" ] || { echo "format_test: clang-format not found (tools/run.sh installs Debian's clang-format)"; exit 1; }
cd "$src"
mapfile -t files < <(find lib apps tests examples -type f \( -name '*.cc' -o -name '*.h' \) | sort)
[ "${#files[@]}" -gt 100 ] || { echo "format_test: only ${#files[@]} files found under $src"; exit 1; }
# One process for all files (a few seconds); only when it fails, one per
# file to name them.
if "$format" --style=file --dry-run -Werror "${files[@]}" >/dev/null 2>&1; then
  echo "format_test: ${#files[@]} files formatted ($("$format" --version))"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$format" --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ "${#bad[@]}" -gt 0 ]; then
  echo "format_test: ${#bad[@]} of ${#files[@]} files are not formatted ($("$format" --version)):"
  printf '  %s\n' "${bad[@]}"
  echo "fix with: clang-format -i ${bad[*]}"
  exit 1
fi
echo "format_test: ${#files[@]} files formatted ($("$format" --version))"
