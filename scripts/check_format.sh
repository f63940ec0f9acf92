#!/usr/bin/env bash
# Fails when the tree has drifted from its formatting: C++ against .clang-format (clang-format 14,
# Debian 12's; other versions format differently), Python against .flake8. It changes no file;
# `scripts/check_format.sh --fix` rewrites the C++ in place (flake8 has no fixer: mend by hand).
set -euo pipefail
cd "$(dirname "$0")/.."

fix=0
[ "${1:-}" = "--fix" ] && fix=1

clang_format=""
for c in clang-format-14 clang-format; do
  if command -v "$c" > /dev/null && "$c" --version | grep -q "version 14\."; then
    clang_format="$c"
    break
  fi
done
if [ -z "$clang_format" ]; then
  echo "check_format: clang-format 14 not found (scripts/setup.sh installs it)" >&2
  exit 2
fi
if ! command -v flake8 > /dev/null; then
  echo "check_format: flake8 not found (scripts/setup.sh installs it)" >&2
  exit 2
fi

mapfile -t cpp < <(git ls-files -- native python_bindings tests/cpp bench | grep -E '\.(cpp|h)$')
status=0
if ((fix)); then
  "$clang_format" -i "${cpp[@]}"
else
  # One line per file that would change, then clang-format's own report of where.
  drift=()
  for f in "${cpp[@]}"; do
    "$clang_format" --dry-run --Werror "$f" 2> /dev/null || drift+=("$f")
  done
  if ((${#drift[@]})); then
    echo "check_format: ${#drift[@]} C++ files differ from .clang-format (scripts/check_format.sh --fix):"
    printf '  %s\n' "${drift[@]}"
    status=1
  fi
fi
if ! flake8; then
  echo "check_format: the Python above breaks .flake8"
  status=1
fi
((status == 0)) && echo "check_format: C++ (${#cpp[@]} files) and Python match their configuration"
exit "$status"
