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
unformatted=()
for f in "${files[@]}"; do
  if ! "$formatter" --dry-run -Werror "$f" >/dev/null 2>&1; then unformatted+=("$f"); fi
done
if [ ${#unformatted[@]} -gt 0 ]; then
  echo "not laid out as .clang-format says (fix: $formatter -i FILE):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "${#files[@]} hand-written C and C++ files laid out as .clang-format says"
