#!/usr/bin/env bash
# The README's test command (the first non-empty line after <!-- test-command -->) must
# be what .ci/run executes.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
command=$(awk '/<!-- test-command -->/ {found = 1; next} found && NF {print; exit}' "$root/README.md" |
          sed 's/^ *//')
[ -n "$command" ] || { echo "README.md: no command after <!-- test-command -->"; exit 1; }
grep -qxF "$command" "$root/.ci/run" || {
  echo "README test command not found verbatim in .ci/run:"; echo "  $command"; exit 1; }
echo "ok: .ci/run runs the README's test command: $command"
