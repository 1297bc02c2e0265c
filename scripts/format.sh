#!/usr/bin/env bash
# Formats every C++ source with the repository's .clang-format (Debian's clang-format 14).
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh --check   list the files that differ and fail (run by .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang-format >/dev/null; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp')  # new files too
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do clang-format "$f" | cmp -s "$f" - || bad+=("$f"); done
  if ((${#bad[@]})); then
    printf 'format: %s differs from clang-format (scripts/format.sh fixes it)\n' "${bad[@]}" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files as clang-format writes them"
  exit
fi
clang-format -i "${files[@]}"
