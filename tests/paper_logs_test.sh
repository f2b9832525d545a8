#!/usr/bin/env bash
# The paper's two scenarios, flown with ideal sensors and ideal actuators by every
# controller, give bit for bit the flight logs pinned in tests/golden/paper_logs.sha256:
# a refactoring, a new loop element or a new option that is off by default must not
# change them.  The digest covers the header and every data row (not the "# key: value"
# metadata, which holds the file's path).
#
#   tests/paper_logs_test.sh HELI            check
#   tests/paper_logs_test.sh HELI --update   rewrite the pinned digests (after a change
#                                            that is meant to change the logs; say why in
#                                            the commit)
set -euo pipefail
heli="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
pinned="$root/tests/golden/paper_logs.sha256"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
runs=(pid backstepping:filter backstepping:analytic backstepping_full_weights)
for scenario in simulation_1 simulation_2; do
  for run in "${runs[@]}"; do
    controller="${run%%:*}"
    label="${scenario}_${controller}"
    extra=()
    if [[ "$run" == *:* ]]; then
      label="${label}_${run##*:}"
      extra=(--set "controller.derivatives=${run##*:}")
    fi
    "$heli" sim "$root/scenarios/$scenario.yaml" --controller "$controller" "${extra[@]}" \
      --log "$work/$label.csv" > /dev/null
    echo "$(grep -v '^#' "$work/$label.csv" | sha256sum | cut -d' ' -f1)  $label" >> "$work/digests"
  done
done
if [ "${2:-}" = "--update" ]; then
  cp "$work/digests" "$pinned"
  echo "updated $pinned"
  exit 0
fi
if ! diff -u "$pinned" "$work/digests"; then
  echo "the paper scenarios' logs changed (lines above: pinned, then now)"
  exit 1
fi
echo "paper scenario logs unchanged ($(wc -l < "$pinned") runs)"
