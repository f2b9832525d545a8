#!/usr/bin/env bash
# The hand-written C and C++ (flight/, firmware/ and the C interface's .c files too) are laid
# out as .clang-format says (Debian's clang-format 14, the
# version the generator pins): lists the files that are not.  generated/ is laid out by
# the generator and checked by codegen_up_to_date.
set -euo pipefail
cd "$(dirname "$0")/.."
formatter=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$formatter" ]; then
  echo "clang-format not found (scripts/bootstrap.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(find apps bench firmware flight fuzz identification python runtime tests \( -name '*.h' -o -name '*.cc' -o -name '*.c' \) | sort)
# One clang-format process per 64 files, two at a time (a process per file spent most of
# the check's 47 s starting up): a file that is not laid out gets "FILE:LINE:COL: error".
mapfile -t unformatted < <(printf '%s\0' "${files[@]}" |
  xargs -0 -n 64 -P 2 "$formatter" --dry-run -Werror 2>&1 | grep -oP '^[^:\s]+(?=:\d+:\d+: error)' | sort -u || true)
if [ ${#unformatted[@]} -gt 0 ]; then
  echo "not laid out as .clang-format says (fix: $formatter -i FILE):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "${#files[@]} hand-written C and C++ files laid out as .clang-format says"
